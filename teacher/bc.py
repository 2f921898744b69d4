"""Behaviour-cloning warm start of the teacher from the ``autopilot`` expert (DAgger).

Roach learns from scratch with ~10M PPO steps (≈ 3.4 GPU-days); on a 2-core CPU that is out of reach,
so the teacher's policy is first cloned from the rule-based expert, DAgger style:

* iteration k drives ``steps_per_iter`` ticks of the training env (:class:`teacher.env.MultiTownEnv`);
  each episode is driven by the expert with probability ``beta0 · beta_decay**k``, else by the current
  policy (Beta mode); **every** frame is labelled with the expert's (acc, steer), so the aggregate
  data covers the states the policy itself reaches;
* frames: the teacher BEV (zlib-compressed, ~2 KB), the state, the label, and the discounted return of
  the Roach reward along the episode (value-head target); long stationary stretches are thinned;
* with ``expert_sees_bev`` the expert reacts only to vehicles and pedestrians whose centre lies in the
  teacher BEV's field of view (``AutopilotConfig.perception_box`` = ``TeacherBevSpec.field_of_view_m``,
  30.4 m ahead, 8 m behind, 19.2 m to each side at 96 px / 2.5 px/m). Without it the expert forecasts
  every vehicle within 80 m: in 5000 ticks of the recipe's expert driving the training env (ad-hoc
  script, env seed 123), 57 of its 62 braking ticks (acc < -0.2, > 0.5 m/s) for a forecast vehicle
  conflict were for a vehicle the BEV does not show (most 9-49 m behind the ego in its lane, some 50-64 m
  ahead), against none of its 33 for pedestrian conflicts and 66 for obstacles. Those labels are
  brakes in frames that show nothing to brake for. Off in the recipe: run v14 (true) selected at
  teacher_val_long DS 33.39 and scored DS 30.18 on town05_long (v9 49.42), with more pedestrian
  collisions (1.05 per km), red lights (0.35) and blocks (0.31);
* braking labels lead by ``brake_lead_s``: a frame's acceleration label is the minimum of the expert's
  labels over the next ``brake_lead_s`` (:func:`lead_brakes`). The clone reacts a few ticks after
  the expert (replays of run v6 on teacher_val_long: the expert brakes fully ~1 s before a
  pedestrian collision, the clone's ego was still decelerating at ~2 m/s²), so the target brakes
  that much earlier; a start after a stop is not delayed (the minimum only pulls braking forward).
  Off in the recipe: at 0.5 s (run v7) the clone had more vehicle collisions on teacher_val_long;
* the acceleration labels of each episode pass a running median of ``label_median_ticks`` ticks
  (:func:`median_labels`) before the lead: the autopilot's forecasts flicker, and in the v8
  aggregate 651 of the 894 braking runs (acc < -0.2) of expert-driven episodes were one tick long
  (1035 of 1943 over all episodes), 54 % of the single-tick ones at -1, between labels of about
  +0.2 / +0.3 (median): a conflict that is gone on the next tick. Harmless for the expert, which
  drives on; for the clone they are brake targets in states that look like cruising, which (our
  reading) teaches it that braking cues are unreliable. A median of ``n`` ticks removes runs of at
  most ``n // 2`` ticks, of braking in cruising and of "go" inside a stop, and keeps the onset of a
  sustained brake where it was (a step passes a median unchanged);
* a policy-driven episode that ends in a collision drives on for ``post_collision_s`` (still labelled
  by the expert, return 0 after the failure, failure-weighted) unless the route ends first: Roach's
  MDP stops at the collision, but the leaderboard does not, so without these frames the states in
  contact with a car are never in the data. On longest6 run v9's clone crept on through queues it
  had touched (119 vehicle collisions, 59 of them repeats within 15 s of the previous one; route 21:
  21) while the expert labelled -1. Off in the recipe: at 3 s (run v10) the best candidate scored
  teacher_val_long DS 29.9 against run v9's 45.95 (only 30-300 such ticks per iteration, so most of
  the gap is likely the run-to-run spread: the DAgger env was unseeded until then);
* minibatches are drawn with per-frame weights: ``brake_weight`` for frames where the expert
  brakes while moving, times ``failure_weight`` for the last ``failure_window_s`` of a policy-driven
  episode that ended in a failure (collision, red light, ...). Most ticks are cruising; the frames
  that decide the driving score are the few where the expert reacts to a hazard and the states the
  policy reached just before it failed, and uniform sampling visits them rarely;
* frames whose binding constraint is a forecast conflict (the expert's ``debug["reason"]`` is
  ``conflict_vehicle`` / ``conflict_pedestrian``: a crossing or merging actor, whether the expert
  brakes, holds or moves off) weigh ``conflict_weight`` (the larger of it and ``brake_weight``), and
  standing ones are kept with ``conflict_keep`` instead of ``stationary_keep``
  (``conflict_reasons`` picks which of the two reasons count). In a 6.6k-tick
  expert collection 210 standstill ticks held for a conflicting car against 1034 at red lights, and
  the thinning kept the same share (``stationary_keep``) of both; replaying run v9 on town05_long, the clone
  moved off at a green light while the expert held -1 for a crossing car, and cruised on through a
  conflict the expert braked for from 7 m. Off in the recipe: at 3.0 / 1.0 (run v11) vehicle
  collisions per km fell (town05_long 1.02 -> 0.77, longest6 2.36 -> 0.71) and pedestrian ones rose
  on town05_long (0.47 -> 0.74), DS 39.62 there against run v9's 49.42 (longest6 44.93 vs 36.14).
  Vehicle conflicts alone, with an expert yielding to pedestrians earlier (run v12), did worse: DS
  34.71 on town05_long, 31.71 on longest6;
* frames where the ego stands (< ``START_SPEED_MS``) and the label is "go" weigh ``start_weight``: in
  expert driving a stop is ~10-20 s of braking labels (kept at ``stationary_keep``) and 1-3 ticks of
  moving off, so a clone learns "brake while standing" whatever the scene shows (the inertia problem
  of behaviour cloning, Codevilla et al. 2019). With the expert at 4.5 m/s and 24000 ticks per
  iteration (run v17), the iteration-0 clone stood at red lights through the green on 6 of the 8
  teacher_val routes (``teacher diagnose``: 9 stalls, all ``agent_stuck``; teacher_val DS 5.2), and in
  iteration 1's collection 24 of the 34 episodes ended blocked with the expert asking to go on 3595
  of their last-20-s ticks (``blocked_hold`` in the iteration record);
* frames whose steer label is at least ``turn_steer`` in magnitude weigh ``turn_weight``: in run v21's
  aggregate 4.0 % of the frames steer >= 0.3 and 0.8 % >= 0.5, and replaying run v18 on town05_long
  route 8 the clone under-steered a sharp right turn (0.2-0.6 where the expert steered 0.6-1.0),
  ended 8 m off its route on a road beside it and stood there until blocked (route 7 misses a right
  turn at the same junction). Run v22 (4.0 / 0.3) passed that junction in all 3 repetitions of
  route 8: town05_long RC 98.17 (run v21 94.07), no layout or outside-lane infraction, DS 59.35;
* with ``ema_decay`` > 0 the policy an iteration saves, evaluates and drives next is an exponential
  moving average of the weights over the updates (Polyak averaging), while Adam keeps stepping the raw
  weights (saved as ``OUT/bc/raw_k.pt`` for a resume). Fine-tuning run v9's averaged checkpoint for
  1000 more updates (lr 1e-4) on its own aggregate, the raw weights' share of hard-braking frames
  (label < -0.5, > 2 m/s) given acc < 0 went 0.88 (start) -> 0.72 -> 0.97 -> 0.94 -> 0.99 at every
  250 updates, while the share of cruising frames (label > 0, > 1 m/s) given acc <= 0 went 0.05 ->
  0.02 -> 0.15 -> 0.11 -> 0.24: the brake / go balance of one snapshot is minibatch noise, which is what
  the per-iteration teacher_val swings and the gains of ``teacher select --average-last`` showed. An
  EMA (0.995) of the same updates held 0.92-0.95 and 0.08-0.10 (ad-hoc script, 1000 frames each).
  Off in the recipe: run v13 (0.995) scored DS 43.73 on town05_long against run v9's 49.42;
* after each collection, ``updates_per_iter`` Adam steps on minibatches of the aggregate: Beta
  negative log-likelihood of the label (clipped ``label_clip`` inside the unit interval) plus
  ``vf_coef`` · MSE of the value head trained on *detached* features (so the return scale cannot
  disturb the cloned features);
* after the last iteration, with ``anneal_updates`` > 0, that many more steps on the final aggregate
  (no collection) at a rate falling along a half cosine from the last iteration's to
  ``anneal_lr_final``, saved as ``OUT/bc/anneal.zip`` (see :func:`_anneal`). Resumed runs v25 / v23
  with 1200: town05_long DS 41.71 -> 57.69 and 37.12 -> 41.66.

The aggregate is saved per iteration (``OUT/bc/data_k.npz``) and the policy after each iteration
(``OUT/bc/iter_k.zip``), so an interrupted warm start resumes at the next iteration.
"""

