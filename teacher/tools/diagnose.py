"""Collision and stall forensics: drive an agent on a suite with the DAgger expert riding along, and
report, for each collision, where the other actor was and what the agent and the expert did before it,
and for each long standstill of the agent, whether the expert would have driven on.

Why this exists: a clone's driving score is decided by a few dozen collisions per suite, and the
leaderboard record says only *that* they happened. The question DAgger tuning needs answered is
*whose* error each one was: did the expert (labelling the clone's own states, as during training)
ask for a brake that the clone did not give (an imitation failure), did the clone brake and release
early, or did the expert itself react too late (a label problem no amount of cloning fixes)? The
expert here is built and fed exactly as in :func:`teacher.dagger.collect.collect` (``run_step({}, t)`` on the
same world each tick, after the agent), so its label is the one the clone would have been trained on.

The agent drives; the expert only watches (its control is discarded), so the records equal a plain
leaderboard run of the agent bit for bit. Each collided actor is reported once per record, at its
first tick of contact, with ``counted``: whether the leaderboard's CollisionTest counted that contact
(it drops a second actor hit within 3 m of a counted crash, so a pile-up counts once).

Stalls: a clone that collides less may instead stand still until the leaderboard's 180 s
``blocked`` rule ends the route. Each standstill of the
agent (speed below the suite rules' ``blocked_speed_ms``, the blocked rule's) of at least ``stall_s`` is
reported with the seconds in it where the expert asked to go (acc > 0 at a planned speed of at least
``MIN_GO_SPEED_MS``), the ego's largest offset from its route, and the expert's binding constraints
while it held: ``agent_stuck`` (the expert asked to go for ≥ ``MIN_GO_S``: the clone
did not follow) or ``both_waited`` (the expert held too: a red light, a queue, a deadlock).
"""

from __future__ import annotations

import json
import multiprocessing as mp
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from teacher.config import BCConfig
from tt_agents.registry import agent_factory, load_agent
from tt_envs.config import parse_json_object
from tt_envs.controls import control_to_acc
from tt_envs.geometry import world_to_ego
from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_envs.leaderboard.scoring import KIND_KEY, FAIL_BLOCKED
from tt_leaderboard.agent import Agent, Control
from tt_leaderboard.route import world_for, drive_record, preflight_agent, suite_jobs

__all__ = ["ShadowedAgent", "diagnose_route", "diagnose_suite", "brake_lead_s", "stall_reports", "summarize",
           "recipe_expert", "parse_expert_config", "format_report", "BRAKE_ACC", "MIN_BRAKE_S", "MIN_GO_S", "MIN_GO_SPEED_MS"]

#: an acceleration command below this is "braking" (the expert's hazard brakes are -1)
BRAKE_ACC = -0.5
#: braking time (s) in a collision's window that counts as "the expert asked for a brake"
MIN_BRAKE_S = 0.5
#: seconds of a standstill in which the expert asked to go that make it ``agent_stuck``
MIN_GO_S = 1.0
#: the expert "asks to go" with acc > 0 and a planned speed of at least this (m/s); below it, it is
#: creeping up to a stop it holds (at a red light it inches the last decimetres to its line margin)
MIN_GO_SPEED_MS = 1.5


def recipe_expert() -> dict:
    """The recipe's DAgger expert config (``bc.expert_config``)."""
    return dict(BCConfig().expert_config)


@dataclass
class _Tick:
    t: float
    speed: float
    agent_acc: float
    expert_acc: float
    reason: str
    xy: tuple[float, float]
    expert_v_des: float  # the expert's planned speed (m/s): under MIN_GO_SPEED_MS it is holding, even if creeping
    route_lat_m: float  # the ego's offset from its route's current point, in the route's frame (m, right > 0)


class ShadowedAgent(Agent):
    """Drives with ``agent``; ``expert`` (a privileged agent) labels every tick of the same world."""

    name = "shadowed"
    privileged = True  # the expert reads the world

    def __init__(self, agent: Agent, expert: Agent) -> None:
        self.agent, self.expert = agent, expert
        self.ticks: list[_Tick] = []
        super().__init__(None)

    def sensors(self) -> list[dict]:
        return self.agent.sensors()

    def set_world(self, world) -> None:
        super().set_world(world)
        self.expert.set_world(world)
        if self.agent.privileged:
            self.agent.set_world(world)

    def set_global_plan(self, gps_plan: list, world_plan: list) -> None:
        super().set_global_plan(gps_plan, world_plan)
        self.agent.set_global_plan(gps_plan, world_plan)
        self.expert.set_global_plan(gps_plan, world_plan)

    def run_step(self, input_data, timestamp) -> Control:
        c = self.agent(input_data, timestamp)
        w = self.world
        e = self.expert.run_step({}, float(w.time))
        debug = getattr(self.expert, "debug", None) or {}
        lat, _ = w.route.offset(w.route_index, (w.ego.x, w.ego.y), w.ego.yaw)
        self.ticks.append(_Tick(float(w.time), float(w.ego.speed), control_to_acc(c.throttle, c.steer, c.brake)[0],
                                control_to_acc(e.throttle, e.steer, e.brake)[0], str(debug.get("reason")),
                                (float(w.ego.x), float(w.ego.y)), float(debug.get("v_des", np.nan)), float(lat)))
        return c

    def destroy(self) -> None:
        self.agent.destroy()
        self.expert.destroy()


