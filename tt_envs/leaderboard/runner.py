"""The leaderboard runner: score an agent on a suite, in parallel, resumably, shardably.

One record is a pure function of (agent, suite, route, repetition): :func:`evaluate_route` builds
the world from the suite's pinned rules and traffic, seeds it with the repetition's seed, drives the
agent until the scorer ends the route and returns the LB 1.0 record. Everything else is plumbing:

* the agent is built and set up once before any route (:func:`preflight_agent`): an agent that cannot
  be loaded is one clear error and nothing is written;
* records are written atomically to ``OUT/records/`` as they finish, so a killed run loses at most
  the records in flight, and ``resume`` skips the finished ones (the final result is the same as an
  uninterrupted run, since records do not depend on each other or on the order they ran in). Each
  record carries its agent, agent-config digest, suite digest, route, repetition and seed; resume and
  :func:`merge_results` refuse records made under anything else (:class:`RecordMismatchError`), and an
  unreadable record is moved aside to ``OUT/records_unreadable/`` and run again;
* ``workers > 1`` runs records in worker processes, one record at a time each; results equal a serial
  run bit for bit. A worker that dies (segfault, OOM kill) leaves its route "Failed - Simulation
  crashed" with the reason in ``meta.error``; it is replaced and the suite goes on. Workers exit as soon
  as the parent process is gone (kill -9, SIGTERM);
* ``shard=(i, n)`` runs every n-th record, so a suite can be split across machines and the record
  folders merged with :func:`merge_results`;
* an exception (``SystemExit`` included) inside the agent ends that record as "Failed - Agent crashed",
  a ``run_step`` slower than the suite's ``agent_step_limit_s`` as "Failed - Agent took too long",
  and the suite goes on.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import multiprocessing as mp
import os
import signal
import threading
import time
import traceback
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any, Callable

import numpy as np

from tt_agents.base import Agent, AgentFactory, validate_sensors
from tt_agents.sensor_interface import SensorInterface, global_plans
from tt_envs.fileio import atomic_write_bytes
from tt_envs.parallel import exit_with_parent, init_ray
from tt_envs.leaderboard.benchmarks import Suite, load_benchmarks
from tt_envs.leaderboard.routes_io import check_planned_route, plan_route_def
from tt_envs.leaderboard.scoring import FAIL_CRASHED, FAIL_SETUP, RouteScorer, aggregate, summary_markdown
from tt_envs.sensors.weather import WeatherSpec
from tt_envs.world import World, WorldConfig

RECORDS_DIR = "records"
UNREADABLE_DIR = "records_unreadable"
#: failure strings of the runner's own faults (the scorer's are in :mod:`tt_envs.leaderboard.scoring`)
FAIL_SIMULATION = "Simulation crashed"
FAIL_STEP_LIMIT = "Agent took too long"
#: top-level keys every record has (anything else in ``records/`` is not a record)
RECORD_KEYS = ("index", "route_id", "status", "infractions", "scores", "meta")


class AgentSetupError(RuntimeError):
    """The agent could not be built or set up before the first route (nothing was written)."""


class RecordMismatchError(ValueError):
    """Records in an output folder were made under another agent, config, suite or route."""


class _StepTimeout(Exception):
    """Raised by SIGALRM inside ``run_step`` when it overruns the step limit."""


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


def world_for(suite: Suite, town: str):
    """A World per (town, traffic, rules) in this process (towns compile once per process); the world
    measures its events under the suite's rules and ticks at their ``tick_hz``."""
    rules = suite.rules_for()
    vehicles, pedestrians = suite.traffic_for(town)
    key = (town, vehicles, pedestrians, rules)
    if key not in _WORLDS:
        _WORLDS[key] = World(WorldConfig(town=town, vehicles=vehicles, pedestrians=pedestrians, tick_hz=rules.tick_hz, rules=rules))
    return _WORLDS[key]


