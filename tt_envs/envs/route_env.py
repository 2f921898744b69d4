"""The registered Gymnasium environments.

``ThinkTwice-Privileged-v0`` observes Roach's privileged BEV and the ego measurements (teacher
training); ``ThinkTwice-Route-v0`` adds the sensor suite (four cameras with RGB / depth / semantics
and the LiDAR, see :class:`RouteEnv`). Both drive one scored route per episode.

Observation (flat ``Dict``, so stable-baselines3's ``MultiInputPolicy`` takes it as it is):

=================  ===============  ============================================================
key                space            meaning
=================  ===============  ============================================================
``bev``            (15, H, W) u8    privileged BEV, SPEC §7 (channel-first, as SB3's CNNs expect)
``state``          (6,) f32         Roach state: prev throttle, steer, brake, gear/5, ego vx, vy
``speed``          (1,) f32         forward speed (m/s)
``velocity``       (2,) f32         ego-frame velocity (x forward, y right)
``control``        (3,) f32         previous (throttle, steer, brake)
``target_point``   (2,) f32         route target point in the ego frame (planner 4 m / 50 m)
``command``        Discrete(6)      RoadOption − 1 (VOID → LANEFOLLOW), planner 7.5 m / 25 m
``gnss``           (3,) f64         latitude, longitude (deg), altitude (m)
``imu``            (7,) f32         ax, ay, az, gx, gy, gz, compass (rad)
=================  ===============  ============================================================

Action: ``Box([0, -1, 0], [1, 1, 1])`` = (throttle, steer, brake). Values outside the box are
clipped; a NaN or infinite value raises ``ValueError``.

Reward: metres of route progress this tick (route-completion shaping). Roach's reward lives in the
teacher's wrapper. ``terminated`` when the route is completed; ``truncated`` at the leaderboard
timeout (``int(0.8·length + 5)`` s, passed) or when the ego deviates ≥ 30 m from the route (both from
the world's :class:`~tt_envs.leaderboard.rules.Rules`, ``gym.make(..., rules={...})``). ``info["events"]``
holds the tick's :class:`~tt_envs.events.TickEvents`.

``reset(options={"route": keypoints, "scenarios": entries})`` drives a given route ((K, 2) world
keypoints) instead of a random one, with LB 1.0 scenario entries (:mod:`tt_envs.scenarios`).
"""

from __future__ import annotations

from typing import Any

import cv2
import gymnasium as gym
import numpy as np
from gymnasium import spaces

from tt_envs import constants as C
from tt_envs.envs.dashboard import dashboard
from tt_envs.sensors.bev import colorize
from tt_envs.sensors.rig import DEFAULT_FOV as CAMERA_DEFAULT_FOV
from tt_envs.sensors.rig import DEFAULT_HEIGHT as CAMERA_DEFAULT_HEIGHT
from tt_envs.sensors.rig import DEFAULT_WIDTH as CAMERA_DEFAULT_WIDTH
from tt_envs.sensors.rig import SKY_DEPTH_M, default_rig, lidar2img
from tt_envs.sensors.lidar import LidarSpec
from tt_envs.sensors.scene import SEMANTIC_CLASSES
from tt_envs.sensors.suite import SensorSuite, SuiteConfig
from tt_envs.sensors.weather import WeatherSpec
from tt_envs.world import World, WorldConfig

#: Distance from the route that ends the episode (SPEC §3 route deviation).
#: Size of the ``rgb_array`` render (px).
RENDER_SIZE_PX = 384
#: Gear of a simple 5-speed schedule: upshift every this many m/s (the Roach state has gear/5).
GEAR_STEP_MS = 7.0


def checked_action(action, size: int, expected: str) -> np.ndarray:
    """``action`` as a float64 array of shape ``(size,)`` with finite real values; else a ``ValueError``
    that says what was ``expected`` and shows what came (a complex, boolean or text action, or any
    other shape such as ``(size, 1)``, is refused rather than silently cast or flattened)."""
    raw = np.asarray(action)
    if raw.shape != (size,):
        raise ValueError(f"action: expected {expected} as shape ({size},), got shape {raw.shape}")
    if raw.dtype.kind not in "iuf":
        raise ValueError(f"action: expected real numbers ({expected}), got dtype {raw.dtype} {raw.tolist()!r}")
    a = raw.astype(np.float64)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"action: values must be finite, got {a.tolist()}")
    return a


