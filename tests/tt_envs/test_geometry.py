"""Numbers of tt_envs.geometry against hand-computed answers (CARLA world frame: x east, y south)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.geometry import (
    box_corners,
    boxes_overlap,
    boxes_overlap_pairs,
    ego_to_world,
    forward_vector,
    pairwise_overlap_matrix,
    point_segment_distance,
    points_in_boxes,
    right_vector,
    rotation,
    segments_intersect,
    signed_side,
    world_to_ego,
    wrap_angle,
)

SQ2 = math.sqrt(2.0)
EPS = 0.01  # 1 cm


# --- frames ------------------------------------------------------------------------------------
def test_rotation_maps_ego_axes_to_forward_and_right():
    # Heading south (yaw +90 deg): forward is +y (south), right is -x (west).
    r = rotation(math.pi / 2)
    np.testing.assert_allclose(r @ [1.0, 0.0], [0.0, 1.0], atol=1e-12)
    np.testing.assert_allclose(r @ [0.0, 1.0], [-1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(forward_vector(0.0), [1.0, 0.0])
    np.testing.assert_allclose(right_vector(0.0), [0.0, 1.0])  # east-facing: right is south


def test_world_to_ego_hand_values():
    ego, yaw = np.array([10.0, 5.0]), math.pi / 2  # facing south
    pts = np.array([[10.0, 8.0], [7.0, 5.0], [13.0, 4.0]])
    # 3 m ahead; 3 m to the right (west); 1 m behind, 3 m to the left (east).
    expected = [[3.0, 0.0], [0.0, 3.0], [-1.0, -3.0]]
    np.testing.assert_allclose(world_to_ego(pts, ego, yaw), expected, atol=1e-12)


def test_ego_world_round_trip_and_matrix_agree():
    rng = np.random.default_rng(0)
    pts = rng.uniform(-100, 100, (50, 2))
    ego, yaw = np.array([3.0, -7.0]), 2.4
    e = world_to_ego(pts, ego, yaw)
    np.testing.assert_allclose(ego_to_world(e, ego, yaw), pts, atol=1e-10)
    np.testing.assert_allclose(e, (pts - ego) @ rotation(yaw), atol=1e-10)  # R^T (p - o)
    # Distances are preserved.
    np.testing.assert_allclose(np.linalg.norm(e, axis=1), np.linalg.norm(pts - ego, axis=1))


def test_wrap_angle_half_open_interval():
    a = np.array([0.0, math.pi, -math.pi, 3 * math.pi, -3 * math.pi, 2 * math.pi, -1e-20, 7.0])
    w = wrap_angle(a)
    expected = [0.0, -math.pi, -math.pi, -math.pi, -math.pi, 0.0, -1e-20, 7.0 - 2 * math.pi]
    np.testing.assert_allclose(w, expected, atol=1e-12)
    big = np.random.default_rng(1).uniform(-100, 100, 1000)
    wb = wrap_angle(big)
    assert np.all(wb >= -math.pi) and np.all(wb < math.pi)
    np.testing.assert_allclose(np.cos(wb), np.cos(big), atol=1e-9)
    np.testing.assert_allclose(np.sin(wb), np.sin(big), atol=1e-9)


# --- boxes -------------------------------------------------------------------------------------
def test_box_corners_order_yaw0_and_yaw90():
    c = box_corners(1.0, 2.0, 0.0, 4.0, 2.0)[0]
    np.testing.assert_allclose(c, [[3, 1], [3, 3], [-1, 3], [-1, 1]], atol=1e-12)  # FL FR RR RL
    c90 = box_corners([1.0], [2.0], [math.pi / 2], [4.0], [2.0])[0]  # facing south: right is west
    np.testing.assert_allclose(c90, [[2, 4], [0, 4], [0, 0], [2, 0]], atol=1e-12)
    # Positive shoelace area (= clockwise seen from above in the y-south frame), equal to l * w.
    x, y = c[:, 0], c[:, 1]
    area = 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
    assert area == pytest.approx(8.0)


def _box(x, y, yaw, length, width):
    return np.array([x, y, yaw, length, width], dtype=float)


def test_axis_aligned_gap_and_overlap_1cm():
    a = _box(0, 0, 0, 4, 2)
    b = np.array([_box(4 + EPS, 0, 0, 4, 2), _box(4 - EPS, 0, 0, 4, 2),   # along x
                  _box(0, 2 + EPS, 0, 4, 2), _box(0, 2 - EPS, 0, 4, 2)])  # along y
    np.testing.assert_array_equal(boxes_overlap(a, b), [False, True, False, True])


def test_rotated_45_corner_on_face():
    # Unit-half-extent square vs the same square turned 45 deg: B's corner reaches sqrt(2) along x.
    a = _box(0, 0, 0, 2, 2)
    d = 1 + SQ2
    b = np.array([_box(d + EPS, 0, math.pi / 4, 2, 2), _box(d - EPS, 0, math.pi / 4, 2, 2)])
    np.testing.assert_array_equal(boxes_overlap(a, b), [False, True])


def test_rotated_45_diagonal_needs_sat_not_aabb():
    # B (45 deg) sits on A's diagonal. Separation along the diagonal: |d.u| = s*sqrt(2) against
    # r_A + r_B = sqrt(2) + 1, so they touch at s = 1 + 1/sqrt(2) = 1.707 while their axis-aligned
    # bounding boxes overlap up to s = 1 + sqrt(2) = 2.414.
    a = _box(0, 0, 0, 2, 2)
    s_touch = (SQ2 + 1.0) / SQ2
    s_gap = (SQ2 + 1.0 + EPS) / SQ2  # 1 cm gap along the diagonal
    s_hit = (SQ2 + 1.0 - EPS) / SQ2
    b = np.array([_box(s_gap, s_gap, math.pi / 4, 2, 2), _box(s_hit, s_hit, math.pi / 4, 2, 2),
                  _box(2.3, 2.3, math.pi / 4, 2, 2)])
    np.testing.assert_array_equal(boxes_overlap(a, b), [False, True, False])
    assert s_touch == pytest.approx(1.7071, abs=1e-4)


def test_rotated_90_car_across_car():
    a = _box(0, 0, 0, 4, 2)  # 4 m along x
    # B turned 90 deg is 4 m along y and 2 m along x: touches A at x = 2 + 1 = 3 or y = 1 + 2 = 3.
    b = np.array([_box(3 + EPS, 0, math.pi / 2, 4, 2), _box(3 - EPS, 0, math.pi / 2, 4, 2),
                  _box(0, 3 + EPS, math.pi / 2, 4, 2), _box(0, 3 - EPS, -math.pi / 2, 4, 2)])
    np.testing.assert_array_equal(boxes_overlap(a, b), [False, True, False, True])


def test_both_rotated_side_by_side():
    yaw = math.radians(30)
    r = right_vector(yaw)
    a = _box(5, -3, yaw, 4.9, 2.1)
    out = []
    for gap in (EPS, -EPS):
        c = np.array([5, -3]) + r * (2.1 + gap)
        out.append(_box(c[0], c[1], yaw, 4.9, 2.1))
    np.testing.assert_array_equal(boxes_overlap(a, np.array(out)), [False, True])


def _overlap_by_polygons(a, b):
    """Independent convex-polygon test: a corner inside the other box or two edges crossing."""
    ca = box_corners(*a.T)
    cb = box_corners(*b.T)
    n = a.shape[0]
    in_ab = np.array([points_in_boxes(cb[i], a[i:i + 1])[:, 0].any() for i in range(n)])
    in_ba = np.array([points_in_boxes(ca[i], b[i:i + 1])[:, 0].any() for i in range(n)])
    ea0, ea1 = ca, np.roll(ca, -1, axis=1)
    eb0, eb1 = cb, np.roll(cb, -1, axis=1)
    cross = np.zeros(n, dtype=bool)
    for i in range(4):
        for j in range(4):
            cross |= segments_intersect(ea0[:, i], ea1[:, i], eb0[:, j], eb1[:, j])
    return in_ab | in_ba | cross


def test_sat_agrees_with_polygon_test_on_random_pairs():
    rng = np.random.default_rng(42)
    n = 2000
    a = np.column_stack([rng.uniform(-4, 4, n), rng.uniform(-4, 4, n), rng.uniform(-4, 4, n),
                         rng.uniform(0.5, 6, n), rng.uniform(0.5, 3, n)])
    b = np.column_stack([rng.uniform(-4, 4, n), rng.uniform(-4, 4, n), rng.uniform(-4, 4, n),
                         rng.uniform(0.5, 6, n), rng.uniform(0.5, 3, n)])
    sat = boxes_overlap_pairs(a, b)
    np.testing.assert_array_equal(sat, _overlap_by_polygons(a, b))
    assert 0.2 < sat.mean() < 0.8  # both outcomes exercised
    np.testing.assert_array_equal(boxes_overlap_pairs(b, a), sat)  # symmetric


def test_pairwise_overlap_matrix():
    boxes = np.array([_box(0, 0, 0, 4, 2), _box(3.5, 0, 0, 4, 2), _box(3 + EPS, 3, math.pi / 2, 4, 2),
                      _box(20, 20, 1.0, 4, 2)])
    m = pairwise_overlap_matrix(boxes)
    expected = np.array([[0, 1, 0, 0],
                         [1, 0, 1, 0],   # box 1 spans x 1.5..5.5, y -1..1; box 2 spans x 2..4, y 1..5: touch
                         [0, 1, 0, 0],
                         [0, 0, 0, 0]], dtype=bool)
    # Box 1 / box 2 touch exactly (y = 1): may count either way; compare the rest.
    mask = np.ones_like(expected)
    mask[1, 2] = mask[2, 1] = False
    np.testing.assert_array_equal(m[mask], expected[mask])
    assert m[1, 2] == m[2, 1]
    assert not m.diagonal().any()
    for i in range(len(boxes)):
        row = boxes_overlap(boxes[i], boxes)
        row[i] = False
        np.testing.assert_array_equal(m[i], row)
    assert pairwise_overlap_matrix(boxes[:1]).shape == (1, 1)


def test_points_in_boxes_rotated():
    boxes = np.array([_box(0, 0, math.pi / 4, 4, 2), _box(10, 0, 0, 2, 2)])
    pts = np.array([[1, 1], [1.5, 1.5], [-0.5, 0.5], [-1, 1], [10.9, -0.9], [11.1, 0]])
    expected = np.array([[True, False], [False, False], [True, False], [False, False],
                         [False, True], [False, False]])
    np.testing.assert_array_equal(points_in_boxes(pts, boxes), expected)


# --- segments ----------------------------------------------------------------------------------
def test_signed_side_right_is_positive():
    s = signed_side(np.array([[0, 1], [5, -2], [3, 0]]), np.array([0.0, 0.0]), np.array([1.0, 0.0]))
    np.testing.assert_allclose(s, [1.0, -2.0, 0.0])  # south of an eastward line = right


def test_segments_intersect_cases():
    cases = [  # p0, p1, q0, q1, expected
        ((0, 0), (2, 2), (0, 2), (2, 0), True),         # X crossing
        ((0, 0), (1, 0), (0, 1), (1, 1), False),        # parallel
        ((0, 0), (2, 0), (1, 0), (1, 1), True),         # T: endpoint on the other segment
        ((0, 0), (1, 0), (1, 0), (2, 5), True),         # shared endpoint
        ((0, 0), (2, 0), (1, 0), (3, 0), True),         # collinear overlap
        ((0, 0), (1, 0), (2, 0), (3, 0), False),        # collinear disjoint
        ((0, 0), (2, 0), (1, 0.01), (1, 1), False),     # 1 cm miss
        ((0, 0), (1, 0), (2, -1), (2, 1), False),       # lines cross outside the segments
        ((1, 1), (1, 1), (0, 0), (2, 2), True),         # point segment on the other
        ((1, 1.01), (1, 1.01), (0, 0), (2, 2), False),  # point segment off the other
    ]
    p0, p1, q0, q1, exp = (np.array([c[i] for c in cases], dtype=float) for i in range(5))
    np.testing.assert_array_equal(segments_intersect(p0, p1, q0, q1), exp.astype(bool))
    np.testing.assert_array_equal(segments_intersect(q0, q1, p0, p1), exp.astype(bool))


def test_point_segment_distance():
    a = np.array([[0.0, 0.0], [1.0, 1.0]])
    b = np.array([[4.0, 0.0], [1.0, 1.0]])  # second segment is a point
    pts = np.array([[2.0, 3.0], [-3.0, 4.0], [7.0, 4.0], [4.0, 5.0]])
    d = point_segment_distance(pts, a, b)
    expected = np.array([[3.0, math.hypot(1, 2)], [5.0, math.hypot(4, 3)], [5.0, math.hypot(6, 3)],
                         [5.0, 5.0]])
    np.testing.assert_allclose(d, expected, atol=1e-12)