def drive_record(world, make_agent: Callable[[], Any], rules, route_id: str, keypoints, index: int, seed: int,
                 scenarios: list[dict] | None = None, on_tick: Callable[[Any], None] | None = None,
                 weather: tuple[str, str] | None = None) -> dict:
    """Reset ``world`` on a route, drive it with the agent ``make_agent()`` builds until the scorer ends
    it, and return the LB 1.0 record. The one driving loop of the runner and of the dev tools.
    ``weather`` = (weather, daylight) of the agent's cameras (None: ClearNoon).

    The agent is built after the reset so that a failing setup still scores the route ("Failed - Agent
    couldn't be set up"); an exception in ``run_step`` (``SystemExit`` too: agent code must not end
    the evaluation) ends only this record ("Failed - Agent crashed"), and so does a ``run_step`` that
    takes longer than ``rules.agent_step_limit_s`` of wall time ("Failed - Agent took too long").
    ``on_tick(world)`` runs after every tick (videos, event logs); it must not change the world.
    """
    t0 = time.perf_counter()
    world.reset(seed, route_keypoints=keypoints, **_scenario_kwargs(world, list(scenarios or [])))
    world.camera_weather = WeatherSpec.from_names(*weather) if weather is not None else None
    scorer = RouteScorer(rules, world.route, route_id, index)
    agent = None
    status = None
    error: BaseException | None = None
    try:
        agent = make_agent()
        sensors = SensorInterface(agent.sensors(), privileged=agent.privileged)
        if agent.privileged:
            agent.set_world(world)
        agent.set_global_plan(*global_plans(world))
    except (Exception, SystemExit) as e:  # noqa: BLE001 - any setup failure is the agent's
        status, error = FAIL_SETUP, e
    if status is None:
        with _step_limit(float(rules.agent_step_limit_s)) as arm:
            while not scorer.done:
                try:
                    data = sensors.read(world)
                    with arm():
                        ctrl = agent(data, float(world.time))
                except _StepTimeout as e:
                    status, error = FAIL_STEP_LIMIT, e
                    break
                except (Exception, SystemExit) as e:  # noqa: BLE001 - an agent crash ends only this record
                    status, error = FAIL_CRASHED, e
                    break
                ev = world.step(ctrl.throttle, ctrl.steer, ctrl.brake)
                scorer.update(ev, traffic_speed=_traffic_speed(world))
                if on_tick is not None:
                    on_tick(world)
    if agent is not None:
        try:
            agent.destroy()
        except (Exception, SystemExit):  # noqa: BLE001
            pass
    rec = scorer.finish(status_override=status, duration_system=time.perf_counter() - t0)
    if error is not None:
        rec["meta"]["error"] = "".join(traceback.format_exception_only(type(error), error)).strip()
    return rec


@contextmanager
def _step_limit(limit_s: float) -> Iterator[Callable[[], Any]]:
    """``arm()`` context managers that raise :class:`_StepTimeout` in the guarded block after
    ``limit_s`` of wall time (SIGALRM). Inert where signals cannot be used (not the main thread, no
    ``setitimer``) or when ``limit_s <= 0``."""
    usable = limit_s > 0 and hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()

    @contextmanager
    def arm() -> Iterator[None]:
        if not usable:
            yield
            return
        signal.setitimer(signal.ITIMER_REAL, limit_s)
        try:
            yield
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0.0)

    if not usable:
        yield arm
        return

    def on_alarm(signum, frame) -> None:
        raise _StepTimeout(f"run_step took longer than the step limit of {limit_s:g} s (rules.agent_step_limit_s)")

    previous = signal.signal(signal.SIGALRM, on_alarm)
    try:
        yield arm
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def evaluate_route(agent: AgentFactory, suite: Suite, job: Job, on_tick: Callable[[Any], None] | None = None) -> dict:
    """Drive one record with a fresh ``agent()`` and return its LB 1.0 record (with our provenance
    under ``meta``).

    ``on_tick(world)`` is called after every tick (e.g. to record a video); it must not change the world.
    """
    route = suite.route(job.route_id)
    scenarios = [s.as_json() for s in suite.scenario_defs.get(route.id, [])]
    world = world_for(suite, route.town)
    weather = suite.weather_for(route, job.repetition)
    rec = drive_record(world, agent, suite.rules_for(), route.id, route.keypoints, job.index, job.seed, scenarios, on_tick, weather)
    rec["meta"].update(_provenance(suite, job, agent), traffic=dict(world.spawned), weather="".join(weather))
    return rec


def crashed_record(suite: Suite, job: Job, agent: AgentFactory, reason: str) -> dict:
    """The record of a route whose worker process died: "Failed - Simulation crashed", RC 0."""
    route = suite.route(job.route_id)
    scorer = RouteScorer(suite.rules_for(), plan_route_def(route), route.id, job.index)
    rec = scorer.finish(status_override=FAIL_SIMULATION)
    rec["meta"]["error"] = reason
    rec["meta"].update(_provenance(suite, job, agent))
    return rec


def _provenance(suite: Suite, job: Job, agent: AgentFactory) -> dict[str, Any]:
    """What a record was made under; resume and merge compare these."""
    return {"seed": job.seed, "repetition": job.repetition, "suite": suite.name, "suite_digest": suite.digest(),
            "agent": agent.name, "agent_config_digest": agent_config_digest(agent.config)}


