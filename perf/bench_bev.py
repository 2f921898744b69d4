"""Benchmark of the privileged BEV renderer (tt_envs.sensors.bev).

Synthetic 2000 m x 2000 m town (road grid every 100 m, solid and broken markings) rasterised at 5 px/m;
per render: 120 vehicles and 60 pedestrians scattered within 60 m of the ego plus 300 vehicles far away,
in each of the 4 history slots, 40 stop-line segments, one stop sign, an 80-point route.

Run: ``python perf/bench_bev.py [--renders N] [--cv2-threads 1]``; prints ms per render.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing

from tt_envs.sensors.bev import BevConfig, BevRenderer, colorize, rasterize_static_layers

TOWN_M = 2000.0
BLOCK_M = 100.0
ROAD_HALF_M = 7.0


def synthetic_town(ppm: float = 5.0):
    polys, solid, broken = [], [], []
    for k in np.arange(BLOCK_M / 2, TOWN_M, BLOCK_M):
        polys.append(np.array([[0, k - ROAD_HALF_M], [TOWN_M, k - ROAD_HALF_M],
                               [TOWN_M, k + ROAD_HALF_M], [0, k + ROAD_HALF_M]]))
        polys.append(np.array([[k - ROAD_HALF_M, 0], [k + ROAD_HALF_M, 0],
                               [k + ROAD_HALF_M, TOWN_M], [k - ROAD_HALF_M, TOWN_M]]))
        for off in (-ROAD_HALF_M, ROAD_HALF_M):
            solid.append(np.array([[0, k + off], [TOWN_M, k + off]]))
            solid.append(np.array([[k + off, 0], [k + off, TOWN_M]]))
        for off in (-3.5, 3.5):
            broken.append(np.array([[0, k + off], [TOWN_M, k + off]]))
            broken.append(np.array([[k + off, 0], [k + off, TOWN_M]]))
        solid.append(np.array([[0, k], [TOWN_M, k]]))
        solid.append(np.array([[k, 0], [k, TOWN_M]]))
    return rasterize_static_layers(polys, solid, broken, (0.0, 0.0, TOWN_M, TOWN_M), ppm)


def boxes(rng, center, n, radius_min, radius_max, length, width, near=False):
    # uniform over the annulus area (``near``: uniform in radius, i.e. crowded around the ego)
    if near:
        r = rng.uniform(radius_min, radius_max, n)
    else:
        r = np.sqrt(rng.uniform(radius_min**2, radius_max**2, n))
    a = rng.uniform(-math.pi, math.pi, n)
    out = np.empty((n, 5))
    out[:, 0] = center[0] + r * np.cos(a)
    out[:, 1] = center[1] + r * np.sin(a)
    out[:, 2] = rng.uniform(-math.pi, math.pi, n)
    out[:, 3] = length
    out[:, 4] = width
    return out


def scene(rng, near=False):
    ego = rng.uniform(300, TOWN_M - 300, 2)
    yaw = float(rng.uniform(-math.pi, math.pi))
    fwd = np.array([math.cos(yaw), math.sin(yaw)])
    veh_now = np.concatenate([boxes(rng, ego, 120, 3, 60, 4.6, 2.0, near),
                              boxes(rng, ego, 300, 150, 900, 4.6, 2.0)])
    ped_now = boxes(rng, ego, 60, 2, 60, 0.5, 0.5, near)
    vehicles = [veh_now + np.array([0.3 * (k - 3), 0, 0, 0, 0]) for k in range(4)]
    pedestrians = [ped_now + np.array([0.1 * (k - 3), 0, 0, 0, 0]) for k in range(4)]
    mid = boxes(rng, ego, 40, 5, 60, 0, 0, near)[:, :2]
    seg = np.stack([mid - [1.5, 0], mid + [1.5, 0]], axis=1)
    vals = rng.choice(np.array([80, 170, 255], np.uint8), 40)
    lights = [(seg, vals)] * 4
    stop = ego + 12 * fwd + np.array([[1, 1], [1, -1], [-1, -1], [-1, 1.0]])
    stops = [[stop]] * 4
    route = ego + np.arange(1, 120)[:, None] * fwd
    return ego, yaw, route, vehicles, pedestrians, lights, stops


def in_view(renderer, s) -> tuple[float, float, int]:
    """Vehicles / pedestrians per slot and light segments (all slots) whose centre is in the image."""
    ego, yaw = s[0], s[1]
    h, w = renderer.config.height, renderer.config.width

    def count(xy):
        uv = renderer.world_to_bev(xy, ego, yaw)
        return int(((uv[:, 0] >= 0) & (uv[:, 0] < w) & (uv[:, 1] >= 0) & (uv[:, 1] < h)).sum())

    veh = np.mean([count(v[:, :2]) for v in s[3]])
    ped = np.mean([count(p[:, :2]) for p in s[4]])
    tl = sum(count(seg.mean(axis=1)) for seg, _ in s[5])
    return veh, ped, tl


def bench(renderer, scenes, renders: int, label: str, coherent: int = 1) -> None:
    """``coherent`` > 1: render each scene that many times in a row, the ego advancing 0.6 m per
    render (like consecutive env ticks); 1: jump to another random place of the town every render."""
    for s in scenes[:20]:  # warm-up
        renderer.render(*s)
    times = np.empty(renders)
    for i in range(renders):
        s = scenes[(i // coherent) % len(scenes)]
        k = i % coherent
        if k:
            ego = s[0] + 0.6 * k * np.array([math.cos(s[1]), math.sin(s[1])])
            s = (ego,) + tuple(s[1:])
        t = time.perf_counter()
        renderer.render(*s)
        times[i] = time.perf_counter() - t
    ms = times * 1e3
    counts = np.array([in_view(renderer, s) for s in scenes])
    v, p, tl = counts.mean(axis=0)
    print(f"{label}:\n    in view per slot ~{v:.0f} vehicles, ~{p:.0f} pedestrians; ~{tl:.0f} light segments "
          f"(4 slots)\n    render 192x192x15: mean {ms.mean():.3f} ms  median {np.median(ms):.3f} ms  "
          f"p95 {np.percentile(ms, 95):.3f} ms  ({1e3 / ms.mean():.0f} renders/s)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--renders", type=int, default=3000)
    ap.add_argument("--scenes", type=int, default=50)
    ap.add_argument("--cv2-threads", type=int, default=None,
                    help="cv2.setNumThreads (1 is ~10%% faster here: no worker wake-ups in warpAffine)")
    args = ap.parse_args()
    if args.cv2_threads is not None:
        import cv2

        cv2.setNumThreads(args.cv2_threads)
    print(f"cv2 threads: {__import__('cv2').getNumThreads()}")
    t0 = time.perf_counter()
    static = synthetic_town()
    print(f"static raster {static.road.shape} built in {time.perf_counter() - t0:.2f} s")
    renderer = BevRenderer(BevConfig(), static)
    rng = np.random.default_rng(0)
    scenes = [scene(rng) for _ in range(args.scenes)]
    crowded = [scene(rng, near=True) for _ in range(args.scenes)]
    bench(renderer, scenes, args.renders, "scattered (uniform over the 60 m disc)")
    bench(renderer, crowded, args.renders, "crowded (uniform in radius, dense near the ego)")
    bench(renderer, scenes, args.renders, "scattered, 10 consecutive renders per place (ego +0.6 m each)",
          coherent=10)
    empty = [None] * renderer.config.num_slots
    t = time.perf_counter()
    for i in range(args.renders):
        s = scenes[i % len(scenes)]
        renderer.render(s[0], s[1], None, empty, empty, empty, empty)
    print(f"static layers only (empty scene): {(time.perf_counter() - t) / args.renders * 1e3:.3f} ms")
    t = time.perf_counter()
    n_copy = 500
    for i in range(n_copy):
        renderer.render(*scenes[i % len(scenes)], copy=True)
    print(f"render with copy=True: {(time.perf_counter() - t) / n_copy * 1e3:.3f} ms")
    bev = renderer.render(*scenes[0])
    t = time.perf_counter()
    for _ in range(100):
        colorize(bev)
    print(f"colorize: {(time.perf_counter() - t) / 100 * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
