"""The registered Gymnasium environments.

``ThinkTwice-Privileged-v0`` observes Roach's privileged BEV and the ego measurements (teacher
training); ``ThinkTwice-Route-v0`` is the full-observation env (cameras and LiDAR keys arrive with
the sensor suite; until then it carries the same keys). Both drive one scored route per episode.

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
timeout (``int(0.8·length + 5)`` s) or when the ego deviates ≥ 30 m from the route. ``info["events"]``
holds the tick's :class:`~tt_envs.events.TickEvents`.

``reset(options={"route": keypoints})`` drives a given route ((K, 2) world keypoints) instead of
a random one.
"""

from __future__ import annotations

from typing import Any

import cv2
import gymnasium as gym
import numpy as np
from gymnasium import spaces

from tt_envs import constants as C
from tt_envs.sensors.bev import colorize
from tt_envs.world import World, WorldConfig

#: Distance from the route that ends the episode (SPEC §3 route deviation).
ROUTE_DEVIATION_M = 30.0
#: Size of the ``rgb_array`` render (px).
RENDER_SIZE_PX = 384
#: Gear of a simple 5-speed schedule: upshift every this many m/s (the Roach state has gear/5).
GEAR_STEP_MS = 7.0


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
        if options:
            raise ValueError(f"reset options: unknown key(s) {sorted(options)}; known: ['route']")
        # draw the episode seed from the env's RNG so reset() without a seed still varies
        episode_seed = int(self.np_random.integers(2**63 - 1))
        self.world.reset(episode_seed, route_keypoints=route)
        self._progress = 0.0
        self._steps = 0
        ev = self.world.last_events
        return self._obs(), {"events": ev, "route_length": self.world.route.length, "town": self.world.cmap.name}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (3,):
            raise ValueError(f"action: expected 3 values (throttle, steer, brake), got shape {np.shape(action)}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action: values must be finite, got {a.tolist()}")
        throttle, steer, brake = float(np.clip(a[0], 0, 1)), float(np.clip(a[1], -1, 1)), float(np.clip(a[2], 0, 1))
        ev = self.world.step(throttle, steer, brake)
        self._steps += 1
        reward = ev.route_progress_m - self._progress
        self._progress = ev.route_progress_m
        terminated = ev.route_completed
        timed_out = self.world.time >= self.world.timeout_s
        deviated = ev.route_distance_m >= ROUTE_DEVIATION_M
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


class RouteEnv(ThinkTwiceEnv):
    """``ThinkTwice-Route-v0``: the full observation (sensor keys join with the sensor suite)."""
