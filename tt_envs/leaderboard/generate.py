"""The deterministic generation of a suite's routes and scenarios (SPEC §2, §4, §5); the files they are
written to are :mod:`tt_envs.leaderboard.routes_io`'s.

Generation. :func:`generate_suite` draws the routes of one suite with :func:`random_route` from a
``numpy`` generator seeded by ``(seed, crc32(suite), route number)``, writes the keypoints of
:func:`route_keypoints` and keeps a route only if those keypoints re-plan to the same length within
:data:`REPLAN_TOLERANCE` (1 %); the re-planned route (what a runner will build from the file) is the
one the scenarios are placed on. Scenario placement (:func:`place_scenarios`), with every trigger at
least :data:`MIN_TRIGGER_SPACING_M` from every other one of the route (straight-line distance, so
also along the route):

* every junction crossing of the route gets one: at a signalized junction type 8 when the route
  turns LEFT, 9 when it turns RIGHT, 7 when it goes STRAIGHT; at a stop-sign or uncontrolled
  junction type 10; the trigger is :data:`JUNCTION_TRIGGER_BEFORE_M` before the junction entry. A
  turn gets type 4 (obstacle after the turn) instead with probability :data:`TYPE4_SHARE`, its
  trigger :data:`TYPE4_AFTER_EXIT_M` past the junction exit (or when the junction one does not fit);
* the stretches between are filled with types 1, 2, 3 on straight road lanes (no connector, no lane
  change, heading within :data:`STRAIGHT_MAX_TURN_DEG` over the next :data:`STRAIGHT_WINDOW_M`), at
  least :data:`STRAIGHT_CLEARANCE_M` before the next junction and
  :data:`STRAIGHT_AFTER_JUNCTION_M` after the previous one, spaced 60 m plus a random 0–30 m.

No trigger lies within :data:`START_CLEAR_M` of the route start (the ego spawns there).
"""

from __future__ import annotations

import math
import os
import zlib
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tt_envs.constants import RoadOption
from tt_envs.leaderboard.routes_io import (DATA_DIR, DAYLIGHTS, DEFAULT_DAYLIGHT, DEFAULT_WEATHER, WEATHERS, RouteDef,
                                           ScenarioDef, save_routes, save_scenarios, suite_filenames)
from tt_envs.route.planning import DenseRoute, plan_route, random_route, route_keypoints
from tt_envs.towns import TRAINING_TOWNS, CompiledMap, get_town

__all__ = [
    "DEFAULT_SEED",
    "LONGEST6_TOWNS",
    "MIN_TRIGGER_SPACING_M",
    "SUITE_NAMES",
    "TOWN05_LONG_LENGTHS",
    "generate_routes",
    "generate_suite",
    "place_scenarios",
    "write_suite",
]

LONGEST6_TOWNS = ("town01", "town02", "town03", "town04", "town05", "town06")
#: Town05 Long's route lengths (m), SPEC §5.
TOWN05_LONG_LENGTHS = (1071.0, 862.0, 1018.0, 1651.0, 1248.0, 531.0, 992.0, 1272.0, 2101.0, 1555.0)
SUITE_NAMES = ("town05_long", "longest6", "train_town01", "train_town02", "train_town03", "train_town04", "train_town06", "smoke",
               "gen_val")

DEFAULT_SEED = 2023

# --- generation parameters ------------------------------------------------------------------------
#: Keypoints must re-plan to the generated length within this relative tolerance.
REPLAN_TOLERANCE = 0.01
#: Town05 Long routes are drawn in [0.9 L, 1.1 L] of their SPEC length L.
TOWN05_LONG_WINDOW = 0.10
LONGEST6_RANGE_M = (700.0, 2800.0)
#: Longest6 targets: 700 + 2100 · u^LONGEST6_SKEW at the 36 mid-quantiles u (mean ≈ 1.5 km).
LONGEST6_SKEW = 1.6
LONGEST6_WINDOW = 0.05
TRAINING_ROUTES = 50
TRAINING_RANGE_M = (200.0, 600.0)
SMOKE_ROUTES = 3
SMOKE_RANGE_M = (150.0, 300.0)
#: ``gen_val``: generated towns outside the training range gen:0-999, a few routes in each.
GEN_VAL_TOWNS = tuple(f"gen:{s}" for s in range(1000, 1020))
GEN_VAL_ROUTES = 5
GEN_VAL_RANGE_M = (400.0, 1200.0)
ROUTE_TRIES = 60