from __future__ import annotations

import json
import time
import zlib
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np
import torch as th

from teacher.config_keys import checked_fields
from teacher.env import FAILURE_REASONS, control_to_acc
from tt_agents.autopilot import CONFLICT_REASONS
from tt_envs.fileio import atomic_write_bytes

#: below this speed (m/s) a frame whose label is "go" is a start (``BCConfig.start_weight``)
START_SPEED_MS = 0.5

__all__ = ["BCConfig", "FrameStore", "run_dagger", "bc_update", "ema_update", "lead_brakes", "median_labels"]


#: torch.cpu probes of native bf16 arithmetic (AVX-512 BF16, AMX tiles)
NATIVE_BF16_PROBES = ("_is_avx512_bf16_supported", "_is_amx_tile_supported")


def cpu_has_native_bf16() -> bool:
    """True where the CPU computes bf16 natively (AVX-512 BF16 or AMX tiles), as torch's CPU probes say.

    The probes are private torch helpers; a torch without them counts as no native bf16 (float32 is
    never the slow choice)."""
    return any(bool(getattr(th.cpu, name, lambda: False)()) for name in NATIVE_BF16_PROBES)


@dataclass
class BCConfig:
    enabled: bool = True
    iterations: int = 6
    steps_per_iter: int = 12000
    beta0: float = 1.0
    beta_decay: float = 0.5
    updates_per_iter: int = 600
    first_updates: int | None = None  # updates after iteration 0 (default updates_per_iter)
    batch_size: int = 256
    lr: float = 3e-4
    lr_final: float | None = None  # learning rate of the last iteration (geometric decay from lr; None: constant)
    max_grad_norm: float = 1.0
    vf_coef: float = 0.05
    label_clip: float = 0.02
    gamma: float = 0.99
    max_frames: int = 300000
    stationary_keep: float = 0.2  # share of stationary (< 0.1 m/s) expert-braking frames kept
    blocked_s: float = 60.0  # blocked terminal during collection
    expert: str = "autopilot"
    expert_config: dict = field(default_factory=lambda: {"max_speed": 6.0})
    expert_sees_bev: bool = False  # the expert reacts only to actors inside the student's BEV (perception_box)
    policy_deterministic: bool = True
    seed: int = 0
    # minibatch sampling weights (DAgger's informative frames are rare: most ticks are cruising)
    brake_weight: float = 1.0  # frames where the expert brakes (acc < -0.2) while moving (> 1 m/s)
    failure_weight: float = 1.0  # frames of a policy-driven episode within failure_window_s of its failure
    failure_window_s: float = 3.0
    conflict_weight: float = 1.0  # frames whose binding constraint is a forecast conflict (expert.debug reason)
    start_weight: float = 1.0  # frames where the ego stands (< START_SPEED_MS) and the label is "go" (acc > 0)
    turn_weight: float = 1.0  # frames whose steer label is at least turn_steer in magnitude (turning)
    turn_steer: float = 0.3
    conflict_keep: float | None = None  # share of stationary conflict frames kept (None: stationary_keep)
    conflict_reasons: tuple[str, ...] = CONFLICT_REASONS  # which conflict reasons count (a subset of them)
    brake_lead_s: float = 0.0  # acc label = min of the expert's labels over the next brake_lead_s (0: as labelled)
    label_median_ticks: int = 1  # running median of the acc labels over this many ticks (odd; 1: as labelled)
    post_collision_s: float = 0.0  # policy episodes drive on this long after a collision (expert-labelled; 0: stop)
    ema_decay: float = 0.0  # > 0: the policy each iteration saves and drives is this EMA of the updates' weights (0: off)
    # consolidation after the last iteration: this many updates on the final aggregate, no collection, at a
    # rate falling (cosine) from the last iteration's to anneal_lr_final; saved as bc/anneal.zip (0: off)
    anneal_updates: int = 0
    anneal_lr_final: float = 1e-5
    # compute: threads for the updates (0: leave torch's setting) and bf16 autocast of the network
    # (the loss and the Beta head stay float32). CPUs with AMX / AVX-512 BF16 run it ~1.5x faster than
    # float32; without them torch emulates bf16 and an update is ~9x slower (AVX2-only EPYC: 8.8 s vs
    # 0.93 s, perf/bench_teacher_update.py), so "auto" turns it on only where the CPU has them
    torch_threads: int = 0
    autocast_bf16: bool | str = False  # True / False / "auto"

    @classmethod
    def from_dict(cls, d: dict | None) -> "BCConfig":
        return cls(**checked_fields("bc", d, cls))

    def __post_init__(self) -> None:
        for name in ("brake_lead_s", "post_collision_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and np.isfinite(v) and v >= 0.0):
                raise ValueError(f"bc.{name}: expected a finite number >= 0 (seconds), got {v!r}")
        for name in ("stationary_keep", "conflict_keep"):
            v = getattr(self, name)
            if v is not None and not (isinstance(v, (int, float)) and 0.0 <= v <= 1.0):
                raise ValueError(f"bc.{name}: expected a share in [0, 1], got {v!r}")
        for name in ("conflict_weight", "start_weight", "turn_weight"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) and v > 0.0):
                raise ValueError(f"bc.{name}: expected a finite number > 0, got {v!r}")
        reasons = self.conflict_reasons
        if not isinstance(reasons, (list, tuple)) or not all(r in CONFLICT_REASONS for r in reasons):
            raise ValueError(f"bc.conflict_reasons: expected a list of {', '.join(CONFLICT_REASONS)}, got {reasons!r}")
        self.conflict_reasons = tuple(reasons)
        n = self.anneal_updates
        if not (isinstance(n, int) and not isinstance(n, bool) and n >= 0):
            raise ValueError(f"bc.anneal_updates: expected an integer >= 0 (0: off), got {n!r}")
        a = self.anneal_lr_final
        if not (isinstance(a, (int, float)) and not isinstance(a, bool) and np.isfinite(a) and a > 0.0):
            raise ValueError(f"bc.anneal_lr_final: expected a finite learning rate > 0, got {a!r}")
        if n > 0 and self.ema_decay > 0.0:
            raise ValueError(f"bc.anneal_updates: {n} with bc.ema_decay {self.ema_decay!r}: the anneal steps the "
                             "policy's own weights, so it does not combine with an EMA; turn one of them off")
        d = self.ema_decay
        if not (isinstance(d, (int, float)) and not isinstance(d, bool) and 0.0 <= d < 1.0):
            raise ValueError(f"bc.ema_decay: expected a number in [0, 1) (0: off), got {d!r}")
        t = self.turn_steer
        if not (isinstance(t, (int, float)) and not isinstance(t, bool) and 0.0 < t <= 1.0):
            raise ValueError(f"bc.turn_steer: expected a steer magnitude in (0, 1], got {t!r}")
        m = self.label_median_ticks
        if not (isinstance(m, int) and not isinstance(m, bool) and m >= 1 and m % 2 == 1):
            raise ValueError(f"bc.label_median_ticks: expected an odd integer >= 1 (ticks), got {m!r}")
        if self.autocast_bf16 not in (True, False, "auto"):
            raise ValueError(f"bc.autocast_bf16: expected true, false or \"auto\", got {self.autocast_bf16!r}")

    def use_bf16(self) -> bool:
        """Whether the updates run under bf16 autocast (``"auto"``: the CPU has native bf16 arithmetic)."""
        if self.autocast_bf16 == "auto":
            return cpu_has_native_bf16()
        return bool(self.autocast_bf16)

    def as_dict(self) -> dict:
        return asdict(self)


