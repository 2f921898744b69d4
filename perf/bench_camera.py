"""Benchmark of the CPU camera renderer (tt_envs.sensors.camera): the default 4-camera rig of SPEC §6.

Town05 with its default traffic (120 vehicles, 60 pedestrians); the ego drives its route for a warm-up,
then every tick renders RGB + depth + semantic for the four cameras (front, left, right, back). Prints
the median ms per tick, the share of each stage, and the cost of single outputs.

Run: ``python perf/bench_camera.py [--ticks N] [--cv2-threads 1] [--weather HardRainNight]``.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import cv2

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing

from tt_envs.sensors.camera import CameraRenderer, default_rig  # noqa: E402
from tt_envs.sensors.scene import DynamicScene, static_scene  # noqa: E402
from tt_envs.sensors.weather import WeatherSpec  # noqa: E402
from tt_envs.world import World, WorldConfig  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=200)
    ap.add_argument("--cv2-threads", type=int, default=1, help="OpenCV threads (1 = one core, as in a vectorized env)")
    ap.add_argument("--weather", default="ClearNoon", help="a preset such as ClearNoon, WetCloudySunset, HardRainNight")
    ap.add_argument("--width", type=int, default=None)
    ap.add_argument("--height", type=int, default=None)
    args = ap.parse_args()
    cv2.setNumThreads(args.cv2_threads)
    world = World(WorldConfig(town="town05"))
    world.reset(seed=0)
    t = time.perf_counter()
    scene = static_scene(world.cmap)
    t_scene = time.perf_counter() - t
    rig = default_rig() if args.width is None else default_rig(args.width, args.height or args.width // 2)
    weather = WeatherSpec() if args.weather == "ClearNoon" else WeatherSpec.from_preset(args.weather)
    t = time.perf_counter()
    cam = CameraRenderer(scene, rig, weather=weather)
    t_init = time.perf_counter() - t
    for _ in range(40):
        world.step(0.6, 0.0, 0.0)
    print(f"town05: {world.n_vehicles} vehicles, {world.n_pedestrians} pedestrians; static scene {t_scene * 1e3:.0f} ms "
          f"(ground {scene.ground.shape[1]}x{scene.ground.shape[0]} px), renderer init {t_init * 1e3:.0f} ms")
    print(f"cameras: {len(rig)} x {rig[0].width}x{rig[0].height}, FOV {rig[0].fov:g}, weather {weather.name}, "
          f"cv2 threads {cv2.getNumThreads()}")

    def run(outputs, ticks):
        wall, cpu = [], []
        cam.timings = {}
        for _ in range(ticks):
            world.step(0.5, 0.0, 0.0)
            dyn = DynamicScene.from_world(world)
            pose = (world.ego.x, world.ego.y, world.ego.yaw)
            t0, c0 = time.perf_counter(), time.thread_time()
            cam.render(pose, dyn, outputs=outputs)
            wall.append(time.perf_counter() - t0)
            cpu.append(time.thread_time() - c0)
        stages = {k: v / ticks * 1e3 for k, v in cam.timings.items()}
        cam.timings = None
        return statistics.median(wall) * 1e3, min(wall) * 1e3, statistics.median(cpu) * 1e3, stages

    # wall time suffers when other processes share the cores; the thread's CPU time does not (with one
    # OpenCV thread all the work runs on this thread)
    run(("rgb", "depth", "semantic"), 10)
    med, best, cpu, stages = run(("rgb", "depth", "semantic"), args.ticks)
    print(f"\nall outputs: median {med:.2f} ms/tick wall (best {best:.2f}), median CPU {cpu:.2f} ms/tick = "
          f"{cpu / len(rig):.2f} ms per camera")
    tot = sum(stages.values())
    print("stages (mean wall ms/tick):")
    for k, v in sorted(stages.items(), key=lambda kv: -kv[1]):
        print(f"  {k:9s} {v:6.2f} ms  {100 * v / tot:4.0f} %")
    n = max(args.ticks // 2, 20)
    for outs in (("rgb",), ("depth",), ("semantic",)):
        med, best, cpu, _ = run(outs, n)
        print(f"only {outs[0]:9s}: median {med:.2f} ms/tick wall (best {best:.2f}), median CPU {cpu:.2f} ms")


if __name__ == "__main__":
    main()
