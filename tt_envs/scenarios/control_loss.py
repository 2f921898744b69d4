"""Scenario 1, control loss (SPEC §4): at three points past the trigger the ego's control is jittered.

At each point (``noise_at_m``, default 14, 48 and 74 m of route past the trigger) and for ``steps``
ticks (default 10) the agent's control is perturbed before it reaches the ego dynamics::

    steer    += N(0, steer_std)                        steer_std = 0.01
    throttle += throttle_bump + |N(0, steer_std)|      throttle_bump = 0.045

(LB 1.0's ControlLoss jitters the steering with N(0, 0.01) and bumps the throttle by ~0.045 for 10
ticks.) The brake is left alone. ``World.control`` / ``EgoMeasurements.control`` report the applied
control, ``ScenarioManager.agent_control`` the agent's.
"""

from __future__ import annotations

import numpy as np

from tt_envs.scenarios.base import Scenario, ego_route_s, param


class ControlLoss(Scenario):
    type_id = 1
    name = "control_loss"

    def configure(self, p) -> None:
        at = p.get("noise_at_m", (14.0, 48.0, 74.0))
        try:
            self.noise_at = [float(x) for x in at]
        except (TypeError, ValueError):
            raise ValueError(f"scenario 1: noise_at_m must be a list of distances, got {at!r}") from None
        if not self.noise_at or any(not np.isfinite(x) or x < 0.0 for x in self.noise_at):
            raise ValueError(f"scenario 1: noise_at_m must be non-negative distances, got {at!r}")
        self.noise_at.sort()
        self.steer_std = param(p, "steer_std", 0.01, 0.0, 1.0)
        self.throttle_bump = param(p, "throttle_bump", 0.045, 0.0, 1.0)
        self.steps = int(param(p, "steps", 10, 1, 1000))

    def setup(self, world) -> None:
        self.base_s = float(world.route.s_along[self.trigger_index])
        self._next = 0  # next noise point
        self._left = 0  # ticks of noise left at the current point
        self.info["noise_ticks"] = []  # (point, world time) of every perturbed tick

    def control(self, world, control):
        if self._left == 0 and self._next < len(self.noise_at):
            if ego_route_s(world) >= self.base_s + self.noise_at[self._next]:
                self._next += 1
                self._left = self.steps
        if self._left == 0:
            if self._next >= len(self.noise_at):
                self.finish(world)
            return control
        self._left -= 1
        throttle, steer, brake = control
        steer = steer + float(self.rng.normal(0.0, self.steer_std))
        throttle = throttle + self.throttle_bump + abs(float(self.rng.normal(0.0, self.steer_std)))
        self.info["noise_ticks"].append((self._next - 1, float(world.time)))
        return (min(throttle, 1.0), steer, brake)
