"""The teacher's config: one pydantic model per section, whose defaults *are* the recipe.

``TeacherConfig()`` is the recipe that trained the shipped checkpoint; ``teacher/configs/roach.yaml``
lists the same values for reading (a test proves the file equals the defaults). A YAML file or a
``--set a.b=c`` override changes only what it names, and every value is validated where it is given:
an unknown key or a bad value is a :class:`~tt_envs.config.ConfigError` naming ``Model.field`` and the
value, never a silently different recipe.

Departures from Roach (SPEC §7), one line of why each; the numbers are in the field defaults:

* 96 px raster at 2.5 px/m (Roach 192 at 5): the same 38.4 m view, 4x fewer pixels for a 2-core CPU;
* DAgger warm start from the autopilot before PPO: Roach's ~10M PPO steps are ~100x the budget;
* no PPO by default (``ppo.n_timesteps`` 0): fine-tuning the clone lowered its driving score;
* PPO 2 envs x 1024 steps, 4 epochs, lr 2e-5 (Roach 6 x 2048, 20, 1e-5): the CPU budget, and a
  warm-started policy fine-tunes;
* previous throttle / brake masked from the state MLP (``policy.state_mask``): a clone that sees its
  own last brake keeps braking once stopped (copycat);
* the DAgger expert drives at 4.5 m/s with a 4 m / 1.2 s gap (the autopilot 6 m/s, 2 m / 0.8 s): the
  clone's stopping errors of ~2 m stay short of the lead;
* weighted DAgger minibatches (brake, failure, start, turn): uniform draws rarely visit the hazard
  frames that decide the driving score;
* one wall-clock budget (``train.time_budget_s``) covers BC, PPO and the evaluations.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal, Mapping

import yaml
from pydantic import Field, field_validator, model_validator

from teacher.bev import TeacherBevSpec
from tt_envs import constants as C
from tt_envs.config import ConfigError, ConfigModel, deep_update
from tt_envs.towns import HELDOUT_TOWNS, TRAINING_TOWNS, check_town_name, heldout_of

__all__ = ["TRAIN_TOWNS", "HELDOUT_TOWNS", "DEFAULT_CONFIG", "REMOVED_KEYS", "FINETUNE_KEYS", "PPOConfig",
           "PolicyConfig", "RewardConfig", "EnvConfig", "BCConfig", "TrainConfig", "TeacherConfig", "load_config", "drop_removed", "from_legacy", "LEGACY_ENV_ID"]

#: the towns the teacher trains in and the held-out test town (the benchmark's own lists)
TRAIN_TOWNS = TRAINING_TOWNS
DEFAULT_CONFIG = Path(__file__).resolve().parent / "configs" / "roach.yaml"

#: keys of experiment switches that were removed (all were off in the recipe), by section; files written
#: before the removal (a run's ``config.yaml``, a checkpoint's ``teacher_meta``) may still hold them, and
#: :func:`drop_removed` drops exactly these. Any other unknown key is an error.
REMOVED_KEYS: dict[str, tuple[str, ...]] = {
    "bc": ("expert_sees_bev", "brake_lead_s", "post_collision_s", "conflict_weight", "conflict_keep",
           "conflict_reasons", "ema_decay"),
}
#: the single top-level key of config files written before the sections (RL-Zoo style, an env id)
LEGACY_ENV_ID = "ThinkTwice-Roach-v0"

# scalar types that refuse bools (and, for counts, floats) instead of coercing them
Count = Annotated[int, Field(strict=True, ge=0)]
PosCount = Annotated[int, Field(strict=True, ge=1)]
PosFloat = Annotated[float, Field(strict=True, gt=0.0, allow_inf_nan=False)]
NonNegFloat = Annotated[float, Field(strict=True, ge=0.0, allow_inf_nan=False)]
Share = Annotated[float, Field(strict=True, ge=0.0, le=1.0)]


#: the keys of PPOConfig that :class:`teacher.finetune.FinetunePPO` takes (not plain PPO's arguments)
FINETUNE_KEYS = ("critic_warmup_ev", "critic_warmup_max_steps", "clone_kl_coef", "clone_kl_anneal_steps")


class PPOConfig(ConfigModel):
    """SB3 PPO's arguments (their SB3 names) plus the run length, the number of env workers and the
    fine-tuning from the warm start (:data:`FINETUNE_KEYS`, :mod:`teacher.finetune`: a critic warm-up and
    an annealed KL toward the clone; with both off the model is plain SB3 ``PPO``)."""

    n_envs: PosCount = 2
    n_timesteps: Count = 0
    learning_rate: PosFloat = 2.0e-5
    n_steps: PosCount = 1024
    batch_size: PosCount = 256
    n_epochs: PosCount = 4
    gamma: Share = 0.99
    gae_lambda: Share = 0.9
    clip_range: PosFloat = 0.2
    clip_range_vf: PosFloat | None = None
    normalize_advantage: bool = False
    ent_coef: NonNegFloat = 0.01
    vf_coef: NonNegFloat = 0.5
    max_grad_norm: PosFloat = 0.5
    target_kl: PosFloat | None = 0.01
    stats_window_size: PosCount = 100
    # value-only updates on the clone's rollouts until their explained variance reaches critic_warmup_ev,
    # for at most critic_warmup_max_steps env steps (0: no warm-up)
    critic_warmup_ev: Annotated[float, Field(strict=True, gt=0.0, le=1.0)] = 0.5
    critic_warmup_max_steps: Count = 0
    # weight of KL(clone || policy) in the loss at the warm-up's end (0: off), falling linearly to 0
    # over clone_kl_anneal_steps env steps
    clone_kl_coef: NonNegFloat = 0.0
    clone_kl_anneal_steps: PosCount = 1_000_000

    @model_validator(mode="after")
    def _warmup_of_whole_rollouts(self) -> "PPOConfig":
        rollout = self.n_steps * self.n_envs
        if 0 < self.critic_warmup_max_steps < rollout:
            raise ValueError(f"critic_warmup_max_steps: {self.critic_warmup_max_steps} is less than one rollout "
                             f"(n_steps x n_envs = {rollout}), so no update would be a warm-up; "
                             f"give 0 (no warm-up) or at least {rollout}")
        return self

    @property
    def finetunes(self) -> bool:
        """Is either fine-tuning mechanism on (then the model is :class:`teacher.finetune.FinetunePPO`)?"""
        return self.critic_warmup_max_steps > 0 or self.clone_kl_coef > 0

    def sb3_kwargs(self) -> dict[str, Any]:
        """The arguments of :class:`stable_baselines3.PPO` (all but ``n_envs`` / ``n_timesteps`` and the
        fine-tuning keys)."""
        return self.model_dump(exclude={"n_envs", "n_timesteps", *FINETUNE_KEYS})

    def finetune_kwargs(self) -> dict[str, Any]:
        """The extra arguments of :class:`teacher.finetune.FinetunePPO`."""
        return {k: getattr(self, k) for k in FINETUNE_KEYS}


class PolicyConfig(ConfigModel):
    """The actor-critic (:class:`teacher.policy.RoachPolicy`) and its feature extractor."""

    cls: str = "teacher.policy:RoachPolicy"  # module:Class
    convs: list[tuple[int, int, int]] | None = None  # None: teacher.policy.default_convs(bev.size_px)
    state_hidden: list[int] = [256, 256]
    fc_hidden: list[int] = [512, 256]  # (flat + 256) -> 512 -> 256 = the 256-d feature
    net_arch: dict[str, list[int]] = {"pi": [256, 256], "vf": [256, 256]}
    dist_init: list[list[float]] = [[1.0, 2.5], [1.0, 1.0]]
    min_concentration: PosFloat = 0.001
    state_mask: list[int] | None = [0, 1, 0, 1, 1, 1]  # hide previous throttle / brake (copycat)

    def sb3_kwargs(self) -> dict[str, Any]:
        """SB3's ``policy_kwargs``: the extractor's keys under ``features_extractor_kwargs`` (None ones left out)."""
        fe = {k: getattr(self, k) for k in ("convs", "state_hidden", "fc_hidden", "state_mask")}
        fe = {k: ([list(c) for c in v] if k == "convs" else list(v)) for k, v in fe.items() if v is not None}
        return {"net_arch": {k: list(v) for k, v in self.net_arch.items()},
                "dist_init": [list(r) for r in self.dist_init], "min_concentration": self.min_concentration,
                "features_extractor_kwargs": fe}


class RewardConfig(ConfigModel):
    """Roach's reward and terminal numbers (SPEC §7)."""

    max_speed: PosFloat = 6.0  # m/s
    slow_zone_m: PosFloat = 5.0  # v_des ramps 0 → max over this distance past the stop distance
    vehicle_stop_m: NonNegFloat = 8.0
    pedestrian_stop_m: NonNegFloat = 6.0
    light_stop_m: NonNegFloat = 5.0
    stop_sign_stop_m: NonNegFloat = 5.0
    corridor_m: PosFloat = 2.0  # half width of the ego corridor for vehicle hazards (ego frame)
    pedestrian_corridor_m: PosFloat = 2.5
    pedestrian_lookahead_s: NonNegFloat = 1.0
    position_scale_m: PosFloat = 2.0  # r_position = -lateral / this
    steer_change: NonNegFloat = 0.01  # r_action = -action_penalty when |Δsteer| > this
    action_penalty: NonNegFloat = 0.1
    blocked_speed_ms: NonNegFloat = 0.1
    blocked_s: PosFloat = 90.0
    min_lateral_threshold_m: PosFloat = 3.5
    lateral_jump_m: PosFloat = 0.8
    lateral_margin_m: NonNegFloat = 0.5


