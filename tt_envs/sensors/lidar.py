"""A ray-cast 3-D LiDAR (CARLA ``sensor.lidar.ray_cast`` model) on the town's boxes, in numpy.

Scene model. The town is flat: the ground is the plane ``z = 0`` and every object is a vertical prism,
a row ``[x, y, yaw, length, width, z_bottom, height]`` in the **world frame** (CARLA's: x east, y south,
z up, yaw = atan2(dy, dx), see :mod:`tt_envs.constants`). :func:`boxes_3d` builds those rows from a
:class:`~tt_envs.world.World` (vehicles, pedestrians, buildings, poles; the ego is left out by default).

Rays. ``channels`` elevations spread evenly from ``upper_fov`` down to ``lower_fov`` like CARLA
(``elev_i = upper - i (upper - lower) / (channels - 1)``) times ``horizontal_resolution`` azimuths
``phi_k = -pi + k 2 pi / H`` (ego-frame azimuth ``atan2(y, x)``, positive to the right; ``phi = 0``
straight ahead is always a column). One revolution per scan (CARLA with ``rotation_frequency`` equal
to the tick rate); each ray returns at most one point, the nearest hit.

Output frame. Points are ``[x, y, z, intensity]`` float32 in the **sensor frame** with the ego
frame's axes (x forward, y right, z up, as CARLA's LiDAR layout): the origin is the sensor, so a ground
point has ``z = -spec.z``. :func:`sensor_to_ego` adds the mounting offset to get ego-frame coordinates
(origin at the ego's centre on the ground). The sensor has no yaw/pitch of its own.

Intensity is CARLA's atmosphere attenuation ``exp(-a d)`` with ``d`` the range and ``a = 0.004``.
CARLA's optional degradations are offered, all off by default: ``dropout_rate`` (CARLA's
``dropoff_general_rate``), ``dropout_intensity_limit`` / ``dropout_zero_intensity`` (points below the
intensity limit are dropped with that probability) and ``noise_std`` (Gaussian noise along the ray).

Fixed shapes for Gymnasium: :meth:`Lidar.scan` returns a ``(max_points, 4)`` array (rows past
``count`` are zero) and the valid count. ``max_points`` defaults to ``channels * horizontal_resolution``
(every ray can return one point, nothing is ever cut); a smaller capacity keeps an evenly strided
subset of the returns, in ray order (channel-major: top channel first, then azimuth).

Algorithm (exact, no sampling of the geometry):

1. the ground return of a ray is a constant of the ray in the sensor frame (the sensor moves on a flat
   plane), precomputed once: horizontal distance ``h = z / tan|elev|`` for downward rays, none for the
   others and none beyond ``range``;
2. boxes farther than ``range`` are culled; each remaining box's azimuth interval as seen from the
   sensor selects the azimuth columns to test (all columns when the sensor stands inside its footprint);
3. per (column, box) the 2-D slab test gives the horizontal entry/exit distances ``[h_in, h_out]``
   of the ray's vertical plane with the footprint; a channel with slope ``t = tan(elev)`` meets the
   prism iff ``z(h) = z_s + h t`` crosses ``[z_bottom, z_top]`` on that interval, which is a contiguous
   range of channels found by ``searchsorted``, and its entry is ``max(h_in, h where z enters)``;
4. per ray the nearest candidate wins (``np.minimum.at`` against the ground distance).

Cost is proportional to the number of (ray, box) candidates that actually pass through a box's
bounding prism, not to rays × boxes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "LidarSpec",
    "Lidar",
    "boxes_3d",
    "boxes_3d_from_arrays",
    "building_heights",
    "sensor_to_ego",
    "ego_to_sensor",
    "VEHICLE_HEIGHTS_M",
    "PEDESTRIAN_HEIGHT_M",
    "POLE_HEIGHT_M",
    "BUILDING_HEIGHT_RANGE_M",
    "EGO_HEIGHT_M",
    "LABEL_GROUND",
    "LABEL_VEHICLE",
    "LABEL_PEDESTRIAN",
    "LABEL_BUILDING",
    "LABEL_POLE",
    "LABEL_EGO",
]

#: Heights (m) of the fleet's vehicle kinds, indexed by ``VehicleFleet.kind``: car, van, truck, bicycle.
VEHICLE_HEIGHTS_M = np.array([1.5, 2.0, 3.2, 1.6])
PEDESTRIAN_HEIGHT_M = 1.8
POLE_HEIGHT_M = 6.0
#: Buildings get a deterministic height in this range from their index (:func:`building_heights`).
BUILDING_HEIGHT_RANGE_M = (6.0, 25.0)
#: Height of the ego's box when :func:`boxes_3d` is asked to include it (Lincoln MKZ ≈ 1.5 m).
EGO_HEIGHT_M = 1.5

#: Per-box labels returned by :func:`boxes_3d` (``with_labels=True``); ``scan(return_hit=True)``
#: reports ``-1`` (LABEL_GROUND) for ground returns and the box row index otherwise.
LABEL_GROUND = -1
LABEL_VEHICLE = 0
LABEL_PEDESTRIAN = 1
LABEL_BUILDING = 2
LABEL_POLE = 3
LABEL_EGO = 4

FloatArray = NDArray[np.float64]


# --------------------------------------------------------------------------------------------------
# Specification
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LidarSpec:
    """A LiDAR's mounting and CARLA ``sensor.lidar.ray_cast`` attributes.

    Defaults: SPEC §6 pose ``(0, 0, 2.5)`` in the ego frame, FOV ``+10° / -30°``, range 85 m,
    attenuation 0.004. ``channels`` defaults to 32 (SPEC §6 says 64; both are supported, 64 costs about
    twice as much). ``horizontal_resolution`` (points per channel per revolution) defaults to 1024
    (0.35° azimuth step): CARLA's usual ThinkTwice/TransFuser setting of 600 000 points/s at 10 Hz over
    64 channels gives ~940, so 1024 is that density rounded to a power of two, and it costs a few ms per
    scan on one CPU core (``perf/bench_lidar.py``).
    """

    id: str = "lidar"
    x: float = 0.0
    y: float = 0.0
    z: float = 2.5
    channels: int = 32
    upper_fov: float = 10.0  # degrees
    lower_fov: float = -30.0  # degrees
    horizontal_resolution: int = 1024
    range: float = 85.0
    atmosphere_attenuation_rate: float = 0.004
    dropout_rate: float = 0.0
    dropout_intensity_limit: float = 0.8
    dropout_zero_intensity: float = 0.0
    noise_std: float = 0.0
    max_points: int | None = None
    #: Seed of the Lidar's own Generator, used only when randomness is on and ``scan`` gets no rng.
    seed: int = 0

    def __post_init__(self) -> None:
        if not (isinstance(self.channels, (int, np.integer)) and 1 <= self.channels <= 128):
            raise ValueError(f"channels: must be an int in [1, 128], got {self.channels!r}")
        if not (isinstance(self.horizontal_resolution, (int, np.integer)) and 8 <= self.horizontal_resolution <= 8192):
            raise ValueError(f"horizontal_resolution: must be an int in [8, 8192], got {self.horizontal_resolution!r}")
        if not (-90.0 < self.lower_fov <= self.upper_fov < 90.0):
            raise ValueError(f"fov: need -90 < lower_fov <= upper_fov < 90, got {self.lower_fov}, {self.upper_fov}")
        if self.channels > 1 and self.lower_fov == self.upper_fov:
            raise ValueError("fov: several channels need lower_fov < upper_fov")
        if not self.range > 0.0:
            raise ValueError(f"range: must be > 0, got {self.range!r}")
        if not self.z > 0.0:
            raise ValueError(f"z: the sensor must be above the ground (z > 0), got {self.z!r}")
        for name in ("dropout_rate", "dropout_zero_intensity"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"{name}: must be in [0, 1], got {v!r}")
        if self.noise_std < 0.0 or self.atmosphere_attenuation_rate < 0.0:
            raise ValueError("noise_std and atmosphere_attenuation_rate must be >= 0")
        if self.max_points is not None and not (isinstance(self.max_points, (int, np.integer)) and self.max_points >= 1):
            raise ValueError(f"max_points: must be a positive int or None, got {self.max_points!r}")

    @property
    def num_rays(self) -> int:
        return int(self.channels) * int(self.horizontal_resolution)

    @property
    def capacity(self) -> int:
        """Rows of the fixed-size point array."""
        return int(self.max_points) if self.max_points is not None else self.num_rays

    @property
    def elevations(self) -> FloatArray:
        """Channel elevations (rad), top channel first, as CARLA orders them."""
        if self.channels == 1:
            return np.array([math.radians(self.upper_fov)])
        return np.radians(np.linspace(self.upper_fov, self.lower_fov, int(self.channels)))

    @property
    def azimuths(self) -> FloatArray:
        """Column azimuths (rad) in the ego frame, ``-pi + k 2 pi / H``; positive to the right."""
        H = int(self.horizontal_resolution)
        return -np.pi + np.arange(H) * (2.0 * np.pi / H)

    @property
    def randomized(self) -> bool:
        return self.noise_std > 0.0 or self.dropout_rate > 0.0 or self.dropout_zero_intensity > 0.0


def sensor_to_ego(points: ArrayLike, spec: LidarSpec) -> FloatArray:
    """Sensor-frame points ``(..., >=3)`` → ego frame (origin at the ego centre on the ground).

    Only the first three columns move (intensity and other columns are copied); rows past a scan's
    ``count`` are not special-cased, so slice ``points[:count]`` first.
    """
    p = np.array(points, dtype=np.float64, copy=True)
    p[..., 0] += spec.x
    p[..., 1] += spec.y
    p[..., 2] += spec.z
    return p


def ego_to_sensor(points: ArrayLike, spec: LidarSpec) -> FloatArray:
    """Inverse of :func:`sensor_to_ego`."""
    p = np.array(points, dtype=np.float64, copy=True)
    p[..., 0] -= spec.x
    p[..., 1] -= spec.y
    p[..., 2] -= spec.z
    return p


# --------------------------------------------------------------------------------------------------
# Scene boxes
# --------------------------------------------------------------------------------------------------
def building_heights(index: ArrayLike) -> FloatArray:
    """Deterministic building heights (m) in ``BUILDING_HEIGHT_RANGE_M`` from building indices.

    A 32-bit integer hash (lowbias32) of the index mapped to ``[6, 25)`` m: the same building of a town
    is always as tall, in every process, and neighbouring indices get unrelated heights.
    """
    x = np.asarray(index, dtype=np.uint64) & np.uint64(0xFFFFFFFF)
    m32 = np.uint64(0xFFFFFFFF)
    x ^= x >> np.uint64(16)
    x = (x * np.uint64(0x7FEB352D)) & m32
    x ^= x >> np.uint64(15)
    x = (x * np.uint64(0x846CA68B)) & m32
    x ^= x >> np.uint64(16)
    lo, hi = BUILDING_HEIGHT_RANGE_M
    return lo + (hi - lo) * (x.astype(np.float64) / 4294967296.0)


def _prisms(boxes5: ArrayLike, height: ArrayLike, z_bottom: float = 0.0) -> FloatArray:
    b = np.asarray(boxes5, dtype=np.float64).reshape(-1, 5)
    out = np.empty((len(b), 7))
    out[:, :5] = b
    out[:, 5] = z_bottom
    out[:, 6] = np.broadcast_to(np.asarray(height, dtype=np.float64), (len(b),))
    return out


def boxes_3d_from_arrays(
    vehicle_boxes: ArrayLike | None = None,
    vehicle_kinds: ArrayLike | None = None,
    pedestrian_boxes: ArrayLike | None = None,
    buildings: ArrayLike | None = None,
    poles: ArrayLike | None = None,
    ego_box: ArrayLike | None = None,
    with_labels: bool = False,
):
    """Stack ``(n, 5)`` world boxes into ``(M, 7)`` prisms ``[x, y, yaw, length, width, z_bottom, height]``.

    Row order: vehicles, pedestrians, buildings, poles, then the ego (when given). Heights: vehicles by
    kind (:data:`VEHICLE_HEIGHTS_M`; no kinds → cars), pedestrians 1.8 m, buildings
    :func:`building_heights` of their row index in ``buildings``, poles 6 m, ego 1.5 m; everything stands
    on the ground. With ``with_labels`` also returns the ``(M,)`` int8 labels (``LABEL_*``).
    """
    parts, labels = [], []
    if vehicle_boxes is not None:
        vb = np.asarray(vehicle_boxes, dtype=np.float64).reshape(-1, 5)
        kinds = np.zeros(len(vb), np.int64) if vehicle_kinds is None else np.asarray(vehicle_kinds, np.int64)
        parts.append(_prisms(vb, VEHICLE_HEIGHTS_M[kinds]))
        labels.append(np.full(len(vb), LABEL_VEHICLE, np.int8))
    if pedestrian_boxes is not None:
        pb = np.asarray(pedestrian_boxes, dtype=np.float64).reshape(-1, 5)
        parts.append(_prisms(pb, PEDESTRIAN_HEIGHT_M))
        labels.append(np.full(len(pb), LABEL_PEDESTRIAN, np.int8))
    if buildings is not None:
        bb = np.asarray(buildings, dtype=np.float64).reshape(-1, 5)
        parts.append(_prisms(bb, building_heights(np.arange(len(bb)))))
        labels.append(np.full(len(bb), LABEL_BUILDING, np.int8))
    if poles is not None:
        pl = np.asarray(poles, dtype=np.float64).reshape(-1, 5)
        parts.append(_prisms(pl, POLE_HEIGHT_M))
        labels.append(np.full(len(pl), LABEL_POLE, np.int8))
    if ego_box is not None:
        parts.append(_prisms(np.asarray(ego_box, dtype=np.float64).reshape(1, 5), EGO_HEIGHT_M))
        labels.append(np.full(1, LABEL_EGO, np.int8))
    boxes = np.concatenate(parts) if parts else np.zeros((0, 7))
    if with_labels:
        return boxes, (np.concatenate(labels) if labels else np.zeros(0, np.int8))
    return boxes


#: Vehicle kind (index of VEHICLE_HEIGHTS_M: car, van, truck, bicycle) the sensors give scenario props.
PROP_KIND = 1


def boxes_3d(world, include_ego: bool = False, with_labels: bool = False):
    """The ``(M, 7)`` LiDAR scene of a :class:`~tt_envs.world.World` at its current tick.

    Background vehicles (``world.fleet.boxes()`` with heights from ``world.fleet.kind``), pedestrians
    (``world.crowd.boxes()``), the town's buildings and poles (``world.cmap``). The ego is left out by
    default: CARLA's LiDAR does see its parent's roof at steep angles, which agents usually filter;
    ``include_ego=True`` adds it (the SPEC §6 pose at 2.5 m then hits the roof with the lowest channels).
    """
    fleet, crowd, m = world.fleet, world.crowd, world.cmap
    vehicles, kinds = fleet.boxes(), getattr(fleet, "kind", None)
    props = world.scenario_props() if hasattr(world, "scenario_props") else np.zeros((0, 5))
    if len(props):  # scenario props (e.g. scenario 3's occluder) are parked vans to the sensors
        vehicles = np.concatenate([vehicles, props])
        kinds = np.concatenate([np.zeros(fleet.n, np.int64) if kinds is None else kinds, np.full(len(props), PROP_KIND)])
    return boxes_3d_from_arrays(
        vehicles,
        kinds,
        crowd.boxes() if crowd is not None else None,
        m.buildings,
        m.poles,
        world.ego.box() if include_ego else None,
        with_labels=with_labels,
    )


# --------------------------------------------------------------------------------------------------
# The sensor
# --------------------------------------------------------------------------------------------------
_EPS_H = 1e-6  # entry distances this close to the sensor count as "sensor inside the box": no return


@dataclass
class _Rays:
    elev: FloatArray  # (C,)
    slope: FloatArray  # (C,) tan(elev), descending
    inv_cos: FloatArray  # (C,) 1/cos(elev): horizontal distance -> range
    az: FloatArray  # (H,)
    cos_az: FloatArray
    sin_az: FloatArray
    ground_h: FloatArray  # (C*H,) horizontal distance of the ground return, inf if none
    slope_asc: FloatArray  # (C,) ascending slopes for searchsorted


class Lidar:
    """Ray-cast LiDAR. ``scan`` is the per-tick call; everything per-ray is precomputed here."""

    def __init__(self, spec: LidarSpec | None = None) -> None:
        self.spec = spec if spec is not None else LidarSpec()
        s = self.spec
        C, H = int(s.channels), int(s.horizontal_resolution)
        self.C, self.H = C, H
        elev = s.elevations
        slope = np.tan(elev)
        az = s.azimuths
        # ground: z(h) = z_s + h t = 0  ->  h = z_s / -t  for t < 0; kept only within range
        with np.errstate(divide="ignore"):
            gh = np.where(slope < 0.0, s.z / -slope, np.inf)
        gh = np.where(gh / np.cos(elev) <= s.range, gh, np.inf)
        self.rays = _Rays(
            elev=elev,
            slope=slope,
            inv_cos=1.0 / np.cos(elev),
            az=az,
            cos_az=np.cos(az),
            sin_az=np.sin(az),
            ground_h=np.repeat(gh, H),
            slope_asc=slope[::-1].copy(),
        )
        # max horizontal distance a return can have (range at the flattest channel)
        self._h_max = s.range * float(np.max(np.cos(elev)))
        self._own_rng = np.random.default_rng(s.seed)
        self._dphi = 2.0 * np.pi / H

    # ---------------------------------------------------------------------------------------------
    def scan(
        self,
        ego_pose: ArrayLike,
        boxes: ArrayLike | None,
        rng: np.random.Generator | None = None,
        return_hit: bool = False,
    ):
        """One revolution from the ego pose ``(x, y, yaw)`` (world frame) against ``(M, 7)`` prisms.

        Returns ``(points, count)``: ``points`` ``(capacity, 4)`` float32 ``[x, y, z, intensity]`` in the
        sensor frame (ego axes, origin at the sensor; :func:`sensor_to_ego` converts), rows past
        ``count`` zero. With ``return_hit`` also ``(capacity,)`` int32: the box row each point hit,
        ``-1`` for the ground (and for unused rows). ``rng`` draws dropout/noise when those are on
        (pass e.g. ``world.noise_rng`` for per-episode reproducibility); without one the Lidar's own
        Generator (``spec.seed``) is used. With dropout and noise off the scan is deterministic.
        """
        s, R = self.spec, self.rays
        hray = R.ground_h.copy()
        hit = np.full(self.C * self.H, -1, np.int64) if return_hit else None
        if boxes is not None:
            b = np.asarray(boxes, dtype=np.float64)
            if b.size:
                if b.ndim != 2 or b.shape[1] != 7:
                    raise ValueError(f"boxes: expected (M, 7) [x, y, yaw, length, width, z_bottom, height], got {b.shape}")
                self._cast_boxes(ego_pose, b, hray, hit)

        valid = np.isfinite(hray)
        idx = np.flatnonzero(valid)
        h = hray[idx]
        ch = idx // self.H
        col = idx - ch * self.H
        rng_m = h * R.inv_cos[ch]  # range (m)
        within = rng_m <= s.range
        if not within.all():
            idx, h, ch, col, rng_m = idx[within], h[within], ch[within], col[within], rng_m[within]
        intensity = np.exp(-s.atmosphere_attenuation_rate * rng_m)

        if s.randomized:
            g = rng if rng is not None else self._own_rng
            keep = np.ones(len(idx), bool)
            if s.dropout_rate > 0.0:
                keep &= g.random(len(idx)) >= s.dropout_rate
            if s.dropout_zero_intensity > 0.0:
                weak = intensity < s.dropout_intensity_limit
                keep &= ~(weak & (g.random(len(idx)) < s.dropout_zero_intensity))
            if not keep.all():
                idx, h, ch, col, rng_m, intensity = idx[keep], h[keep], ch[keep], col[keep], rng_m[keep], intensity[keep]
            if s.noise_std > 0.0:
                scale = np.maximum(rng_m + g.normal(0.0, s.noise_std, len(idx)), 0.0) / rng_m
                h = h * scale

        n = len(idx)
        cap = s.capacity
        if n > cap:  # evenly strided subset, in ray order
            sel = np.linspace(0, n - 1, cap).round().astype(np.int64)
            idx, h, ch, col, intensity = idx[sel], h[sel], ch[sel], col[sel], intensity[sel]
            n = cap
        out = np.zeros((cap, 4), np.float32)
        out[:n, 0] = h * R.cos_az[col]
        out[:n, 1] = h * R.sin_az[col]
        out[:n, 2] = h * R.slope[ch]
        out[:n, 3] = intensity
        if return_hit:
            hit_out = np.full(cap, -1, np.int32)
            hit_out[:n] = hit[idx]
            return out, n, hit_out
        return out, n

    # ---------------------------------------------------------------------------------------------
    def _cast_boxes(self, ego_pose: ArrayLike, b: FloatArray, hray: FloatArray, hit: NDArray | None) -> None:
        s, R = self.spec, self.rays
        H = self.H
        ex, ey, eyaw = (float(v) for v in np.asarray(ego_pose, dtype=np.float64)[:3])
        ce, se = math.cos(eyaw), math.sin(eyaw)
        # sensor position in the world (ego frame offset rotated), sensor shares the ego's yaw
        sx = ex + ce * s.x - se * s.y
        sy = ey + se * s.x + ce * s.y
        dx = b[:, 0] - sx
        dy = b[:, 1] - sy
        hl = 0.5 * b[:, 3]
        hw = 0.5 * b[:, 4]
        rad = np.hypot(hl, hw)
        dist = np.hypot(dx, dy)
        zb = b[:, 5] - s.z  # box bottom / top relative to the sensor
        zt = b[:, 5] + b[:, 6] - s.z
        keep = (dist - rad <= self._h_max) & (b[:, 6] > 0.0) & (b[:, 3] > 0.0) & (b[:, 4] > 0.0)
        # a box whose bottom is above what the top channel reaches over the box's farthest distance
        keep &= ~((zb > 0.0) & (zb > R.slope[0] * (dist + rad)))
        ids = np.flatnonzero(keep)
        if len(ids) == 0:
            return
        dx, dy, hl, hw, dist, rad, zb, zt = dx[ids], dy[ids], hl[ids], hw[ids], dist[ids], rad[ids], zb[ids], zt[ids]
        # box centre and yaw in the sensor frame (ego axes)
        cx = ce * dx + se * dy
        cy = -se * dx + ce * dy
        psi = b[ids, 2] - eyaw
        cp, sp = np.cos(psi), np.sin(psi)

        # --- azimuth interval of each box -> column ranges ------------------------------------
        sgn_l = np.array([1.0, 1.0, -1.0, -1.0])
        sgn_w = np.array([-1.0, 1.0, 1.0, -1.0])
        kx = cx[:, None] + cp[:, None] * (sgn_l * hl[:, None]) - sp[:, None] * (sgn_w * hw[:, None])
        ky = cy[:, None] + sp[:, None] * (sgn_l * hl[:, None]) + cp[:, None] * (sgn_w * hw[:, None])
        ac = np.arctan2(cy, cx)
        rel = np.arctan2(ky, kx) - ac[:, None]
        rel = (rel + np.pi) % (2.0 * np.pi) - np.pi
        lo = ac + rel.min(axis=1)
        hi = ac + rel.max(axis=1)
        # sensor inside (or touching) the footprint: every column
        lx0 = np.abs(cp * cx + sp * cy)  # |sensor in box frame| = |R(-psi)(-c)|
        ly0 = np.abs(-sp * cx + cp * cy)
        inside = (lx0 <= hl + 1e-9) & (ly0 <= hw + 1e-9)
        k0 = np.ceil((lo + np.pi) / self._dphi - 1e-9).astype(np.int64)
        k1 = np.floor((hi + np.pi) / self._dphi + 1e-9).astype(np.int64)
        k0 = np.where(inside, 0, k0)
        k1 = np.where(inside, H - 1, k1)
        ncol = np.maximum(k1 - k0 + 1, 0)
        ncol = np.minimum(ncol, H)
        tot = int(ncol.sum())
        if tot == 0:
            return
        pb = np.repeat(np.arange(len(ids)), ncol)  # pair -> local box
        start = np.cumsum(ncol) - ncol
        pcol = (np.arange(tot) - np.repeat(start - k0, ncol)) % H

        # --- 2-D slab test per (column, box): horizontal entry/exit [h_in, h_out] -------------
        ca, sa = R.cos_az[pcol], R.sin_az[pcol]
        cpb, spb = cp[pb], sp[pb]
        cxb, cyb = cx[pb], cy[pb]
        # ray origin (sensor) and direction in the box frame
        ox = -(cpb * cxb + spb * cyb)
        oy = -(-spb * cxb + cpb * cyb)
        ux = cpb * ca + spb * sa
        uy = -spb * ca + cpb * sa
        hlb, hwb = hl[pb], hw[pb]
        with np.errstate(divide="ignore", invalid="ignore"):
            ix = 1.0 / ux
            iy = 1.0 / uy
            ax1 = (-hlb - ox) * ix
            ax2 = (hlb - ox) * ix
            ay1 = (-hwb - oy) * iy
            ay2 = (hwb - oy) * iy
        # fmin/fmax ignore the NaN of 0 * inf (ray parallel to a slab, origin on its plane)
        h_in = np.fmax(np.fmin(ax1, ax2), np.fmin(ay1, ay2))
        h_out = np.fmin(np.fmax(ax1, ax2), np.fmax(ay1, ay2))
        h_in = np.maximum(h_in, 0.0)
        ok = h_out >= h_in
        if not ok.all():
            sel = np.flatnonzero(ok)
            pb, pcol, h_in, h_out = pb[sel], pcol[sel], h_in[sel], h_out[sel]
        if len(pb) == 0:
            return

        # --- channels whose ray crosses [zb, zt] on [h_in, h_out]: a slope interval ----------
        B = zb[pb]
        T = zt[pb]
        with np.errstate(divide="ignore", invalid="ignore"):
            # max over the segment of h t must reach B; min must stay below T
            t_lo = np.where(B >= 0.0, B / h_out, np.where(h_in > 0.0, B / h_in, -np.inf))
            t_hi = np.where(T >= 0.0, np.where(h_in > 0.0, T / h_in, np.inf), T / h_out)
        asc = R.slope_asc
        C = self.C
        pad = 1e-12
        a0 = np.searchsorted(asc, t_lo - pad, side="left")  # first ascending index with slope >= t_lo
        a1 = np.searchsorted(asc, t_hi + pad, side="right")  # one past the last with slope <= t_hi
        nch = np.maximum(a1 - a0, 0)
        tot = int(nch.sum())
        if tot == 0:
            return
        q = np.repeat(np.arange(len(pb)), nch)  # candidate -> pair
        start = np.cumsum(nch) - nch
        asc_idx = np.arange(tot) - np.repeat(start - a0, nch)
        ch = (C - 1) - asc_idx  # descending channel index
        t = R.slope[ch]
        Bq, Tq = B[q], T[q]
        hin_q, hout_q = h_in[q], h_out[q]
        with np.errstate(divide="ignore", invalid="ignore"):
            # h range where zb <= h t <= zt
            z_lo = np.where(t > 0.0, Bq / t, np.where(t < 0.0, Tq / t, -np.inf))
            z_hi = np.where(t > 0.0, Tq / t, np.where(t < 0.0, Bq / t, np.inf))
        entry = np.maximum(hin_q, z_lo)
        good = (entry <= np.minimum(hout_q, z_hi)) & (entry > _EPS_H)
        ray = ch * H + pcol[q]
        if not good.all():
            sel = np.flatnonzero(good)
            ray, entry, q = ray[sel], entry[sel], q[sel]
        if len(ray) == 0:
            return
        np.minimum.at(hray, ray, entry)
        if hit is not None:
            # the candidate that set the minimum (ties: any of the equal ones)
            won = entry == hray[ray]
            hit[ray[won]] = ids[pb[q[won]]]
