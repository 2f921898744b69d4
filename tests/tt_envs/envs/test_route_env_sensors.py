"""ThinkTwice-Route-v0 with the sensor suite: geometry shared by cameras and LiDAR, keys, costs."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import tt_envs  # noqa: F401
from tt_envs.sensors.suite import carla_depth, carla_image, carla_semantic, decode_carla_depth

KW = dict(town="town05", vehicles=60, pedestrians=20, route_length=(200.0, 400.0))


@pytest.fixture(scope="module")
def driven():
    env = gym.make("ThinkTwice-Route-v0", render_mode="rgb_array", **KW)
    obs, _ = env.reset(seed=5)
    for _ in range(15):
        obs, *_ = env.step(np.array([0.5, 0.0, 0.0], np.float32))
    return env, obs


def test_keys_and_shapes(driven):
    env, obs = driven
    assert set(obs["cameras"]) == {"front", "left", "right", "back"}
    for d in obs["cameras"].values():
        assert d["rgb"].shape == (320, 640, 3) and d["rgb"].dtype == np.uint8
        assert d["depth"].shape == (320, 640) and d["depth"].dtype == np.float32
        assert d["semantic"].shape == (320, 640)
    n = int(obs["lidar"]["count"][0])
    assert 1000 < n <= obs["lidar"]["points"].shape[0]
    assert np.all(obs["lidar"]["points"][n:] == 0)
    assert env.observation_space.contains(obs)


def test_lidar_points_land_on_pixels_with_matching_depth(driven):
    """LiDAR points projected through the exposed calibration hit pixels whose depth agrees (2 %)."""
    env, obs = driven
    calib = env.unwrapped.calibration()
    n = int(obs["lidar"]["count"][0])
    pts = obs["lidar"]["points"][:n, :3].astype(np.float64)
    checked = 0
    for cid in ("front", "back"):
        m = calib[cid]["lidar2img"]
        h = np.concatenate([pts, np.ones((n, 1))], axis=1) @ m.T
        z = h[:, 2]
        ok = z > 1.0
        u = h[ok, 0] / z[ok]
        v = h[ok, 1] / z[ok]
        depth = obs["cameras"][cid]["depth"]
        H, W = depth.shape
        inside = (u >= 1) & (u < W - 1) & (v >= 1) & (v < H - 1)
        ui, vi, zi = u[inside].astype(int), v[inside].astype(int), z[ok][inside]
        # compare where the 3x3 neighbourhood is smooth (away from object edges)
        patch = np.stack([depth[vi + dv, ui + du] for dv in (-1, 0, 1) for du in (-1, 0, 1)], axis=1)
        smooth = (patch.max(1) - patch.min(1)) < 0.05 * patch.mean(1)
        rel = np.abs(depth[vi, ui][smooth] - zi[smooth]) / zi[smooth]
        assert len(rel) > 200, cid
        assert np.quantile(rel, 0.95) < 0.02, (cid, np.quantile(rel, 0.95))
        checked += len(rel)
    assert checked > 500


def test_unrequested_sensors_are_absent_and_free():
    env = gym.make("ThinkTwice-Route-v0", cameras=("front",), camera_outputs=("semantic",), lidar_channels=0, **KW)
    obs, _ = env.reset(seed=1)
    assert set(obs["cameras"]) == {"front"} and set(obs["cameras"]["front"]) == {"semantic"}
    assert "lidar" not in obs
    env.step(np.zeros(3, np.float32))
    assert env.unwrapped.sensors.lidar is None


def test_same_seed_same_images():
    def run():
        env = gym.make("ThinkTwice-Route-v0", cameras=("front",), lidar_channels=16, **KW)
        obs, _ = env.reset(seed=9)
        for _ in range(5):
            obs, *_ = env.step(np.array([0.4, 0.0, 0.0], np.float32))
        return obs

    a, b = run(), run()
    for k in ("rgb", "depth", "semantic"):
        assert np.array_equal(a["cameras"]["front"][k], b["cameras"]["front"][k])
    assert np.array_equal(a["lidar"]["points"], b["lidar"]["points"])


def test_dashboard(driven):
    env, _ = driven
    img = env.render()
    assert img.shape == (320, 960, 3) and img.dtype == np.uint8 and img.std() > 10


def test_carla_layouts():
    rgb = np.zeros((2, 3, 3), np.uint8)
    rgb[..., 0] = 200  # red
    bgra = carla_image(rgb)
    assert bgra.shape == (2, 3, 4) and bgra[0, 0].tolist() == [0, 0, 200, 255]
    d = np.array([[1.0, 12.5, 999.0]], np.float32)
    assert np.allclose(decode_carla_depth(carla_depth(d)), d, rtol=1e-5, atol=1e-4)
    sem = carla_semantic(np.array([[7]], np.uint8))  # vehicle
    assert sem[0, 0, 2] == 10  # CARLA's vehicle tag


def test_bad_sensor_keys_are_named():
    with pytest.raises(ValueError, match="cameras"):
        gym.make("ThinkTwice-Route-v0", cameras=("roof",), **KW)
    with pytest.raises(ValueError, match="weather"):
        gym.make("ThinkTwice-Route-v0", weather="Sunny", **KW)


def test_scenario_props_are_seen_by_the_sensors():
    """Scenario 3's occluding prop is a solid for the LiDAR and the cameras (a parked van)."""
    from tt_envs.leaderboard.benchmarks import load_benchmarks
    from tt_envs.sensors.lidar import boxes_3d
    from tt_envs.sensors.scene import DynamicScene

    suite = load_benchmarks().suite("town05_long")
    rid, entries = next((r, e) for r, e in suite.scenario_defs.items() if any(s.type == 3 for s in e))
    route = suite.route(rid)
    env = gym.make("ThinkTwice-Route-v0", town="town05", vehicles=10, pedestrians=5, cameras=("front",), lidar_channels=8)
    env.reset(seed=0, options={"route": route.keypoints, "scenarios": [s.as_json() for s in entries if s.type == 3]})
    w = env.unwrapped.world
    props = w.scenario_props()
    assert len(props) >= 1
    b = boxes_3d(w)
    assert any(np.allclose(row[:5], p) for p in props for row in b)
    dyn = DynamicScene.from_world(w)
    assert len(dyn.vehicles) == w.fleet.n + len(props)


