"""The privileged rule-based expert: pure pursuit on the dense route, a speed planner, and forecasts.

``Autopilot`` (``privileged = True``) reads the whole :class:`~tt_envs.world.World` every tick, as
CARLA's autopilots read ``CarlaDataProvider``. It is the reference driver that drives the leaderboard
routes with (almost) no infraction, and the data collector's fallback expert.

Lateral: pure pursuit from the rear axle on the dense route, look-ahead ``2.5 m + 0.35 s · v``
(:attr:`AutopilotConfig.lookahead_m`, ``lookahead_s``), the wheel angle ``atan(2 L sin α / L_d)``
divided by the ego's ``max_steer_angle`` (positive steer = right, as in ``tt_envs.ego_dynamics``).

Longitudinal: a target speed that is the minimum of

* the route's speed profile: lane speed limit (``cmap.lane_speed`` of each route point's lane), and
  ``sqrt(a_lat / |curvature|)`` on bends, reached with a comfortable deceleration;
* traffic lights on the route: stop (front bumper ``stop_line_margin_m`` before the stop line) on
  red; on yellow, decided once per yellow: stop when a comfortable stop is possible, else go when
  the rear clears the line before red at the speed the route allows there, else stop if at all possible;
  with the front already past the line at red, committed only once the rear point (the point the
  red-light rule tracks) is within ``red_rear_margin_m`` of it, else stop where it is (rare for the
  expert, in a queue stopped across the line; common in the states of a DAgger clone that overshot
  its stop, which the expert labels);
* stop signs: a full stop (``stop_sign_dwell_s``) with the centre inside the trigger area, then go
  when the forecasts say the junction is free (each pass of a sign counts, routes may pass twice);
* obstacles now in the route corridor ahead (vehicles, pedestrians on the carriageway): an
  IDM-like gap (``gap_min_m`` + ``headway_s`` · v) to the obstacle's speed along the route;
* forecast conflicts: every vehicle near the ego is rolled out along its own lane path for
  ``horizon_s`` (its speed, its acceleration if speeding up, a stop at its stop line when its light
  or sign says so, a start when it holds a junction clearance or may get one), every pedestrian on
  the carriageway along its walking segment; the ego is rolled out along the route at its "go"
  speed profile; when an actor's body overlaps the ego corridor at a time the ego would be there
  (± ``*_time_buffer_s``, + ``yield_hold_s`` while already yielding to it: hysteresis), the ego
  plans to stop before that actor's first corridor point still ahead of its front bumper. Conflicts
  inside the next junction are waited out at its stop line ("don't block the box"), conflicts on a
  lane change before the change starts (wait for a gap). Once the front bumper is past the near
  edge of the predicted collision zone the ego is committed and keeps going.

then a speed controller ``a = a_ff + k_v (v_des - v)`` with a feed-forward of the binding
constraint, turned into throttle / brake by inverting the ego's longitudinal model. A hazard inside
the corridor that needs more than ``hazard_decel`` is an emergency brake (throttle 0, brake 1),
Roach's expert's hazard rule (SPEC §7) adapted: ``self.debug["hazard"]`` says when, and
``self.debug`` also names the binding constraint (``reason``, ``actor``) for data collection.

Known limit: the stop-sign rule looks 20 m ahead at one point, not at CARLA's every point of the
20 m, so a stop sign whose area the ego never enters can still be reported as passed. Its scores are
in the README's results.

Everything per tick is whole-array numpy over the actors near the ego (no per-actor Python loops).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pydantic import Field

from tt_leaderboard.agent import Agent, Control
from tt_envs.config import ConfigModel
from tt_envs.geometry import boxes_overlap_cross, points_in_boxes
from tt_envs.traffic.signals import GREEN, RED, YELLOW

__all__ = ["Autopilot", "AutopilotConfig", "CONFLICT_REASONS", "HAZARD_REASONS"]

#: ``debug["reason"]`` of a forecast conflict with a crossing / merging actor (``conflict_{kind}``)
CONFLICT_REASONS = ("conflict_vehicle", "conflict_pedestrian")
#: the reasons whose constraint brakes fully when it needs more than ``hazard_decel``
HAZARD_REASONS = ("obstacle_vehicle", "obstacle_pedestrian") + CONFLICT_REASONS


class AutopilotConfig(ConfigModel):
    """The autopilot's parameters (``load_agent("autopilot", {...})``); unknown keys are an error."""

    # lateral
    lookahead_m: float = 2.5
    lookahead_s: float = 0.35
    lookahead_max_m: float = 12.0
    # speed profile
    speed_factor: float = 1.0  # of the lane speed limit
    max_speed: float = 15.0
    lateral_accel: float = 2.5  # on bends (m/s^2)
    comfort_decel: float = 2.5  # planned deceleration (m/s^2)
    accel: float = 2.0  # planned / maximum acceleration (m/s^2)
    hazard_decel: float = 6.0  # beyond this needed deceleration: emergency brake
    speed_gain: float = 1.5  # k_v (1/s)
    # signals and stop signs
    stop_line_margin_m: float = 1.0  # front bumper before the stop line at red
    red_rear_margin_m: float = 0.5  # past the line at red: committed once the rear is this close to it
    yellow_comfort_decel: float = 3.0
    yellow_max_decel: float = 7.0
    yellow_go_min_speed_ms: float = Field(0.5, gt=0.0, allow_inf_nan=False)  # a "go" on yellow is dropped once the ego stands below this
    stop_sign_centre_m: float = 3.0  # centre this far before the stop line at a stop sign
    stop_sign_dwell_s: float = 0.5
    # obstacles / forecasts
    horizon_s: float = 5.0  # vehicle forecasts
    # pedestrians are slow and walk straight segments: follow them to the segment's end (≤ ~35 m)
    pedestrian_horizon_s: float = 30.0
    pedestrian_step_s: float = 0.5
    pedestrian_obstacle_s: float = 6.0  # a pedestrian in the corridor also blocks where it walks this soon
    horizon_step_s: float = 0.25
    path_ahead_m: float = 80.0
    vehicle_radius_m: float = 80.0
    pedestrian_radius_m: float = 45.0
    vehicle_lat_margin_m: float = 0.4
    vehicle_lon_margin_m: float = 0.6
    pedestrian_lat_margin_m: float = 0.6
    pedestrian_lon_margin_m: float = 1.0
    vehicle_time_buffer_s: float = 0.8
    pedestrian_time_buffer_s: float = 1.2
    gap_min_m: float = 2.0  # standstill gap to a lead (front bumper to its body)
    headway_s: float = 0.8
    start_accel: float = 2.0  # assumed acceleration of a stopped vehicle holding a clearance
    yield_hold_s: float = 1.0  # extra time buffer for an actor we are already yielding to
    yield_until_clear: bool = True  # ... and keep yielding to it until its forecast leaves our corridor
    debug: bool = False  # keep the conflict arrays of the last tick in self.debug_conflicts
    deadlock_s: float = 8.0  # stopped this long by a stopped actor: stop predicting it to start
    # ... and a standing vehicle in the corridor that the ego's footprint swept along its path clears by
    # this margin is no obstacle: the ego creeps past it at deadlock_creep_ms (a left turn stuck in
    # the box facing an oncoming vehicle that waits for it)
    deadlock_clearance_m: float = 0.25
    deadlock_creep_ms: float = 2.0
    # off the route by more than off_route_m (fully at twice it), the actor corridor starts at the ego and
    # merges back into the route over max(off_route_merge_m, off_route_merge_per_m * offset) metres
    # (the route planner's lane change: 15 m per 3.5 m lane)
    off_route_m: float = Field(1.0, gt=0.0, allow_inf_nan=False)
    off_route_merge_m: float = Field(10.0, gt=0.0, allow_inf_nan=False)
    off_route_merge_per_m: float = Field(4.3, gt=0.0, allow_inf_nan=False)

