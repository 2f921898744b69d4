"""Benchmark of the ray-cast LiDAR (tt_envs.sensors.lidar) in town05 with its default traffic.

Builds a real :class:`tt_envs.world.World` (town05, 120 vehicles, 60 pedestrians, the town's buildings
and poles), drives it with a constant throttle and records the ego pose and the scene boxes at many
ticks, then times ``Lidar.scan`` alone (the boxes are built beforehand; ``boxes_3d`` is timed
separately) at 32 and 64 channels and a few horizontal resolutions.

Run: ``python perf/bench_lidar.py [--scans N] [--ticks N]`` (one core: ``taskset -c 0``); prints ms per
scan (mean / median / p95) and points per scan.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing

from tt_envs.sensors.lidar import Lidar, LidarSpec, boxes_3d
from tt_envs.world import World, WorldConfig


def record_scenes(ticks: int, every: int, seed: int) -> tuple[list, World]:
    world = World(WorldConfig(town="town05", vehicles=120, pedestrians=60))
    world.reset(seed=seed)
    scenes = []
    for k in range(ticks):
        world.step(0.5, 0.0, 0.0)
        if world.last_events.collisions or k % 200 == 199:
            world.reset(seed=seed + k + 1)
        if k % every == 0:
            e = world.ego
            scenes.append(((e.x, e.y, e.yaw), boxes_3d(world)))
    return scenes, world


def bench(spec: LidarSpec, scenes: list, scans: int) -> dict:
    lidar = Lidar(spec)
    for pose, b in scenes[:10]:  # warm-up
        lidar.scan(pose, b)
    times = np.empty(scans)
    counts = np.empty(scans)
    for i in range(scans):
        pose, b = scenes[i % len(scenes)]
        t = time.perf_counter()
        _, n = lidar.scan(pose, b)
        times[i] = time.perf_counter() - t
        counts[i] = n
    ms = times * 1e3
    return {"mean": ms.mean(), "median": float(np.median(ms)), "p95": float(np.percentile(ms, 95)),
            "points": counts.mean()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scans", type=int, default=400)
    ap.add_argument("--ticks", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    t = time.perf_counter()
    scenes, world = record_scenes(args.ticks, every=5, seed=args.seed)
    print(f"recorded {len(scenes)} scenes from town05 in {time.perf_counter() - t:.1f} s; "
          f"boxes per scene {len(scenes[0][1])} ({world.fleet.n} vehicles, {world.crowd.n} pedestrians, "
          f"{len(world.cmap.buildings)} buildings, {len(world.cmap.poles)} poles)")
    t = time.perf_counter()
    for _ in range(200):
        boxes_3d(world)
    print(f"boxes_3d(world): {(time.perf_counter() - t) / 200 * 1e3:.3f} ms")
    for channels in (32, 64):
        for hres in (512, 1024, 2048):
            r = bench(LidarSpec(channels=channels, horizontal_resolution=hres), scenes, args.scans)
            print(f"channels {channels:2d} x {hres:4d}: mean {r['mean']:.2f} ms  median {r['median']:.2f} ms  "
                  f"p95 {r['p95']:.2f} ms  ({1e3 / r['mean']:.0f} scans/s)  {r['points']:.0f} points/scan")


if __name__ == "__main__":
    main()
