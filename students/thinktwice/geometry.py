"""BEV geometry of the ThinkTwice student: the grid, lift-splat, projection, ego-motion alignment, pillars.

Everything here is pure PyTorch and vectorised (no per-point loop), so it runs on the CPU and moves to
a GPU unchanged. The conventions are the data's (``tt_data`` / ``tt_envs``), checked numerically
against a real collection by ``tests/students/test_bev_geometry.py``:

* **Ego frame**: x forward, y right, z up, metres, origin on the ground under the ego's centre
  (:mod:`tt_envs.sensors.camera`). **World pose** ``(x, y, yaw)``: x east, y south, yaw clockwise (rad),
  CARLA's frame. Because y points to the right of x, ego → world is ``p + R(yaw) · (x_e, y_e)`` with the
  textbook rotation ``R = [[c, -s], [s, c]]`` (:mod:`tt_envs.geometry`); the stored ``waypoints`` are
  ``R(yaw_t)ᵀ (p_{t+k} − p_t)`` (:func:`tt_data.record.futures_from_poses`), the same map.
  :func:`ego_to_world` / :func:`world_to_ego` are the tensor twins of
  :func:`tt_envs.geometry.ego_to_world` / :func:`~tt_envs.geometry.world_to_ego` (those are float64
  numpy; here the same formula on batched tensors, so it runs on any device inside a model).
* **Cameras** (:data:`tt_data.schema.CAMERAS` order front, left, right, back): ``ego2img @ [x, y, z, 1]
  = [u·d, v·d, d, 1]`` with ``(u, v)`` pixels of the 384 × 192 image (u right, v down; pixel ``(i, j)``
  covers ``u ∈ [j, j+1), v ∈ [i, i+1)``, centre ``(j + ½, i + ½)``) and ``d`` the depth along the
  optical axis, which is what the stored ``depth`` holds (1000 m = sky). :func:`project` returns ``(u /
  W, v / H)`` in [0, 1], the reference-point convention of :mod:`students.thinktwice.deform_attn`.
* **LiDAR**: stored points are in the **sensor frame** (ego axes, origin at the sensor, which sits at
  ego ``(0, 0, 2.5)``, the episode's ``calibration["lidar"]["xyz"]``): a ground return has
  ``z ≈ −2.5``. :class:`PillarEncoder` adds the mounting offset to work in the ego frame.
* **BEV grid** (:class:`BEVGrid`): Roach's view, x ∈ [−8, 30.4] m, y ∈ [−19.2, 19.2] m, forward up:
  row 0 is the far front (x = 30.4), column 0 the far left (y = −19.2), like the teacher's BEV raster
  (:mod:`tt_envs.sensors.bev`), so a student map and a teacher map are indexed the same way. 21 × 21
  cells (1.83 m) by default, the shape of the teacher's conv map 2 (SPEC §9). Note: the teacher's
  map-2 cells are not that tiling of the view: their receptive fields are centred 1.6 m apart on a
  smaller square (x 27.2 … −4.8, y −16.4 … 15.6 for the 96 px teacher);
  :meth:`BEVGrid.from_conv_stack` gives that grid, should the student want its cells to sit exactly
  under the teacher's.
* **Depth bins**: SPEC §9's 80 bins over 1–41 m are 0.5 m wide, edges ``1.0, 1.5, …, 41.0``; a bin
  is represented by its **centre** (``1.25 … 40.75``), so a frustum point sits in the middle of the
  depths it stands for. (BEVDepth / ThinkTwice's code put the frustum at the bin's left edge, ``1.0 …
  40.5``, while assigning the target by the same edges: a 0.25 m bias toward the camera that the
  centre avoids.)

Why each piece exists: lift-splat (:func:`frustum`, :func:`splat_index`, :func:`lift_splat`) is the camera BEV of
SPEC §9; :func:`depth_target` is the label of its depth BCE; :func:`project` places waypoints in the
cameras for the *Look* module; :func:`align_previous` aligns the t − 0.5 s BEV with the current one;
:class:`PillarEncoder` is the LiDAR BEV (pillars instead of SECOND's sparse voxels, see there).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import torch
from torch import Tensor, nn
from torch.nn import functional as F

__all__ = [
    "LIDAR_XYZ",
    "MIN_PROJECT_DEPTH_M",
    "BEVGrid",
    "PillarEncoder",
    "align_previous",
    "depth_bin_edges",
    "depth_bins",
    "depth_target",
    "ego_to_world",
    "frustum",
    "lift_splat",
    "project",
    "splat_index",
    "SplatIndex",
    "world_to_ego",
]

#: LiDAR mounting in the ego frame (SPEC §6; the episodes store it as ``calibration["lidar"]["xyz"]``).
LIDAR_XYZ = (0.0, 0.0, 2.5)
#: :func:`project` calls a point visible only this far in front of the camera (m).
MIN_PROJECT_DEPTH_M = 0.1


# --------------------------------------------------------------------------------------------------
# The grid
# --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BEVGrid:
    """A forward-up BEV grid in the ego frame: row 0 at ``x_max`` (far front), column 0 at ``y_min`` (left).

    Row ``i`` covers ``x ∈ (x_max − (i+1)·cell_x, x_max − i·cell_x]`` and column ``j`` covers ``y ∈
    [y_min + j·cell_y, y_min + (j+1)·cell_y)``; the defaults are Roach's view on the 21 × 21 grid of
    the teacher's conv map 2.
    """

    x_min: float = -8.0
    x_max: float = 30.4
    y_min: float = -19.2
    y_max: float = 19.2
    rows: int = 21
    cols: int = 21

    def __post_init__(self) -> None:
        for k in ("x_min", "x_max", "y_min", "y_max"):
            if not math.isfinite(float(getattr(self, k))):
                raise ValueError(f"BEVGrid.{k}: expected a finite number, got {getattr(self, k)!r}")
        if not (self.x_max > self.x_min and self.y_max > self.y_min):
            raise ValueError(f"BEVGrid: empty extent x [{self.x_min}, {self.x_max}], y [{self.y_min}, {self.y_max}]")
        for k in ("rows", "cols"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError(f"BEVGrid.{k}: expected a positive int, got {v!r}")

    @classmethod
    def from_conv_stack(cls, size_px: int, pixels_per_meter: float, ego_from_bottom_px: int,
                        convs: Sequence[Sequence[int]]) -> BEVGrid:
        """The grid whose cell centres are the receptive-field centres of a valid-conv stack over a BEV raster.

        ``convs`` are ``(channels, kernel, stride)`` rows (:data:`teacher.policy.CPU_CONVS_96` ``[:3]`` for
        the teacher's map 2); the raster follows :mod:`tt_envs.sensors.bev` (pixel centres at integer
        ``(u, v)``, ``u = W/2 + ppm·y``, ``v = H − 1 − ego_from_bottom_px − ppm·x``). Output cell ``m``
        of the stack is centred on input pixel ``offset + jump·m`` (``jump`` = product of the strides,
        ``offset`` = Σ (k − 1)/2 · jump before that conv), so the cells are ``jump / ppm`` metres.
        """
        n, jump, offset = int(size_px), 1, 0.0
        for _, k, s in convs:
            offset += (int(k) - 1) / 2.0 * jump
            jump *= int(s)
            n = (n - int(k)) // int(s) + 1
        if n < 1:
            raise ValueError(f"convs: the stack leaves no cell of a {size_px} px raster")
        ppm, cell = float(pixels_per_meter), jump / float(pixels_per_meter)
        x0 = (size_px - 1 - ego_from_bottom_px - offset) / ppm  # centre of row 0
        y0 = (offset - size_px / 2.0) / ppm  # centre of column 0
        x_max, y_min = x0 + cell / 2.0, y0 - cell / 2.0
        return cls(x_min=x_max - n * cell, x_max=x_max, y_min=y_min, y_max=y_min + n * cell, rows=n, cols=n)

    @property
    def cell_x(self) -> float:
        """Extent of a row along ego x (m)."""
        return (self.x_max - self.x_min) / self.rows

    @property
    def cell_y(self) -> float:
        """Extent of a column along ego y (m)."""
        return (self.y_max - self.y_min) / self.cols

    @property
    def shape(self) -> tuple[int, int]:
        return self.rows, self.cols

    @property
    def cells(self) -> int:
        return self.rows * self.cols

    def cell_of(self, xy: Tensor) -> tuple[Tensor, Tensor, Tensor]:
        """Ego ``(..., 2)`` points -> ``(row, col, inside)``, long, long and bool of shape ``(...)``.

        Outside the grid (or NaN) ``inside`` is False and ``row`` / ``col`` are clamped into the grid,
        so they can index a map safely; only ``inside`` rows mean anything.
        """
        x, y = xy[..., 0], xy[..., 1]
        r = torch.floor((self.x_max - x) / self.cell_x)
        c = torch.floor((y - self.y_min) / self.cell_y)
        inside = (r >= 0) & (r < self.rows) & (c >= 0) & (c < self.cols)
        r = torch.nan_to_num(r, 0.0).clamp(0, self.rows - 1).long()
        c = torch.nan_to_num(c, 0.0).clamp(0, self.cols - 1).long()
        return r, c, inside

    def centres(self, dtype: torch.dtype = torch.float32, device: torch.device | str | None = None) -> Tensor:
        """``(rows, cols, 2)`` ego ``(x, y)`` of every cell centre."""
        i = torch.arange(self.rows, dtype=torch.float64, device=device)
        j = torch.arange(self.cols, dtype=torch.float64, device=device)
        x = self.x_max - (i + 0.5) * self.cell_x
        y = self.y_min + (j + 0.5) * self.cell_y
        return torch.stack(torch.broadcast_tensors(x[:, None], y[None, :]), dim=-1).to(dtype)

    def normalise(self, xy: Tensor) -> Tensor:
        """Ego ``(..., 2)`` -> ``(..., 2)`` grid_sample coordinates (x = column, y = row, align_corners=False).

        −1 / +1 are the outer edges of the grid (``y_min`` / ``y_max`` across, ``x_max`` / ``x_min`` down),
        so a cell centre maps to that cell's pixel centre.
        """
        gx = (xy[..., 1] - self.y_min) / (self.y_max - self.y_min) * 2.0 - 1.0
        gy = (self.x_max - xy[..., 0]) / (self.x_max - self.x_min) * 2.0 - 1.0
        return torch.stack([gx, gy], dim=-1)


# --------------------------------------------------------------------------------------------------
# Frames
# --------------------------------------------------------------------------------------------------
def ego_to_world(xy: Tensor, pose: Tensor) -> Tensor:
    """Ego ``(..., 2)`` points -> world, ``p + R(yaw) · xy`` (``pose`` ``(..., 3)`` broadcasts; see the module doc)."""
    c, s = torch.cos(pose[..., 2]), torch.sin(pose[..., 2])
    x, y = xy[..., 0], xy[..., 1]
    return torch.stack([c * x - s * y + pose[..., 0], s * x + c * y + pose[..., 1]], dim=-1)


def world_to_ego(xy: Tensor, pose: Tensor) -> Tensor:
    """World ``(..., 2)`` points -> the ego frame of ``pose``, ``R(yaw)ᵀ (xy − p)`` (inverse of :func:`ego_to_world`)."""
    c, s = torch.cos(pose[..., 2]), torch.sin(pose[..., 2])
    dx, dy = xy[..., 0] - pose[..., 0], xy[..., 1] - pose[..., 1]
    return torch.stack([c * dx + s * dy, -s * dx + c * dy], dim=-1)


# --------------------------------------------------------------------------------------------------
# Lift-splat
# --------------------------------------------------------------------------------------------------
def frustum(ego2img: Tensor, image_hw: tuple[int, int], feature_hw: tuple[int, int], depths: Tensor,
            dtype: torch.dtype | None = None) -> Tensor:
    """``(C, D, h, w, 3)`` ego point of every (camera, depth bin, feature pixel).

    Feature pixel ``(i, j)`` of an ``h × w`` map over an ``H × W`` image stands for the image point
    ``u = (j + ½)·W/w, v = (i + ½)·H/h`` (its centre); at depth ``d`` (along the optical axis) that is
    ``ego2img⁻¹ @ [u·d, v·d, d, 1]``. Computed in float64, returned in ``dtype`` (default ``depths.dtype``).
    """
    if ego2img.dim() != 3 or tuple(ego2img.shape[1:]) != (4, 4):
        raise ValueError(f"ego2img: expected shape (C, 4, 4), got {tuple(ego2img.shape)}")
    H, W = (int(v) for v in image_hw)
    h, w = (int(v) for v in feature_hw)
    dev = ego2img.device
    d = depths.to(device=dev, dtype=torch.float64)
    v = (torch.arange(h, dtype=torch.float64, device=dev) + 0.5) * (H / h)
    u = (torch.arange(w, dtype=torch.float64, device=dev) + 0.5) * (W / w)
    dd, vv, uu = torch.meshgrid(d, v, u, indexing="ij")  # (D, h, w)
    hom = torch.stack([uu * dd, vv * dd, dd, torch.ones_like(dd)], dim=-1)  # (D, h, w, 4)
    inv = torch.linalg.inv(ego2img.to(torch.float64))  # (C, 4, 4)
    pts = torch.einsum("cij,dhwj->cdhwi", inv, hom)[..., :3]
    return pts.to(dtype or (depths.dtype if depths.is_floating_point() else torch.float32))


@dataclass(frozen=True)
class SplatIndex:
    """The frustum points of one camera rig that land in a grid: for each kept point ``k`` its flat
    (camera, depth bin, pixel) index ``point[k]`` into ``(C, D, h, w)``, its flat (camera, pixel)
    index ``pixel[k]`` into ``(C, h, w)`` and its cell id ``cell[k] = row · cols + col``.

    The index depends only on the calibration and the feature map's size, so a model computes it once
    per rig (:class:`students.thinktwice.encoder.CameraBEV` caches it). Roach's extent keeps about 8 %
    of a 1–41 m frustum; :func:`lift_splat` touches only those points.
    """

    point: Tensor
    pixel: Tensor
    cell: Tensor
    cells: int


def splat_index(points: Tensor, grid: BEVGrid, z_range: tuple[float, float] = (-2.0, 4.0)) -> SplatIndex:
    """The :class:`SplatIndex` of the frustum ``points`` ``(C, D, h, w, 3)`` (:func:`frustum`): the
    points whose ego ``(x, y)`` falls in a cell of ``grid`` and whose ``z`` lies in ``[z_range[0],
    z_range[1])``, in their flat order (so summing them is deterministic)."""
    if points.dim() != 5 or points.shape[-1] != 3:
        raise ValueError(f"splat_index: expected frustum points (C, D, h, w, 3), got {tuple(points.shape)}")
    C, D, h, w = points.shape[:4]
    row, col, inside = grid.cell_of(points[..., :2])
    z = points[..., 2]
    keep = (inside & (z >= z_range[0]) & (z < z_range[1])).reshape(-1).nonzero().squeeze(1)
    pixel = torch.arange(C * h * w, device=points.device).view(C, 1, h, w).expand(C, D, h, w).reshape(-1)
    return SplatIndex(point=keep, pixel=pixel[keep], cell=(row * grid.cols + col).reshape(-1)[keep], cells=grid.cells)


def lift_splat(context: Tensor, depth_logits: Tensor, index: SplatIndex, grid: BEVGrid) -> Tensor:
    """LSS lift and sum pooling -> ``(N, F, rows, cols)``: each kept frustum point adds
    ``softmax(depth_logits over D)[point] · context[pixel]`` to its cell.

    Only the points of ``index`` are lifted (a gather of their depth probabilities and pixel features),
    then summed by one ``index_add`` over cell ids: differentiable in both inputs, deterministic on the
    CPU (CUDA's uses atomics).

    :param context: ``(N, C_cam, F, h, w)`` per-pixel features.
    :param depth_logits: ``(N, C_cam, D, h, w)`` per-pixel depth logits.
    :param index: :func:`splat_index` of the rig's frustum (shared by the batch).
    """
    if context.dim() != 5 or depth_logits.dim() != 5 or context.shape[:2] != depth_logits.shape[:2] \
            or context.shape[3:] != depth_logits.shape[3:]:
        raise ValueError(f"lift_splat: expected context (N, C, F, h, w) and depth_logits (N, C, D, h, w), "
                         f"got {tuple(context.shape)} and {tuple(depth_logits.shape)}")
    if index.cells != grid.cells:
        raise ValueError(f"lift_splat: the index is for {index.cells} cells, the grid has {grid.cells}")
    n, f = context.shape[0], context.shape[2]
    prob = depth_logits.softmax(dim=2).reshape(n, -1)[:, index.point]  # (n, K)
    feat = context.permute(0, 1, 3, 4, 2).reshape(n, -1, f)[:, index.pixel]  # (n, K, F)
    out = feat.new_zeros(n, grid.cells, f).index_add(1, index.cell, prob.unsqueeze(-1) * feat)
    return out.transpose(1, 2).reshape(n, f, grid.rows, grid.cols)


# --------------------------------------------------------------------------------------------------
# Depth supervision
# --------------------------------------------------------------------------------------------------
def depth_bin_edges(d_min: float = 1.0, d_max: float = 41.0, n: int = 80) -> Tensor:
    """``(n + 1,)`` edges of ``n`` equal depth bins over ``[d_min, d_max]`` (1.0, 1.5, …, 41.0 by default)."""
    if not (0.0 <= d_min < d_max) or n < 1:
        raise ValueError(f"depth bins: need 0 <= d_min < d_max and n >= 1, got {d_min}, {d_max}, {n}")
    return torch.linspace(d_min, d_max, n + 1, dtype=torch.float64).float()


def depth_bins(d_min: float = 1.0, d_max: float = 41.0, n: int = 80) -> Tensor:
    """``(n,)`` bin **centres** (1.25, 1.75, …, 40.75 by default; bin k is ``[d_min + k·Δ, d_min + (k+1)·Δ)``)."""
    if not (0.0 <= d_min < d_max) or n < 1:
        raise ValueError(f"depth bins: need 0 <= d_min < d_max and n >= 1, got {d_min}, {d_max}, {n}")
    e = torch.linspace(d_min, d_max, n + 1, dtype=torch.float64)
    return (0.5 * (e[:-1] + e[1:])).float()


def _edges_from_centres(bins: Tensor) -> Tensor:
    c = bins.to(torch.float64).reshape(-1)
    if c.numel() < 2:
        raise ValueError("depth bins: need at least two bin centres")
    mid = 0.5 * (c[1:] + c[:-1])
    return torch.cat([c[:1] - (mid[:1] - c[:1]), mid, c[-1:] + (c[-1:] - mid[-1:])])


def depth_target(depth: Tensor, bins: Tensor) -> tuple[Tensor, Tensor]:
    """Depth labels for the BCE of the depth head: ``(one_hot (N, C, D, h, w) float, valid (N, C, h, w) bool)``.

    A pixel of depth ``d`` (m) is one-hot at the bin whose edges hold it (edges halfway between the
    ``bins`` centres, the outer ones as far out again: the :func:`depth_bin_edges`); the sky (1000 m),
    anything outside ``[first edge, last edge)`` and non-finite depths are invalid (all-zero one-hot).
    """
    if depth.dim() != 4:
        raise ValueError(f"depth: expected shape (N, C, h, w), got {tuple(depth.shape)}")
    edges = _edges_from_centres(bins).to(depth.device)
    d = depth.to(torch.float64)
    valid = torch.isfinite(d) & (d >= edges[0]) & (d < edges[-1])
    k = (torch.bucketize(d.nan_to_num(0.0), edges, right=True) - 1).clamp(0, bins.numel() - 1)
    one_hot = F.one_hot(k, bins.numel()).permute(0, 1, 4, 2, 3).float() * valid.unsqueeze(2).float()
    return one_hot, valid


# --------------------------------------------------------------------------------------------------
# Projection
# --------------------------------------------------------------------------------------------------
def project(points: Tensor, ego2img: Tensor, image_hw: tuple[int, int]) -> tuple[Tensor, Tensor]:
    """Ego points ``(N, Q, 3)`` -> ``(uv_norm (N, C, Q, 2), valid (N, C, Q))`` in each camera.

    ``uv_norm = (u / W, v / H)``: [0, 1] over the image, x along the width (pixel ``(i, j)`` has its
    centre at ``((j + ½)/W, (i + ½)/H)``, :mod:`~students.thinktwice.deform_attn`'s convention). ``valid``:
    depth > :data:`MIN_PROJECT_DEPTH_M` and ``uv_norm`` in ``[0, 1)²``. Where ``valid`` is False the
    coordinates are finite but meaningless.

    :param ego2img: ``(C, 4, 4)`` shared by the batch, or ``(N, C, 4, 4)``.
    """
    if points.dim() != 3 or points.shape[-1] != 3:
        raise ValueError(f"points: expected shape (N, Q, 3), got {tuple(points.shape)}")
    m = ego2img.to(device=points.device, dtype=points.dtype)
    if m.dim() == 3:
        m = m.unsqueeze(0).expand(points.shape[0], -1, -1, -1)
    if m.dim() != 4 or tuple(m.shape[2:]) != (4, 4) or m.shape[0] != points.shape[0]:
        raise ValueError(f"ego2img: expected (C, 4, 4) or (N, C, 4, 4) with N = {points.shape[0]}, got {tuple(ego2img.shape)}")
    H, W = (float(v) for v in image_hw)
    res = torch.einsum("ncij,nqj->ncqi", m[..., :3, :3], points) + m[:, :, None, :3, 3]  # (N, C, Q, 3)
    d = res[..., 2]
    front = d > MIN_PROJECT_DEPTH_M
    uv = res[..., :2] / torch.where(front, d, torch.full_like(d, MIN_PROJECT_DEPTH_M)).unsqueeze(-1)
    uv = uv / uv.new_tensor([W, H])
    valid = front & (uv[..., 0] >= 0) & (uv[..., 0] < 1) & (uv[..., 1] >= 0) & (uv[..., 1] < 1)
    return uv, valid


# --------------------------------------------------------------------------------------------------
# Ego-motion alignment
# --------------------------------------------------------------------------------------------------
def align_previous(bev_prev: Tensor, pose_prev: Tensor, pose_now: Tensor, grid: BEVGrid) -> Tensor:
    """Warp the previous frame's BEV ``(N, F, rows, cols)`` into the current ego frame.

    Output cell ``(i, j)`` samples ``bev_prev`` (bilinear, zeros outside) at the previous-frame ego
    position of the world point under the current cell centre, so a static object lands on the cell it
    occupies now. Poses are world ``(x, y, yaw)`` ``(N, 3)``; the relative motion is computed in float64
    (world coordinates are hundreds of metres).
    """
    n = bev_prev.shape[0]
    if bev_prev.dim() != 4 or tuple(bev_prev.shape[2:]) != grid.shape:
        raise ValueError(f"bev_prev: expected (N, F, {grid.rows}, {grid.cols}), got {tuple(bev_prev.shape)}")
    if tuple(pose_prev.shape) != (n, 3) or tuple(pose_now.shape) != (n, 3):
        raise ValueError(f"poses: expected (N, 3) with N = {n}, got {tuple(pose_prev.shape)} and {tuple(pose_now.shape)}")
    c = grid.centres(torch.float64, bev_prev.device)[None]  # (1, R, C, 2)
    pn = pose_now.to(device=bev_prev.device, dtype=torch.float64)[:, None, None, :]
    pp = pose_prev.to(device=bev_prev.device, dtype=torch.float64)[:, None, None, :]
    xy_prev = world_to_ego(ego_to_world(c, pn), pp)  # (N, R, C, 2)
    g = grid.normalise(xy_prev).to(bev_prev.dtype)
    return F.grid_sample(bev_prev, g, mode="bilinear", padding_mode="zeros", align_corners=False)


# --------------------------------------------------------------------------------------------------
# LiDAR BEV
# --------------------------------------------------------------------------------------------------
class PillarEncoder(nn.Module):
    """PointPillars-style LiDAR BEV on a :class:`BEVGrid`: per-point MLP, max over each cell's points.

    Departure from the paper: ThinkTwice voxelises the LiDAR and runs SECOND (sparse 3-D convolutions,
    spconv's CUDA kernels). SPEC §9 allows any point-BEV encoder that lands on the same grid; pillars
    need no sparse-conv library (spconv is not available and must not be used), cost one small linear
    layer per point on the CPU, and the fusion convs after the BEV do the spatial mixing SECOND's
    middle layers would.

    Per valid point, in the ego frame (the stored points are sensor-frame; ``lidar_xyz`` is added):
    ``[x, y, z, intensity, x − x_cell, y − y_cell]`` → Linear → LayerNorm → ReLU, then the channel-wise
    max over the points of each cell (``scatter_reduce("amax")`` onto zeros, so an empty cell is 0).
    Padding rows (index ≥ ``counts``), points outside the grid and points with ego ``z`` outside
    ``[z_range[0], z_range[1])`` are ignored.
    """

    IN_FEATURES = 6

    def __init__(self, grid: BEVGrid, channels: int = 32, z_range: tuple[float, float] = (-3.0, 3.0),
                 lidar_xyz: Sequence[float] = LIDAR_XYZ) -> None:
        super().__init__()
        self.grid = grid
        self.channels = int(channels)
        self.z_range = (float(z_range[0]), float(z_range[1]))
        self.register_buffer("lidar_xyz", torch.tensor([float(v) for v in lidar_xyz], dtype=torch.float32), persistent=False)
        self.register_buffer("cell_centres", grid.centres().reshape(-1, 2), persistent=False)
        self.linear = nn.Linear(self.IN_FEATURES, self.channels)
        self.norm = nn.LayerNorm(self.channels)

    def forward(self, points: Tensor, counts: Tensor) -> Tensor:
        """``points`` (N, P, 4) sensor-frame ``[x, y, z, intensity]``, ``counts`` (N,) -> (N, channels, rows, cols)."""
        if points.dim() != 3 or points.shape[-1] != 4:
            raise ValueError(f"points: expected shape (N, P, 4), got {tuple(points.shape)}")
        n, p, _ = points.shape
        g = self.grid
        xyz = points[..., :3] + self.lidar_xyz.to(points.dtype)
        row, col, inside = g.cell_of(xyz[..., :2])
        z = xyz[..., 2]
        real = torch.arange(p, device=points.device)[None, :] < counts.to(points.device).reshape(n, 1)
        valid = real & inside & (z >= self.z_range[0]) & (z < self.z_range[1])
        cell = row * g.cols + col
        offset = xyz[..., :2] - self.cell_centres.to(points.dtype)[cell]
        x = torch.cat([xyz, points[..., 3:4], offset], dim=-1)
        h = torch.relu(self.norm(self.linear(x)))  # (N, P, channels), >= 0
        bins = g.cells + 1  # the last bin of each sample collects the ignored points
        ids = torch.where(valid, cell, torch.full_like(cell, g.cells)) + torch.arange(n, device=points.device)[:, None] * bins
        out = h.new_zeros(n * bins, self.channels).scatter_reduce(
            0, ids.reshape(-1, 1).expand(-1, self.channels), h.reshape(-1, self.channels), reduce="amax", include_self=True)
        return out.view(n, bins, self.channels)[:, : g.cells].transpose(1, 2).reshape(n, self.channels, g.rows, g.cols)
