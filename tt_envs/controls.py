"""Roach's action mapping between one acceleration and the vehicle's (throttle, steer, brake), in one place.

Roach's policy outputs ``(acc, steer)`` in [-1, 1]: a positive acc is throttle, a negative one brake
(SPEC §6). The teacher's env and agent map an action to a control with :func:`acc_to_control`; the expert
labels, the DAgger collection's critical frames (Roach's rule: the executed acc and the teacher's differ by
more than 0.2) and the diagnostics read a control back with :func:`executed_acc`, the same rule for one
control or for a column of them. The teacher, the dataset writer and its reader all use it; it lives in
``tt_envs`` so that none of them imports another for it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["acc_to_control", "control_to_acc", "executed_acc"]


def acc_to_control(acc: float, steer: float) -> tuple[float, float, float]:
    """(acc, steer) → (throttle, steer, brake), Roach's mapping, clipped to [-1, 1]."""
    acc = float(np.clip(acc, -1.0, 1.0))
    steer = float(np.clip(steer, -1.0, 1.0))
    return (acc, steer, 0.0) if acc >= 0.0 else (0.0, steer, -acc)


def executed_acc(control: np.ndarray) -> np.ndarray:
    """The acc a ``(..., 3)`` (throttle, steer, brake) control executes: ``-brake`` when braking, else the
    throttle, clipped to [-1, 1] (the inverse of :func:`acc_to_control` on its outputs)."""
    c = np.asarray(control, np.float64)
    return np.clip(np.where(c[..., 2] > 0.0, -c[..., 2], c[..., 0]), -1.0, 1.0)


def control_to_acc(throttle: float, steer: float, brake: float) -> tuple[float, float]:
    """One control → ``(acc, steer)``, :func:`executed_acc`'s rule (the expert labels)."""
    return float(executed_acc(np.array([throttle, steer, brake]))), float(np.clip(steer, -1.0, 1.0))