# --- scenario placement -----------------------------------------------------------------------------
MIN_TRIGGER_SPACING_M = 60.0
#: Random extra gap added after each straight-road trigger (m, uniform in [0, this]).
EXTRA_GAP_M = 30.0
START_CLEAR_M = 10.0
JUNCTION_TRIGGER_BEFORE_M = 10.0
TYPE4_AFTER_EXIT_M = 2.0
TYPE4_SHARE = 0.35
#: Route left after a type 4 trigger (m): the obstacle appears ≥ 8 m past the exit.
TYPE4_ROOM_M = 25.0
STRAIGHT_CLEARANCE_M = 40.0
STRAIGHT_AFTER_JUNCTION_M = 10.0
STRAIGHT_WINDOW_M = 30.0
STRAIGHT_MAX_TURN_DEG = 10.0
#: Control loss noise points past the trigger (m), SPEC §4.
CONTROL_LOSS_AT_M = (14.0, 48.0, 74.0)

_MOVEMENT_NAMES = {int(RoadOption.LEFT): "left", int(RoadOption.RIGHT): "right", int(RoadOption.STRAIGHT): "straight"}
_CONTROL_NAMES = {0: "none", 1: "signal", 2: "stop"}



# --------------------------------------------------------------------------------------------------
# Scenario placement
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Crossing:
    junction: int
    entry: int  # first dense index inside the junction (connector)
    exit: int  # first dense index after it
    movement: int  # RoadOption of the connector
    control: int  # 0 none, 1 signal, 2 stop


