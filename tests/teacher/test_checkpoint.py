"""teacher.checkpoint: the one loader (inference, weights, whole model) and the metadata it validates."""

from __future__ import annotations

import numpy as np
import pytest
import torch as th
from conftest import TINY_BEV

from teacher.checkpoint import checkpoint_meta, load_model, load_policy_weights, load_teacher, parse_meta, policy_state
from teacher.config import REMOVED_KEYS, TeacherConfig
from teacher.policy import export_features
from tt_envs.config import ConfigError


def test_save_load_gives_identical_actions(tiny_model):
    model, venv, path, _ = tiny_model
    obs = venv.reset()
    a0, _ = model.predict(obs, deterministic=True)
    loaded = load_model(path)
    a1, _ = loaded.predict(obs, deterministic=True)
    np.testing.assert_array_equal(a0, a1)
    assert loaded.teacher_meta == {"bev": TINY_BEV}
    t = load_teacher(path)
    out = export_features(t.policy, obs["bev"], obs["state"])
    np.testing.assert_allclose(out["action"], a0, atol=1e-6)
    assert t.bev_spec.size_px == 48 and t.bev_spec.pixels_per_meter == 1.25 and t.env is None
    state = policy_state(path)
    assert all(th.equal(state[k], v) for k, v in model.policy.state_dict().items())
    other = load_model(path).policy
    with th.no_grad():
        for p in other.parameters():
            p.zero_()
    load_policy_weights(other, path)
    assert all(th.equal(a, b) for a, b in zip(other.parameters(), model.policy.parameters()))
    with pytest.raises(FileNotFoundError, match="does not exist"):
        policy_state(path.with_name("missing.zip"))


def test_the_shipped_checkpoints_metadata_is_the_recipes():
    from teacher.agent import DEFAULT_CHECKPOINT

    t = load_teacher(DEFAULT_CHECKPOINT)
    cfg = TeacherConfig()
    assert t.bev_spec == cfg.bev and t.reward == cfg.reward
    # the shipped teacher was trained before town02 joined the training towns: the recipe's towns are
    # its towns with town02 appended, and the rest of its env is the recipe's
    assert cfg.env.towns == (*t.env.towns, "town02")
    assert t.env.model_copy(update={"towns": cfg.env.towns}) == cfg.env
    assert t.meta["config"]  # the config file it was trained with


def test_metadata_drops_only_the_removed_switches_and_refuses_unknown_keys(monkeypatch):
    meta = checkpoint_meta(TeacherConfig())
    assert parse_meta(meta, "x") == (TeacherConfig().bev, TeacherConfig().env, TeacherConfig().reward)
    with monkeypatch.context() as m:
        m.setitem(REMOVED_KEYS, "env", ("legacy_switch",))
        _bev, env, _reward = parse_meta({**meta, "env": {**meta["env"], "legacy_switch": True}}, "x")
        assert env == TeacherConfig().env
    with pytest.raises(ConfigError, match="EnvConfig.legacy_switch: unknown key"):
        parse_meta({**meta, "env": {**meta["env"], "legacy_switch": True}}, "x")
    with pytest.raises(ValueError, match="unknown section"):
        parse_meta({**meta, "bc": {}}, "x")
