"""The released ThinkTwice agent's closed-loop control (SPEC §9), every constant a config value.

Per tick: steer from the control head (its Beta mode); TCP's waypoint PID (:class:`students.common.WaypointPID`)
gives a second opinion on throttle / brake; brake fully if either brakes more than ``brake_threshold``,
else full throttle, capped at ``throttle`` (``throttle_turn`` while turning, |steer| > ``turn_steer``) and
at ``crawl_throttle`` above ``speed_cap`` (``speed_cap_turn`` while turning). After standing (slower than
``stuck_speed``) for longer than ``stuck_s``, it creeps: throttle whenever either head asks for any
acceleration (TransFuser's rule, as the released agent). The released agent counts 20 ticks at 20 Hz; we
count seconds, so the rule is the same at our 10 Hz.
"""

from __future__ import annotations

import numpy as np

from students.config import ThinkTwiceControlConfig
from students.common import StandstillTimer, WaypointPID, clean_pid, head_control, wants_acceleration

__all__ = ["ThinkTwiceController"]


class ThinkTwiceController:
    def __init__(self, cfg: ThinkTwiceControlConfig, tick_hz: float) -> None:
        self.cfg = cfg
        self.pid = WaypointPID(cfg.pid)
        self.standstill = StandstillTimer(cfg.stuck_s, cfg.stuck_speed, tick_hz)

    def step(self, acc: float, steer: float, waypoints: np.ndarray, speed: float, target: np.ndarray) -> tuple[float, float, float, dict]:
        """(throttle, steer, brake, debug) from the head's (acc, steer) Beta mode in [-1, 1]², the
        waypoints (4, 2), the speed (m/s) and the target point (ego frame)."""
        c = self.cfg
        throttle_c, steer_c, brake_c = head_control(acc, steer)
        traj = self.pid.step(waypoints, speed, target)
        (throttle_t, _, brake_t), dbg = clean_pid(traj[:3]), traj[3]
        wants_acc = wants_acceleration((throttle_c, steer_c, brake_c), throttle_t, brake_t)
        wants_brake = brake_t > c.brake_threshold or brake_c > c.brake_threshold
        turning = abs(steer_c) > c.turn_steer
        throttle, brake = (0.0, 1.0) if wants_brake else (1.0, 0.0)
        stuck = self.standstill.step(speed)
        if stuck:
            throttle, brake = (1.0, 0.0) if wants_acc else (0.0, 1.0)
        cap = c.speed_cap_turn if turning else c.speed_cap
        max_throttle = c.crawl_throttle if speed > cap else (c.throttle_turn if turning else c.throttle)
        throttle = float(np.clip(throttle, 0.0, max_throttle))
        return throttle, float(steer_c), float(brake), {**dbg, "head": (throttle_c, steer_c, brake_c), "pid": (throttle_t, brake_t),
                                                         "stuck": bool(stuck), "turning": bool(turning)}