@dataclass(frozen=True)
class _Corridor:
    """The route corridor ahead of the ego in one tick (``lo:hi`` of the route): points ``P`` (shifted
    towards the ego when it is off the route), their tangents ``T`` and normals ``N``, ego-centre arcs
    ``S`` and headings ``yawP``; the ego's half width along it ``W2v`` and half length ``half``; its go
    plan (arc ``s_f`` reached at time ``t_f``); the forecast times ``taus``; the junction and lane-change
    holds ahead."""

    P: np.ndarray
    T: np.ndarray
    N: np.ndarray
    S: np.ndarray
    yawP: np.ndarray
    W2v: np.ndarray
    t_f: np.ndarray
    s_f: np.ndarray
    half: float
    taus: np.ndarray
    hold: tuple[float, float] | None
    lc_hold: tuple[float, float] | None

    def ego_arc(self, t: np.ndarray) -> np.ndarray:
        """The go plan's ego-centre arc at times ``t`` (beyond the plan: its last point)."""
        return np.interp(t, self.t_f, self.s_f)


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


class Autopilot(Agent):
    """Privileged rule-based expert (see the module docstring)."""

    name = "autopilot"
    privileged = True

    def setup(self, config) -> None:
        self.cfg = AutopilotConfig.from_dict(config)
        self._route = None
        self.debug: dict = {}

    def sensors(self) -> list[dict]:
        return [
            {"type": "sensor.other.gnss", "id": "GPS", "x": 0.0, "y": 0.0, "z": 0.0, "roll": 0.0, "pitch": 0.0, "yaw": 0.0},
            {"type": "sensor.other.imu", "id": "IMU", "x": 0.0, "y": 0.0, "z": 0.0, "roll": 0.0, "pitch": 0.0, "yaw": 0.0},
            {"type": "sensor.speedometer", "id": "SPEED"},
        ]

    def set_world(self, world) -> None:
        super().set_world(world)
        self._route = None

    # --- per-route precomputation -----------------------------------------------------------------
    def _prepare(self) -> None:
        w = self.world
        r = w.route
        m = w.cmap
        c = self.cfg
        self._route = r
        n = len(r.xy)
        self._t = np.column_stack([np.cos(r.yaw), np.sin(r.yaw)])
        self._nrm = np.column_stack([-np.sin(r.yaw), np.cos(r.yaw)])
        # curvature over +-2 points
        i0 = np.clip(np.arange(n) - 2, 0, n - 1)
        i1 = np.clip(np.arange(n) + 2, 0, n - 1)
        ds = np.maximum(r.s_along[i1] - r.s_along[i0], 1e-3)
        kappa = np.abs(_wrap(r.yaw[i1] - r.yaw[i0])) / ds
        # a bend also slows the points a few metres around it
        kp = np.pad(kappa, 3, mode="edge")
        k = np.lib.stride_tricks.sliding_window_view(kp, 7).max(axis=1)
        v_curve = np.sqrt(c.lateral_accel / np.maximum(k, 1e-4))
        self._v_lim = np.minimum(np.minimum(m.lane_speed[r.lane] * c.speed_factor, v_curve), c.max_speed)
        # junction entries on the route: (s of the stop line, approach, control)
        lanes = r.lane
        conn = m.lane_junction[lanes] >= 0
        entry = np.nonzero(conn & np.r_[True, lanes[1:] != lanes[:-1]])[0]
        stops = []
        spans = []  # (s entry, s exit) of every junction the route drives through
        for i in entry:
            a = int(m.lane_approach[lanes[i]])
            jn = int(m.lane_junction[lanes[i]])
            jend = i
            while jend + 1 < n and m.lane_junction[lanes[jend + 1]] == jn:
                jend += 1
            s_exit = float(r.s_along[jend])
            if a < 0:
                spans.append((float(r.s_along[i]), s_exit))
                continue
            p0 = m.approach_stop_line[a, 0]
            base = max(i - 15, 0)
            d = (r.xy[base : i + 4] - p0) @ m.approach_direction[a]
            j = np.nonzero(d >= 0)[0]
            if len(j) and j[0] > 0:
                jj = base + j[0]
                d0, d1 = d[j[0] - 1], d[j[0]]
                s = r.s_along[jj - 1] + (0 - d0) / max(d1 - d0, 1e-9) * (r.s_along[jj] - r.s_along[jj - 1])
            else:
                s = float(r.s_along[i])
            spans.append((float(s), s_exit))
            if s <= 0.5:
                continue  # the route starts past this line
            stops.append((float(s), a, int(m.approach_control[a])))
        self._spans = np.array(spans, float).reshape(-1, 2)
        lc = np.isin(r.option, (5, 6))
        edges = np.diff(np.r_[0, lc.astype(np.int8), 0])
        st_i, en_i = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0] - 1
        self._lane_changes = np.column_stack([r.s_along[st_i], r.s_along[en_i]]) if len(st_i) else np.zeros((0, 2))
        self._stops = stops
        self._stop_boxes = {a: m.approach_trigger_box[a] for _s, a, ctrl in stops if ctrl == 2}
        self._stop_done: set[int] = set()  # indices into self._stops (a route may pass a sign twice)
        self._stop_since: dict[int, float] = {}
        self._idx = 0
        self._yellow: dict[int, str] = {}
        self._yield: dict[str, np.ndarray] = {}  # per kind: actors we are yielding to (hysteresis)
        self._released: set[int] = set()  # standing vehicles the deadlock breaker lets us creep past
        self._stopped_time = 0.0

    # --- main step ------------------------------------------------------------------------------
    def run_step(self, input_data, timestamp) -> Control:
        if self.world is None:
            raise RuntimeError("autopilot: privileged agent without a world; call set_world(world) first")
        if self._route is not self.world.route:
            self._prepare()
        return self.control()

    def control(self) -> Control:
        """This tick's control: pure pursuit on the route for the steering; for the speed, the binding
        one of the constraints (speed limits, route end, lights and stop signs, actors) through the
        speed controller (the module docstring)."""
        v = float(self.world.ego.speed)
        idx, s_ego = self._locate()
        steer = self._steer(s_ego, v)
        cons = self._route_constraints(idx, s_ego)
        static_stop = self._signal_constraints(idx, s_ego, v, cons)
        cons.extend(self._actor_constraints(idx, s_ego, v, static_stop))
        return self._speed_control(cons, v, s_ego, steer)

    def _locate(self) -> tuple[int, float]:
        """(index of the nearest route point, searched a few points behind to 40 ahead of the last one;
        the ego centre's arc length along the route)."""
        e, r = self.world.ego, self._route
        lo = max(self._idx - 3, 0)
        hi = min(self._idx + 40, len(r.xy))
        d2 = (r.xy[lo:hi, 0] - e.x) ** 2 + (r.xy[lo:hi, 1] - e.y) ** 2
        idx = lo + int(np.argmin(d2))
        self._idx = idx
        return idx, float(r.s_along[idx] + (np.array([e.x, e.y]) - r.xy[idx]) @ self._t[idx])

    def _steer(self, s_ego: float, v: float) -> float:
        """Pure pursuit from the rear axle to the route point a speed-dependent look-ahead ahead."""
        c, e, r = self.cfg, self.world.ego, self._route
        p = e.params
        n = len(r.xy)
        rear = np.array([e.x - p.rear_axle_offset * math.cos(e.yaw), e.y - p.rear_axle_offset * math.sin(e.yaw)])
        ld = min(c.lookahead_m + c.lookahead_s * v, c.lookahead_max_m)
        s_look = s_ego - p.rear_axle_offset + ld
        j = int(np.clip(np.searchsorted(r.s_along, s_look), 0, n - 1))
        tgt = r.xy[j]
        if j >= n - 1 and r.s_along[-1] < s_look:  # past the end: aim straight beyond it
            tgt = r.xy[-1] + self._t[-1] * (s_look - r.s_along[-1])
        dx, dy = tgt - rear
        cy, sy = math.cos(e.yaw), math.sin(e.yaw)
        fx, fy = cy * dx + sy * dy, -sy * dx + cy * dy
        dist = max(math.hypot(fx, fy), 1e-3)
        alpha = math.atan2(fy, fx)
        delta = math.atan(2.0 * p.wheelbase * math.sin(alpha) / dist)
        return float(np.clip(delta / p.max_steer_angle, -1.0, 1.0))

    def _route_constraints(self, idx: int, s_ego: float) -> list[tuple]:
        """The speed limits ahead and the route end, each as a constraint ``(distance, target speed,
        v_des, reason, actor / approach id)``."""
        c, r = self.cfg, self._route
        p = self.world.ego.params
        n = len(r.xy)
        cons: list[tuple] = []
        ahead = slice(idx, min(idx + int(c.path_ahead_m) + 1, n))
        s_pts = r.s_along[ahead] - s_ego
        vl = self._v_lim[ahead]
        sp = np.maximum(s_pts - p.length / 2.0, 0.0)  # the front reaches a point's limit first
        vd = np.sqrt(vl**2 + 2.0 * c.comfort_decel * sp)
        k = int(np.argmin(vd))
        cons.append((float(sp[k]), float(vl[k]), float(vd[k]), "speed_limit", -1))
        # route end: stop a few metres past the last point
        d_end = r.length + 3.0 - s_ego
        cons.append((d_end, 0.0, math.sqrt(2.0 * c.comfort_decel * max(d_end, 0.0)), "route_end", -1))
        return cons

    def _signal_constraints(self, idx: int, s_ego: float, v: float, cons: list[tuple]) -> float:
        """Append the stops for red / yellow lights and stop signs ahead to ``cons``; return the
        nearest static stop point (ego-centre arc from ``s_ego``; inf if none) for the go plan."""
        w, c, r = self.world, self.cfg, self._route
        e = w.ego
        p = e.params
        static_stop = math.inf
        states = w.signals.approach_states(w.time)
        ttc = None
        half = p.length / 2.0
        s_front = s_ego + half
        for ks, (s_line, a, ctrl) in enumerate(self._stops):
            if s_line - s_front > 90.0:
                break
            if ctrl == 1:
                d_line = s_line - s_front  # front bumper to the stop line
                st = int(states[a])
                if st == GREEN:
                    self._yellow.pop(ks, None)  # a yellow's decision holds until the next green
                    continue
                if d_line < -0.3:
                    # the front is past the line: committed once the rear point (the one the red-light
                    # rule tracks) is within red_rear_margin_m of it, or after a "go" on this yellow;
                    # else (a late stop overshot the line, a queue stopped across it) stop where it is.
                    # A "go" the ego did not drive (it stands: a DAgger student at the wheel braked)
                    # is stale: kept, it would label "drive through the red" with the rear before the line
                    go = self._yellow.get(ks) == "go"
                    if go and v < c.yellow_go_min_speed_ms:
                        self._yellow.pop(ks)
                        go = False
                    if d_line < c.red_rear_margin_m - p.length or go:
                        continue
                d_stop = d_line - c.stop_line_margin_m  # front bumper to its stop point
                if st == RED:
                    stop = True
                else:
                    # yellow: decided once per yellow (braking late after a "go" is the worst case): go
                    # when stopping is not comfortable and the rear clears the line before red at the
                    # speed the route allows up to there, else stop
                    dec = self._yellow.get(ks)
                    if dec is None:
                        if ttc is None:
                            ttc = w.signals.time_to_change(w.time)
                        j1 = int(np.searchsorted(r.s_along, s_line + half + 0.5)) + 1
                        v_eff = max(min(v, float(self._v_lim[idx : max(j1, idx + 1)].min())), 0.5)
                        t_clear = (d_line + p.length + 0.5) / v_eff
                        need = v * v / (2.0 * max(d_stop, 0.05))
                        if need <= c.yellow_comfort_decel or v < 0.5:
                            dec = "stop"
                        elif t_clear < float(ttc[a]) - 0.3:
                            dec = "go"
                        elif v * v / (2.0 * max(d_line, 0.05)) <= c.yellow_max_decel:
                            dec = "stop"
                        else:
                            dec = "go"
                        self._yellow[ks] = dec
                    stop = dec == "stop"
                if stop:
                    static_stop = min(static_stop, s_line - c.stop_line_margin_m - half - s_ego)
                    cons.append((max(d_stop, 0.0), 0.0, math.sqrt(2.0 * c.comfort_decel * max(d_stop, 0.0)),
                                 "red_light" if st == RED else "yellow_light", a))
            elif ctrl == 2:
                if ks in self._stop_done:
                    continue
                if s_ego > s_line + 1.0:
                    self._stop_done.add(ks)  # passed without the rule firing (e.g. started inside)
                    continue
                box = self._stop_boxes[a]
                inside = bool(points_in_boxes(np.array([[e.x, e.y]]), box[None])[0, 0])
                if inside and v < 0.05:
                    t0 = self._stop_since.setdefault(ks, w.time)
                    if w.time - t0 >= c.stop_sign_dwell_s:
                        self._stop_done.add(ks)
                        continue
                else:
                    self._stop_since.pop(ks, None)
                d_stop = s_line - c.stop_sign_centre_m - s_ego
                static_stop = min(static_stop, d_stop)
                cons.append((max(d_stop, 0.0), 0.0, math.sqrt(2.0 * c.comfort_decel * max(d_stop, 0.0)), "stop_sign", a))
        return static_stop

    def _speed_control(self, cons: list[tuple], v: float, s_ego: float, steer: float) -> Control:
        """The binding constraint (lowest ``v_des``) through ``a = a_ff + k_v (v_des - v)``, inverted to
        throttle / brake; an emergency brake when a hazard needs more than ``hazard_decel``."""
        c, w = self.cfg, self.world
        dmin, vt, vdes, why, who = min(cons, key=lambda x: x[2])
        if vdes < v:
            a_ff = c.comfort_decel * (vt - v) / max(vdes, 0.5)
            a_ff = float(np.clip(a_ff, -1.5 * c.comfort_decel, 0.0))
        else:
            a_ff = 0.0
        a_des = a_ff + c.speed_gain * (vdes - v)
        need = (v * v - vt * vt) / (2.0 * max(dmin, 0.05)) if v > vt else 0.0
        hazard = why in HAZARD_REASONS and need > c.hazard_decel
        a_des = min(a_des, c.accel)
        if hazard:
            throttle, brake = 0.0, 1.0
        elif vdes < 0.05 and v < 0.5:
            throttle, brake = 0.0, 1.0
        else:
            throttle, brake = self._invert(a_des, v)
        if v < 0.1:
            self._stopped_time += w.dt
        else:
            self._stopped_time = 0.0
        self.debug = {"v_des": vdes, "reason": why, "actor": who, "distance": dmin, "hazard": hazard, "s": s_ego, "a_des": a_des}
        return Control(throttle, steer, brake)

    def _invert(self, a_des: float, v: float) -> tuple[float, float]:
        """Throttle / brake that give ``a_des`` under the ego's longitudinal model (tt_envs.ego_dynamics)."""
        p = self.world.ego.params
        drive = p.max_accel if v * p.max_accel <= p.drive_power else p.drive_power / max(v, 1e-6)
        gov = min(max((p.max_speed - v) / p.governor_band, 0.0), 1.0)
        r0 = p.rolling_resistance + p.drag_coeff * v * v
        eb = p.engine_brake_decel * min(1.0, v / p.engine_brake_full_speed)
        coast = -r0 - eb  # throttle 0, brake 0
        if a_des >= coast:
            u = (a_des + r0 + eb) / max(drive * gov + eb, 1e-6)
            return float(np.clip(u, 0.0, 1.0)), 0.0
        b = (coast - a_des) / p.max_brake_decel
        return 0.0, float(np.clip(b, 0.0, 1.0))

    # --- actors -----------------------------------------------------------------------------------
    def _actor_constraints(self, idx: int, s_ego: float, v: float, static_stop: float) -> list:
        """The constraints from vehicles and pedestrians near the ego: obstacles in the corridor ahead
        now, and the first predicted conflict with each actor whose forecast meets the ego's go plan."""
        cor = self._corridor(idx, s_ego, v, static_stop)
        if cor is None:
            return []
        out: list[tuple] = []
        groups = self._actor_groups(cor.taus)
        self.debug_conflicts = []
        for kind, ids, taus_k, xy, yaw, length, width, speed in groups:
            self._group_constraints(cor, v, kind, ids, taus_k, xy, yaw, length, width, speed, out)
        return out

    def _corridor(self, idx: int, s_ego: float, v: float, static_stop: float) -> "_Corridor | None":
        """The route corridor ahead of the ego and its go plan (None when fewer than 2 points remain)."""
        w, c, r = self.world, self.cfg, self._route
        e = w.ego
        p = e.params
        n = len(r.xy)
        lo = max(idx - 8, 0)
        hi = min(idx + int(c.path_ahead_m) + 1, n)
        P = r.xy[lo:hi]
        S = r.s_along[lo:hi] - s_ego  # ego-centre arc of each path point
        yawP = r.yaw[lo:hi]
        if len(P) < 2:
            return None
        N_ = self._nrm[lo:hi]
        # off the route (a DAgger student left it, e.g. stayed in the wrong lane of a multi-lane road):
        # actors are searched in a corridor that starts at the ego and merges into the route ahead, the
        # way the lateral controller drives back (over about a planned lane change per lane width); on
        # the route, the route's corridor is used as is, with a ramp in between (off_route_m to twice it).
        # Without it the labels say "go" behind a queue in the ego's own lane.
        lat_e, _ = r.offset(idx, (e.x, e.y), e.yaw)
        ramp = min(max(abs(lat_e) / c.off_route_m - 1.0, 0.0), 1.0)
        if ramp > 0.0:
            merge = max(c.off_route_merge_m, c.off_route_merge_per_m * abs(lat_e))
            P = P + N_ * (ramp * lat_e * np.clip(1.0 - S / merge, 0.0, 1.0))[:, None]
        taus = np.arange(0.0, c.horizon_s + 1e-9, c.horizon_step_s)
        # --- ego go plan: arc of the centre at each tau
        vl = self._v_lim[lo:hi]
        Sg = np.maximum(S, 0.0)
        vmax = np.minimum(vl, np.sqrt(v * v + 2.0 * c.accel * Sg))
        # static stop: slow down to it; beyond it, never
        if math.isfinite(static_stop):
            vmax = np.minimum(vmax, np.sqrt(2.0 * c.comfort_decel * np.maximum(static_stop - Sg, 0.0)))
        fwd = S >= 0
        s_f = Sg[fwd]
        v_f = np.maximum(vmax[fwd], 0.0)
        s_f = np.r_[0.0, s_f]
        v_f = np.r_[v, v_f]
        dt_seg = 2.0 * np.diff(s_f) / np.maximum(v_f[1:] + v_f[:-1], 1e-3)
        t_f = np.r_[0.0, np.cumsum(dt_seg)]
        W2 = p.width / 2.0
        half = p.length / 2.0
        hold, lc_hold = self._holds(s_ego, half)
        # the ego's own footprint across the path where its heading differs from the path's
        dpsi_e = np.abs(np.sin(e.yaw - yawP))
        W2v = np.where(np.abs(S) < half + 3.0, np.maximum(W2, half * dpsi_e + W2 * np.sqrt(1 - dpsi_e**2)), W2)
        return _Corridor(P, self._t[lo:hi], N_, S, yawP, W2v, t_f, s_f, half, taus, hold, lc_hold)

    def _actor_groups(self, taus: np.ndarray) -> list[tuple]:
        """``(kind, ids, taus, xy, yaw, length, width, speed)`` forecasts of the vehicles and of the
        pedestrians that can meet the ego."""
        w, c, e = self.world, self.cfg, self.world.ego
        ex, ey = e.x, e.y
        groups: list[tuple] = []
        fl = w.fleet
        if fl.n:
            d = np.hypot(fl.xy[:, 0] - ex, fl.xy[:, 1] - ey)
            sel = np.nonzero(d < c.vehicle_radius_m)[0]
            if len(sel):
                groups.append(("vehicle", sel, taus) + self._vehicle_forecast(sel, taus))
        cr = w.crowd
        if cr is not None and cr.n:
            # only pedestrians on the carriageway (crossing, jaywalking) or walking onto it within the
            # horizon can meet the ego; those on the sidewalks or waiting at a kerb cannot (they start
            # crossing only when the ego leaves them a gap). The geometric test (5 forecast points
            # against the lanes) also catches sidewalk edges that cut across a road, e.g. at bends.
            d = np.hypot(cr.xy[:, 0] - ex, cr.xy[:, 1] - ey)
            sel = np.nonzero(d < c.pedestrian_radius_m)[0]
            if len(sel):
                taus_p = np.arange(0.0, c.pedestrian_horizon_s + 1e-9, c.pedestrian_step_s)
                pf = self._pedestrian_forecast(sel, taus_p)
                pick = np.linspace(0, len(taus_p) - 1, 5).round().astype(int)
                pts = pf[0][:, pick].reshape(-1, 2)
                pr = w.cmap.project(pts)
                on = (pr.distance < w.cmap.lane_width[pr.lane] / 2.0 + 0.3).reshape(len(sel), len(pick)).any(axis=1)
                road = cr.on_road_mask()[sel] | on
                if road.any():
                    groups.append(("pedestrian", sel[road], taus_p) + tuple(x[road] for x in pf))
        return groups

    def _holds(self, s_ego: float, half: float) -> tuple[tuple[float, float] | None, tuple[float, float] | None]:
        """(the junction ahead whose entry line the front has not passed: conflicts inside it are
        waited out at its line, not inside it, "don't block the box"; the lane change ahead that has
        not started yet: a gap is waited for before it), each as ``(start, end)`` arcs from the ego."""
        c = self.cfg
        hold = None
        if len(self._spans):
            rel = self._spans - s_ego
            before = (rel[:, 0] - half > -0.3) & (rel[:, 0] < c.path_ahead_m)
            if before.any():
                k = int(np.argmax(before))
                hold = (float(rel[k, 0]), float(rel[k, 1]))
        lc_hold = None
        if len(self._lane_changes):
            rel = self._lane_changes - s_ego
            nxt = (rel[:, 0] > -2.0) & (rel[:, 0] < c.path_ahead_m)
            if nxt.any():
                k = int(np.argmax(nxt))
                lc_hold = (float(rel[k, 0]), float(rel[k, 1]))
        return hold, lc_hold

    def _group_constraints(self, cor: "_Corridor", v: float, kind: str, ids, taus_k, xy, yaw, length, width, speed,
                           out: list[tuple]) -> None:
        """Append one group's (vehicles' or pedestrians') obstacle and conflict constraints to ``out``
        and rebuild its yield flags (the hysteresis of :attr:`AutopilotConfig.yield_hold_s`)."""
        c, w = self.cfg, self.world
        P, T_, N_, S, yawP, W2v, half = cor.P, cor.T, cor.N, cor.S, cor.yawP, cor.W2v, cor.half
        hold, lc_hold = cor.hold, cor.lc_hold
        K, Tn = xy.shape[:2]
        q = xy.reshape(-1, 2)
        dd = ((q[:, None, :] - P[None, :, :]) ** 2).sum(-1)
        nearest = np.argmin(dd, axis=1)
        rel = q - P[nearest]
        lon = (rel * T_[nearest]).sum(1)
        lat = (rel * N_[nearest]).sum(1)
        dpsi = yaw.reshape(-1) - yawP[nearest]
        Lh = np.repeat(length, Tn) / 2.0
        Wh = np.repeat(width, Tn) / 2.0
        sd, cd = np.abs(np.sin(dpsi)), np.abs(np.cos(dpsi))
        perp = Lh * sd + Wh * cd
        along = Lh * cd + Wh * sd
        if kind == "vehicle":
            mlat, mlon, tb = c.vehicle_lat_margin_m, c.vehicle_lon_margin_m, c.vehicle_time_buffer_s
        else:
            mlat, mlon, tb = c.pedestrian_lat_margin_m, c.pedestrian_lon_margin_m, c.pedestrian_time_buffer_s
        inside = (np.abs(lat) < W2v[nearest] + perp + mlat) & (np.abs(lon) < 2.0 + along)
        sc = S[nearest] + lon
        s_lo = (sc - along - half - mlon).reshape(K, Tn)
        s_hi = (sc + along + half + mlon).reshape(K, Tn)
        inside = inside.reshape(K, Tn)
        cosd = np.cos(dpsi).reshape(K, Tn)
        # obstacles now: in the corridor ahead of the ego
        now = inside[:, 0] & (s_hi[:, 0] > 0.0)
        same_dir = cosd[:, 0] > math.cos(math.radians(45.0))
        follow = now & same_dir & (s_lo[:, 0] > -half)  # leads (and bodies beside us going our way)
        # in front: its centre ahead of ours and its near edge not behind our front bumper by more than 1 m
        ob = now & (s_lo[:, 0] + mlon > -1.0) & (sc.reshape(K, Tn)[:, 0] > 0.0)
        if kind == "vehicle":
            ob = self._release_standing(ob, ids, xy[:, 0], yaw[:, 0], length, width, speed,
                                        P, yawP, S, s_hi[:, 0], out)
        if ob.any():
            gap_extra = max(c.gap_min_m - mlon, 0.0) if kind == "vehicle" else 0.5
            lo0 = s_lo[ob, 0]
            if kind == "pedestrian":
                # a pedestrian in our path: keep clear of where it walks next too (one walking
                # towards us along the corridor must not be met half-way)
                soon = inside[ob] & (taus_k[None, :] <= c.pedestrian_obstacle_s) & (s_lo[ob] + mlon > -1.0)
                lo0 = np.minimum(lo0, np.where(soon, s_lo[ob], np.inf).min(axis=1))
            dist = lo0 - gap_extra - (c.headway_s * v if kind == "vehicle" else 0.0)
            vt = np.maximum(speed[ob] * cosd[ob, 0], 0.0) if kind == "vehicle" else np.zeros(int(ob.sum()))
            vd = np.sqrt(vt**2 + 2.0 * c.comfort_decel * np.maximum(dist, 0.0))
            kk = int(np.argmin(vd))
            # the hazard check uses the true remaining distance (without the headway)
            out.append((float(max(lo0[kk] - gap_extra, 0.0)), float(vt[kk]), float(vd[kk]), f"obstacle_{kind}",
                        int(ids[ob][kk])))
        # forecast conflicts (not for bodies we already follow or that are beside / behind us)
        cand = ~follow & ~(now & ~ob)
        if kind == "vehicle" and self._stopped_time > c.deadlock_s:
            cand &= speed > 0.3  # deadlock breaker: stopped actors stay where they are
        fut = inside[:, 1:] & cand[:, None]
        n_kind = w.fleet.n if kind == "vehicle" else w.crowd.n
        flags = self._yield.get(kind)
        if flags is None or len(flags) != n_kind:
            flags = np.zeros(n_kind, bool)
        held = flags[ids]
        self._yield[kind] = new_flags = np.zeros(n_kind, bool)  # rebuilt every tick
        if not fut.any():
            return
        tbk = (tb + c.yield_hold_s * held)[:, None]
        tt = taus_k[1:][None, :]
        e_lo = cor.ego_arc(tt + tbk)  # ego centre arc at tau +- buffer
        e_hi = cor.ego_arc(np.maximum(tt - tbk, 0.0))
        hit = fut & (e_lo >= s_lo[:, 1:]) & (e_hi <= s_hi[:, 1:])
        if c.yield_until_clear:
            # an actor we already yield to is yielded to until its forecast leaves our corridor ahead
            # (within horizon_s), whatever the timing: braking for it makes our go plan later, which
            # alone would turn the conflict off, and the stop / go flicker that follows creeps the
            # ego into its path (it then stops for our nose and both stand)
            hit |= fut & held[:, None] & (s_hi[:, 1:] > 0.0) & (tt <= c.horizon_s)
        anyhit = hit.any(axis=1)
        rows = np.nonzero(anyhit)[0]
        if len(rows) == 0:
            return
        # the first predicted collision point of each conflicting actor, and where to stop for it:
        hs = np.where(hit[rows], s_lo[rows, 1:], np.inf)
        first = hs.min(axis=1)
        ins = np.concatenate([inside[rows, :1], fut[rows]], axis=1)
        lo_all = np.where(ins, s_lo[rows], np.inf).min(axis=1)
        ahead_lo = np.where(ins & (s_lo[rows] + mlon >= 0.0), s_lo[rows], np.inf).min(axis=1)
        # stop before all of its swept corridor when we still can (an actor walking towards us),
        # else before the part still ahead of our front bumper
        stop_at = np.where(lo_all >= 0.5, lo_all, np.minimum(first, ahead_lo)) - 0.5
        # committed: the front bumper is already past the near edge of the predicted collision zone
        committed = first + mlon < (0.0 if kind == "vehicle" else -1.0)
        if hold is not None:
            in_box = (first >= hold[0] - half - 3.0) & (first <= hold[1] + 3.0)
            line_stop = hold[0] - c.stop_line_margin_m - half
            stop_at = np.where(in_box, np.minimum(stop_at, line_stop), stop_at)
            committed &= ~in_box
        if lc_hold is not None:
            in_lc = (first >= lc_hold[0] - half - 3.0) & (first <= lc_hold[1] + 10.0)
            stop_at = np.where(in_lc, np.minimum(stop_at, lc_hold[0] - 1.0), stop_at)
            committed &= ~in_lc
        ok = ~committed
        new_flags[ids[rows[ok]]] = True
        new_flags[ids[rows[~ok]][held[rows[~ok]]]] = True  # committed: keep the hysteresis
        if c.debug:
            self.debug_conflicts.append({"kind": kind, "ids": ids[rows], "first": first, "stop_at": stop_at,
                                         "committed": committed, "hit": hit[rows], "s_lo": s_lo[rows], "s_hi": s_hi[rows],
                                         "inside": inside[rows], "hold": hold, "lc_hold": lc_hold})
        if not ok.any():
            return
        dist = np.maximum(stop_at[ok], 0.0)
        vd = np.sqrt(2.0 * c.comfort_decel * dist)
        kk = int(np.argmin(vd))
        out.append((float(dist[kk]), 0.0, float(vd[kk]), f"conflict_{kind}", int(ids[rows[ok][kk]])))

    def _release_standing(self, ob, ids, xy, yaw, length, width, speed, P, yawP, S, s_hi, out) -> np.ndarray:
        """Deadlock breaker for standing vehicles in the corridor: drop those the ego's path clears.

        The corridor test (nearest path point, margins) is conservative; in a junction a left-turning
        ego can stop facing an oncoming vehicle whose clearance the fleet granted and that now waits for
        the ego while the ego waits for it. After ``deadlock_s`` standing, each standing obstacle is
        tested exactly: the ego's box at every path pose up to the obstacle's far end against the
        obstacle's box grown by ``deadlock_clearance_m``. Released ones stay released (no re-arming
        of ``deadlock_s`` once the ego rolls) while they stand and stay clear; passing them is capped
        at ``deadlock_creep_ms``.
        """
        c = self.cfg
        standing = ob & (speed < 0.3)
        released = np.isin(ids, list(self._released))
        cand = standing & (released | (self._stopped_time > c.deadlock_s))
        self._released = set()
        if not cand.any():
            return ob
        p = self.world.ego.params
        reach = S <= float(s_hi[cand].max()) + p.length / 2.0
        reach &= S >= -0.5
        nr = int(reach.sum())
        ego = np.column_stack([P[reach], yawP[reach], np.full(nr, p.length), np.full(nr, p.width)])
        k = np.nonzero(cand)[0]
        m = 2.0 * c.deadlock_clearance_m
        other = np.column_stack([xy[k], yaw[k], length[k] + m, width[k] + m])
        clear = ~boxes_overlap_cross(ego, other).any(axis=0) if nr else np.ones(len(k), bool)
        if not clear.any():
            return ob
        free = k[clear]
        self._released = {int(i) for i in ids[free]}
        out.append((0.0, c.deadlock_creep_ms, c.deadlock_creep_ms, "creep_vehicle", int(ids[free[0]])))
        ob = ob.copy()
        ob[free] = False
        return ob

    def _vehicle_forecast(self, sel: np.ndarray, taus: np.ndarray):
        """Rolled-out boxes of fleet vehicles ``sel`` along their lane paths: (K, T, 2), (K, T), ..."""
        w = self.world
        c = self.cfg
        fl = w.fleet
        m = w.cmap
        path = fl.path[sel]
        s0 = fl.s[sel]
        v = fl.v[sel]
        L = fl.length[sel]
        lens = m.lane_length[path]
        cum = np.zeros_like(lens)
        cum[:, 1:] = np.cumsum(lens[:, :-1], axis=1)  # path distance of each slot start from lane start
        vmax = np.maximum(m.lane_speed[path[:, 0]] * fl.speed_factor[sel], v)
        acc = np.asarray(getattr(fl, "accel", np.zeros(fl.n)))[sel]
        acc = np.clip(acc, 0.0, 2.0)  # braking is not extrapolated (constant speed), speeding up is
        grant = fl.grant[sel]
        is_conn = m.lane_junction[path] >= 0
        is_conn[:, 0] = False
        pending = is_conn & (path != grant[:, None])
        has = pending.any(axis=1)
        kc = np.argmax(pending, axis=1)
        rows = np.arange(len(sel))
        conn = path[rows, kc]
        line = cum[rows, kc] - s0 - L / 2.0  # front bumper to its stop line
        app = m.lane_approach[conn]
        appc = np.where(app >= 0, app, 0)
        ctrl = np.where(app >= 0, m.approach_control[appc], 0)
        st = w.signals.approach_states(w.time)[appc]
        can_stop = line > v**2 / (2.0 * 3.0) + 1.0
        must_stop = has & (((ctrl == 1) & ((st == RED) | ((st == YELLOW) & can_stop))) | ((ctrl == 2) & ~fl.stop_done[sel]))
        # the fleet clears no one across the ego's connector while the ego is inside the junction
        must_stop |= has & fl.held_by_others(conn)
        # stop-sign vehicles that have stopped wait for their clearance: they may start at any time
        may_start = (grant >= 0) | (has & (ctrl == 2) & fl.stop_done[sel])
        acc = np.where((v < 0.5) & may_start & ~must_stop, c.start_accel, acc)
        # approaching a green light (cleared or not yet): it may speed up through the junction at any time
        near_green = has & (ctrl == 1) & (st == GREEN) & (line < 40.0)
        acc = np.where(near_green & ~must_stop, np.maximum(acc, c.start_accel), acc)
        if self._stopped_time > c.deadlock_s:
            acc = np.where(v < 0.3, 0.0, acc)
        t = taus[None, :]
        a = acc[:, None]
        vv = v[:, None]
        vm = vmax[:, None]
        t_cap = np.where(a > 1e-6, (vm - vv) / np.maximum(a, 1e-6), np.inf)
        tc = np.minimum(t, t_cap)
        D = vv * tc + 0.5 * a * tc**2 + np.maximum(t - t_cap, 0.0) * vm
        D = np.where(must_stop[:, None], np.minimum(D, np.maximum(line, 0.0)[:, None]), D)
        q = s0[:, None] + D  # path distance from the current lane's start
        slot = (cum[:, None, :] <= q[:, :, None]).sum(axis=2) - 1
        slot = np.clip(slot, 0, path.shape[1] - 1)
        lane = np.take_along_axis(path, slot, axis=1)
        sl = q - np.take_along_axis(cum, slot, axis=1)
        xy, yaw = m.position(lane, sl)
        return xy, yaw, L, fl.width[sel], v

    def _pedestrian_forecast(self, sel: np.ndarray, taus: np.ndarray):
        cr = self.world.crowd
        s = cr.s[sel]
        sp = cr.speed[sel]
        seg = cr.seg_len[sel]
        f = np.minimum(s[:, None] + sp[:, None] * taus[None, :], np.maximum(seg, s)[:, None])
        xy = cr.seg_start[sel][:, None, :] + cr.seg_dir[sel][:, None, :] * f[..., None]
        yaw = np.repeat(cr.yaw[sel][:, None], len(taus), axis=1)
        # bodies at least 0.8 m (as the BEV draws them) so thin bodies are not missed
        return xy, yaw, np.maximum(cr.length[sel], 0.8), np.maximum(cr.width[sel], 0.8), sp