def agent_config_digest(config: Any) -> str:
    """sha256 (16 hex digits) of the agent config's canonical JSON (its ``repr`` where it is not JSON)."""
    blob = json.dumps(_plain(config), sort_keys=True, separators=(",", ":"), default=repr).encode()
    return hashlib.sha256(blob).hexdigest()[:16]


def preflight_agent(agent: AgentFactory) -> None:
    """Build the agent once and check its sensors before any route, so that an agent that cannot be
    loaded is one clear :class:`AgentSetupError` (and nothing is written), not a suite of DS-0 records."""
    built: Agent | None = None
    try:
        built = agent()
        validate_sensors(built.sensors(), privileged=built.privileged)
    except (Exception, SystemExit) as e:  # noqa: BLE001 - whatever the agent raises, say it once
        msg = "".join(traceback.format_exception_only(type(e), e)).strip()
        raise AgentSetupError(f"agent {agent.name!r} could not be set up: {msg}") from e
    finally:
        if built is not None:
            try:
                built.destroy()
            except (Exception, SystemExit):  # noqa: BLE001
                pass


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


def _worker_main(conn: Connection, parent_pid: int, agent: AgentFactory, bench_path: str | None, suite_name: str) -> None:
    """A worker process: evaluate the jobs it is sent, one at a time, until it gets ``None``."""
    exit_with_parent(parent_pid)
    suite = load_benchmarks(bench_path).suite(suite_name)
    while True:
        job = conn.recv()
        if job is None:
            return
        conn.send((job.index, evaluate_route(agent, suite, job)))


class _Workers:
    """``n`` worker processes fed one job at a time; a worker that dies is reported and replaced."""

    def __init__(self, n: int, agent: AgentFactory, bench_path: str | None, suite_name: str) -> None:
        self._ctx = mp.get_context("spawn")
        self._args = (os.getpid(), agent, bench_path, suite_name)
        self._slots: list[list[Any]] = [self._start() for _ in range(n)]  # [process, connection, job or None]

    def _start(self) -> list[Any]:
        ours, theirs = self._ctx.Pipe()
        proc = self._ctx.Process(target=_worker_main, args=(theirs, *self._args), daemon=True)
        proc.start()
        theirs.close()
        return [proc, ours, None]

    def run(self, jobs: list[Job], done: Callable[[Job, dict], None], died: Callable[[Job, str], None]) -> None:
        queue = list(jobs)
        try:
            while queue or any(slot[2] is not None for slot in self._slots):
                for slot in self._slots:
                    if slot[2] is None and queue:
                        slot[2] = queue.pop(0)
                        slot[1].send(slot[2])
                busy = [slot for slot in self._slots if slot[2] is not None]
                ready = set(wait([x for slot in busy for x in (slot[1], slot[0].sentinel)]))
                for slot in busy:
                    proc, conn, job = slot
                    if conn in ready or conn.poll():
                        try:
                            _index, rec = conn.recv()
                        except (EOFError, OSError):
                            pass
                        else:
                            slot[2] = None
                            done(job, rec)
                            continue
                    if proc.sentinel in ready or not proc.is_alive():
                        proc.join()
                        died(job, f"the worker process running this route exited with code {proc.exitcode}")
                        conn.close()
                        slot[:] = self._start()
        finally:
            self.close()

    def close(self) -> None:
        for proc, conn, _job in self._slots:
            try:
                conn.send(None)
            except (OSError, ValueError):
                pass
        for proc, conn, _job in self._slots:
            proc.join(timeout=5)
            if proc.is_alive():
                proc.kill()
                proc.join()
            conn.close()


def _ray_job(agent: AgentFactory, bench_path: str | None, suite_name: str, job: Job) -> dict:
    """One record in a Ray worker (the same pure function of the job as a process-pool worker)."""
    return evaluate_route(agent, load_benchmarks(bench_path).suite(suite_name), job)


