"""Benchmark of the pedestrian crowd (tt_envs.traffic.pedestrians) and the signal controller.

town05, 60 pedestrians (5 % jaywalkers), 120 vehicles driving along random lanes at 4–12 m/s (their
boxes and speeds are fed to the crowd's gap acceptance), signals from ``SignalController``, dt 0.1 s.
Vehicles and signals are computed outside the timed region except where stated.

Run: ``python perf/bench_pedestrians.py [--ticks N] [--peds N] [--vehicles M]``; prints µs per step.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing

from tt_envs.towns import get_town
from tt_envs.traffic.pedestrians import PedestrianCrowd
from tt_envs.traffic.signals import SignalController


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--ticks", type=int, default=5000)
    ap.add_argument("--peds", type=int, default=60)
    ap.add_argument("--vehicles", type=int, default=120)
    ap.add_argument("--town", default="town05")
    ap.add_argument("--jaywalk-share", type=float, default=0.05)
    args = ap.parse_args()

    cmap = get_town(args.town)
    rng = np.random.default_rng(0)
    sig = SignalController(cmap)
    crowd = PedestrianCrowd(cmap, args.peds, np.random.default_rng(1), jaywalk_share=args.jaywalk_share)
    dt = 0.1
    T = args.ticks
    # precomputed vehicle traffic: each vehicle drives along one random road lane, wrapping around
    M = args.vehicles
    road = np.flatnonzero(~cmap.lane_is_connector)
    lane = road[rng.integers(0, len(road), M)]
    speed = rng.uniform(4.0, 12.0, M)
    s0 = rng.random(M) * cmap.lane_length[lane]
    boxes = np.empty((T, M, 5))
    for k in range(T):
        s = np.mod(s0 + speed * dt * k, cmap.lane_length[lane])
        xy, h = cmap.position(lane, s)
        boxes[k, :, :2], boxes[k, :, 2], boxes[k, :, 3], boxes[k, :, 4] = xy, h, 4.6, 2.0
    walk = np.stack([sig.walk_allowed(k * dt) for k in range(T)])

    for k in range(200):  # warm-up
        crowd.step(dt, k * dt, walk[k], boxes[k], speed)
    crowd.reset(np.random.default_rng(1))
    t0 = time.perf_counter()
    for k in range(T):
        crowd.step(dt, k * dt, walk[k], boxes[k], speed)
    t_step = (time.perf_counter() - t0) / T

    t0 = time.perf_counter()
    for k in range(T):
        sig.walk_allowed(k * dt)
        sig.approach_states(k * dt)
    t_sig = (time.perf_counter() - t0) / T

    t0 = time.perf_counter()
    for k in range(T):
        crowd.boxes()
        crowd.on_road_mask()
    t_out = (time.perf_counter() - t0) / T

    print(f"town {args.town}: {args.peds} pedestrians, {M} vehicles, {T} ticks at dt {dt}")
    print(f"PedestrianCrowd.step:                       {t_step * 1e6:8.1f} us/step")
    print(f"SignalController walk_allowed+approach_states: {t_sig * 1e6:8.1f} us/tick")
    print(f"boxes() + on_road_mask():                   {t_out * 1e6:8.1f} us/tick")


if __name__ == "__main__":
    main()