class EnvConfig(ConfigModel):
    """The training env (:class:`teacher.env.MultiTownEnv`)."""

    towns: tuple[str, ...] = TRAIN_TOWNS  # never town05 (held out)
    town_weights: tuple[float, ...] | None = None
    density_range: tuple[float, float] | None = (0.5, 1.5)  # x the town's default traffic, drawn per episode
    route_length: tuple[float, float] = (200.0, 1000.0)
    tick_hz: PosFloat = C.DEFAULT_TICK_HZ
    jaywalk_share: Share = 0.05
    #: share of episodes on a route of the town's training suite (``train_<town>``, with its scenarios)
    #: instead of a random route; the last ``suite_holdout`` routes of each are the validation suite
    suite_share: Share = 0.5
    suite_holdout: Count = 2
    benchmarks_path: str | None = None

    @field_validator("towns")
    @classmethod
    def _training_towns(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        if not v:
            raise ValueError("need at least one training town")
        v = tuple(check_town_name(t) for t in v)
        for t in v:
            if heldout_of(t):
                raise ValueError(f"{t} is (or matches) the held-out evaluation town {heldout_of(t)}; never train in it")
        return v

    @field_validator("density_range")
    @classmethod
    def _ordered(cls, v: tuple[float, float] | None) -> tuple[float, float] | None:
        if v is not None and not (0.0 <= v[0] <= v[1]):
            raise ValueError("need 0 <= lo <= hi")
        return v

    @model_validator(mode="after")
    def _one_weight_per_town(self) -> "EnvConfig":
        if self.town_weights is not None and len(self.town_weights) != len(self.towns):
            raise ValueError(f"town_weights: one weight per town ({len(self.towns)}), got {list(self.town_weights)}")
        return self


class BCConfig(ConfigModel):
    """The DAgger warm start (:mod:`teacher.dagger`)."""

    enabled: bool = True
    iterations: PosCount = 14
    steps_per_iter: PosCount = 24000
    beta0: Share = 1.0  # expert-driven share of episodes: beta0 · beta_decay**k
    beta_decay: Share = 0.5
    updates_per_iter: Count = 800
    first_updates: PosCount | None = 1200  # updates after iteration 0 (None: updates_per_iter)
    batch_size: PosCount = 256
    lr: PosFloat = 3.0e-4
    lr_final: PosFloat | None = 5.0e-5  # geometric decay to this at the last iteration (None: constant)
    max_grad_norm: PosFloat = 1.0
    vf_coef: NonNegFloat = 0.05
    label_clip: Annotated[float, Field(strict=True, ge=0.0, lt=0.5)] = 0.02
    gamma: Share = 0.99
    max_frames: PosCount = 300000
    stationary_keep: Share = 0.4  # share of standstill braking frames kept
    blocked_s: PosFloat = 20.0  # blocked terminal during collection (less redundant data)
    expert: str = "autopilot"
    expert_config: dict[str, Any] = {"max_speed": 4.5, "gap_min_m": 4.0, "headway_s": 1.2, "off_route_m": 1000.0}
    policy_deterministic: bool = True
    seed: Annotated[int, Field(strict=True)] = 0
    # minibatch weights (most ticks are cruising; these frames decide the driving score)
    brake_weight: PosFloat = 3.0  # the expert brakes (acc < -0.2) while moving (> 1 m/s)
    failure_weight: PosFloat = 4.0  # the last failure_window_s of a policy episode that failed
    failure_window_s: NonNegFloat = 3.0
    start_weight: PosFloat = 5.0  # the ego stands and the label is "go": else the clone stands through greens
    turn_weight: PosFloat = 4.0  # |steer label| >= turn_steer: else sharp turns are under-steered
    turn_steer: Annotated[float, Field(strict=True, gt=0.0, le=1.0)] = 0.3
    label_median_ticks: PosCount = 5  # running median of the acc labels: the expert's one-tick brakes are flicker
    # after the last iteration: updates on the final aggregate at a rate falling (cosine) from the last
    # iteration's to anneal_lr_final (bc/anneal.zip; the budget stops the loop early on a slow CPU)
    anneal_updates: Count = 1200
    anneal_lr_final: PosFloat = 1.0e-5
    torch_threads: Count = 2  # the env is idle during the updates: both cores (0: leave torch's setting)
    # bf16 autocast of the network: ~1.5x faster where the CPU has AMX / AVX-512 BF16, ~9x slower where
    # torch emulates it (perf/bench_teacher_update.py), so "auto" asks the CPU
    autocast_bf16: Literal[True, False, "auto"] = "auto"

    @field_validator("label_median_ticks")
    @classmethod
    def _odd(cls, v: int) -> int:
        if v % 2 != 1:
            raise ValueError("expected an odd number of ticks (a centred median)")
        return v


class TrainConfig(ConfigModel):
    """The run: seeds, workers, checkpoints, evaluations, the wall-clock budget."""

    seed: Annotated[int, Field(strict=True)] = 0
    vec_env: Literal["subproc", "dummy"] = "subproc"
    torch_threads: PosCount = 1
    checkpoint_freq: PosCount = 10000
    keep_checkpoints: PosCount = 5
    eval_freq: Count = 30000  # 0: no evaluations during PPO
    eval_suite: str = "teacher_val"
    eval_benchmarks: str | None = "teacher/configs/benchmarks_teacher.yaml"  # relative: to the repository root
    eval_workers: PosCount = 2  # training waits during an evaluation: both cores
    eval_after_bc_iterations: bool = True
    verbose: Count = 1
    time_budget_s: NonNegFloat = 6900.0  # BC + PPO + evaluations (the issue allows 2 h); 0: none


class TeacherConfig(ConfigModel):
    """The whole teacher recipe."""

    ppo: PPOConfig = PPOConfig()
    policy: PolicyConfig = PolicyConfig()
    bev: TeacherBevSpec = TeacherBevSpec()
    env: EnvConfig = EnvConfig()
    reward: RewardConfig = RewardConfig()
    bc: BCConfig = BCConfig()
    train: TrainConfig = TrainConfig()


def drop_removed(section: str, d: Mapping[str, Any] | None) -> dict[str, Any]:
    """``d`` without the keys of removed switches of ``section`` (:data:`REMOVED_KEYS`)."""
    gone = REMOVED_KEYS.get(section, ())
    return {k: v for k, v in (d or {}).items() if k not in gone}


def from_legacy(doc: Mapping[str, Any]) -> dict[str, Any]:
    """A config file of the old layout (``{LEGACY_ENV_ID: {n_envs, ..., policy_kwargs, bev, ..., bc, train}}``,
    e.g. an older run's ``config.yaml``) in sections, without the removed switches' keys."""
    (_env_id, hp), = doc.items()
    hp = dict(hp or {})
    out: dict[str, Any] = {name: hp.pop(name) for name in ("bev", "env", "reward", "bc", "train") if name in hp}
    policy = dict(hp.pop("policy_kwargs", None) or {})
    if "policy" in hp:
        policy["cls"] = hp.pop("policy")
    out["policy"] = policy
    out["ppo"] = hp  # the rest: PPO's arguments, n_envs, n_timesteps
    out["bc"] = drop_removed("bc", out.get("bc"))
    return out


def load_config(path: str | Path | None = None, overrides: Mapping[str, Any] | None = None) -> TeacherConfig:
    """The recipe with the YAML file ``path`` (default: ``teacher/configs/roach.yaml``) and ``overrides`` on top."""
    p = Path(path) if path is not None else DEFAULT_CONFIG
    doc = yaml.safe_load(p.read_text()) or {}
    if not isinstance(doc, dict):
        raise ConfigError(f"{p}: expected a mapping of config sections, got {type(doc).__name__}")
    if list(doc) == [LEGACY_ENV_ID]:
        doc = from_legacy(doc)
    return TeacherConfig.from_dict(deep_update(doc, overrides or {}))
