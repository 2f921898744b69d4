"""``student_dagger``: DAgger's demonstrations — a student drives, the privileged teacher labels every
frame and takes the wheel back, so the collection holds the states the *student's* mistakes lead to,
with the teacher's answer to them.

A student trained on the teacher's frames alone never sees its own drift (off the lane centre, late in
a turn, standing where the teacher would have gone); DAgger (Ross et al., 2011), which also trained our
teacher (``teacher.dagger``), collects those states by letting the learner drive. Students here are
supervised by *future waypoints* as well as by the teacher's Betas, and a waypoint label is the pose the
ego actually reaches 0.5 … 2 s later: on a frame the student drives that would be the student's own
future. So control alternates in segments (a schedule drawn from a seeded generator, per episode):

* the teacher (``roach_eb``: the shipped Roach + the emergency brake) drives ``teacher_s`` seconds;
  during its last ``warmup_s`` the student already sees its sensors (its t − 0.5 s history and its
  controller fill up) but its control is discarded;
* the student drives a duration drawn uniformly from ``student_s``; an emergency brake of the
  teacher's (the autopilot's privileged hazard) ends the segment at once, as a safety driver would.

The student's route planners see the GNSS / compass every tick, so its target point and command are
right when it takes over. ``expert_in_control`` tells the recorder who executed each tick; a frame is
kept only when the teacher executes every tick of the 2 s its waypoints span
(:func:`tt_data.record.expert_mask`). The kept frames are therefore the teacher's first seconds after
each hand-over (recoveries from the student's states) and the rest of its segments.

Every frame's labels are the teacher's (``last_labels``, as ``roach_eb``), whoever drives.
"""

from __future__ import annotations

import math

import numpy as np
from pydantic import Field, model_validator

from tt_agents.registry import load_agent
from tt_data.driver import RoachEBAgent
from tt_envs.config import ConfigModel
from tt_leaderboard.agent import Agent, Control
from tt_leaderboard.sensor_interface import SensorInterface

__all__ = ["StudentDAggerAgent", "StudentDAggerConfig"]

#: the measurement sensors a student's route planners read every tick
_PLANNER_SENSORS = ("sensor.other.gnss", "sensor.other.imu", "sensor.speedometer")


class StudentDAggerConfig(ConfigModel):
    student: str = Field("thinktwice", description="the registered (sensor-only) student agent that drives")
    student_config: dict | str | None = Field(None, description="its config (None: its shipped checkpoint)")
    teacher: dict | None = Field(None, description="roach_eb's config (teacher checkpoint, steer noise, ...)")
    teacher_s: float = Field(5.0, gt=0.0, description="seconds of each teacher segment")
    student_s: tuple[float, float] = Field((1.0, 3.0), description="a student segment lasts U(lo, hi) seconds")
    warmup_s: float = Field(0.5, ge=0.0, description="the student sees its sensors this long before it drives")
    seed: int = 0

    @model_validator(mode="after")
    def _check(self) -> "StudentDAggerConfig":
        lo, hi = self.student_s
        if not 0.0 < lo <= hi:
            raise ValueError(f"student_s: need 0 < lo <= hi, got {self.student_s}")
        if self.warmup_s > self.teacher_s:
            raise ValueError(f"warmup_s: {self.warmup_s} exceeds teacher_s {self.teacher_s}")
        return self


class StudentDAggerAgent(Agent):
    """A student driving in segments under the teacher's labels (see the module docstring)."""

    name = "student_dagger"
    privileged = True

    def setup(self, config) -> None:
        self.cfg = StudentDAggerConfig.from_dict(config)
        self.teacher = RoachEBAgent(self.cfg.teacher)
        self.student = load_agent(self.cfg.student, self.cfg.student_config)
        if self.student.privileged:
            raise ValueError(f"student: {self.cfg.student!r} is privileged; DAgger needs a sensor-only student")
        self.student_sensors = SensorInterface(self.student.sensors())
        self.planner_sensors = SensorInterface([s for s in self.student_sensors.specs if s["type"] in _PLANNER_SENSORS])
        self.last_labels = None
        self.expert_in_control = True
        self._set_tick_rate(0.1)  # until set_world gives the world's
        self.seed_noise(self.cfg.seed)

    def sensors(self) -> list[dict]:
        return self.teacher.sensors()

    def seed_noise(self, seed: int) -> None:
        """Reseed the teacher's steer noise and the segment schedule (the recorder: once per episode)."""
        self.teacher.seed_noise(seed)
        self.rng = np.random.default_rng([int(seed) & 0xFFFFFFFF, 0xDA66E5])
        self._tick = 0
        self._student_until = 0  # the current student segment ends before this tick
        self._student_from = self._teacher_ticks  # the next one starts at this tick

    def _ticks(self, seconds: float) -> int:
        return max(1, int(math.ceil(seconds / self._dt - 1e-9)))

    def _set_tick_rate(self, dt: float) -> None:
        self._dt = float(dt)
        self._teacher_ticks = self._ticks(self.cfg.teacher_s)
        self._warmup_ticks = self._ticks(self.cfg.warmup_s) if self.cfg.warmup_s > 0 else 0

    def set_world(self, world) -> None:
        super().set_world(world)
        self.teacher.set_world(world)
        self._set_tick_rate(world.dt)
        self._student_from = self._teacher_ticks

    def set_global_plan(self, gps_plan: list, world_plan: list) -> None:
        super().set_global_plan(gps_plan, world_plan)
        self.teacher.set_global_plan(gps_plan, world_plan)
        self.student.set_global_plan(gps_plan, world_plan)

    def phase(self) -> str:
        """``teacher``, ``warmup`` (the teacher drives, the student looks) or ``student`` at this tick."""
        if self._tick < self._student_until or self._tick >= self._student_from:
            return "student"
        if self._tick >= self._student_from - self._warmup_ticks:
            return "warmup"
        return "teacher"

    def run_step(self, input_data, timestamp) -> Control:
        if self.world is None:
            raise RuntimeError("student_dagger: privileged agent without a world; call set_world(world) first")
        teacher_ctrl = self.teacher.run_step(input_data, timestamp)
        self.last_labels = self.teacher.last_labels
        phase = self.phase()
        if phase == "student" and self._tick >= self._student_from:  # a student segment starts
            lo, hi = self.cfg.student_s
            self._student_until = self._tick + self._ticks(float(self.rng.uniform(lo, hi)))
            self._student_from = self._student_until + self._teacher_ticks
        hazard = bool(self.last_labels.emergency_brake)
        ctrl = teacher_ctrl
        if phase == "teacher":
            if hasattr(self.student, "localise"):  # keep its route planners where the ego is
                self.student.localise(self.planner_sensors.read(self.world))
        else:
            student_ctrl = self.student(self.student_sensors.read(self.world), timestamp)
            if phase == "student" and not hazard:
                ctrl = student_ctrl
            elif phase == "student":  # the safety driver brakes: the segment ends here
                self._student_until = self._tick
                self._student_from = self._tick + self._teacher_ticks
        self.expert_in_control = ctrl is teacher_ctrl
        self._tick += 1
        return ctrl

    def destroy(self) -> None:
        self.student.destroy()
        self.teacher.destroy()