class _RayWorkers:
    """Records as Ray tasks (``ray.init()`` locally, or ``address`` of a running cluster); at most
    ``n`` in flight. A task whose worker dies is a crashed route, as with the process pool."""

    def __init__(self, n: int, agent: AgentFactory, bench_path: str | None, suite_name: str, address: str | None) -> None:
        self.ray = ray = init_ray(address)
        self.n = n
        self.args = (agent, bench_path, suite_name)
        self.task = ray.remote(num_cpus=1, max_retries=0)(_ray_job)

    def run(self, jobs: list[Job], done: Callable[[Job, dict], None], died: Callable[[Job, str], None]) -> None:
        queue, refs = list(jobs), {}
        while queue or refs:
            while queue and len(refs) < self.n:
                job = queue.pop(0)
                refs[self.task.remote(*self.args, job)] = job
            ready, _ = self.ray.wait(list(refs), num_returns=1)
            job = refs.pop(ready[0])
            try:
                rec = self.ray.get(ready[0])
            except (self.ray.exceptions.WorkerCrashedError, self.ray.exceptions.NodeDiedError,
                    self.ray.exceptions.RayActorError) as e:
                died(job, f"the Ray worker running this route died: {type(e).__name__}")
                continue
            done(job, rec)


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
    log: Callable[[str], None] | None = None,
    backend: str = "process",
    ray_address: str | None = None,
) -> dict:
    """Evaluate the agents ``agent()`` builds on a suite; return (and with ``out``, write) the LB 1.0
    results. ``agent`` is picklable (``workers > 1`` sends it to worker processes), e.g.
    :func:`tt_agents.registry.agent_factory`. ``log`` gets one line per notable event (records moved
    aside, crashed workers). ``backend="ray"`` runs the records as Ray tasks (``ray_address``: an
    existing cluster; default a local ``ray.init()``), with ``workers`` of them in flight; the records
    equal the process pool's."""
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
        if records_dir.is_dir() and not resume and _record_files(records_dir):
            raise FileExistsError(f"out: {out_dir} already holds records; pass --resume to continue it or use a new folder")
        if resume and records_dir.is_dir():
            done = _resumable_records(out_dir, jobs, expect, say)
    check_suite(suite, {j.route_id for j in jobs})
    preflight_agent(agent)
    if out_dir is not None:
        _check_writable(out_dir / RECORDS_DIR)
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

    def died(job: Job, reason: str) -> None:
        say(f"route {job.route_id} repetition {job.repetition}: {reason}; recorded as 'Failed - {FAIL_SIMULATION}'")
        finished(job, crashed_record(suite, job, agent, reason))

    path = str(bench.path) if bench.path is not None else None
    if backend == "ray" and todo:
        _RayWorkers(max(1, workers), agent, path, suite.name, ray_address).run(todo, finished, died)
    elif workers <= 1 or len(todo) <= 1:
        for job in todo:
            finished(job, evaluate_route(agent, suite, job))
    else:
        _Workers(min(workers, len(todo)), agent, path, suite.name).run(todo, finished, died)
    records = [done[j.index] for j in sorted(jobs, key=lambda j: j.index)]
    results = aggregate(records, total if shard is None else len(jobs), entry_status_hint=_entry_hint(records))
    results["meta"] = {"agent": agent.name, "agent_config": _plain(agent.config),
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


def _entry_hint(records: list[dict]) -> str | None:
    """A simulation crash makes the entry "Crashed" (LB 1.0 stops there; we record it and go on)."""
    return "Crashed" if any(r.get("status") == "Failed - " + FAIL_SIMULATION for r in records) else None


def _record_files(records_dir: Path) -> list[Path]:
    """The record files of a folder (leftover ``.name.tmp`` files of a killed write are not records)."""
    return sorted(p for p in records_dir.iterdir() if not p.name.startswith("."))


def _check_writable(folder: Path) -> None:
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = atomic_write_bytes(folder / ".write-probe", b"")
        probe.unlink()
    except OSError as e:
        raise PermissionError(f"out: cannot write records to {folder}: {e.strerror or e}") from e


def _record_problem(rec: dict, expect: dict[str, Any], filename: str | None = None) -> str | None:
    """Why ``rec`` is not a record of this run (``expect``: agent, config digest, suite, digest), or None."""
    meta = rec.get("meta", {})
    for key, want in expect.items():
        if meta.get(key) != want:
            return f"{key} is {meta.get(key)!r}, this run's is {want!r}"
    if filename is not None:
        try:
            name = Job(int(rec["index"]), str(rec["route_id"]), int(meta["repetition"]), int(meta["seed"])).filename
        except (KeyError, TypeError, ValueError):
            return "it lacks its index, route, repetition or seed"
        if name != filename:
            return f"its content (index {rec['index']}, route {rec['route_id']}, repetition {meta['repetition']}) belongs in {name}"
    return None


def _resumable_records(out_dir: Path, jobs: list[Job], expect: dict[str, Any], say: Callable[[str], None]) -> dict[int, dict]:
    """The finished records of ``jobs`` in ``out_dir``; unreadable ones are moved aside (to be run
    again); a record of another agent / config / suite / route is a :class:`RecordMismatchError`."""
    records_dir = out_dir / RECORDS_DIR
    by_name = {j.filename: j for j in jobs}
    done: dict[int, dict] = {}
    moved: list[str] = []
    problems: list[str] = []
    for f in _record_files(records_dir):
        rec = _read_record(f)
        if rec is None:
            aside = out_dir / UNREADABLE_DIR / f"{f.name}.{time.strftime('%Y%m%d-%H%M%S')}"
            aside.parent.mkdir(parents=True, exist_ok=True)
            os.replace(f, aside)
            moved.append(f.name)
            continue
        job = by_name.get(f.name)
        why = "it is not a record of this suite / shard" if job is None else _record_problem(rec, expect, f.name)
        if why is None and (rec["meta"].get("seed") != job.seed):
            why = f"seed is {rec['meta'].get('seed')!r}, this run's is {job.seed}"
        if why is not None:
            problems.append(f"{f}: {why}")
            continue
        done[job.index] = rec
    if problems:
        raise RecordMismatchError("resume: records made under another run; use a new --out folder or remove them:\n  "
                                  + "\n  ".join(problems[:5]) + (f"\n  ... and {len(problems) - 5} more" if len(problems) > 5 else ""))
    if moved:
        say(f"resume: {len(moved)} unreadable record(s) moved to {out_dir / UNREADABLE_DIR} and run again: {', '.join(moved[:5])}")
    return done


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
    """Merge the record folders of shards into one LB 1.0 result in ``out``.

    Every record must be readable, lie under its own file name, and share the first one's agent,
    agent-config digest, suite and suite digest; two shards may hold the same record only if it is
    identical. Anything else is a :class:`RecordMismatchError` naming the files."""
    records: dict[int, tuple[dict, Path]] = {}
    meta = None
    expect: dict[str, Any] | None = None
    problems: list[str] = []
    for d in inputs:
        d = Path(d)
        if not (d / RECORDS_DIR).is_dir():
            problems.append(f"{d}: no {RECORDS_DIR}/ folder")
            continue
        for f in _record_files(d / RECORDS_DIR):
            rec = _read_record(f)
            if rec is None:
                problems.append(f"{f}: not a readable record")
                continue
            if expect is None:
                expect = {k: rec["meta"].get(k) for k in ("agent", "agent_config_digest", "suite", "suite_digest")}
            why = _record_problem(rec, expect, f.name)
            if why is None and int(rec["index"]) in records and _strip_timing(records[int(rec["index"])][0]) != _strip_timing(rec):
                why = f"it differs from {records[int(rec['index'])][1]}, which holds the same record"
            if why is not None:
                problems.append(f"{f}: {why}")
                continue
            records.setdefault(int(rec["index"]), (rec, f))
        res = d / "results.json"
        if meta is None and res.exists():
            meta = json.loads(res.read_text()).get("meta")
    if problems:
        raise RecordMismatchError("merge: these records cannot be merged:\n  " + "\n  ".join(problems[:5])
                                  + (f"\n  ... and {len(problems) - 5} more" if len(problems) > 5 else ""))
    if not records:
        raise ValueError(f"merge: no records found under {', '.join(map(str, inputs))}")
    out_dir = Path(out)
    (out_dir / RECORDS_DIR).mkdir(parents=True, exist_ok=True)
    for rec, f in records.values():
        atomic_write_bytes(out_dir / RECORDS_DIR / f.name, json.dumps(rec, indent=1).encode())
    ordered = [records[k][0] for k in sorted(records)]
    results = aggregate(ordered, total if total is not None else len(ordered), entry_status_hint=_entry_hint(ordered))
    results["meta"] = {**(meta or {}), **(expect or {}), "shard": None, "merged_from": [str(p) for p in inputs]}
    write_results(out_dir, results)
    return results


def _strip_timing(rec: dict) -> dict:
    """A record without its wall-clock fields (the same drive twice differs only in those)."""
    return {**rec, "meta": {k: v for k, v in rec["meta"].items() if k != "duration_system"}}


def _read_record(path: Path) -> dict | None:
    """A finished record, or None if it is not one (not JSON, not an object, keys missing, a folder).
    A torn write never is one: writes are atomic."""
    try:
        rec = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(rec, dict) or any(k not in rec for k in RECORD_KEYS) or not isinstance(rec.get("meta"), dict):
        return None
    return rec
