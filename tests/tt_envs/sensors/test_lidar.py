"""Numbers of the ray-cast LiDAR (tt_envs.sensors.lidar): ground, box faces, occlusion, range, options."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.sensors.lidar import (
    BUILDING_HEIGHT_RANGE_M,
    LABEL_BUILDING,
    LABEL_PEDESTRIAN,
    LABEL_POLE,
    LABEL_VEHICLE,
    Lidar,
    LidarSpec,
    boxes_3d,
    boxes_3d_from_arrays,
    building_heights,
    ego_to_sensor,
    sensor_to_ego,
)

POSE = (123.4, -56.7, 0.7)  # an arbitrary world pose: every check is made in the ego frame
SPEC = LidarSpec()
LIDAR = Lidar(SPEC)


def world_box(ego_xy, yaw_rel, length, width, height, z_bottom=0.0, pose=POSE):
    """A (7,) world prism whose centre is at ego-frame ``ego_xy`` with heading ``yaw_rel`` to the ego."""
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    ex, ey = ego_xy
    return np.array([x + c * ex - s * ey, y + s * ex + c * ey, yaw + yaw_rel, length, width, z_bottom, height])


def scan(boxes=None, lidar=LIDAR, pose=POSE, **kw):
    b = None if boxes is None else np.atleast_2d(np.asarray(boxes, float))
    return lidar.scan(pose, b, return_hit=True, **kw)


def ranges(p):
    return np.linalg.norm(p[:, :3].astype(np.float64), axis=1)


def brute_force(spec: LidarSpec, pose, boxes):
    """Per-ray nearest range by a plain 3-D slab test against every box and the ground (reference)."""
    el, az = spec.elevations, spec.azimuths
    E, A = np.meshgrid(el, az, indexing="ij")
    d = np.stack([np.cos(E) * np.cos(A), np.cos(E) * np.sin(A), np.sin(E)], -1).reshape(-1, 3)
    with np.errstate(divide="ignore"):
        best = np.where(d[:, 2] < 0, spec.z / -d[:, 2], np.inf)
    ex, ey, eyaw = pose
    ce, se = math.cos(eyaw), math.sin(eyaw)
    for row in boxes:
        dx, dy = row[0] - ex, row[1] - ey
        cx, cy = ce * dx + se * dy - spec.x, -se * dx + ce * dy - spec.y
        psi = row[2] - eyaw
        c, s = math.cos(psi), math.sin(psi)
        o = np.array([-(c * cx + s * cy), -(-s * cx + c * cy), spec.z - (row[5] + row[6] / 2)])
        u = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]], -1)
        half = np.array([row[3] / 2, row[4] / 2, row[6] / 2])
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = (-half - o) / u, (half - o) / u
        tn = np.nanmax(np.fmin(t1, t2), 1)
        tf = np.nanmin(np.fmax(t1, t2), 1)
        ok = (tf >= tn) & (tn > 1e-6)
        best = np.where(ok & (tn < best), tn, best)
    best[best > spec.range] = np.inf
    return best, d


# --------------------------------------------------------------------------------------------------
def test_flat_ground_heights_ranges_and_empty_upward_channels():
    pts, n, hit = scan()
    p = pts[:n]
    assert np.all(hit[:n] == -1)
    np.testing.assert_allclose(p[:, 2], -SPEC.z, atol=0.01)  # sensor-relative: ground at z = -2.5
    el = SPEC.elevations
    sin_down = np.sin(-el)
    expected_ch = np.flatnonzero((el < 0) & (SPEC.z / np.maximum(sin_down, 1e-12) <= SPEC.range))
    # 32 channels over +10..-30 in 1.29° steps: 24 look down, but the -0.32° and -1.61° ones would
    # land at 443 m and 88.8 m > 85 m and return nothing
    assert len(expected_ch) == 22 and expected_ch[0] == 10 and SPEC.z / math.sin(math.radians(1.6129)) > 85.0
    assert n == len(expected_ch) * SPEC.horizontal_resolution
    # each point's elevation names its channel; its range is 2.5 / sin(-elev)
    r = ranges(p)
    elev = np.arcsin(p[:, 2] / r)
    ch = np.rint((math.radians(SPEC.upper_fov) - elev) / (math.radians(40.0) / 31)).astype(int)
    assert set(np.unique(ch)) == set(expected_ch)
    np.testing.assert_allclose(r, SPEC.z / np.sin(-el[ch]), rtol=1e-5)
    counts = np.bincount(ch, minlength=SPEC.channels)
    assert np.all(counts[expected_ch] == SPEC.horizontal_resolution)
    # upward and horizontal channels with nothing above return nothing
    assert np.all(counts[el >= 0] == 0)
    assert np.all(pts[n:] == 0)


def test_box_points_lie_on_its_faces_and_nearest_face_distance():
    # a 2 m x 2 m x 3 m box centred 10 m straight ahead, axis-aligned with the ego
    box = world_box((10.0, 0.0), 0.0, 2.0, 2.0, 3.0)
    pts, n, hit = scan(box)
    p = pts[:n][hit[:n] == 0].astype(np.float64)
    assert len(p) > 100
    # the sensor (2.5 m) is below the box top (3 m): only the front face x = 9 is visible
    np.testing.assert_allclose(p[:, 0], 9.0, atol=0.01)
    assert np.all(np.abs(p[:, 1]) <= 1.0 + 0.01)
    assert np.all((p[:, 2] >= -2.5 - 0.01) & (p[:, 2] <= 0.5 + 0.01))
    # the straight-ahead column (azimuth 0) hits at range 9 / cos(elev)
    ahead = np.abs(p[:, 1]) < 1e-6
    el = np.arcsin(p[ahead, 2] / ranges(p[ahead]))
    np.testing.assert_allclose(ranges(p[ahead]), 9.0 / np.cos(el), atol=0.01)
    assert ranges(p).min() == pytest.approx(9.0, abs=0.01)


def test_rotated_low_box_faces_include_its_top():
    # a car-sized box (1.5 m high, below the 2.5 m sensor), rotated, off to the front right
    L, W, Hh = 4.6, 1.9, 1.5
    box = world_box((6.0, 3.0), 0.4, L, W, Hh)
    pts, n, hit = scan(box)
    p = pts[:n][hit[:n] == 0].astype(np.float64)
    assert len(p) > 100
    # into the box frame (sensor frame z + 2.5 = height above ground)
    c, s = math.cos(0.4), math.sin(0.4)
    lx = c * (p[:, 0] - 6.0) + s * (p[:, 1] - 3.0)
    ly = -s * (p[:, 0] - 6.0) + c * (p[:, 1] - 3.0)
    z = p[:, 2] + SPEC.z
    # every point is inside the closed box and on (within 1 cm of) one of its faces
    gap = np.stack([np.abs(lx) - L / 2, np.abs(ly) - W / 2, z - Hh, -z], axis=1)
    assert np.all(gap <= 0.01)
    assert np.all(gap.max(axis=1) >= -0.01)
    on_top = np.abs(z - Hh) < 0.01
    assert on_top.sum() > 20  # seen from above, the roof returns points
    np.testing.assert_allclose(p[on_top, 2], Hh - SPEC.z, atol=1e-4)


def test_occlusion_near_box_hides_far_box():
    near = world_box((10.0, 0.0), 0.0, 1.0, 6.0, 10.0)  # a wide, tall wall
    far = world_box((25.0, 0.0), 0.0, 2.0, 4.0, 3.0)  # inside the wall's shadow
    pts, n, hit = scan(np.stack([near, far]))
    assert (hit[:n] == 0).sum() > 100
    assert (hit[:n] == 1).sum() == 0
    # alone, the far box is seen
    pts2, n2, hit2 = scan(far)
    assert (hit2[:n2] == 0).sum() > 10
    # nothing (ground included) is returned behind the wall inside its azimuth range
    p = pts[:n]
    az = np.arctan2(p[:, 1], p[:, 0])
    shadow = np.abs(az) < math.atan2(2.9, 9.5)
    assert np.all(p[shadow, 0] <= 9.5 + 0.01)


def test_points_beyond_range_are_dropped():
    tall = dict(length=2.0, width=4.0, height=20.0)
    b_in = world_box((80.0, 0.0), 0.0, tall["length"], tall["width"], tall["height"])
    b_out = world_box((90.0, 0.0), 0.0, tall["length"], tall["width"], tall["height"])
    _, n, hit = scan(b_in)
    assert (hit[:n] == 0).sum() > 0
    pts, n, hit = scan(b_out)
    assert (hit[:n] == 0).sum() == 0
    # a box straddling the range: its near face at 84 m is seen only by rays reaching it within 85 m
    b_edge = world_box((85.0, 0.0), 0.0, 2.0, 30.0, 30.0)
    pts, n, hit = scan(b_edge)
    p = pts[:n]
    assert (hit[:n] == 0).sum() > 0
    assert ranges(p).max() <= SPEC.range + 1e-3


def test_matches_brute_force_on_a_random_scene():
    rng = np.random.default_rng(7)
    spec = LidarSpec(channels=16, horizontal_resolution=256, x=0.7, y=-0.2)
    lidar = Lidar(spec)
    k = 40
    rows = []
    for _ in range(k):
        r, a = rng.uniform(2.0, 95.0), rng.uniform(-math.pi, math.pi)
        rows.append(world_box((r * math.cos(a), r * math.sin(a)), rng.uniform(-math.pi, math.pi),
                              rng.uniform(0.3, 20.0), rng.uniform(0.3, 12.0), rng.uniform(0.5, 25.0),
                              z_bottom=float(rng.choice([0.0, 0.0, 3.0]))))
    boxes = np.stack(rows)
    pts, n, hit = lidar.scan(POSE, boxes, return_hit=True)
    best, d = brute_force(spec, POSE, boxes)
    assert n == np.isfinite(best).sum()
    ref = best[np.isfinite(best)][:, None] * d[np.isfinite(best)]
    np.testing.assert_allclose(pts[:n, :3], ref, atol=1e-3)  # same rays, same order, same points


def test_fixed_size_output_count_and_capacity():
    pts, n = LIDAR.scan(POSE, None)
    assert pts.shape == (SPEC.channels * SPEC.horizontal_resolution, 4) and pts.dtype == np.float32
    assert isinstance(n, int) and 0 < n < len(pts)
    assert np.all(pts[n:] == 0) and np.all(pts[:n, 3] > 0)
    small = Lidar(LidarSpec(max_points=5000))
    p2, n2 = small.scan(POSE, None)
    assert p2.shape == (5000, 4) and n2 == 5000
    # the kept subset is a strided pick of the full scan, still exact ground points
    np.testing.assert_allclose(p2[:, 2], -SPEC.z, atol=0.01)
    assert np.unique(np.round(np.arctan2(p2[:, 1], p2[:, 0]), 3)).size > 500
    # empty (0, 7) box arrays are accepted
    p3, n3 = LIDAR.scan(POSE, np.zeros((0, 7)))
    assert n3 == n and np.array_equal(p3, pts)


def test_deterministic():
    boxes = np.stack([world_box((8.0, -3.0), 0.3, 4.6, 1.9, 1.5), world_box((-20.0, 10.0), 1.0, 20.0, 12.0, 14.0)])
    a = LIDAR.scan(POSE, boxes)
    b = LIDAR.scan(POSE, boxes)
    c = Lidar(LidarSpec()).scan(POSE, boxes.copy())
    assert a[1] == b[1] == c[1]
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[0], c[0])


def test_dropout_and_noise_off_by_default_and_working_when_on():
    assert SPEC.dropout_rate == 0.0 and SPEC.noise_std == 0.0 and SPEC.dropout_zero_intensity == 0.0
    _, n_full = LIDAR.scan(POSE, None, rng=np.random.default_rng(0))  # an rng changes nothing when off
    assert n_full == LIDAR.scan(POSE, None)[1]

    drop = Lidar(LidarSpec(dropout_rate=0.5))
    p1, n1 = drop.scan(POSE, None, rng=np.random.default_rng(1))
    p1b, n1b = drop.scan(POSE, None, rng=np.random.default_rng(1))
    assert n1 == n1b and np.array_equal(p1, p1b)  # reproducible from the Generator
    assert abs(n1 / n_full - 0.5) < 0.02
    np.testing.assert_allclose(p1[:n1, 2], -SPEC.z, atol=0.01)  # survivors are unchanged

    noisy = Lidar(LidarSpec(noise_std=0.1))
    p2, n2 = noisy.scan(POSE, None, rng=np.random.default_rng(2))
    clean, _ = LIDAR.scan(POSE, None)
    assert n2 == n_full
    r_noisy, r_clean = ranges(p2[:n2]), ranges(clean[:n_full])
    assert np.std(r_noisy - r_clean) == pytest.approx(0.1, rel=0.05)
    # noise is along the ray: directions are unchanged
    u1 = p2[:n2, :3] / r_noisy[:, None]
    u0 = clean[:n_full, :3] / r_clean[:, None]
    np.testing.assert_allclose(u1, u0, atol=1e-5)

    weak = Lidar(LidarSpec(dropout_zero_intensity=1.0, dropout_intensity_limit=math.exp(-0.004 * 20.0)))
    p3, n3 = weak.scan(POSE, None, rng=np.random.default_rng(3))
    assert 0 < n3 < n_full and ranges(p3[:n3]).max() <= 20.0 + 1e-3


def test_intensity_is_carla_attenuation_and_monotone():
    boxes = np.stack([world_box((15.0, 5.0), 0.2, 10.0, 8.0, 12.0), world_box((-40.0, -20.0), 0.0, 20.0, 10.0, 20.0)])
    pts, n = LIDAR.scan(POSE, boxes)
    r = ranges(pts[:n])
    np.testing.assert_allclose(pts[:n, 3], np.exp(-0.004 * r), rtol=1e-5)
    order = np.argsort(r)
    assert np.all(np.diff(pts[:n, 3][order].astype(np.float64)) <= 1e-7)
    assert np.all((pts[:n, 3] > 0) & (pts[:n, 3] <= 1))


def test_sensor_offset_and_frame_helpers():
    spec = LidarSpec(x=1.5, y=0.3, z=2.0)
    lidar = Lidar(spec)
    box = world_box((10.0, 0.0), 0.0, 2.0, 4.0, 5.0)
    pts, n, hit = lidar.scan(POSE, box[None], return_hit=True)
    p = pts[:n]
    np.testing.assert_allclose(p[hit[:n] == -1, 2], -2.0, atol=0.01)
    np.testing.assert_allclose(p[hit[:n] == 0, 0], 9.0 - 1.5, atol=0.01)
    e = sensor_to_ego(p, spec)
    np.testing.assert_allclose(e[hit[:n] == 0, 0], 9.0, atol=0.01)
    np.testing.assert_allclose(e[hit[:n] == -1, 2], 0.0, atol=0.01)
    np.testing.assert_allclose(e[:, 3], p[:, 3])
    np.testing.assert_allclose(ego_to_sensor(e, spec), p, atol=1e-5)


def test_sensor_inside_a_box_and_ego_roof():
    # the ego's own box (not in boxes_3d by default): the -30° channel hits its roof 1.73 m ahead
    ego = world_box((0.0, 0.0), 0.0, 4.9, 2.1, 1.5)
    pts, n, hit = scan(ego)
    p = pts[:n][hit[:n] == 0]
    assert len(p) > 0
    np.testing.assert_allclose(p[:, 2], 1.5 - SPEC.z, atol=1e-4)
    lowest = np.abs(np.arcsin(p[:, 2] / ranges(p)) - math.radians(-30)) < 1e-4
    np.testing.assert_allclose(np.hypot(p[lowest, 0], p[lowest, 1]), 1.0 / math.tan(math.radians(30)), atol=0.01)
    # a box enclosing the sensor returns nothing of itself (CARLA does not hit back faces)
    _, n2, hit2 = scan(world_box((0.0, 0.0), 0.0, 6.0, 6.0, 5.0))
    assert (hit2[:n2] == 0).sum() == 0


def test_boxes_3d_heights_and_labels():
    veh = np.array([[0, 0, 0, 4.6, 1.9], [10, 0, 0, 5.3, 2.1], [20, 0, 0, 8.0, 2.5], [30, 0, 0, 1.8, 0.7]], float)
    peds = np.array([[5, 5, 0, 0.5, 0.5]], float)
    bld = np.array([[50, 50, 0, 20, 10]] * 5, float)
    poles = np.array([[5, 9, 0, 0.4, 0.4]], float)
    b, lab = boxes_3d_from_arrays(veh, [0, 1, 2, 3], peds, bld, poles, with_labels=True)
    assert b.shape == (11, 7)
    np.testing.assert_allclose(b[:4, 6], [1.5, 2.0, 3.2, 1.6])
    assert b[4, 6] == 1.8 and b[-1, 6] == 6.0 and np.all(b[:, 5] == 0)
    h = b[5:10, 6]
    lo, hi = BUILDING_HEIGHT_RANGE_M
    assert np.all((h >= lo) & (h < hi)) and len(np.unique(h)) == 5
    np.testing.assert_array_equal(h, building_heights(np.arange(5)))  # deterministic per index
    assert list(lab) == [LABEL_VEHICLE] * 4 + [LABEL_PEDESTRIAN] + [LABEL_BUILDING] * 5 + [LABEL_POLE]
    hs = building_heights(np.arange(2000))
    assert hs.min() < 7.0 and hs.max() > 24.0  # spread over the whole range


def test_boxes_3d_from_world():
    from tt_envs.world import World, WorldConfig

    w = World(WorldConfig(town="town05", vehicles=20, pedestrians=10))
    w.reset(seed=0)
    b, lab = boxes_3d(w, with_labels=True)
    m = w.cmap
    assert len(b) == w.fleet.n + w.crowd.n + len(m.buildings) + len(m.poles)
    np.testing.assert_allclose(b[: w.fleet.n, :5], w.fleet.boxes())
    np.testing.assert_allclose(b[: w.fleet.n, 6], np.array([1.5, 2.0, 3.2, 1.6])[w.fleet.kind])
    assert np.all(b[lab == LABEL_PEDESTRIAN, 6] == 1.8) and np.all(b[lab == LABEL_POLE, 6] == 6.0)
    hb = b[lab == LABEL_BUILDING, 6]
    assert np.all((hb >= 6.0) & (hb < 25.0))
    assert len(boxes_3d(w, include_ego=True)) == len(b) + 1
    pts, n = Lidar().scan((w.ego.x, w.ego.y, w.ego.yaw), b)
    assert n > 0 and np.all(ranges(pts[:n]) <= 85.0 + 1e-3)


def test_spec_validation():
    with pytest.raises(ValueError):
        LidarSpec(channels=0)
    with pytest.raises(ValueError):
        LidarSpec(upper_fov=-40.0, lower_fov=-30.0)
    with pytest.raises(ValueError):
        LidarSpec(dropout_rate=1.5)
    with pytest.raises(ValueError):
        LIDAR.scan(POSE, np.zeros((3, 5)))
    s64 = LidarSpec(channels=64)
    assert s64.elevations[0] == pytest.approx(math.radians(10)) and s64.elevations[-1] == pytest.approx(math.radians(-30))
