"""Planar geometry in the world frame, vectorized over actors.

Frames (see ``tt_envs.constants``): the world frame is CARLA's, x east, y south, yaw in radians with
``yaw = atan2(dy, dx)``, i.e. positive clockwise seen from above. Because y points to the *right* of x,
the ordinary rotation matrix ``[[c, -s], [s, c]]`` maps the ego frame (x forward, y right) onto the world
frame with no sign flips: the forward unit vector of a heading ``yaw`` is ``(cos yaw, sin yaw)`` and its
right unit vector is ``(-sin yaw, cos yaw)``. :func:`world_to_ego` / :func:`ego_to_world` are the one
conversion boundary between the two frames.

Oriented boxes are rows ``[x, y, yaw, length, width]``: centre, heading, *full* extent along the
heading and *full* extent across it. Everything here is called every tick over all actors, so every
function is a handful of broadcast numpy operations with no per-element Python loops.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_TWO_PI = 2.0 * np.pi

__all__ = [
    "BOX_FIELDS",
    "rotation",
    "forward_vector",
    "right_vector",
    "wrap_angle",
    "world_to_ego",
    "ego_to_world",
    "box_corners",
    "boxes_overlap",
    "boxes_overlap_pairs",
    "boxes_overlap_cross",
    "pairwise_overlap_matrix",
    "points_in_boxes",
    "signed_side",
    "segments_intersect",
    "point_segment_distance",
]

#: Column order of an oriented-box row.
BOX_FIELDS = ("x", "y", "yaw", "length", "width")


# --------------------------------------------------------------------------------------------------
# Rotations and frames
# --------------------------------------------------------------------------------------------------
def rotation(yaw: ArrayLike) -> FloatArray:
    """Rotation matrices ``R(yaw)`` of shape ``yaw.shape + (2, 2)`` taking ego vectors to world vectors.

    ``R @ [1, 0]`` is the forward vector and ``R @ [0, 1]`` the right vector; with CARLA's y-south
    world frame this is the textbook matrix ``[[cos, -sin], [sin, cos]]``.
    """
    yaw = np.asarray(yaw, dtype=np.float64)
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([np.stack([c, -s], axis=-1), np.stack([s, c], axis=-1)], axis=-2)


def forward_vector(yaw: ArrayLike) -> FloatArray:
    """Unit forward vectors ``(cos yaw, sin yaw)``, shape ``yaw.shape + (2,)``."""
    yaw = np.asarray(yaw, dtype=np.float64)
    return np.stack([np.cos(yaw), np.sin(yaw)], axis=-1)


def right_vector(yaw: ArrayLike) -> FloatArray:
    """Unit right vectors ``(-sin yaw, cos yaw)`` (ego +y), shape ``yaw.shape + (2,)``."""
    yaw = np.asarray(yaw, dtype=np.float64)
    return np.stack([-np.sin(yaw), np.cos(yaw)], axis=-1)


def wrap_angle(angle: ArrayLike) -> FloatArray:
    """Wrap angles to ``[-pi, pi)``.

    ``np.mod`` can round a tiny negative input up to exactly ``2 pi``, which would give ``+pi``; that
    case is folded back so the half-open interval holds exactly.
    """
    a = np.asarray(angle, dtype=np.float64)
    out = np.mod(a + np.pi, _TWO_PI) - np.pi
    return np.where(out >= np.pi, out - _TWO_PI, out)


def world_to_ego(points: ArrayLike, ego_xy: ArrayLike, ego_yaw: ArrayLike) -> FloatArray:
    """Express world points ``(..., 2)`` in the ego frame (x forward, y right) of a pose.

    ``p_ego = R(yaw)^T (p_world - ego_xy)``. ``ego_xy`` / ``ego_yaw`` broadcast against the leading
    dimensions of ``points`` (one pose for all points, or one pose per point).
    """
    p = np.asarray(points, dtype=np.float64)
    o = np.asarray(ego_xy, dtype=np.float64)
    yaw = np.asarray(ego_yaw, dtype=np.float64)
    c, s = np.cos(yaw), np.sin(yaw)
    dx = p[..., 0] - o[..., 0]
    dy = p[..., 1] - o[..., 1]
    return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=-1)


def ego_to_world(points: ArrayLike, ego_xy: ArrayLike, ego_yaw: ArrayLike) -> FloatArray:
    """Inverse of :func:`world_to_ego`: ``p_world = R(yaw) p_ego + ego_xy``."""
    p = np.asarray(points, dtype=np.float64)
    o = np.asarray(ego_xy, dtype=np.float64)
    yaw = np.asarray(ego_yaw, dtype=np.float64)
    c, s = np.cos(yaw), np.sin(yaw)
    px, py = p[..., 0], p[..., 1]
    return np.stack([c * px - s * py + o[..., 0], s * px + c * py + o[..., 1]], axis=-1)


# --------------------------------------------------------------------------------------------------
# Oriented boxes
# --------------------------------------------------------------------------------------------------
# Corner offsets in the box frame, in units of (half-length, half-width):
# front-left, front-right, rear-right, rear-left ("right" = box +y).
_CORNER_SIGNS = np.array([[1.0, -1.0], [1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0]])


def box_corners(
    x: ArrayLike, y: ArrayLike, yaw: ArrayLike, length: ArrayLike, width: ArrayLike
) -> FloatArray:
    """Corners ``(N, 4, 2)`` of oriented boxes: front-left, front-right, rear-right, rear-left.

    "Right" is the box's +y (the ego-frame convention). In world coordinates this order has a
    positive shoelace area, i.e. it runs clockwise seen from above in CARLA's y-south frame; any
    consumer (polygon fill, SAT) can rely on this fixed order. Scalars give ``N = 1``.
    """
    x, y, yaw, length, width = np.broadcast_arrays(
        *(np.atleast_1d(np.asarray(v, dtype=np.float64)) for v in (x, y, yaw, length, width))
    )
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    lx = _CORNER_SIGNS[None, :, 0] * (0.5 * length)[:, None]  # (N,4) box-frame x
    ly = _CORNER_SIGNS[None, :, 1] * (0.5 * width)[:, None]  # (N,4) box-frame y
    wx = x[:, None] + c * lx - s * ly
    wy = y[:, None] + s * lx + c * ly
    return np.stack([wx, wy], axis=-1)


def _as_boxes(boxes: ArrayLike) -> FloatArray:
    b = np.asarray(boxes, dtype=np.float64)
    if b.shape[-1] != 5:
        raise ValueError(f"boxes: last dimension must be 5 ([x, y, yaw, length, width]), got {b.shape}")
    return b


def _sat_overlap(a: FloatArray, b: FloatArray) -> BoolArray:
    """Separating-axis overlap of oriented boxes ``a[..., 5]`` and ``b[..., 5]`` (broadcast).

    For two rectangles the only candidate separating axes are the two edge normals of each. Along an
    axis ``u`` a box with unit axes ``(f, r)`` and half-extents ``(hl, hw)`` projects to an interval
    of radius ``hl |f.u| + hw |r.u|`` around its centre, so the boxes are separated on ``u`` iff
    ``|d.u| > r_a + r_b`` with ``d`` the centre offset. Touching boxes (equality) count as
    overlapping; rounding at exactly-touching configurations can go either way.
    """
    ca, sa = np.cos(a[..., 2]), np.sin(a[..., 2])
    cb, sb = np.cos(b[..., 2]), np.sin(b[..., 2])
    hla, hwa = 0.5 * a[..., 3], 0.5 * a[..., 4]
    hlb, hwb = 0.5 * b[..., 3], 0.5 * b[..., 4]
    dx = b[..., 0] - a[..., 0]
    dy = b[..., 1] - a[..., 1]

    # Axes fa=(ca,sa), ra=(-sa,ca), fb, rb. With d = yaw_b - yaw_a:
    # fa.fb = ra.rb = cos d and ra.fb = -(fa.rb) = sin d, so only |cos d| and |sin d| are needed.
    abs_c = np.abs(ca * cb + sa * sb)
    abs_s = np.abs(ca * sb - sa * cb)

    # Axes of a.
    d_fa = np.abs(dx * ca + dy * sa)
    d_ra = np.abs(-dx * sa + dy * ca)
    sep = d_fa > hla + hlb * abs_c + hwb * abs_s
    sep |= d_ra > hwa + hlb * abs_s + hwb * abs_c
    # Axes of b.
    d_fb = np.abs(dx * cb + dy * sb)
    d_rb = np.abs(-dx * sb + dy * cb)
    sep |= d_fb > hlb + hla * abs_c + hwa * abs_s
    sep |= d_rb > hwb + hla * abs_s + hwa * abs_c
    return ~sep


def boxes_overlap(box_a: ArrayLike, boxes_b: ArrayLike) -> BoolArray:
    """Exact overlap of one oriented box ``(5,)`` against ``M`` boxes ``(M, 5)`` -> ``(M,)`` bool."""
    a = _as_boxes(box_a)
    b = _as_boxes(boxes_b)
    if a.ndim != 1:
        raise ValueError(f"box_a: expected shape (5,), got {a.shape}")
    return _sat_overlap(a[None, :], np.atleast_2d(b))


def boxes_overlap_pairs(boxes_a: ArrayLike, boxes_b: ArrayLike) -> BoolArray:
    """Row-by-row overlap of ``(N, 5)`` against ``(N, 5)`` -> ``(N,)`` bool."""
    a = np.atleast_2d(_as_boxes(boxes_a))
    b = np.atleast_2d(_as_boxes(boxes_b))
    if a.shape != b.shape:
        raise ValueError(f"boxes_overlap_pairs: shapes differ {a.shape} vs {b.shape}")
    return _sat_overlap(a, b)


def boxes_overlap_cross(boxes_a: ArrayLike, boxes_b: ArrayLike) -> BoolArray:
    """Every box of ``(N, 5)`` against every box of ``(M, 5)`` -> ``(N, M)`` bool."""
    a = np.atleast_2d(_as_boxes(boxes_a))
    b = np.atleast_2d(_as_boxes(boxes_b))
    return _sat_overlap(a[:, None, :], b[None, :, :])


def pairwise_overlap_matrix(boxes: ArrayLike) -> BoolArray:
    """Symmetric ``(N, N)`` overlap matrix of ``N`` boxes with a False diagonal.

    Computed on the upper triangle only and mirrored, so the result is exactly symmetric whatever
    rounding does at touching configurations.
    """
    b = np.atleast_2d(_as_boxes(boxes))
    n = b.shape[0]
    out = np.zeros((n, n), dtype=bool)
    if n < 2:
        return out
    i, j = np.triu_indices(n, k=1)
    hit = _sat_overlap(b[i], b[j])
    out[i, j] = hit
    out[j, i] = hit
    return out


def points_in_boxes(points: ArrayLike, boxes: ArrayLike) -> BoolArray:
    """``(P, M)`` bool: point ``p`` lies inside (or on the border of) box ``m``."""
    p = np.atleast_2d(np.asarray(points, dtype=np.float64))
    b = np.atleast_2d(_as_boxes(boxes))
    c, s = np.cos(b[:, 2])[None, :], np.sin(b[:, 2])[None, :]
    dx = p[:, 0:1] - b[None, :, 0]
    dy = p[:, 1:2] - b[None, :, 1]
    lx = c * dx + s * dy
    ly = -s * dx + c * dy
    return (np.abs(lx) <= 0.5 * b[None, :, 3]) & (np.abs(ly) <= 0.5 * b[None, :, 4])


# --------------------------------------------------------------------------------------------------
# Lines and segments
# --------------------------------------------------------------------------------------------------
def _cross(ax: FloatArray, ay: FloatArray, bx: FloatArray, by: FloatArray) -> FloatArray:
    return ax * by - ay * bx


def signed_side(points: ArrayLike, line_a: ArrayLike, line_b: ArrayLike) -> FloatArray:
    """Signed side of points w.r.t. the directed line ``a -> b``: ``cross(b - a, p - a)``.

    Positive means the point is to the *right* of the direction of travel (CARLA's y-south frame,
    e.g. a point at +y of an eastward line), negative to the left, zero on the line. The magnitude is
    ``|b - a|`` times the perpendicular distance. Shapes broadcast over the leading dimensions.
    """
    p = np.asarray(points, dtype=np.float64)
    a = np.asarray(line_a, dtype=np.float64)
    b = np.asarray(line_b, dtype=np.float64)
    return _cross(b[..., 0] - a[..., 0], b[..., 1] - a[..., 1], p[..., 0] - a[..., 0], p[..., 1] - a[..., 1])


def segments_intersect(p0: ArrayLike, p1: ArrayLike, q0: ArrayLike, q1: ArrayLike) -> BoolArray:
    """Row-wise test whether segment ``p0 p1`` meets segment ``q0 q1`` (crossing or touching).

    Orientation test: the segments meet iff each one's endpoints are on different sides of (or on)
    the other's supporting line. A zero orientation on one side is enough when the other side is
    strict (an endpoint lying on the other segment). When all four orientations vanish the segments
    are collinear and meet iff their coordinate intervals overlap; degenerate (point) segments are
    handled by the same rule.
    """
    p0, p1, q0, q1 = (np.atleast_2d(np.asarray(v, dtype=np.float64)) for v in (p0, p1, q0, q1))
    o1 = signed_side(q0, p0, p1)
    o2 = signed_side(q1, p0, p1)
    o3 = signed_side(p0, q0, q1)
    o4 = signed_side(p1, q0, q1)
    general = (np.sign(o1) != np.sign(o2)) & (np.sign(o3) != np.sign(o4))
    collinear = (o1 == 0) & (o2 == 0) & (o3 == 0) & (o4 == 0)
    lo_p, hi_p = np.minimum(p0, p1), np.maximum(p0, p1)
    lo_q, hi_q = np.minimum(q0, q1), np.maximum(q0, q1)
    boxes_meet = np.all((lo_p <= hi_q) & (lo_q <= hi_p), axis=-1)
    return general | (collinear & boxes_meet)


def point_segment_distance(points: ArrayLike, a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Euclidean distance ``(N, M)`` from each of ``N`` points to each of ``M`` segments ``a_m b_m``.

    The projection parameter is clipped to ``[0, 1]``; zero-length segments fall back to the distance
    to their point.
    """
    p = np.atleast_2d(np.asarray(points, dtype=np.float64))
    a = np.atleast_2d(np.asarray(a, dtype=np.float64))
    b = np.atleast_2d(np.asarray(b, dtype=np.float64))
    ab = b - a  # (M,2)
    len2 = np.einsum("mi,mi->m", ab, ab)  # (M,)
    inv = np.divide(1.0, len2, out=np.zeros_like(len2), where=len2 > 0.0)
    apx = p[:, None, 0] - a[None, :, 0]
    apy = p[:, None, 1] - a[None, :, 1]
    t = np.clip((apx * ab[None, :, 0] + apy * ab[None, :, 1]) * inv[None, :], 0.0, 1.0)
    ex = apx - t * ab[None, :, 0]
    ey = apy - t * ab[None, :, 1]
    return np.hypot(ex, ey)


def quads_to_boxes(quads: np.ndarray) -> np.ndarray:
    """(K, 4, 2) rectangles given by consecutive corners → (K, 5) oriented boxes [x, y, yaw, length, width].

    The box's length runs along the edge corner 0 → corner 3, its width along corner 0 → corner 1
    (the layout of a stop-sign trigger area: across the lanes first, then back along the road).
    """
    quads = np.asarray(quads, dtype=np.float64).reshape(-1, 4, 2)
    if len(quads) == 0:
        return np.zeros((0, 5))
    c = quads.mean(axis=1)
    e1 = quads[:, 1] - quads[:, 0]
    e2 = quads[:, 3] - quads[:, 0]
    yaw = np.arctan2(e2[:, 1], e2[:, 0])
    return np.column_stack([c, yaw, np.hypot(e2[:, 0], e2[:, 1]), np.hypot(e1[:, 0], e1[:, 1])])

