"""Benchmark routes and scenarios on disk, and their deterministic generation (SPEC §2, §4, §5).

Files.

* **Routes XML**, CARLA's layout: ``<routes><route id="0" town="town05" weather="Clear"
  daylight="Noon" length="1071.3"><waypoint x=".." y=".." z="0.0"/>…</route></routes>``. The
  waypoints are the sparse *keypoints* in world metres (CARLA's frame, SPEC §1); a runner densifies
  them with :func:`tt_envs.route.plan_route`. ``weather``, ``daylight`` and ``length`` (the planned
  length in m, for information) are optional; CARLA's own files (``town="Town05"``, waypoints with
  pitch/roll/yaw) load too: the town is lower-cased and extra attributes are ignored.
* **Scenario JSON**, ours: ``{"format": "thinktwice-scenarios/1", "yaw_unit": "rad", "routes":
  {"<route id>": [{"type": 3, "trigger": {"x": .., "y": .., "yaw": ..}, "route_index": 412,
  "params": {..}}, …]}}``. ``route_index`` is the index of the trigger on the dense route planned
  from the route's keypoints; ``trigger`` repeats that dense point and its heading (rad, world frame)
  so a reader without the planner still knows where it is.

Both are written atomically (temporary file in the same folder, then ``os.replace``) with a fixed
number of decimals, so equal content means equal bytes.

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

import json
import math
import os
import re
import xml.etree.ElementTree as ET
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tt_envs.constants import RoadOption
from tt_envs.fileio import atomic_write_bytes
from tt_envs.route.planning import DenseRoute, plan_route, random_route, route_keypoints
from tt_envs.scenarios.base import MAX_TRIGGER_OFFSET_M
from tt_envs.towns import TRAINING_TOWNS, CompiledMap, get_town


__all__ = [
    "DATA_DIR",
    "DAYLIGHTS",
    "DEFAULT_DAYLIGHT",
    "DEFAULT_SEED",
    "DEFAULT_WEATHER",
    "KNOWN_WEATHERS",
    "LONGEST6_TOWNS",
    "MIN_TRIGGER_SPACING_M",
    "SCENARIO_TYPES",
    "SUITE_NAMES",
    "TOWN05_LONG_LENGTHS",
    "WEATHERS",
    "RouteDef",
    "ScenarioDef",
    "check_planned_route",
    "check_route_id",
    "generate_suite",
    "load_routes",
    "load_scenarios",
    "place_scenarios",
    "plan_route_def",
    "routes_xml_bytes",
    "save_routes",
    "save_scenarios",
    "scenarios_json_bytes",
    "suite_filenames",
    "write_suite",
]

#: The packaged route/scenario files and ``benchmarks.yaml`` (a checkout's top-level one links to it).
DATA_DIR = Path(__file__).resolve().parent / "data"

#: Longest6's six weathers and six daylights (SPEC §5); "Clear" is the default (Town05 Long).
WEATHERS = ("Cloudy", "Wet", "MidRain", "WetCloudy", "HardRain", "SoftRain")
DAYLIGHTS = ("Night", "Twilight", "Dawn", "Morning", "Noon", "Sunset")
DEFAULT_WEATHER = "Clear"
DEFAULT_DAYLIGHT = "Noon"
KNOWN_WEATHERS = (DEFAULT_WEATHER,) + WEATHERS

#: Leaderboard 1.0 scenario types used here (SPEC §4).
SCENARIO_TYPES: dict[int, str] = {
    1: "control_loss",
    2: "leading_vehicle_brakes",
    3: "pedestrian_from_occlusion",
    4: "obstacle_after_turn",
    7: "crossing_runs_red_light",
    8: "unprotected_left_turn",
    9: "right_turn_crossing_traffic",
    10: "unsignalized_junction_crossing",
}

LONGEST6_TOWNS = ("town01", "town02", "town03", "town04", "town05", "town06")
#: Town05 Long's route lengths (m), SPEC §5.
TOWN05_LONG_LENGTHS = (1071.0, 862.0, 1018.0, 1651.0, 1248.0, 531.0, 992.0, 1272.0, 2101.0, 1555.0)
SUITE_NAMES = ("town05_long", "longest6", "train_town01", "train_town02", "train_town03", "train_town04", "train_town06", "smoke",
               "gen_val")

DEFAULT_SEED = 2023
FORMAT_SCENARIOS = "thinktwice-scenarios/1"
GENERATOR = "thinktwice-gym routes_io/1"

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
# Records
# --------------------------------------------------------------------------------------------------
def _yaw_4(yaw: float) -> float:
    """Yaw rounded to 4 decimals, with -pi written as +pi and -0.0 as 0.0: each pair is one heading,
    and which sign a wrap gives at pi or 0 depends on the numpy build (2.4.6 flipped both), which must
    not change the packaged bytes."""
    r = round(float(yaw), 4) + 0.0  # + 0.0 turns -0.0 into 0.0
    return 3.1416 if r == -3.1416 else r


@dataclass
class RouteDef:
    """One benchmark route: sparse keypoints ``(K, 2)`` in world metres, its town and conditions."""

    id: str
    town: str
    keypoints: np.ndarray
    weather: str = DEFAULT_WEATHER
    daylight: str = DEFAULT_DAYLIGHT
    #: planned length (m) as written by the generator; None when the file has none
    length: float | None = None

    def __post_init__(self) -> None:
        self.id = str(self.id)
        kp = np.asarray(self.keypoints, dtype=np.float64)
        if kp.ndim != 2 or kp.shape[1] != 2 or len(kp) < 2:
            raise ValueError(f"route {self.id}: keypoints must have shape (K, 2) with K >= 2, got {kp.shape}")
        self.keypoints = kp


@dataclass
class ScenarioDef:
    """One scenario of a route: LB 1.0 ``type``, trigger point on the dense route and parameters."""

    type: int
    x: float
    y: float
    yaw: float  # rad, world frame
    route_index: int
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if int(self.type) not in SCENARIO_TYPES:
            raise ValueError(f"scenario type must be one of {sorted(SCENARIO_TYPES)}, got {self.type!r}")
        self.type = int(self.type)
        if int(self.route_index) < 0:
            raise ValueError(f"scenario route_index must be >= 0, got {self.route_index!r}")
        self.route_index = int(self.route_index)

    @property
    def name(self) -> str:
        return SCENARIO_TYPES[self.type]

    def as_json(self) -> dict:
        return {
            "type": self.type,
            "trigger": {"x": round(float(self.x), 3), "y": round(float(self.y), 3), "yaw": _yaw_4(self.yaw)},
            "route_index": self.route_index,
            "params": self.params,
        }


# --------------------------------------------------------------------------------------------------
# Files
# --------------------------------------------------------------------------------------------------
def _fmt(v: float, nd: int = 3) -> str:
    s = f"{float(v):.{nd}f}"
    return f"{0.0:.{nd}f}" if float(s) == 0.0 else s  # no "-0.000"


def routes_xml_bytes(routes: Sequence[RouteDef], *, suite: str | None = None, seed: int | None = None) -> bytes:
    """The routes XML of ``routes`` as bytes (keypoints with 3 decimals, deterministic)."""
    root = ET.Element("routes")
    if suite is not None:
        root.set("suite", str(suite))
    if seed is not None:
        root.set("seed", str(int(seed)))
    if suite is not None or seed is not None:
        root.set("generator", GENERATOR)
    ids = [r.id for r in routes]
    if len(set(ids)) != len(ids):
        raise ValueError(f"routes: duplicate route ids in {ids}")
    for r in routes:
        el = ET.SubElement(root, "route", id=str(r.id), town=str(r.town), weather=str(r.weather), daylight=str(r.daylight))
        if r.length is not None:
            el.set("length", _fmt(r.length, 1))
        for x, y in r.keypoints:
            ET.SubElement(el, "waypoint", x=_fmt(x), y=_fmt(y), z="0.0")
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def save_routes(path: str | os.PathLike, routes: Sequence[RouteDef], *, suite: str | None = None, seed: int | None = None) -> Path:
    """Write the routes XML atomically; returns the path."""
    return atomic_write_bytes(path, routes_xml_bytes(routes, suite=suite, seed=seed))


def load_routes(path: str | os.PathLike) -> list[RouteDef]:
    """Read a routes XML (ours or CARLA's); errors are ``ValueError`` naming the file and route."""
    path = Path(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise ValueError(f"{path}: not a valid routes XML: {e}") from None
    except OSError as e:
        raise ValueError(f"{path}: cannot read routes XML: {e.strerror or e}") from None
    if root.tag != "routes":
        raise ValueError(f"{path}: root element must be <routes>, got <{root.tag}>")
    out: list[RouteDef] = []
    seen: set[str] = set()
    for n, el in enumerate(root.findall("route")):
        rid = el.get("id")
        where = f"{path}: route {rid if rid is not None else f'#{n}'}"
        if rid is None:
            raise ValueError(f"{where}: missing attribute 'id'")
        if rid in seen:
            raise ValueError(f"{where}: duplicate route id")
        check_route_id(rid, where)
        seen.add(rid)
        town = el.get("town")
        if not town:
            raise ValueError(f"{where}: missing attribute 'town'")
        pts = []
        for k, wp in enumerate(el.findall("waypoint")):
            try:
                pts.append((float(wp.get("x")), float(wp.get("y"))))
            except (TypeError, ValueError):
                raise ValueError(f"{where}: waypoint {k}: x and y must be numbers, got x={wp.get('x')!r} y={wp.get('y')!r}") from None
        if len(pts) < 2:
            raise ValueError(f"{where}: needs at least 2 waypoints, got {len(pts)}")
        length = el.get("length")
        try:
            length_v = float(length) if length is not None else None
        except ValueError:
            raise ValueError(f"{where}: length must be a number, got {length!r}") from None
        out.append(
            RouteDef(
                id=rid,
                town=town.lower(),
                keypoints=np.array(pts, dtype=np.float64),
                weather=el.get("weather", DEFAULT_WEATHER),
                daylight=el.get("daylight", DEFAULT_DAYLIGHT),
                length=length_v,
            )
        )
    if not out:
        raise ValueError(f"{path}: no <route> elements")
    return out


def scenarios_json_bytes(
    scenarios: Mapping[str, Sequence[ScenarioDef]], *, suite: str | None = None, seed: int | None = None
) -> bytes:
    """The scenario JSON as bytes (sorted keys inside records, routes in the given order)."""
    doc: dict[str, Any] = {"format": FORMAT_SCENARIOS, "yaw_unit": "rad"}
    if suite is not None:
        doc["suite"] = suite
    if seed is not None:
        doc["seed"] = int(seed)
    # one scenario per line: small diffs, still readable
    head = json.dumps(doc, indent=1)[:-2]  # drop the closing "\n}"
    parts = []
    for rid, lst in scenarios.items():
        items = ",\n".join("   " + json.dumps(s.as_json(), separators=(", ", ": ")) for s in lst)
        parts.append(f"  {json.dumps(str(rid))}: [" + (f"\n{items}\n  ]" if lst else "]"))
    body = ",\n".join(parts)
    return (head + ',\n "routes": {' + (f"\n{body}\n " if parts else "") + "}\n}\n").encode()


def save_scenarios(
    path: str | os.PathLike, scenarios: Mapping[str, Sequence[ScenarioDef]], *, suite: str | None = None, seed: int | None = None
) -> Path:
    """Write the scenario JSON atomically; returns the path."""
    return atomic_write_bytes(path, scenarios_json_bytes(scenarios, suite=suite, seed=seed))


def load_scenarios(path: str | os.PathLike) -> dict[str, list[ScenarioDef]]:
    """Read a scenario JSON: ``{route id: [ScenarioDef, ...]}``; errors name the file and entry."""
    path = Path(path)
    try:
        doc = json.loads(path.read_text())
    except json.JSONDecodeError as e:
        raise ValueError(f"{path}: not valid JSON: {e}") from None
    except OSError as e:
        raise ValueError(f"{path}: cannot read scenario JSON: {e.strerror or e}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("routes"), dict):
        raise ValueError(f"{path}: expected an object with a 'routes' object")
    if doc.get("format", FORMAT_SCENARIOS) != FORMAT_SCENARIOS:
        raise ValueError(f"{path}: unknown format {doc.get('format')!r} (expected {FORMAT_SCENARIOS!r})")
    unit = doc.get("yaw_unit", "rad")
    if unit not in ("rad", "deg"):
        raise ValueError(f"{path}: yaw_unit must be 'rad' or 'deg', got {unit!r}")
    out: dict[str, list[ScenarioDef]] = {}
    for rid, lst in doc["routes"].items():
        if not isinstance(lst, list):
            raise ValueError(f"{path}: routes.{rid}: expected a list of scenarios")
        items = []
        for k, s in enumerate(lst):
            where = f"{path}: routes.{rid}[{k}]"
            if not isinstance(s, dict):
                raise ValueError(f"{where}: expected an object")
            unknown = set(s) - {"type", "trigger", "route_index", "params"}
            if unknown:
                raise ValueError(f"{where}: unknown key(s) {sorted(unknown)}")
            try:
                t = s["trigger"]
                yaw = float(t["yaw"])
                items.append(
                    ScenarioDef(
                        type=s["type"],
                        x=float(t["x"]),
                        y=float(t["y"]),
                        yaw=math.radians(yaw) if unit == "deg" else yaw,
                        route_index=s["route_index"],
                        params=dict(s.get("params") or {}),
                    )
                )
            except KeyError as e:
                raise ValueError(f"{where}: missing key {e.args[0]!r}") from None
            except (TypeError, ValueError) as e:
                raise ValueError(f"{where}: {e}") from None
        out[str(rid)] = items
    return out


def suite_filenames(name: str) -> tuple[str, str]:
    """File names of a suite's routes XML and scenario JSON in :data:`DATA_DIR`."""
    return f"routes_{name}.xml", f"scenarios_{name}.json"


# --------------------------------------------------------------------------------------------------
# Checks at load: a suite never starts on data that would fail mid-run
# --------------------------------------------------------------------------------------------------
#: A route or scenario id becomes part of a record's file name: letters, digits, ``_ . -`` only.
SAFE_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")
#: The shortest planned route a suite may hold (a route of coincident points has nothing to drive).
MIN_ROUTE_LENGTH_M = 10.0


def check_route_id(rid: str, where: str) -> None:
    """``rid`` is usable as part of a file name (no path separators, no ``..``)."""
    if not SAFE_ID.match(rid) or ".." in rid:
        raise ValueError(f"{where}: id {rid!r} must be 1-64 letters, digits, '_', '.' or '-' (not starting with "
                         "'.' or '-', no '..'), since it names the record file")


def check_planned_route(route: RouteDef, scenarios: Sequence[ScenarioDef], where: str) -> DenseRoute:
    """Plan ``route`` on its town and check what would otherwise fail during the drive: keypoints
    finite and on the network (within the planner's snap distance), a planned length of at least
    :data:`MIN_ROUTE_LENGTH_M`, every scenario trigger on the route (within the scenarios' offset
    tolerance) with a route index inside it. Errors name ``where`` (file and route) and the field."""
    kp = route.keypoints
    bad = np.nonzero(~np.isfinite(kp).all(axis=1))[0]
    if len(bad):
        raise ValueError(f"{where}: waypoint {int(bad[0])}: x and y must be finite, got {kp[bad[0]].tolist()}")
    try:
        dense = plan_route(get_town(route.town), kp)
    except ValueError as e:
        raise ValueError(f"{where}: {e}") from None
    if dense.length < MIN_ROUTE_LENGTH_M:
        raise ValueError(f"{where}: the planned route is {dense.length:.1f} m long; a route needs at least "
                         f"{MIN_ROUTE_LENGTH_M:g} m (are its waypoints all at one place?)")
    for k, sc in enumerate(scenarios):
        xy = np.array([sc.x, sc.y], float)
        if not np.isfinite(xy).all() or not math.isfinite(float(sc.yaw)):
            raise ValueError(f"{where}: scenario {k} (type {sc.type}): trigger x, y and yaw must be finite")
        d = float(np.min(np.linalg.norm(dense.xy - xy, axis=1)))
        if d >= MAX_TRIGGER_OFFSET_M:
            raise ValueError(f"{where}: scenario {k} (type {sc.type}): trigger ({sc.x:.1f}, {sc.y:.1f}) is {d:.1f} m "
                             f"from the route; it must lie within {MAX_TRIGGER_OFFSET_M:g} m of it")
        if sc.route_index >= len(dense.xy):
            raise ValueError(f"{where}: scenario {k} (type {sc.type}): route_index {sc.route_index} is past the "
                             f"route's {len(dense.xy)} points")
    return dense


# --------------------------------------------------------------------------------------------------
# Planning a route file
# --------------------------------------------------------------------------------------------------
def plan_route_def(route: RouteDef, cmap: CompiledMap | None = None) -> DenseRoute:
    """The dense route a runner builds from ``route``'s keypoints (``plan_route`` on its town)."""
    return plan_route(cmap if cmap is not None else get_town(route.town), route.keypoints)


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


def generate_suite(name: str, seed: int = DEFAULT_SEED) -> tuple[list[RouteDef], dict[str, list[ScenarioDef]]]:
    """Routes and scenarios of suite ``name`` (one of :data:`SUITE_NAMES`); deterministic in ``seed``."""
    return _generate(name, _suite_specs(name, seed), seed)


def generate_routes(name: str, specs: Sequence[tuple[str, float, float]], seed: int = DEFAULT_SEED
                    ) -> tuple[list[RouteDef], dict[str, list[ScenarioDef]]]:
    """Routes of a suite defined outside this module (e.g. the teacher's validation suites): one
    route per ``(town, min_m, max_m)``, default weather and daylight, scenarios placed as for the
    benchmark suites; deterministic in ``(name, seed)``."""
    return _generate(name, [_RouteSpec(str(t), float(lo), float(hi)) for t, lo, hi in specs], seed)


def _generate(name: str, specs: list[_RouteSpec], seed: int) -> tuple[list[RouteDef], dict[str, list[ScenarioDef]]]:
    routes: list[RouteDef] = []
    scenarios: dict[str, list[ScenarioDef]] = {}
    for k, sp in enumerate(specs):
        rng = _suite_rng(name, seed, k)
        cmap = get_town(sp.town)
        kp, dense = _draw_route(cmap, rng, sp.lo, sp.hi, f"{name} route {k}")
        rid = str(k)
        routes.append(RouteDef(rid, sp.town, kp, sp.weather, sp.daylight, round(dense.length, 1)))
        scenarios[rid] = place_scenarios(cmap, dense, rng)
    return routes, scenarios


def write_suite(name: str, out_dir: str | os.PathLike | None = None, seed: int = DEFAULT_SEED) -> tuple[Path, Path]:
    """Generate suite ``name`` and write its XML and JSON into ``out_dir`` (default :data:`DATA_DIR`)."""
    out = Path(out_dir) if out_dir is not None else DATA_DIR
    routes, scen = generate_suite(name, seed)
    xml_name, json_name = suite_filenames(name)
    return save_routes(out / xml_name, routes, suite=name, seed=seed), save_scenarios(out / json_name, scen, suite=name, seed=seed)
