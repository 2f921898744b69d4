"""Numbers of tt_envs.route: dense route spacing and labels, lane changes, global plan, route planner."""

from __future__ import annotations

import math

import numpy as np
import pytest
from highway_env.road.lane import StraightLane
from highway_env.road.road import RoadNetwork

from tt_envs.constants import COMMAND_PLANNER, TARGET_POINT_PLANNER, RoadOption
from tt_envs.route import (
    LANE_CHANGE_LENGTH_M,
    DenseRoute,
    RoutePlanner,
    carla_gps_plan,
    ego_frame_target,
    global_plan,
    global_plan_gnss,
    plan_route,
    random_route,
    route_keypoint_indices,
    route_keypoints,
)
from tt_envs.towns import from_highway_env

LF, LEFT, RIGHT, STRAIGHT = (int(RoadOption.LANEFOLLOW), int(RoadOption.LEFT), int(RoadOption.RIGHT), int(RoadOption.STRAIGHT))
CLL, CLR = int(RoadOption.CHANGELANELEFT), int(RoadOption.CHANGELANERIGHT)


def lane(cmap, a: str, b: str, i: int) -> int:
    return cmap.lane_id[(f"{a}>{b}:s", f"{a}>{b}:e", i)]


def connector(cmap, a: str, b: str, c: str) -> int:
    return cmap.lane_id[(f"{a}>{b}:e", f"{b}>{c}:s", 0)]


def at(cmap, ln: int, s: float) -> np.ndarray:
    return cmap.position(np.array([ln]), np.array([float(s)]))[0][0]


def lateral(p: np.ndarray, origin: np.ndarray, heading: float) -> np.ndarray:
    """Signed offset to the right of a straight line (y-south world: right = (-sin, cos))."""
    return (p - origin) @ np.array([-math.sin(heading), math.cos(heading)])


# --- dense route ---------------------------------------------------------------------------------
def test_dense_route_spacing_and_fields(town05):
    r = random_route(town05, np.random.default_rng(3), 1000.0, 2000.0)
    d = np.hypot(*np.diff(r.xy, axis=0).T)
    assert 1000.0 <= r.length <= 2000.0
    assert np.all(np.abs(d - 1.0) <= 0.05)
    assert d.max() <= 1.0 + 1e-9
    assert r.xy.shape == (len(r), 2) and r.yaw.shape == r.option.shape == r.lane.shape == r.s_along.shape == (len(r),)
    np.testing.assert_allclose(r.s_along, np.concatenate([[0.0], np.cumsum(d)]))
    assert r.length == pytest.approx(r.s_along[-1])
    assert np.all(r.lane >= 0)
    # every point lies on (or, in a lane change, between) lanes: within 3.5 m of its own lane
    proj = town05.project(r.xy)
    assert np.all(proj.distance < 1.8)
    # yaw follows the polyline
    seg = np.arctan2(*np.diff(r.xy, axis=0).T[::-1])
    assert np.all(np.abs(np.angle(np.exp(1j * (r.yaw[1:] - seg)))) < 0.2)
    assert r.keypoint_index[0] == 0 and r.keypoint_index[-1] == len(r) - 1


def test_random_route_is_deterministic(town05):
    a = random_route(town05, np.random.default_rng(11), 500.0, 900.0)
    b = random_route(town05, np.random.default_rng(11), 500.0, 900.0)
    np.testing.assert_array_equal(a.xy, b.xy)
    np.testing.assert_array_equal(a.option, b.option)


def test_left_turn_labels_exactly_the_connector(town05):
    src, conn, dst = lane(town05, "n2_0", "n1_0", 0), connector(town05, "n2_0", "n1_0", "n1_1"), lane(town05, "n1_0", "n1_1", 0)
    assert town05.lane_movement[conn] == LEFT
    r = plan_route(town05, np.stack([at(town05, src, 20.0), at(town05, dst, 30.0)]))
    on_conn = r.lane == conn
    np.testing.assert_array_equal(r.option == LEFT, on_conn)
    assert set(np.unique(r.lane)) == {src, conn, dst}
    assert np.all(r.option[~on_conn] == LF)
    # the LEFT points are the connector's: about its length of them, contiguous, on its centre line
    idx = np.flatnonzero(on_conn)
    assert np.all(np.diff(idx) == 1)
    assert abs(len(idx) - town05.lane_length[conn]) <= 1.5
    pts = town05.lane_polyline(conn)
    gap = np.min(np.linalg.norm(r.xy[idx, None, :] - pts[None], axis=2), axis=1)
    assert gap.max() < 0.6
    # length: rest of the source lane + connector + 30 m
    expected = town05.lane_length[src] - 20.0 + town05.lane_length[conn] + 30.0
    assert r.length == pytest.approx(expected, rel=2e-3)


