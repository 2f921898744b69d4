"""What every student agent shares (``tcp``, ``thinktwice``): loading its checkpoint, the route
planners of TCP's agent over the GNSS global plan, and localisation from GNSS + compass.

Config (``load_agent(name, config)``): ``None`` (the packaged ``students/checkpoints/<model>.pt``), a
checkpoint path, or ``{"checkpoint": path, "torch_threads": 1, "control": {...overrides}}``.
Subclasses set ``name`` (= the student model), and define ``sensors``, ``run_step`` and
``_reset_control`` (the controller state a new route starts from).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from students.config import PACKAGED_DIR
from tt_envs import constants as C
from tt_envs.config import ConfigModel
from tt_envs.route.planning import RoutePlanner, ego_frame_target
from tt_envs.sensors.measurements import gnss_to_local, yaw_from_compass
from tt_leaderboard.agent import Agent

__all__ = ["StudentAgent", "StudentAgentConfig", "Localised"]


class StudentAgentConfig(ConfigModel):
    checkpoint: Path | None = None  # None: the packaged checkpoint of the model
    torch_threads: int | None = 1
    control: dict | None = None  # overrides of the checkpoint's control config


class Localised(dict):
    """``pos`` (2,) world, ``yaw`` (rad), ``speed`` (m/s), ``target_point`` (2,) ego frame, ``command`` (int 0..5)."""


class StudentAgent(Agent):
    privileged = False

    @classmethod
    def default_checkpoint(cls) -> Path:
        return PACKAGED_DIR / f"{cls.name}.pt"

    def setup(self, config: dict | str | None) -> None:
        import torch

        from students.checkpoint import load_model

        if config is None:
            config = {}
        elif isinstance(config, (str, Path)):
            config = {"checkpoint": str(config)}
        c = StudentAgentConfig.from_dict(config)
        self.checkpoint = Path(c.checkpoint or self.default_checkpoint())
        if c.torch_threads:
            torch.set_num_threads(int(c.torch_threads))
        _, self.cfg, self.net, self.meta = load_model(self.checkpoint, expect=self.name)
        self.control_cfg = self.cfg.control.replace(**(c.control or {})) if c.control else self.cfg.control
        self.debug: dict[str, Any] = {}
        self._reset_route_state()

    def _reset_control(self) -> None:
        raise NotImplementedError

    def _reset_route_state(self) -> None:
        self._reset_control()
        self.target_planner = RoutePlanner.for_target_point()
        self.command_planner = RoutePlanner.for_command()

    def set_global_plan(self, gps_plan: list, world_plan: list) -> None:
        super().set_global_plan(gps_plan, world_plan)
        self._reset_route_state()
        lat = np.array([g["lat"] for g, _ in gps_plan])
        lon = np.array([g["lon"] for g, _ in gps_plan])
        xy = gnss_to_local(lat, lon)
        opts = np.array([int(o) for _, o in gps_plan])
        self.target_planner.set_route(xy, opts)
        self.command_planner.set_route(xy, opts)

    def localise(self, input_data: dict) -> Localised:
        """GNSS → local position, compass → yaw; the planners' target point (4 m / 50 m) and command
        (7.5 m / 25 m), as TCP's agent."""
        g = input_data["gps"][1]
        pos = gnss_to_local(g[0], g[1])
        yaw = float(yaw_from_compass(input_data["imu"][1][6]))
        target_xy, _ = self.target_planner.run_step(pos)
        _, command = self.command_planner.run_step(pos)
        return Localised(pos=pos, yaw=yaw, speed=float(input_data["speed"][1]["speed"]),
                         target_point=ego_frame_target(target_xy, pos, yaw).astype(np.float32), command=int(C.command_index(command)))

    @staticmethod
    def measurement_sensors() -> list[dict]:
        return [{"type": "sensor.other.gnss", "id": "gps"}, {"type": "sensor.other.imu", "id": "imu"}, {"type": "sensor.speedometer", "id": "speed"}]
