"""TCP's closed-loop control (SPEC §8): the waypoint PID (:class:`students.common.WaypointPID`) fused with
the control head. :func:`fuse` mixes the PID's control with the control head's Beta-mode action;
:class:`Fusion` chooses the head's share each tick:

* ``blend: paper``: ``control_weight`` to the head (the paper's text: 0.5 / 0.5);
* ``blend: released``: the released ``tcp_agent.py``: the PID gets ``1 − released_alpha`` (0.7) and the head
  ``released_alpha`` (0.3), except while turning (more than ``turn_share`` of the last ``turn_window_s``
  of fused |steer| above ``turn_steer``: 10 of 20 ticks at 20 Hz), when the shares swap. The window is
  counted in seconds, so at our 10 Hz it is 10 ticks and the rule stays the released one.

Departure from released TCP, which has no such rule: the released ThinkTwice agent's creep
(:class:`students.common.StandstillTimer`; ``creep_s`` 1.0, ``None`` turns it off): once the ego has stood
longer than ``creep_s``, the fused control becomes ``creep_throttle`` and no brake whenever either
branch asks for any acceleration. It is on because it won its arm on ``teacher_val``
(docs/experiments/students.md, "The creep arm").
ThinkTwice's released agent, built on TCP's, takes the rule from TransFuser ("crawl"): a student that
brakes a little at standstill with nothing in the way drives on instead of standing until the
leaderboard's blocked rule ends the route.

Departure: we tick at 10 Hz (CARLA's TCP agent at 20 Hz), so the PID's window of 40 steps spans 4 s, not
2 s (TCP's config counts steps).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from students.common import StandstillTimer, clean_pid, wants_acceleration
from students.config import TCPControlConfig

__all__ = ["Fusion", "fuse"]


def fuse(ctrl: tuple[float, float, float], traj: tuple[float, float, float], cfg: TCPControlConfig,
         weight: float | None = None) -> tuple[float, float, float]:
    """``weight`` (default ``control_weight``) · head + (1 − it) · PID per channel (TCP's agent), throttle
    ≤ ``max_throttle``, no throttle above a ``brake_cut`` brake."""
    w = cfg.control_weight if weight is None else float(weight)
    tt, st, bt = clean_pid(traj)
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
        self.standstill = StandstillTimer(cfg.creep_s, cfg.creep_speed, tick_hz) if cfg.creep_s is not None else None
        self.creeping = False

    def head_weight(self) -> float:
        c = self.cfg
        if c.blend == "paper":
            return c.control_weight
        return 1.0 - c.released_alpha if self.turning else c.released_alpha

    def step(self, ctrl: tuple[float, float, float], traj: tuple[float, float, float], speed: float) -> tuple[float, float, float]:
        """The fused (throttle, steer, brake) at ``speed`` (m/s); the turning status for the next tick
        follows from its steer."""
        out = fuse(ctrl, traj, self.cfg, self.head_weight())
        self.creeping = False
        if self.standstill is not None and self.standstill.step(speed):
            tt, _, bt = clean_pid(traj)
            if wants_acceleration(ctrl, tt, bt):
                out, self.creeping = (self.cfg.creep_throttle, out[1], 0.0), True
        self.steers.append(abs(out[1]))
        n = sum(1 for s in self.steers if s > self.cfg.turn_steer)
        self.turning = n > self.cfg.turn_share * self.steers.maxlen
        return out
