"""Multi-scale deformable attention (Zhu et al., *Deformable DETR*, ICLR 2021), in pure PyTorch.

Each query attends to a handful of points (``P`` per head and per level) around a reference location
on every level of a feature pyramid, instead of to every pixel: a linear layer of the query predicts
where to look (offsets from the reference) and how much each point counts (weights softmaxed over
levels x points), and the output is the weighted sum of the bilinearly sampled features. ThinkTwice's
*Look* module uses it to gather the camera features around each coarse waypoint projected into the
image, so the refinement decoder sees the scene where the plan actually goes.

Why pure PyTorch: the reference implementations (Deformable DETR's ``MSDeformAttn`` op, mmcv's
``MultiScaleDeformableAttention``) need a compiled CUDA kernel, while this project must train on CPU
and move to GPU unchanged. One :func:`torch.nn.functional.grid_sample` call per level computes the same
thing on any device; :func:`naive_multi_scale_deformable_attention` is the loop-by-loop definition
that the tests hold it to.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch
from torch import nn
from torch.nn import functional as F

from students.common import Conv2d

__all__ = ["multi_scale_deformable_attention", "naive_multi_scale_deformable_attention", "MSDeformAttn"]


def _check_core_inputs(values: Sequence[torch.Tensor], sampling_locations: torch.Tensor, attention_weights: torch.Tensor) -> tuple[int, ...]:
    """Shapes of the core op, checked up front: a mismatch inside grid_sample gives an unreadable error."""
    if len(values) == 0:
        raise ValueError("values: expected at least one level, got an empty list")
    for lvl, value in enumerate(values):
        if value.dim() != 5:
            raise ValueError(f"values[{lvl}]: expected shape (N, M, D, H, W), got {tuple(value.shape)}")
    n, m, d = values[0].shape[:3]
    for lvl, value in enumerate(values):
        if tuple(value.shape[:3]) != (n, m, d):
            raise ValueError(f"values[{lvl}]: expected leading dims (N, M, D) = {(n, m, d)} as values[0], got {tuple(value.shape)}")
    n_levels = len(values)
    if sampling_locations.dim() != 6 or sampling_locations.shape[0] != n or sampling_locations.shape[2] != m \
            or sampling_locations.shape[3] != n_levels or sampling_locations.shape[5] != 2:
        raise ValueError(f"sampling_locations: expected shape (N, Q, M, L, P, 2) with N={n}, M={m}, L={n_levels}, "
                         f"got {tuple(sampling_locations.shape)}")
    if tuple(attention_weights.shape) != tuple(sampling_locations.shape[:5]):
        raise ValueError(f"attention_weights: expected shape (N, Q, M, L, P) = {tuple(sampling_locations.shape[:5])}, "
                         f"got {tuple(attention_weights.shape)}")
    q, p = sampling_locations.shape[1], sampling_locations.shape[4]
    return n, q, m, d, n_levels, p


def multi_scale_deformable_attention(values: Sequence[torch.Tensor], sampling_locations: torch.Tensor,
                                     attention_weights: torch.Tensor) -> torch.Tensor:
    """Weighted sum of bilinear samples over levels and points, per query and head.

    :param values: one tensor per level ``l``, (N, M, D, H_l, W_l): M heads of D channels each.
    :param sampling_locations: (N, Q, M, L, P, 2), (x, y) in [0, 1] over each level's map (x along the
        width); pixel ``(i, j)`` has its centre at ``((j + 0.5) / W, (i + 0.5) / H)`` and the map is
        zero outside, as ``grid_sample(..., align_corners=False, padding_mode="zeros")``.
    :param attention_weights: (N, Q, M, L, P), already normalised by the caller (the op only sums).
    :return: (N, Q, M * D), the heads concatenated as the output projection expects them.
    """
    n, q, m, d, _, p = _check_core_inputs(values, sampling_locations, attention_weights)
    # grid_sample works on (batch, channels, H, W): fold the heads into the batch so one call per level
    # samples every (query, point) pair of every head at once.
    grids = 2.0 * sampling_locations - 1.0  # grid_sample's [-1, 1] coordinates
    out = values[0].new_zeros(n * m, d, q)
    for lvl, value in enumerate(values):
        h, w = value.shape[-2:]
        grid = grids[:, :, :, lvl].permute(0, 2, 1, 3, 4).reshape(n * m, q, p, 2)
        sampled = F.grid_sample(value.reshape(n * m, d, h, w), grid, mode="bilinear", padding_mode="zeros",
                                align_corners=False)  # (N * M, D, Q, P)
        weight = attention_weights[:, :, :, lvl].permute(0, 2, 1, 3).reshape(n * m, 1, q, p)
        out = out + (sampled * weight).sum(dim=-1)
    return out.view(n, m, d, q).permute(0, 3, 1, 2).reshape(n, q, m * d)


def _bilinear(image: torch.Tensor, x: torch.Tensor, y: torch.Tensor) -> torch.Tensor:
    """Bilinear sample of a (D, H, W) map at normalised (x, y); corners outside the map count as zero."""
    h, w = image.shape[-2:]
    x_pix = x * w - 0.5  # align_corners=False: pixel j spans [j, j + 1) and is sampled at its centre
    y_pix = y * h - 0.5
    x0, y0 = math.floor(float(x_pix)), math.floor(float(y_pix))
    fx, fy = x_pix - x0, y_pix - y0
    result = image.new_zeros(image.shape[0])
    for yi, wy in ((y0, 1 - fy), (y0 + 1, fy)):
        for xi, wx in ((x0, 1 - fx), (x0 + 1, fx)):
            if 0 <= yi < h and 0 <= xi < w:
                result = result + wy * wx * image[:, yi, xi]
    return result


def naive_multi_scale_deformable_attention(values: Sequence[torch.Tensor], sampling_locations: torch.Tensor,
                                           attention_weights: torch.Tensor) -> torch.Tensor:
    """The definition of :func:`multi_scale_deformable_attention`, one sample at a time (a test reference).

    Written without grid_sample so that the vectorised op is checked against the formula rather than
    against itself; slow (Python loops over n, q, m, l, p), so keep it to tiny inputs.
    """
    n, q, m, d, n_levels, p = _check_core_inputs(values, sampling_locations, attention_weights)
    rows = []
    for ni in range(n):
        for qi in range(q):
            for mi in range(m):
                acc = values[0].new_zeros(d)
                for li in range(n_levels):
                    for pi in range(p):
                        x, y = sampling_locations[ni, qi, mi, li, pi]
                        acc = acc + attention_weights[ni, qi, mi, li, pi] * _bilinear(values[li][ni, mi], x, y)
                rows.append(acc)
    return torch.stack(rows).view(n, q, m * d)


class MSDeformAttn(nn.Module):
    """Deformable DETR's multi-scale deformable attention layer, with one value projection per level.

    The levels may come from different cameras or backbone stages with their own statistics, hence a
    1x1 convolution per level rather than one shared linear layer.

    :param embed_dim: size E of the queries and of the output; split into ``heads`` heads of
        ``D = embed_dim // heads`` channels.
    :param value_dim: channels of the feature maps.
    :param heads: attention heads M.
    :param levels: feature levels L (one reference point and one map per level).
    :param points: sampling points P per head and level.
    """

    def __init__(self, embed_dim: int, value_dim: int, heads: int = 8, levels: int = 4, points: int = 8) -> None:
        super().__init__()
        for name, val in (("embed_dim", embed_dim), ("value_dim", value_dim), ("heads", heads), ("levels", levels), ("points", points)):
            if val < 1:
                raise ValueError(f"{name}: must be positive, got {val}")
        if embed_dim % heads != 0:
            raise ValueError(f"embed_dim: must be divisible by heads, got embed_dim={embed_dim}, heads={heads}")
        self.embed_dim = embed_dim
        self.value_dim = value_dim
        self.heads = heads
        self.levels = levels
        self.points = points
        self.head_dim = embed_dim // heads

        self.sampling_offsets = nn.Linear(embed_dim, heads * levels * points * 2)
        self.attention_weights = nn.Linear(embed_dim, heads * levels * points)
        self.value_proj = nn.ModuleList(Conv2d(value_dim, heads * self.head_dim, kernel_size=1) for _ in range(levels))
        self.output_proj = nn.Linear(heads * self.head_dim, embed_dim)
        self.reset_parameters()

    def reset_parameters(self) -> None:
        """Deformable DETR's initialisation: the layer starts as a fixed, uniform look around the reference.

        Offsets ignore the query at first (zero weights) and fan out from the reference, one direction per
        head (evenly spaced angles, pushed onto the unit square as Deformable DETR does), point ``p`` at
        distance ``p + 1`` pixels of its level; the weights start uniform over levels x points.
        """
        nn.init.zeros_(self.sampling_offsets.weight)
        thetas = torch.arange(self.heads, dtype=torch.float64) * (2.0 * math.pi / self.heads)
        directions = torch.stack([thetas.cos(), thetas.sin()], dim=-1)
        directions = directions / directions.abs().max(dim=-1, keepdim=True).values
        scale = torch.arange(1, self.points + 1, dtype=torch.float64).view(1, 1, self.points, 1)
        grid = directions.view(self.heads, 1, 1, 2) * scale  # (M, 1, P, 2)
        grid = grid.expand(self.heads, self.levels, self.points, 2)
        with torch.no_grad():
            self.sampling_offsets.bias.copy_(grid.reshape(-1).to(self.sampling_offsets.bias.dtype))
        nn.init.zeros_(self.attention_weights.weight)
        nn.init.zeros_(self.attention_weights.bias)
        for proj in self.value_proj:
            nn.init.xavier_uniform_(proj.weight)
            nn.init.zeros_(proj.bias)
        nn.init.xavier_uniform_(self.output_proj.weight)
        nn.init.zeros_(self.output_proj.bias)

    def _check_query(self, query: torch.Tensor, reference_points: torch.Tensor) -> None:
        if query.dim() != 3 or query.shape[-1] != self.embed_dim:
            raise ValueError(f"query: expected shape (N, Q, {self.embed_dim}), got {tuple(query.shape)}")
        n, q = query.shape[:2]
        if tuple(reference_points.shape) != (n, q, self.levels, 2):
            raise ValueError(f"reference_points: expected shape (N, Q, L, 2) = {(n, q, self.levels, 2)}, "
                             f"got {tuple(reference_points.shape)}")

    def sampling_locations(self, query: torch.Tensor, reference_points: torch.Tensor,
                           level_shapes: Sequence[tuple[int, int]]) -> torch.Tensor:
        """Where each head looks: (N, Q, M, L, P, 2), normalised (x, y) over each level's map.

        Offsets are in pixels of their level (location = reference + offset / (W_l, H_l)), so one
        predicted offset covers the same part of the scene's pixels whatever the level's resolution.

        :param level_shapes: (H_l, W_l) of each level's map.
        """
        self._check_query(query, reference_points)
        if len(level_shapes) != self.levels:
            raise ValueError(f"level_shapes: expected {self.levels} (H, W) pairs, got {len(level_shapes)}")
        n, q = query.shape[:2]
        offsets = self.sampling_offsets(query).view(n, q, self.heads, self.levels, self.points, 2)
        normaliser = torch.tensor([[w, h] for h, w in level_shapes], dtype=offsets.dtype, device=offsets.device)
        return reference_points[:, :, None, :, None, :] + offsets / normaliser[None, None, None, :, None, :]

    def forward(self, query: torch.Tensor, reference_points: torch.Tensor, maps: Sequence[torch.Tensor],
                valid: torch.Tensor | None = None) -> torch.Tensor:
        """Attend from each query to its own sampled points on every level.

        :param query: (N, Q, E).
        :param reference_points: (N, Q, L, 2), normalised (x, y) in [0, 1], one per level (a waypoint
            projects to different pixels in different cameras).
        :param maps: L feature maps (N, value_dim, H_l, W_l).
        :param valid: optional bool (N, Q); False rows come out exactly zero, so a query whose reference
            is not seen (e.g. a waypoint behind the camera) adds nothing to a residual stream.
        :return: (N, Q, E).
        """
        self._check_query(query, reference_points)
        n, q = query.shape[:2]
        if len(maps) != self.levels:
            raise ValueError(f"maps: expected {self.levels} feature maps, got {len(maps)}")
        for lvl, fmap in enumerate(maps):
            if fmap.dim() != 4 or fmap.shape[0] != n or fmap.shape[1] != self.value_dim:
                raise ValueError(f"maps[{lvl}]: expected shape (N, value_dim, H, W) with N={n}, value_dim={self.value_dim}, "
                                 f"got {tuple(fmap.shape)}")
        if valid is not None and (valid.dtype != torch.bool or tuple(valid.shape) != (n, q)):
            raise ValueError(f"valid: expected a bool tensor of shape (N, Q) = {(n, q)}, "
                             f"got {valid.dtype} {tuple(valid.shape)}")

        level_shapes = [(int(fmap.shape[-2]), int(fmap.shape[-1])) for fmap in maps]
        locations = self.sampling_locations(query, reference_points, level_shapes)
        logits = self.attention_weights(query).view(n, q, self.heads, self.levels * self.points)
        weights = logits.softmax(dim=-1).view(n, q, self.heads, self.levels, self.points)
        values = [proj(fmap).view(n, self.heads, self.head_dim, h, w)
                  for proj, fmap, (h, w) in zip(self.value_proj, maps, level_shapes)]
        out = self.output_proj(multi_scale_deformable_attention(values, locations, weights))
        if valid is not None:
            # where(), not a multiplication: a non-finite value in a masked row must not leak through as NaN
            out = torch.where(valid[..., None], out, torch.zeros_like(out))
        return out
