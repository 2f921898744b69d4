"""Shared machinery of the junction scenarios (7, 8, 9, 10): a vehicle on another approach of the
junction the route crosses, timed to meet the ego there (LB 1.0's ``SyncArrival``).

At the trigger the scenario finds the route's crossing (the junction ahead; ``junction_entry_index``
of the suite generator's params when given), the ego's connector, and the connectors of the other approaches
that conflict with it (:func:`~tt_envs.scenarios.tools.conflicting_connectors`). Each tick until the
actor is spawned it estimates the ego's arrival time ``t_e`` at the conflict point
(:func:`~tt_envs.scenarios.tools.eta`) and spawns the actor, on the approach lane feeding the chosen
connector, where it would reach its own conflict point ``lead_s`` before the ego at ``speed_ms``
(default 0.8 × the lane limit, ≤ 10 m/s); when that place lies farther back than the approach offers
it waits for the ego to come closer. Then, until the actor is :data:`SYNC_FREEZE_M` from its stop
line, its speed cap is re-set every tick to the speed that keeps the appointment; past that it keeps
its speed, and once it has left its connector it is ordinary traffic again.

Spawning is by construction collision free (:func:`~tt_envs.scenarios.tools.spawn_clear`); actors
that must not stop (the red-light runner) are only spawned where nobody queues before the line.
Background vehicles yield to the actors through the fleet's junction clearance like to anyone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tt_envs.scenarios.base import Scenario, ego_route_s, param
from tt_envs.scenarios.tools import (
    Crossing,
    back_along,
    conflict_point,
    conflicting_connectors,
    eta,
    find_crossing,
    spawn_vehicle,
)
from tt_envs.traffic.signals import RED
from tt_envs.traffic.vehicles import IDM_COMFORT_DECEL, VehicleFleet

#: Farthest an actor is spawned before its stop line (m).
MAX_SPAWN_BEFORE_LINE_M = 60.0
#: Nearest an actor is spawned before its stop line (m).
MIN_SPAWN_BEFORE_LINE_M = 6.0
#: Below this distance to its stop line the actor stops re-timing itself and keeps its speed (m).
SYNC_FREEZE_M = 8.0
#: An actor that could only reach its conflict point this much after the ego is not spawned (s).
LATE_S = 2.0
#: Sync speeds stay within [SYNC_MIN_SHARE · speed, lane limit].
SYNC_MIN_SHARE = 0.4


@dataclass
class _Plan:
    connector: int
    approach: int
    lanes: list[int]  # approach lane, connector, exit lane
    s_actor: float  # conflict point on the connector (or 0 for an entry appointment)
    ego_s: float  # route distance of the ego's appointment (conflict point or its stop line)
    max_back: float  # farthest spawn before the stop line


class JunctionScenario(Scenario):
    """Base of scenarios 7–10. Subclasses set the class attributes and :meth:`candidates`."""

    ignore_signals = False
    default_vehicles = 1
    default_lead_s = 0.0
    #: "conflict": meet the ego at the conflict point; "entry": reach the stop line with the ego
    appointment = "conflict"
    #: which approaches the actors come from: "crossing" (perpendicular) or "opposite"
    relation = "crossing"

    def configure(self, p) -> None:
        self.n_vehicles = int(param(p, "vehicles", self.default_vehicles, 1, 4))
        self.lead_s = param(p, "lead_s", self.default_lead_s, -5.0, 10.0)
        self.speed = param(p, "speed_ms", -1.0, -1.0, 30.0)
        self.timeout_s = param(p, "timeout_s", 60.0, 1.0, 3600.0)

    def setup(self, world) -> None:
        self.pending: list[_Plan] = []
        self.actors: list[tuple[int, _Plan]] = []
        self.released: set[int] = set()
        self._before_exit: dict[int, set[int]] = {}
        self.blocked = ""  # why the last spawn attempt failed

    # --- subclass hooks --------------------------------------------------------------------------
    def candidates(self, world, cx: Crossing) -> list[int]:
        """Connectors the actors may take (conflicting with the ego's), preferred first."""
        return conflicting_connectors(world.cmap, world.fleet.conf, cx, self.relation)

    @classmethod
    def feasible_on(cls, cmap, route, trigger_index: int, params=None) -> tuple[bool, str]:
        """Whether this scenario can create its conflict at that place of the route (a junction with
        a conflicting movement on a suitable approach), and why not."""
        cx = find_crossing(cmap, route, int(trigger_index), params)
        if cx is None:
            return False, "no junction near the trigger"
        if not conflicting_connectors(cmap, VehicleFleet(cmap).conf, cx, cls.relation):
            return False, "no conflicting movement at the junction (no suitable approach)"
        return True, ""

    def gate(self, world, cx: Crossing, plan: _Plan, states: np.ndarray) -> bool:
        """Whether the actor may be spawned now (signal conditions)."""
        return True

    # --- life cycle ------------------------------------------------------------------------------
    def start(self, world) -> None:
        cm = world.cmap
        cx = find_crossing(cm, world.route, self.trigger_index, self.params)
        if cx is None:
            self.finish(world, "no junction near the trigger")
            return
        self.cx = cx
        self.info.update(junction=cx.junction, ego_connector=cx.connector, entry_index=cx.entry)
        r = world.route
        plans = []
        for c in self.candidates(world, cx):
            preds = [int(q) for q in cm.predecessors(c) if cm.lane_junction[q] < 0]
            succ = [int(q) for q in cm.successors(c)]
            if not preds or not succ:
                continue
            s_e, s_a, _ = conflict_point(cm, cx.connector, c)
            if self.appointment == "entry":
                s_e, s_a = 0.0, 0.0
            app = preds[0]
            _, _, _, gone = back_along(cm, app, float(cm.lane_length[app]), MAX_SPAWN_BEFORE_LINE_M)
            plans.append(_Plan(c, int(cm.lane_approach[c]), [app, c, succ[0]], s_a, float(r.s_along[cx.entry]) + s_e, gone))
        if not plans:
            self.finish(world, "no conflicting movement at the junction (no suitable approach)")
            return
        order = self.rng.permutation(len(plans))
        self.pending = [plans[k] for k in order]

    def update(self, world) -> None:
        if world.time - self.trigger_time > self.timeout_s:
            self.finish(world, "timeout")
            return
        es = ego_route_s(world)
        states = world.signals.approach_states(world.time)
        if self.pending and len(self.actors) < self.n_vehicles:
            self._try_spawn(world, es, states)
        self._sync(world, es)
        if not self.pending and len(self.released) == len(self.actors):
            self.finish(world, "done" if self.actors else self.info.get("late", "no actor"))

    def _cruise(self, world) -> float:
        cm = world.cmap
        return max(world.ego.speed, 0.8 * float(cm.lane_speed[self.cx.connector]))

    def _actor_speed(self, world, plan: _Plan) -> float:
        if self.speed > 0.0:
            return self.speed
        return min(0.8 * float(world.cmap.lane_speed[plan.lanes[0]]), 10.0)

    def _try_spawn(self, world, es: float, states: np.ndarray) -> None:
        cm, f = world.cmap, world.fleet
        used = {p.approach for _, p in self.actors}
        for plan in list(self.pending):
            if es >= plan.ego_s - 1.0:  # the ego is already there: too late for this one
                self.pending.remove(plan)
                why = f" ({self.blocked})" if self.blocked else ""
                self.info["late"] = f"ego reached the junction before an actor could be spawned{why}"
                continue
            if plan.approach in used or not self.gate(world, self.cx, plan, states):
                continue
            v_a = self._actor_speed(world, plan)
            t_e = eta(plan.ego_s - es, world.ego.speed, self._cruise(world)) - self.lead_s
            before_line = v_a * max(t_e, 0.0) - plan.s_actor
            if before_line > plan.max_back:
                continue  # wait for the ego to come closer
            before_line = max(before_line, MIN_SPAWN_BEFORE_LINE_M)
            v_max = float(cm.lane_speed[plan.lanes[0]])
            if (before_line + plan.s_actor) / v_max > t_e + self.lead_s + LATE_S:
                self.blocked = "the actor could not reach the junction in time"
                continue  # it could only arrive well after the ego: wait for the next chance (or none)
            app = plan.lanes[0]
            lane, s, lanes, _ = back_along(cm, app, float(cm.lane_length[app]), before_line)
            path = lanes[1:] + plan.lanes[1:]
            v0 = self._sync_speed(world, v_a, before_line + plan.s_actor, t_e, plan)
            if not self.ignore_signals and cm.approach_control[plan.approach] == 2:  # it must stop: with room
                v0 = min(v0, math.sqrt(2.0 * IDM_COMFORT_DECEL * max(before_line - 2.0, 0.5)))
            if self.ignore_signals and not self._run_free(world, [lane] + path[:-2], lane, s):
                self.blocked = "vehicles queue before the actor's stop line"
                continue
            i = spawn_vehicle(world, lane, s, v0, path, ignore_signals=self.ignore_signals, speed_override=v0)
            if i < 0:
                self.blocked = "no clear place to spawn the actor"
                continue
            self.pending.remove(plan)
            self.actors.append((i, plan))
            self._before_exit[i] = set(path[:-1]) | {lane}
            self.vehicles.append(i)
            used.add(plan.approach)
            self.info.setdefault("actors", []).append(
                dict(vehicle=i, connector=plan.connector, approach=plan.approach, spawn_time=float(world.time),
                     spawn_xy=tuple(map(float, f.xy[i])), before_line=float(before_line), ego_eta=float(t_e + self.lead_s))
            )
            if len(self.actors) >= self.n_vehicles:
                self.pending = []
                return
        # nothing left to wait for
        if len(self.actors) >= self.n_vehicles:
            self.pending = []

    def _run_free(self, world, lanes: list[int], lane: int, s: float) -> bool:
        """No vehicle between (lane, s) and the stop line (so the actor can go through)."""
        f = world.fleet
        for ln in lanes:
            on = f.lane == ln
            if ln == lane:
                on &= f.s > s
            if on.any():
                return False
        return True

    def _sync_speed(self, world, v_a: float, d_actor: float, t_e: float, plan: _Plan) -> float:
        v_max = float(world.cmap.lane_speed[plan.lanes[0]])
        v = d_actor / max(t_e, 0.3)
        return float(min(max(v, SYNC_MIN_SHARE * v_a), v_max))

    def _sync(self, world, es: float) -> None:
        f = world.fleet
        for i, plan in self.actors:
            if i in self.released:
                continue
            if int(f.lane[i]) not in self._before_exit[i]:  # past its connector: ordinary traffic
                f.clear_overrides(i)
                self.released.add(i)
                self.info.setdefault("released", []).append((i, float(world.time)))
                continue
            # distance to the stop line (start of the connector) along the actor's path
            hit = np.flatnonzero(f.path[i] == plan.connector)
            if not len(hit):
                continue
            to_line = float(f.path_offsets()[i, hit[0]])
            if to_line < SYNC_FREEZE_M or es >= plan.ego_s:
                continue  # keep the current speed through the junction
            v_a = self._actor_speed(world, plan)
            t_e = eta(plan.ego_s - es, world.ego.speed, self._cruise(world)) - self.lead_s
            f.set_speed_override(i, self._sync_speed(world, v_a, to_line + plan.s_actor, t_e, plan))


def signalized(cx: Crossing) -> bool:
    return cx.control == 1


def ego_not_red(cx: Crossing, states: np.ndarray) -> bool:
    """The ego's approach is not red (or not signalized)."""
    return cx.approach < 0 or not signalized(cx) or states[cx.approach] != RED
