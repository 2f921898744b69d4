"""CARLA Leaderboard 1.0 scoring of our per-tick events (SPEC §3), and the LB 1.0 results JSON.

:class:`RouteScorer` consumes the :class:`~tt_envs.events.TickEvents` of one route, tick by tick, and
mirrors what the LB 1.0 criteria (scenario_runner ``atomic_criteria.py``) and the statistics manager
(``leaderboard/utils/statistics_manager.py``) *do*, quirks included where they change numbers:

* **RC** comes from the route index the simulation core advances by the RouteCompletionTest rule
  (next ``route_window`` dense points, dot product with their forward vector). RC only grows; the
  route is Completed when RC > 99 % *and* the ego is within 10 m of the last point, and RC is then 100. A car
  that passes the end 12 m to the side keeps RC = 100 % but its status stays "Failed" (as in CARLA).
* **IS** is the product of one factor per logged infraction (:class:`~tt_envs.leaderboard.rules.Penalties`);
  the outside-route-lanes factor ``1 - pct/100`` is one event, made when the route ends.
* Route-ending events (deviation, blocked, timeout) carry no factor: RC just stops growing. The
  timeout ends the route once the simulation time is strictly past it, as CARLA's ``TimeOut``.

Every remaining departure from CARLA is listed, with its effect on DS, in ``docs/scoring.md``.
* ``DS = max(RC · IS, 0)`` per record; globally DS, RC and IS are each a plain mean over *all*
  route × repetition records (missing ones count 0), so global DS ≠ global RC × global IS.

Where our data differ from CARLA's (collision events carry no ego z; actor ids are per kind), the
choices are documented at the place they are made. Everything here is pure: no I/O, no simulation.
The result is plain JSON-serialisable Python (``json.dumps`` works on every return value).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from tt_envs.events import TickEvents
from tt_envs.leaderboard.rules import Rules
from tt_envs.route.planning import DenseRoute

__all__ = [
    "INFRACTION_KEYS",
    "driven_km",
    "MIN_DRIVEN_KM",
    "COMFORT_BOUNDS",
    "COMFORT_WINDOW",
    "ENTRY_STATUSES",
    "RouteScorer",
    "comfort_score",
    "aggregate",
    "summary_markdown",
]

#: The LB 1.0 record's infraction lists, in the order of its ``infractions`` dict.
INFRACTION_KEYS: tuple[str, ...] = (
    "collisions_pedestrian",
    "collisions_vehicle",
    "collisions_layout",
    "red_light",
    "stop_infraction",
    "outside_route_lanes",
    "route_dev",
    "vehicle_blocked",
    "route_timeout",
)

#: LB 1.0 ``save_global_record``: the order of ``values`` / ``labels`` (scores, then infractions / km).
_GLOBAL_VALUE_KEYS: tuple[tuple[str, str, str], ...] = (
    ("scores", "score_composed", "Avg. driving score"),
    ("scores", "score_route", "Avg. route completion"),
    ("scores", "score_penalty", "Avg. infraction penalty"),
    ("infractions", "collisions_pedestrian", "Collisions with pedestrians"),
    ("infractions", "collisions_vehicle", "Collisions with vehicles"),
    ("infractions", "collisions_layout", "Collisions with layout"),
    ("infractions", "red_light", "Red lights infractions"),
    ("infractions", "stop_infraction", "Stop sign infractions"),
    ("infractions", "outside_route_lanes", "Off-road infractions"),
    ("infractions", "route_dev", "Route deviations"),
    ("infractions", "route_timeout", "Route timeouts"),
    ("infractions", "vehicle_blocked", "Agent blocked"),
)

#: Entry statuses, least to most severe (LB 1.0 ``leaderboard_evaluator`` / ``save_global_record``).
ENTRY_STATUSES: tuple[str, ...] = ("Finished", "Finished with agent errors", "Finished with missing data", "Crashed")

#: Bench2Drive comfort bounds (nuPlan ``ego_is_comfortable``), open intervals (SPEC §3).
COMFORT_BOUNDS: dict[str, tuple[float, float]] = {
    "a_lon": (-4.05, 2.40),  # m/s²
    "a_lat": (-4.89, 4.89),  # m/s²
    "jerk": (-8.37, 8.37),  # m/s³, derivative of the acceleration magnitude
    "jerk_lon": (-4.13, 4.13),  # m/s³
    "yaw_acc": (-1.93, 1.93),  # rad/s²
    "yaw_rate": (-0.95, 0.95),  # rad/s
}
#: Bench2Drive judges comfort on consecutive, non-overlapping windows of this many frames.
COMFORT_WINDOW = 20
#: Savitzky–Golay filter used for the derivatives (Bench2Drive / nuPlan: window 7, order 2).
_SG_WINDOW, _SG_ORDER = 7, 2

#: CARLA's type_id prefixes, so the messages classify like CARLA's (``static`` / ``vehicle`` / ``walker``).
_CARLA_TYPE = {"vehicle": "vehicle", "pedestrian": "walker.pedestrian", "layout": "static.layout"}
KIND_KEY = {"vehicle": "collisions_vehicle", "pedestrian": "collisions_pedestrian", "layout": "collisions_layout"}

#: Float tolerance of the time comparisons (sim time is a sum of float ticks).
_TIME_EPS = 1e-6

# failure strings (``"Failed - " + failure``) exactly as LB 1.0 spells them
FAIL_DEVIATED = "Agent deviated from the route"
FAIL_BLOCKED = "Agent got blocked"
FAIL_TIMEOUT = "Agent timed out"
FAIL_CRASHED = "Agent crashed"
FAIL_SETUP = "Agent couldn't be set up"


def _pos(x: float, y: float, z: float = 0.0) -> str:
    """CARLA's ``(x=…, y=…, z=…)`` position suffix, 3 decimals."""
    return f"(x={x:.3f}, y={y:.3f}, z={z:.3f})"


