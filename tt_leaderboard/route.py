"""One record of a suite: its job, its world, the driving loop and the record's provenance.

* :class:`Job` / :func:`suite_jobs`: the (route, repetition, seed) records of a suite, in LB 1.0's order;
* :func:`world_for`: one World per (town, traffic, rules) in a process (towns compile once per process);
* :func:`drive_record`: the one driving loop, of the runner and of the dev tools. An exception
  (``SystemExit`` included) inside the agent ends that record as "Failed - Agent crashed", a
  ``run_step`` slower than the suite's ``agent_step_limit_s`` (a SIGALRM watchdog) as "Failed - Agent
  took too long"; either way only that record fails;
* :func:`evaluate_route`: a record as a pure function of (agent, suite, job). It carries what it was
  made under (agent, agent-config digest :func:`agent_config_digest`, suite digest, route, repetition,
  seed) in ``meta``, which resume and merge compare; :func:`crashed_record` is the record of a route
  whose worker process died ("Failed - Simulation crashed", the reason in ``meta.error``);
* :func:`preflight_agent`: the agent is built and set up once before any route, so that an agent that
  cannot be loaded is one clear :class:`AgentSetupError` and nothing is written.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import signal
import threading
import time
import traceback
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from tt_envs.leaderboard.benchmarks import Suite
from tt_envs.leaderboard.routes_io import plan_route_def
from tt_envs.leaderboard.scoring import FAIL_CRASHED, FAIL_SETUP, RouteScorer
from tt_envs.progress import Heartbeat
from tt_envs.sensors.weather import WeatherSpec
from tt_envs.world import World, WorldConfig
from tt_leaderboard.agent import Agent, AgentFactory, validate_sensors
from tt_leaderboard.sensor_interface import SensorInterface, global_plans

#: failure strings of the runner's own faults (the scorer's are in :mod:`tt_envs.leaderboard.scoring`)
FAIL_SIMULATION = "Simulation crashed"
FAIL_STEP_LIMIT = "Agent took too long"


class AgentSetupError(RuntimeError):
    """The agent could not be built or set up before the first route (nothing was written)."""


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
                 weather: tuple[str, str] | None = None, progress: Callable[[float], None] | None = None) -> dict:
    """Reset ``world`` on a route, drive it with the agent ``make_agent()`` builds until the scorer ends
    it, and return the LB 1.0 record. The one driving loop of the runner and of the dev tools.
    ``weather`` = (weather, daylight) of the agent's cameras (None: ClearNoon).

    The agent is built after the reset so that a failing setup still scores the route ("Failed - Agent
    couldn't be set up"); an exception in ``run_step`` (``SystemExit`` too: agent code must not end
    the evaluation) ends only this record ("Failed - Agent crashed"), and so does a ``run_step`` that
    takes longer than ``rules.agent_step_limit_s`` of wall time ("Failed - Agent took too long").
    ``on_tick(world)`` runs after every tick (videos, event logs); it must not change the world.
    ``progress(route_completion_percent)`` runs after every tick too (a :class:`Heartbeat`'s ``beat``).
    """
    t0 = time.perf_counter()
    world.reset(seed, route_keypoints=keypoints, **scenario_kwargs(world, list(scenarios or [])))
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
                if progress is not None:
                    progress(scorer.rc)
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


def evaluate_route(agent: AgentFactory, suite: Suite, job: Job, on_tick: Callable[[Any], None] | None = None,
                   heartbeats: str | None = None) -> dict:
    """Drive one record with a fresh ``agent()`` and return its LB 1.0 record (with our provenance
    under ``meta``).

    ``on_tick(world)`` is called after every tick (e.g. to record a video); it must not change the world.
    With ``heartbeats`` (a :class:`~tt_envs.progress.LiveProgress` folder) the route's completion is
    reported there as it drives.
    """
    route = suite.route(job.route_id)
    scenarios = [s.as_json() for s in suite.scenario_defs.get(route.id, [])]
    world = world_for(suite, route.town)
    weather = suite.weather_for(route, job.repetition)
    beat = Heartbeat(heartbeats, f"{job.index:05d}", f"route {route.id} rep {job.repetition} ({route.town})", 100.0, "%")
    try:
        rec = drive_record(world, agent, suite.rules_for(), route.id, route.keypoints, job.index, job.seed, scenarios, on_tick,
                           weather, beat.beat)
    finally:
        beat.close()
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
    blob = json.dumps(plain(config), sort_keys=True, separators=(",", ":"), default=repr).encode()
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


def scenario_kwargs(world, scenarios: list[dict]) -> dict:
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


def plain(value: Any) -> Any:
    """``value`` if it survives JSON unchanged (the agent config as given), else its ``repr``."""
    try:
        return json.loads(json.dumps(value))
    except (TypeError, ValueError):
        return repr(value)
