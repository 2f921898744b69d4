"""Simulation-core throughput: ThinkTwice-Privileged-v0 in town05 vs highway-env's intersection-v0.

Prints ticks/s of both (one process, one core: run under ``taskset -c 0`` to pin), the actor
counts, the ratio, and the reset time after the first reset. highway-env is configured at 10 Hz
simulation / 10 Hz policy with its default observation, like our default tick.

    python perf/bench_core.py [--ticks 2000] [--town gen:3 --vehicles 120 --pedestrians 60]

``--vehicles`` / ``--pedestrians`` set the traffic (default: the town's density), so that another
town is compared with town05 at town05's actor count.
"""

from __future__ import annotations

import argparse
import os
import time

import gymnasium as gym
import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")


def bench_ours(ticks: int, town: str, traffic: dict) -> dict:
    import tt_envs  # noqa: F401  (registers the envs)

    env = gym.make("ThinkTwice-Privileged-v0", town=town, **traffic)
    t = time.perf_counter()
    env.reset(seed=0)
    first_reset = time.perf_counter() - t
    resets = []
    for k in range(5):
        t = time.perf_counter()
        env.reset(seed=k + 1)
        resets.append(time.perf_counter() - t)
    world = env.unwrapped.world
    rng = np.random.default_rng(0)
    t = time.perf_counter()
    for _ in range(ticks):
        # a plausible driver: mostly throttle with small steering noise
        obs, _r, term, trunc, _i = env.step(np.array([0.4, rng.normal(0, 0.05), 0.0], np.float32))
        if term or trunc:
            env.reset()
    wall = time.perf_counter() - t
    return {
        "ticks_per_s": ticks / wall,
        "actors": world.fleet.n + world.crowd.n + 1,
        "vehicles": world.fleet.n,
        "pedestrians": world.crowd.n,
        "first_reset_ms": first_reset * 1e3,
        "reset_ms": float(np.median(resets)) * 1e3,
    }


def bench_highway_env(ticks: int) -> dict:
    import highway_env  # noqa: F401

    env = gym.make("intersection-v0", config={"simulation_frequency": 10, "policy_frequency": 10})
    env.reset(seed=0)
    steps = 0
    counts = []
    t = time.perf_counter()
    while steps < ticks:
        _o, _r, term, trunc, _i = env.step(env.action_space.sample())
        steps += 1
        counts.append(len(env.unwrapped.road.vehicles))
        if term or trunc:
            env.reset()
    wall = time.perf_counter() - t
    return {"ticks_per_s": steps / wall, "actors": float(np.mean(counts)), "actors_max": max(counts)}


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--town", default="town05")
    p.add_argument("--vehicles", type=int, default=None, help="background vehicles (default: the town's density)")
    p.add_argument("--pedestrians", type=int, default=None, help="pedestrians (default: the town's density)")
    a = p.parse_args()
    traffic = {k: getattr(a, k) for k in ("vehicles", "pedestrians") if getattr(a, k) is not None}
    ours = bench_ours(a.ticks, a.town, traffic)
    hw = bench_highway_env(max(a.ticks // 4, 200))
    print(f"ThinkTwice-Privileged-v0 ({a.town}): {ours['ticks_per_s']:.0f} ticks/s with {ours['actors']} actors "
          f"({ours['vehicles']} vehicles, {ours['pedestrians']} pedestrians, ego)")
    print(f"  first reset {ours['first_reset_ms']:.1f} ms (town compiled and cached), later resets {ours['reset_ms']:.1f} ms")
    print(f"highway-env intersection-v0 (10 Hz sim / 10 Hz policy): {hw['ticks_per_s']:.0f} ticks/s with "
          f"{hw['actors']:.1f} actors on average (max {hw['actors_max']})")
    print(f"ratio: {ours['ticks_per_s'] / hw['ticks_per_s']:.1f}x ticks/s, {ours['actors'] / max(hw['actors'], 1):.1f}x actors")


if __name__ == "__main__":
    main()
