"""The leaderboard runner: score an agent on a suite, in parallel, resumably, shardably.

One record is a pure function of (agent, suite, route, repetition): :func:`evaluate_route` builds
the world from the suite's pinned rules and traffic, seeds it with the repetition's seed, drives the
agent until the scorer ends the route and returns the LB 1.0 record. Everything else is plumbing:

* records are written atomically to ``OUT/records/`` as they finish, so a killed run loses at most
  the records in flight, and ``resume`` skips the finished ones (the final result is the same as an
  uninterrupted run, since records do not depend on each other or on the order they ran in);
* ``workers > 1`` runs records in worker processes; results equal a serial run bit for bit;
* ``shard=(i, n)`` runs every n-th record, so a suite can be split across machines and the record
  folders merged with :func:`merge_results`;
* an exception inside the agent ends that record as "Failed - Agent crashed" and the suite goes on.
"""

from __future__ import annotations

import inspect
import json
import multiprocessing as mp
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import numpy as np

from tt_agents.base import AgentFactory
from tt_agents.sensor_interface import SensorInterface, global_plans
from tt_envs.fileio import atomic_write_bytes
from tt_envs.leaderboard.benchmarks import Suite, load_benchmarks
from tt_envs.leaderboard.scoring import RouteScorer, aggregate, summary_markdown
from tt_envs.world import World, WorldConfig

RECORDS_DIR = "records"


@dataclass(frozen=True)
class Job:
    """One (route, repetition) record of a suite; ``index`` orders records like LB 1.0's."""

    index: int
    route_id: str
    repetition: int
    seed: int

    @property
    def filename(self) -> str:
        return f"{self.index:04d}_route{self.route_id}_rep{self.repetition}.json"


def suite_jobs(suite: Suite, repetitions: int | None = None) -> list[Job]:
    """All records of a suite: repetition-major, routes in file order (LB 1.0's order)."""
    reps = suite.repetitions if repetitions is None else int(repetitions)
    if reps < 1:
        raise ValueError(f"repetitions: must be >= 1, got {reps}")
    seeds = suite.seed_list()
    routes = suite.route_defs
    jobs = []
    for r in range(reps):
        seed = seeds[r] if r < len(seeds) else seeds[-1] + r
        for k, route in enumerate(routes):
            jobs.append(Job(r * len(routes) + k, route.id, r, int(seed)))
    return jobs


_WORLDS: dict[tuple, Any] = {}


def _world_for(suite: Suite, town: str):
    """A World per (town, traffic, rules) in this process (towns compile once per process); the world
    measures its events under the suite's rules and ticks at their ``tick_hz``."""
    rules = suite.rules_for()
    vehicles, pedestrians = suite.traffic_for(town)
    key = (town, vehicles, pedestrians, rules)
    if key not in _WORLDS:
        _WORLDS[key] = World(WorldConfig(town=town, vehicles=vehicles, pedestrians=pedestrians, tick_hz=rules.tick_hz, rules=rules))
    return _WORLDS[key]


def drive_record(world, make_agent: Callable[[], Any], rules, route_id: str, keypoints, index: int, seed: int,
                 scenarios: list[dict] | None = None, on_tick: Callable[[Any], None] | None = None) -> dict:
    """Reset ``world`` on a route, drive it with the agent ``make_agent()`` builds until the scorer ends
    it, and return the LB 1.0 record. The one driving loop of the runner and of the dev tools.

    The agent is built after the reset so that a failing setup still scores the route ("Failed - Agent
    couldn't be set up"); an exception in ``run_step`` ends only this record ("Failed - Agent crashed").
    ``on_tick(world)`` runs after every tick (videos, event logs); it must not change the world.
    """
    t0 = time.perf_counter()
    world.reset(seed, route_keypoints=keypoints, **_scenario_kwargs(world, list(scenarios or [])))
    scorer = RouteScorer(rules, world.route, route_id, index)
    agent = None
    status = None
    error = None
    try:
        agent = make_agent()
        sensors = SensorInterface(agent.sensors(), privileged=agent.privileged)
        if agent.privileged:
            agent.set_world(world)
        agent.set_global_plan(*global_plans(world))
    except Exception as e:  # noqa: BLE001 - any setup failure is the agent's
        status, error = "Failed - Agent couldn't be set up", e
    if status is None:
        while not scorer.done:
            try:
                ctrl = agent(sensors.read(world), float(world.time))
            except Exception as e:  # noqa: BLE001 - an agent crash ends only this record
                status, error = "Failed - Agent crashed", e
                break
            ev = world.step(ctrl.throttle, ctrl.steer, ctrl.brake)
            scorer.update(ev, traffic_speed=_traffic_speed(world))
            if on_tick is not None:
                on_tick(world)
    if agent is not None:
        try:
            agent.destroy()
        except Exception:  # noqa: BLE001
            pass
    rec = scorer.finish(status_override=status, duration_system=time.perf_counter() - t0)
    if error is not None:
        rec["meta"]["error"] = "".join(traceback.format_exception_only(type(error), error)).strip()
    return rec


def evaluate_route(agent: AgentFactory, suite: Suite, job: Job, on_tick: Callable[[Any], None] | None = None) -> dict:
    """Drive one record with a fresh ``agent()`` and return its LB 1.0 record (with our provenance
    under ``meta``).

    ``on_tick(world)`` is called after every tick (e.g. to record a video); it must not change the world.
    """
    route = suite.route(job.route_id)
    scenarios = [s.as_json() for s in suite.scenario_defs.get(route.id, [])]
    rec = drive_record(_world_for(suite, route.town), agent, suite.rules_for(),
                       route.id, route.keypoints, job.index, job.seed, scenarios, on_tick)
    rec["meta"].update(
        {
            "seed": job.seed,
            "repetition": job.repetition,
            "suite": suite.name,
            "suite_digest": suite.digest(),
            "agent": agent.name,
        }
    )
    return rec