# --------------------------------------------------------------------------------------------------
# One route
# --------------------------------------------------------------------------------------------------
class RouteScorer:
    """Scores one route (one repetition) from its per-tick events, the LB 1.0 way.

    Call :meth:`update` once per tick with that tick's :class:`TickEvents`; stop when :attr:`done`;
    then :meth:`finish` returns the LB 1.0 record. Updates after the route has ended are ignored
    (CARLA stops the scenario on the tick the route ends; events of that tick still count).
    """

    def __init__(self, rules: Rules, route: DenseRoute, route_id: str, index: int = 0) -> None:
        self.rules = rules
        self.route = route
        self.route_id = str(route_id)
        self.index = int(index)
        self.route_length = float(route.length)
        self.timeout_s = rules.timeout_s(self.route_length)
        self._last_xy = np.asarray(route.xy[-1], float) if len(route) else np.zeros(2)
        self.penalty = 1.0
        self.infractions: dict[str, list[str]] = {k: [] for k in INFRACTION_KEYS}
        self.positions: dict[str, list[list[float]]] = {k: [] for k in INFRACTION_KEYS}
        self.rc = 0.0
        self.completed = False
        self.failure = ""
        self._done = False
        self.ticks = 0
        self.time = 0.0
        # collisions (CollisionTest)
        self._last_id: tuple[str, int] | None = None
        self._collision_time = -math.inf
        self._registered: list[tuple[float, float]] = []
        self.collision_contacts = 0  # overlapping (actor, tick) pairs reported by the core
        # outside route lanes (OutsideRouteLanesTest)
        self._progress = 0.0
        self.advanced_m = 0.0
        self.wrong_m = 0.0
        # deviation (InRouteTest)
        self._in_safe_route = True
        self.out_route_m = 0.0
        self.off_route_path_m = 0.0
        # blocked (ActorSpeedAboveThresholdTest)
        self._time_last_valid: float | None = None
        # ego trace (deviation extras, Bench2Drive)
        self._xy_prev: tuple[float, float] | None = None
        self.path_m = 0.0
        self._yaw: list[float] = []
        self._speed: list[float] = []
        self._eff_ego: list[float] = []
        self._eff_traffic: list[float] = []

    # ---------------------------------------------------------------------------------------------
    @property
    def done(self) -> bool:
        """The route has ended: completed, deviated, blocked or timed out."""
        return self._done

    @property
    def status(self) -> str:
        """``"Running"`` until the route ends, then its LB 1.0 status string."""
        if not self._done:
            return "Running"
        return self._status(self.failure)

    def _status(self, failure: str) -> str:
        # statistics_manager.compute_route_statistics: reaching the target wins over any failure
        if self.completed:
            return "Completed"
        return "Failed - " + failure if failure else "Failed"

    # ---------------------------------------------------------------------------------------------
    def update(self, ev: TickEvents, traffic_speed: float | None = None) -> None:
        """Consume one tick. ``traffic_speed``: mean speed of the surrounding traffic (m/s), if known,
        for the Bench2Drive efficiency."""
        if self._done:
            return
        self.ticks += 1
        self.time = float(ev.time)
        x, y = float(ev.x), float(ev.y)
        if self._xy_prev is not None:
            step = math.hypot(x - self._xy_prev[0], y - self._xy_prev[1])
        else:
            step = 0.0
        self._xy_prev = (x, y)
        self.path_m += step
        self._yaw.append(float(ev.yaw))
        self._speed.append(float(ev.speed))
        if traffic_speed is not None and math.isfinite(traffic_speed):
            self._eff_ego.append(float(ev.speed))
            self._eff_traffic.append(float(traffic_speed))

        self._collisions(ev, x, y)
        self._signals(ev)
        progress = max(float(ev.route_progress_m), self._progress)  # the route index only grows
        delta = progress - self._progress
        self._progress = progress
        deviated = self._deviation(ev, x, y, delta, step)
        self._completion(progress, x, y)
        self._outside_lanes(ev, delta)
        blocked = self._blocked(ev, x, y)
        # CARLA's TimeOut starts at the first tree tick, which judges the spawn state, and succeeds
        # once the elapsed game time is strictly greater than the timeout: the last state it judges
        # is the one after timeout / dt + 1 simulated ticks, i.e. simulation time > timeout here
        timed_out = self.time > self.timeout_s + _TIME_EPS

        # compute_route_statistics sets the failure for a timeout first, then walks the criteria in
        # their order (InRouteTest before the blocked test): the last one found is the status
        if timed_out:
            self.infractions["route_timeout"].append("Route timeout.")
            self.positions["route_timeout"].append([x, y, self.time])
            self.failure = FAIL_TIMEOUT
        if deviated:
            self.failure = FAIL_DEVIATED
        if blocked:
            self.failure = FAIL_BLOCKED
        if self.completed or timed_out or deviated or blocked:
            self._done = True

    # --- CollisionTest -----------------------------------------------------------------------------
    def _collisions(self, ev: TickEvents, x: float, y: float) -> None:
        """CARLA's CollisionTest, per contact the core reports (it reports every overlapping tick).

        Why: CARLA's collision sensor fires on every physics contact, so one crash is a burst of
        events; the test keeps one by two filters. (1) the *last* counted actor is ignored until
        5 s after that count (``last_id``, one id only, reset by ``update()``); (2) any hit while the
        *ego* is within 3 m of an earlier counted collision location (the ego's own location then) is
        ignored, and a location is forgotten once the ego is more than 5 m from it. Consequences we
        keep: two actors hit on the same tick count once (the second is within 3 m of the first); a car
        pinned against another counts once however long it stays.

        CARLA does not remember the id of map geometry (id 0): only the location rule filters hits on
        it. Our ``layout`` kind is that static world (buildings, poles, props), so it never becomes the
        last id. Ids are per kind here, so the id is the pair (kind, actor_id).
        The sensor's events of a tick are judged with the state ``update()`` left on the tick before,
        so forgetting / expiry run after this tick's hits (see :meth:`_collision_update`).
        """
        r = self.rules
        for c in ev.collisions:
            self.collision_contacts += 1
            key = (c.kind, int(c.actor_id))
            if self._last_id == key:
                continue
            if any(math.hypot(x - lx, y - ly) <= r.collision_location_m for lx, ly in self._registered):
                continue
            k = KIND_KEY.get(c.kind)
            if k is None:  # CARLA ignores actors of any other type
                continue
            self.penalty *= {
                "collisions_vehicle": r.penalties.collision_vehicle,
                "collisions_pedestrian": r.penalties.collision_pedestrian,
                "collisions_layout": r.penalties.collision_layout,
            }[k]
            self.infractions[k].append(
                f"Agent collided against object with type={_CARLA_TYPE[c.kind]} and id={int(c.actor_id)} at {_pos(x, y)}"
            )
            self.positions[k].append([x, y, self.time, float(c.x), float(c.y)])
            self._collision_time = self.time
            self._registered.append((x, y))
            if c.kind != "layout":
                self._last_id = key
        self._collision_update(x, y)

    def _collision_update(self, x: float, y: float) -> None:
        """CollisionTest.update(): forget locations > 5 m away, expire the last id 5 s after its count."""
        r = self.rules
        self._registered = [(lx, ly) for lx, ly in self._registered if math.hypot(x - lx, y - ly) <= r.collision_forget_m]
        if self._last_id is not None and self.time - self._collision_time > r.collision_repeat_s + _TIME_EPS:
            self._last_id = None

    # --- RunningRedLightTest / RunningStopTest -----------------------------------------------------
    def _signals(self, ev: TickEvents) -> None:
        """Red lights and stop signs: the core already applies CARLA's geometry and de-duplication
        (one RedLight per light, one StopSignPass per sign left), so each is one event here; a
        pass is an infraction only when the ego was passed by the sign post without stopping.

        Why a stop sign's factor may be 1.0: Longest6 (TransFuser) removed the stop penalty, but the
        infraction is still logged, so counts per km stay comparable across suites."""
        p = self.rules.penalties
        for rl in ev.red_lights:
            self.penalty *= p.red_light
            self.infractions["red_light"].append(f"Agent ran a red light {int(rl.approach)} at {_pos(rl.x, rl.y)}")
            self.positions["red_light"].append([float(rl.x), float(rl.y), self.time])
        for sp in ev.stop_signs:
            if not sp.infraction:  # stopped, or never passed by the sign post (RunningStopTest)
                continue
            self.penalty *= p.stop_sign
            self.infractions["stop_infraction"].append(f"Agent ran a stop with id={int(sp.approach)} at {_pos(sp.x, sp.y)}")
            self.positions["stop_infraction"].append([float(sp.x), float(sp.y), self.time])

    # --- InRouteTest --------------------------------------------------------------------------------
    def _deviation(self, ev: TickEvents, x: float, y: float, delta: float, step: float) -> bool:
        """CARLA's InRouteTest (``offroad_max`` 30 m, ``offroad_min`` its half, 15 m).

        Why: a car that leaves its route can no longer be scored against it. The route ends when the
        ego is ≥ 30 m from the nearest of the next route points, or when the distance *advanced along
        the route* while ≥ 15 m away (CARLA adds ``accum_meters[new] - accum_meters[old]`` when its
        route index advances while not "in safe route") exceeds 30 % of the route length. The ego's
        own path length while ≥ 15 m away is kept in the extras (``off_route_path_m``) for reference.
        """
        r = self.rules
        d = float(ev.route_distance_m)
        off_route = True
        if d < r.deviation_distance_m:
            off_route = False
            self._in_safe_route = d < r.deviation_far_m
        if not self._in_safe_route:
            self.off_route_path_m += step
            if delta > 0.0:
                self.out_route_m += delta
                if 100.0 * self.out_route_m / max(self.route_length, 1e-6) > 100.0 * r.deviation_far_share:
                    off_route = True
        if off_route:
            self.infractions["route_dev"].append(f"Agent deviated from the route at {_pos(x, y)}")
            self.positions["route_dev"].append([x, y, self.time])
        return off_route

    # --- RouteCompletionTest ----------------------------------------------------------------------
    def _completion(self, progress: float, x: float, y: float) -> None:
        """RC = 100 · distance along the route of the current index / route length (only grows).
        Completed when RC > 99 % and the ego is < 10 m from the last route point; RC is then 100."""
        r = self.rules
        if self.completed:
            return
        self.rc = max(self.rc, 100.0 * progress / max(self.route_length, 1e-6))
        dist = math.hypot(x - float(self._last_xy[0]), y - float(self._last_xy[1]))
        if self.rc > r.completion_percent and dist < r.completion_distance_m:
            self.completed = True
            self.rc = 100.0

    # --- OutsideRouteLanesTest --------------------------------------------------------------------
    def _outside_lanes(self, ev: TickEvents, delta: float) -> None:
        """Distance advanced along the route, and the part of it advanced while outside the driving
        lanes (> lane_width/2 + ``outside_lane_margin_m`` from the lane centre, measured by the core)
        or against traffic (the core never sets wrong way inside a junction).

        Why along the route: CARLA measures how much of the *route* was covered badly, not how far
        the wheels went; ``pct = wrong / advanced · 100`` becomes one factor ``1 - pct/100`` at the end.
        As CARLA's ``OutsideRouteLanesTest.terminate``, the event exists only when some route was
        advanced while outside (``wrong_m > 0``): being outside while standing still logs nothing."""
        self.advanced_m += delta
        if ev.outside_lane or (ev.wrong_way and not ev.in_junction):
            self.wrong_m += delta

    @property
    def outside_percentage(self) -> float:
        return 100.0 * self.wrong_m / self.advanced_m if self.advanced_m > 0.0 else 0.0

    # --- ActorSpeedAboveThresholdTest -------------------------------------------------------------
    def _blocked(self, ev: TickEvents, x: float, y: float) -> bool:
        """Blocked: speed < 0.1 m/s for more than ``rules.blocked_time_s`` since the last tick it was
        not (CARLA's first tick only starts the clock). Why: a car that will not move would
        otherwise burn the whole timeout; LB 1.0 uses 180 s, ThinkTwice's own code 90 s."""
        r = self.rules
        if float(ev.speed) < r.blocked_speed_ms and self._time_last_valid is not None:
            if self.time - self._time_last_valid > r.blocked_time_s + _TIME_EPS:
                self.infractions["vehicle_blocked"].append(f"Agent got blocked at {_pos(x, y)}")
                self.positions["vehicle_blocked"].append([x, y, self.time])
                return True
        else:
            self._time_last_valid = self.time
        return False

    # ---------------------------------------------------------------------------------------------
    def finish(self, status_override: str | None = None, duration_system: float = 0.0) -> dict[str, Any]:
        """The LB 1.0 route record, plus our ``extras``.

        ``status_override``: the runner's crash message ("Agent crashed", "Agent couldn't be set up",
        with or without the "Failed - " prefix). As in CARLA it is the *failure* string: a timeout /
        deviation / blocked event found in the criteria replaces it, and a reached target wins over
        all. Calling ``finish`` before the route ended without an override gives plain "Failed".
        May be called more than once; it does not change the scorer.
        """
        failure = self.failure
        if status_override:
            s = str(status_override)
            for prefix in ("Failed - ", "Failed"):
                if s.startswith(prefix):
                    s = s[len(prefix):]
                    break
            if not self.failure:
                failure = s
        status = self._status(failure)
        infractions = {k: list(v) for k, v in self.infractions.items()}
        positions = {k: [list(p) for p in v] for k, v in self.positions.items()}
        penalty = self.penalty
        pct = self.outside_percentage
        if self.wrong_m > 0.0:
            penalty *= 1.0 - pct / 100.0
            infractions["outside_route_lanes"].append(
                f"Agent went outside its route lanes for about {round(self.wrong_m, 3)} meters "
                f"({round(pct, 2)}% of the completed route)"
            )
        rc = float(self.rc)
        ds = max(rc * penalty, 0.0)
        counts = {k: len(v) for k, v in infractions.items()}
        success = status == "Completed" and not any(counts.values())
        comfort, n_windows = comfort_score(self._speed, self._yaw, 1.0 / self.rules.tick_hz)
        mean_speed = float(np.mean(self._speed)) if self._speed else 0.0
        efficiency = None
        if self._eff_traffic:
            mt = float(np.mean(self._eff_traffic))
            if mt > 0.0:
                efficiency = 100.0 * float(np.mean(self._eff_ego)) / mt
        return {
            "route_id": self.route_id,
            "index": self.index,
            "status": status,
            "infractions": infractions,
            "scores": {"score_route": rc, "score_penalty": float(penalty), "score_composed": float(ds)},
            "meta": {
                "route_length": self.route_length,
                "duration_game": float(self.time),
                "duration_system": float(duration_system),
            },
            "extras": {
                "counts": counts,
                "positions": positions,
                "collision_contacts": int(self.collision_contacts),
                "outside_route_lanes": {
                    "wrong_m": float(self.wrong_m),
                    "advanced_m": float(self.advanced_m),
                    "percentage": float(pct),
                },
                "deviation": {"out_route_m": float(self.out_route_m), "off_route_path_m": float(self.off_route_path_m)},
                "ego_path_m": float(self.path_m),
                "timeout_s": float(self.timeout_s),
                "ticks": int(self.ticks),
                "bench2drive": {
                    "success": bool(success),
                    "comfort": comfort,
                    "comfort_windows": int(n_windows),
                    "efficiency": efficiency,
                    "mean_speed": mean_speed,
                    "mean_traffic_speed": float(np.mean(self._eff_traffic)) if self._eff_traffic else None,
                },
                "rules_digest": self.rules.digest(),
            },
        }