def _braking_run_start(acc: np.ndarray) -> int | None:
    """Index where the unbroken run of braking (``acc < BRAKE_ACC``) that ends at the last entry began;
    None when the last entry is not a brake."""
    if len(acc) == 0 or acc[-1] >= BRAKE_ACC:
        return None
    start = len(acc) - 1
    while start > 0 and acc[start - 1] < BRAKE_ACC:
        start -= 1
    return start


def brake_lead_s(t: np.ndarray, acc: np.ndarray, t_hit: float) -> float | None:
    """Seconds before ``t_hit`` at which the run of braking (``acc < BRAKE_ACC``) that lasts up to the
    collision's tick began; None when the command at the last tick up to ``t_hit`` was not a brake."""
    t, acc = np.asarray(t, float), np.asarray(acc, float)
    before = t <= t_hit + 1e-9
    start = _braking_run_start(acc[before])
    return None if start is None else float(t_hit - t[before][start])


def _collision_report(world, col, ticks: list[_Tick], window_s: float) -> dict:
    ego_xy, ego_yaw = np.array([world.ego.x, world.ego.y]), float(world.ego.yaw)
    rep: dict[str, Any] = {"kind": col.kind, "actor": int(col.actor_id), "t": float(world.time),
                           "ego_speed": float(world.last_events.speed)}
    other_yaw, other_speed = None, None
    if col.kind == "vehicle":
        other_yaw, other_speed = float(world.fleet.yaw[col.actor_id]), float(world.fleet.v[col.actor_id])
    elif col.kind == "pedestrian":
        other_yaw = float(world.crowd.yaw[col.actor_id])
    rep["xy"] = [float(col.x), float(col.y)]  # the actor's world centre (what the scorer records)
    rep["rel_xy"] = [float(v) for v in world_to_ego(np.array([[col.x, col.y]]), ego_xy, ego_yaw)[0]]
    if other_yaw is not None:
        d = other_yaw - ego_yaw
        rep["rel_heading_deg"] = float(np.degrees(np.arctan2(np.sin(d), np.cos(d))))
    rep["other_speed"] = other_speed
    win = [k for k in ticks if k.t > rep["t"] - window_s - 1e-9]
    t = np.array([k.t for k in win])
    a, e = np.array([k.agent_acc for k in win]), np.array([k.expert_acc for k in win])
    rep["expert_brake_lead_s"] = brake_lead_s(t, e, rep["t"])
    rep["agent_brake_lead_s"] = brake_lead_s(t, a, rep["t"])
    # the window's braking time of the expert, and the part of it where the agent did not brake
    rep["expert_brake_s"] = float(np.sum(e < BRAKE_ACC) * world.dt)
    rep["missed_brake_s"] = float(np.sum((e < BRAKE_ACC) & (a >= BRAKE_ACC)) * world.dt)
    start = _braking_run_start(e)
    # why the expert braked (its binding constraint when the run began), else what it drove for last
    rep["expert_reason"] = win[start].reason if start is not None else (win[-1].reason if win else None)
    rep["history"] = {"t": t.round(2).tolist(), "speed": [round(k.speed, 2) for k in win],
                      "agent_acc": a.round(3).tolist(), "expert_acc": e.round(3).tolist(),
                      "reason": [k.reason for k in win]}
    return rep


