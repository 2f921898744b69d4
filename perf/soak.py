"""Soak: drive ``ThinkTwice-Privileged-v0`` for many ticks across many resets and print the resident
memory at the start and the end (a leak shows as RSS growing with the tick count).

    python perf/soak.py --ticks 200000 --town town05
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import tt_envs  # noqa: F401  (registers the envs)


def rss_mib() -> float:
    """Current resident set size of this process (VmRSS), MiB."""
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=200_000)
    ap.add_argument("--town", default="town05")
    ap.add_argument("--episode-ticks", type=int, default=500, help="reset after this many ticks")
    a = ap.parse_args()
    env = gym.make("ThinkTwice-Privileged-v0", town=a.town)
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    for _ in range(200):  # warm caches before the first reading
        env.step(env.action_space.sample())
    start = rss_mib()
    t0 = time.perf_counter()
    ticks, episodes, k = 0, 1, 0
    readings = []
    while ticks < a.ticks:
        _, _, term, trunc, _ = env.step(np.array([rng.uniform(0.3, 1.0), rng.uniform(-0.3, 0.3), 0.0], np.float32))
        ticks += 1
        k += 1
        if term or trunc or k >= a.episode_ticks:
            env.reset(seed=episodes)
            episodes += 1
            k = 0
        if ticks % (a.ticks // 10 or 1) == 0:
            readings.append(round(rss_mib(), 1))
    wall = time.perf_counter() - t0
    print(f"town {a.town}: {ticks} ticks, {episodes} episodes, {ticks / wall:.0f} ticks/s")
    print(f"RSS start {start:.1f} MiB, end {rss_mib():.1f} MiB; every tenth of the run: {readings}")


if __name__ == "__main__":
    main()
