"""``tcp``: the TCP student as a drop-in leaderboard agent (sensors only, no privileged access).

Sensors, CARLA-style: the front RGB camera at SPEC §6's pose (x 1.5, z 2.5) at the size and field of view
the collection stored (the checkpoint's ``model.image.source_hw`` and ``fov``, default 384 × 192 at 150°), GNSS, IMU and the speedometer. Each tick, as TCP's agent: GNSS →
local position and compass → yaw; two route planners over the GNSS global plan give the target point
(4 m / 50 m) and the command (7.5 m / 25 m); the network sees the cropped front image
(:func:`students.data.front_image`, the training crop), speed, target point and command; the control
head's Beta mode and the waypoint PID are fused (:mod:`students.tcp.control`).

Config: as every student agent (:mod:`students.agent`); ``None`` loads ``students/checkpoints/tcp.pt``.
``brake_classifier``: a ``thinktwice student brake-ceiling`` run on the front image; while the ego moves
at the speeds it was trained on and its logit is above the val threshold of ``brake_false_rate``, the
fused control becomes a full brake (LAV's agent brakes on its learned brake prediction the same way;
TCP has no such head).
``self.debug`` holds the last tick's waypoints, head and PID controls (for videos and diagnosis).
"""

from __future__ import annotations

import numpy as np

from pathlib import Path

from students.agent import StudentAgent, StudentAgentConfig
from students.config import PACKAGED_DIR
from students.common import WaypointPID, beta_mode, head_control
from students.tcp.control import Fusion
from tt_envs import constants as C
from tt_envs.sensors.rig import DEFAULT_FOV, default_rig
from tt_leaderboard.agent import Control

__all__ = ["TCPAgent", "TCPAgentConfig", "DEFAULT_CHECKPOINT", "front_camera"]

DEFAULT_CHECKPOINT = PACKAGED_DIR / "tcp.pt"
#: the front camera of SPEC §6 at the stored resolution


def front_camera(height: int, width: int, fov: float = DEFAULT_FOV) -> dict:
    """The front camera of SPEC §6 (the collection's ``front``) as a CARLA sensor declaration."""
    f = default_rig(width, height, fov)[0]
    return {"type": "sensor.camera.rgb", "id": "rgb_front", **{k: float(getattr(f, k)) for k in ("x", "y", "z", "roll", "pitch", "yaw", "fov")},
            "width": int(width), "height": int(height)}


class TCPAgentConfig(StudentAgentConfig):
    brake_classifier: Path | None = None  # a brake-ceiling run folder (inputs: front)
    brake_false_rate: float = 0.013  # its threshold: the val logit at this false-brake rate


class TCPAgent(StudentAgent):
    name = "tcp"
    config_model = TCPAgentConfig

    def setup(self, config: dict | str | None) -> None:
        super().setup(config)
        self.brake_classifier = None
        c = self.agent_cfg
        if c.brake_classifier is not None:
            from students.brake_ceiling import load_brake_classifier  # torch

            self.brake_classifier = load_brake_classifier(c.brake_classifier, c.brake_false_rate, self.cfg.model.image)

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
            bc, fired = self.brake_classifier, False
            if bc is not None and float(obs["speed"]) >= bc.min_speed:
                fired = float(bc.net(torch.from_numpy(obs["image"])[None])[0]) > bc.threshold
        ctrl = head_control(acc, steer)
        traj = self.pid.step(wp, float(obs["speed"]), obs["target_point"])
        head_weight = self.fusion.head_weight()
        throttle, steer, brake = self.fusion.step(ctrl, traj[:3], float(obs["speed"]))
        if fired:
            throttle, brake = 0.0, 1.0
        self.debug = {"waypoints": wp, "target_point": obs["target_point"], "command": int(obs["command"]),
                      "head": ctrl, "pid": traj[:3], "head_weight": head_weight, "creeping": self.fusion.creeping,
                      "brake_classifier": fired, **traj[3]}
        return Control(throttle, steer, brake)
