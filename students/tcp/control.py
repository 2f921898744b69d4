"""TCP's closed-loop control (SPEC §8): a PID on the predicted waypoints, fused with the control head.

:class:`PIDController` is TCP's: the integral is the mean error over a window of ``n`` steps, the
derivative the last difference. :class:`WaypointPID` turns the 4 waypoints (ego frame, x forward,
y right, 0.5 s apart) into a control as ``TCP.control_pid``: desired speed from the mean waypoint
spacing, steer toward the waypoint whose segment midpoint is nearest ``aim_dist`` (or the target
point, when it needs less steering or disagrees with the last segment while near), brake when the
desired speed is below ``brake_speed`` or the speed exceeds it by ``brake_ratio``. :func:`fuse` mixes
it with the control head's Beta-mode action; :class:`Fusion` chooses the head's share each tick:

* ``blend: paper``: ``control_weight`` to the head (the paper's text: 0.5 / 0.5);
* ``blend: released``: the released ``tcp_agent.py``: the PID gets ``1 − released_alpha`` (0.7) and the head
  ``released_alpha`` (0.3), except while turning (more than ``turn_share`` of the last ``turn_window_s``
  of fused |steer| above ``turn_steer``: 10 of 20 ticks at 20 Hz), when the shares swap. The window is
  counted in seconds, so at our 10 Hz it is 10 ticks and the rule stays the released one.

Departure: we tick at 10 Hz (CARLA's TCP agent at 20 Hz), so the PID's window of 40 steps spans 4 s, not
2 s (TCP's config counts steps).
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from students.config import TCPControlConfig

__all__ = ["PIDController", "WaypointPID", "Fusion", "fuse", "head_control"]


class PIDController:
    def __init__(self, kp: float, ki: float, kd: float, n: int) -> None:
        self.kp, self.ki, self.kd = float(kp), float(ki), float(kd)
        self.window: deque[float] = deque([0.0] * int(n), maxlen=int(n))

    def step(self, error: float) -> float:
        self.window.append(float(error))
        integral = float(np.mean(self.window)) if len(self.window) >= 2 else 0.0
        derivative = self.window[-1] - self.window[-2] if len(self.window) >= 2 else 0.0
        return self.kp * float(error) + self.ki * integral + self.kd * derivative


def _angle(v: np.ndarray) -> float:
    """Heading of ego-frame vector ``v`` in units of 90° (positive: to the right, CARLA's steer sign)."""
    return math.degrees(math.atan2(float(v[1]), float(v[0]))) / 90.0


class WaypointPID:
    def __init__(self, cfg: TCPControlConfig) -> None:
        self.cfg = cfg
        self.turn = PIDController(cfg.turn_kp, cfg.turn_ki, cfg.turn_kd, cfg.turn_n)
        self.speed = PIDController(cfg.speed_kp, cfg.speed_ki, cfg.speed_kd, cfg.speed_n)

    def step(self, waypoints: np.ndarray, speed: float, target: np.ndarray) -> tuple[float, float, float, dict]:
        """(throttle, steer, brake, debug) for waypoints (K, 2), speed (m/s) and target point (2,)."""
        c = self.cfg
        wp = np.asarray(waypoints, np.float64).reshape(-1, 2)
        target = np.asarray(target, np.float64).reshape(2)
        pts = np.concatenate([np.zeros((1, 2)), wp]) if len(wp) == 1 else wp
        seg = np.diff(pts, axis=0)
        desired = float(np.linalg.norm(seg, axis=1).mean() * 2.0)  # waypoints 0.5 s apart
        mids = np.linalg.norm((pts[1:] + pts[:-1]) / 2.0, axis=1)
        aim = pts[int(np.argmin(np.abs(c.aim_dist - mids)))]
        angle, angle_last, angle_target = _angle(aim), _angle(seg[-1]), _angle(target)
        use_target = abs(angle_target) < abs(angle) or (abs(angle_target - angle_last) > c.angle_thresh and target[0] < c.dist_thresh)
        steer = float(np.clip(self.turn.step(angle_target if use_target else angle), -1.0, 1.0))
        brake = desired < c.brake_speed or (speed / max(desired, 1e-9)) > c.brake_ratio
        delta = float(np.clip(desired - speed, 0.0, c.clip_delta))
        throttle = float(np.clip(self.speed.step(delta), 0.0, c.max_throttle))
        if brake:
            throttle = 0.0
        return throttle, steer, float(brake), {"desired_speed": desired, "aim": aim.tolist(), "use_target": bool(use_target)}


def head_control(acc: float, steer: float) -> tuple[float, float, float]:
    """The control head's (acc, steer) in [-1, 1]² (Beta mode) → (throttle, steer, brake)."""
    acc, steer = float(np.clip(acc, -1.0, 1.0)), float(np.clip(steer, -1.0, 1.0))
    return (acc, steer, 0.0) if acc >= 0.0 else (0.0, steer, -acc)


def fuse(ctrl: tuple[float, float, float], traj: tuple[float, float, float], cfg: TCPControlConfig,
         weight: float | None = None) -> tuple[float, float, float]:
    """``weight`` (default ``control_weight``) · head + (1 − it) · PID per channel (TCP's agent), throttle
    ≤ ``max_throttle``, no throttle above a ``brake_cut`` brake."""
    w = cfg.control_weight if weight is None else float(weight)
    tt, st, bt = traj
    if bt < 0.05:
        bt = 0.0
    if tt > bt:
        bt = 0.0
    throttle = float(np.clip(w * ctrl[0] + (1 - w) * tt, 0.0, cfg.max_throttle))
    steer = float(np.clip(w * ctrl[1] + (1 - w) * st, -1.0, 1.0))
    brake = float(np.clip(w * ctrl[2] + (1 - w) * bt, 0.0, 1.0))
    if brake > cfg.brake_cut:
        throttle = 0.0
    return throttle, steer, brake


class Fusion:
    """The head's share of the fused control, tick by tick (``blend``: see the module docstring)."""

    def __init__(self, cfg: TCPControlConfig, tick_hz: float) -> None:
        self.cfg = cfg
        self.steers: deque[float] = deque(maxlen=max(1, int(round(cfg.turn_window_s * float(tick_hz)))))
        self.turning = False

    def head_weight(self) -> float:
        c = self.cfg
        if c.blend == "paper":
            return c.control_weight
        return 1.0 - c.released_alpha if self.turning else c.released_alpha

    def step(self, ctrl: tuple[float, float, float], traj: tuple[float, float, float]) -> tuple[float, float, float]:
        """The fused (throttle, steer, brake); the turning status for the next tick follows from its steer."""
        out = fuse(ctrl, traj, self.cfg, self.head_weight())
        self.steers.append(abs(out[1]))
        n = sum(1 for s in self.steers if s > self.cfg.turn_steer)
        self.turning = n > self.cfg.turn_share * self.steers.maxlen
        return out
