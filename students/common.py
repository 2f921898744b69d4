"""What every student shares: the MLP helper, the Beta head and its mode, the image normalisation, and
TCP's waypoint PID (ThinkTwice's released agent uses it as its second opinion).

:class:`PIDController` is TCP's: the integral is the mean error over a window of ``n`` steps, the
derivative the last difference. :class:`WaypointPID` turns the 4 waypoints (ego frame, x forward,
y right, 0.5 s apart) into a control as released TCP's ``control_pid``: desired speed from the mean
waypoint spacing, steer toward the waypoint whose segment midpoint is nearest ``aim_dist`` (or the
target point, when it needs less steering or disagrees with the last segment while near), brake when
the desired speed is below ``brake_speed`` or the speed exceeds it by ``brake_ratio``.

:func:`beta_mode` is the teacher's (SPEC §7's mode rules), re-exported so that students import it from
here rather than from the teacher package.

:class:`StandstillTimer` and :func:`wants_acceleration` are the released ThinkTwice agent's creep rule
(TransFuser's, "crawl"): once the ego has stood longer than a limit, it drives on whenever either branch
asks for any acceleration. ThinkTwice's controller always applies it; TCP's applies it behind
``control.creep_s`` (released TCP has no such rule).
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from students.config import TCPControlConfig
from teacher.distributions import beta_mode

__all__ = ["Conv2d", "mlp", "BetaHead", "LOG_CONCENTRATION_MAX", "beta_mode", "IMAGENET_MEAN", "IMAGENET_STD", "image_stats", "normalise_image",
           "PIDController", "WaypointPID", "waypoint_speed", "pid_brakes", "head_control", "clean_pid", "wants_acceleration", "StandstillTimer"]

IMAGENET_MEAN = (0.485, 0.456, 0.406)
IMAGENET_STD = (0.229, 0.224, 0.225)


_ONEDNN = torch.backends.mkldnn.is_available()


class Conv2d(nn.Conv2d):
    """``nn.Conv2d`` that runs oneDNN (``torch.mkldnn_convolution``) whenever no gradient is recorded.

    PyTorch's CPU dispatcher sends a convolution to its im2col path when the batch is 1, the kernel at
    most 3 × 3 and the input small (≤ 20,480 values), or when the kernel is 1 × 1 on one thread: exactly
    the agent's case (one sample, 21 × 21 BEV maps, one core), where oneDNN runs the same convolution
    1.5 times as fast. Training batches reach oneDNN through the dispatcher anyway, so the agent now
    runs the kernel training uses; the results agree to float rounding. Same parameters and state-dict
    keys as ``nn.Conv2d``.
    """

    def _conv_forward(self, input: torch.Tensor, weight: torch.Tensor, bias: torch.Tensor | None) -> torch.Tensor:
        if (not torch.is_grad_enabled() and input.device.type == "cpu" and input.dtype == torch.float32
                and self.padding_mode == "zeros" and not isinstance(self.padding, str) and _ONEDNN):
            return torch.mkldnn_convolution(input, weight, bias, self.padding, self.stride, self.dilation, self.groups)
        return super()._conv_forward(input, weight, bias)


def normalise_image(image: torch.Tensor, mean: torch.Tensor, std: torch.Tensor) -> torch.Tensor:
    """uint8 (N, 3, H, W) → float, ImageNet-normalised with ``mean`` / ``std`` given in 0–255 units
    (the models keep them as non-persistent buffers: :func:`image_stats`)."""
    return (image.float() - mean) / std


def image_stats() -> tuple[torch.Tensor, torch.Tensor]:
    """ImageNet mean and std in 0–255 units, shaped (1, 3, 1, 1)."""
    return torch.tensor(IMAGENET_MEAN).view(1, 3, 1, 1) * 255.0, torch.tensor(IMAGENET_STD).view(1, 3, 1, 1) * 255.0


def mlp(*sizes: int, last_relu: bool = True, dropout_at: int | None = None, p: float = 0.0) -> nn.Sequential:
    layers: list[nn.Module] = []
    for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers.append(nn.Linear(a, b))
        if dropout_at == i and p > 0:
            layers.append(nn.Dropout(p))
        if i < len(sizes) - 2 or last_relu:
            layers.append(nn.ReLU(inplace=True))
    return nn.Sequential(*layers)


#: bound of the Beta head's log-concentration (α, β ∈ (e⁻¹⁰, e¹⁰) + floor), reached smoothly (tanh)
LOG_CONCENTRATION_MAX = 10.0


class BetaHead(nn.Module):
    """256 → (α, β) > 0 per action dimension: ``alpha`` / ``beta`` are TCP's ``dist_mu`` / ``dist_sigma``.

    ``kind="softplus"`` is TCP's and the teacher's head (``softplus(Wx + b)``), the one
    ``train.teacher_init`` can load the teacher's weights into. ``kind="exp"`` (the default) is
    ``exp`` of a tanh-bounded linear output, a departure for training from scratch: our teacher's Betas
    are sharp (α + β of the steer label: median 1202, 95th percentile 4739 on a 1249-frame collection;
    acc: 45 / 376), and a softplus output must grow linearly to reach them, which the KL's gradients do
    not manage from a random init; on a log scale the same concentrations are 7–8.5. The log is bounded
    by a tanh rather than a clamp, which would stop the gradient of a head that overshoots.
    """

    def __init__(self, hidden: int, floor: float, kind: str = "exp") -> None:
        super().__init__()
        if kind not in ("exp", "softplus"):
            raise ValueError(f"model.beta_head: unknown {kind!r}; known: exp, softplus")
        self.alpha = nn.Linear(hidden, 2)
        self.beta = nn.Linear(hidden, 2)
        self.floor = float(floor)
        self.kind = kind

    def _positive(self, x: torch.Tensor) -> torch.Tensor:
        if self.kind == "softplus":
            return F.softplus(x) + self.floor
        m = LOG_CONCENTRATION_MAX
        return torch.exp(m * torch.tanh(x / m)) + self.floor

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return self._positive(self.alpha(x)), self._positive(self.beta(x))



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


def waypoint_speed(waypoints: np.ndarray) -> np.ndarray:
    """The PID's desired speed (m/s) of waypoints (..., K, 2), 0.5 s apart: the mean spacing × 2 (from the
    ego's origin when K is 1)."""
    wp = np.asarray(waypoints, np.float64)
    if wp.shape[-2] == 1:
        wp = np.concatenate([np.zeros_like(wp), wp], axis=-2)
    return np.linalg.norm(np.diff(wp, axis=-2), axis=-1).mean(axis=-1) * 2.0