def _crossings(cmap: CompiledMap, route: DenseRoute) -> list[_Crossing]:
    lane = route.lane
    jid = np.where(cmap.lane_is_connector[lane], cmap.lane_junction[lane], -1)
    out = []
    n = len(lane)
    i = 0
    while i < n:
        if jid[i] < 0:
            i += 1
            continue
        j = i
        while j < n and jid[j] == jid[i]:
            j += 1
        mid = lane[(i + j - 1) // 2]
        out.append(_Crossing(int(jid[i]), i, j, int(cmap.lane_movement[mid]), int(cmap.junction_control[jid[i]])))
        i = j
    return out


def _straight_mask(cmap: CompiledMap, route: DenseRoute, crossings: list[_Crossing]) -> np.ndarray:
    """Dense points where a type 1/2/3 trigger may go (see the module docstring)."""
    s = route.s_along
    n = len(s)
    plain = (route.option == int(RoadOption.LANEFOLLOW)) & ~cmap.lane_is_connector[route.lane]
    bad_cum = np.concatenate([[0], np.cumsum(~plain)])
    end = np.searchsorted(s, s + STRAIGHT_WINDOW_M, side="right")
    ok = s >= START_CLEAR_M
    ok &= s[-1] - s >= STRAIGHT_CLEARANCE_M
    ok &= bad_cum[np.minimum(end, n)] - bad_cum[np.arange(n)] == 0
    entries = np.array([c.entry for c in crossings], np.int64)
    exits = np.array([c.exit for c in crossings], np.int64)
    if len(entries):
        nxt = np.searchsorted(entries, np.arange(n), side="left")  # first crossing entering at/after i
        has_next = nxt < len(entries)
        gap_next = np.where(has_next, s[entries[np.minimum(nxt, len(entries) - 1)]] - s, np.inf)
        ok &= gap_next >= STRAIGHT_CLEARANCE_M
        prv = np.searchsorted(exits, np.arange(n), side="right") - 1  # last crossing left at/before i
        has_prev = prv >= 0
        gap_prev = np.where(has_prev, s - s[np.clip(exits[np.maximum(prv, 0)], 0, n - 1)], np.inf)
        ok &= gap_prev >= STRAIGHT_AFTER_JUNCTION_M
    max_turn = math.radians(STRAIGHT_MAX_TURN_DEG)
    for i in np.flatnonzero(ok):
        d = np.angle(np.exp(1j * (route.yaw[i : end[i]] - route.yaw[i])))
        if len(d) and np.abs(d).max() > max_turn:
            ok[i] = False
    return ok


def _index_at(s: np.ndarray, value: float) -> int:
    return int(min(np.searchsorted(s, value - 1e-9, side="left"), len(s) - 1))


def place_scenarios(cmap: CompiledMap, route: DenseRoute, rng: np.random.Generator) -> list[ScenarioDef]:
    """Scenario triggers along ``route`` (rules in the module docstring), in route order."""
    s = route.s_along
    crossings = _crossings(cmap, route)
    chosen: list[tuple[int, int, dict]] = []  # (dense index, type, params)

    def fits(i: int) -> bool:
        p = route.xy[i]
        return all(math.hypot(*(route.xy[j] - p)) >= MIN_TRIGGER_SPACING_M for j, _t, _p in chosen)

    # 1. junctions: one scenario per crossing where it fits
    for c in crossings:
        base = {"junction": c.junction, "junction_entry_index": c.entry, "junction_exit_index": c.exit,
                "movement": _MOVEMENT_NAMES.get(c.movement, "follow"), "control": _CONTROL_NAMES[c.control]}
        opts: list[tuple[int, int, dict]] = []
        t_s = max(s[c.entry] - JUNCTION_TRIGGER_BEFORE_M, START_CLEAR_M)
        if t_s <= s[c.entry] - 3.0:
            if c.control == 1:
                typ = {int(RoadOption.LEFT): 8, int(RoadOption.RIGHT): 9}.get(c.movement, 7)
            else:
                typ = 10
            opts.append((_index_at(s, t_s), typ, dict(base)))
        if c.movement in (int(RoadOption.LEFT), int(RoadOption.RIGHT)) and c.exit < len(s):
            t4 = s[c.exit] + TYPE4_AFTER_EXIT_M
            if s[-1] - t4 >= TYPE4_ROOM_M:
                p4 = dict(base)
                p4["obstacle_distance_m"] = round(float(rng.uniform(8.0, 15.0)), 1)
                p4["actor"] = "cyclist" if rng.random() < 0.5 else "pedestrian"
                four = (_index_at(s, t4), 4, p4)
                if rng.random() < TYPE4_SHARE:
                    opts.insert(0, four)
                else:
                    opts.append(four)
        for cand in opts:
            if fits(cand[0]):
                chosen.append(cand)
                break

    # 2. straight stretches: types 1, 2, 3
    ok = _straight_mask(cmap, route, crossings)
    next_s = START_CLEAR_M
    for i in np.flatnonzero(ok):
        if s[i] < next_s or not fits(int(i)):
            continue
        typ = int(rng.choice([1, 2, 3]))
        if typ == 1:
            params: dict = {"noise_at_m": list(CONTROL_LOSS_AT_M), "steer_std": 0.01, "steps": 10}
        elif typ == 2:
            params = {"vehicle_distance_m": round(float(rng.uniform(20.0, 30.0)), 1)}
        else:
            params = {"pedestrian_distance_m": 12.0, "trigger_distance_m": 12.0, "speed_ms": 3.0, "side": "right"}
        chosen.append((int(i), typ, params))
        next_s = s[i] + MIN_TRIGGER_SPACING_M + float(rng.uniform(0.0, EXTRA_GAP_M))

    chosen.sort(key=lambda c: c[0])
    return [
        ScenarioDef(typ, float(route.xy[i, 0]), float(route.xy[i, 1]), float(route.yaw[i]), int(i), params)
        for i, typ, params in chosen
    ]


# --------------------------------------------------------------------------------------------------
# Suite generation
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _RouteSpec:
    town: str
    lo: float
    hi: float
    weather: str = DEFAULT_WEATHER
    daylight: str = DEFAULT_DAYLIGHT


def _suite_rng(name: str, seed: int, k: int) -> np.random.Generator:
    return np.random.default_rng([int(seed) & 0xFFFFFFFF, zlib.crc32(name.encode()), k])


def _longest6_specs(seed: int) -> list[_RouteSpec]:
    rng = _suite_rng("longest6", seed, 1_000_000)
    lo, hi = LONGEST6_RANGE_M
    n = 6 * len(LONGEST6_TOWNS)
    u = (np.arange(n) + 0.5) / n
    targets = lo + (hi - lo) * u**LONGEST6_SKEW  # sorted ascending
    groups = targets.reshape(6, len(LONGEST6_TOWNS))  # group g: the g-th sextile, one per town
    perm_town = [rng.permutation(len(LONGEST6_TOWNS)) for _ in range(6)]
    specs = []
    for t, town in enumerate(LONGEST6_TOWNS):
        slots = rng.permutation(6)  # which daylight each of the town's routes gets
        for k in range(6):
            g = k  # one target per sextile per town
            L = float(groups[g, perm_town[g][t]])
            d = int(slots[k])
            w = (t + d) % 6  # Latin square: (weather, daylight) pairs unique over the 36 routes
            specs.append(
                _RouteSpec(town, max(lo, L * (1 - LONGEST6_WINDOW)), min(hi, L * (1 + LONGEST6_WINDOW)), WEATHERS[w], DAYLIGHTS[d])
            )
    return specs


def _suite_specs(name: str, seed: int) -> list[_RouteSpec]:
    if name == "town05_long":
        w = TOWN05_LONG_WINDOW
        return [_RouteSpec("town05", L * (1 - w), L * (1 + w)) for L in TOWN05_LONG_LENGTHS]
    if name == "longest6":
        return _longest6_specs(seed)
    if name.startswith("train_"):
        town = name[len("train_") :]
        if town not in TRAINING_TOWNS:
            raise ValueError(f"generate_suite: unknown training suite {name!r}; training towns: {', '.join(TRAINING_TOWNS)}")
        return [_RouteSpec(town, *TRAINING_RANGE_M) for _ in range(TRAINING_ROUTES)]
    if name == "smoke":
        return [_RouteSpec("town01", *SMOKE_RANGE_M) for _ in range(SMOKE_ROUTES)]
    if name == "gen_val":
        return [_RouteSpec(town, *GEN_VAL_RANGE_M) for town in GEN_VAL_TOWNS for _ in range(GEN_VAL_ROUTES)]
    raise ValueError(f"generate_suite: unknown suite {name!r}; known suites: {', '.join(SUITE_NAMES)}")


def _draw_route(cmap: CompiledMap, rng: np.random.Generator, lo: float, hi: float, what: str) -> tuple[np.ndarray, DenseRoute]:
    for _ in range(ROUTE_TRIES):
        try:
            r = random_route(cmap, rng, lo, hi, max_tries=20)
        except RuntimeError:
            continue
        kp = np.round(route_keypoints(r), 3)
        try:
            r2 = plan_route(cmap, kp)
        except ValueError:
            continue
        if abs(r2.length - r.length) <= REPLAN_TOLERANCE * r.length and lo <= r2.length <= hi:
            return kp, r2
    raise RuntimeError(f"generate_suite: {what}: no route of {lo:.0f}-{hi:.0f} m in {cmap.name} re-planned within 1 % in {ROUTE_TRIES} tries")


def generate_suite(name: str, seed: int = DEFAULT_SEED, progress: Callable[[int, int], None] | None = None
                   ) -> tuple[list[RouteDef], dict[str, list[ScenarioDef]]]:
    """Routes and scenarios of suite ``name`` (one of :data:`SUITE_NAMES`); deterministic in ``seed``.
    ``progress(routes_done, routes_total)`` runs after every route."""
    return _generate(name, _suite_specs(name, seed), seed, progress)


def generate_routes(name: str, specs: Sequence[tuple[str, float, float]], seed: int = DEFAULT_SEED,
                    progress: Callable[[int, int], None] | None = None) -> tuple[list[RouteDef], dict[str, list[ScenarioDef]]]:
    """Routes of a suite defined outside this module (e.g. the teacher's validation suites): one
    route per ``(town, min_m, max_m)``, default weather and daylight, scenarios placed as for the
    benchmark suites; deterministic in ``(name, seed)``. ``progress`` as for :func:`generate_suite`."""
    return _generate(name, [_RouteSpec(str(t), float(lo), float(hi)) for t, lo, hi in specs], seed, progress)


def _generate(name: str, specs: list[_RouteSpec], seed: int, progress: Callable[[int, int], None] | None = None
              ) -> tuple[list[RouteDef], dict[str, list[ScenarioDef]]]:
    routes: list[RouteDef] = []
    scenarios: dict[str, list[ScenarioDef]] = {}
    if progress is not None:
        progress(0, len(specs))  # before the first town compiles, which takes the longest
    for k, sp in enumerate(specs):
        rng = _suite_rng(name, seed, k)
        cmap = get_town(sp.town)
        kp, dense = _draw_route(cmap, rng, sp.lo, sp.hi, f"{name} route {k}")
        rid = str(k)
        routes.append(RouteDef(rid, sp.town, kp, sp.weather, sp.daylight, round(dense.length, 1)))
        scenarios[rid] = place_scenarios(cmap, dense, rng)
        if progress is not None:
            progress(k + 1, len(specs))
    return routes, scenarios


def write_suite(name: str, out_dir: str | os.PathLike | None = None, seed: int = DEFAULT_SEED) -> tuple[Path, Path]:
    """Generate suite ``name`` and write its XML and JSON into ``out_dir`` (default :data:`DATA_DIR`)."""
    out = Path(out_dir) if out_dir is not None else DATA_DIR
    routes, scen = generate_suite(name, seed)
    xml_name, json_name = suite_filenames(name)
    return save_routes(out / xml_name, routes, suite=name, seed=seed), save_scenarios(out / json_name, scen, suite=name, seed=seed)