# --------------------------------------------------------------------------------------------------
# Bench2Drive comfort
# --------------------------------------------------------------------------------------------------
def comfort_score(speed: Sequence[float], yaw: Sequence[float], dt: float) -> tuple[float | None, int]:
    """Share of 20-frame windows whose kinematics stay inside :data:`COMFORT_BOUNDS`.

    Why: Bench2Drive's "smoothness" (nuPlan's ego_is_comfortable) — a DS can hide a jerky drive.
    From the ego's forward speed and yaw at the tick rate: ``a_lon = v'``, ``yaw_rate = ψ'``,
    ``a_lat = v·ψ'``, ``yaw_acc = ψ''``, ``jerk = |a|'``, ``jerk_lon = a_lon'``, each derivative a
    Savitzky–Golay one (window 7, order 2, as Bench2Drive) over the whole drive. Windows are
    consecutive and non-overlapping; an incomplete tail is dropped; a drive of ≤ 20 frames is one
    window. Returns ``(share or None when < 3 frames, number of windows)``.
    """
    from scipy.signal import savgol_filter  # scipy.signal takes ~1 s to import: only when a record is scored

    n = len(speed)
    if n < 3 or dt <= 0:
        return None, 0
    w = min(_SG_WINDOW, n if n % 2 else n - 1)
    order = min(_SG_ORDER, w - 1)
    v = np.asarray(speed, float)
    psi = np.unwrap(np.asarray(yaw, float))

    def d(a: np.ndarray) -> np.ndarray:
        return savgol_filter(a, w, order, deriv=1, delta=dt, mode="interp")

    v_s = savgol_filter(v, w, order, mode="interp")
    a_lon = d(v)
    yaw_rate = d(psi)
    yaw_acc = d(yaw_rate)
    a_lat = v_s * yaw_rate
    jerk = d(np.hypot(a_lon, a_lat))
    jerk_lon = d(a_lon)
    sig = {"a_lon": a_lon, "a_lat": a_lat, "jerk": jerk, "jerk_lon": jerk_lon, "yaw_acc": yaw_acc, "yaw_rate": yaw_rate}
    ok = np.ones(n, bool)
    for k, (lo, hi) in COMFORT_BOUNDS.items():
        ok &= (sig[k] > lo) & (sig[k] < hi)
    if n <= COMFORT_WINDOW:
        return float(ok.all()), 1
    m = n // COMFORT_WINDOW
    win = ok[: m * COMFORT_WINDOW].reshape(m, COMFORT_WINDOW).all(axis=1)
    return float(win.mean()), int(m)


