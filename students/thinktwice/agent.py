"""``thinktwice``: the ThinkTwice student as a drop-in leaderboard agent (sensors only, no privileged access).

Sensors, CARLA-style: the 4 RGB cameras of SPEC §6 at the size the collection stored (the checkpoint's
``model.source_hw``), the LiDAR of the collection (``sensor.lidar.ray_cast``, 32 channels × 1024 at
10 Hz by default), GNSS, IMU and the speedometer. Each tick: GNSS → local position, compass → yaw; the
route planners of TCP's agent give the target point and the command; the network sees the 4 cameras
downscaled as in training (:func:`students.thinktwice.data.camera_images`), the thinned LiDAR sweep
(:func:`~students.thinktwice.data.thin_lidar`), and the frame of 0.5 s ago: the agent keeps each
tick's camera + LiDAR BEV (``frame_bev``) with its pose and feeds the one from 5 ticks back, so the
t − 0.5 s frame costs nothing (before 0.5 s have passed it uses the current frame, as the collection's
first frame does). Control: :class:`students.thinktwice.control.ThinkTwiceController`.

Config: as every student agent (:mod:`students.agent`); ``None`` loads ``students/checkpoints/thinktwice.pt``.
``self.debug`` holds the last tick's waypoints of every layer, the Look's projected points and the
controls (``thinktwice drive --video`` draws them).
"""

from __future__ import annotations

from collections import deque
from typing import Any

import cv2
import numpy as np

from students.agent import StudentAgent
from students.config import PACKAGED_DIR
from students.thinktwice.control import ThinkTwiceController
from tt_data.schema import CAMERAS
from tt_envs import constants as C
from tt_envs.sensors.rig import default_rig
from tt_envs.sensors.lidar import LidarSpec
from tt_leaderboard.agent import Control

__all__ = ["ThinkTwiceAgent", "DEFAULT_CHECKPOINT", "HISTORY_S", "sensor_specs"]

DEFAULT_CHECKPOINT = PACKAGED_DIR / "thinktwice.pt"
#: the second frame's age (SPEC §6: t and t − 0.5 s)
HISTORY_S = 0.5
CAMERA_IDS = ("rgb_front", "rgb_left", "rgb_right", "rgb_back")


def sensor_specs(height: int, width: int, lidar: LidarSpec | None = None) -> list[dict]:
    """The 4 cameras of SPEC §6 and the collection's LiDAR as CARLA sensor declarations."""
    out = []
    for cid, cam in zip(CAMERA_IDS, default_rig(width, height)):
        out.append({"type": "sensor.camera.rgb", "id": cid, **{k: float(getattr(cam, k)) for k in ("x", "y", "z", "roll", "pitch", "yaw", "fov")},
                    "width": int(width), "height": int(height)})
    ls = lidar or LidarSpec()
    hz = C.DEFAULT_TICK_HZ
    out.append({"type": "sensor.lidar.ray_cast", "id": "lidar", "x": ls.x, "y": ls.y, "z": ls.z, "roll": 0.0, "pitch": 0.0, "yaw": 0.0,
                "channels": ls.channels, "range": ls.range, "upper_fov": ls.upper_fov, "lower_fov": ls.lower_fov,
                "rotation_frequency": hz, "points_per_second": int(ls.channels * ls.horizontal_resolution * hz)})
    return out


