"""``tcp``: the TCP student as a drop-in leaderboard agent (sensors only, no privileged access).

Sensors, CARLA-style: the front RGB camera at SPEC §6's pose (x 1.5, z 2.5, FOV 150°) at the size the
collection stored (the checkpoint's ``model.image.source_hw``, default 384 × 192), GNSS, IMU and the speedometer. Each tick, as TCP's agent: GNSS →
local position and compass → yaw; two route planners over the GNSS global plan give the target point
(4 m / 50 m) and the command (7.5 m / 25 m); the network sees the cropped front image
(:func:`students.data.front_image`, the training crop), speed, target point and command; the control
head's Beta mode and the waypoint PID are fused (:mod:`students.tcp.control`).

Config (``load_agent("tcp", config)``): ``None`` (the packaged ``students/checkpoints/tcp.pt``), a
checkpoint path, or ``{"checkpoint": path, "torch_threads": 1, "control": {...overrides}}``.
``self.debug`` holds the last tick's waypoints, head and PID controls (for videos and diagnosis).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from students.config import PACKAGED_DIR
from students.tcp.control import WaypointPID, fuse, head_control
from tt_agents.base import Agent, Control
from tt_envs import constants as C
from tt_envs.config import ConfigModel
from tt_envs.route.planning import RoutePlanner, ego_frame_target
from tt_envs.sensors.camera import default_rig
from tt_envs.sensors.measurements import gnss_to_local, yaw_from_compass

__all__ = ["TCPAgent", "TCPAgentConfig", "DEFAULT_CHECKPOINT", "front_camera"]

DEFAULT_CHECKPOINT = PACKAGED_DIR / "tcp.pt"
#: the front camera of SPEC §6 at the stored resolution


def front_camera(height: int, width: int) -> dict:
    """The front camera of SPEC §6 (the collection's ``front``) as a CARLA sensor declaration."""
    f = default_rig(width, height)[0]
    return {"type": "sensor.camera.rgb", "id": "rgb_front", **{k: float(getattr(f, k)) for k in ("x", "y", "z", "roll", "pitch", "yaw", "fov")},
            "width": int(width), "height": int(height)}


class TCPAgentConfig(ConfigModel):
    checkpoint: Path | None = None  # None: DEFAULT_CHECKPOINT
    torch_threads: int | None = 1
    control: dict | None = None  # overrides of the checkpoint's TCPControlConfig


class TCPAgent(Agent):
    name = "tcp"
    privileged = False

    def setup(self, config: dict | str | None) -> None:
        import torch

        from students.checkpoint import load_model

        if config is None:
            config = {}
        elif isinstance(config, (str, Path)):
            config = {"checkpoint": str(config)}
        c = TCPAgentConfig.from_dict(config)
        self.checkpoint = Path(c.checkpoint or DEFAULT_CHECKPOINT)
        if c.torch_threads:
            torch.set_num_threads(int(c.torch_threads))
        _, self.cfg, self.net, self.meta = load_model(self.checkpoint, expect="tcp")
        self.control_cfg = self.cfg.control.replace(**(c.control or {})) if c.control else self.cfg.control
        self.debug: dict[str, Any] = {}
        self._reset_route_state()

    def _reset_route_state(self) -> None:
        self.pid = WaypointPID(self.control_cfg)
        self.target_planner = RoutePlanner.for_target_point()
        self.command_planner = RoutePlanner.for_command()

    def sensors(self) -> list[dict]:
        return [front_camera(*self.cfg.model.image.source_hw), {"type": "sensor.other.gnss", "id": "gps"}, {"type": "sensor.other.imu", "id": "imu"},
                {"type": "sensor.speedometer", "id": "speed"}]

    def set_global_plan(self, gps_plan: list, world_plan: list) -> None:
        super().set_global_plan(gps_plan, world_plan)
        self._reset_route_state()
        lat = np.array([g["lat"] for g, _ in gps_plan])
        lon = np.array([g["lon"] for g, _ in gps_plan])
        xy = gnss_to_local(lat, lon)
        opts = np.array([int(o) for _, o in gps_plan])
        self.target_planner.set_route(xy, opts)
        self.command_planner.set_route(xy, opts)

    def observe(self, input_data: dict) -> dict[str, np.ndarray]:
        """The network's inputs from the sensor readings (what :class:`students.data.TCPFrames` stores)."""
        from students.data import front_image

        bgra = input_data["rgb_front"][1]
        rgb = np.ascontiguousarray(bgra[..., 2::-1])
        g = input_data["gps"][1]
        pos = gnss_to_local(g[0], g[1])
        yaw = float(yaw_from_compass(input_data["imu"][1][6]))
        target_xy, _ = self.target_planner.run_step(pos)
        _, command = self.command_planner.run_step(pos)
        return {
            "image": front_image(rgb, self.cfg.model.image),
            "speed": np.float32(input_data["speed"][1]["speed"]),
            "target_point": ego_frame_target(target_xy, pos, yaw).astype(np.float32),
            "command": np.int64(C.command_index(command)),
        }

    def run_step(self, input_data, timestamp) -> Control:
        import torch

        from teacher.distributions import beta_mode

        obs = self.observe(input_data)
        with torch.inference_mode():
            out = self.net(torch.from_numpy(obs["image"])[None], torch.tensor([float(obs["speed"])]),
                           torch.from_numpy(obs["target_point"])[None], torch.tensor([int(obs["command"])]))
            acc, steer = (beta_mode(out["alpha"], out["beta"])[0] * 2.0 - 1.0).tolist()
            wp = out["waypoints"][0].numpy()
        ctrl = head_control(acc, steer)
        traj = self.pid.step(wp, float(obs["speed"]), obs["target_point"])
        throttle, steer, brake = fuse(ctrl, traj[:3], self.control_cfg)
        self.debug = {"waypoints": wp, "target_point": obs["target_point"], "command": int(obs["command"]),
                      "head": ctrl, "pid": traj[:3], **traj[3]}
        return Control(throttle, steer, brake)
