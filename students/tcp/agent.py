"""``tcp``: the TCP student as a drop-in leaderboard agent (sensors only, no privileged access).

Sensors, CARLA-style: the front RGB camera at SPEC §6's pose (x 1.5, z 2.5) at the size and field of view
the collection stored (the checkpoint's ``model.image.source_hw`` and ``fov``, default 384 × 192 at 150°), GNSS, IMU and the speedometer. Each tick, as TCP's agent: GNSS →
local position and compass → yaw; two route planners over the GNSS global plan give the target point
(4 m / 50 m) and the command (7.5 m / 25 m); the network sees the cropped front image
(:func:`students.data.front_image`, the training crop), speed, target point and command; the control
head's Beta mode and the waypoint PID are fused (:mod:`students.tcp.control`).

Config: as every student agent (:mod:`students.agent`); ``None`` loads ``students/checkpoints/tcp.pt``.
``self.debug`` holds the last tick's waypoints, head and PID controls (for videos and diagnosis).
"""

from __future__ import annotations

import numpy as np

from students.agent import StudentAgent
from students.config import PACKAGED_DIR
from students.common import WaypointPID, beta_mode, head_control
from students.tcp.control import Fusion
from tt_envs import constants as C
from tt_envs.sensors.rig import DEFAULT_FOV, default_rig
from tt_leaderboard.agent import Control

__all__ = ["TCPAgent", "DEFAULT_CHECKPOINT", "front_camera"]

DEFAULT_CHECKPOINT = PACKAGED_DIR / "tcp.pt"
#: the front camera of SPEC §6 at the stored resolution


def front_camera(height: int, width: int, fov: float = DEFAULT_FOV) -> dict:
    """The front camera of SPEC §6 (the collection's ``front``) as a CARLA sensor declaration."""
    f = default_rig(width, height, fov)[0]
    return {"type": "sensor.camera.rgb", "id": "rgb_front", **{k: float(getattr(f, k)) for k in ("x", "y", "z", "roll", "pitch", "yaw", "fov")},
            "width": int(width), "height": int(height)}


class TCPAgent(StudentAgent):
    name = "tcp"

    def _reset_control(self) -> None:
        self.pid = WaypointPID(self.control_cfg)
        self.fusion = Fusion(self.control_cfg, C.DEFAULT_TICK_HZ)

    def sensors(self) -> list[dict]:
        image = self.cfg.model.image
        return [front_camera(*image.source_hw, image.fov), *self.measurement_sensors()]

    def observe(self, input_data: dict) -> dict[str, np.ndarray]:
        """The network's inputs from the sensor readings (what :class:`students.data.TCPFrames` stores)."""
        from students.data import front_image

        bgra = input_data["rgb_front"][1]
        rgb = np.ascontiguousarray(bgra[..., 2::-1])
        loc = self.localise(input_data)
        return {
            "image": front_image(rgb, self.cfg.model.image),
            "speed": np.float32(loc["speed"]),
            "target_point": loc["target_point"],
            "command": np.int64(loc["command"]),
        }

    def run_step(self, input_data, timestamp) -> Control:
        import torch

        obs = self.observe(input_data)
        with torch.inference_mode():
            out = self.net(torch.from_numpy(obs["image"])[None], torch.tensor([float(obs["speed"])]),
                           torch.from_numpy(obs["target_point"])[None], torch.tensor([int(obs["command"])]))
            acc, steer = (beta_mode(out["alpha"], out["beta"])[0] * 2.0 - 1.0).tolist()
            wp = out["waypoints"][0].numpy()
        ctrl = head_control(acc, steer)
        traj = self.pid.step(wp, float(obs["speed"]), obs["target_point"])
        head_weight = self.fusion.head_weight()
        throttle, steer, brake = self.fusion.step(ctrl, traj[:3], float(obs["speed"]))
        self.debug = {"waypoints": wp, "target_point": obs["target_point"], "command": int(obs["command"]),
                      "head": ctrl, "pid": traj[:3], "head_weight": head_weight, "creeping": self.fusion.creeping, **traj[3]}
        return Control(throttle, steer, brake)
