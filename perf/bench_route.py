"""Route planning cost: the lane-graph build once per map, then ``plan_route`` and ``random_route``.

Prints, for one town, the graph build time (first plan on a fresh map) and the median time of
``plan_route`` over the suite's routes (their leaderboard keypoints), and of ``random_route`` for 1–2 km routes. The leaderboard plans each route once
per episode; the agents' 50 ms per-step budget (SPEC) is the scale to compare against.

    python perf/bench_route.py [--suite town05_long] [--repeats 20]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from tt_envs.leaderboard.routes_io import DATA_DIR, load_routes, suite_filenames
from tt_envs.route.planning import plan_route, random_route
from tt_envs.towns import CompiledMap, build_town, get_town, town_spec


def _median_ms(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return float(np.median(times)) * 1e3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--suite", default="town05_long")
    ap.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    routes = load_routes(DATA_DIR / suite_filenames(args.suite)[0])
    town = routes[0].town
    fresh = CompiledMap(*build_town(town_spec(town)))
    t = time.perf_counter()
    plan_route(fresh, routes[0].keypoints)
    first = (time.perf_counter() - t) * 1e3
    cmap = get_town(town)
    dense = [plan_route(cmap, r.keypoints) for r in routes if r.town == town]
    km = [d.length / 1e3 for d in dense]
    kp = [r.keypoints for r in routes if r.town == town]
    rng = np.random.default_rng(0)
    print(f"{args.suite}: {len(dense)} routes in {town}, {min(km):.2f}-{max(km):.2f} km")
    print(f"  first plan on a fresh map (graph build + plan): {first:8.2f} ms")
    print(f"  plan_route, suite keypoints ({np.mean([len(k) for k in kp]):.0f} per route): "
          f"{np.median([_median_ms(lambda k=k: plan_route(cmap, k), args.repeats) for k in kp]):8.2f} ms")
    print(f"  random_route 1-2 km: {_median_ms(lambda: random_route(cmap, rng, 1000.0, 2000.0), args.repeats):8.2f} ms")


if __name__ == "__main__":
    main()