class FrameStore:
    """Compressed BEV frames + states + labels + returns, sampled in minibatches."""

    def __init__(self, bev_shape: tuple[int, ...]) -> None:
        self.bev_shape = tuple(int(v) for v in bev_shape)
        self.bevs: list[bytes] = []
        self.states: list[np.ndarray] = []
        self.labels: list[np.ndarray] = []
        self.returns: list[float] = []
        self.by_expert: list[bool] = []
        self.weights: list[float] = []

    def __len__(self) -> int:
        return len(self.bevs)

    def add(self, bevs, states, labels, returns, by_expert: bool, weights=None) -> None:
        n = len(bevs)
        w = np.ones(n) if weights is None else np.asarray(weights, np.float64).reshape(-1)
        if len(w) != n:
            raise ValueError(f"FrameStore.add: {n} frames but {len(w)} weights")
        for b in bevs:
            self.bevs.append(zlib.compress(np.ascontiguousarray(b, np.uint8).tobytes(), 3))
        self.states.extend(np.asarray(states, np.float32))
        self.labels.extend(np.asarray(labels, np.float32))
        self.returns.extend(float(r) for r in returns)
        self.by_expert.extend([bool(by_expert)] * n)
        self.weights.extend(float(v) for v in w)

    def sampler(self, rng: np.random.Generator) -> Callable[[int], np.ndarray]:
        """Indices drawn with probability ∝ weight (uniform when all weights are equal)."""
        cw = np.cumsum(np.asarray(self.weights, np.float64))
        total = float(cw[-1])
        return lambda k: np.minimum(np.searchsorted(cw, rng.random(k) * total, side="right"), len(cw) - 1)

    def trim(self, max_frames: int) -> None:
        extra = len(self) - int(max_frames)
        if extra > 0:
            for name in ("bevs", "states", "labels", "returns", "by_expert", "weights"):
                setattr(self, name, getattr(self, name)[extra:])

    def batch(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        bev = np.stack([np.frombuffer(zlib.decompress(self.bevs[i]), np.uint8).reshape(self.bev_shape) for i in idx])
        st = np.stack([self.states[i] for i in idx])
        lab = np.stack([self.labels[i] for i in idx])
        ret = np.array([self.returns[i] for i in idx], np.float32)
        return bev, st, lab, ret

    def save(self, path: str | Path) -> None:
        lens = np.array([len(b) for b in self.bevs], np.int64)
        blob = np.frombuffer(b"".join(self.bevs), np.uint8) if self.bevs else np.zeros(0, np.uint8)
        tmp = Path(str(path) + ".tmp.npz")
        np.savez(tmp, blob=blob, lens=lens, states=np.asarray(self.states, np.float32).reshape(-1, 6),
                 labels=np.asarray(self.labels, np.float32).reshape(-1, 2), returns=np.asarray(self.returns, np.float32),
                 by_expert=np.asarray(self.by_expert, bool), weights=np.asarray(self.weights, np.float32),
                 bev_shape=np.asarray(self.bev_shape))
        tmp.replace(path)

    @classmethod
    def load(cls, path: str | Path) -> "FrameStore":
        z = np.load(path)
        fs = cls(tuple(int(v) for v in z["bev_shape"]))
        blob, lens = z["blob"].tobytes(), z["lens"]
        off = np.concatenate([[0], np.cumsum(lens)])
        fs.bevs = [blob[off[i] : off[i + 1]] for i in range(len(lens))]
        fs.states = list(z["states"])
        fs.labels = list(z["labels"])
        fs.returns = [float(r) for r in z["returns"]]
        fs.by_expert = [bool(b) for b in z["by_expert"]]
        fs.weights = [float(w) for w in z["weights"]] if "weights" in z else [1.0] * len(fs.bevs)
        return fs


def _discounted(rewards: list[float], gamma: float) -> np.ndarray:
    out = np.zeros(len(rewards), np.float32)
    g = 0.0
    for i in range(len(rewards) - 1, -1, -1):
        g = rewards[i] + gamma * g
        out[i] = g
    return out


def lead_brakes(acc: np.ndarray, n: int) -> np.ndarray:
    """``out[t] = min(acc[t : t + n + 1])``: each label takes the hardest braking of the next ``n`` ticks
    (the window is cut at the episode's end)."""
    acc = np.asarray(acc, np.float32)
    if n <= 0 or len(acc) == 0:
        return acc.copy()
    padded = np.concatenate([acc, np.full(n, np.inf, np.float32)])
    return np.lib.stride_tricks.sliding_window_view(padded, n + 1).min(axis=1)


def median_labels(acc: np.ndarray, n: int) -> np.ndarray:
    """Running median over ``n`` ticks (odd), centred, the episode's first / last label repeated at its
    ends: runs shorter than ``(n + 1) // 2`` ticks between longer ones are removed, steps are kept."""
    acc = np.asarray(acc, np.float32)
    if n <= 1 or len(acc) == 0:
        return acc.copy()
    h = n // 2
    padded = np.concatenate([np.full(h, acc[0]), acc, np.full(h, acc[-1])]).astype(np.float32)
    return np.median(np.lib.stride_tricks.sliding_window_view(padded, n), axis=1).astype(np.float32)


def collect(env, policy, expert_factory: Callable[[], Any], n_steps: int, beta: float, cfg: BCConfig,
            rng: np.random.Generator, store: FrameStore, log: Callable[[str], None] = print,
            seed: int | None = None) -> dict:
    """Drive ``n_steps`` ticks (episodes by the expert with probability ``beta``), label with the expert.

    ``seed`` seeds the env's first reset (its later resets draw from the env's own RNG). The returned
    ``blocked_hold`` counts, over the last ``blocked_s`` of each policy episode that ended blocked, the
    expert's ticks by what it did: ``"go"`` (it asked to drive on) or the binding reason of its hold."""
    from tt_agents.sensor_interface import global_plans

    expert = expert_factory()
    stats = {"episodes": 0, "expert_episodes": 0, "reasons": {}, "completion": [], "frames": 0, "ticks": 0,
             "post_collision_ticks": 0, "conflict_frames": 0, "blocked_hold": {}}
    steps = 0
    cap = n_steps + 2000  # the last episode may overrun n_steps by this much
    while steps < n_steps:
        obs, info = env.reset(seed=seed if steps == 0 else None)
        world = env.world
        expert.set_world(world)
        expert.set_global_plan(*global_plans(world))
        by_expert = bool(rng.random() < beta)
        ep = {"bev": [], "state": [], "label": [], "keep": [], "speed": [], "conflict": [], "why": []}
        rewards: list[float] = []
        n_post = int(round(cfg.post_collision_s / float(world.dt)))
        fail_at: int | None = None  # frames up to the collision of a policy episode that drives on
        post_left = 0
        while True:
            c = expert.run_step({}, float(world.time))
            label = control_to_acc(c.throttle, c.steer, c.brake)
            if by_expert:
                action = np.array(label, np.float32)
            else:
                action, _ = policy.predict(obs, deterministic=cfg.policy_deterministic)
            why = str((getattr(expert, "debug", None) or {}).get("reason"))
            conflict = why in cfg.conflict_reasons
            stationary = float(world.ego.speed) < 0.1 and label[0] < 0
            share = cfg.conflict_keep if conflict and cfg.conflict_keep is not None else cfg.stationary_keep
            keep = (not stationary) or rng.random() < share
            ep["bev"].append(obs["bev"])
            ep["state"].append(obs["state"])
            ep["label"].append(label)
            ep["keep"].append(keep)
            ep["speed"].append(float(world.ego.speed))
            ep["conflict"].append(conflict)
            ep["why"].append(why if label[0] <= 0.0 else "go")
            obs, r, te, tr, info_now = env.step(action)
            steps += 1
            if fail_at is not None:  # after the collision: drive on until the window or the route ends
                post_left -= 1
                ev = info_now["events"]
                if post_left <= 0 or ev.route_completed or info_now.get("timeout") or info_now.get("deviated") \
                        or steps >= cap:
                    break
                continue
            info = info_now
            rewards.append(float(r))
            if te or tr or steps >= cap:
                if te and not by_expert and n_post > 0 and info.get("reason") == "collision":
                    fail_at, post_left = len(ep["bev"]), n_post
                    continue
                break
        n_pre = len(rewards)
        # the Roach MDP ends at the failure: frames driven on after a collision have return 0
        ret = np.concatenate([_discounted(rewards, cfg.gamma), np.zeros(len(ep["bev"]) - n_pre)])
        k = np.nonzero(ep["keep"])[0]
        labels = np.asarray(ep["label"], np.float32).reshape(-1, 2)
        labels[:, 0] = median_labels(labels[:, 0], cfg.label_median_ticks)
        labels[:, 0] = lead_brakes(labels[:, 0], int(round(cfg.brake_lead_s / float(world.dt))))
        speed = np.asarray(ep["speed"])
        brake = (labels[:, 0] < -0.2) & (speed > 1.0)
        weights = np.where(brake, float(cfg.brake_weight), 1.0)
        conflicts = np.asarray(ep["conflict"], bool)
        start = (labels[:, 0] > 0.0) & (speed < START_SPEED_MS)
        turn = np.abs(labels[:, 1]) >= float(cfg.turn_steer)
        for mask, w in ((conflicts, cfg.conflict_weight), (start, cfg.start_weight), (turn, cfg.turn_weight)):
            weights[mask] = np.maximum(weights[mask], float(w))  # the larger weight, not the product
        reason = info.get("reason") or "cut"
        if not by_expert and (fail_at is not None or (te and reason in FAILURE_REASONS)):
            n_win = int(round(cfg.failure_window_s / float(world.dt)))
            weights[max(n_pre - n_win, 0):] *= float(cfg.failure_weight)  # the run-up and any drive-on
        store.add([ep["bev"][i] for i in k], [ep["state"][i] for i in k], list(labels[k]), ret[k], by_expert,
                  weights[k])
        stats["episodes"] += 1
        stats["expert_episodes"] += int(by_expert)
        stats["reasons"][reason] = stats["reasons"].get(reason, 0) + 1
        stats["completion"].append(float(info.get("route_completion", 0.0)))
        stats["frames"] += len(k)
        stats["conflict_frames"] += int(conflicts[k].sum())
        stats["post_collision_ticks"] += len(ep["bev"]) - n_pre
        if reason == "blocked" and not by_expert:
            # what the expert did while the policy stood until the cut ("go": it asked to drive on)
            n_tail = int(round(cfg.blocked_s / float(world.dt)))
            for why in ep["why"][-n_tail:]:
                stats["blocked_hold"][why] = stats["blocked_hold"].get(why, 0) + 1
    stats["ticks"] = steps
    stats["completion"] = float(np.mean(stats["completion"])) if stats["completion"] else 0.0
    return stats


def bc_update(policy, optimizer, bev: np.ndarray, state: np.ndarray, label: np.ndarray, ret: np.ndarray,
              cfg: BCConfig) -> dict[str, float]:
    """One Adam step of Beta NLL (+ value MSE on detached features)."""
    policy.set_training_mode(True)
    obs = {"bev": th.as_tensor(bev), "state": th.as_tensor(state)}
    with th.autocast("cpu", dtype=th.bfloat16, enabled=cfg.use_bf16()):
        features = policy.extract_features(obs)
        latent_pi = policy.mlp_extractor.forward_actor(features)
        latent_vf = policy.mlp_extractor.forward_critic(features.detach())
    latent_pi, latent_vf = latent_pi.float(), latent_vf.float()
    dist = policy._get_action_dist_from_latent(latent_pi)
    c = float(cfg.label_clip)
    target = th.as_tensor(np.clip(label, -1.0 + 2 * c, 1.0 - 2 * c), dtype=th.float32)
    nll = -dist.log_prob(target).mean()
    value = policy.value_net(latent_vf).squeeze(-1)
    vf = th.nn.functional.mse_loss(value, th.as_tensor(ret))
    loss = nll + cfg.vf_coef * vf
    optimizer.zero_grad()
    loss.backward()
    th.nn.utils.clip_grad_norm_(policy.parameters(), cfg.max_grad_norm)
    optimizer.step()
    with th.no_grad():
        mode = dist.mode()
        l1 = (mode - th.as_tensor(label)).abs().mean(0)
    return {"nll": float(nll.detach()), "vf_mse": float(vf.detach()), "l1_acc": float(l1[0]), "l1_steer": float(l1[1])}


def ema_update(ema: dict[str, th.Tensor], current: dict[str, th.Tensor], decay: float) -> None:
    """``ema ← decay · ema + (1 − decay) · current`` for the floating-point entries (others are copied)."""
    with th.no_grad():
        for key, v in current.items():
            if v.is_floating_point():
                ema[key].mul_(decay).add_(v.detach(), alpha=1.0 - decay)
            else:
                ema[key].copy_(v)


def _copy_state(module: th.nn.Module) -> dict[str, th.Tensor]:
    return {name: v.detach().clone() for name, v in module.state_dict().items()}


def _torch_bytes(obj: Any) -> bytes:
    import io

    buf = io.BytesIO()
    th.save(obj, buf)
    return buf.getvalue()


def expert_config_of(cfg: BCConfig, env) -> dict:
    """The expert's config: ``bc.expert_config``, plus the BEV's field of view when ``expert_sees_bev``."""
    out = dict(cfg.expert_config)
    if cfg.expert_sees_bev:
        if "perception_box" in out:
            raise ValueError("bc.expert_sees_bev: true sets the expert's perception_box from the BEV; "
                             f"bc.expert_config also gives one ({out['perception_box']!r})")
        out["perception_box"] = list(env.bev_spec.field_of_view_m())
    return out


def iteration_lr(cfg: BCConfig, k: int) -> float:
    """Adam's rate in iteration ``k``: ``lr`` decayed geometrically to ``lr_final`` at the last iteration.

    Later iterations add a small share of new frames to a large aggregate; a constant rate keeps
    moving the policy as much as in the first ones, which showed as ±30 DS swings between iterations.
    """
    if cfg.lr_final is None or cfg.iterations <= 1:
        return float(cfg.lr)
    frac = min(max(k / (cfg.iterations - 1), 0.0), 1.0)
    return float(cfg.lr) * (float(cfg.lr_final) / float(cfg.lr)) ** frac


def _load_policy(policy, path: Path, state_path: Path) -> None:
    """``policy`` ← the policy weights of the SB3 zip ``path``, which ``state_path`` says a resume needs."""
    from stable_baselines3.common.save_util import load_from_zip_file

    if not path.is_file():
        raise FileNotFoundError(f"{state_path}: the resume needs {path}, which is missing")
    _d, params, _ = load_from_zip_file(str(path), device="cpu", print_system_info=False)
    policy.load_state_dict(params["policy"])


def run_dagger(model, env, cfg: BCConfig, out_dir: str | Path, *, log: Callable[[str], None] = print,
               after_iteration: Callable[[int, Any], None] | None = None,
               out_of_time: Callable[[float], bool] | None = None,
               after_anneal: Callable[[Path, Any], dict] | None = None) -> dict:
    """DAgger warm start of ``model.policy`` (see the module docstring); resumable from ``OUT/bc``.

    ``out_of_time(estimate_s)`` is asked before each iteration with the previous iteration's wall time
    plus the anneal's estimate (:func:`anneal_estimate_s`); when it answers True the iterations stop there
    (``state["stopped"] = "time_budget"``). Then, with ``bc.anneal_updates``, the anneal runs (once, unless
    its own estimate overruns) and writes ``OUT/bc/anneal.zip``; ``after_anneal(path, model)`` adds to its record.
    A resume after the anneal loads ``anneal.zip`` into the policy and returns: the warm start is over.
    """
    from tt_agents.registry import load_agent

    out = Path(out_dir) / "bc"
    out.mkdir(parents=True, exist_ok=True)
    state_path = out / "state.json"
    state = json.loads(state_path.read_text()) if state_path.exists() else {"done_iterations": 0, "history": []}
    policy = model.policy
    start = int(state["done_iterations"])
    if "anneal" in state:
        # the warm start ended with its anneal: its policy is the run's BC policy (PPO warm-starts from it),
        # and neither iterations nor the aggregate are needed again
        _load_policy(policy, out / "anneal.zip", state_path)
        log(f"[bc] resumed after the anneal ({out / 'anneal.zip'})")
        return state
    if start > 0:
        _load_policy(policy, out / f"iter_{start - 1}.zip", state_path)
        store = FrameStore.load(out / f"data_{start - 1}.npz")
        log(f"[bc] resumed after iteration {start - 1} ({len(store)} frames)")
    else:
        store = FrameStore(env.observation_space["bev"].shape)
    if start >= cfg.iterations:
        return _anneal(model, store, optimizer_of(policy, cfg), cfg, state, out, log, after_anneal, out_of_time)
    # with ema_decay the policy holds the EMA between iterations (it is saved and drives); ``raw`` holds the
    # weights Adam steps (a resumed run reads them from raw_k.pt; without one it goes on from the EMA)
    raw_path = out / f"raw_{start - 1}.pt"
    raw = None
    if cfg.ema_decay > 0.0:
        raw = th.load(raw_path, weights_only=True) if start > 0 and raw_path.exists() else _copy_state(policy)
    optimizer = optimizer_of(policy, cfg)
    expert_config = expert_config_of(cfg, env)
    expert_factory = lambda: load_agent(cfg.expert, dict(expert_config))  # noqa: E731
    last_s = float(state["history"][-1].get("wall_s", 0.0)) if state["history"] else 0.0
    bf16 = cfg.use_bf16()
    log(f"[bc] updates in {'bf16 autocast' if bf16 else 'float32'} (autocast_bf16={cfg.autocast_bf16!r})")
    for k in range(start, cfg.iterations):
        if out_of_time is not None and out_of_time(last_s + anneal_estimate_s(cfg, state["history"])):
            state["stopped"] = "time_budget"
            log(f"[bc] time budget: stopping before iteration {k} (the last one took {last_s:.0f} s)")
            break
        beta = cfg.beta0 * cfg.beta_decay**k
        lr = iteration_lr(cfg, k)
        for group in optimizer.param_groups:
            group["lr"] = lr
        t0 = time.perf_counter()
        # each iteration's randomness (episodes, expert shares, minibatches) comes from (seed, k) alone, so a
        # resumed run collects what an uninterrupted one does
        rng = np.random.default_rng([cfg.seed, k])
        policy.set_training_mode(False)
        stats = collect(env, model, expert_factory, cfg.steps_per_iter, beta, cfg, rng, store, log,
                        seed=int(rng.integers(2**31)))
        if cfg.ema_decay > 0.0:  # the EMA drove; Adam steps the raw weights
            ema = _copy_state(policy)
            policy.load_state_dict(raw)
        store.trim(cfg.max_frames)
        t1 = time.perf_counter()
        n_up = cfg.first_updates if (k == 0 and cfg.first_updates) else cfg.updates_per_iter
        on_step = (lambda: ema_update(ema, policy.state_dict(), cfg.ema_decay)) if cfg.ema_decay > 0.0 else None
        agg = _updates(policy, optimizer, store, cfg, rng, n_up, log=log, tag=f"iter {k}", on_step=on_step)
        t2 = time.perf_counter()
        rec = {
            "iteration": k,
            "beta": beta,
            "lr": lr,
            "frames": len(store),
            "collect_s": round(t1 - t0, 1),
            "train_s": round(t2 - t1, 1),
            "ticks_per_s": round(stats["ticks"] / max(t1 - t0, 1e-9), 1),
            "updates": n_up,
            "bf16": bf16,
            "episodes": stats["episodes"],
            "expert_episodes": stats["expert_episodes"],
            "reasons": stats["reasons"],
            "post_collision_ticks": stats["post_collision_ticks"],
            "conflict_frames": stats["conflict_frames"],
            "blocked_hold": stats["blocked_hold"],
            "completion": round(stats["completion"], 3),
            **{key: round(float(np.mean(v[-100:])), 4) for key, v in agg.items()},
        }
        if cfg.ema_decay > 0.0:
            raw = _copy_state(policy)
            atomic_write_bytes(out / f"raw_{k}.pt", _torch_bytes(raw))
            policy.load_state_dict(ema)  # saved, evaluated and driven next: the EMA
        model.save(out / f"iter_{k}.zip")
        store.save(out / f"data_{k}.npz")
        if after_iteration is not None:
            rec.update(after_iteration(k, model) or {})
        rec["wall_s"] = last_s = round(time.perf_counter() - t0, 1)
        state["done_iterations"] = k + 1
        state["history"].append(rec)
        state.pop("anneal", None)  # a resumed run that iterates on anneals again after its new last iteration
        atomic_write_bytes(state_path, json.dumps(state, indent=1).encode())
        for prev in (out / f"data_{k - 1}.npz", out / f"raw_{k - 1}.pt"):  # only once the state points past them
            if prev.exists():
                prev.unlink()
        log(f"[bc] iteration {k}: " + json.dumps(rec))
    return _anneal(model, store, optimizer, cfg, state, out, log, after_anneal, out_of_time)


def optimizer_of(policy, cfg: BCConfig) -> th.optim.Optimizer:
    """The DAgger updates' Adam (a resumed run starts a fresh one)."""
    return th.optim.Adam(policy.parameters(), lr=cfg.lr)


def _updates(policy, optimizer, store: FrameStore, cfg: BCConfig, rng: np.random.Generator, n_up: int, *,
             log: Callable[[str], None], tag: str, lr_of: Callable[[int], float] | None = None,
             on_step: Callable[[], None] | None = None) -> dict[str, list[float]]:
    """``n_up`` weighted-minibatch updates on ``store`` (``lr_of(u)``: the rate of update ``u``; None: as set)."""
    agg: dict[str, list[float]] = {}
    draw = store.sampler(rng)
    threads = th.get_num_threads()
    if cfg.torch_threads:
        th.set_num_threads(int(cfg.torch_threads))
    for u in range(n_up):
        if lr_of is not None:
            for group in optimizer.param_groups:
                group["lr"] = lr_of(u)
        m = bc_update(policy, optimizer, *store.batch(draw(cfg.batch_size)), cfg)
        if on_step is not None:
            on_step()
        for key, v in m.items():
            agg.setdefault(key, []).append(v)
        if (u + 1) % 100 == 0:
            log(f"[bc] {tag} update {u + 1}/{n_up} " + " ".join(f"{a}={np.mean(b[-100:]):.3f}" for a, b in agg.items()))
    th.set_num_threads(threads)
    policy.set_training_mode(False)
    return agg


def anneal_lr(lr_start: float, lr_end: float, n: int, u: int) -> float:
    """The anneal's rate at update ``u`` of ``n``: a half cosine from ``lr_start`` (u = 0) to ``lr_end`` (u = n − 1)."""
    frac = u / (n - 1) if n > 1 else 1.0
    return float(lr_end + 0.5 * (lr_start - lr_end) * (1.0 + np.cos(np.pi * frac)))


#: headroom on the anneal's time estimate: resuming run v25 to anneal, its updates took 0.74 s each (the
#: last iteration's 0.57 s) and its evaluation 117 s (83 s): 1008 s against an estimate of 767 s
ANNEAL_TIME_MARGIN = 1.3


def anneal_estimate_s(cfg: BCConfig, history: list[dict]) -> float:
    """Seconds to keep for the anneal, judged by the last iteration in ``history``: its updates at that
    iteration's pace, plus what it spent beyond collecting and updating (saving, the evaluation), times
    :data:`ANNEAL_TIME_MARGIN`."""
    if cfg.anneal_updates <= 0 or not history:
        return 0.0
    rec = history[-1]
    per_update = float(rec["train_s"]) / max(int(rec["updates"]), 1)
    overhead = max(float(rec.get("wall_s", 0.0)) - float(rec["collect_s"]) - float(rec["train_s"]), 0.0)
    return ANNEAL_TIME_MARGIN * (cfg.anneal_updates * per_update + overhead)


def _anneal(model, store: FrameStore, optimizer, cfg: BCConfig, state: dict, out: Path, log: Callable[[str], None],
            after_anneal: Callable[[Path, Any], dict] | None, out_of_time: Callable[[float], bool] | None) -> dict:
    """The consolidation updates after the last iteration (``bc.anneal_updates``); ``state["anneal"]`` records them.

    Why: the iterations' rate decays over ``bc.iterations``, but the time budget stops the loop earlier on
    a slow CPU (run v25: 7 of 14, the last at lr 1.3e-4), so the final iterate still carries the noise of
    its last large steps (teacher_val DS swung 41-73 between iterations). Annealing on the whole aggregate
    settles it on the aggregate's fit, the policy DAgger's guarantee is about.
    """
    n = int(cfg.anneal_updates)
    done = int(state["done_iterations"])
    if n <= 0 or done == 0:
        return state
    if out_of_time is not None and out_of_time(anneal_estimate_s(cfg, state["history"])):
        log(f"[bc] time budget: no anneal ({n} updates) after iteration {done - 1}")
        return state
    policy = model.policy
    lr_start, lr_end = float(state["history"][-1]["lr"]), float(cfg.anneal_lr_final)
    t0 = time.perf_counter()
    rng = np.random.default_rng([cfg.seed, done, 1])  # not an iteration's stream ([seed, k])
    agg = _updates(policy, optimizer, store, cfg, rng, n, log=log, tag="anneal",
                   lr_of=lambda u: anneal_lr(lr_start, lr_end, n, u))
    t1 = time.perf_counter()
    path = out / "anneal.zip"
    model.save(path)
    rec: dict[str, Any] = {"from_iteration": done - 1, "updates": n, "lr_start": lr_start, "lr_end": lr_end,
                           "frames": len(store), "train_s": round(t1 - t0, 1),
                           **{key: round(float(np.mean(v[-100:])), 4) for key, v in agg.items()}}
    if after_anneal is not None:
        rec.update(after_anneal(path, model) or {})
    rec["wall_s"] = round(time.perf_counter() - t0, 1)
    state["anneal"] = rec
    atomic_write_bytes(out / "state.json", json.dumps(state, indent=1).encode())
    log("[bc] anneal: " + json.dumps(rec))
    return state
