"""What a collected episode's frames are trained on: smoothed labels, discounted returns, minibatch weights.

* the acceleration labels pass a running median of ``bc.label_median_ticks`` ticks: the autopilot's
  forecasts flicker (most of its braking runs in expert driving are one tick long, between "go"
  labels), and such one-tick brakes are targets in states that look like cruising;
* each frame's value target is the discounted Roach return of the rest of its episode;
* minibatches are drawn with per-frame weights, because most ticks are cruising and the frames that
  decide the driving score are rare: ``brake_weight`` where the expert brakes while moving,
  ``start_weight`` where the ego stands and the label is "go" (else a clone learns "brake while
  standing", the inertia problem of behaviour cloning), ``turn_weight`` where the steer label is at
  least ``turn_steer`` (else sharp turns are under-steered) — the largest of these, not the product —
  times ``failure_weight`` over the last ``failure_window_s`` of a policy-driven episode that failed.
"""

from __future__ import annotations

import numpy as np

from teacher.config import BCConfig

__all__ = ["START_SPEED_MS", "BRAKE_LABEL", "BRAKE_SPEED_MS", "median_labels", "discounted", "frame_weights"]

#: below this speed (m/s) a frame whose label is "go" is a start (``bc.start_weight``)
START_SPEED_MS = 0.5
#: a label below this acceleration at a speed above BRAKE_SPEED_MS is a brake (``bc.brake_weight``)
BRAKE_LABEL = -0.2
BRAKE_SPEED_MS = 1.0


def median_labels(acc: np.ndarray, n: int) -> np.ndarray:
    """Running median over ``n`` ticks (odd), centred, the episode's first / last label repeated at its
    ends: runs shorter than ``(n + 1) // 2`` ticks between longer ones are removed, steps are kept."""
    acc = np.asarray(acc, np.float32)
    if n <= 1 or len(acc) == 0:
        return acc.copy()
    h = n // 2
    padded = np.concatenate([np.full(h, acc[0]), acc, np.full(h, acc[-1])]).astype(np.float32)
    return np.median(np.lib.stride_tricks.sliding_window_view(padded, n), axis=1).astype(np.float32)


def discounted(rewards: list[float], gamma: float) -> np.ndarray:
    """``out[t] = Σ_k gamma**k · rewards[t + k]`` (float32)."""
    out = np.zeros(len(rewards), np.float32)
    g = 0.0
    for i in range(len(rewards) - 1, -1, -1):
        g = rewards[i] + gamma * g
        out[i] = g
    return out


def frame_weights(labels: np.ndarray, speed: np.ndarray, cfg: BCConfig, *, failed_policy_episode: bool,
                  dt: float) -> np.ndarray:
    """The sampling weight of each frame of one episode (see the module docstring)."""
    brake = (labels[:, 0] < BRAKE_LABEL) & (speed > BRAKE_SPEED_MS)
    weights = np.where(brake, float(cfg.brake_weight), 1.0)
    start = (labels[:, 0] > 0.0) & (speed < START_SPEED_MS)
    turn = np.abs(labels[:, 1]) >= float(cfg.turn_steer)
    for mask, w in ((start, cfg.start_weight), (turn, cfg.turn_weight)):
        weights[mask] = np.maximum(weights[mask], float(w))  # the larger weight, not the product
    if failed_policy_episode:
        n_win = int(round(cfg.failure_window_s / float(dt)))
        weights[max(len(weights) - n_win, 0):] *= float(cfg.failure_weight)  # the run-up to the failure
    return weights