def stall_reports(ticks: list[_Tick], dt: float, stall_s: float, speed_ms: float) -> list[dict]:
    """Every maximal run of ticks with the agent below ``speed_ms`` (the blocked rule's speed) lasting
    ≥ ``stall_s``."""
    slow = np.array([k.speed < speed_ms for k in ticks], bool)
    if not slow.any():
        return []
    edges = np.diff(np.r_[0, slow.astype(np.int8), 0])
    out = []
    for i0, i1 in zip(np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]):
        if (i1 - i0) * dt < stall_s - 1e-9:
            continue
        run = ticks[i0:i1]
        e = np.array([k.expert_acc for k in run])
        a = np.array([k.agent_acc for k in run])
        go = (e > 0.0) & (np.array([k.expert_v_des for k in run]) >= MIN_GO_SPEED_MS)
        lat = np.array([k.route_lat_m for k in run])
        reasons: dict[str, float] = {}  # seconds
        for k, g in zip(run, go):
            if not g:  # what held the expert (its binding constraint on the ticks it did not ask to go)
                reasons[k.reason] = round(reasons.get(k.reason, 0.0) + dt, 3)
        expert_go_s = float(go.sum() * dt)
        out.append({
            "t": run[0].t, "duration_s": float(len(run) * dt), "xy": list(run[0].xy),
            "ended": "moved" if i1 < len(ticks) else "route_end",
            "expert_go_s": expert_go_s,
            "expert_first_go_s": float(np.argmax(go) * dt) if go.any() else None,
            "agent_go_s": float((a > 0.0).sum() * dt),
            "route_lat_m": float(lat[np.argmax(np.abs(lat))]),  # the largest offset from the route (right > 0)
            "expert_hold_s": dict(sorted(reasons.items(), key=lambda kv: -kv[1])),
            "class": "agent_stuck" if expert_go_s >= MIN_GO_S - 1e-9 else "both_waited",
        })
    return out


def diagnose_route(agent_name: str, agent_config: Any, suite, job, expert_config: dict | None = None,
                   window_s: float = 3.0, stall_s: float = 10.0) -> dict:
    """One (route, repetition): the LB record's scores and infraction counts per kind (as the record
    spells them), a report per collided actor and per stall."""
    route = suite.route(job.route_id)
    scenarios = [s.as_json() for s in suite.scenario_defs.get(route.id, [])]
    world = world_for(suite, route.town)
    reports: list[dict] = []
    seen: set[tuple[str, int]] = set()
    holder: dict[str, ShadowedAgent] = {}

    def make() -> ShadowedAgent:
        holder["a"] = ShadowedAgent(load_agent(agent_name, agent_config),
                                    load_agent("autopilot", dict(recipe_expert() if expert_config is None else expert_config)))
        return holder["a"]

    def on_tick(w) -> None:
        for col in w.last_events.collisions:
            key = (col.kind, int(col.actor_id))
            if key not in seen:
                seen.add(key)
                reports.append(_collision_report(w, col, holder["a"].ticks, window_s))

    rules = suite.rules_for()
    rec = drive_record(world, make, rules, route.id, route.keypoints, job.index, job.seed, scenarios, on_tick)
    counted = rec.get("extras", {}).get("positions", {})
    for r in reports:
        # the leaderboard counts a contact once (CollisionTest's filters): was this first contact one it counted?
        r.update(route=route.id, repetition=job.repetition, counted=any(
            abs(p[2] - r["t"]) < 1e-6 and abs(p[3] - r["xy"][0]) < 1e-6 and abs(p[4] - r["xy"][1]) < 1e-6
            for p in counted.get(KIND_KEY[r["kind"]], [])))
    stalls = stall_reports(holder["a"].ticks, float(world.dt), stall_s, rules.blocked_speed_ms)
    for st in stalls:
        st.update(route=route.id, repetition=job.repetition)
    return {"route": route.id, "repetition": job.repetition, "scores": rec["scores"],
            "length_m": float(world.route.length), "status": rec.get("status"),
            "infractions": {k: len(v) for k, v in rec["infractions"].items()}, "collisions": reports,
            "stalls": stalls}


def _diagnose_job(args: tuple) -> dict:
    agent_name, agent_config, bench_path, suite_name, job, expert_config, window_s, stall_s = args
    return diagnose_route(agent_name, agent_config, load_benchmarks(bench_path).suite(suite_name), job,
                          expert_config, window_s, stall_s)


def summarize(routes: list[dict]) -> dict:
    """Counts per kind, split by whose error each collision looks like: ``missed`` (the expert braked
    for ≥ ``MIN_BRAKE_S`` of the window while the agent did not: imitation), ``expert_late``
    (the expert braked for less than that: the label itself came late), and the rest (both braked);
    stalls by class, with their standing time and the part of it the expert would have driven."""
    cols = [c for r in routes for c in r["collisions"]]
    out: dict[str, Any] = {"routes": len(routes), "km": round(sum(r["length_m"] for r in routes) / 1000.0, 3)}
    for kind in ("vehicle", "pedestrian", "layout"):
        ks = [c for c in cols if c["kind"] == kind]
        late = [c for c in ks if c["expert_brake_s"] < MIN_BRAKE_S - 1e-9]
        missed = [c for c in ks if c not in late and c["missed_brake_s"] >= MIN_BRAKE_S - 1e-9]
        out[kind] = {
            "collisions": len(ks),
            "counted": sum(1 for c in ks if c["counted"]),
            "missed": len(missed),
            "expert_late": len(late),
            "both_braked": len(ks) - len(late) - len(missed),
            "median_ego_speed": float(np.median([c["ego_speed"] for c in ks])) if ks else None,
        }
    stalls = [s for r in routes for s in r["stalls"]]
    out["stalls"] = {
        "stalls": len(stalls),
        "agent_stuck": sum(1 for s in stalls if s["class"] == "agent_stuck"),
        "both_waited": sum(1 for s in stalls if s["class"] == "both_waited"),
        "standing_s": round(sum(s["duration_s"] for s in stalls), 1),
        "expert_go_s": round(sum(s["expert_go_s"] for s in stalls), 1),
        "records_blocked": sum(1 for r in routes if r.get("status") == "Failed - " + FAIL_BLOCKED),
    }
    return out


