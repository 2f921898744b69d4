"""``roach_eb``: the shipped Roach teacher with a rule-based emergency brake (SPEC §7), the default driver
of ``thinktwice collect`` and a leaderboard agent (``load_agent("roach_eb")``).

Each tick:

1. the teacher's BEV and state are rendered from the world and the teacher gives (acc, steer) — the
   Beta mode — and its α, β, value, feature and conv maps (:mod:`tt_data.teacher_io`);
2. an :class:`~tt_agents.autopilot.Autopilot` runs alongside on the same world; its privileged
   forecast sets ``debug["hazard"]`` (the expert's emergency-brake rule, one implementation for both);
   its control is discarded;
3. on a hazard the executed control is throttle 0 / brake 1 and the frame's acc Beta *label* becomes
   α 0.8, β 5.5; the executed steer is the teacher's plus N(0, ``steer_noise_std``²) noise from a
   seeded generator. The teacher's own outputs are kept unchanged next to the labels.

``self.last_labels`` holds the tick's :class:`FrameLabels`, which the recorder stores when the tick is
a saved frame (no second teacher pass).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydantic import Field

from tt_agents.autopilot import Autopilot
from tt_data import teacher_io
from tt_envs.config import ConfigModel
from tt_envs.controls import acc_to_control
from tt_leaderboard.agent import Agent, Control

__all__ = ["RoachEBAgent", "RoachEBConfig", "FrameLabels", "EB_ALPHA", "EB_BETA", "labels_for"]

#: The acc Beta label of an emergency-brake frame (SPEC §7): mode 0, i.e. full brake.
EB_ALPHA = 0.8
EB_BETA = 5.5


class RoachEBConfig(ConfigModel):
    checkpoint: str | None = None
    steer_noise_std: float = Field(0.01, ge=0.0, description="std of the executed-steer noise (SPEC §7 N(0, 0.01))")
    eb_alpha: float = Field(EB_ALPHA, gt=0.0)
    eb_beta: float = Field(EB_BETA, gt=0.0)
    seed: int = 0
    autopilot: dict | None = None
    torch_threads: int = 1


@dataclass
class FrameLabels:
    """The teacher's view and outputs of one tick, and the labels derived from them."""

    episode: int
    frame: int
    bev: np.ndarray
    state: np.ndarray
    out: dict[str, np.ndarray]
    emergency_brake: bool
    label_alpha: np.ndarray
    label_beta: np.ndarray


def labels_for(tio: teacher_io.TeacherIO, world, emergency_brake: bool = False,
               eb: tuple[float, float] = (EB_ALPHA, EB_BETA)) -> FrameLabels:
    """Teacher outputs on the world's current BEV and the action labels (acc overridden on a brake)."""
    bev, state = tio.bev_and_state(world)
    out = tio.outputs(bev, state)
    la, lb = out["alpha"].astype(np.float32).copy(), out["beta"].astype(np.float32).copy()
    if emergency_brake:
        la[0], lb[0] = eb
    return FrameLabels(world.episode, world.frame, bev, state, out, bool(emergency_brake), la, lb)


class RoachEBAgent(Agent):
    """Teacher + emergency brake + steer noise (see the module docstring)."""

    name = "roach_eb"
    privileged = True

    def setup(self, config) -> None:
        if isinstance(config, str):
            config = {"checkpoint": config}
        self.cfg = RoachEBConfig.from_dict(config)
        self.tio = teacher_io.load(self.cfg.checkpoint, torch_threads=self.cfg.torch_threads)
        self.autopilot = Autopilot(self.cfg.autopilot)
        self.rng = np.random.default_rng(self.cfg.seed)
        self.last_labels: FrameLabels | None = None

    def sensors(self) -> list[dict]:
        return [{"type": "sensor.speedometer", "id": "SPEED"}]

    def set_world(self, world) -> None:
        super().set_world(world)
        self.autopilot.set_world(world)
        self.rng = np.random.default_rng(self.cfg.seed)

    def seed_noise(self, seed: int) -> None:
        """Reseed the steer noise (the recorder gives each episode its own seed)."""
        self.rng = np.random.default_rng(int(seed))

    def set_global_plan(self, gps_plan: list, world_plan: list) -> None:
        super().set_global_plan(gps_plan, world_plan)
        self.autopilot.set_global_plan(gps_plan, world_plan)

    def run_step(self, input_data, timestamp) -> Control:
        if self.world is None:
            raise RuntimeError("roach_eb: privileged agent without a world; call set_world(world) first")
        self.autopilot.run_step(input_data, timestamp)
        hazard = bool(self.autopilot.debug.get("hazard", False))
        lab = labels_for(self.tio, self.world, hazard, (self.cfg.eb_alpha, self.cfg.eb_beta))
        self.last_labels = lab
        acc, steer = (float(v) for v in lab.out["action"])
        throttle, steer, brake = acc_to_control(acc, steer)
        if hazard:
            throttle, brake = 0.0, 1.0
        noise = float(self.rng.normal(0.0, 1.0)) * self.cfg.steer_noise_std
        return Control(throttle, float(np.clip(steer + noise, -1.0, 1.0)), brake)