# --------------------------------------------------------------------------------------------------
# Many routes
# --------------------------------------------------------------------------------------------------
def _mean_std(values: Sequence[float]) -> tuple[float, float]:
    a = np.asarray(values, float)
    if a.size == 0:
        return 0.0, 0.0
    std = float(a.std(ddof=1)) if a.size > 1 else 0.0
    return float(a.mean()), std


def _entry_status(records: Sequence[dict], total: int, hint: str | None) -> tuple[str, bool]:
    """LB 1.0 ``save_global_record``: missing records → "Finished with missing data" (not eligible);
    else any record whose status contains "Agent" → "Finished with agent errors"; else "Finished".

    Note the code's test is ``"Agent" in status``: it matches "Failed - Agent crashed" / "couldn't be
    set up" but also "Failed - Agent deviated / got blocked / timed out"; we keep that behaviour.
    A simulation crash stops LB 1.0 before the global record with the entry "Crashed": pass it as
    ``hint``. The hint never lowers the computed status."""
    status = "Finished"
    eligible = True
    if len(records) != total:
        status, eligible = "Finished with missing data", False
    elif any("Agent" in str(r.get("status", "")) for r in records):
        status = "Finished with agent errors"
    if hint is not None:
        if hint not in ENTRY_STATUSES:
            raise ValueError(f"entry_status_hint must be one of {ENTRY_STATUSES}, got {hint!r}")
        if ENTRY_STATUSES.index(hint) > ENTRY_STATUSES.index(status):
            status = hint
        if hint == "Crashed":
            eligible = False
    return status, eligible


