"""Cameras and LiDAR for the agent API, in CARLA's raw layouts.

An agent's sensor specs (CARLA style: ``type, id, x, y, z, roll, pitch, yaw, width, height, fov``;
LiDAR ``channels, range, upper_fov, lower_fov, points_per_second, rotation_frequency``) become
renderers cached per world; RGB, depth and semantic cameras at the same pose and resolution share one
render per tick. Data: RGB → (H, W, 4) BGRA uint8; depth → CARLA's encoded BGRA depth image;
semantic → BGRA with the CityScapes tag in R; LiDAR → (N, 4) float32 ``[x, y, z, intensity]`` of
the valid points (sensor frame), like ``carla.LidarMeasurement``.
"""

from __future__ import annotations

import weakref
from typing import Any

import numpy as np

from tt_envs.sensors.camera import CameraRenderer, CameraSpec
from tt_envs.sensors.lidar import Lidar, LidarSpec, boxes_3d
from tt_envs.sensors.scene import static_scene
from tt_envs.sensors.suite import carla_depth, carla_image, carla_semantic

CAMERA_TYPES = {
    "sensor.camera.rgb": "rgb",
    "sensor.camera.depth": "depth",
    "sensor.camera.semantic_segmentation": "semantic",
}
LIDAR_TYPE = "sensor.lidar.ray_cast"
#: CARLA's default LiDAR rotation frequency (Hz) when a spec gives points_per_second only.
DEFAULT_ROTATION_HZ = 10.0

_CACHE: "weakref.WeakKeyDictionary[Any, dict]" = weakref.WeakKeyDictionary()


def _state(world) -> dict:
    st = _CACHE.setdefault(world, {"renderers": {}, "lidars": {}, "frames": {}})
    tick = (world.episode, world.frame)
    if st.get("tick") != tick:
        st["tick"], st["frames"] = tick, {}
    return st


def _camera_key(spec: dict) -> tuple:
    return tuple(float(spec.get(k, 0.0)) for k in ("x", "y", "z", "roll", "pitch", "yaw")) + (
        int(spec.get("width", 640)),
        int(spec.get("height", 320)),
        float(spec.get("fov", 150.0)),
    )


def _camera(world, spec: dict) -> Any:
    out = CAMERA_TYPES[spec["type"]]
    st = _state(world)
    key = _camera_key(spec)
    if key not in st["renderers"]:
        x, y, z, roll, pitch, yaw, w, h, fov = key
        cam = CameraSpec("cam", x, y, z, roll, pitch, yaw, w, h, fov)
        st["renderers"][key] = CameraRenderer(static_scene(world.cmap), (cam,))
    if key not in st["frames"]:
        st["frames"][key] = st["renderers"][key].render_world(world, weather=world.camera_weather)["cam"]
    img = st["frames"][key][out]
    if out == "rgb":
        return carla_image(img)
    if out == "depth":
        return carla_depth(img)
    return carla_semantic(img)


def _lidar(world, spec: dict) -> np.ndarray:
    st = _state(world)
    channels = int(spec.get("channels", 32))
    pps = spec.get("points_per_second")
    hz = float(spec.get("rotation_frequency", DEFAULT_ROTATION_HZ))
    horizontal = int(round(float(pps) / hz / channels)) if pps else 1024
    ls = LidarSpec(
        id=str(spec["id"]),
        x=float(spec.get("x", 0.0)),
        y=float(spec.get("y", 0.0)),
        z=float(spec.get("z", 2.5)),
        channels=channels,
        upper_fov=float(spec.get("upper_fov", 10.0)),
        lower_fov=float(spec.get("lower_fov", -30.0)),
        horizontal_resolution=max(horizontal, 1),
        range=float(spec.get("range", 85.0)),
    )
    if ls not in st["lidars"]:
        st["lidars"][ls] = Lidar(ls)
    e = world.ego
    pts, n = st["lidars"][ls].scan((e.x, e.y, e.yaw), boxes_3d(world))
    return pts[:n].copy()


def register_all(register) -> None:
    """Register the camera and LiDAR providers with ``register(type, fn)``."""
    for t in CAMERA_TYPES:
        register(t, _camera)
    register(LIDAR_TYPE, _lidar)
