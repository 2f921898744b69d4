"""Numbers of the CPU cameras (tt_envs.sensors.camera / scene / weather): projection, depth, occlusion,
sizes at the default resolution, traffic-light states, determinism, weathers; checked against the exposed
K / extrinsics and an independent brute-force 3-D ray caster."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.sensors import scene as S
from tt_envs.sensors.camera import (
    CAM_TO_CV,
    SKY_DEPTH_M,
    CameraRenderer,
    CameraSpec,
    default_rig,
    lidar2img,
)
from tt_envs.sensors.scene import DynamicScene, Prisms, StaticScene
from tt_envs.sensors.weather import DAYLIGHTS, WEATHERS, WeatherSpec

POSE = (123.4, -56.7, 0.7)  # an arbitrary world pose: every check is made in the ego frame
RIG = default_rig()
FRONT, LEFT, RIGHT, BACK = RIG


def to_world(ego_xy, yaw_rel=0.0, pose=POSE):
    x, y, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    ex, ey = ego_xy
    return np.array([x + c * ex - s * ey, y + s * ex + c * ey, yaw + yaw_rel])


def box(ego_xy, yaw_rel, length, width, pose=POSE):
    return np.concatenate([to_world(ego_xy, yaw_rel, pose), [length, width]])


def flat_scene(solids: Prisms | None = None, elevated: Prisms | None = None, half=250.0, ppm=2.0) -> StaticScene:
    n = int(2 * half * ppm)
    ground = np.full((n, n), S.M_ROAD, np.uint8)
    return StaticScene("flat", ground, (POSE[0] - half, POSE[1] - half), ppm, solids or Prisms.empty(),
                       elevated or Prisms.empty(), 1)


EMPTY = flat_scene()
R_EMPTY = CameraRenderer(EMPTY)


def render(dyn=None, scene=None, renderer=None, specs=None, **kw):
    r = renderer if renderer is not None else CameraRenderer(scene if scene is not None else EMPTY, specs or RIG)
    return r.render(POSE, dyn if dyn is not None else DynamicScene(), **kw)


def bbox(mask):
    rows, cols = np.nonzero(mask)
    assert len(rows), "expected some pixels"
    return rows.min(), rows.max(), cols.min(), cols.max()


def corners_3d(ego_xy, yaw_rel, length, width, z0, z1):
    c, s = math.cos(yaw_rel), math.sin(yaw_rel)
    out = []
    for sx in (-1, 1):
        for sy in (-1, 1):
            for z in (z0, z1):
                lx, ly = sx * length / 2, sy * width / 2
                out.append([ego_xy[0] + c * lx - s * ly, ego_xy[1] + s * lx + c * ly, z])
    return np.array(out)


def expected_pixel_box(spec, pts):
    uv, d = spec.project(pts)
    assert (d > 0).all()
    u, v = uv[:, 0], uv[:, 1]
    return (math.ceil(v.min() - 0.5), math.floor(v.max() - 0.5), math.ceil(u.min() - 0.5), math.floor(u.max() - 0.5))


# --------------------------------------------------------------------------------------------------
# Camera model
# --------------------------------------------------------------------------------------------------
def test_intrinsics_and_rig():
    assert [s.id for s in RIG] == ["front", "left", "right", "back"]
    assert [(s.x, s.y, s.z, s.yaw) for s in RIG] == [(1.5, 0, 2.5, 0), (0, -0.3, 2.5, -90), (0, 0.3, 2.5, 90),
                                                      (-1.6, 0, 2.5, 180)]
    assert all(s.fov == 150.0 for s in RIG)
    W, H = FRONT.width, FRONT.height
    f = W / (2 * math.tan(math.radians(75)))
    assert FRONT.focal == pytest.approx(f)
    assert f == pytest.approx(0.134 * W, rel=2e-3)
    np.testing.assert_allclose(FRONT.K, [[f, 0, W / 2], [0, f, H / 2], [0, 0, 1]])
    # the two size requirements, from the focal length alone
    assert f * 1.8 / 20.0 >= 6.0  # pedestrian 20 m ahead
    assert (f * 0.5 / 25.0) * (f * 1.2 / 25.0) >= 4.0  # traffic-light head 25 m ahead (px area)


@pytest.mark.parametrize("spec,point,depth", [
    (FRONT, (11.5, 0.0, 2.5), 10.0),
    (LEFT, (0.0, -10.3, 2.5), 10.0),
    (RIGHT, (0.0, 10.3, 2.5), 10.0),
    (BACK, (-11.6, 0.0, 2.5), 10.0),
])
def test_optical_axis_projects_to_image_centre(spec, point, depth):
    uv, d = spec.project(np.array(point))
    np.testing.assert_allclose(uv, [spec.width / 2, spec.height / 2], atol=1e-9)
    assert d == pytest.approx(depth)
    # camera x forward, y right, z up -> image u right, v down
    uv_r, _ = spec.project(np.array(point) + spec.rotation @ [0, 1, 0])
    uv_u, _ = spec.project(np.array(point) + spec.rotation @ [0, 0, 1])
    assert uv_r[0] > spec.width / 2 and uv_u[1] < spec.height / 2


def test_matrices_are_consistent():
    for spec in RIG + (CameraSpec("tilt", 1.0, 0.2, 2.0, 5.0, -12.0, 30.0),):
        np.testing.assert_allclose(spec.ego2cam @ spec.cam2ego, np.eye(4), atol=1e-12)
        k4 = np.eye(4)
        k4[:3, :3] = spec.K
        np.testing.assert_allclose(spec.ego2img, k4 @ CAM_TO_CV @ np.linalg.inv(spec.cam2ego), atol=1e-9)
        t = np.eye(4)
        t[2, 3] = 2.5
        np.testing.assert_allclose(lidar2img(spec), spec.ego2img @ t)
    # CARLA pitch is nose up: a level point straight ahead appears below the image centre
    up = CameraSpec("up", pitch=10.0)
    uv, _ = up.project(np.array([20.0, 0.0, 2.5]))
    assert uv[1] > up.height / 2


# --------------------------------------------------------------------------------------------------
# Geometry of the rendering
# --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("spec_i,ego_xy,yaw_rel", [(0, (12.0, 3.0), 0.3), (2, (1.0, 9.0), 1.2), (1, (-2.0, -7.0), -0.4),
                                                   (3, (-14.0, 1.5), 2.0)])
def test_box_appears_at_predicted_pixels(spec_i, ego_xy, yaw_rel):
    spec = RIG[spec_i]
    dyn = DynamicScene(vehicles=box(ego_xy, yaw_rel, 4.6, 1.9)[None], vehicle_kind=np.array([0]))
    out = render(dyn, renderer=R_EMPTY)
    sem = out[spec.id]["semantic"]
    got = bbox(sem == S.SEM_VEHICLE)
    want = expected_pixel_box(spec, corners_3d(ego_xy, yaw_rel, 4.6, 1.9, 0.0, 1.5))
    assert np.abs(np.array(got) - np.array(want)).max() <= 1, (got, want)
    # the other cameras: where the box projects outside a camera's image, nothing is drawn
    for other in RIG:
        uv, d = other.project(corners_3d(ego_xy, yaw_rel, 4.6, 1.9, 0.0, 1.5))
        outside = (d <= 0).all() or (uv[:, 0] < 0).all() or (uv[:, 0] > other.width).all()
        if outside:
            assert not (out[other.id]["semantic"] == S.SEM_VEHICLE).any()


def test_flat_ground_depth_is_analytic():
    out = render(renderer=R_EMPTY)
    for spec in RIG:
        d = out[spec.id]["depth"]
        sem = out[spec.id]["semantic"]
        f, cy, z = spec.focal, spec.height / 2, spec.z
        v = np.arange(spec.height) + 0.5
        below = v > cy
        want = z * f / (v[below] - cy)
        np.testing.assert_allclose(d[below], np.repeat(np.minimum(want, SKY_DEPTH_M)[:, None], spec.width, 1), rtol=1e-2)
        sub = d[below][:, ::97]
        np.testing.assert_allclose(sub, np.broadcast_to(np.minimum(want, SKY_DEPTH_M)[:, None], sub.shape), rtol=1e-5)
        assert (d[~below] == SKY_DEPTH_M).all()
        assert (sem[~below] == S.SEM_OTHER).all()
        # road inside the 500 m test raster, grass (class other) beyond it
        rng_m = d * np.hypot(1.0, (np.arange(spec.width) + 0.5 - spec.width / 2) / f)[None, :]
        assert (sem[rng_m < 240] == S.SEM_ROAD).all()
        assert (sem[(rng_m > 360) & (d < SKY_DEPTH_M)] == S.SEM_OTHER).all()
    # the pixel 30 rows below the centre of the front camera sees the ground 2.5 f / 30 m ahead
    assert out["front"]["depth"][FRONT.height // 2 + 30, 100] == pytest.approx(2.5 * FRONT.focal / 30.5, rel=1e-4)


def test_near_box_hides_far_box():
    # a pedestrian 6 m ahead of the front camera in front of a truck 15 m ahead on the same bearing
    dyn = DynamicScene(vehicles=box((16.5, 0.0), 0.0, 8.0, 2.5)[None], vehicle_kind=np.array([2]),
                       pedestrians=box((7.5, 0.0), 0.0, 0.5, 0.5)[None])
    out = render(dyn, renderer=R_EMPTY)["front"]
    sem, dep = out["semantic"], out["depth"]
    r0, r1, c0, c1 = expected_pixel_box(FRONT, corners_3d((7.5, 0.0), 0.0, 0.5, 0.5, 0.0, 1.8))
    inner = (slice(r0 + 1, r1), slice(c0 + 1, c1))
    assert (sem[inner] == S.SEM_PEDESTRIAN).all()
    np.testing.assert_allclose(dep[inner], 7.5 - 0.25 - 1.5, rtol=1e-4)
    # the truck shows above and beside the pedestrian at its own depth (12.5 - 1.5 m to its rear face)
    truck = sem == S.SEM_VEHICLE
    assert truck[: r0 - 1].any() and truck[:, c1 + 2:].any()
    np.testing.assert_allclose(dep[truck & (np.arange(FRONT.height)[:, None] < FRONT.height // 2)], 12.5 - 1.5, rtol=1e-3)
    # without the pedestrian the truck is behind every pixel it covered (above the truck's ground contact)
    out2 = render(DynamicScene(vehicles=dyn.vehicles, vehicle_kind=dyn.vehicle_kind), renderer=R_EMPTY)["front"]
    contact = int(FRONT.height / 2 + 2.5 * FRONT.focal / 11.0 - 0.5)
    assert (out2["semantic"][r0 + 1:contact, c0 + 1:c1] == S.SEM_VEHICLE).all()


def test_back_camera_sees_a_box_behind_and_the_front_does_not():
    dyn = DynamicScene(vehicles=box((-12.0, 0.0), 0.0, 4.6, 1.9)[None])
    out = render(dyn, renderer=R_EMPTY)
    assert (out["back"]["semantic"] == S.SEM_VEHICLE).sum() > 200
    assert not (out["front"]["semantic"] == S.SEM_VEHICLE).any()


def test_ego_roof_is_drawn_when_given():
    ego = box((0.0, 0.0), 0.0, 4.9, 2.1)
    out = render(DynamicScene(ego=ego), renderer=R_EMPTY)
    for spec in RIG:
        sem, dep = out[spec.id]["semantic"], out[spec.id]["depth"]
        assert sem[-1, spec.width // 2] == S.SEM_VEHICLE  # straight down: the roof, 1 m below the camera
        assert (sem[: spec.height // 2] != S.SEM_VEHICLE).all()
        v = spec.height - 0.5
        assert dep[-1, spec.width // 2] == pytest.approx((2.5 - 1.5) * spec.focal / (v - spec.height / 2), rel=1e-4)
    r = CameraRenderer(EMPTY, draw_ego=False)
    assert not (r.render(POSE, DynamicScene(ego=ego))["front"]["semantic"] == S.SEM_VEHICLE).any()


# --------------------------------------------------------------------------------------------------
# Against an independent ray caster
# --------------------------------------------------------------------------------------------------
def raycast(spec: CameraSpec, rows, cols, prisms_ego):
    """Brute force: depth along the optical axis and index of the hit (-1 ground, -2 sky) per pixel."""
    f, cx, cy = spec.focal, spec.width / 2, spec.height / 2
    d_cam = np.stack([np.ones(len(rows)), (cols + 0.5 - cx) / f, -(rows + 0.5 - cy) / f], axis=1)
    d = d_cam @ spec.rotation.T  # ego frame, scaled so that the optical-axis component is 1
    o = np.array([spec.x, spec.y, spec.z])
    best = np.full(len(rows), np.inf)
    hit = np.full(len(rows), -2)
    with np.errstate(divide="ignore", invalid="ignore"):
        tg = np.where(d[:, 2] < 0, -o[2] / d[:, 2], np.inf)
    best = np.where(tg < best, tg, best)
    hit[np.isfinite(tg)] = -1
    for k, (x, y, yaw, length, width, z0, z1) in enumerate(prisms_ego):
        c, s = math.cos(yaw), math.sin(yaw)
        rel = o - [x, y, 0.0]
        ob = np.array([c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1], rel[2]])
        db = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]], axis=1)
        lo, hi = np.array([-length / 2, -width / 2, z0]), np.array([length / 2, width / 2, z1])
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = (lo - ob) / db, (hi - ob) / db
        tmin = np.nanmax(np.minimum(t1, t2), axis=1)
        tmax = np.nanmin(np.maximum(t1, t2), axis=1)
        tin = np.maximum(tmin, 1e-6)
        ok = (tmax > tin) & (tin < best)
        best = np.where(ok, tin, best)
        hit[ok] = k
    # t is the depth (the ray's optical-axis component is 1 in the camera frame)
    return np.where(hit == -2, SKY_DEPTH_M, best), hit


def test_matches_a_brute_force_ray_caster():
    rng = np.random.default_rng(7)
    # ground prisms (vehicles, pedestrians, buildings), one long wall alongside the ego reaching behind
    # the cameras (near-plane clipping), and elevated lamp heads (their bottom faces)
    objs, kinds = [], []
    for _ in range(24):
        r, a = rng.uniform(4, 40), rng.uniform(-math.pi, math.pi)
        objs.append((r * math.cos(a), r * math.sin(a), rng.uniform(-3, 3), rng.uniform(0.5, 9), rng.uniform(0.5, 3), 0.0,
                     rng.uniform(0.8, 6.0)))
    objs.append((0.0, 4.5, 0.05, 30.0, 1.0, 0.0, 3.0))
    objs.append((3.0, -3.0, 0.0, 2.0, 2.0, 3.5, 4.0))  # elevated, above the camera: bottom face
    objs.append((9.0, 2.0, 0.4, 1.0, 1.5, 1.0, 2.0))  # elevated, below the camera: top face
    # drop overlapping footprints (the renderer assumes disjoint solids, like the simulator)
    from tt_envs.geometry import pairwise_overlap_matrix

    b = np.array([[o[0], o[1], o[2], o[3] + 0.3, o[4] + 0.3] for o in objs])
    ov = pairwise_overlap_matrix(b)
    keep = []
    for i in range(len(objs)):
        if objs[i][5] > 0 or not any(ov[i, j] for j in keep if objs[j][5] == 0):
            keep.append(i)
    objs = [objs[i] for i in keep]
    ground = [o for o in objs if o[5] == 0.0]
    elev = [o for o in objs if o[5] > 0.0]
    solids = Prisms.make(np.array([box(o[:2], o[2], o[3], o[4]) for o in ground]), 0.0, [o[6] for o in ground],
                         S.B_FACADE0, S.STYLE_PLAIN)
    el = Prisms.make(np.array([box(o[:2], o[2], o[3], o[4]) for o in elev]), [o[5] for o in elev],
                     [o[6] for o in elev], S.B_POLE, S.ELEV_LAMP)
    sc = flat_scene(solids, el)
    order = ground + elev
    specs = RIG + (CameraSpec("tilt", 0.5, 0.0, 2.2, 3.0, -14.0, 35.0, 320, 160, 120.0),)
    out = CameraRenderer(sc, specs).render(POSE, DynamicScene())
    for spec in specs:
        n = 4000
        rows, cols = rng.integers(0, spec.height, n), rng.integers(0, spec.width, n)
        want_d, want_hit = raycast(spec, rows, cols, order)
        got_d = out[spec.id]["depth"][rows, cols]
        got_s = out[spec.id]["semantic"][rows, cols]
        want_s = np.where(want_hit == -2, S.SEM_OTHER, np.where(want_hit == -1, S.SEM_ROAD,
                          np.where(want_hit >= len(ground), S.SEM_POLE, S.SEM_BUILDING)))
        # tilted cameras go through a nearest-neighbour warp of a level virtual camera: solids' depth is
        # that of a neighbouring virtual pixel (ground and sky depth stay exact)
        agree = (got_s == want_s) & np.isclose(got_d, want_d, rtol=2e-3 if spec.level else 2e-2)
        # pixels whose centre ray grazes an edge may legitimately differ
        need = 0.995 if spec.level else 0.97
        assert agree.mean() >= need, (spec.id, agree.mean())


# --------------------------------------------------------------------------------------------------
# Sizes at the default resolution, traffic lights
# --------------------------------------------------------------------------------------------------
def test_pedestrian_20m_ahead_is_at_least_6px_tall():
    for dy in (0.0, 0.13, 0.37):
        dyn = DynamicScene(pedestrians=box((1.5 + 20.0, dy), 0.0, 0.5, 0.5)[None])
        sem = render(dyn, renderer=R_EMPTY)["front"]["semantic"]
        r0, r1, _, _ = bbox(sem == S.SEM_PEDESTRIAN)
        assert r1 - r0 + 1 >= 6
        assert r1 - r0 + 1 == pytest.approx(FRONT.focal * 1.8 / 20.0, abs=1.5)


def light_scene(ahead=25.0, lateral=0.0):
    d, w, h = S.TL_HEAD_SIZE_M
    head = Prisms.make(box((1.5 + ahead, lateral), 0.0, d, w)[None], S.TL_POLE_HEIGHT_M, S.TL_POLE_HEIGHT_M + h,
                       S.B_TL_POLE, S.ELEV_TL_HEAD, 0)
    pole = Prisms.make(box((1.5 + ahead, lateral), 0.0, 0.25, 0.25)[None], 0.0, S.TL_POLE_HEIGHT_M, S.B_TL_POLE,
                       S.STYLE_PLAIN)
    return flat_scene(pole, head)


COLOURED = (S.SEM_TRAFFIC_LIGHT_RED, S.SEM_TRAFFIC_LIGHT_YELLOW, S.SEM_TRAFFIC_LIGHT_GREEN)


def test_traffic_light_head_25m_covers_4px_and_its_label_follows_the_state():
    r = CameraRenderer(light_scene(25.0, 0.3))
    for state, label in ((2, S.SEM_TRAFFIC_LIGHT_RED), (1, S.SEM_TRAFFIC_LIGHT_YELLOW), (0, S.SEM_TRAFFIC_LIGHT_GREEN)):
        out = r.render(POSE, DynamicScene(approach_states=np.array([state])))["front"]
        sem = out["semantic"]
        assert (sem == label).sum() >= 4
        assert not np.isin(sem, [c for c in COLOURED if c != label]).any()
        # the lit lamp is there in the RGB image: its colour dominates the pixel
        px = out["rgb"][sem == label].astype(int)
        chan = {S.SEM_TRAFFIC_LIGHT_RED: 0, S.SEM_TRAFFIC_LIGHT_GREEN: 1}.get(label)
        if chan is not None:
            assert (px[:, chan] > 200).any()
    out = r.render(POSE, DynamicScene(approach_states=np.array([3])))["front"]
    assert not np.isin(out["semantic"], COLOURED).any()
    assert (out["semantic"] == S.SEM_TRAFFIC_LIGHT).sum() >= 4
    # seen from behind, the head is not coloured
    back = r.render(to_world((1.5 + 50.0, 0.3), math.pi)[:3], DynamicScene(approach_states=np.array([2])))
    assert not np.isin(back["front"]["semantic"], COLOURED).any()


def test_town_lights_face_their_approach():
    from tt_envs.towns import get_town

    m = get_town("town01")
    sc = S.static_scene(m)
    assert S.static_scene(m) is sc  # cached per map
    r = CameraRenderer(sc, (FRONT,))
    sig = np.nonzero(m.approach_control == 1)[0]
    for a in sig[:3]:
        d = m.approach_direction[a]
        stop = m.approach_stop_line[a]
        lane_mid = stop[0] + (stop[1] - stop[0]) * 0.75  # in the rightmost lane
        p = lane_mid - d * 20.0
        pose = (p[0], p[1], math.atan2(d[1], d[0]))
        states = np.full(len(m.approach_control), 0)
        states[a] = 2
        sem = r.render(pose, DynamicScene(approach_states=states))["front"]["semantic"]
        assert (sem == S.SEM_TRAFFIC_LIGHT_RED).sum() >= 4
        assert (sem == S.SEM_ROAD).any() and (sem == S.SEM_ROAD_LINE).any()


# --------------------------------------------------------------------------------------------------
# Determinism, outputs, weathers
# --------------------------------------------------------------------------------------------------
def busy_dynamic(n=40, seed=3):
    rng = np.random.default_rng(seed)
    v = np.array([box((rng.uniform(-40, 40), rng.uniform(-40, 40)), rng.uniform(-3, 3), 4.6, 1.9) for _ in range(n)])
    p = np.array([box((rng.uniform(-30, 30), rng.uniform(-30, 30)), 0.0, 0.5, 0.5) for _ in range(n // 2)])
    return DynamicScene(vehicles=v, vehicle_kind=rng.integers(0, 4, n), pedestrians=p,
                        ego=box((0.0, 0.0), 0.0, 4.9, 2.1), approach_states=np.array([2]))


def test_determinism():
    sc = light_scene(12.0)
    dyn = busy_dynamic()
    a = CameraRenderer(sc).render(POSE, dyn, copy=True)
    r = CameraRenderer(sc)
    b = r.render(POSE, dyn, copy=True)
    r.render(to_world((30.0, 5.0), 1.0)[:3], busy_dynamic(seed=9))  # something else in between
    c = r.render(POSE, dyn, copy=True)
    for cam in a:
        for k in ("rgb", "depth", "semantic"):
            assert np.array_equal(a[cam][k], b[cam][k]) and np.array_equal(a[cam][k], c[cam][k])


def test_outputs_flag_and_copies():
    dyn = busy_dynamic()
    r = CameraRenderer(light_scene(12.0))
    full = r.render(POSE, dyn, copy=True)
    only = r.render(POSE, dyn, outputs=("semantic",))
    assert set(only["front"]) == {"semantic"}
    for cam in full:
        assert np.array_equal(only[cam]["semantic"], full[cam]["semantic"])
    d = r.render(POSE, dyn, outputs=["depth"])
    assert set(d["back"]) == {"depth"} and np.array_equal(d["back"]["depth"], full["back"]["depth"])
    rgb = r.render(POSE, dyn, outputs=("rgb",), copy=True)["left"]["rgb"]
    assert rgb.shape == (FRONT.height, FRONT.width, 3) and rgb.dtype == np.uint8 and rgb.flags.c_contiguous
    assert np.array_equal(rgb, full["left"]["rgb"])
    assert full["front"]["depth"].dtype == np.float32 and full["front"]["semantic"].dtype == np.uint8
    with pytest.raises(ValueError):
        r.render(POSE, dyn, outputs=("lidar",))


def test_weathers():
    names = [(w, d) for w in WEATHERS for d in DAYLIGHTS]
    assert len(names) == 42
    specs = {n: WeatherSpec.from_names(*n) for n in names}
    assert WeatherSpec.from_preset("WetCloudySunset") == specs[("WetCloudy", "Sunset")]
    assert WeatherSpec.from_names("Clear", "Noon").is_neutral and WeatherSpec().is_neutral
    with pytest.raises(ValueError):
        WeatherSpec.from_names("Snow", "Noon")
    with pytest.raises(ValueError):
        WeatherSpec.from_preset("ClearMidnight")
    dyn = busy_dynamic()
    r = CameraRenderer(light_scene(12.0))
    base = r.render(POSE, dyn, copy=True)
    same = r.render(POSE, dyn, weather=WeatherSpec.from_names("Clear", "Noon"), copy=True)
    assert np.array_equal(base["front"]["rgb"], same["front"]["rgb"])
    night = r.render(POSE, dyn, weather=specs[("Cloudy", "Night")], copy=True)
    rain = r.render(POSE, dyn, weather=specs[("HardRain", "Noon")], copy=True)
    for cam in base:
        for w in (night, rain):
            assert np.array_equal(w[cam]["semantic"], base[cam]["semantic"])
            assert np.array_equal(w[cam]["depth"], base[cam]["depth"])
    assert night["front"]["rgb"].mean() < 0.3 * base["front"]["rgb"].mean()
    # the red lamp still glows at night
    lamp = night["front"]["semantic"] == S.SEM_TRAFFIC_LIGHT_RED
    assert (night["front"]["rgb"][lamp][:, 0] > 200).any()
    # rain: the far ground fades towards the fog colour, so the contrast of far pixels drops
    d = base["front"]["depth"]
    far = (d > 60) & (d < SKY_DEPTH_M)
    assert rain["front"]["rgb"][far].std() < base["front"]["rgb"][far].std()
    for n in names:  # every look builds
        assert specs[n].look(S.PALETTE).lut.shape == (256, 3)


def test_the_rig_is_data_without_the_renderer():
    """Students and the dataset import the rig (tt_envs.sensors.rig): it must not load OpenCV, and the
    renderer module re-exports the same objects."""
    import subprocess
    import sys

    import tt_envs.sensors.camera as camera
    import tt_envs.sensors.rig as rig

    out = subprocess.run([sys.executable, "-c", "import sys, tt_envs.sensors.rig; print('cv2' in sys.modules)"],
                         capture_output=True, text=True, check=True).stdout.strip()
    assert out == "False"
    assert camera.default_rig is rig.default_rig and camera.CameraSpec is rig.CameraSpec
    assert [c.id for c in rig.default_rig()] == ["front", "left", "right", "back"]


def test_suite_config_names_the_bad_field():
    from tt_envs.sensors.suite import SuiteConfig

    SuiteConfig()  # the defaults are valid
    for kw, field in [({"camera_outputs": ("rgb", "x")}, "camera_outputs"), ({"cameras": []}, "cameras"),
                      ({"lidar": 3}, "lidar"), ({"weather": "ClearNoon"}, "weather")]:
        with pytest.raises(ValueError, match=f"SuiteConfig.{field}"):
            SuiteConfig(**kw)