#: The driven distance an infraction rate divides by at least (LB 1.0's 0.001 km).
MIN_DRIVEN_KM = 0.001


def driven_km(routes: Iterable[tuple[float, float]]) -> float:
    """Σ RC_i/100 · length_i in km over ``(score_route in %, route length in m)`` pairs: the distance
    the infractions per km of :func:`aggregate` (and ``thinktwice compare``) divide by."""
    return sum(float(rc) / 100.0 * float(length_m) / 1000.0 for rc, length_m in routes)


def aggregate(records: Iterable[dict], total: int, entry_status_hint: str | None = None) -> dict[str, Any]:
    """The LB 1.0 results JSON from route records (:meth:`RouteScorer.finish`).

    ``total``: the number of route × repetition records the suite should have. Records with the same
    ``index`` replace earlier ones (a resumed run re-saves a record, as LB 1.0's ``save_record``).

    * Global DS / RC / IS: plain means over ``total`` (missing records count 0), each with its sample
      std (n − 1) under ``scores_std_dev``.
    * Infractions per km: ``Σ counts / Σ (RC_i/100 · length_i km)`` over the records (floored at
      1 m, as LB's 0.001 km). LB 1.0 instead sums per-route ratios with RC in % (a known bug).
    * ``global_record`` is written both at the top level and under ``_checkpoint`` (where LB 1.0
      keeps it and its parsers read it); ``values`` / ``labels`` as LB 1.0 (strings, 3 decimals).
    """
    total = int(total)
    by_index: dict[int, dict] = {}
    extra_order: list[dict] = []
    for r in records:
        if "index" in r:
            by_index[int(r["index"])] = r
        else:
            extra_order.append(r)
    recs = [by_index[k] for k in sorted(by_index)] + extra_order
    n = max(total, len(recs))

    def col(section: str, key: str) -> list[float]:
        vals = [float(r[section][key]) for r in recs]
        return vals + [0.0] * (n - len(vals))

    scores: dict[str, float] = {}
    scores_std: dict[str, float] = {}
    for key in ("score_composed", "score_route", "score_penalty"):
        scores[key], scores_std[key] = _mean_std(col("scores", key))

    driven = driven_km((r["scores"]["score_route"], r["meta"]["route_length"]) for r in recs)
    denom = max(driven, MIN_DRIVEN_KM)
    counts = {k: sum(len(r["infractions"].get(k, [])) for r in recs) for k in INFRACTION_KEYS}
    per_km = {k: counts[k] / denom for k in INFRACTION_KEYS}

    exceptions = [[r["route_id"], r["index"], r["status"]] for r in recs if r["status"] != "Completed"]
    global_record: dict[str, Any] = {
        "route_id": -1,
        "index": -1,
        "status": "Completed" if not exceptions and len(recs) >= total else "Failed",
        "infractions": per_km,
        "scores": scores,
        "scores_std_dev": scores_std,
        "meta": {
            "exceptions": exceptions,
            "total_length_km": sum(float(r["meta"]["route_length"]) for r in recs) / 1000.0,
            "driven_km": driven,
            "infraction_counts": counts,
        },
    }
    entry_status, eligible = _entry_status(recs, total, entry_status_hint)

    def ex(r: dict, key: str) -> Any:
        return r.get("extras", {}).get("bench2drive", {}).get(key)

    success = [1.0 if ex(r, "success") else 0.0 for r in recs] + [0.0] * (n - len(recs))
    comfort = [float(c) for c in (ex(r, "comfort") for r in recs) if c is not None]
    eff = [float(e) for e in (ex(r, "efficiency") for r in recs) if e is not None]
    digests = sorted({str(r.get("extras", {}).get("rules_digest")) for r in recs if r.get("extras", {}).get("rules_digest")})
    extras = {
        "success_rate": 100.0 * float(np.mean(success)) if success else 0.0,
        "mean_comfort": 100.0 * float(np.mean(comfort)) if comfort else None,
        "mean_efficiency": float(np.mean(eff)) if eff else None,
        "rules_digest": digests[0] if len(digests) == 1 else None,
        "rules_digests": digests,
        "records": len(recs),
        "total": total,
    }
    values = ["{:.3f}".format(float(global_record[s][k])) for s, k, _ in _GLOBAL_VALUE_KEYS]
    labels = [lab for _, _, lab in _GLOBAL_VALUE_KEYS]
    return {
        "_checkpoint": {"global_record": global_record, "progress": [len(recs), total], "records": recs},
        "global_record": global_record,
        "entry_status": entry_status,
        "eligible": eligible,
        "sensors": [],
        "values": values,
        "labels": labels,
        "extras": extras,
    }


