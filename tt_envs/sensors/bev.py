"""Roach's privileged bird's-eye view (SPEC §7), rendered with a handful of OpenCV calls.

Channels (``BevConfig.num_channels`` = 15 with the default 4 history slots)::

    0        road (drivable area, 255)
    1        route: the next ``route_points`` route points as a polyline, ``route_thickness_px`` thick, 255
    2        lane markings: solid 255, broken 120
    3..6     vehicles at the history slots (oldest first; slot 3 = "now"), boxes 255
    7..10    pedestrians at the same history, boxes scaled x2 with a minimum side of 0.8 m, 255
    11..14   traffic-light stop lines (green 80, yellow 170, red 255) and un-completed stop signs (255)

Pixel convention of the output (``cv2`` convention: integer coordinates are pixel *centres*; ``u`` is
the column, ``v`` the row)::

    u = W / 2                      + ppm * y_ego        (ego's right is image right)
    v = H - 1 - ego_from_bottom_px - ppm * x_ego        (forward is up)

so the ego reference point (``ego_xy``) is the centre of pixel ``(row, col) = (H-1-ego_from_bottom_px,
W//2)`` = (151, 96) at the default 192 px, and at 5 px/m a point 10 m ahead lies exactly 50 px above
that pixel and a point 2 m to the right exactly 10 px right of it. With the defaults the image covers
x_ego in [-8, 30.4] m and y_ego in [-19.2, 19.2] m.

Drawing follows Roach's cv2 calls: boxes are filled with the cv2 rule (every pixel the box overlaps,
sub-pixel vertices with 4 fractional bits), so a 2 m wide car spans 10-11 px; stop lines are
``light_thickness_px`` (6, as Roach's ``cv2.line(thickness=6)``) wide rectangles extended by half the
thickness past each end; the route is a ``cv2.polylines`` of thickness ``route_thickness_px``. Static
layers are sampled with one ``cv2.warpAffine`` (nearest by default; ``interpolation="linear"`` is
slower and blends values). Actors are culled with a vectorized distance test before drawing.

Pedestrians: SPEC §7 / the brief say "boxes x2, min 0.8 m", implemented as a minimum *side* of
``pedestrian_min_side_m`` = 0.8 m after scaling. (Roach's code clamps the CARLA half-extent to 0.8 m,
i.e. a 1.6 m minimum side; set ``pedestrian_min_side_m=1.6`` for that.)

The world frame is CARLA's (see ``tt_envs.constants``): x east, y south, ``yaw = atan2(dy, dx)``
positive clockwise seen from above. The ego frame is x forward, y right.

Global static rasters (:class:`StaticLayers`) are world-aligned: pixel ``(row, col)`` covers world
``x in [origin_x + col/ppm, origin_x + (col+1)/ppm)`` and ``y in [origin_y + row/ppm, origin_y +
(row+1)/ppm)``; world y grows downward in the raster, matching the y-south world frame.
:func:`world_to_pixel` maps world points to continuous ``(col, row)`` in that raster (``floor`` gives
the pixel index; subtract 0.5 to get cv2 centre coordinates).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from typing import Sequence

import cv2
import numpy as np

from tt_envs.constants import (
    BEV_EGO_FROM_BOTTOM_PX,
    BEV_HISTORY_TICKS,
    BEV_MARKING_BROKEN,
    BEV_MARKING_SOLID,
    BEV_PEDESTRIAN_MIN_SIZE_M,
    BEV_PEDESTRIAN_SCALE,
    BEV_PIXELS_PER_METER,
    BEV_ROUTE_POINTS,
    BEV_ROUTE_THICKNESS_PX,
    BEV_SIZE_PX,
    BEV_STOP_SIGN,
)

__all__ = [
    "BevConfig",
    "StaticLayers",
    "BevRenderer",
    "colorize",
    "rasterize_static_layers",
    "world_to_pixel",
    "CH_ROAD",
    "CH_ROUTE",
    "CH_MARKINGS",
    "CH_VEHICLES",
    "CH_PEDESTRIANS",
    "CH_LIGHTS",
]

CH_ROAD = 0
CH_ROUTE = 1
CH_MARKINGS = 2
#: First channel of each history group (default layout; see ``BevConfig.channel_*`` for others).
CH_VEHICLES = 3
CH_PEDESTRIANS = 7
CH_LIGHTS = 11

#: Fractional bits used for sub-pixel cv2 drawing (coordinates are multiplied by 2**_SHIFT).
_SHIFT = 4
_SCALE = float(1 << _SHIFT)
_INTERP = {"nearest": cv2.INTER_NEAREST, "linear": cv2.INTER_LINEAR}
# Box corner signs along (forward, right) half-extents: a closed convex quad.
_SF = np.array([1.0, 1.0, -1.0, -1.0])
_SR = np.array([1.0, -1.0, -1.0, 1.0])
#: corners = _CORNER_COEF @ [forward_half; right_half] (a closed convex quad)
_CORNER_COEF = np.stack([_SF, _SR], axis=1)


# --------------------------------------------------------------------------------------------------
# Configuration
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BevConfig:
    """Geometry and drawing parameters of the BEV (defaults = Roach, SPEC §7).

    ``width_px`` / ``height_px`` default to ``size_px`` (square). ``history_ticks`` are the (negative,
    increasing) tick offsets of the history slots, oldest first; the last slot is "now" (-1 = the most
    recent recorded tick). Actor boxes are given as full ``length``/``width`` in metres.
    """

    size_px: int = BEV_SIZE_PX
    pixels_per_meter: float = BEV_PIXELS_PER_METER
    ego_from_bottom_px: int = BEV_EGO_FROM_BOTTOM_PX
    history_ticks: tuple[int, ...] = BEV_HISTORY_TICKS
    route_points: int = BEV_ROUTE_POINTS
    route_thickness_px: int = BEV_ROUTE_THICKNESS_PX
    width_px: int | None = None
    height_px: int | None = None
    light_thickness_px: int = 6
    pedestrian_scale: float = BEV_PEDESTRIAN_SCALE
    pedestrian_min_side_m: float = BEV_PEDESTRIAN_MIN_SIZE_M
    interpolation: str = "nearest"

    def __post_init__(self) -> None:
        def _int(name: str, lo: int) -> None:
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < lo:
                raise ValueError(f"BevConfig.{name}: expected an integer >= {lo}, got {v!r}")

        _int("size_px", 8)
        for name in ("width_px", "height_px"):
            if getattr(self, name) is not None:
                _int(name, 8)
        _int("route_points", 0)
        _int("route_thickness_px", 1)
        _int("light_thickness_px", 1)
        _int("ego_from_bottom_px", 0)
        if self.ego_from_bottom_px > self.height - 1:
            raise ValueError(
                f"BevConfig.ego_from_bottom_px: {self.ego_from_bottom_px} puts the ego outside an image "
                f"of height {self.height}"
            )
        for name in ("pixels_per_meter", "pedestrian_scale"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or v <= 0:
                raise ValueError(f"BevConfig.{name}: expected a finite number > 0, got {v!r}")
        v = self.pedestrian_min_side_m
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or v < 0:
            raise ValueError(f"BevConfig.pedestrian_min_side_m: expected a finite number >= 0, got {v!r}")
        ticks = self.history_ticks
        if (
            not isinstance(ticks, tuple)
            or len(ticks) == 0
            or not all(isinstance(t, (int, np.integer)) and not isinstance(t, bool) for t in ticks)
        ):
            raise ValueError(f"BevConfig.history_ticks: expected a non-empty tuple of ints, got {ticks!r}")
        if any(t >= 0 for t in ticks) or any(b <= a for a, b in zip(ticks, ticks[1:])):
            raise ValueError(
                f"BevConfig.history_ticks: expected strictly increasing negative ticks, got {ticks!r}"
            )
        if self.interpolation not in _INTERP:
            raise ValueError(
                f"BevConfig.interpolation: expected one of {sorted(_INTERP)}, got {self.interpolation!r}"
            )

    # -- derived geometry ------------------------------------------------------------------------
    @property
    def width(self) -> int:
        return int(self.width_px if self.width_px is not None else self.size_px)

    @property
    def height(self) -> int:
        return int(self.height_px if self.height_px is not None else self.size_px)

    @property
    def num_slots(self) -> int:
        return len(self.history_ticks)

    @property
    def num_channels(self) -> int:
        return 3 + 3 * self.num_slots

    @property
    def channel_vehicles(self) -> int:
        return 3

    @property
    def channel_pedestrians(self) -> int:
        return 3 + self.num_slots

    @property
    def channel_lights(self) -> int:
        return 3 + 2 * self.num_slots

    @property
    def ego_pixel(self) -> tuple[int, int]:
        """``(row, col)`` of the ego reference point: ``(H - 1 - ego_from_bottom_px, W // 2)``."""
        return self.height - 1 - self.ego_from_bottom_px, self.width // 2

    @property
    def ego_uv(self) -> tuple[float, float]:
        """Continuous cv2 ``(u, v)`` = ``(W / 2, H - 1 - ego_from_bottom_px)`` of the ego point."""
        return self.width / 2.0, float(self.height - 1 - self.ego_from_bottom_px)


# --------------------------------------------------------------------------------------------------
# Static layers
# --------------------------------------------------------------------------------------------------
def world_to_pixel(xy: np.ndarray, origin_xy: Sequence[float], pixels_per_meter: float) -> np.ndarray:
    """World ``(..., 2)`` points -> continuous raster ``(..., 2)`` ``(col, row)``.

    Pixel ``(row, col)`` covers ``[col, col+1) x [row, row+1)`` in the returned coordinates, so
    ``np.floor`` gives the index of the pixel containing the point; cv2 drawing (pixel centres at
    integers) uses ``world_to_pixel(...) - 0.5``.
    """
    xy = np.asarray(xy, dtype=np.float64)
    return (xy - np.asarray(origin_xy, dtype=np.float64)) * float(pixels_per_meter)


@dataclass(eq=False)
class StaticLayers:
    """World-aligned global rasters of one town, built once and cached by the caller.

    ``road``: (H, W) uint8, 255 on drivable area. ``markings``: (H, W) uint8, solid lines 255, broken
    120. ``origin_xy``: world coordinate of the top-left *corner* of pixel (0, 0); pixel (row, col)
    covers world ``x in origin_x + [col, col+1)/ppm``, ``y in origin_y + [row, row+1)/ppm``.

    For speed both layers are interleaved into one (H, W) uint16 raster ``packed`` (road in the high
    byte, markings in the low byte) that the renderer warps with a single cv2 call; after construction
    ``road`` and ``markings`` are *views* into ``packed`` (2 bytes per pixel in all, no extra copy
    kept). Those views are not C-contiguous: pass ``np.ascontiguousarray(layers.road)`` to cv2.
    """

    road: np.ndarray
    markings: np.ndarray
    pixels_per_meter: float
    origin_xy: tuple[float, float]
    packed: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("road", "markings"):
            a = getattr(self, name)
            if not isinstance(a, np.ndarray) or a.dtype != np.uint8 or a.ndim != 2:
                raise ValueError(f"StaticLayers.{name}: expected a 2-D uint8 array")
        if self.road.shape != self.markings.shape:
            raise ValueError(
                f"StaticLayers.markings: shape {self.markings.shape} differs from road {self.road.shape}"
            )
        if min(self.road.shape) < 1 or max(self.road.shape) >= 32767:
            raise ValueError(f"StaticLayers.road: raster shape {self.road.shape} unsupported by cv2 "
                             "(each side must be 1..32766 px)")
        ppm = self.pixels_per_meter
        if (not isinstance(ppm, (int, float, np.floating)) or isinstance(ppm, bool)
                or not math.isfinite(ppm) or ppm <= 0):
            raise ValueError(f"StaticLayers.pixels_per_meter: expected a finite number > 0, got {ppm!r}")
        self.pixels_per_meter = float(ppm)
        if len(self.origin_xy) != 2 or not all(math.isfinite(float(v)) for v in self.origin_xy):
            raise ValueError(f"StaticLayers.origin_xy: expected finite (x, y), got {self.origin_xy!r}")
        self.origin_xy = (float(self.origin_xy[0]), float(self.origin_xy[1]))
        h, w = self.road.shape
        packed = np.empty((h, w), np.uint16)
        pv = packed.view(np.uint8).reshape(h, w, 2)
        hi, lo = (1, 0) if sys.byteorder == "little" else (0, 1)
        pv[:, :, hi] = self.road
        pv[:, :, lo] = self.markings
        self.packed = packed
        self.road = pv[:, :, hi]
        self.markings = pv[:, :, lo]

    @property
    def packed_u8(self) -> np.ndarray:
        """``packed`` as a contiguous (H, W, 2) uint8 image (byte order of the machine)."""
        h, w = self.packed.shape
        return self.packed.view(np.uint8).reshape(h, w, 2)

    @property
    def shape(self) -> tuple[int, int]:
        return self.road.shape  # type: ignore[return-value]

    def world_to_pixel(self, xy: np.ndarray) -> np.ndarray:
        """See :func:`world_to_pixel` (continuous ``(col, row)``, ``floor`` = pixel index)."""
        return world_to_pixel(xy, self.origin_xy, self.pixels_per_meter)


def _dash_pieces(line: np.ndarray, on_m: float, off_m: float) -> list[np.ndarray]:
    """Split a polyline into its dashes (``on_m`` drawn, ``off_m`` gap, starting with a dash)."""
    seg = np.diff(line, axis=0)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(seg[:, 0], seg[:, 1]))])
    total = s[-1]
    if total <= 0:
        return []
    period = on_m + off_m
    k = np.arange(int(total // period) + 1)
    bounds = np.concatenate([k * period, k * period + on_m])
    samples = np.unique(np.concatenate([s, bounds[bounds <= total], [total]]))
    phase = samples - np.floor(samples / period) * period
    dash_id = np.floor(samples / period).astype(np.int64)
    # a sample exactly at the end of a dash belongs to it (phase == on_m), gaps are dropped.
    on = phase <= on_m + 1e-9
    pts = np.stack([np.interp(samples, s, line[:, 0]), np.interp(samples, s, line[:, 1])], axis=1)
    pts, dash_id = pts[on], dash_id[on]
    if len(pts) == 0:
        return []
    cuts = np.flatnonzero(np.diff(dash_id)) + 1
    return [p for p in np.split(pts, cuts) if len(p) >= 2]


def rasterize_static_layers(
    road_polygons: Sequence[np.ndarray],
    solid_lines: Sequence[np.ndarray],
    broken_lines: Sequence[np.ndarray],
    bounds: tuple[float, float, float, float],
    pixels_per_meter: float = BEV_PIXELS_PER_METER,
    *,
    line_thickness_m: float = 0.3,
    dash_on_m: float = 3.0,
    dash_off_m: float = 3.0,
) -> StaticLayers:
    """Draw a town's road polygons and lane markings into world-aligned rasters (no anti-aliasing).

    ``road_polygons``: list of (P, 2) world polygons filled with 255. ``solid_lines`` / ``broken_lines``:
    lists of (P, 2) world polylines drawn ``max(1, round(line_thickness_m * ppm))`` px thick, solid
    with 255 and broken ones as dashes (``dash_on_m`` on / ``dash_off_m`` off along the polyline) with
    120. ``bounds``: world ``(xmin, ymin, xmax, ymax)``; the raster has ``ceil((xmax-xmin)*ppm)``
    columns and ``ceil((ymax-ymin)*ppm)`` rows, origin ``(xmin, ymin)``.
    """
    xmin, ymin, xmax, ymax = (float(b) for b in bounds)
    if not (xmax > xmin and ymax > ymin):
        raise ValueError(f"bounds: expected xmin < xmax and ymin < ymax, got {bounds!r}")
    ppm = float(pixels_per_meter)
    if not math.isfinite(ppm) or ppm <= 0:
        raise ValueError(f"pixels_per_meter: expected a finite number > 0, got {pixels_per_meter!r}")
    if dash_on_m <= 0 or dash_off_m < 0:
        raise ValueError(f"dash_on_m/dash_off_m: expected on > 0 and off >= 0, got {dash_on_m}, {dash_off_m}")
    width = int(math.ceil((xmax - xmin) * ppm))
    height = int(math.ceil((ymax - ymin) * ppm))
    origin = np.array([xmin, ymin])
    thickness = max(1, int(round(line_thickness_m * ppm)))

    def to_cv(poly: np.ndarray) -> np.ndarray:
        p = np.asarray(poly, dtype=np.float64).reshape(-1, 2)
        return np.rint(((p - origin) * ppm - 0.5) * _SCALE).astype(np.int32)

    road = np.zeros((height, width), np.uint8)
    polys = [to_cv(p) for p in road_polygons if len(p) >= 3]
    if polys:
        cv2.fillPoly(road, polys, 255, lineType=cv2.LINE_8, shift=_SHIFT)

    markings = np.zeros((height, width), np.uint8)
    broken: list[np.ndarray] = []
    for line in broken_lines:
        line = np.asarray(line, dtype=np.float64).reshape(-1, 2)
        if len(line) >= 2:
            broken.extend(_dash_pieces(line, float(dash_on_m), float(dash_off_m)))
    if broken:
        cv2.polylines(markings, [to_cv(p) for p in broken], False, BEV_MARKING_BROKEN, thickness,
                      cv2.LINE_8, _SHIFT)
    solid = [to_cv(p) for p in solid_lines if len(p) >= 2]
    if solid:  # drawn last: solid wins where they overlap
        cv2.polylines(markings, solid, False, BEV_MARKING_SOLID, thickness, cv2.LINE_8, _SHIFT)
    return StaticLayers(road=road, markings=markings, pixels_per_meter=ppm, origin_xy=(xmin, ymin))


# --------------------------------------------------------------------------------------------------
# Renderer
# --------------------------------------------------------------------------------------------------
class BevRenderer:
    """Renders the (C, H, W) uint8 BEV for one town (see the module docstring for the convention).

    One renderer per environment: it owns a preallocated output buffer. :meth:`render` returns that
    buffer (overwritten by the next call) unless ``copy=True``.
    """

    def __init__(self, config: BevConfig | None = None, static: StaticLayers | None = None) -> None:
        self.config = config if config is not None else BevConfig()
        if static is None:
            raise ValueError("static: a StaticLayers instance is required")
        if not isinstance(static, StaticLayers):
            raise ValueError(f"static: expected StaticLayers, got {type(static).__name__}")
        self.static = static
        c = self.config
        self._w, self._h = c.width, c.height
        self._ppm = float(c.pixels_per_meter)
        self._u0, self._v0 = c.ego_uv
        self._n = c.num_slots
        self._buf = np.zeros((c.num_channels, self._h, self._w), np.uint8)
        self._dirty = np.zeros(c.num_channels, bool)
        self._nearest = c.interpolation == "nearest"
        self._tmp16 = np.zeros((self._h, self._w), np.uint16)
        self._tmp2 = np.zeros((self._h, self._w, 2), np.uint8)
        self._hi, self._lo = (1, 0) if sys.byteorder == "little" else (0, 1)
        self._ch_veh = c.channel_vehicles
        self._ch_ped = c.channel_pedestrians
        self._ch_tl = c.channel_lights
        # box channel of each batch index k (0..n-1 vehicles, n..2n-1 pedestrians)
        self._box_channels = [self._ch_veh + k for k in range(self._n)] + [
            self._ch_ped + k for k in range(self._n)]
        # view rectangle (cv2 pixel coordinates, centre and half-size, with half a pixel of slack)
        self._view_c = np.array([(self._w - 1) / 2.0, (self._h - 1) / 2.0])
        self._view_h = np.array([self._w / 2.0, self._h / 2.0])
        self._view_radius_m = math.hypot(self._w / 2.0 + 1.0, self._h / 2.0 + 1.0) / self._ppm

    # -- transforms -----------------------------------------------------------------------------
    def world_to_bev_matrix(self, ego_xy: Sequence[float], ego_yaw: float) -> np.ndarray:
        """(2, 3) affine matrix mapping world ``(x, y, 1)`` to BEV cv2 ``(u, v)`` (see module doc)."""
        c, s = math.cos(ego_yaw), math.sin(ego_yaw)
        p = self._ppm
        ex, ey = float(ego_xy[0]), float(ego_xy[1])
        # u = u0 + p * y_ego,  y_ego = -s*dx + c*dy ;  v = v0 - p * x_ego,  x_ego = c*dx + s*dy
        return np.array([
            [-s * p, c * p, self._u0 + p * (s * ex - c * ey)],
            [-c * p, -s * p, self._v0 + p * (c * ex + s * ey)],
        ])

    def world_to_bev(self, xy: np.ndarray, ego_xy: Sequence[float], ego_yaw: float) -> np.ndarray:
        """World ``(..., 2)`` points -> BEV cv2 ``(..., 2)`` ``(u, v)`` (column, row; centres at ints)."""
        m = self.world_to_bev_matrix(ego_xy, ego_yaw)
        return np.asarray(xy, dtype=np.float64) @ m[:, :2].T + m[:, 2]

    def _bev_to_static_matrix(self, ego_xy: Sequence[float], ego_yaw: float) -> np.ndarray:
        """(2, 3) matrix mapping BEV ``(u, v, 1)`` to global-raster cv2 (centre) coordinates."""
        c, s = math.cos(ego_yaw), math.sin(ego_yaw)
        k = self.static.pixels_per_meter / self._ppm
        ex, ey = float(ego_xy[0]), float(ego_xy[1])
        ox, oy = self.static.origin_xy
        ps = self.static.pixels_per_meter
        # world = ego + (c*xe - s*ye, s*xe + c*ye), xe = (v0 - v)/p, ye = (u - u0)/p
        return np.array([
            [-s * k, -c * k, (ex - ox) * ps - 0.5 + k * (c * self._v0 + s * self._u0)],
            [c * k, -s * k, (ey - oy) * ps - 0.5 + k * (s * self._v0 - c * self._u0)],
        ])

    # -- rendering ------------------------------------------------------------------------------
    def render(
        self,
        ego_xy: Sequence[float],
        ego_yaw: float,
        route_xy: np.ndarray | None,
        vehicles: Sequence[np.ndarray | None],
        pedestrians: Sequence[np.ndarray | None],
        lights: Sequence[tuple[np.ndarray, np.ndarray] | None],
        stop_signs: Sequence[Sequence[np.ndarray] | np.ndarray | None],
        *,
        copy: bool = False,
    ) -> np.ndarray:
        """Render the BEV around the ego at world pose ``(ego_xy, ego_yaw)``.

        ``route_xy``: (K, 2) world route points ahead of the ego; the first ``route_points`` are drawn.
        ``vehicles`` / ``pedestrians``: one (N, 5) ``[x, y, yaw, length, width]`` world array per
        history slot, oldest first (``None`` or empty = nothing); length/width are full sizes in
        metres; the ego must not be included. ``lights``: one ``(segments (K, 2, 2), values (K,))`` per
        slot (world stop-line segments, value 80 / 170 / 255; higher values are drawn on top) or
        ``None``. ``stop_signs``: one list of (P, 2) world polygons (or an (M, P, 2) array) per slot
        (un-completed stop signs), filled with 255 in the light channel of that slot.

        Returns the internal (C, H, W) uint8 buffer, overwritten by the next call, or a copy if ``copy``.
        """
        n = self._n
        if len(vehicles) != n or len(pedestrians) != n or len(lights) != n or len(stop_signs) != n:
            raise ValueError(
                f"render: vehicles/pedestrians/lights/stop_signs need {n} history slots each, got "
                f"{len(vehicles)}/{len(pedestrians)}/{len(lights)}/{len(stop_signs)}"
            )
        buf = self._buf
        dirty = self._dirty
        for ch in np.flatnonzero(dirty):
            buf[ch].fill(0)
        dirty[:] = False

        self._draw_static(ego_xy, ego_yaw)
        m = self.world_to_bev_matrix(ego_xy, ego_yaw)
        a = m[:, :2].T  # row-vector form: uv = xy @ a + b
        b = m[:, 2]

        if route_xy is not None and len(route_xy) > 0 and self.config.route_points > 0:
            r = np.asarray(route_xy, dtype=np.float64)[: self.config.route_points, :2]
            pts = ((r @ a + b) * _SCALE).round().astype(np.int32)
            cv2.polylines(buf[CH_ROUTE], [pts], False, 255, self.config.route_thickness_px,
                          cv2.LINE_8, _SHIFT)
            dirty[CH_ROUTE] = True

        self._draw_boxes(vehicles, pedestrians, ego_xy, ego_yaw, m)
        self._draw_lights(lights, m)

        stop_cache: dict[int, object] = {}  # the same polygon list is often shared by all slots
        for i in range(n):
            polys = stop_signs[i]
            if polys is None or len(polys) == 0:
                continue
            pp = stop_cache.get(id(polys))
            if pp is None:
                if isinstance(polys, np.ndarray) and polys.ndim == 3:
                    pp = ((polys.astype(np.float64) @ a + b) * _SCALE).round().astype(np.int32)
                else:
                    pp = [((np.asarray(p, np.float64).reshape(-1, 2) @ a + b) * _SCALE).round()
                          .astype(np.int32) for p in polys]
                stop_cache[id(polys)] = pp
            ch = self._ch_tl + i
            cv2.fillPoly(buf[ch], pp, BEV_STOP_SIGN, cv2.LINE_8, _SHIFT)
            dirty[ch] = True

        return buf.copy() if copy else buf

    def _draw_static(self, ego_xy, ego_yaw) -> None:
        buf = self._buf
        m = self._bev_to_static_matrix(ego_xy, ego_yaw)
        size = (self._w, self._h)
        if self._nearest:
            # one warp of the interleaved uint16 raster, then split the bytes (exact with nearest)
            t = self._tmp16
            cv2.warpAffine(self.static.packed, m, size, dst=t,
                           flags=cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP,
                           borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            np.right_shift(t, 8, out=buf[CH_ROAD], casting="unsafe")
            np.copyto(buf[CH_MARKINGS], t, casting="unsafe")  # low byte
        else:
            t2 = self._tmp2
            cv2.warpAffine(self.static.packed_u8, m, size, dst=t2,
                           flags=cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP,
                           borderMode=cv2.BORDER_CONSTANT, borderValue=0)
            np.copyto(buf[CH_ROAD], t2[:, :, self._hi])
            np.copyto(buf[CH_MARKINGS], t2[:, :, self._lo])

    def _draw_boxes(self, vehicles, pedestrians, ego_xy, ego_yaw: float, m: np.ndarray) -> None:
        n = self._n
        cols = []  # (5, N_i) column blocks, so that every per-field array below is contiguous
        counts = [0] * (2 * n)
        n_veh = 0
        for j, src in enumerate((vehicles, pedestrians)):
            for i in range(n):
                arr = src[i]
                if arr is None or len(arr) == 0:
                    continue
                if not (isinstance(arr, np.ndarray) and arr.ndim == 2 and arr.shape[1] == 5):
                    arr = np.asarray(arr, dtype=np.float64)
                    if arr.ndim != 2 or arr.shape[1] != 5:
                        kind = "vehicles" if j == 0 else "pedestrians"
                        raise ValueError(f"render: {kind}[{i}] must be (N, 5) [x, y, yaw, length, width]")
                cols.append(arr.T)
                counts[j * n + i] = len(arr)
                if j == 0:
                    n_veh += len(arr)
        if not cols:
            return
        n_total = sum(counts)
        bt = np.empty((5, n_total), np.float64)  # fresh C-order (5, N): contiguous field rows
        np.concatenate(cols, axis=1, out=bt)
        if n_veh < bt.shape[1]:  # pedestrians: scale x2, then clamp each side to the minimum
            ped = bt[3:5, n_veh:]
            np.maximum(ped * self.config.pedestrian_scale, self.config.pedestrian_min_side_m, out=ped)
        # stage 1: circle around the view centre (world frame, no rotation), radius grown by the
        # largest box half-extents; stage 2 (on the survivors): exact-ish view-rectangle test.
        cx, cy, r_view = self._view_circle(ego_xy, ego_yaw)
        r = r_view + 0.5 * (float(bt[3].max()) + float(bt[4].max()))
        dx = bt[0] - cx
        dy = bt[1] - cy
        dx *= dx
        dy *= dy
        dx += dy
        idx = np.flatnonzero(dx < r * r)
        if idx.size == 0:
            return
        sub = bt[:, idx]
        x, y, yaw, hl, hw = sub
        u = m[0, 0] * x + m[0, 1] * y + m[0, 2]
        v = m[1, 0] * x + m[1, 1] * y + m[1, 2]
        hl = hl * (0.5 * self._ppm)
        hw = hw * (0.5 * self._ppm)
        margin = hl + hw
        ok = (np.abs(u - self._view_c[0]) < self._view_h[0] + margin) & (
            np.abs(v - self._view_c[1]) < self._view_h[1] + margin)
        sel = np.flatnonzero(ok)
        if sel.size == 0:
            return
        if sel.size < idx.size:
            u, v, yaw, hl, hw, idx = u[sel], v[sel], yaw[sel], hl[sel], hw[sel], idx[sel]
        rel = yaw - ego_yaw
        sr, cr = np.sin(rel), np.cos(rel)
        # box forward in BEV pixels: (sin r, -cos r) * hl; box right: (cos r, sin r) * hw
        basis = np.empty((len(u), 2, 2))
        basis[:, 0, 0] = sr * hl
        basis[:, 0, 1] = -cr * hl
        basis[:, 1, 0] = cr * hw
        basis[:, 1, 1] = sr * hw
        corners = _CORNER_COEF @ basis  # (k, 4, 2)
        corners[:, :, 0] += u[:, None]
        corners[:, :, 1] += v[:, None]
        corners *= _SCALE
        pts = np.rint(corners, out=corners).astype(np.int32)
        # idx is sorted and the batch is laid out slot by slot: split points per channel
        ends = np.searchsorted(idx, np.cumsum(counts)).tolist()
        buf = self._buf
        start = 0
        for k, end in enumerate(ends):
            if end > start:
                ch = self._box_channels[k]
                cv2.fillPoly(buf[ch], pts[start:end], 255, cv2.LINE_8, _SHIFT)
                self._dirty[ch] = True
            start = end

    def _view_circle(self, ego_xy, ego_yaw: float) -> tuple[float, float, float]:
        """World centre and radius (m) of the circle circumscribing the view rectangle."""
        p = self._ppm
        # view centre in ego frame
        xe = (self._v0 - self._view_c[1]) / p
        ye = (self._view_c[0] - self._u0) / p
        c, s = math.cos(ego_yaw), math.sin(ego_yaw)
        cx = float(ego_xy[0]) + c * xe - s * ye
        cy = float(ego_xy[1]) + s * xe + c * ye
        return cx, cy, self._view_radius_m

    def _light_quads(self, segs, m: np.ndarray):
        """Visible stop-line segments of one (K, 2, 2) world array as cv2 quads: (keep, (k, 4, 2) int32).

        Each segment becomes a ``light_thickness_px`` wide rectangle extended by half the thickness
        beyond both end points (Roach draws ``cv2.line(..., thickness=6)``, which has round caps).
        """
        st = np.asarray(segs, dtype=np.float64).reshape(-1, 4).T  # rows x0, y0, x1, y1
        m00, m01, m02, m10, m11, m12 = m.ravel().tolist()
        x0, y0, x1, y1 = st
        u0 = m00 * x0 + m01 * y0 + m02
        v0 = m10 * x0 + m11 * y0 + m12
        u1 = m00 * x1 + m01 * y1 + m02
        v1 = m10 * x1 + m11 * y1 + m12
        du = u1 - u0
        dv = v1 - v0
        half_t = 0.5 * self.config.light_thickness_px
        # cull: midpoint within the view grown by the half-extent of the segment plus its thickness
        reach = (np.abs(du) + np.abs(dv)) * 0.5 + half_t
        (cu, cv), (hu, hv) = self._view_c.tolist(), self._view_h.tolist()
        ok = np.abs((u0 + u1) * 0.5 - cu) < hu + reach
        ok &= np.abs((v0 + v1) * 0.5 - cv) < hv + reach
        keep = np.flatnonzero(ok)
        if keep.size == 0:
            return keep, None
        if keep.size < ok.size:
            u0, v0, u1, v1, du, dv = u0[keep], v0[keep], u1[keep], v1[keep], du[keep], dv[keep]
        # each segment as a filled quad of the line thickness, extended by half the thickness at
        # both ends (square caps: Roach's thick cv2.line has round caps of that radius);
        # t = d / |d| * thickness / 2 along the segment, n = (-t_v, t_u) across it
        scale = half_t / np.maximum(np.hypot(du, dv), 1e-9)
        tu = du * scale
        tv = dv * scale
        au, av = u0 - tu, v0 - tv  # start, pushed back
        bu, bv = u1 + tu, v1 + tv  # end, pushed forward
        quad = np.empty((keep.size, 4, 2))
        quad[:, 0, 0] = au - tv
        quad[:, 0, 1] = av + tu
        quad[:, 1, 0] = bu - tv
        quad[:, 1, 1] = bv + tu
        quad[:, 2, 0] = bu + tv
        quad[:, 2, 1] = bv - tu
        quad[:, 3, 0] = au + tv
        quad[:, 3, 1] = av - tu
        quad *= _SCALE
        return keep, np.rint(quad, out=quad).astype(np.int32)

    def _draw_lights(self, lights, m: np.ndarray) -> None:
        # the stop-line geometry is usually one array shared by all history slots (only the values
        # change): transform and cull each distinct segments object once per render
        cache: dict[int, tuple] = {}
        buf = self._buf
        for i, item in enumerate(lights):
            if item is None:
                continue
            segs, vals = item
            if len(vals) == 0:
                continue
            key = id(segs)
            got = cache.get(key)
            if got is None:
                if np.size(segs) != 4 * len(vals):
                    raise ValueError(f"render: lights[{i}] needs (K, 2, 2) segments for its {len(vals)} "
                                     f"values, got {np.shape(segs)}")
                got = cache[key] = self._light_quads(segs, m)
            keep, quads = got
            if quads is None:
                continue
            v = np.asarray(vals)[keep]
            ch = self._ch_tl + i
            lo, hi = int(v.min()), int(v.max())
            if lo == hi:
                if lo:
                    cv2.fillPoly(buf[ch], quads, lo, cv2.LINE_8, _SHIFT)
            else:  # ascending values: red (255) is drawn over yellow over green
                for val in np.unique(v).tolist():
                    if val:
                        cv2.fillPoly(buf[ch], quads[v == val], val, cv2.LINE_8, _SHIFT)
            self._dirty[ch] = True


# --------------------------------------------------------------------------------------------------
# Visualisation
# --------------------------------------------------------------------------------------------------
_C_BLACK = (0, 0, 0)
_C_ROAD = (90, 90, 90)
_C_ROUTE = (120, 180, 255)
_C_SOLID = (255, 255, 255)
_C_BROKEN = (185, 185, 185)
_C_VEHICLE = (40, 90, 255)
_C_PED = (0, 255, 255)
_C_GREEN = (0, 220, 0)
_C_YELLOW = (255, 220, 0)
_C_RED = (255, 30, 30)
_C_EGO = (245, 245, 245)


def _fade(color, alpha: float, under=_C_ROAD) -> tuple[int, int, int]:
    return tuple(int(round(u + (c - u) * alpha)) for c, u in zip(color, under))  # type: ignore[return-value]


def colorize(
    bev: np.ndarray,
    config: BevConfig | None = None,
    *,
    ego_size_m: tuple[float, float] = (4.9, 2.1),
) -> np.ndarray:
    """A readable (H, W, 3) uint8 RGB image of a BEV (for ``render_mode="rgb_array"``).

    Road dark grey, route light blue, markings white (broken light grey), lights green / yellow /
    red by value (red lights and un-completed stop signs share the value 255 and are both red),
    vehicles blue and pedestrians cyan, older history slots fainter (blended towards the road grey;
    newer slots are painted over older ones), and the ego as a white-ish box of ``ego_size_m``
    (length, width) at the ego pixel. ``config`` gives the layout (default: :class:`BevConfig` with
    the image's height and width).
    """
    bev = np.asarray(bev)
    if bev.ndim != 3:
        raise ValueError(f"bev: expected (C, H, W), got shape {bev.shape}")
    nc, h, w = bev.shape
    if config is None:
        config = BevConfig(size_px=max(h, w), width_px=w, height_px=h,
                           ego_from_bottom_px=min(BEV_EGO_FROM_BOTTOM_PX, h - 1))
    if nc != config.num_channels or (h, w) != (config.height, config.width):
        raise ValueError(
            f"bev: shape {bev.shape} does not match config ({config.num_channels}, {config.height}, "
            f"{config.width})"
        )
    n = config.num_slots
    palette = [_C_BLACK]
    label = np.zeros((h, w), np.uint8)

    def paint(mask: np.ndarray, color) -> None:
        palette.append(color)
        np.putmask(label, mask, len(palette) - 1)

    paint(bev[CH_ROAD] > 0, _C_ROAD)
    paint(bev[CH_ROUTE] > 0, _C_ROUTE)
    mk = bev[CH_MARKINGS]
    paint((mk > 0) & (mk < 200), _C_BROKEN)
    paint(mk >= 200, _C_SOLID)
    alphas = [0.25 + 0.75 * (i + 1) / n for i in range(n)]  # oldest faintest, "now" full colour
    for i in range(n):
        tl = bev[config.channel_lights + i]
        if tl.any():
            paint((tl > 0) & (tl < 125), _fade(_C_GREEN, alphas[i]))
            paint((tl >= 125) & (tl < 212), _fade(_C_YELLOW, alphas[i]))
            paint(tl >= 212, _fade(_C_RED, alphas[i]))
    for i in range(n):
        paint(bev[config.channel_vehicles + i] > 0, _fade(_C_VEHICLE, alphas[i]))
        paint(bev[config.channel_pedestrians + i] > 0, _fade(_C_PED, alphas[i]))
    out = np.asarray(palette, np.uint8)[label]
    # ego box, facing up
    u0, v0 = config.ego_uv
    p = config.pixels_per_meter
    hl, hw = 0.5 * ego_size_m[0] * p, 0.5 * ego_size_m[1] * p
    box = np.array([[u0 - hw, v0 - hl], [u0 + hw, v0 - hl], [u0 + hw, v0 + hl], [u0 - hw, v0 + hl]])
    cv2.fillPoly(out, [np.rint(box * _SCALE).astype(np.int32)], _C_EGO, cv2.LINE_8, _SHIFT)
    return out