def test_agent_input_data_serves_cameras_and_lidar_in_carla_layouts():
    from tt_envs.world import World, WorldConfig
    from tt_leaderboard.sensor_interface import SensorInterface

    w = World(WorldConfig(town="town01", vehicles=10, pedestrians=5))
    w.reset(0)
    pose = {"x": 1.5, "y": 0.0, "z": 2.5, "roll": 0.0, "pitch": 0.0, "yaw": 0.0, "width": 320, "height": 160, "fov": 100.0}
    specs = [
        {"type": "sensor.camera.rgb", "id": "rgb", **pose},
        {"type": "sensor.camera.depth", "id": "depth", **pose},
        {"type": "sensor.camera.semantic_segmentation", "id": "sem", **pose},
        {"type": "sensor.lidar.ray_cast", "id": "lidar", "x": 0.0, "y": 0.0, "z": 2.5, "roll": 0.0, "pitch": 0.0, "yaw": 0.0,
         "channels": 32, "range": 85.0, "points_per_second": 320000, "rotation_frequency": 10.0, "upper_fov": 10.0, "lower_fov": -30.0},
    ]
    data = SensorInterface(specs).read(w)
    rgb, depth, sem, lidar = (data[k][1] for k in ("rgb", "depth", "sem", "lidar"))
    assert rgb.shape == (160, 320, 4) and rgb.dtype == np.uint8 and np.all(rgb[..., 3] == 255)
    d = decode_carla_depth(depth)
    assert 0.5 < d[-1].min() < 20.0 and d[0].max() == pytest.approx(1000.0, rel=1e-4)  # ground near, sky far
    assert set(np.unique(sem[..., 2])) <= {0, 1, 3, 4, 5, 6, 7, 8, 10, 12, 18}  # CARLA CityScapes tags
    assert lidar.ndim == 2 and lidar.shape[1] == 4 and lidar.dtype == np.float32 and len(lidar) > 1000
    assert np.all(np.hypot(lidar[:, 0], lidar[:, 1]) <= 85.0 + 1e-3)