class ThinkTwiceAgent(StudentAgent):
    name = "thinktwice"

    def setup(self, config: dict | str | None) -> None:
        import torch

        from students.thinktwice.data import scaled_ego2img

        super().setup(config)
        m = self.cfg.model
        H, W = m.source_hw
        self.ego2img = torch.from_numpy(np.stack([scaled_ego2img(cam.ego2img, m.image_scale) for cam in default_rig(W, H)]))[None]

    def _reset_control(self) -> None:
        self.controller = ThinkTwiceController(self.control_cfg, C.DEFAULT_TICK_HZ)
        lag = max(1, int(round(HISTORY_S * C.DEFAULT_TICK_HZ)))
        self.history: deque = deque(maxlen=lag)  # (frame_bev, pose) of the last `lag` ticks

    def sensors(self) -> list[dict]:
        H, W = self.cfg.model.source_hw
        return sensor_specs(H, W) + self.measurement_sensors()

    def observe(self, input_data: dict) -> dict[str, Any]:
        """The network's inputs from the sensor readings (what :class:`ThinkTwiceFrames` gives), batch of 1."""
        import torch

        from students.thinktwice.data import camera_images, thin_lidar

        m = self.cfg.model
        rgb = np.stack([np.ascontiguousarray(input_data[c][1][..., 2::-1]) for c in CAMERA_IDS])
        pts = np.asarray(input_data["lidar"][1], np.float32)
        lidar, n = thin_lidar(pts, len(pts), m.lidar_max_points)
        loc = self.localise(input_data)
        return {
            "images": torch.from_numpy(camera_images(rgb, m.image_hw))[None],
            "lidar": torch.from_numpy(lidar)[None], "lidar_count": torch.tensor([n]),
            "ego2img": self.ego2img,
            "pose": torch.tensor([[float(loc["pos"][0]), float(loc["pos"][1]), loc["yaw"]]], dtype=torch.float64),
            "speed": torch.tensor([loc["speed"]]),
            "target_point": torch.from_numpy(loc["target_point"])[None],
            "command": torch.tensor([loc["command"]]),
        }

    def run_step(self, input_data, timestamp) -> Control:
        import torch

        from students.common import beta_mode

        obs = self.observe(input_data)
        with torch.inference_mode():
            if self.history:  # the oldest kept frame: 0.5 s ago once the buffer is full
                hist_bev, hist_pose = self.history[0]
                out = self.net({**obs, "hist_frame_bev": hist_bev, "hist_pose": hist_pose})
            else:  # the first tick: the current frame is its own history
                out = self.net({**obs, "hist_images": obs["images"], "hist_lidar": obs["lidar"],
                                "hist_lidar_count": obs["lidar_count"], "hist_pose": obs["pose"]})
            self.history.append((out["frame_bev"], obs["pose"]))
            acc, steer = (beta_mode(out["alpha"], out["beta"])[0] * 2.0 - 1.0).tolist()
            wp = out["waypoints"][0].numpy()
        speed = float(obs["speed"][0])
        target = obs["target_point"][0].numpy()
        throttle, steer, brake, dbg = self.controller.step(acc, steer, wp, speed, target)
        self.debug = {"waypoints_layers": out["waypoints_layers"][0].numpy(), "target_point": target, "command": int(obs["command"][0]),
                      "look_uv": out["look_uv"][0].numpy() if "look_uv" in out else None,
                      "look_valid": out["look_valid"][0].numpy() if "look_valid" in out else None, **dbg}
        return Control(throttle, steer, brake)

    def draw(self, camera: str, image: np.ndarray) -> np.ndarray:
        """Each layer's waypoints (on the ground; the coarse head red, the last layer green) and the
        last layer's Look reference points (yellow) over camera ``camera``."""
        if "waypoints_layers" not in self.debug or camera not in CAMERAS:
            return image
        H, W = image.shape[:2]
        m = next(c for c in default_rig(W, H) if c.id == camera).ego2img
        layers = self.debug["waypoints_layers"]
        n = len(layers)
        for i, wp in enumerate(layers):
            p = m @ np.c_[wp, np.zeros(len(wp)), np.ones(len(wp))].T
            ok = p[2] > 0.1
            uv = (p[:2] / np.where(ok, p[2], 1.0)).T
            t = i / max(1, n - 1)
            color = (int(255 * (1 - t)), int(255 * t), 0)
            for (u, v), good in zip(uv, ok):
                if good and 0 <= u < W and 0 <= v < H:
                    cv2.circle(image, (int(u), int(v)), 3 if i == n - 1 else 2, color, -1, cv2.LINE_AA)
        uvs, valid = self.debug.get("look_uv"), self.debug.get("look_valid")
        if uvs is not None and valid is not None:
            c = CAMERAS.index(camera)
            for (u, v), good in zip(uvs[-1, c], valid[-1, c]):
                if good:
                    cv2.drawMarker(image, (int(u * W), int(v * H)), (255, 255, 0), cv2.MARKER_CROSS, 6, 1)
        return image