def diagnose_suite(agent_name: str, suite_name: str, *, agent_config: Any = None, expert_config: dict | None = None,
                   repetitions: int | None = 1, workers: int = 1, benchmarks_path: str | Path | None = None,
                   window_s: float = 3.0, stall_s: float = 10.0, route_ids: list[str] | None = None) -> dict:
    """:func:`diagnose_route` over a suite's records (optionally only ``route_ids``), in parallel."""
    if window_s <= 0 or not np.isfinite(window_s):
        raise ValueError(f"window_s must be a positive number of seconds, got {window_s!r}")
    if not (stall_s > 0 and np.isfinite(stall_s)):
        raise ValueError(f"stall_s must be a positive number of seconds, got {stall_s!r}")
    expert_config = recipe_expert() if expert_config is None else dict(expert_config)
    bench = load_benchmarks(benchmarks_path)
    suite = bench.suite(suite_name)
    jobs = suite_jobs(suite, repetitions)
    if route_ids is not None:
        want = {str(r) for r in route_ids}
        unknown = sorted(want - {j.route_id for j in jobs})
        if unknown:
            raise ValueError(f"route_ids: {unknown} not in suite {suite_name!r}")
        jobs = [j for j in jobs if j.route_id in want]
    # as the runner does: an agent that cannot be built is one AgentSetupError before any route, not a
    # worker's crash after the leaderboard has scored it "Agent couldn't be set up"
    preflight_agent(agent_factory(agent_name, agent_config))
    if workers <= 1 or len(jobs) <= 1:
        routes = [diagnose_route(agent_name, agent_config, suite, j, expert_config, window_s, stall_s) for j in jobs]
    else:
        path = str(bench.path) if bench.path is not None else None
        with mp.get_context("spawn").Pool(min(workers, len(jobs))) as pool:
            routes = pool.map(_diagnose_job, [(agent_name, agent_config, path, suite_name, j, expert_config, window_s,
                                               stall_s) for j in jobs], chunksize=1)
    return {"suite": suite_name, "agent": agent_name, "agent_config": agent_config,
            "expert_config": expert_config, "window_s": window_s, "stall_s": stall_s,
            "summary": summarize(routes), "routes": routes}


def parse_expert_config(text: str | None) -> dict | None:
    """``--expert``'s JSON object of autopilot options (None: the recipe's DAgger expert)."""
    return parse_json_object(text, "--expert", "autopilot options")


def format_report(doc: dict) -> str:
    """The text the ``diagnose`` commands print: a line per collision and per stall, then the summary."""

    def lead(v: float | None) -> str:
        return "-" if v is None else f"{v:.1f}s"

    lines = []
    for r in doc["routes"]:
        for c in r["collisions"]:
            lines.append(f"route {c['route']} rep {c['repetition']} t={c['t']:6.1f} {c['kind']:>10} {c['actor']:>4} "
                         f"v={c['ego_speed']:.1f} rel=({c['rel_xy'][0]:+.1f},{c['rel_xy'][1]:+.1f}) "
                         f"expert brake {lead(c['expert_brake_lead_s'])} ({c['expert_reason']}) agent brake "
                         f"{lead(c['agent_brake_lead_s'])} missed {c['missed_brake_s']:.1f}s")
        for st in r["stalls"]:
            held = ", ".join(f"{k} {v:.0f}s" for k, v in list(st["expert_hold_s"].items())[:3])
            lines.append(f"route {st['route']} rep {st['repetition']} t={st['t']:6.1f}      stall {st['duration_s']:5.1f}s "
                         f"at ({st['xy'][0]:.0f},{st['xy'][1]:.0f}) off route {st['route_lat_m']:+.1f}m {st['class']}: expert asked "
                         f"to go {st['expert_go_s']:.1f}s (first after {lead(st['expert_first_go_s'])}), held for {held or '-'}")
    lines.append(json.dumps(doc["summary"], indent=1))
    return "\n".join(lines)