def summary_markdown(results: dict) -> str:
    """A ``summary.md``: global DS / RC / IS mean ± std, Bench2Drive extras, infractions / km, and one
    row per record."""
    g = results.get("global_record") or results["_checkpoint"]["global_record"]
    s, sd = g["scores"], g.get("scores_std_dev", {})
    ck = results["_checkpoint"]
    ex = results.get("extras", {})

    def pm(k: str) -> str:
        return f"{s[k]:.2f} ± {sd.get(k, 0.0):.2f}"

    def opt(v: Any, fmt: str = "{:.2f}") -> str:
        return "–" if v is None else fmt.format(v)

    done, total = ck["progress"]
    lines = [
        "# Leaderboard 1.0 results",
        "",
        f"Entry status: **{results.get('entry_status', '')}** — records {done} / {total}",
        "",
        "| metric | mean ± std |",
        "|---|---|",
        f"| Driving score (DS) | {pm('score_composed')} |",
        f"| Route completion (RC, %) | {pm('score_route')} |",
        f"| Infraction score (IS) | {s['score_penalty']:.3f} ± {sd.get('score_penalty', 0.0):.3f} |",
        f"| Success rate (%) | {opt(ex.get('success_rate'))} |",
        f"| Comfort (%) | {opt(ex.get('mean_comfort'))} |",
        f"| Efficiency (%) | {opt(ex.get('mean_efficiency'))} |",
        "",
        f"Infractions per km (driven {g.get('meta', {}).get('driven_km', 0.0):.3f} km):",
        "",
        "| " + " | ".join(INFRACTION_KEYS) + " |",
        "|" + "---|" * len(INFRACTION_KEYS),
        "| " + " | ".join(f"{g['infractions'][k]:.3f}" for k in INFRACTION_KEYS) + " |",
        "",
        "| index | route | status | DS | RC | IS | coll. ped/veh/layout | red | stop | outside % |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in ck["records"]:
        inf = r["infractions"]
        sc = r["scores"]
        pct = r.get("extras", {}).get("outside_route_lanes", {}).get("percentage")
        lines.append(
            f"| {r['index']} | {r['route_id']} | {r['status']} | {sc['score_composed']:.2f} | {sc['score_route']:.2f} | "
            f"{sc['score_penalty']:.3f} | {len(inf['collisions_pedestrian'])}/{len(inf['collisions_vehicle'])}/"
            f"{len(inf['collisions_layout'])} | {len(inf['red_light'])} | {len(inf['stop_infraction'])} | {opt(pct)} |"
        )
    if ex.get("rules_digest"):
        lines += ["", f"Rules digest: `{ex['rules_digest']}`"]
    elif ex.get("rules_digests"):
        lines += ["", "Rules digests differ across records: " + ", ".join(f"`{d}`" for d in ex["rules_digests"])]
    return "\n".join(lines) + "\n"