def pid_brakes(desired: np.ndarray | float, speed: np.ndarray | float, cfg: TCPControlConfig) -> np.ndarray:
    """The PID's brake rule: the desired speed below ``brake_speed``, or the speed above it by ``brake_ratio``."""
    d = np.asarray(desired, np.float64)
    return (d < cfg.brake_speed) | (np.asarray(speed, np.float64) / np.maximum(d, 1e-9) > cfg.brake_ratio)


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
        desired = float(waypoint_speed(wp))
        mids = np.linalg.norm((pts[1:] + pts[:-1]) / 2.0, axis=1)
        aim = pts[int(np.argmin(np.abs(c.aim_dist - mids)))]
        angle, angle_last, angle_target = _angle(aim), _angle(seg[-1]), _angle(target)
        use_target = abs(angle_target) < abs(angle) or (abs(angle_target - angle_last) > c.angle_thresh and target[0] < c.dist_thresh)
        steer = float(np.clip(self.turn.step(angle_target if use_target else angle), -1.0, 1.0))
        brake = bool(pid_brakes(desired, speed, c))
        delta = float(np.clip(desired - speed, 0.0, c.clip_delta))
        throttle = float(np.clip(self.speed.step(delta), 0.0, c.max_throttle))
        if brake:
            throttle = 0.0
        return throttle, steer, float(brake), {"desired_speed": desired, "aim": aim.tolist(), "use_target": bool(use_target)}


def head_control(acc: float, steer: float) -> tuple[float, float, float]:
    """The control head's (acc, steer) in [-1, 1]² (Beta mode) → (throttle, steer, brake)."""
    acc, steer = float(np.clip(acc, -1.0, 1.0)), float(np.clip(steer, -1.0, 1.0))
    return (acc, steer, 0.0) if acc >= 0.0 else (0.0, steer, -acc)


def clean_pid(traj: tuple[float, float, float]) -> tuple[float, float, float]:
    """TCP's agent on the PID's (throttle, steer, brake): a brake below 0.05, or below the throttle, is none
    (ThinkTwice's released agent does the same before its own rules)."""
    tt, st, bt = traj
    if bt < 0.05:
        bt = 0.0
    if tt > bt:
        bt = 0.0
    return tt, st, bt


def wants_acceleration(head: tuple[float, float, float], pid_throttle: float, pid_brake: float) -> bool:
    """The released ThinkTwice agent's ``overall_pred_is_accel``: the head's (throttle, steer, brake) or
    the PID's throttle / brake asks for any acceleration (throttle above 0 or brake below 0.95)."""
    return head[0] > 0 or pid_throttle > 0 or head[2] < 0.95 or pid_brake < 0.95


class StandstillTimer:
    """Counts the ticks the ego has stood (speed below ``speed_ms``); the count restarts at the first
    faster tick. :meth:`step` answers whether the ego had stood longer than ``limit_s`` *before* this
    tick's speed is counted, as the released agent checks its ``stuck_detector`` before updating it.
    The limit is in seconds (the released 20 ticks at 20 Hz are 1 s), so the rule is the same at our 10 Hz."""

    def __init__(self, limit_s: float, speed_ms: float, tick_hz: float) -> None:
        self.limit_ticks = float(limit_s) * float(tick_hz)
        self.speed_ms = float(speed_ms)
        self.ticks = 0

    def step(self, speed: float) -> bool:
        stuck = self.ticks > self.limit_ticks
        self.ticks = self.ticks + 1 if speed < self.speed_ms else 0
        return stuck
