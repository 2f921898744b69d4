"""One DAgger collection: drive the training env, label every tick with the expert, add the frames.

Each episode is driven by the expert with probability ``beta``, else by the current policy (Beta mode);
**every** frame is labelled with the expert's (acc, steer), so the aggregate covers the states the
policy itself reaches. Standstill braking frames are thinned to ``bc.stationary_keep`` (a stop is
10-20 s of identical frames). The expert is built and fed as :mod:`teacher.tools.diagnose` does:
``run_step({}, t)`` on the same world each tick.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from teacher.config import BCConfig
from teacher.dagger.labels import discounted, frame_weights, median_labels
from teacher.dagger.store import FrameStore
from teacher.env import FAILURE_REASONS
from tt_envs.controls import control_to_acc
from tt_leaderboard.sensor_interface import global_plans

__all__ = ["collect"]


def collect(env, policy, expert_factory: Callable[[], Any], n_steps: int, beta: float, cfg: BCConfig,
            rng: np.random.Generator, store: FrameStore, log: Callable[[str], None] = print,
            seed: int | None = None, on_tick: Callable[[int], None] | None = None) -> dict:
    """Drive ``n_steps`` ticks (episodes by the expert with probability ``beta``), label with the expert.

    ``seed`` seeds the env's first reset (its later resets draw from the env's own RNG);
    ``on_tick(ticks_so_far)`` runs after every tick (progress; it must not touch the env). The returned
    ``blocked_hold`` counts, over the last ``blocked_s`` of each policy episode that ended blocked, the
    expert's ticks by what it did: ``"go"`` (it asked to drive on) or the binding reason of its hold."""
    expert = expert_factory()
    stats = {"episodes": 0, "expert_episodes": 0, "reasons": {}, "completion": [], "frames": 0, "ticks": 0,
             "blocked_hold": {}}
    steps = 0
    cap = n_steps + 2000  # the last episode may overrun n_steps by this much
    while steps < n_steps:
        obs, info = env.reset(seed=seed if steps == 0 else None)
        world = env.world
        expert.set_world(world)
        expert.set_global_plan(*global_plans(world))
        by_expert = bool(rng.random() < beta)
        ep: dict[str, list] = {"bev": [], "state": [], "label": [], "keep": [], "speed": [], "why": []}
        rewards: list[float] = []
        while True:
            c = expert.run_step({}, float(world.time))
            label = control_to_acc(c.throttle, c.steer, c.brake)
            if by_expert:
                action = np.array(label, np.float32)
            else:
                action, _ = policy.predict(obs, deterministic=cfg.policy_deterministic)
            why = str((getattr(expert, "debug", None) or {}).get("reason"))
            stationary = float(world.ego.speed) < 0.1 and label[0] < 0
            keep = (not stationary) or rng.random() < cfg.stationary_keep
            ep["bev"].append(obs["bev"])
            ep["state"].append(obs["state"])
            ep["label"].append(label)
            ep["keep"].append(keep)
            ep["speed"].append(float(world.ego.speed))
            ep["why"].append(why if label[0] <= 0.0 else "go")
            obs, r, te, tr, info = env.step(action)
            steps += 1
            if on_tick is not None:
                on_tick(steps)
            rewards.append(float(r))
            if te or tr or steps >= cap:
                break
        ret = discounted(rewards, cfg.gamma)
        k = np.nonzero(ep["keep"])[0]
        labels = np.asarray(ep["label"], np.float32).reshape(-1, 2)
        labels[:, 0] = median_labels(labels[:, 0], cfg.label_median_ticks)
        reason = info.get("reason") or "cut"
        weights = frame_weights(labels, np.asarray(ep["speed"]), cfg, dt=float(world.dt),
                                failed_policy_episode=not by_expert and te and reason in FAILURE_REASONS)
        store.add([ep["bev"][i] for i in k], weights[k], states=[ep["state"][i] for i in k], labels=labels[k],
                  returns=ret[k], by_expert=[by_expert] * len(k))
        stats["episodes"] += 1
        stats["expert_episodes"] += int(by_expert)
        stats["reasons"][reason] = stats["reasons"].get(reason, 0) + 1
        stats["completion"].append(float(info.get("route_completion", 0.0)))
        stats["frames"] += len(k)
        if reason == "blocked" and not by_expert:
            # what the expert did while the policy stood until the cut ("go": it asked to drive on)
            n_tail = int(round(cfg.blocked_s / float(world.dt)))
            for why in ep["why"][-n_tail:]:
                stats["blocked_hold"][why] = stats["blocked_hold"].get(why, 0) + 1
    stats["ticks"] = steps
    stats["completion"] = float(np.mean(stats["completion"])) if stats["completion"] else 0.0
    return stats