@pytest.mark.parametrize("side", ["right", "left"])
def test_lane_change_moves_one_lane_width(town05, side):
    a, b = lane(town05, "n1_0", "n2_0", 0), lane(town05, "n1_0", "n2_0", 1)
    if side == "left":
        a, b = b, a
    assert (town05.right_neighbor[a] if side == "right" else town05.left_neighbor[a]) == b
    L = town05.lane_length[a]
    r = plan_route(town05, np.stack([at(town05, a, 5.0), at(town05, b, L - 5.0)]))
    lc = CLR if side == "right" else CLL
    idx = np.flatnonzero(r.option == lc)
    assert len(idx) > 0 and np.all(np.diff(idx) == 1)
    assert set(np.unique(r.option)) == {LF, lc}
    # transition over LANE_CHANGE_LENGTH_M, after the lead-in, from lane a onto lane b
    assert abs(len(idx) - LANE_CHANGE_LENGTH_M) <= 1.5
    h = float(town05.sample_heading[town05.lane_start[a]])
    off = lateral(r.xy, at(town05, a, 0.0), h)
    sign = 1.0 if side == "right" else -1.0
    np.testing.assert_allclose(off[: idx[0]], 0.0, atol=1e-6)
    np.testing.assert_allclose(off[idx[-1] + 1 :], sign * 3.5, atol=1e-6)
    assert np.all(np.diff(sign * off) >= -1e-9)  # monotone sideways motion
    assert abs(off[idx[len(idx) // 2]]) == pytest.approx(1.75, abs=0.5)
    assert np.all(r.lane[: idx[0]] == a) and np.all(r.lane[idx[-1] + 1 :] == b)
    # the lane label flips to the nearer lane halfway through
    mid = np.abs(off[idx]) < 1.75
    np.testing.assert_array_equal(r.lane[idx], np.where(mid, a, b))
    # length: 10 m along lane a, the S-curve (a smoothstep over 15 m, 3.5 m sideways), the rest on b
    u = np.linspace(0.0, 1.0, 20001)
    curve = np.hypot(np.diff(u * LANE_CHANGE_LENGTH_M), np.diff(3.5 * u * u * (3 - 2 * u))).sum()
    assert r.length == pytest.approx(L - 10.0 - LANE_CHANGE_LENGTH_M + curve, abs=0.05)


def test_turn_needs_lane_change_first(town05):
    """From the right lane, a left turn makes the planner change left before the junction."""
    src, dst = lane(town05, "n2_0", "n1_0", 1), lane(town05, "n1_0", "n1_1", 0)
    r = plan_route(town05, np.stack([at(town05, src, 5.0), at(town05, dst, 20.0)]))
    opts = [int(o) for i, o in enumerate(r.option) if i == 0 or o != r.option[i - 1]]
    assert opts == [LF, CLL, LF, LEFT, LF]


def test_keypoint_round_trip(town05):
    rng = np.random.default_rng(7)
    for _ in range(3):
        r = random_route(town05, rng, 600.0, 1800.0)
        kp = route_keypoints(r)
        assert kp.shape[1] == 2 and 2 <= len(kp) < len(r) // 20
        r2 = plan_route(town05, kp)
        assert r2.length == pytest.approx(r.length, rel=0.01)
        for opt in (LEFT, RIGHT, STRAIGHT, CLL, CLR):
            assert abs(int(np.sum(r2.option == opt)) - int(np.sum(r.option == opt))) <= 2
        # with extra spacing keypoints the route is the same too
        r3 = plan_route(town05, route_keypoints(r, spacing=30.0))
        assert r3.length == pytest.approx(r.length, rel=0.01)
        assert len(route_keypoint_indices(r, 30.0)) > len(kp)


def test_unreachable_and_off_map_keypoints():
    net = RoadNetwork()
    net.add_lane("a", "b", StraightLane([0.0, 0.0], [100.0, 0.0]))
    net.add_lane("c", "d", StraightLane([0.0, 50.0], [100.0, 50.0]))
    cmap = from_highway_env(net, "two_lanes")
    ok = plan_route(cmap, [[10.0, 0.0], [60.0, 0.0]])
    assert ok.length == pytest.approx(50.0)
    with pytest.raises(ValueError, match=r"keypoint 2 at \(40\.00, 50\.00\).*not reachable from keypoint 1"):
        plan_route(cmap, [[10.0, 0.0], [60.0, 0.0], [40.0, 50.0]])
    with pytest.raises(ValueError, match="keypoint 1 .* not reachable"):  # behind on a one-way lane
        plan_route(cmap, [[60.0, 0.0], [10.0, 0.0]])
    with pytest.raises(ValueError, match="keypoint 1 at .* from the nearest lane"):
        plan_route(cmap, [[10.0, 0.0], [50.0, 400.0]])


def test_highway_env_intersection():
    from highway_env.envs.intersection_env import IntersectionEnv

    env = IntersectionEnv()
    env._make_road()
    cmap = from_highway_env(env.road.network, "intersection")
    src, conn, dst = (cmap.lane_id[k] for k in (("o0", "ir0", 0), ("ir0", "il1", 0), ("il1", "o1", 0)))
    assert cmap.lane_movement[conn] == LEFT
    r = plan_route(cmap, np.stack([at(cmap, src, 50.0), at(cmap, dst, 50.0)]))
    np.testing.assert_array_equal(r.option == LEFT, r.lane == conn)
    assert set(np.unique(r.lane)) == {src, conn, dst}
    assert r.length == pytest.approx(50.0 + cmap.lane_length[conn] + 50.0, rel=2e-3)
    d = np.hypot(*np.diff(r.xy, axis=0).T)
    assert np.all(np.abs(d - 1.0) <= 0.05)
    # the exit lane ends at the map edge: nothing drives on from there
    with pytest.raises(ValueError, match="not reachable"):
        plan_route(cmap, np.stack([at(cmap, dst, 80.0), at(cmap, src, 10.0)]))


# --- global plan ---------------------------------------------------------------------------------
def line_route(options: list[int]) -> DenseRoute:
    n = len(options)
    xy = np.stack([np.arange(n, dtype=float), np.zeros(n)], axis=1)
    return DenseRoute(xy, np.zeros(n), np.asarray(options, np.int64), np.zeros(n, np.int64), np.arange(n, dtype=float))


def test_global_plan_hand_made():
    r = line_route([LF] * 60 + [LEFT] * 10 + [LF] * 51)  # 121 points, 1 m apart
    idx, xy, opt = global_plan(r)
    np.testing.assert_array_equal(idx, [0, 50, 60, 70, 120])
    np.testing.assert_array_equal(opt, [LF, LF, LEFT, LF, LF])
    np.testing.assert_array_equal(xy, r.xy[idx])
    # the leaderboard's literal downsample_route keeps the first point past 50 m "up to the previous one"
    idx_lb, _, _ = global_plan(r, leaderboard_rule=True)
    np.testing.assert_array_equal(idx_lb, [0, 52, 60, 70, 120])
    # lane changes: every point kept; the leaderboard skips the option change right after one
    r = line_route([LF] * 10 + [CLR] * 3 + [LF] * 10)
    np.testing.assert_array_equal(global_plan(r)[0], [0, 10, 11, 12, 13, 22])
    np.testing.assert_array_equal(global_plan(r, leaderboard_rule=True)[0], [0, 10, 11, 12, 22])
    np.testing.assert_array_equal(global_plan(line_route([LF]))[0], [0])


def test_global_plan_on_town_route(town05):
    r = random_route(town05, np.random.default_rng(5), 1200.0, 2000.0)
    assert np.isin(r.option, [CLL, CLR]).any() and np.isin(r.option, [LEFT, RIGHT, STRAIGHT]).any()
    idx, xy, opt = global_plan(r)
    assert idx[0] == 0 and idx[-1] == len(r) - 1
    lc = np.flatnonzero(np.isin(r.option, [CLL, CLR]))
    changes = np.flatnonzero(np.diff(r.option) != 0) + 1
    assert set(lc) <= set(idx) and set(changes) <= set(idx)
    gaps = np.diff(r.s_along[idx])
    assert gaps.max() <= 50.0 + 1e-6
    # every other kept point is a distance point: the farthest within 50 m of the previous one
    other = [k for k, i in enumerate(idx) if k and i not in set(lc) | set(changes) | {len(r) - 1}]
    assert other and all(49.0 < gaps[k - 1] <= 50.0 + 1e-6 for k in other)
    np.testing.assert_array_equal(opt, r.option[idx])
    np.testing.assert_array_equal(xy, r.xy[idx])


def test_global_plan_gnss(town05):
    from tt_envs.sensors.measurements import location_to_gnss

    r = random_route(town05, np.random.default_rng(2), 300.0, 600.0)
    idx, xy, opt = global_plan(r)
    gidx, gnss, gopt = global_plan_gnss(r)
    np.testing.assert_array_equal(gidx, idx)
    np.testing.assert_array_equal(gopt, opt)
    lat, lon, alt = location_to_gnss(xy[:, 0], xy[:, 1], 0.0)
    np.testing.assert_allclose(gnss, np.stack([lat, lon, alt], axis=1))
    plan = carla_gps_plan(gnss, gopt)
    assert plan[0][0] == {"lat": float(lat[0]), "lon": float(lon[0]), "z": 0.0}
    assert plan[-1][1] == RoadOption(int(opt[-1]))


# --- route planner -------------------------------------------------------------------------------
def test_route_planner_hand_made_queue():
    rp = RoutePlanner(4.0, 50.0)
    rp.set_route([[0, 0], [10, 0], [20, 0], [30, 0], [40, 0]], [LF, LF, LEFT, LF, RIGHT])
    p, o = rp.run_step([0.0, 0.0])  # nothing within 4 m but the start itself (never popped on its own)
    np.testing.assert_array_equal(p, [10, 0])
    assert o == RoadOption.LANEFOLLOW and len(rp) == 5
    p, o = rp.run_step([8.0, 0.0])  # (10, 0) within 4 m -> popped up to it
    np.testing.assert_array_equal(p, [20, 0])
    assert o == RoadOption.LEFT and len(rp) == 4
    p, o = rp.run_step([9.0, 1.0])  # (10, 0) is queue[0] now; nothing else in range
    np.testing.assert_array_equal(p, [20, 0])
    assert len(rp) == 4
    p, o = rp.run_step([39.0, 0.0])  # (40, 0) in range: pop to it but keep 2 points
    np.testing.assert_array_equal(p, [40, 0])
    assert o == RoadOption.RIGHT and len(rp) == 2
    p, o = rp.run_step([1000.0, 0.0])
    np.testing.assert_array_equal(p, [40, 0])
    assert len(rp) == 2


def test_route_planner_farthest_in_range_and_max_distance():
    rp = RoutePlanner(4.0, 50.0)
    rp.set_route([[0, 0], [8, 0], [12, 0], [30, 0]], [LF, LF, STRAIGHT, LF])
    p, _ = rp.run_step([10.0, 0.0])  # (8,0) and (12,0) both 2 m away: the first one found wins ties
    np.testing.assert_array_equal(p, [12, 0])
    assert len(rp) == 3
    rp.set_route([[0, 0], [8, 0], [12, 0], [30, 0]], [LF, LF, STRAIGHT, LF])
    p, o = rp.run_step([9.0, 0.0])  # (12,0) at 3 m is farther than (8,0) at 1 m: pop up to (12,0)
    np.testing.assert_array_equal(p, [30, 0])
    assert o == RoadOption.LANEFOLLOW and len(rp) == 2
    # the walk stops once more than max_distance has accumulated along the queue
    rp.set_route([[0, 0], [30, 0], [60, 0], [61, 0]], [LF, LF, LF, LEFT])
    p, _ = rp.run_step([61.0, 0.0])  # (60,0) is seen (30 m walked before it), (61,0) is not (60 m)
    np.testing.assert_array_equal(p, [61, 0])
    assert len(rp) == 2
    rp = RoutePlanner(4.0, 20.0)
    rp.set_route([[0, 0], [30, 0], [60, 0], [61, 0], [70, 0]], [LF] * 5)
    p, _ = rp.run_step([61.0, 0.0])  # 30 m > 20 m walked after (30,0): (60,0), (61,0) never seen
    np.testing.assert_array_equal(p, [30, 0])
    assert len(rp) == 5
    rp.set_route([[5, 5]], [LEFT])
    p, o = rp.run_step([0.0, 0.0])
    np.testing.assert_array_equal(p, [5, 5])
    assert o == RoadOption.LEFT
    with pytest.raises(ValueError):
        rp.set_route([[0, 0], [1, 0]], [LF])


def test_route_planner_along_a_route(town05):
    src, conn, dst = lane(town05, "n2_0", "n1_0", 0), connector(town05, "n2_0", "n1_0", "n1_1"), lane(town05, "n1_0", "n1_1", 0)
    r = plan_route(town05, np.stack([at(town05, src, 5.0), at(town05, dst, 60.0)]))
    idx, xy, opt = global_plan(r)
    tp, cp = RoutePlanner.for_target_point(), RoutePlanner.for_command()
    assert (tp.min_distance, tp.max_distance) == TARGET_POINT_PLANNER
    assert (cp.min_distance, cp.max_distance) == COMMAND_PLANNER
    tp.set_route(xy, opt)
    cp.set_route(xy, opt)
    entry = int(np.flatnonzero(r.option == LEFT)[0])
    k_entry = int(np.flatnonzero(idx == entry)[0])
    last_k = 0
    for i in range(len(r)):
        p, _ = tp.run_step(r.xy[i])
        _, cmd = cp.run_step(r.xy[i])
        assert len(tp) >= 2 and len(cp) >= 2
        k = int(np.flatnonzero(np.all(xy == p, axis=1))[0])
        assert k >= last_k  # the target only moves forward along the plan
        last_k = k
        d_entry = r.s_along[entry] - r.s_along[i]
        # TCP semantics: the command is the option of queue[1]; it reads LEFT while the junction entry
        # point is the next point, i.e. from when the point before it is passed until the ego is
        # within 7.5 m of the entry
        if 7.5 < d_entry < r.s_along[entry] - r.s_along[idx[k_entry - 1]] - 7.5:
            assert cmd == RoadOption.LEFT
        if d_entry < -8.0:
            assert cmd != RoadOption.LEFT
    assert last_k == len(idx) - 1


def test_ego_frame_target():
    ego, yaw = np.array([10.0, 5.0]), math.pi / 2  # facing +y (south in CARLA's frame)
    np.testing.assert_allclose(ego_frame_target([10.0, 15.0], ego, yaw), [10.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(ego_frame_target([0.0, 5.0], ego, yaw), [0.0, 10.0], atol=1e-12)  # right
    np.testing.assert_allclose(RoutePlanner.ego_frame_target([[13.0, 5.0]], ego, yaw), [[0.0, -3.0]], atol=1e-12)


def test_dense_route_offset_is_signed_in_the_route_frame_and_clips_the_index():
    # an L-shaped route: east along y = 0 for points 0-4, then north (yaw pi/2) along x = 4
    xy = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [4, 1], [4, 2]], float)
    yaw = np.array([0, 0, 0, 0, math.pi / 2, math.pi / 2, math.pi / 2])
    r = DenseRoute(xy, yaw, np.zeros(7, np.int64), np.zeros(7, np.int64), np.arange(7, dtype=float))
    lat, head = r.offset(2, (2.5, 1.5), 0.3)
    assert lat == pytest.approx(1.5) and head == pytest.approx(0.3)  # +y is the right of a yaw-0 route
    lat, head = r.offset(5, (3.0, 1.0), 0.0)  # 1 m on the -x side of a northbound point
    assert lat == pytest.approx(1.0) and head == pytest.approx(-math.pi / 2)
    lat, _ = r.offset(5, (5.0, 1.0), 0.0)
    assert lat == pytest.approx(-1.0)
    assert r.offset(99, (4.0, 2.0), math.pi / 2 + 2 * math.pi) == pytest.approx((0.0, 0.0))  # clipped to the last
    assert r.offset(-3, (0.0, -2.0), -0.1)[0] == pytest.approx(-2.0)  # clipped to the first
    # along: the point's projection on the route point's heading, from that point's route distance
    assert r.along(2, (2.5, 1.5)) == pytest.approx(2.5)
    assert r.along(5, (3.0, 1.7)) == pytest.approx(5.7)  # northbound point 5 (s 5) at (4, 1)
    assert r.along(99, (4.0, 3.0)) == pytest.approx(7.0)  # clipped to the last (s 6), 1 m past it
    assert r.along(-3, (-1.0, 0.4)) == pytest.approx(-1.0)  # clipped to the first
