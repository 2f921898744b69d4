"""The 3-D scene the cameras see: a flat textured ground plus vertical prisms, in the world frame.

Frames: the world frame of :mod:`tt_envs.constants` (CARLA's x east, y south, z up, ``yaw = atan2(dy,
dx)`` clockwise seen from above). The ground is the plane ``z = 0``; every solid is a vertical prism
(an oriented footprint box ``[x, y, yaw, length, width]`` extruded from ``z0`` to ``z1``), the model the
LiDAR uses too (heights shared with :mod:`tt_envs.sensors.lidar`, so both sensors see the same town).

:class:`StaticScene` (built once per town, cached weakly per :class:`~tt_envs.towns.CompiledMap`):

* **ground**: one world-aligned uint8 *material* raster (the convention of
  :class:`tt_envs.sensors.bev.StaticLayers`: pixel ``(row, col)`` covers world ``x in origin_x +
  [col, col+1)/ppm``, ``y in origin_y + [row, row+1)/ppm``), default 8 px/m. Materials: grass, road,
  white / yellow lane markings, sidewalk, crosswalk paint, each with a "lit" twin inside the light pool
  of a street lamp (same colour by day, brighter at night). Colour and semantic class of a material
  come from :data:`PALETTE` (one look-up table each), so the colour raster and the semantic raster are
  the same array seen through two tables.
* **ground prisms** (standing on ``z = 0``): buildings (heights 6–25 m,
  :func:`~tt_envs.sensors.lidar.building_heights`), street-lamp poles (6 m), traffic-light poles
  (4.4 m) at the right kerb of every signalized approach 1 m past the stop line, stop-sign posts
  (2.3 m) at the right kerb of every stop approach 0.5 m before the stop line.
* **elevated prisms** (``z0 > 0``): traffic-light heads (0.5 m wide, 1.2 m tall, 4.4–5.6 m) on their
  poles, facing the approaching traffic, lit from the approach state each tick; red stop-sign plates
  (0.75 m, 1.55–2.3 m); street-lamp heads (5.6–6.0 m, lit at night).

:class:`DynamicScene` (per tick): vehicle boxes with their kinds (heights car 1.5, van 2.0, truck 3.2,
bicycle 1.6 m with its rider; paint colour from the vehicle's index), pedestrians (their footprints,
1.8 m, clothing from the index), approach states (``0 green, 1 yellow, 2 red, 3 uncontrolled``) and
optionally the ego's own box (cameras on the roof see it, as in CARLA).

Semantic classes (:data:`SEMANTIC_CLASSES`, SPEC §6) are contiguous ids ``0..12``; the traffic-light
head's face towards the traffic carries its state (red / yellow / green ids), the rest of a traffic
light (pole, housing, and the face when the approach is uncontrolled) is the plain traffic-light id.
:data:`CARLA_SEMANTIC_IDS` maps them onto CARLA 0.9.10's CityScapes ids.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np
from highway_env.road.lane import LineType
from numpy.typing import ArrayLike

from tt_envs.sensors.lidar import (
    EGO_HEIGHT_M,
    PEDESTRIAN_HEIGHT_M,
    POLE_HEIGHT_M,
    PROP_KIND,
    VEHICLE_HEIGHTS_M,
    building_heights,
)

__all__ = [
    "SEMANTIC_CLASSES",
    "SEM_OTHER",
    "SEM_BUILDING",
    "SEM_PEDESTRIAN",
    "SEM_POLE",
    "SEM_ROAD_LINE",
    "SEM_ROAD",
    "SEM_SIDEWALK",
    "SEM_VEHICLE",
    "SEM_TRAFFIC_SIGN",
    "SEM_TRAFFIC_LIGHT",
    "SEM_TRAFFIC_LIGHT_RED",
    "SEM_TRAFFIC_LIGHT_YELLOW",
    "SEM_TRAFFIC_LIGHT_GREEN",
    "CARLA_SEMANTIC_IDS",
    "SEMANTIC_COLORS",
    "colorize_semantic",
    "Palette",
    "PALETTE",
    "Prisms",
    "StaticScene",
    "DynamicScene",
    "static_scene",
    "hash_u32",
    "GROUND_PIXELS_PER_METER",
]

# --------------------------------------------------------------------------------------------------
# Semantic classes (SPEC §6)
# --------------------------------------------------------------------------------------------------
SEMANTIC_CLASSES = (
    "other",
    "building",
    "pedestrian",
    "pole",
    "road_line",
    "road",
    "sidewalk",
    "vehicle",
    "traffic_sign",
    "traffic_light",
    "traffic_light_red",
    "traffic_light_yellow",
    "traffic_light_green",
)
(
    SEM_OTHER,
    SEM_BUILDING,
    SEM_PEDESTRIAN,
    SEM_POLE,
    SEM_ROAD_LINE,
    SEM_ROAD,
    SEM_SIDEWALK,
    SEM_VEHICLE,
    SEM_TRAFFIC_SIGN,
    SEM_TRAFFIC_LIGHT,
    SEM_TRAFFIC_LIGHT_RED,
    SEM_TRAFFIC_LIGHT_YELLOW,
    SEM_TRAFFIC_LIGHT_GREEN,
) = range(len(SEMANTIC_CLASSES))

#: Our class id -> CARLA 0.9.10 semantic tag (3 Other, 1 Building, 4 Pedestrian, 5 Pole, 6 RoadLine,
#: 7 Road, 8 Sidewalk, 10 Vehicles, 12 TrafficSign, 18 TrafficLight). CARLA has no light colours.
CARLA_SEMANTIC_IDS = np.array([3, 1, 4, 5, 6, 7, 8, 10, 12, 18, 18, 18, 18], np.uint8)

#: Display colours of the classes (CityScapes-like), for :func:`colorize_semantic`.
SEMANTIC_COLORS = np.array(
    [
        (0, 0, 0),
        (70, 70, 70),
        (220, 20, 60),
        (153, 153, 153),
        (157, 234, 50),
        (128, 64, 128),
        (244, 35, 232),
        (0, 0, 142),
        (220, 220, 0),
        (250, 170, 30),
        (255, 0, 0),
        (255, 255, 0),
        (0, 255, 0),
    ],
    np.uint8,
)


def colorize_semantic(sem: np.ndarray) -> np.ndarray:
    """(..., ) class ids -> (..., 3) uint8 RGB display image."""
    return SEMANTIC_COLORS[np.minimum(np.asarray(sem), len(SEMANTIC_COLORS) - 1)]


# --------------------------------------------------------------------------------------------------
# Materials: every rendered pixel is one of <= 256 materials; colour and class are looked up per material
# --------------------------------------------------------------------------------------------------
#: Ground materials (even = plain, odd = inside a street lamp's light pool).
M_GRASS, M_ROAD, M_LINE_WHITE, M_LINE_YELLOW, M_SIDEWALK, M_CROSSWALK = 0, 2, 4, 6, 8, 10
GROUND_LIT_OFFSET = 1
N_GROUND = 12
#: Sky gradient materials, zenith (first) to horizon (last).
M_SKY0 = 12
N_SKY = 12
#: Shaded solid materials: ``M_SOLID0 + 4 * base + shade`` with shade 0 top, 1 lit, 2 mid, 3 dark.
M_SOLID0 = 24
SHADE_TOP, SHADE_LIT, SHADE_MID, SHADE_DARK = 0, 1, 2, 3
#: Emissive materials (keep their glow at night).
M_TL_LIT_RED, M_TL_LIT_YELLOW, M_TL_LIT_GREEN, M_HEADLIGHT, M_TAILLIGHT, M_LAMP = range(240, 246)

_VEHICLE_PAINTS = [
    (225, 225, 225), (170, 172, 175), (110, 112, 115), (32, 32, 34), (170, 25, 25), (110, 20, 25),
    (30, 60, 150), (90, 140, 200), (25, 35, 70), (40, 110, 60), (30, 60, 40), (220, 180, 30),
    (220, 110, 30), (100, 70, 45), (200, 185, 150), (30, 120, 130),
]
_FACADES = [
    (170, 150, 130), (190, 180, 160), (150, 90, 70), (120, 120, 125), (200, 200, 195), (160, 170, 180),
    (130, 100, 80), (180, 160, 110), (100, 110, 120), (210, 190, 170), (140, 130, 120), (175, 120, 95),
]
_CLOTHES = [
    (180, 40, 40), (40, 70, 150), (50, 50, 55), (220, 220, 215), (60, 120, 60), (200, 160, 40),
    (120, 60, 130), (140, 100, 70),
]
_PANTS = [(40, 45, 70), (30, 30, 30), (110, 100, 85)]

# solid "bases" (each gets 4 shaded materials)
B_VEHICLE0 = 0
B_FACADE0 = B_VEHICLE0 + len(_VEHICLE_PAINTS)
B_CLOTHES0 = B_FACADE0 + len(_FACADES)
B_PANTS0 = B_CLOTHES0 + len(_CLOTHES)
B_SKIN = B_PANTS0 + len(_PANTS)
B_POLE = B_SKIN + 1
B_TL_POLE = B_POLE + 1
B_TL_FACE0 = B_TL_POLE + 1  # + state: green, yellow, red, off (the face towards the traffic)
B_SIGN_POST = B_TL_FACE0 + 4
B_STOP_RED = B_SIGN_POST + 1
B_SIGN_BACK = B_STOP_RED + 1
B_GLASS = B_SIGN_BACK + 1
B_WINDOW = B_GLASS + 1
B_LAMP_HOUSING = B_WINDOW + 1
B_EGO = B_LAMP_HOUSING + 1
N_BASES = B_EGO + 1
assert M_SOLID0 + 4 * N_BASES <= 240

#: Per-base default shade multipliers (top, lit, mid, dark) of the neutral (ClearNoon) look.
NEUTRAL_SHADES = (1.08, 1.0, 0.8, 0.62)


def solid_material(base: ArrayLike, shade: ArrayLike) -> np.ndarray:
    return (M_SOLID0 + 4 * np.asarray(base, np.int64) + np.asarray(shade, np.int64)).astype(np.uint8)


@dataclass(frozen=True)
class Palette:
    """The material table: day colour, night glow, semantic class and flags of each of 256 materials.

    ``rgb``: (256, 3) uint8 neutral (ClearNoon) colour, solids already shaded with
    :data:`NEUTRAL_SHADES`; ``base_rgb``: the unshaded colour; ``shade``: the shade level (-1 for ground,
    sky, emissive); ``glow``: (256, 3) emitted colour at night (zero unless ``emissive``); ``sem``: class
    id; ``road_like``: wet-road look applies; ``lit_pool``: ground inside a street lamp's light pool.
    """

    rgb: np.ndarray
    base_rgb: np.ndarray
    shade: np.ndarray
    glow: np.ndarray
    sem: np.ndarray
    emissive: np.ndarray
    road_like: np.ndarray
    lit_pool: np.ndarray
    sky: np.ndarray


def _build_palette() -> Palette:
    base_rgb = np.zeros((256, 3), np.float64)
    sem = np.zeros(256, np.uint8)
    shade = np.full(256, -1, np.int8)
    glow = np.zeros((256, 3), np.float64)
    emissive = np.zeros(256, bool)
    road_like = np.zeros(256, bool)
    lit_pool = np.zeros(256, bool)
    sky = np.zeros(256, bool)
    ground = {
        M_GRASS: ((86, 110, 60), SEM_OTHER, False),
        M_ROAD: ((82, 82, 86), SEM_ROAD, True),
        M_LINE_WHITE: ((212, 212, 206), SEM_ROAD_LINE, True),
        M_LINE_YELLOW: ((205, 172, 60), SEM_ROAD_LINE, True),
        M_SIDEWALK: ((152, 148, 140), SEM_SIDEWALK, False),
        M_CROSSWALK: ((206, 206, 200), SEM_ROAD_LINE, True),
    }
    for m, (c, s, road) in ground.items():
        for k in (0, GROUND_LIT_OFFSET):
            base_rgb[m + k] = c
            sem[m + k] = s
            road_like[m + k] = road
        lit_pool[m + GROUND_LIT_OFFSET] = True
    top, hor = np.array([70.0, 120.0, 200.0]), np.array([175.0, 205.0, 232.0])
    for i in range(N_SKY):
        w = i / (N_SKY - 1)
        base_rgb[M_SKY0 + i] = top * (1 - w) + hor * w
        sem[M_SKY0 + i] = SEM_OTHER
        sky[M_SKY0 + i] = True

    def put(b: int, c, s: int) -> None:
        for k, mul in enumerate(NEUTRAL_SHADES):
            m = M_SOLID0 + 4 * b + k
            base_rgb[m] = c
            shade[m] = k
            sem[m] = s

    for i, c in enumerate(_VEHICLE_PAINTS):
        put(B_VEHICLE0 + i, c, SEM_VEHICLE)
    for i, c in enumerate(_FACADES):
        put(B_FACADE0 + i, c, SEM_BUILDING)
    for i, c in enumerate(_CLOTHES):
        put(B_CLOTHES0 + i, c, SEM_PEDESTRIAN)
    for i, c in enumerate(_PANTS):
        put(B_PANTS0 + i, c, SEM_PEDESTRIAN)
    put(B_SKIN, (200, 160, 130), SEM_PEDESTRIAN)
    put(B_POLE, (125, 125, 122), SEM_POLE)
    put(B_TL_POLE, (72, 76, 72), SEM_TRAFFIC_LIGHT)
    for k, s in enumerate((SEM_TRAFFIC_LIGHT_GREEN, SEM_TRAFFIC_LIGHT_YELLOW, SEM_TRAFFIC_LIGHT_RED, SEM_TRAFFIC_LIGHT)):
        put(B_TL_FACE0 + k, (34, 36, 34), s)
    put(B_SIGN_POST, (140, 140, 140), SEM_TRAFFIC_SIGN)
    put(B_STOP_RED, (190, 22, 28), SEM_TRAFFIC_SIGN)
    put(B_SIGN_BACK, (150, 150, 150), SEM_TRAFFIC_SIGN)
    put(B_GLASS, (44, 54, 64), SEM_VEHICLE)
    put(B_WINDOW, (72, 88, 104), SEM_BUILDING)
    put(B_LAMP_HOUSING, (150, 150, 145), SEM_POLE)
    put(B_EGO, (40, 42, 48), SEM_VEHICLE)
    em = {
        M_TL_LIT_RED: ((255, 45, 35), (255, 60, 40), SEM_TRAFFIC_LIGHT_RED),
        M_TL_LIT_YELLOW: ((255, 195, 40), (255, 200, 60), SEM_TRAFFIC_LIGHT_YELLOW),
        M_TL_LIT_GREEN: ((40, 240, 120), (70, 255, 140), SEM_TRAFFIC_LIGHT_GREEN),
        M_HEADLIGHT: ((205, 205, 195), (255, 250, 225), SEM_VEHICLE),
        M_TAILLIGHT: ((125, 22, 22), (255, 40, 35), SEM_VEHICLE),
        M_LAMP: ((185, 185, 175), (255, 238, 200), SEM_POLE),
    }
    for m, (day, night, s) in em.items():
        base_rgb[m] = day
        glow[m] = night
        sem[m] = s
        emissive[m] = True
    rgb = base_rgb.copy()
    for k, mul in enumerate(NEUTRAL_SHADES):
        rgb[shade == k] *= mul
    u8 = lambda a: np.clip(np.rint(a), 0, 255).astype(np.uint8)  # noqa: E731
    return Palette(u8(rgb), u8(base_rgb), shade, u8(glow), sem, emissive, road_like, lit_pool, sky)


PALETTE = _build_palette()

#: Default ground raster resolution (px/m): 0.125 m texels, ~34 MB for town05.
GROUND_PIXELS_PER_METER = 8.0

# prism styles (what subdivides a front face into bands)
STYLE_PLAIN, STYLE_BUILDING, STYLE_CAR, STYLE_VAN, STYLE_TRUCK, STYLE_BIKE, STYLE_PED = range(7)
# elevated-prism kinds
ELEV_TL_HEAD, ELEV_STOP_PLATE, ELEV_LAMP = range(3)

#: Geometry of the signal furniture (m).
TL_POLE_HEIGHT_M = 4.4
TL_HEAD_SIZE_M = (0.4, 0.5, 1.2)  # depth along the traffic, width, height
TL_KERB_OFFSET_M = 0.8
TL_PAST_STOP_LINE_M = 1.0
STOP_POST_HEIGHT_M = 2.3
STOP_PLATE_M = (0.06, 0.75, 0.75)
STOP_BEFORE_LINE_M = 0.5
LAMP_HEAD_M = (0.6, 0.6, 0.35)
LAMP_POOL_RADIUS_M = 7.0


def hash_u32(x: ArrayLike, salt: int = 0) -> np.ndarray:
    """lowbias32 integer hash (the one of :func:`~tt_envs.sensors.lidar.building_heights`)."""
    m32 = np.uint64(0xFFFFFFFF)
    v = (np.asarray(x, dtype=np.int64).astype(np.uint64) + np.uint64(salt * 0x9E3779B9)) & m32
    v ^= v >> np.uint64(16)
    v = (v * np.uint64(0x7FEB352D)) & m32
    v ^= v >> np.uint64(15)
    v = (v * np.uint64(0x846CA68B)) & m32
    v ^= v >> np.uint64(16)
    return v


# --------------------------------------------------------------------------------------------------
# Prisms
# --------------------------------------------------------------------------------------------------
@dataclass
class Prisms:
    """A batch of vertical prisms in the world frame (all arrays of length N).

    ``box``: (N, 5) ``[x, y, yaw, length, width]``; ``z0`` / ``z1``: bottom and top (m); ``base``: palette
    base (see ``solid_material``); ``style``: ``STYLE_*`` (ground prisms) or ``ELEV_*`` (elevated);
    ``aux``: per-prism integer (elevated traffic-light heads: the approach index).
    """

    box: np.ndarray
    z0: np.ndarray
    z1: np.ndarray
    base: np.ndarray
    style: np.ndarray
    aux: np.ndarray

    @classmethod
    def empty(cls) -> "Prisms":
        return cls(np.zeros((0, 5)), np.zeros(0), np.zeros(0), np.zeros(0, np.int64), np.zeros(0, np.int64),
                   np.zeros(0, np.int64))

    @classmethod
    def make(cls, box, z0, z1, base, style, aux=-1) -> "Prisms":
        b = np.asarray(box, np.float64).reshape(-1, 5)
        n = len(b)
        f = lambda v, dt: np.broadcast_to(np.asarray(v, dt), (n,)).copy()  # noqa: E731
        return cls(b.copy(), f(z0, np.float64), f(z1, np.float64), f(base, np.int64), f(style, np.int64),
                   f(aux, np.int64))

    def __len__(self) -> int:
        return len(self.box)

    @staticmethod
    def concat(parts: list["Prisms"]) -> "Prisms":
        parts = [p for p in parts if len(p)]
        if not parts:
            return Prisms.empty()
        if len(parts) == 1:
            return parts[0]
        return Prisms(*(np.concatenate([getattr(p, k) for p in parts]) for k in ("box", "z0", "z1", "base", "style", "aux")))

    def take(self, idx: np.ndarray) -> "Prisms":
        return Prisms(self.box[idx], self.z0[idx], self.z1[idx], self.base[idx], self.style[idx], self.aux[idx])

    @property
    def reach(self) -> np.ndarray:
        """Half diagonal of each footprint (m)."""
        return 0.5 * np.hypot(self.box[:, 3], self.box[:, 4])


# --------------------------------------------------------------------------------------------------
# Static scene
# --------------------------------------------------------------------------------------------------
_SHIFT = 4
_SCALE = float(1 << _SHIFT)


def _dashes(line: np.ndarray, on_m: float, off_m: float) -> list[np.ndarray]:
    seg = np.diff(line, axis=0)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(seg[:, 0], seg[:, 1]))])
    total = float(s[-1])
    out = []
    a = 0.0
    while a < total:
        b = min(a + on_m, total)
        ss = np.concatenate([[a], s[(s > a) & (s < b)], [b]])
        out.append(np.stack([np.interp(ss, s, line[:, 0]), np.interp(ss, s, line[:, 1])], axis=1))
        a += on_m + off_m
    return out


@dataclass
class StaticScene:
    """Everything of a town that never moves, ready for the renderer (see the module docstring).

    ``ground``: (H, W) uint8 material raster with ``origin_xy`` / ``pixels_per_meter`` (the convention of
    :class:`tt_envs.sensors.bev.StaticLayers`); ``solids``: ground prisms; ``elevated``: elevated prisms;
    ``num_approaches``: length of the approach-state arrays (``DynamicScene.approach_states``) of the
    town; traffic-light heads and sign plates carry their approach index in ``elevated.aux``.
    """

    name: str
    ground: np.ndarray
    origin_xy: tuple[float, float]
    pixels_per_meter: float
    solids: Prisms
    elevated: Prisms
    num_approaches: int = 0

    @classmethod
    def from_map(cls, cmap, pixels_per_meter: float = GROUND_PIXELS_PER_METER) -> "StaticScene":
        """Build the static scene of a :class:`~tt_envs.towns.CompiledMap` (use :func:`static_scene` to cache)."""
        ppm = float(pixels_per_meter)
        if not (math.isfinite(ppm) and 0.5 <= ppm <= 40.0):
            raise ValueError(f"pixels_per_meter: expected a number in [0.5, 40], got {pixels_per_meter!r}")
        ground, origin = _rasterize_ground(cmap, ppm)
        solids, elevated = _static_prisms(cmap)
        return cls(cmap.name, ground, origin, ppm, solids, elevated, int(len(cmap.approach_control)))



def _rasterize_ground(cmap, ppm: float) -> tuple[np.ndarray, tuple[float, float]]:
    xmin, ymin, xmax, ymax = (float(b) for b in cmap.bounds)
    width = int(math.ceil((xmax - xmin) * ppm))
    height = int(math.ceil((ymax - ymin) * ppm))
    if max(width, height) >= 32767:
        raise ValueError(f"ground raster {width}x{height} too large for OpenCV; lower pixels_per_meter")
    origin = np.array([xmin, ymin])

    def cv(poly) -> np.ndarray:
        p = np.asarray(poly, np.float64).reshape(-1, 2)
        return np.rint(((p - origin) * ppm - 0.5) * _SCALE).astype(np.int32)

    def fill(img, polys, value) -> None:
        polys = [cv(p) for p in polys if len(p) >= 3]
        if polys:
            cv2.fillPoly(img, polys, int(value), lineType=cv2.LINE_8, shift=_SHIFT)

    def lines(img, polys, value, thick_m) -> None:
        polys = [cv(p) for p in polys if len(p) >= 2]
        if polys:
            cv2.polylines(img, polys, False, int(value), max(1, int(round(thick_m * ppm))), cv2.LINE_8, _SHIFT)

    g = np.full((height, width), M_GRASS, np.uint8)
    lay = cmap.layout
    fill(g, [j.polygon for j in getattr(lay, "junctions", [])], M_SIDEWALK)
    fill(g, list(getattr(lay, "sidewalk_polygons", [])), M_SIDEWALK)
    fill(g, cmap.lane_polygons(), M_ROAD)
    # the junction box between the arms: from each crosswalk's outer edge to the junction centre
    crosswalks = list(getattr(lay, "crosswalks", []))
    arms, stripes = [], []
    for cw in crosswalks:
        poly = np.asarray(cw.polygon, np.float64)
        jc = np.asarray(lay.junctions[cw.junction].center, np.float64) if 0 <= cw.junction < len(lay.junctions) else None
        if jc is not None:
            off = jc - 0.5 * (poly[1] + poly[2])
            arms.append(np.stack([poly[1], poly[2], poly[2] + off, poly[1] + off]))
        along = poly[1] - poly[0]  # along the road (crosswalk depth)
        across = poly[3] - poly[0]
        w = float(np.linalg.norm(across))
        if w < 1.0:
            continue
        u = across / w
        inset = along * 0.08
        for a in np.arange(0.3, w - 0.3, 1.0):
            p0 = poly[0] + u * a + inset
            stripes.append(np.stack([p0, p0 + along - 2 * inset, p0 + along - 2 * inset + u * 0.5, p0 + u * 0.5]))
    fill(g, arms, M_ROAD)
    fill(g, stripes, M_CROSSWALK)
    # stop lines of controlled approaches
    ctrl = np.asarray(cmap.approach_control)
    lines(g, [cmap.approach_stop_line[a] - 0.2 * cmap.approach_direction[a] for a in np.nonzero(ctrl > 0)[0]], M_LINE_WHITE, 0.4)
    # lane markings: centre lines of two-way roads yellow, edges white, lane separators dashed white
    white, yellow, broken = [], [], []
    for k, idx in enumerate(cmap.lanes):
        lane = cmap.network.get_lane(idx)
        types = getattr(lane, "line_types", None) or (LineType.NONE, LineType.NONE)
        left, right = cmap.lane_boundaries(k)
        for t, line in zip(types, (left, right)):
            if t == LineType.CONTINUOUS:
                yellow.append(line)
            elif t == LineType.CONTINUOUS_LINE:
                white.append(line)
            elif t == LineType.STRIPED:
                broken.extend(_dashes(line, 3.0, 5.0))
    lines(g, broken, M_LINE_WHITE, 0.15)
    lines(g, white, M_LINE_WHITE, 0.15)
    lines(g, yellow, M_LINE_YELLOW, 0.15)
    # light pools of the street lamps
    poles = np.asarray(cmap.poles, np.float64).reshape(-1, 5)
    if len(poles):
        pool = np.zeros_like(g)
        r = int(round(LAMP_POOL_RADIUS_M * ppm * _SCALE))
        for c in cv(poles[:, :2]):
            cv2.circle(pool, (int(c[0]), int(c[1])), r, 1, -1, cv2.LINE_8, _SHIFT)
        g += pool  # plain (even) materials become their lit (odd) twins
    return g, (xmin, ymin)


def _static_prisms(cmap) -> tuple[Prisms, Prisms]:
    lay = cmap.layout
    solids: list[Prisms] = []
    elevated: list[Prisms] = []
    b = np.asarray(cmap.buildings, np.float64).reshape(-1, 5)
    if len(b):
        idx = np.arange(len(b))
        facade = B_FACADE0 + (hash_u32(idx, 7) % len(_FACADES)).astype(np.int64)
        solids.append(Prisms.make(b, 0.0, building_heights(idx), facade, STYLE_BUILDING))
    p = np.asarray(cmap.poles, np.float64).reshape(-1, 5)
    if len(p):
        solids.append(Prisms.make(p, 0.0, POLE_HEIGHT_M - LAMP_HEAD_M[2], B_POLE, STYLE_PLAIN))
        heads = p.copy()
        heads[:, 3], heads[:, 4] = LAMP_HEAD_M[0], LAMP_HEAD_M[1]
        elevated.append(Prisms.make(heads, POLE_HEIGHT_M - LAMP_HEAD_M[2], POLE_HEIGHT_M, B_LAMP_HOUSING, ELEV_LAMP))
    ctrl = np.asarray(cmap.approach_control)
    stop_line = np.asarray(cmap.approach_stop_line, np.float64).reshape(-1, 2, 2)
    direction = np.asarray(cmap.approach_direction, np.float64).reshape(-1, 2)
    right = np.stack([-direction[:, 1], direction[:, 0]], axis=1) if len(direction) else np.zeros((0, 2))
    yaw = np.arctan2(direction[:, 1], direction[:, 0]) if len(direction) else np.zeros(0)
    sig = np.nonzero(ctrl == 1)[0]
    if len(sig):
        c = stop_line[sig, 1] + right[sig] * TL_KERB_OFFSET_M + direction[sig] * TL_PAST_STOP_LINE_M
        pole = np.column_stack([c, yaw[sig], np.full(len(sig), 0.25), np.full(len(sig), 0.25)])
        solids.append(Prisms.make(pole, 0.0, TL_POLE_HEIGHT_M, B_TL_POLE, STYLE_PLAIN))
        d, w, h = TL_HEAD_SIZE_M
        head = np.column_stack([c, yaw[sig], np.full(len(sig), d), np.full(len(sig), w)])
        elevated.append(Prisms.make(head, TL_POLE_HEIGHT_M, TL_POLE_HEIGHT_M + h, B_TL_POLE, ELEV_TL_HEAD, sig))
    stop = np.nonzero(ctrl == 2)[0]
    if len(stop):
        c = stop_line[stop, 1] + right[stop] * TL_KERB_OFFSET_M - direction[stop] * STOP_BEFORE_LINE_M
        post = np.column_stack([c, yaw[stop], np.full(len(stop), 0.1), np.full(len(stop), 0.1)])
        solids.append(Prisms.make(post, 0.0, STOP_POST_HEIGHT_M, B_SIGN_POST, STYLE_PLAIN))
        d, w, h = STOP_PLATE_M
        plate = np.column_stack([c - direction[stop] * 0.06, yaw[stop], np.full(len(stop), d), np.full(len(stop), w)])
        elevated.append(Prisms.make(plate, STOP_POST_HEIGHT_M - h, STOP_POST_HEIGHT_M, B_SIGN_BACK, ELEV_STOP_PLATE, stop))
    del lay
    return Prisms.concat(solids), Prisms.concat(elevated)


_SCENE_CACHE: "weakref.WeakKeyDictionary[Any, dict[float, StaticScene]]" = weakref.WeakKeyDictionary()


def static_scene(cmap, pixels_per_meter: float = GROUND_PIXELS_PER_METER) -> StaticScene:
    """The :class:`StaticScene` of a town, built once per map and resolution (weakly cached per map)."""
    per_map = _SCENE_CACHE.setdefault(cmap, {})
    key = float(pixels_per_meter)
    if key not in per_map:
        per_map[key] = StaticScene.from_map(cmap, key)
    return per_map[key]


# --------------------------------------------------------------------------------------------------
# Dynamic scene
# --------------------------------------------------------------------------------------------------
_KIND_STYLE = np.array([STYLE_CAR, STYLE_VAN, STYLE_TRUCK, STYLE_BIKE])


@dataclass
class DynamicScene:
    """What moves, at one tick, in world coordinates.

    ``vehicles``: (N, 5) boxes; ``vehicle_kind``: (N,) index into ``VEHICLE_TYPES`` (car, van, truck,
    bicycle; default cars); ``vehicle_ids``: (N,) colour seeds (default ``arange(N)``: pass stable
    actor ids so a vehicle keeps its paint when others spawn). ``pedestrians``: (M, 5) boxes (height
    1.8 m), ``pedestrian_ids`` likewise. ``approach_states``: (A,) light code per approach (0 green,
    1 yellow, 2 red, 3 uncontrolled; ``None`` = all heads dark). ``ego``: the ego's (5,) box, drawn
    ``ego_height`` tall when given (a roof camera sees the roof, as in CARLA).
    """

    vehicles: np.ndarray = field(default_factory=lambda: np.zeros((0, 5)))
    vehicle_kind: np.ndarray | None = None
    vehicle_ids: np.ndarray | None = None
    pedestrians: np.ndarray = field(default_factory=lambda: np.zeros((0, 5)))
    pedestrian_ids: np.ndarray | None = None
    approach_states: np.ndarray | None = None
    ego: np.ndarray | None = None
    ego_height: float = EGO_HEIGHT_M

    @classmethod
    def from_world(cls, world, include_ego: bool = True) -> "DynamicScene":
        """The dynamic scene of a :class:`~tt_envs.world.World` at its current tick."""
        fleet, crowd = world.fleet, world.crowd
        states = getattr(world, "_approach_state", None)
        if states is None:
            states = world.signals.approach_states(world.time)
        vehicles, kinds = fleet.boxes(), getattr(fleet, "kind", None)
        props = world.scenario_props() if hasattr(world, "scenario_props") else np.zeros((0, 5))
        if len(props):  # scenario props (e.g. scenario 3's occluder) render as parked vans
            vehicles = np.concatenate([vehicles, props])
            kinds = np.concatenate([np.zeros(fleet.n, np.int64) if kinds is None else kinds, np.full(len(props), PROP_KIND)])
        return cls(
            vehicles=vehicles,
            vehicle_kind=kinds,
            pedestrians=crowd.boxes() if crowd is not None else np.zeros((0, 5)),
            approach_states=np.asarray(states),
            ego=world.ego.box() if include_ego else None,
        )

    def prisms(self, include_ego: bool = True) -> Prisms:
        parts = []
        v = np.asarray(self.vehicles, np.float64).reshape(-1, 5)
        if len(v):
            kind = np.zeros(len(v), np.int64) if self.vehicle_kind is None else np.asarray(self.vehicle_kind, np.int64)
            ids = np.arange(len(v)) if self.vehicle_ids is None else np.asarray(self.vehicle_ids, np.int64)
            paint = B_VEHICLE0 + (hash_u32(ids, 11) % len(_VEHICLE_PAINTS)).astype(np.int64)
            parts.append(Prisms.make(v, 0.0, VEHICLE_HEIGHTS_M[kind], paint, _KIND_STYLE[kind], ids))
        p = np.asarray(self.pedestrians, np.float64).reshape(-1, 5)
        if len(p):
            ids = np.arange(len(p)) if self.pedestrian_ids is None else np.asarray(self.pedestrian_ids, np.int64)
            h = hash_u32(ids, 13)
            clothes = B_CLOTHES0 + (h % len(_CLOTHES)).astype(np.int64)
            pants = (h // 16 % len(_PANTS)).astype(np.int64)
            parts.append(Prisms.make(p, 0.0, PEDESTRIAN_HEIGHT_M, clothes, STYLE_PED, pants))
        if include_ego and self.ego is not None:
            parts.append(Prisms.make(np.asarray(self.ego, np.float64).reshape(1, 5), 0.0, float(self.ego_height), B_EGO,
                                     STYLE_CAR, -1))
        return Prisms.concat(parts)
