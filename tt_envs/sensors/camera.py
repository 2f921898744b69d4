"""The CPU renderer of the pinhole RGB / depth / semantic cameras (ThinkTwice's rig, SPEC §6), numpy/OpenCV.

The cameras themselves (frames, intrinsics, the default 640×320 rig and why that size) are data in
:mod:`tt_envs.sensors.rig`; this module renders them.

Renderer (:class:`CameraRenderer`). The world is a flat textured ground plus vertical prisms
(:mod:`tt_envs.sensors.scene`). For a *level* camera (pitch = roll = 0, the default rig) every image
column is a vertical plane through the camera, which gives an exact, vectorized visibility algorithm:

1. **Ground**: the ray of each pixel below the horizon meets ``z = 0`` at a fixed ego-frame point
   (precomputed once per camera), so per tick one ``cv2.transform`` maps those points to the town's
   material raster and one ``cv2.remap`` (nearest) samples it; its depth is a per-camera constant.
2. **Prisms**: for every (prism, column) whose footprint spans the column's ray (column ranges from
   the footprint corners clipped at the near plane, so objects partly behind the camera are exact),
   a 2-D slab test gives the forward distances ``[d_in, d_out]`` where the column plane crosses the
   footprint. The prism then covers one contiguous run of rows: its front face at depth ``d_in`` and,
   when the camera is above it, its top face. Within a column, disjoint footprints are ordered by
   ``d_in`` along the ray, and a ground-standing prism's run always reaches down to its ground contact
   row ``cy + z f / d_in``, so a nearer prism hides exactly the rows below its own top: after one sort
   by (column, ``d_in``) a segmented running minimum of the run tops clips every run to its visible part
   (no per-pixel z-buffer, no overdraw). The sky is one more run per column, behind everything.
   Visible runs (and bands nested in their front faces: windows, glass, lamps, clothes) are written as
   +v / −v marks into difference images whose cumulative sums down the columns are the per-pixel
   material (uint8, wrapping arithmetic), front-face depth and top-face factor (float32); the
   material maps to colour and class through two 256-entry look-up tables.
3. **Elevated prisms** (traffic-light heads, sign plates, lamp heads; a few pixels each) are expanded
   to pixels and z-tested against the runs, which also gives their bottom faces.

All cameras of one size are rendered side by side as one wide image, so every per-pixel pass is a
single call; the weathers other than ClearNoon fold fog and wet sheen into one material × depth-bin
colour table, so they cost one more look-up per pixel. ``perf/bench_camera.py`` times the rig.

Tilted cameras (pitch or roll ≠ 0) are rendered as a level virtual camera at the same place and yaw
covering their field of view, then warped with nearest-neighbour sampling (a pure rotation is a
homography); ground and sky depth are exact per pixel, solids take the rescaled depth of the nearest
virtual pixel (within ~2 % on slanted faces).

:meth:`CameraRenderer.render` returns views into internal buffers that the next call overwrites (not
C-contiguous: each camera is a column block of the wide image; ``copy=True`` for contiguous copies).
Outputs not requested are not computed. One renderer per environment (it owns its buffers).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Iterable, Sequence

import cv2
import numpy as np

from tt_envs.sensors import scene as S
from tt_envs.sensors.scene import PALETTE, DynamicScene, Prisms, StaticScene
from tt_envs.sensors.rig import (CAM_TO_CV, DEFAULT_FOV, DEFAULT_HEIGHT, DEFAULT_WIDTH, OUTPUTS, SKY_DEPTH_M, CameraSpec,
                                 carla_rotation, default_rig, lidar2img)
from tt_envs.sensors.weather import Look, WeatherSpec

__all__ = [
    "CameraSpec",
    "CameraRenderer",
    "default_rig",
    "lidar2img",
    "DEFAULT_WIDTH",
    "DEFAULT_HEIGHT",
    "DEFAULT_FOV",
    "SKY_DEPTH_M",
    "CAM_TO_CV",
    "OUTPUTS",
]

#: Near clipping distance along the optical axis (m).
NEAR_M = 0.05
#: Prisms farther than this from the ego are not drawn (m); fog hides the cut in bad weather.
DEFAULT_MAX_DISTANCE_M = 120.0


# --------------------------------------------------------------------------------------------------
# Internal: level cameras (real or virtual) and groups rendered together
# --------------------------------------------------------------------------------------------------
class _Cam:
    """A level pinhole camera with a free principal point: everything that is constant per camera."""

    def __init__(self, x: float, y: float, z: float, yaw_deg: float, width: int, height: int, f: float,
                 cx: float, cy: float) -> None:
        self.x, self.y, self.z = float(x), float(y), float(z)
        self.yaw = math.radians(float(yaw_deg))
        self.W, self.H = int(width), int(height)
        self.f, self.cx, self.cy = float(f), float(cx), float(cy)
        W, H = self.W, self.H
        self.h0 = int(min(max(math.floor(self.cy - 0.5) + 1, 0), H))  # rows with centre <= cy: sky side
        self.tan_u = ((np.arange(W) + 0.5 - self.cx) / self.f)
        rows = np.arange(H) + 0.5 - self.cy
        lo = rows[self.h0:]
        self.gz = np.zeros(H, np.float32)  # lower rows: ground depth z f / (v - cy)
        self.gz[self.h0:] = np.minimum(self.z * self.f / lo, SKY_DEPTH_M)
        d = self.gz[self.h0:].astype(np.float64)[:, None]
        X = d * np.ones((1, W))
        Y = d * self.tan_u[None, :]
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        self.ground_ego = np.stack([self.x + c * X - s * Y, self.y + s * X + c * Y], axis=-1).astype(np.float32)
        self.ground_fwd = X  # forward distance in the camera's horizontal frame
        # sky gradient bands by ray elevation (zenith first, horizon last)
        up = -(np.arange(self.h0) + 0.5 - self.cy)[:, None] / self.f
        elev = np.degrees(np.arctan2(up, np.sqrt(1.0 + self.tan_u[None, :] ** 2)))
        band = np.clip((elev / 40.0 * S.N_SKY).astype(np.int64), 0, S.N_SKY - 1)
        self.sky = (S.M_SKY0 + S.N_SKY - 1 - band).astype(np.uint8)
        # wet-sheen weight per lower row (Schlick-like, strongest at grazing angles)
        ang = np.arctan2(lo, self.f)
        self.sheen_rows = ((1.0 - np.sin(ang)) ** 5).astype(np.float32)
        # ego headlight cone on the ground (forward-looking cameras)
        ex, ey = self.ground_ego[..., 0].astype(np.float64), self.ground_ego[..., 1].astype(np.float64)
        ahead = ex - 2.5  # from the front bumper
        half = 1.0 + 0.32 * np.maximum(ahead, 0.0)
        edge = np.clip((half - np.abs(ey)) / (0.3 * half), 0.0, 1.0)  # soft cone edges
        gain = 2.2 * np.exp(-np.maximum(ahead - 3.0, 0.0) / 14.0) * np.clip(ahead / 3.0, 0.0, 1.0) * edge
        self.headlight_gain = np.where(ahead > 0, gain, 0.0).astype(np.float32)
        self.has_headlight = bool(self.headlight_gain.max() > 0.05)

    @property
    def key(self) -> tuple[int, int, int]:
        return self.W, self.H, self.h0


class _Group:
    """Level cameras of one size and horizon row, rendered side by side as one (H, C·W) "wide" image.

    Every per-pixel pass runs once over the wide image (one ``cv2.transform`` + ``cv2.remap`` for the
    ground of all cameras, row-vector cumulative sums down the columns, one colour map); camera ``k``
    is the column block ``[k W, (k+1) W)``.
    """

    def __init__(self, cams: list[_Cam]) -> None:
        self.cams = cams
        C = self.C = len(cams)
        W, H, h0 = cams[0].key
        self.W, self.H, self.h0 = W, H, h0
        CW = self.CW = C * W
        Hl = self.Hl = H - h0
        self.f = np.array([c.f for c in cams])
        self.cx = np.array([c.cx for c in cams])
        self.cy = np.array([c.cy for c in cams])
        self.z = np.array([c.z for c in cams])
        self.pos = np.array([[c.x, c.y] for c in cams])
        self.yaw = np.array([c.yaw for c in cams])
        self.cos_yaw, self.sin_yaw = np.cos(self.yaw)[None, :], np.sin(self.yaw)[None, :]
        self.tan_u = np.stack([c.tan_u for c in cams])  # (C, W)
        self.gz_rows = np.stack([c.gz for c in cams]).astype(np.float64)  # (C, H), 0 above the horizon
        wide = lambda parts: np.ascontiguousarray(np.concatenate(parts, axis=1))  # noqa: E731
        self.gz_lo = wide([np.repeat(c.gz[h0:, None], W, axis=1) for c in cams]).astype(np.float32)
        self.ground_ego = wide([c.ground_ego for c in cams])  # (Hl, CW, 2)
        self.map = np.zeros((Hl, CW, 2), np.float32)
        self.sheen_rows = wide([np.repeat(c.sheen_rows[:, None], W, axis=1) for c in cams]).astype(np.float32)
        self.headlight_gain = wide([c.headlight_gain for c in cams])
        self.has_headlight = any(c.has_headlight for c in cams)
        self.bg = np.zeros((H, CW), np.uint8)
        if h0:
            self.bg[:h0] = wide([c.sky for c in cams])
        # difference images (zero between frames) and their column-wise cumulative sums
        self.Dl = np.zeros((H, CW), np.uint8)
        self.Dd = np.zeros((H, CW), np.float32)
        self.Dk = np.zeros((max(Hl, 1), CW), np.float32)
        self.L = np.zeros((H, CW), np.uint8)
        self.dep = np.zeros((H, CW), np.float32)
        self.kr = np.zeros((max(Hl, 1), CW), np.float32)
        self.mask = np.zeros((H, CW), np.uint8)
        self.sem = np.zeros((H, CW), np.uint8)
        self.rgb = np.zeros((H, CW, 3), np.uint8)
        self.qbin = np.zeros((H, CW), np.uint8)
        self.ql8 = np.zeros((H, CW, 2), np.uint8)
        self.ql16 = np.zeros((H, CW, 2), np.int16)
        nz = np.nonzero(self.headlight_gain > 0.01)
        self.headlight_box = ((int(nz[0].min()), int(nz[0].max()) + 1, int(nz[1].min()), int(nz[1].max()) + 1)
                              if len(nz[0]) else (0, 0, 0, 0))
        self._gain_cache: dict[float, np.ndarray] = {}
        # sky runs: one per (camera, column), farther than everything
        self.sky_c = np.repeat(np.arange(C), W)
        self.sky_col = np.tile(np.arange(W), C)

    def headlight_gain_u8(self, strength: float) -> np.ndarray:
        """(rows, cols, 3) uint8 gain ``64 (1 + strength * gain)`` over :attr:`headlight_box`."""
        key = round(float(strength), 4)
        g = self._gain_cache.get(key)
        if g is None:
            r0, r1, c0, c1 = self.headlight_box
            k = np.clip(np.rint(64.0 * (1.0 + key * self.headlight_gain[r0:r1, c0:c1])), 0, 255).astype(np.uint8)
            g = self._gain_cache[key] = np.ascontiguousarray(np.repeat(k[..., None], 3, axis=2))
        return g

    def view(self, img: np.ndarray, k: int) -> np.ndarray:
        return img[:, k * self.W:(k + 1) * self.W]


@dataclass
class _Target:
    """How a requested camera is produced: directly by a group slot or warped from a virtual camera."""

    spec: CameraSpec
    group: int
    slot: int
    warp: tuple | None = None  # (map (H, W, 2) into the virtual image, depth scale (H, W), ground depth (H, W))


# --------------------------------------------------------------------------------------------------
# Vectorized geometry helpers
# --------------------------------------------------------------------------------------------------
_SX = np.array([1.0, 1.0, -1.0, -1.0])
_SY = np.array([-1.0, 1.0, 1.0, -1.0])
_NEXT = np.array([1, 2, 3, 0])
# band table for ground prisms: (style, slot) -> (z_lo, z_hi); slot 0 glass/rider/pants, slot 1 lamps/skin
_BANDS = np.zeros((7, 2, 2))
_BANDS[S.STYLE_CAR] = [(0.95, 1.38), (0.55, 0.78)]
_BANDS[S.STYLE_VAN] = [(1.2, 1.8), (0.6, 0.85)]
_BANDS[S.STYLE_TRUCK] = [(1.9, 2.6), (0.6, 0.85)]
_BANDS[S.STYLE_BIKE] = [(0.9, 1.6), (0.0, 0.0)]
_BANDS[S.STYLE_PED] = [(0.0, 0.85), (1.55, 1.8)]
FLOOR_M = 3.2
WINDOW_Z = (1.0, 2.3)
BAY_M = 3.0
WINDOW_BAY = (0.7, 2.3)


def _face_levels(yaw_world: np.ndarray, sun: np.ndarray) -> np.ndarray:
    """(N, 4) shade level of faces +e1, -e1, +e2, -e2 from the sun's horizontal direction."""
    c, s = np.cos(yaw_world), np.sin(yaw_world)
    d0 = c * sun[0] + s * sun[1]  # +e1 normal . sun
    d2 = -s * sun[0] + c * sun[1]  # +e2 normal . sun
    dots = np.stack([d0, -d0, d2, -d2], axis=1)
    return np.where(dots > 0.35, S.SHADE_LIT, np.where(dots < -0.35, S.SHADE_DARK, S.SHADE_MID)).astype(np.int64)


