"""Drive an agent over a benchmark suite (or random routes) on the bare World and score it (LB 1.0).

    python -m tt_agents.evaluate --suite town05_long --seeds 0            # the acceptance suite
    python -m tt_agents.evaluate --random 10 --town town05 --seeds 0      # random 1-2 km routes

This is the development loop of the agents (no BEV rendering unless the agent asks for it); the
leaderboard runner (``tt_envs.leaderboard.runner``) is the official, resumable, parallel one.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any, Callable

import numpy as np

from tt_agents.base import Agent
from tt_agents.registry import load_agent
from tt_agents.sensor_interface import SensorInterface, global_plans

__all__ = ["drive_route", "main"]


def drive_route(world, make_agent: Callable[[], Agent], seed: int, keypoints=None, *, rules=None, route_id: str = "0",
                index: int = 0, log: Callable[[Any, Agent, Any], None] | None = None, scenarios=None) -> dict:
    """Drive one route with the runner's loop (:func:`tt_envs.leaderboard.runner.drive_record`); the
    LB 1.0 record. ``log(world, agent, events)`` is called on every tick with an infraction."""
    from tt_envs.leaderboard.rules import Rules
    from tt_envs.leaderboard.runner import drive_record

    built: list[Agent] = []

    def build() -> Agent:
        built.append(make_agent())
        return built[-1]

    def on_tick(w) -> None:
        ev = w.last_events
        if ev.collisions or ev.red_lights or any(not s.stopped for s in ev.stop_signs):
            log(w, built[-1], ev)

    return drive_record(world, build, rules if rules is not None else Rules(), route_id, keypoints, index, seed,
                        scenarios, on_tick if log is not None else None)


def _log_event(world, agent, ev) -> None:
    e = world.ego
    dbg = getattr(agent, "debug", {})
    for c in ev.collisions:
        extra = ""
        if c.kind == "vehicle":
            f = world.fleet
            i = c.actor_id
            extra = f" other: v={f.v[i]:.2f} yaw={math.degrees(f.yaw[i]):.0f} lane={f.lane[i]} grant={f.grant[i]} len={f.length[i]:.1f}"
        print(f"    t={ev.time:6.1f} COLLISION {c.kind} #{c.actor_id} at ({c.x:.1f},{c.y:.1f}) ego=({e.x:.1f},{e.y:.1f}) "
              f"yaw={math.degrees(e.yaw):.0f} v={e.speed:.2f} ctrl={np.round(world.control, 2).tolist()} dbg={_fmt(dbg)}{extra}")
    for r in ev.red_lights:
        print(f"    t={ev.time:6.1f} RED LIGHT approach {r.approach} ego=({e.x:.1f},{e.y:.1f}) v={e.speed:.2f} dbg={_fmt(dbg)}")
    for s in ev.stop_signs:
        if not s.stopped:
            print(f"    t={ev.time:6.1f} STOP SIGN approach {s.approach} ego=({e.x:.1f},{e.y:.1f}) v={e.speed:.2f} dbg={_fmt(dbg)}")


def _fmt(d: dict) -> str:
    return "{" + ", ".join(f"{k}={v:.2f}" if isinstance(v, float) else f"{k}={v}" for k, v in d.items()) + "}"


def _counts(rec: dict) -> str:
    short = {
        "collisions_pedestrian": "ped", "collisions_vehicle": "veh", "collisions_layout": "lay", "red_light": "red",
        "stop_infraction": "stop", "outside_route_lanes": "out", "route_dev": "dev", "vehicle_blocked": "blk",
        "route_timeout": "tmo",
    }
    return " ".join(f"{short[k]}={len(v)}" for k, v in rec["infractions"].items() if v)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--agent", default="autopilot")
    ap.add_argument("--config", default=None, help="JSON dict or a path, passed to the agent's setup")
    ap.add_argument("--suite", default=None, help="benchmark suite name (benchmarks.yaml)")
    ap.add_argument("--routes", default=None, help="comma-separated route ids of the suite")
    ap.add_argument("--random", type=int, default=0, help="number of random routes instead of a suite")
    ap.add_argument("--town", default="town05")
    ap.add_argument("--length", default="1000,2000", help="random route length range (m)")
    ap.add_argument("--seeds", default="0", help="comma-separated episode seeds (repetitions)")
    ap.add_argument("--vehicles", type=int, default=None)
    ap.add_argument("--pedestrians", type=int, default=None)
    ap.add_argument("--no-scenarios", action="store_true", help="drive the suite's routes without their scenarios")
    ap.add_argument("--verbose", "-v", action="store_true", help="print every infraction as it happens")
    ap.add_argument("--json", default=None, help="write the records here")
    a = ap.parse_args(argv)

    from tt_envs.leaderboard.rules import Rules
    from tt_envs.route.planning import random_route
    from tt_envs.towns import get_town
    from tt_envs.world import World, WorldConfig

    config = a.config
    if config is not None and config.strip().startswith("{"):
        config = json.loads(config)
    load_agent(a.agent, config)  # a bad name or config fails here, before any route
    seeds = [int(s) for s in a.seeds.split(",")]
    jobs = []  # (town, route id, keypoints, vehicles, pedestrians, scenario entries)
    rules = Rules()
    if a.suite:
        from tt_envs.leaderboard.benchmarks import load_benchmarks

        suite = load_benchmarks().suite(a.suite)
        rules = suite.rules_for()
        want = set(a.routes.split(",")) if a.routes else None
        for rd in (suite.route_defs() if callable(suite.route_defs) else suite.route_defs):
            if want and rd.id not in want:
                continue
            nv, npd = suite.traffic_for(rd.town)
            scen = [] if a.no_scenarios else [s.as_json() for s in suite.scenario_defs.get(rd.id, [])]
            jobs.append((rd.town, rd.id, rd.keypoints, nv if a.vehicles is None else a.vehicles,
                         npd if a.pedestrians is None else a.pedestrians, scen))
    else:
        lo, hi = (float(x) for x in a.length.split(","))
        cmap = get_town(a.town)
        from tt_envs.route.planning import route_keypoints

        for k in range(a.random):
            r = random_route(cmap, np.random.default_rng(10_000 + k), lo, hi)
            jobs.append((a.town, f"r{k}", route_keypoints(r), a.vehicles, a.pedestrians, []))
    worlds: dict[tuple, World] = {}
    records = []
    for town, rid, kp, nv, npd, scen in jobs:
        key = (town, nv, npd)
        if key not in worlds:
            worlds[key] = World(WorldConfig(town=town, vehicles=nv, pedestrians=npd))
        w = worlds[key]
        for rep, seed in enumerate(seeds):
            rec = drive_route(w, lambda: load_agent(a.agent, config), seed, kp, rules=rules, route_id=rid, index=rep, log=_log_event if a.verbose else None,
                              scenarios=scen)
            records.append(rec)
            sc = rec["scores"]
            print(f"route {rid:>4} seed {seed}: {rec['meta']['route_length']:7.1f} m  RC {sc['score_route']:6.2f}  "
                  f"IS {sc['score_penalty']:.3f}  DS {sc['score_composed']:6.2f}  {rec['status']:<32} "
                  f"t={rec['meta']['duration_game']:6.1f}s ({rec['meta']['duration_system']:.1f}s wall)  {_counts(rec)}",
                  flush=True)
    if records:
        ds = np.array([r["scores"]["score_composed"] for r in records])
        rc = np.array([r["scores"]["score_route"] for r in records])
        is_ = np.array([r["scores"]["score_penalty"] for r in records])
        km = sum(r["scores"]["score_route"] / 100.0 * r["meta"]["route_length"] / 1000.0 for r in records)
        tot = {}
        for r in records:
            for k, v in r["infractions"].items():
                tot[k] = tot.get(k, 0) + len(v)
        sd = ds.std(ddof=1) if len(ds) > 1 else 0.0
        print(f"MEAN over {len(records)} records: DS {ds.mean():.2f} ± {sd:.2f}  RC {rc.mean():.2f}  IS {is_.mean():.3f}  "
              f"driven {km:.2f} km  infractions: " + ", ".join(f"{k}={v}" for k, v in tot.items() if v))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(records, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
