"""teacher.config: the models' defaults are the recipe, roach.yaml equals them, values are validated.
(Named test_teacher_config so that it cannot clash with a top-level tests/test_config.py.)"""

from __future__ import annotations

import pytest
import yaml

from teacher.config import DEFAULT_CONFIG, LEGACY_ENV_ID, BCConfig, TeacherConfig, load_config
from tt_envs.config import ConfigError


def test_the_recipe_file_lists_exactly_the_defaults():
    doc = yaml.safe_load(DEFAULT_CONFIG.read_text())
    assert doc == TeacherConfig().as_dict()  # every section, every key, every value
    assert load_config() == TeacherConfig()


def test_the_recipe_numbers():
    c = TeacherConfig()
    assert c.ppo.n_timesteps == 0 and c.ppo.learning_rate == 2e-5 and c.ppo.n_envs == 2
    assert c.bc.iterations == 14 and c.bc.label_median_ticks == 5 and c.bc.anneal_updates == 1200
    assert c.bc.expert_config == {"max_speed": 4.5, "gap_min_m": 4.0, "headway_s": 1.2, "off_route_m": 1000.0}
    assert c.train.time_budget_s == 6900 and c.train.eval_freq == 30000
    assert c.bev.size_px == 96 and c.bev.pedestrian_min_side_m == 1.6 and "town05" not in c.env.towns
    assert c.policy.sb3_kwargs() == {
        "net_arch": {"pi": [256, 256], "vf": [256, 256]}, "dist_init": [[1.0, 2.5], [1.0, 1.0]],
        "min_concentration": 0.001,
        "features_extractor_kwargs": {"state_hidden": [256, 256], "fc_hidden": [512, 256], "state_mask": [0, 1, 0, 1, 1, 1]}}


def test_overrides_are_validated_and_errors_name_the_field_and_value():
    c = load_config(overrides={"bc": {"iterations": 3}, "ppo": {"n_timesteps": 5}})
    assert c.bc.iterations == 3 and c.ppo.n_timesteps == 5 and c.bc.lr == TeacherConfig().bc.lr
    for over, match in (({"bogus": 1}, "TeacherConfig.bogus: unknown key"),
                        ({"bc": {"expert_sees_bev": True}}, "TeacherConfig.bc.expert_sees_bev: unknown key"),
                        ({"env": {"towns": ["town05"]}}, "held-out"),
                        ({"bc": {"iterations": "many"}}, r"bc.iterations.*'many'"),
                        ({"train": {"vec_env": "threads"}}, "train.vec_env")):
        with pytest.raises(ConfigError, match=match):
            load_config(overrides=over)
    c = TeacherConfig()
    with pytest.raises(ValueError, match="label_median_ticks"):
        c.bc.label_median_ticks = 4  # validated on assignment too


@pytest.mark.parametrize("name, bad", [
    ("anneal_updates", -1), ("anneal_updates", 2.5), ("anneal_lr_final", 0.0), ("start_weight", 0.0),
    ("start_weight", float("inf")), ("start_weight", True), ("turn_weight", float("nan")), ("turn_steer", 0.0),
    ("turn_steer", 1.5), ("turn_steer", True), ("label_median_ticks", 0), ("label_median_ticks", 4),
    ("label_median_ticks", 2.0), ("label_median_ticks", True), ("stationary_keep", -0.1), ("autocast_bf16", "yes"),
    ("autocast_bf16", 1.5), ("autocast_bf16", None),
])
def test_bad_bc_values_name_the_field(name, bad):
    with pytest.raises(ConfigError, match=f"BCConfig.{name}"):
        BCConfig.from_dict({name: bad})


def test_a_config_file_of_the_old_layout_loads_without_its_removed_switches(tmp_path):
    old = {LEGACY_ENV_ID: {"n_envs": 2, "n_timesteps": 0, "policy": "teacher.policy:RoachPolicy",
                           "learning_rate": 2.0e-5, "policy_kwargs": {"state_mask": [0, 1, 0, 1, 1, 1]},
                           "bc": {"iterations": 9, "expert_sees_bev": False, "ema_decay": 0.0, "conflict_keep": None},
                           "train": {"seed": 3}}}
    f = tmp_path / "config.yaml"
    f.write_text(yaml.safe_dump(old))
    c = load_config(f)
    assert c.bc.iterations == 9 and c.train.seed == 3 and c.ppo == TeacherConfig().ppo
    old[LEGACY_ENV_ID]["bc"]["bogus"] = 1  # only the removed switches are dropped
    f.write_text(yaml.safe_dump(old))
    with pytest.raises(ConfigError, match="bc.bogus"):
        load_config(f)
