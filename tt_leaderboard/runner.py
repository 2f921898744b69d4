"""The leaderboard runner: score an agent on a suite, in parallel, resumably, shardably.

One record is a pure function of (agent, suite, route, repetition):
:func:`~tt_leaderboard.route.evaluate_route` builds the world from the suite's pinned rules and
traffic, seeds it with the repetition's seed, drives the agent until the scorer ends the route and
returns the LB 1.0 record. Everything else is plumbing, which :func:`run_suite` puts together:

* the agent is built and set up once before any route (:func:`~tt_leaderboard.route.preflight_agent`):
  an agent that cannot be loaded is one clear error and nothing is written; so is bad route data
  (:func:`check_suite`);
* records are written atomically to ``OUT/records/`` as they finish, so a killed run loses at most
  the records in flight, and ``resume`` skips the finished ones (the final result is the same as an
  uninterrupted run, since records do not depend on each other or on the order they ran in). Resume
  and merge refuse records made under another agent, config, suite or route, and an unreadable
  record is run again (:mod:`tt_leaderboard.records`);
* ``workers > 1`` runs records in worker processes (or Ray tasks), one record at a time each; results
  equal a serial run bit for bit. A worker that dies leaves its route "Failed - Simulation crashed"
  and the suite goes on (:mod:`tt_leaderboard.workers`);
* ``shard=(i, n)`` runs every n-th record, so a suite can be split across machines and the record
  folders merged with :func:`~tt_leaderboard.records.merge_results`;
* an exception (``SystemExit`` included) inside the agent ends that record as "Failed - Agent crashed",
  a ``run_step`` slower than the suite's ``agent_step_limit_s`` as "Failed - Agent took too long",
  and the suite goes on (:func:`~tt_leaderboard.route.drive_record`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from tt_envs.leaderboard.benchmarks import Suite, load_benchmarks
from tt_envs.leaderboard.routes_io import check_planned_route
from tt_envs.leaderboard.scoring import aggregate
from tt_leaderboard.agent import AgentFactory
from tt_leaderboard.records import (RECORDS_DIR, check_writable, entry_hint, record_files, resumable_records, write_record,
                                    write_results)
from tt_leaderboard.route import (FAIL_SIMULATION, Job, agent_config_digest, crashed_record, evaluate_route, plain,
                                  preflight_agent, suite_jobs)
from tt_leaderboard.workers import RayWorkers, Workers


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
    heartbeats: str | None = None,
    log: Callable[[str], None] | None = None,
    backend: str = "process",
    ray_address: str | None = None,
) -> dict:
    """Evaluate the agents ``agent()`` builds on a suite; return (and with ``out``, write) the LB 1.0
    results. ``agent`` is picklable (``workers > 1`` sends it to worker processes), e.g.
    :func:`tt_agents.registry.agent_factory`. ``log`` gets one line per notable event (records moved
    aside, crashed workers). ``backend="ray"`` runs the records as Ray tasks (``ray_address``: an
    existing cluster; default a local ``ray.init()``), with ``workers`` of them in flight; the records
    equal the process pool's. ``progress(done, total)`` follows the finished records; with a
    ``heartbeats`` folder (:class:`tt_envs.progress.LiveProgress`) each running route reports its
    completion there as it drives."""
    if backend not in ("process", "ray"):
        raise ValueError(f"backend: expected 'process' or 'ray', got {backend!r}")
    say = log or (lambda _msg: None)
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
    expect = {"agent": agent.name, "agent_config_digest": agent_config_digest(agent.config), "suite": suite.name,
              "suite_digest": suite.digest()}
    done: dict[int, dict] = {}
    if out_dir is not None:
        records_dir = out_dir / RECORDS_DIR
        if records_dir.is_dir() and not resume and record_files(records_dir):
            raise FileExistsError(f"out: {out_dir} already holds records; pass --resume to continue it or use a new folder")
        if resume and records_dir.is_dir():
            done = resumable_records(out_dir, jobs, expect, say)
    check_suite(suite, {j.route_id for j in jobs})
    preflight_agent(agent)
    if out_dir is not None:
        check_writable(out_dir / RECORDS_DIR)
    todo = [j for j in jobs if j.index not in done]
    count = len(done)
    if progress:
        progress(count, len(jobs))

    def finished(job: Job, rec: dict) -> None:
        nonlocal count
        done[job.index] = rec
        count += 1
        if out_dir is not None:
            write_record(out_dir, job.filename, rec)
        if progress:
            progress(count, len(jobs))

    def died(job: Job, reason: str) -> None:
        say(f"route {job.route_id} repetition {job.repetition}: {reason}; recorded as 'Failed - {FAIL_SIMULATION}'")
        finished(job, crashed_record(suite, job, agent, reason))

    path = str(bench.path) if bench.path is not None else None
    if backend == "ray" and todo:
        RayWorkers(max(1, workers), agent, path, suite.name, ray_address, heartbeats).run(todo, finished, died)
    elif workers <= 1 or len(todo) <= 1:
        for job in todo:
            finished(job, evaluate_route(agent, suite, job, heartbeats=heartbeats))
    else:
        Workers(min(workers, len(todo)), agent, path, suite.name, heartbeats).run(todo, finished, died)
    records = [done[j.index] for j in sorted(jobs, key=lambda j: j.index)]
    results = aggregate(records, total if shard is None else len(jobs), entry_status_hint=entry_hint(records))
    results["meta"] = {"agent": agent.name, "agent_config": plain(agent.config),
                       "agent_config_digest": expect["agent_config_digest"], "suite": suite_name,
                       **suite.provenance(), "shard": list(shard) if shard else None}
    if out_dir is not None:
        write_results(out_dir, results)
    return results


def check_suite(suite: Suite, route_ids: set[str] | None = None) -> None:
    """Plan every route of ``suite`` (or those in ``route_ids``) and check its data before any route
    runs (:func:`~tt_envs.leaderboard.routes_io.check_planned_route`): bad data is one error naming
    the suite, route and field, never a crash in the middle of a suite."""
    for route in suite.route_defs:
        if route_ids is None or route.id in route_ids:
            check_planned_route(route, suite.scenario_defs.get(route.id, []), f"suite {suite.name}: route {route.id}")