def _scenario_kwargs(world, scenarios: list[dict]) -> dict:
    """Pass the route's scenarios to worlds that can run them."""
    if scenarios and "scenarios" in inspect.signature(world.reset).parameters:
        return {"scenarios": scenarios}
    return {}


def _traffic_speed(world) -> float | None:
    """Mean speed of the background vehicles within 50 m of the ego (Bench2Drive efficiency)."""
    f = world.fleet
    if f.n == 0:
        return None
    d = np.hypot(f.xy[:, 0] - world.ego.x, f.xy[:, 1] - world.ego.y)
    near = d < 50.0
    return float(f.v[near].mean()) if near.any() else None


def _run_job(args: tuple) -> tuple[Job, dict]:
    agent, bench_path, suite_name, job = args
    suite = load_benchmarks(bench_path).suite(suite_name)
    return job, evaluate_route(agent, suite, job)


def run_suite(
    agent: AgentFactory,
    suite_name: str,
    *,
    repetitions: int | None = None,
    workers: int = 1,
    out: str | Path | None = None,
    resume: bool = False,
    shard: tuple[int, int] | None = None,
    benchmarks_path: str | Path | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict:
    """Evaluate the agents ``agent()`` builds on a suite; return (and with ``out``, write) the LB 1.0
    results. ``agent`` is picklable (``workers > 1`` sends it to worker processes), e.g.
    :func:`tt_agents.registry.agent_factory`."""
    bench = load_benchmarks(benchmarks_path)
    suite = bench.suite(suite_name)
    jobs = suite_jobs(suite, repetitions)
    total = len(jobs)
    if shard is not None:
        i, n = shard
        if not (n >= 1 and 0 <= i < n):
            raise ValueError(f"shard: need 0 <= i < n, got {i}/{n}")
        jobs = jobs[i::n]
    out_dir = Path(out) if out is not None else None
    done: dict[int, dict] = {}
    if out_dir is not None:
        (out_dir / RECORDS_DIR).mkdir(parents=True, exist_ok=True)
        if resume:
            done = {j.index: r for j in jobs if (r := _read_record(out_dir / RECORDS_DIR / j.filename)) is not None}
        elif any((out_dir / RECORDS_DIR).iterdir()):
            raise FileExistsError(f"out: {out_dir} already holds records; pass --resume to continue it or use a new folder")
    todo = [j for j in jobs if j.index not in done]
    count = len(done)
    if progress:
        progress(count, len(jobs))

    def finished(job: Job, rec: dict) -> None:
        nonlocal count
        done[job.index] = rec
        count += 1
        if out_dir is not None:
            atomic_write_bytes(out_dir / RECORDS_DIR / job.filename, json.dumps(rec, indent=1).encode())
        if progress:
            progress(count, len(jobs))

    path = str(bench.path) if bench.path is not None else None
    if workers <= 1 or len(todo) <= 1:
        for job in todo:
            finished(job, evaluate_route(agent, suite, job))
    else:
        ctx = mp.get_context("spawn")
        with ctx.Pool(min(workers, len(todo))) as pool:
            args = [(agent, path, suite_name, j) for j in todo]
            for job, rec in pool.imap_unordered(_run_job, args):
                finished(job, rec)
    records = [done[j.index] for j in sorted(jobs, key=lambda j: j.index)]
    results = aggregate(records, total if shard is None else len(jobs))
    results["meta"] = {"agent": agent.name, "agent_config": _plain(agent.config), "suite": suite_name,
                       **suite.provenance(), "shard": list(shard) if shard else None}
    if out_dir is not None:
        write_results(out_dir, results)
    return results


def _plain(value: Any) -> Any:
    """``value`` if it survives JSON unchanged (the agent config as given), else its ``repr``."""
    try:
        return json.loads(json.dumps(value))
    except (TypeError, ValueError):
        return repr(value)


def write_results(out_dir: Path, results: dict) -> None:
    atomic_write_bytes(out_dir / "results.json", json.dumps(results, indent=1).encode())
    atomic_write_bytes(out_dir / "summary.md", summary_markdown(results).encode())


def merge_results(out: str | Path, inputs: list[str | Path], total: int | None = None) -> dict:
    """Merge the record folders of shards into one LB 1.0 result in ``out``."""
    records: dict[int, dict] = {}
    meta = None
    for d in inputs:
        d = Path(d)
        for f in sorted((d / RECORDS_DIR).glob("*.json")):
            rec = _read_record(f)
            if rec is not None:
                records[int(rec["index"])] = rec
        res = d / "results.json"
        if meta is None and res.exists():
            meta = json.loads(res.read_text()).get("meta")
    if not records:
        raise ValueError(f"merge: no records found under {', '.join(map(str, inputs))}")
    out_dir = Path(out)
    (out_dir / RECORDS_DIR).mkdir(parents=True, exist_ok=True)
    for idx, rec in records.items():
        name = f"{idx:04d}_route{rec['route_id']}_rep{rec['meta'].get('repetition', 0)}.json"
        atomic_write_bytes(out_dir / RECORDS_DIR / name, json.dumps(rec, indent=1).encode())
    ordered = [records[k] for k in sorted(records)]
    results = aggregate(ordered, total if total is not None else len(ordered))
    results["meta"] = {**(meta or {}), "shard": None, "merged_from": [str(p) for p in inputs]}
    write_results(out_dir, results)
    return results


def _read_record(path: Path) -> dict | None:
    """A finished record, or None if absent or unreadable (a torn write never is: writes are atomic)."""
    try:
        return json.loads(path.read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return None