class ThinkTwiceEnv(gym.Env):
    """One route in one town under CARLA Leaderboard 1.0 rules (see the module docstring)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: unsupported {render_mode!r}; use one of {self.metadata['render_modes']}")
        self.render_mode = render_mode
        self.config = WorldConfig.from_kwargs(**kwargs)
        self.metadata = {**self.metadata, "render_fps": int(self.config.tick_hz)}
        self.world = World(self.config)
        s = self.config.bev_size
        f32 = np.float32
        self.observation_space = spaces.Dict(
            {
                "bev": spaces.Box(0, 255, (C.BEV_NUM_CHANNELS, s, s), np.uint8),
                "state": spaces.Box(-np.inf, np.inf, (6,), f32),
                "speed": spaces.Box(0.0, np.inf, (1,), f32),
                "velocity": spaces.Box(-np.inf, np.inf, (2,), f32),
                "control": spaces.Box(np.array([0, -1, 0], f32), np.array([1, 1, 1], f32), dtype=f32),
                "target_point": spaces.Box(-np.inf, np.inf, (2,), f32),
                "command": spaces.Discrete(C.NUM_COMMANDS),
                "gnss": spaces.Box(-np.inf, np.inf, (3,), np.float64),
                "imu": spaces.Box(-np.inf, np.inf, (7,), f32),
            }
        )
        self.action_space = spaces.Box(np.array([0, -1, 0], f32), np.array([1, 1, 1], f32), dtype=f32)
        self._progress = 0.0
        self._steps = 0

    # --- gymnasium API ------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        options = dict(options or {})
        route = options.pop("route", None)
        scenarios = options.pop("scenarios", None)
        if options:
            raise ValueError(f"reset options: unknown key(s) {sorted(options)}; known: ['route', 'scenarios']")
        # draw the episode seed from the env's RNG so reset() without a seed still varies
        episode_seed = int(self.np_random.integers(2**63 - 1))
        self.world.reset(episode_seed, route_keypoints=route, scenarios=scenarios)
        self._progress = 0.0
        self._steps = 0
        ev = self.world.last_events
        return self._obs(), {"events": ev, "route_length": self.world.route.length, "town": self.world.cmap.name,
                             "traffic": dict(self.world.spawned)}

    def step(self, action):
        a = checked_action(action, 3, "3 values (throttle, steer, brake)")
        throttle, steer, brake = float(np.clip(a[0], 0, 1)), float(np.clip(a[1], -1, 1)), float(np.clip(a[2], 0, 1))
        ev = self.world.step(throttle, steer, brake)
        self._steps += 1
        reward = ev.route_progress_m - self._progress
        self._progress = ev.route_progress_m
        terminated = ev.route_completed
        timed_out = self.world.time > self.world.timeout_s + 1e-6  # strict, as the leaderboard's timeout
        deviated = ev.route_distance_m >= self.world.config.rules.deviation_distance_m
        truncated = (timed_out or deviated) and not terminated
        info = {"events": ev, "timeout": timed_out, "deviated": deviated}
        return self._obs(), float(reward), bool(terminated), bool(truncated), info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        img = colorize(self.world.render_bev())
        return cv2.resize(img, (RENDER_SIZE_PX, RENDER_SIZE_PX), interpolation=cv2.INTER_NEAREST)

    # --- observation --------------------------------------------------------------------------
    def _obs(self) -> dict[str, Any]:
        w = self.world
        m = w.measurements()
        gear = 0.0 if m.speed < 0.1 else min(1.0 + m.speed // GEAR_STEP_MS, 5.0)
        state = np.array([*m.control, gear / 5.0, *m.velocity], np.float32)
        return {
            "bev": w.render_bev().copy(),
            "state": state,
            "speed": np.array([m.speed], np.float32),
            "velocity": m.velocity.astype(np.float32),
            "control": m.control.astype(np.float32),
            "target_point": m.target_point.astype(np.float32),
            "command": C.command_index(m.command),
            "gnss": m.gnss.astype(np.float64),
            "imu": m.imu.astype(np.float32),
        }


class PrivilegedEnv(ThinkTwiceEnv):
    """``ThinkTwice-Privileged-v0``: BEV + measurements, for teacher training."""


#: Sensor keywords of ``ThinkTwice-Route-v0`` (the rest go to :class:`~tt_envs.world.WorldConfig`).
SENSOR_DEFAULTS: dict[str, Any] = {
    "cameras": ("front", "left", "right", "back"),
    "camera_outputs": ("rgb", "depth", "semantic"),
    "camera_width": CAMERA_DEFAULT_WIDTH,
    "camera_height": CAMERA_DEFAULT_HEIGHT,
    "camera_fov": CAMERA_DEFAULT_FOV,
    "lidar_channels": 32,
    "lidar_horizontal_resolution": 1024,
    "weather": "ClearNoon",
}


class RouteEnv(ThinkTwiceEnv):
    """``ThinkTwice-Route-v0``: the full observation, adding the sensor suite of SPEC §6.

    Extra observation keys: ``cameras`` = ``{front, left, right, back: {rgb (H, W, 3) u8, depth
    (H, W) f32 metres, semantic (H, W) u8}}`` (only the requested cameras and outputs) and ``lidar`` =
    ``{points (N, 4) f32 [x, y, z, intensity] sensor frame, count (1,) i64 valid rows}``. Keywords:
    ``cameras`` (ids of the default rig to keep; ``()`` for none), ``camera_outputs``, ``camera_width``,
    ``camera_height``, ``camera_fov``, ``lidar_channels`` (0: no LiDAR), ``lidar_horizontal_resolution``,
    ``weather`` (e.g. ``"WetCloudySunset"``). Sensors not requested cost nothing. Intrinsics and
    extrinsics: :meth:`calibration`. ``render_mode="rgb_array"`` returns a dashboard.
    """

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:
        sensor_kw = {k: kwargs.pop(k) for k in list(kwargs) if k in SENSOR_DEFAULTS}
        super().__init__(render_mode=render_mode, **kwargs)
        self.sensor_config = cfg = {**SENSOR_DEFAULTS, **sensor_kw}
        for key in ("lidar_channels", "lidar_horizontal_resolution", "camera_width", "camera_height"):
            v = cfg[key]
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < (0 if key == "lidar_channels" else 1):
                lo = "0 (no LiDAR)" if key == "lidar_channels" else "1"
                raise ValueError(f"{key}: must be an integer >= {lo}, got {v!r}")
        rig = {c.id: c for c in default_rig(int(cfg["camera_width"]), int(cfg["camera_height"]), float(cfg["camera_fov"]))}
        unknown = [c for c in cfg["cameras"] if c not in rig]
        if unknown:
            raise ValueError(f"cameras: unknown camera id(s) {unknown}; the rig has {sorted(rig)}")
        outputs = tuple(cfg["camera_outputs"])
        bad = [o for o in outputs if o not in ("rgb", "depth", "semantic")]
        if bad or not outputs:
            raise ValueError(f"camera_outputs: expected a non-empty subset of rgb, depth, semantic, got {outputs!r}")
        ch = int(cfg["lidar_channels"])
        lidar = LidarSpec(channels=ch, horizontal_resolution=int(cfg["lidar_horizontal_resolution"])) if ch > 0 else None
        try:
            weather = WeatherSpec.from_preset(cfg["weather"])
        except ValueError as e:
            raise ValueError(f"weather: {e}") from e
        specs = tuple(rig[c] for c in cfg["cameras"])
        self.sensors = SensorSuite(self.world, SuiteConfig(specs, outputs, lidar, weather))
        cams = {}
        for sp in specs:
            sub = {}
            if "rgb" in outputs:
                sub["rgb"] = spaces.Box(0, 255, (sp.height, sp.width, 3), np.uint8)
            if "depth" in outputs:
                sub["depth"] = spaces.Box(0.0, SKY_DEPTH_M, (sp.height, sp.width), np.float32)
            if "semantic" in outputs:
                sub["semantic"] = spaces.Box(0, len(SEMANTIC_CLASSES) - 1, (sp.height, sp.width), np.uint8)
            cams[sp.id] = spaces.Dict(sub)
        extra = {}
        if cams:
            extra["cameras"] = spaces.Dict(cams)
        if lidar is not None:
            n = lidar.capacity
            extra["lidar"] = spaces.Dict(
                {"points": spaces.Box(-np.inf, np.inf, (n, 4), np.float32), "count": spaces.Box(0, n, (1,), np.int64)}
            )
        self.observation_space = spaces.Dict({**self.observation_space.spaces, **extra})

    def calibration(self) -> dict[str, dict[str, np.ndarray]]:
        """Per camera: ``K`` (3×3), ``cam2ego`` (4×4), ``ego2img`` (4×4) and ``lidar2img`` (4×4)."""
        lid = self.sensors.config.lidar
        xyz = (lid.x, lid.y, lid.z) if lid is not None else (0.0, 0.0, 2.5)
        return {
            sp.id: {"K": sp.K, "cam2ego": sp.cam2ego, "ego2img": sp.ego2img, "lidar2img": lidar2img(sp, xyz)}
            for sp in self.sensors.config.cameras
        }

    def _obs(self) -> dict[str, Any]:
        obs = super()._obs()
        if "cameras" in self.observation_space.spaces:
            obs["cameras"] = {cid: {k: v.copy() for k, v in d.items()} for cid, d in self.sensors.images().items()}
        if "lidar" in self.observation_space.spaces:
            pts, n = self.sensors.scan()
            obs["lidar"] = {"points": pts.copy(), "count": np.array([n], np.int64)}
        return obs

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return dashboard(self.world, self.sensors)
