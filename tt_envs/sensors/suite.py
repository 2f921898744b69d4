"""The sensor suite of a world: cameras (RGB, depth, semantics), LiDAR, GNSS/IMU, BEV, rendered once
per tick on demand.

:class:`SensorSuite` is the one place that knows which sensors a consumer asked for: the
``ThinkTwice-Route-v0`` observation and the agent API's ``input_data`` both read from it, so a
sensor nobody asked for is never rendered, and one asked for twice in a tick is rendered once.
:func:`carla_image` / :func:`carla_depth` / :func:`carla_semantic` give the CARLA raw layouts
(BGRA images; depth encoded in R, G, B as CARLA does; the semantic tag in R).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tt_envs.sensors.camera import CameraRenderer
from tt_envs.sensors.lidar import Lidar, LidarSpec, boxes_3d
from tt_envs.sensors.rig import OUTPUTS, CameraSpec, default_rig
from tt_envs.sensors.scene import CARLA_SEMANTIC_IDS, static_scene
from tt_envs.sensors.weather import WeatherSpec

#: CARLA encodes depth as (R + G·256 + B·256²) / (256³ − 1) · 1000 m.
CARLA_DEPTH_FAR_M = 1000.0


@dataclass(frozen=True)
class SuiteConfig:
    """Which sensors to render. ``cameras`` empty and ``lidar`` None render nothing but the BEV.

    A frozen dataclass like the specs it holds (:class:`CameraSpec`, :class:`LidarSpec`,
    :class:`WeatherSpec`, the BEV's ``BevConfig``), not a pydantic model as the user-facing configs
    are: these are immutable, hashable values that the renderers build per world and key caches on;
    each checks its fields in ``__post_init__`` with the same kind of error (field name and value).
    The user-facing configs that hold them (the env config, a collection's schema) are pydantic."""

    cameras: tuple[CameraSpec, ...] = field(default_factory=default_rig)
    camera_outputs: tuple[str, ...] = ("rgb", "depth", "semantic")
    lidar: LidarSpec | None = field(default_factory=LidarSpec)
    weather: WeatherSpec = field(default_factory=WeatherSpec)

    def __post_init__(self) -> None:
        if not isinstance(self.cameras, tuple) or not all(isinstance(c, CameraSpec) for c in self.cameras):
            raise ValueError(f"SuiteConfig.cameras: expected a tuple of CameraSpec, got {self.cameras!r}")
        ids = [c.id for c in self.cameras]
        if len(set(ids)) != len(ids):
            raise ValueError(f"SuiteConfig.cameras: camera ids must be unique, got {ids}")
        bad = [o for o in self.camera_outputs if o not in OUTPUTS]
        if bad or not isinstance(self.camera_outputs, tuple):
            raise ValueError(f"SuiteConfig.camera_outputs: expected a tuple of {OUTPUTS}, got {self.camera_outputs!r}")
        if self.lidar is not None and not isinstance(self.lidar, LidarSpec):
            raise ValueError(f"SuiteConfig.lidar: expected a LidarSpec or None, got {self.lidar!r}")
        if not isinstance(self.weather, WeatherSpec):
            raise ValueError(f"SuiteConfig.weather: expected a WeatherSpec, got {self.weather!r}")


class SensorSuite:
    """Per-world renderers with a per-frame cache."""

    def __init__(self, world, config: SuiteConfig | None = None) -> None:
        self.world = world
        self.config = config if config is not None else SuiteConfig()
        c = self.config
        self.cameras = CameraRenderer(static_scene(world.cmap), c.cameras, c.weather) if c.cameras else None
        self.lidar = Lidar(c.lidar) if c.lidar is not None else None
        self._frame: tuple = ()
        self._images: dict | None = None
        self._scan: tuple[np.ndarray, int] | None = None
        self._want_outputs = set(c.camera_outputs)

    def _fresh(self) -> None:
        w = self.world  # the ego's pose is part of the key: a recovery view reads the same tick from elsewhere
        f = (w.episode, w.frame, w.ego.x, w.ego.y, w.ego.yaw)
        if f != self._frame:
            self._frame, self._images, self._scan = f, None, None

    def images(self) -> dict[str, dict[str, np.ndarray]]:
        """``{camera id: {rgb, depth, semantic}}`` of the current tick (views overwritten next tick)."""
        self._fresh()
        if self._images is None:
            if self.cameras is None:
                self._images = {}
            else:
                self._images = self.cameras.render_world(self.world, outputs=tuple(self._want_outputs))
        return self._images

    def scan(self) -> tuple[np.ndarray, int]:
        """LiDAR points (capacity, 4) [x, y, z, intensity] (sensor frame) and the valid count."""
        self._fresh()
        if self._scan is None:
            if self.lidar is None:
                raise ValueError("lidar: this suite renders no LiDAR (lidar_channels=0)")
            w = self.world
            self._scan = self.lidar.scan((w.ego.x, w.ego.y, w.ego.yaw), boxes_3d(w))
        return self._scan


def carla_image(rgb: np.ndarray) -> np.ndarray:
    """(H, W, 3) RGB → CARLA's raw (H, W, 4) BGRA uint8."""
    h, w, _ = rgb.shape
    out = np.empty((h, w, 4), np.uint8)
    out[..., 0], out[..., 1], out[..., 2], out[..., 3] = rgb[..., 2], rgb[..., 1], rgb[..., 0], 255
    return out


def carla_depth(depth_m: np.ndarray) -> np.ndarray:
    """Metric depth → CARLA's raw depth image: BGRA with normalized depth in R + G·256 + B·256²."""
    n = np.clip(depth_m / CARLA_DEPTH_FAR_M, 0.0, 1.0) * (256**3 - 1)
    n = np.rint(n).astype(np.uint32)
    out = np.empty((*depth_m.shape, 4), np.uint8)
    out[..., 2] = n & 255
    out[..., 1] = (n >> 8) & 255
    out[..., 0] = (n >> 16) & 255
    out[..., 3] = 255
    return out


def decode_carla_depth(bgra: np.ndarray) -> np.ndarray:
    """Inverse of :func:`carla_depth` (what a CARLA agent does with a raw depth image)."""
    b, g, r = (bgra[..., k].astype(np.float64) for k in range(3))
    return ((r + g * 256.0 + b * 65536.0) / (256**3 - 1) * CARLA_DEPTH_FAR_M).astype(np.float32)


def carla_semantic(sem: np.ndarray) -> np.ndarray:
    """Our class ids → CARLA's raw semantic image (BGRA, CityScapes tag in the R channel)."""
    out = np.zeros((*sem.shape, 4), np.uint8)
    out[..., 2] = CARLA_SEMANTIC_IDS[sem]
    out[..., 3] = 255
    return out
