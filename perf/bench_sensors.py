"""ThinkTwice-Route-v0 with the full default sensor suite: env ticks/s, ms per sensor, peak memory.

Default suite: 4 cameras × (RGB + depth + semantic) at 640×320, 32-channel LiDAR, BEV, town05 with
default traffic. Run pinned to one core: ``taskset -c 0 python perf/bench_sensors.py``.
"""

from __future__ import annotations

import argparse
import resource
import time

import cv2
import gymnasium as gym
import numpy as np

import tt_envs  # noqa: F401


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--ticks", type=int, default=300)
    p.add_argument("--town", default="town05")
    a = p.parse_args()
    cv2.setNumThreads(1)
    env = gym.make("ThinkTwice-Route-v0", town=a.town)
    env.reset(seed=0)
    u = env.unwrapped
    w, s = u.world, u.sensors
    act = np.array([0.4, 0.0, 0.0], np.float32)
    for _ in range(20):
        env.step(act)
    t0 = time.perf_counter()
    for _ in range(a.ticks):
        _o, _r, term, trunc, _i = env.step(act)
        if term or trunc:
            env.reset()
    total = (time.perf_counter() - t0) / a.ticks
    # per-part costs at the final state, each measured alone
    def ms(fn, n=30):
        t = time.perf_counter()
        for _ in range(n):
            fn()
        return (time.perf_counter() - t) / n * 1e3

    cam = ms(lambda: s.cameras.render_world(w))
    lid = ms(lambda: s.lidar.scan((w.ego.x, w.ego.y, w.ego.yaw), __import__("tt_envs.sensors.lidar", fromlist=["boxes_3d"]).boxes_3d(w)))
    bev = ms(w.render_bev)
    sim = ms(lambda: w.step(0.0, 0.0, 1.0))
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"ThinkTwice-Route-v0 ({a.town}, {w.fleet.n} vehicles, {w.crowd.n} pedestrians, full sensor suite): "
          f"{1.0 / total:.1f} ticks/s ({total * 1e3:.1f} ms/tick)")
    print(f"  4 cameras x RGB+depth+semantic {cam:.2f} ms | LiDAR {s.config.lidar.channels} ch {lid:.2f} ms | "
          f"BEV {bev:.2f} ms | simulation tick {sim:.2f} ms")
    print(f"  peak RSS {peak:.0f} MiB")


if __name__ == "__main__":
    main()
