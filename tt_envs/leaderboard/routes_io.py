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

Generation (the routes and scenarios of a suite, deterministic from a seed) is in
:mod:`tt_envs.leaderboard.generate`.
"""

from __future__ import annotations

import json
import math
import os
import re
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from tt_envs.fileio import atomic_write_bytes
from tt_envs.route.planning import DenseRoute, plan_route
from tt_envs.scenarios.base import MAX_TRIGGER_OFFSET_M
from tt_envs.towns import CompiledMap, get_town


__all__ = [
    "DATA_DIR",
    "DAYLIGHTS",
    "DEFAULT_DAYLIGHT",
    "DEFAULT_WEATHER",
    "KNOWN_WEATHERS",
    "SCENARIO_TYPES",
    "WEATHERS",
    "RouteDef",
    "ScenarioDef",
    "check_planned_route",
    "check_route_id",
    "load_routes",
    "load_scenarios",
    "plan_route_def",
    "routes_xml_bytes",
    "save_routes",
    "save_scenarios",
    "scenarios_json_bytes",
    "suite_filenames",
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

FORMAT_SCENARIOS = "thinktwice-scenarios/1"
GENERATOR = "thinktwice-gym routes_io/1"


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