def _column_pairs(g: _Group, xe, ye, yawe, hl, hw):
    """(prism, camera, column) triples whose column ray may cross the footprint.

    Returns ``(n, c, col, X, Y, ct, st)`` per pair (prism index, camera slot, column, prism centre in
    the camera's horizontal frame and its heading cosine/sine there). A column is a candidate when its
    centre ray lies within the angular extent of the footprint clipped to the near plane.
    """
    if len(xe) == 0:
        z = np.zeros(0, np.int64)
        return z, z, z, *(np.zeros(0),) * 4
    dx = xe[:, None] - g.pos[None, :, 0]
    dy = ye[:, None] - g.pos[None, :, 1]
    cpsi, spsi = g.cos_yaw, g.sin_yaw
    X = cpsi * dx + spsi * dy  # (N, C)
    Y = cpsi * dy - spsi * dx
    th = yawe[:, None] - g.yaw[None, :]
    ct, st = np.cos(th), np.sin(th)
    hlc, hwc = (ct * hl[:, None])[..., None], (st * hw[:, None])[..., None]
    hls, hwt = (st * hl[:, None])[..., None], (ct * hw[:, None])[..., None]
    CX = X[..., None] + hlc * _SX - hwc * _SY  # (N, C, 4)
    CY = Y[..., None] + hls * _SX + hwt * _SY
    front = CX > NEAR_M
    nf = front.sum(axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tan = CY / CX
    tmin = np.where(front, tan, np.inf).min(axis=-1)
    tmax = np.where(front, tan, -np.inf).max(axis=-1)
    # footprints crossing the near plane (the ego's own box, objects beside the camera): add the points
    # where their edges cross it
    part = np.nonzero((nf > 0) & (nf < 4))
    if len(part[0]):
        cx_, cy_, fr = CX[part], CY[part], front[part]
        nx, ny, nfr = cx_[:, _NEXT], cy_[:, _NEXT], fr[:, _NEXT]
        cross = fr != nfr
        with np.errstate(divide="ignore", invalid="ignore"):
            tcr = (NEAR_M - cx_) / (nx - cx_)
            tanc = (cy_ + tcr * (ny - cy_)) / NEAR_M
        tmin[part] = np.minimum(tmin[part], np.where(cross, tanc, np.inf).min(axis=-1))
        tmax[part] = np.maximum(tmax[part], np.where(cross, tanc, -np.inf).max(axis=-1))
    f, cx = g.f[None, :], g.cx[None, :]
    with np.errstate(invalid="ignore", over="ignore"):
        j0 = np.ceil(np.clip(cx + f * tmin - 0.5, -2.0, g.W + 2.0))
        j1 = np.floor(np.clip(cx + f * tmax - 0.5, -2.0, g.W + 2.0))
    j0 = np.maximum(j0, 0.0)
    j1 = np.minimum(j1, g.W - 1.0)
    nn, cc = np.nonzero((nf > 0) & (j0 <= j1))
    j0v = j0[nn, cc].astype(np.int64)
    cnt = j1[nn, cc].astype(np.int64) - j0v + 1
    tot = int(cnt.sum())
    rep = np.repeat(np.arange(len(nn)), cnt)
    start = np.cumsum(cnt) - cnt
    col = np.arange(tot) - (start - j0v)[rep]
    return nn[rep], cc[rep], col, X[nn, cc][rep], Y[nn, cc][rep], ct[nn, cc][rep], st[nn, cc][rep]


def _slab(a, X, Y, ct, st, hl, hw):
    """Forward entry/exit distances of the column ray ``(1, a)`` through the footprint, face and lateral."""
    re1 = ct + a * st
    re2 = a * ct - st
    P1 = X * ct + Y * st
    P2 = Y * ct - X * st
    with np.errstate(divide="ignore", invalid="ignore"):
        i1 = 1.0 / re1
        ta, tb = (P1 - hl) * i1, (P1 + hl) * i1
        i2 = 1.0 / re2
        tc, td = (P2 - hw) * i2, (P2 + hw) * i2
    lo1, hi1 = np.minimum(ta, tb), np.maximum(ta, tb)
    lo2, hi2 = np.minimum(tc, td), np.maximum(tc, td)
    slab1 = lo1 >= lo2
    din = np.where(slab1, lo1, lo2)
    dout = np.minimum(hi1, hi2)
    with np.errstate(invalid="ignore"):
        hit = dout > np.maximum(din, NEAR_M)
    face = np.where(slab1, np.where(re1 > 0, 1, 0), np.where(re2 > 0, 3, 2))
    lateral = np.where(slab1, din * re2 - P2, din * re1 - P1)
    return din, dout, hit, face, lateral


def _rows(x: np.ndarray, lo: float, hi: float, up: bool) -> np.ndarray:
    """Row index of continuous row coordinate ``x``: first row centre >= x (up) or last <= x."""
    with np.errstate(invalid="ignore"):
        y = np.clip(x - 0.5, lo, hi)
    return (np.ceil(y) if up else np.floor(y)).astype(np.int64)


# --------------------------------------------------------------------------------------------------
# Renderer
# --------------------------------------------------------------------------------------------------
class CameraRenderer:
    """Renders RGB, depth and semantic images of several cameras for one town (see the module docstring).

    ``static``: the town's :class:`~tt_envs.sensors.scene.StaticScene`; ``specs``: cameras (default
    :func:`default_rig`); ``weather``: default :class:`~tt_envs.sensors.weather.WeatherSpec` (ClearNoon);
    ``max_distance``: prisms farther from the ego are culled; ``draw_ego``: draw the ego's own box
    (from ``DynamicScene.ego``) like CARLA does.
    """

    def __init__(self, static: StaticScene, specs: Sequence[CameraSpec] | None = None, weather: WeatherSpec | None = None,
                 max_distance: float = DEFAULT_MAX_DISTANCE_M, draw_ego: bool = True) -> None:
        if not isinstance(static, StaticScene):
            raise ValueError(f"static: expected a StaticScene, got {type(static).__name__}")
        self.static = static
        self.specs = tuple(specs) if specs is not None else default_rig()
        if not self.specs:
            raise ValueError("specs: at least one camera is needed")
        ids = [s.id for s in self.specs]
        if len(set(ids)) != len(ids):
            raise ValueError(f"specs: camera ids must be unique, got {ids}")
        if not (isinstance(max_distance, (int, float)) and max_distance > 0):
            raise ValueError(f"max_distance: expected a number > 0, got {max_distance!r}")
        self.max_distance = float(max_distance)
        self.draw_ego = bool(draw_ego)
        self.weather = weather if weather is not None else WeatherSpec()
        self._looks: dict[WeatherSpec, Look] = {}
        self._sem_lut = PALETTE.sem.copy()
        self._road_w = PALETTE.road_like.astype(np.float32)
        cams: list[_Cam] = []
        targets: list[tuple[CameraSpec, int, tuple | None]] = []
        for sp in self.specs:
            if sp.level:
                cams.append(_Cam(sp.x, sp.y, sp.z, sp.yaw, sp.width, sp.height, sp.focal, sp.width / 2.0, sp.height / 2.0))
                targets.append((sp, len(cams) - 1, None))
            else:
                cam, warp = _virtual_level(sp)
                cams.append(cam)
                targets.append((sp, len(cams) - 1, warp))
        groups: dict[tuple, list[int]] = {}
        for i, c in enumerate(cams):
            groups.setdefault(c.key, []).append(i)
        self._groups: list[_Group] = []
        where: dict[int, tuple[int, int]] = {}
        for gi, members in enumerate(groups.values()):
            self._groups.append(_Group([cams[i] for i in members]))
            for slot, i in enumerate(members):
                where[i] = (gi, slot)
        self._targets = [_Target(sp, *where[ci], warp) for sp, ci, warp in targets]
        self._tilted = any(t.warp is not None for t in self._targets)
        st = static
        self._ground = np.ascontiguousarray(st.ground)
        self._s = st.solids
        self._e = st.elevated
        self._s_reach = st.solids.reach
        self._e_reach = st.elevated.reach
        #: set to a dict to accumulate seconds per stage (``perf/bench_camera.py``); None = off
        self.timings: dict[str, float] | None = None

    def _tick(self, stage: str, t0: float) -> float:
        t1 = time.perf_counter()
        if self.timings is not None:
            self.timings[stage] = self.timings.get(stage, 0.0) + (t1 - t0)
        return t1

    # -- public -----------------------------------------------------------------------------------
    def look(self, weather: WeatherSpec | None = None) -> Look:
        w = weather if weather is not None else self.weather
        lk = self._looks.get(w)
        if lk is None:
            lk = self._looks[w] = w.look(PALETTE)
        return lk

    def render(self, ego_pose: Sequence[float], dynamic: DynamicScene | None = None,
               outputs: Iterable[str] = OUTPUTS, weather: WeatherSpec | None = None,
               copy: bool = False) -> dict[str, dict[str, np.ndarray]]:
        """Render every camera at world ego pose ``(x, y, yaw)`` (yaw in radians, world convention).

        ``outputs``: any of ``"rgb"`` ((H, W, 3) uint8), ``"depth"`` ((H, W) float32 m along the optical
        axis) and ``"semantic"`` ((H, W) uint8 class ids of :data:`~tt_envs.sensors.scene.SEMANTIC_CLASSES`).
        Returns ``{camera id: {output: array}}``.
        """
        want = set(outputs)
        bad = want - set(OUTPUTS)
        if bad:
            raise ValueError(f"outputs: unknown {sorted(bad)}; known: {', '.join(OUTPUTS)}")
        ex, ey, eyaw = (float(v) for v in ego_pose)
        dyn = dynamic if dynamic is not None else DynamicScene()
        look = self.look(weather)
        need_rgb = "rgb" in want
        need_depth = "depth" in want or (need_rgb and not look.neutral)
        need_label = need_rgb or "semantic" in want or ("depth" in want and self._tilted)
        t0 = time.perf_counter()
        solids, elev, states = self._prisms_ego(ex, ey, eyaw, dyn)
        self._tick("scene", t0)
        sun = (weather if weather is not None else self.weather).sun_direction
        for g in self._groups:
            self._render_group(g, ex, ey, eyaw, solids, elev, states, sun, look, need_label, need_depth, need_rgb,
                               "semantic" in want)
        out: dict[str, dict[str, np.ndarray]] = {}
        for t in self._targets:
            g = self._groups[t.group]
            res: dict[str, np.ndarray] = {}
            srcs = {"rgb": g.rgb, "depth": g.dep, "semantic": g.sem}
            if t.warp is None:
                for k in OUTPUTS:
                    if k in want:
                        v = g.view(srcs[k], t.slot)
                        res[k] = np.ascontiguousarray(v) if copy else v
            else:
                # tilted camera: nearest warp of the level virtual camera; ground and sky pixels get their
                # exact depth (a per-pixel constant of the camera), solids the warped depth rescaled to
                # the tilted optical axis
                mp, scale, ground_d = t.warp
                if "rgb" in want:
                    res["rgb"] = cv2.remap(g.view(g.rgb, t.slot), mp, None, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
                if "semantic" in want:
                    res["semantic"] = cv2.remap(g.view(g.sem, t.slot), mp, None, cv2.INTER_NEAREST,
                                                borderMode=cv2.BORDER_REPLICATE)
                if "depth" in want:
                    d = cv2.remap(g.view(g.dep, t.slot), mp, None, cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)
                    lab = cv2.remap(g.view(g.L, t.slot), mp, None, cv2.INTER_NEAREST, borderMode=cv2.BORDER_REPLICATE)
                    d = np.minimum(d * scale, SKY_DEPTH_M)
                    bgm = lab < S.M_SOLID0
                    d[bgm] = ground_d[bgm]
                    res["depth"] = d.astype(np.float32)
            out[t.spec.id] = res
        if self._tilted:
            self._tick("warp", t0)
        return out

    def render_world(self, world, outputs: Iterable[str] = OUTPUTS, weather: WeatherSpec | None = None,
                     copy: bool = False) -> dict[str, dict[str, np.ndarray]]:
        """:meth:`render` at a :class:`~tt_envs.world.World`'s current tick (ego pose, traffic, lights)."""
        e = world.ego
        return self.render((e.x, e.y, e.yaw), DynamicScene.from_world(world, include_ego=self.draw_ego), outputs,
                           weather, copy)

    # -- scene assembly ---------------------------------------------------------------------------
    def _prisms_ego(self, ex: float, ey: float, eyaw: float, dyn: DynamicScene):
        R = self.max_distance
        sb = self._s.box
        near = (np.abs(sb[:, 0] - ex) < R + self._s_reach) & (np.abs(sb[:, 1] - ey) < R + self._s_reach)
        d2 = (sb[:, 0] - ex) ** 2 + (sb[:, 1] - ey) ** 2
        near &= d2 < (R + self._s_reach) ** 2
        parts = [self._s.take(np.nonzero(near)[0])]
        dp = dyn.prisms(include_ego=self.draw_ego)
        if len(dp):
            b = dp.box
            dd = (b[:, 0] - ex) ** 2 + (b[:, 1] - ey) ** 2
            parts.append(dp.take(np.nonzero(dd < (R + dp.reach) ** 2)[0]))
        solids = Prisms.concat(parts)
        eb = self._e.box
        de = (eb[:, 0] - ex) ** 2 + (eb[:, 1] - ey) ** 2
        elev = self._e.take(np.nonzero(de < (R + self._e_reach) ** 2)[0])
        states = None if dyn.approach_states is None else np.asarray(dyn.approach_states, np.int64)
        return solids, elev, states

    @staticmethod
    def _to_ego(p: Prisms, ex: float, ey: float, eyaw: float):
        c, s = math.cos(eyaw), math.sin(eyaw)
        dx, dy = p.box[:, 0] - ex, p.box[:, 1] - ey
        return c * dx + s * dy, -s * dx + c * dy, p.box[:, 2] - eyaw, 0.5 * p.box[:, 3], 0.5 * p.box[:, 4]

    # -- one group --------------------------------------------------------------------------------
    def _render_group(self, g: _Group, ex, ey, eyaw, solids: Prisms, elev: Prisms, states, sun, look: Look,
                      need_label: bool, need_depth: bool, need_rgb: bool, need_sem: bool) -> None:
        H, h0, CW = g.H, g.h0, g.CW
        t0 = time.perf_counter()
        runs = self._ground_runs(g, solids, ex, ey, eyaw, sun)
        t0 = self._tick("runs", t0)
        epix, edep, emat = self._elevated(g, elev, ex, ey, eyaw, states, sun, runs)
        t0 = self._tick("elevated", t0)
        if need_label:
            self._cumsum(g.Dl, g.L, runs.marks_l, 0, False)
            # background: sky above the horizon, the ground texture below it
            if g.Hl:
                st = self.static
                ppm = st.pixels_per_meter
                c, s = math.cos(eyaw), math.sin(eyaw)
                M = np.array([[ppm * c, -ppm * s, ppm * (ex - st.origin_xy[0]) - 0.5],
                              [ppm * s, ppm * c, ppm * (ey - st.origin_xy[1]) - 0.5]])
                cv2.transform(g.ground_ego, M, dst=g.map)
                cv2.remap(self._ground, g.map, None, cv2.INTER_NEAREST, dst=g.bg[h0:],
                          borderMode=cv2.BORDER_CONSTANT, borderValue=S.M_GRASS)
            cv2.compare(g.L, 0, cv2.CMP_EQ, dst=g.mask)
            cv2.copyTo(g.bg, g.mask, g.L)
            if len(epix):
                g.L.reshape(-1)[epix] = emat
            t0 = self._tick("labels", t0)
        if need_depth:
            self._cumsum(g.Dd, g.dep, runs.marks_d, 0, False)
            if g.Hl:
                self._cumsum(g.Dk, g.kr, runs.marks_k, 0, True)
                np.multiply(g.kr, g.gz_lo, out=g.kr)
                np.maximum(g.dep[h0:], g.kr, out=g.dep[h0:])
            if len(epix):
                g.dep.reshape(-1)[epix] = edep
            t0 = self._tick("depth", t0)
        if need_sem:
            cv2.LUT(g.L, self._sem_lut, dst=g.sem)
            t0 = self._tick("semantic", t0)
        if need_rgb:
            self._colour(g, look)
            self._tick("rgb", t0)

    @staticmethod
    def _cumsum(D: np.ndarray, out: np.ndarray, marks, lo: int, ones: bool) -> None:
        """``out = cumsum(D + marks, axis=0)`` (plus 1 everywhere if ``ones``), leaving ``D`` zero again.

        Each mark list is free of duplicate indices, so fancy-index ``+=`` is exact; row-vector adds beat
        ``np.cumsum`` along axis 0 several times over.
        """
        Df = D.reshape(-1)
        try:
            for idx, val in marks:
                Df[idx] += val
            if ones:
                np.add(D[0], 1.0, out=out[0])
            else:
                out[0] = D[0]
            add = np.add
            for i in range(1, D.shape[0]):
                add(out[i - 1], D[i], out=out[i])
        finally:
            for idx, _ in marks:
                Df[idx] = 0

    def _colour(self, g: _Group, look: Look) -> None:
        h0 = g.h0
        if look.neutral:
            cv2.applyColorMap(g.L, look.lut.reshape(256, 1, 3), dst=g.rgb)
            return
        # material x depth bin -> colour: the wet sheen and the fog are folded into one (256, 256) table
        # image, gathered with one nearest-neighbour remap whose map is (depth bin, material)
        cv2.convertScaleAbs(g.dep, dst=g.qbin, alpha=1.0 / look.depth_step)
        cv2.merge([g.qbin, g.L], dst=g.ql8)
        np.copyto(g.ql16, g.ql8)
        cv2.remap(look.depth_table(float(g.z.mean())), g.ql16, None, cv2.INTER_NEAREST, dst=g.rgb)
        if look.headlights > 0.0 and g.Hl and g.has_headlight:
            # the ego's low beams: a fixed gain on the lit ground (and what stands on it), per camera
            r0, r1, c0, c1 = g.headlight_box
            gain = g.headlight_gain_u8(look.headlights)
            roi = g.rgb[h0 + r0:h0 + r1, c0:c1]
            cv2.multiply(roi, gain, dst=roi, scale=1.0 / 64.0)

    # -- ground prisms: visible runs ---------------------------------------------------------------
    def _ground_runs(self, g: _Group, P: Prisms, ex, ey, eyaw, sun) -> "_Runs":
        """Visible runs of the ground-standing prisms (and the sky) in every column of the group."""
        C, H, W, h0, CW = g.C, g.H, g.W, g.h0, g.CW
        N = len(P)
        if N:
            xe, ye, yawe, hl, hw = self._to_ego(P, ex, ey, eyaw)
            n, c, col, X, Y, ct, st = _column_pairs(g, xe, ye, yawe, hl, hw)
        else:
            n = c = col = np.zeros(0, np.int64)
        if len(n):
            a = g.tan_u.reshape(-1)[c * W + col]
            din, dout, hit, face, lat = _slab(a, X, Y, ct, st, hl[n], hw[n])
            k = np.nonzero(hit)[0]
            n, c, col, din, dout, face, lat = n[k], c[k], col[k], din[k], dout[k], face[k], lat[k]
            din = np.maximum(din, NEAR_M)
            zc, f, cy = g.z[c], g.f[c], g.cy[c]
            z1 = P.z1[n]
            fz = f / din
            b = cy + zc * fz
            vft = cy + (zc - z1) * fz
            with np.errstate(divide="ignore"):
                t = np.where(zc > z1, cy + (zc - z1) * f / dout, vft)
            i0 = np.maximum(_rows(t, -1.0, H + 1.0, True), 0)
            i1 = np.minimum(_rows(b, -1.0, H + 1.0, False), H - 1)
            if0 = _rows(vft, -1.0, H + 1.0, True)
        else:
            din = np.zeros(0)
            face = lat = i0 = i1 = if0 = np.zeros(0, np.int64)
        # the sky: one run per column above the horizon, behind everything
        nsky = C * W if h0 else 0
        npr = len(n)
        tot = npr + nsky
        if tot >= (1 << 20):
            raise RuntimeError("camera: too many (prism, column) pairs in one frame")
        cc = np.concatenate([c, g.sky_c[:nsky]])
        colc = np.concatenate([col, g.sky_col[:nsky]])
        mm = np.empty(tot, np.int64)
        mm[:npr] = np.minimum(din * 1000.0, (1 << 20) - 2)
        mm[npr:] = (1 << 20) - 1
        i0c = np.concatenate([i0, np.zeros(nsky, np.int64)])
        i1c = np.concatenate([i1, np.full(nsky, h0 - 1, np.int64)])
        # sort by (camera, column, d_in) in one int64 key: group << 40 | mm << 20 | index
        grp = cc * W + colc
        key = (grp << 40) | (mm << 20) | np.arange(tot)
        key.sort()
        o = key & ((1 << 20) - 1)
        grp = key >> 40
        i0s, i1s = i0c[o], i1c[o]
        # a nearer run hides everything of a farther one below its own top: segmented running minimum
        big = 4 * (H + 2)
        inc = np.minimum.accumulate(i0s - grp * big)
        first = np.empty(tot, bool)
        first[0] = True
        np.not_equal(grp[1:], grp[:-1], out=first[1:])
        Mx = np.empty(tot, np.int64)
        Mx[0] = H
        Mx[1:] = inc[:-1] + grp[1:] * big
        Mx[first] = H
        end = np.minimum(i1s, Mx - 1)
        vis = np.nonzero(i0s <= end)[0]
        o, end, i0s = o[vis], end[vis], i0s[vis]
        sky = o >= npr
        ks = np.nonzero(sky)[0]
        kp = np.nonzero(~sky)[0]
        runs = _Runs()
        # sky runs: depth only (their colour is the background's)
        sk_off = o[ks] - npr
        sky_cam, sky_col, sky_s, sky_e = g.sky_c[sk_off], g.sky_col[sk_off], i0s[ks], end[ks]
        op = o[kp]
        n, c, col, din, face, lat, if0 = n[op], c[op], col[op], din[op], face[op], lat[op], if0[op]
        i0s, end = i0s[kp], end[kp]
        zc, f, cy = g.z[c], g.f[c], g.cy[c]
        base = P.base[n] if N else np.zeros(0, np.int64)
        style = P.style[n] if N else np.zeros(0, np.int64)
        # top runs [i0, min(end, if0 - 1)], front runs [max(i0, if0), end]
        te = np.minimum(end, if0 - 1)
        tk = np.nonzero(i0s <= te)[0]
        fs = np.maximum(i0s, if0)
        fk = np.nonzero(fs <= end)[0]
        levels = _face_levels(P.box[:, 2], sun) if N else np.zeros((0, 4), np.int64)
        top_base = np.where(style == S.STYLE_PED, S.B_PANTS0 + 1, base)
        mat_top = S.solid_material(top_base[tk], S.SHADE_TOP)
        lvl = levels[n[fk], face[fk]]
        mat_front = S.solid_material(base[fk], lvl)
        kr_top = ((zc[tk] - P.z1[n[tk]]) / zc[tk]) if N else np.zeros(0)
        bpar, bs, be, bmat = self._bands(P, n[fk], face[fk], lat[fk], din[fk], lvl, zc[fk], f[fk], cy[fk], fs[fk], end[fk],
                                         style[fk], H)
        # runs for depth look-ups (elevated z-test): top, front, sky
        runs.cam = np.concatenate([c[tk], c[fk], sky_cam])
        runs.col = np.concatenate([col[tk], col[fk], sky_col])
        runs.start = np.concatenate([i0s[tk], fs[fk], sky_s])
        runs.end = np.concatenate([te[tk], end[fk], sky_e])
        runs.din = np.concatenate([np.zeros(len(tk)), din[fk], np.full(len(ks), SKY_DEPTH_M)])
        runs.kr = np.concatenate([kr_top, np.zeros(len(fk)), np.zeros(len(ks))])
        nt, nf = len(tk), len(fk)
        # difference-image marks (flat index into the wide (H, C W) image), duplicate-free per list
        woff = runs.cam * W + runs.col
        s_idx = runs.start * CW + woff
        e_row = runs.end + 1
        ke = np.nonzero(e_row < H)[0]
        nts = nt + nf  # solid runs come first
        mats = np.concatenate([mat_top, mat_front]).astype(np.uint8)
        kes = ke[ke < nts]
        runs.marks_l = [(s_idx[:nts], mats), (e_row[kes] * CW + woff[kes], (-mats[kes].astype(np.int16)).astype(np.uint8))]
        if len(bpar):
            par = nt + bpar  # index of the parent front run in the run arrays
            dv = (bmat.astype(np.int16) - mats[par].astype(np.int16)).astype(np.uint8)
            poff = woff[par]
            runs.marks_l.append((bs * CW + poff, dv))
            kb = np.nonzero(be + 1 < H)[0]
            runs.marks_l.append(((be[kb] + 1) * CW + poff[kb], (-dv[kb].astype(np.int16)).astype(np.uint8)))
        dvals = runs.din.astype(np.float32)
        nz = np.nonzero(dvals != 0.0)[0]
        runs.marks_d = [(s_idx[nz], dvals[nz])]
        kz = ke[dvals[ke] != 0.0]
        runs.marks_d.append(((runs.end[kz] + 1) * CW + woff[kz], -dvals[kz]))
        # top-face factor below the horizon (background 1 = the ground): solid runs reaching below h0
        sk = np.nonzero(runs.end[:nts] >= h0)[0]
        kv = (runs.kr[sk] - 1.0).astype(np.float32)
        ks_row = np.maximum(runs.start[sk], h0) - h0
        runs.marks_k = [(ks_row * CW + woff[sk], kv)]
        ek = np.nonzero(runs.end[sk] + 1 < H)[0]
        runs.marks_k.append(((runs.end[sk][ek] + 1 - h0) * CW + woff[sk][ek], -kv[ek]))
        return runs

    @staticmethod
    def _bands(P: Prisms, n, face, lat, din, lvl, zc, f, cy, fs, fe, style, H):
        """Bands (glass, lamps, clothes, windows) inside front runs: (parent, row start, row end, material).

        Every band is a height interval ``[z_lo, z_hi]`` of its run's front face; all candidates are
        gathered first and clipped to their runs' rows in one vectorized pass.
        """
        sel, zlo, zhi, mat = [], [], [], []

        def add(idx, lo, hi, m):
            if len(idx):
                sel.append(idx)
                zlo.append(np.broadcast_to(lo, idx.shape))
                zhi.append(np.broadcast_to(hi, idx.shape))
                mat.append(np.broadcast_to(np.asarray(m, np.uint8), idx.shape))

        veh = np.nonzero(style <= S.STYLE_TRUCK)[0]
        veh = veh[style[veh] >= S.STYLE_CAR]
        if len(veh):
            sv, fv = style[veh], face[veh]
            # glass: all faces of cars/vans, the front face of trucks
            gl = veh[(sv != S.STYLE_TRUCK) | (fv == 0)]
            add(gl, _BANDS[style[gl], 0, 0], _BANDS[style[gl], 0, 1], S.solid_material(S.B_GLASS, lvl[gl]))
            # head / tail lights near the corners of the front / rear faces
            alat = np.abs(lat[veh]) / np.maximum(0.5 * P.box[n[veh], 4], 1e-6)
            lm = veh[(fv <= 1) & (alat > 0.45) & (alat < 0.93)]
            add(lm, _BANDS[style[lm], 1, 0], _BANDS[style[lm], 1, 1], np.where(face[lm] == 0, S.M_HEADLIGHT, S.M_TAILLIGHT))
        # riders, pedestrians' trousers and faces
        bk = np.nonzero(style == S.STYLE_BIKE)[0]
        add(bk, 0.9, 1.6, S.solid_material(S.B_CLOTHES0 + (S.hash_u32(P.aux[n[bk]], 5) % 8).astype(np.int64), lvl[bk]))
        pd = np.nonzero(style == S.STYLE_PED)[0]
        if len(pd):
            add(pd, 0.0, 0.85, S.solid_material(S.B_PANTS0 + np.clip(P.aux[n[pd]], 0, 2), lvl[pd]))
            add(pd, 1.55, 1.8, S.solid_material(S.B_SKIN, lvl[pd]))
        # building windows: one band per floor (up to the run's visible top) in window bays along the facade
        bd = np.nonzero(style == S.STYLE_BUILDING)[0]
        if len(bd):
            pos = np.mod(lat[bd], BAY_M)
            bd = bd[(pos > WINDOW_BAY[0]) & (pos < WINDOW_BAY[1])]
        if len(bd):
            z1 = P.z1[n[bd]]
            floors = np.floor((z1 - WINDOW_Z[1] - 0.6) / FLOOR_M).astype(np.int64) + 1
            # only the floors whose rows can meet the visible part [fs, fe] of the run
            z_top = zc[bd] - (fs[bd] - 0.5 - cy[bd]) * din[bd] / f[bd]  # height seen at the run's first row
            z_bot = zc[bd] - (fe[bd] + 1.5 - cy[bd]) * din[bd] / f[bd]
            k0 = np.clip(np.floor((z_bot - WINDOW_Z[1]) / FLOOR_M) + 1, 0, None).astype(np.int64)
            k1 = np.minimum(np.floor((z_top - WINDOW_Z[0]) / FLOOR_M).astype(np.int64), floors - 1)
            cnt = np.maximum(k1 - k0 + 1, 0)
            rep = np.repeat(np.arange(len(bd)), cnt)
            k = k0[rep] + (np.arange(int(cnt.sum())) - (np.cumsum(cnt) - cnt)[rep])
            add(bd[rep], k * FLOOR_M + WINDOW_Z[0], k * FLOOR_M + WINDOW_Z[1], S.solid_material(S.B_WINDOW, lvl[bd[rep]]))
        if not sel:
            z = np.zeros(0, np.int64)
            return z, z, z, np.zeros(0, np.uint8)
        sel, zlo, zhi, mat = (np.concatenate(v) for v in (sel, zlo, zhi, mat))
        fz = f[sel] / din[sel]
        r0 = np.maximum(_rows(cy[sel] + (zc[sel] - zhi) * fz, -1.0, H + 1.0, True), fs[sel])
        r1 = np.minimum(_rows(cy[sel] + (zc[sel] - zlo) * fz, -1.0, H + 1.0, False), fe[sel])
        ok = np.nonzero(r0 <= r1)[0]
        return sel[ok], r0[ok], r1[ok], mat[ok]

    # -- elevated prisms ---------------------------------------------------------------------------
    def _elevated(self, g: _Group, P: Prisms, ex, ey, eyaw, states, sun, runs: "_Runs"):
        """Visible pixels of the elevated prisms: (flat wide index, depth, material)."""
        none = (np.zeros(0, np.int64), np.zeros(0, np.float32), np.zeros(0, np.uint8))
        if len(P) == 0:
            return none
        H, W, CW = g.H, g.W, g.CW
        xe, ye, yawe, hl, hw = self._to_ego(P, ex, ey, eyaw)
        n, c, col, X, Y, ct, st = _column_pairs(g, xe, ye, yawe, hl, hw)
        if len(n) == 0:
            return none
        a = g.tan_u.reshape(-1)[c * W + col]
        din, dout, hit, face, lat = _slab(a, X, Y, ct, st, hl[n], hw[n])
        k = np.nonzero(hit)[0]
        n, c, col, din, dout, face = n[k], c[k], col[k], np.maximum(din[k], NEAR_M), dout[k], face[k]
        zc, f, cy = g.z[c], g.f[c], g.cy[c]
        z0, z1 = P.z0[n], P.z1[n]
        smin = np.minimum((zc - z1) / din, (zc - z1) / dout)
        smax = np.maximum((zc - z0) / din, (zc - z0) / dout)
        r0 = np.maximum(_rows(cy + f * smin, -1.0, H + 1.0, True), 0)
        r1 = np.minimum(_rows(cy + f * smax, -1.0, H + 1.0, False), H - 1)
        cnt = np.maximum(r1 - r0 + 1, 0)
        tot = int(cnt.sum())
        if tot == 0:
            return none
        rep = np.repeat(np.arange(len(n)), cnt)
        row = r0[rep] + (np.arange(tot) - (np.cumsum(cnt) - cnt)[rep])
        n, c, col, din, face = n[rep], c[rep], col[rep], din[rep], face[rep]
        zc, f, cy, z0, z1 = zc[rep], f[rep], cy[rep], z0[rep], z1[rep]
        s = (row + 0.5 - cy) / f
        zin = zc - s * din
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.where(zin > z1, (zc - z1) / s, np.where(zin < z0, (zc - z0) / s, din))
        # z-test against the ground prisms / ground / sky
        keep = np.nonzero(d < runs.depth_at(g, c, col, row))[0]
        if len(keep) == 0:
            return none
        n, c, col, row, d, face, zin, z0, z1 = (v[keep] for v in (n, c, col, row, d, face, zin, z0, z1))
        onface = (zin <= z1) & (zin >= z0)
        levels = _face_levels(P.box[:, 2], sun)
        lvl = np.where(onface, levels[n, face], np.where(zin > z1, S.SHADE_TOP, S.SHADE_DARK))
        kind = P.style[n]
        mat = S.solid_material(P.base[n], lvl)
        towards = onface & (face == 1)  # the -e1 face looks at the approaching traffic
        # traffic-light heads: state-labelled face with the lit lamp (top red, middle yellow, bottom green)
        tl = np.nonzero(kind == S.ELEV_TL_HEAD)[0]
        if len(tl):
            app = P.aux[n[tl]]
            st_ = np.full(len(tl), 3, np.int64)
            if states is not None and len(states):
                okk = (app >= 0) & (app < len(states))
                st_[okk] = np.clip(states[app[okk]], 0, 3)
            frac = (zin[tl] - z0[tl]) / np.maximum(z1[tl] - z0[tl], 1e-6)
            lamp = np.where(frac > 2.0 / 3.0, 2, np.where(frac > 1.0 / 3.0, 1, 0))  # 2 red, 1 yellow, 0 green
            face_mat = S.solid_material(S.B_TL_FACE0 + st_, lvl[tl])
            lit = np.array([S.M_TL_LIT_GREEN, S.M_TL_LIT_YELLOW, S.M_TL_LIT_RED, 0], np.uint8)[st_]
            m_tl = np.where((st_ < 3) & (lamp == st_), lit, face_mat)
            mat[tl] = np.where(towards[tl], m_tl, mat[tl])
        sp = np.nonzero((kind == S.ELEV_STOP_PLATE) & towards)[0]
        if len(sp):
            mat[sp] = S.solid_material(S.B_STOP_RED, lvl[sp])
        lp = np.nonzero((kind == S.ELEV_LAMP) & (zin < z0))[0]  # the glowing underside of a street lamp
        if len(lp):
            mat[lp] = S.M_LAMP
        pix = row * CW + c * W + col
        # nearest per pixel
        order = np.lexsort((d, pix))
        pix, d, mat = pix[order], d[order], mat[order]
        firsts = np.ones(len(pix), bool)
        firsts[1:] = pix[1:] != pix[:-1]
        return pix[firsts], d[firsts].astype(np.float32), mat[firsts]


class _Runs:
    """The visible runs of one group (see :meth:`CameraRenderer._ground_runs`)."""

    cam: np.ndarray
    col: np.ndarray
    start: np.ndarray
    end: np.ndarray
    din: np.ndarray
    kr: np.ndarray
    marks_l: list
    marks_d: list
    marks_k: list

    def depth_at(self, g: _Group, cam: np.ndarray, col: np.ndarray, row: np.ndarray) -> np.ndarray:
        """Depth of the ground prisms / ground / sky at pixels (camera slot, column, row)."""
        H = g.H
        key = (self.cam * g.W + self.col) * H + self.start
        order = np.argsort(key, kind="stable")
        ks = key[order]
        q = (cam * g.W + col) * H + row
        pos = np.searchsorted(ks, q, side="right") - 1
        pos_c = np.maximum(pos, 0)
        r = order[pos_c]
        inside = (pos >= 0) & (self.cam[r] == cam) & (self.col[r] == col) & (row <= self.end[r])
        gz = g.gz_rows[cam, row]
        bgd = np.where(row >= g.h0, gz, SKY_DEPTH_M)
        run_d = np.where(row >= g.h0, np.maximum(self.din[r], self.kr[r] * gz), self.din[r])
        return np.where(inside, run_d, bgd)


# --------------------------------------------------------------------------------------------------
# Tilted cameras: level virtual camera + rotation warp
# --------------------------------------------------------------------------------------------------
def _virtual_level(sp: CameraSpec):
    """A level camera at the same place and yaw covering ``sp``'s view, and the warp from it to ``sp``."""
    W, H = sp.width, sp.height
    f = sp.focal
    K = sp.K
    # rays of every target pixel in the target camera frame (x forward, y right, z up)
    u = np.arange(W) + 0.5
    v = np.arange(H) + 0.5
    uu, vv = np.meshgrid(u, v)
    rc = np.stack([np.ones_like(uu), (uu - K[0, 2]) / f, -(vv - K[1, 2]) / f], axis=-1)
    # rotation from the target camera frame to the level frame (same yaw): R_level^T R_target
    Rt = sp.rotation
    Rl = carla_rotation(0.0, 0.0, sp.yaw)
    Rrel = Rl.T @ Rt
    rl = rc @ Rrel.T
    if (rl[..., 0] <= 0.05).any():
        raise ValueError(f"camera {sp.id!r}: pitch/roll too large for the level renderer (a ray points backwards)")
    fl = f
    ul = rl[..., 1] / rl[..., 0] * fl
    vl = -rl[..., 2] / rl[..., 0] * fl
    umin, umax = float(ul.min()), float(ul.max())
    vmin, vmax = float(vl.min()), float(vl.max())
    Wv = int(math.ceil(umax - umin)) + 2
    Hv = int(math.ceil(vmax - vmin)) + 2
    scale = 1.0
    if Wv * Hv > 4 * W * H:  # keep the virtual image bounded: lower its focal length
        scale = math.sqrt(4 * W * H / (Wv * Hv))
        fl = f * scale
        ul, vl = ul * scale, vl * scale
        umin, umax, vmin, vmax = umin * scale, umax * scale, vmin * scale, vmax * scale
        Wv = int(math.ceil(umax - umin)) + 2
        Hv = int(math.ceil(vmax - vmin)) + 2
    cxv, cyv = -umin + 1.0, -vmin + 1.0
    cam = _Cam(sp.x, sp.y, sp.z, sp.yaw, Wv, Hv, fl, cxv, cyv)
    mp = np.stack([ul + cxv - 0.5, vl + cyv - 0.5], axis=-1).astype(np.float32)
    # a point at level depth d on the level ray rl (x = 1) is at target depth d * x_target(rl)/1
    rl_unit = rl / rl[..., :1]
    x_t = rl_unit @ Rrel[:, 0]  # target x of the level ray with unit level x
    # exact depth of the ground (sky where the ray does not come down) for every target pixel
    dz = (rc @ Rt.T)[..., 2]
    with np.errstate(divide="ignore"):
        gd = np.where(dz < 0, -sp.z / dz, SKY_DEPTH_M)
    return cam, (mp, x_t.astype(np.float32), np.minimum(gd, SKY_DEPTH_M).astype(np.float32))
