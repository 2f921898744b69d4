"""Ego vehicle: a kinematic bicycle driven by CARLA-style controls.

Why a kinematic bicycle: Roach/ThinkTwice drive at urban speeds (mostly < 12 m/s) where tyre slip is
small, and the agent only sees pose, speed and IMU-like signals, so a kinematic model with a few
first-order effects (steering lag, speed-dependent traction limit, drag, rolling resistance, engine
braking, a power-limited drive) gives CARLA-like behaviour at a tiny per-tick cost.

Conventions (``tt_envs.constants``): world frame x east, y south, ``yaw = atan2(dy, dx)`` positive
clockwise seen from above; ego frame x forward, y right. A positive steer turns *right*, so with a
positive speed the yaw grows and, driving east, y grows.

Reference point: ``x, y`` is the **bounding-box centre** (what CARLA reports as the actor location
for the leaderboard's purposes, what the BEV and collision boxes use). The bicycle kinematics are
written about that point with the rear axle ``rear_axle_offset`` metres behind it:

    beta    = atan(l_r tan(delta) / L)          (slip angle of the centre point)
    x_dot   = v cos(yaw + beta),  y_dot = v sin(yaw + beta)
    yaw_dot = v sin(beta) / l_r = v cos(beta) tan(delta) / L

where ``v`` (:attr:`EgoDynamics.speed`) is the speed of the centre point. In a steady turn the
rear axle runs on a circle of radius ``L / tan(delta)`` and the centre on ``sqrt(R^2 + l_r^2)``.

Per step the steering angle and the acceleration are held constant, the travelled distance is the
exact distance of a constant-acceleration motion (stopping at zero speed inside the step if it
comes to rest) and the pose moves on the exact circular arc of that length, so the result is
deterministic and insensitive to the tick length (10 Hz or 20 Hz).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["EgoParams", "EgoDynamics"]

GRAVITY = 9.81


@dataclass(frozen=True)
class EgoParams:
    """Physical parameters of the ego car (a Lincoln MKZ / Tesla Model 3 class sedan).

    Longitudinal model, per unit mass (all in m/s^2)::

        a = throttle * min(max_accel, drive_power / v) * governor(v)
            - brake * max_brake_decel
            - rolling_resistance - drag_coeff * v^2
            - (1 - throttle) * engine_brake_decel * min(1, v / engine_brake_full_speed)

    ``governor`` ramps the drive to zero over the last ``governor_band`` m/s below ``max_speed``.
    Resistive terms never push the car backwards: the speed is clamped at 0 (no reverse).
    """

    #: Bounding-box length along the heading [m] (MKZ 4.93, Model 3 4.69).
    length: float = 4.9
    #: Bounding-box width [m] (mirrors excluded).
    width: float = 2.1
    #: Axle-to-axle distance L [m] (MKZ 2.85, Model 3 2.88).
    wheelbase: float = 2.9
    #: Distance from the rear axle forward to the bounding-box centre l_r [m]. With a 1.05 m rear
    #: overhang and a 4.9 m box the rear axle sits 2.45 - 1.05 = 1.4 m behind the centre.
    rear_axle_offset: float = 1.4
    #: Effective front-wheel angle at ``steer = +-1`` [rad]. CARLA's physics files quote ~70 deg
    #: for its cars, but that is the steering-wheel scale; a real sedan's road wheels lock at about
    #: 35 deg, which with this wheelbase gives an ~11.8 m kerb-to-kerb turning circle (Model 3:
    #: 11.6 m). 35 deg = 0.6109 rad.
    max_steer_angle: float = math.radians(35.0)
    #: First-order time constant of the wheel angle following the command [s] (EPS actuator).
    steer_time_constant: float = 0.15
    #: Maximum wheel-angle rate [rad/s] (~60 deg/s at the road wheel, lock to lock in ~1.2 s).
    max_steer_rate: float = math.radians(60.0)
    #: Lateral acceleration the tyres can sustain [m/s^2] (mu ~0.9). At speed the path curvature
    #: is capped at ``max_lateral_accel / v^2`` (understeer), the kinematic model's missing grip.
    max_lateral_accel: float = 8.5
    #: Traction-limited drive at low speed, throttle = 1 [m/s^2].
    max_accel: float = 3.8
    #: Specific drive power [W/kg = m^2/s^3]: above ``drive_power / max_accel`` (~15.8 m/s) the
    #: drive falls as 1/v. 60 W/kg is a ~110 kW, 1.8 t sedan -> 0-100 km/h in about 9 s.
    drive_power: float = 60.0
    #: Top speed [m/s] (144 km/h), enforced by a governor.
    max_speed: float = 40.0
    #: Width of the governor ramp below ``max_speed`` [m/s].
    governor_band: float = 2.0
    #: Deceleration at ``brake = 1`` [m/s^2] (dry asphalt emergency stop ~0.8 g).
    max_brake_decel: float = 8.0
    #: Rolling resistance [m/s^2] (c_rr ~0.015 times g).
    rolling_resistance: float = 0.15
    #: Aerodynamic drag per unit mass, 0.5 rho Cd A / m [1/m] (0.5*1.2*0.28*2.3/1800 ~ 2.1e-4, a bit
    #: more for drivetrain losses).
    drag_coeff: float = 3.5e-4
    #: Engine braking at zero throttle and full speed-scale [m/s^2]; makes coasting CARLA-like
    #: (releasing the throttle slows the car noticeably) while vanishing at standstill.
    engine_brake_decel: float = 0.5
    #: Speed above which engine braking is at its full value [m/s].
    engine_brake_full_speed: float = 5.0

    def __post_init__(self) -> None:
        if not 0.0 < self.rear_axle_offset < self.wheelbase:
            raise ValueError("EgoParams: rear_axle_offset must lie strictly inside the wheelbase")
        for name in ("length", "width", "wheelbase", "max_steer_angle", "max_steer_rate", "max_accel",
                     "drive_power", "max_speed", "max_brake_decel", "max_lateral_accel",
                     "engine_brake_full_speed"):
            if getattr(self, name) <= 0.0:
                raise ValueError(f"EgoParams: {name} must be > 0")
        if self.steer_time_constant < 0.0 or self.governor_band <= 0.0:
            raise ValueError("EgoParams: steer_time_constant must be >= 0 and governor_band > 0")

    @property
    def front_axle_offset(self) -> float:
        """Distance from the bounding-box centre forward to the front axle [m]."""
        return self.wheelbase - self.rear_axle_offset

    @property
    def min_turn_radius(self) -> float:
        """Rear-axle turning radius at full lock [m]."""
        return self.wheelbase / math.tan(self.max_steer_angle)


class EgoDynamics:
    """Mutable ego state stepped by ``(throttle, steer, brake)``.

    Attributes (all Python floats, world frame):
        x, y: bounding-box centre [m].
        yaw: heading [rad], wrapped to [-pi, pi).
        speed: speed of the centre point [m/s], >= 0.
        steer_angle: current front-wheel angle [rad] (positive = right).
        accel_lon, accel_lat: ego-frame (x forward, y right) acceleration of the centre over the
            last step [m/s^2]; ``accel_lat`` is positive when turning right.
        yaw_rate: mean yaw rate over the last step [rad/s].

    The velocity accessors use the slip angle of the last step (the traction-limited one when the
    curvature cap was active), so they agree with how the pose actually moved.
    """

    __slots__ = ("params", "x", "y", "yaw", "speed", "steer_angle", "accel_lon", "accel_lat",
                 "yaw_rate", "last_control", "_beta")

    def __init__(
        self,
        params: EgoParams | None = None,
        x: float = 0.0,
        y: float = 0.0,
        yaw: float = 0.0,
        speed: float = 0.0,
        steer_angle: float = 0.0,
    ) -> None:
        self.params = params if params is not None else EgoParams()
        self.reset(x, y, yaw, speed, steer_angle)

    def reset(self, x: float, y: float, yaw: float, speed: float = 0.0, steer_angle: float = 0.0) -> None:
        """Place the car; derived quantities are zeroed."""
        p = self.params
        self.x = float(x)
        self.y = float(y)
        self.yaw = _wrap(float(yaw))
        self.speed = max(0.0, float(speed))
        self.steer_angle = min(max(float(steer_angle), -p.max_steer_angle), p.max_steer_angle)
        self.accel_lon = 0.0
        self.accel_lat = 0.0
        self.yaw_rate = 0.0
        self.last_control = (0.0, 0.0, 0.0)
        self._beta = self.slip_angle()

    # ------------------------------------------------------------------------------------------
    def longitudinal_accel(self, throttle: float, brake: float, speed: float) -> float:
        """Net acceleration [m/s^2] of the longitudinal model at ``speed`` (see :class:`EgoParams`)."""
        p = self.params
        v = max(speed, 0.0)
        drive = p.max_accel if v * p.max_accel <= p.drive_power else p.drive_power / v
        governor = min(max((p.max_speed - v) / p.governor_band, 0.0), 1.0)
        resist = p.rolling_resistance + p.drag_coeff * v * v
        resist += (1.0 - throttle) * p.engine_brake_decel * min(1.0, v / p.engine_brake_full_speed)
        return throttle * drive * governor - brake * p.max_brake_decel - resist

    def slip_angle(self, steer_angle: float | None = None) -> float:
        """Geometric slip angle ``atan(l_r tan(delta) / L)`` of the centre (default: current wheel angle).

        This is the no-slip value; the last step's possibly traction-limited value is :attr:`beta`.
        """
        p = self.params
        d = self.steer_angle if steer_angle is None else steer_angle
        return math.atan(p.rear_axle_offset * math.tan(d) / p.wheelbase)

    def step(self, throttle: float, steer: float, brake: float, dt: float) -> None:
        """Advance the state by ``dt`` seconds under a CARLA ``VehicleControl``.

        Inputs are clipped to their CARLA ranges (throttle, brake in [0, 1]; steer in [-1, 1]); NaNs
        are treated as 0 so a broken policy output cannot corrupt the state.
        """
        if dt <= 0.0:
            raise ValueError(f"EgoDynamics.step: dt must be > 0, got {dt}")
        p = self.params
        throttle = _clip01(throttle)
        brake = _clip01(brake)
        steer = 0.0 if steer != steer else min(max(float(steer), -1.0), 1.0)
        self.last_control = (throttle, steer, brake)

        # --- Steering: exact first-order lag towards the command, then the rate limit. ---------
        target = steer * p.max_steer_angle
        if p.steer_time_constant > 0.0:
            alpha = 1.0 - math.exp(-dt / p.steer_time_constant)
        else:
            alpha = 1.0
        delta_step = alpha * (target - self.steer_angle)
        max_delta = p.max_steer_rate * dt
        delta_step = min(max(delta_step, -max_delta), max_delta)
        delta = self.steer_angle + delta_step
        self.steer_angle = delta

        # --- Longitudinal: constant acceleration over the step, stop at zero (no reverse). -----
        v0 = self.speed
        a = self.longitudinal_accel(throttle, brake, v0)
        v1 = v0 + a * dt
        if v1 <= 0.0:
            v1 = 0.0
            dist = 0.5 * v0 * v0 / -a if a < 0.0 else 0.0
        else:
            dist = 0.5 * (v0 + v1) * dt

        # --- Path: curvature of the centre point, traction-limited at speed. ------------------
        tan_d = math.tan(delta)
        beta = math.atan(p.rear_axle_offset * tan_d / p.wheelbase)
        # Yaw change per metre travelled by the centre: sin(beta) / l_r.
        curvature = math.sin(beta) / p.rear_axle_offset
        v_mean = dist / dt
        v_ref = max(v0, v1)
        if v_ref > 0.0:
            k_max = p.max_lateral_accel / (v_ref * v_ref)
            if abs(curvature) > k_max:
                curvature = math.copysign(k_max, curvature)
                # Keep the slip angle consistent with the limited curvature (k = sin(beta) / l_r).
                beta = math.asin(max(-1.0, min(1.0, curvature * p.rear_axle_offset)))

        dyaw = curvature * dist
        course = self.yaw + beta
        if abs(dyaw) > 1e-9:
            r = dist / dyaw
            self.x += r * (math.sin(course + dyaw) - math.sin(course))
            self.y -= r * (math.cos(course + dyaw) - math.cos(course))
        else:  # straight-line limit of the arc (second-order accurate in dyaw)
            mid = course + 0.5 * dyaw
            self.x += dist * math.cos(mid)
            self.y += dist * math.sin(mid)
        self.yaw = _wrap(self.yaw + dyaw)
        self.speed = v1
        self._beta = beta

        # --- Derived signals of this step. ------------------------------------------------------
        self.yaw_rate = dyaw / dt
        a_t = (v1 - v0) / dt  # along the path
        a_n = v_mean * v_mean * curvature  # towards the turn centre (right for curvature > 0)
        cb, sb = math.cos(beta), math.sin(beta)
        # Path frame is the ego frame rotated by beta.
        self.accel_lon = a_t * cb - a_n * sb
        self.accel_lat = a_t * sb + a_n * cb

    # ------------------------------------------------------------------------------------------
    @property
    def beta(self) -> float:
        """Slip angle of the centre's velocity w.r.t. the heading used by the last step [rad]."""
        return self._beta

    @property
    def forward_speed(self) -> float:
        """Speed along the heading [m/s], what CARLA's speedometer reports (``v cos beta``)."""
        return self.speed * math.cos(self._beta)

    def velocity_world(self) -> NDArray[np.float64]:
        """Velocity ``(vx, vy)`` of the centre point in the world frame [m/s]."""
        course = self.yaw + self._beta
        return np.array([self.speed * math.cos(course), self.speed * math.sin(course)])

    def velocity_ego(self) -> NDArray[np.float64]:
        """Velocity ``(v_forward, v_right)`` of the centre point in the ego frame [m/s]."""
        beta = self._beta
        return np.array([self.speed * math.cos(beta), self.speed * math.sin(beta)])

    def accel_ego(self) -> NDArray[np.float64]:
        """Last step's acceleration ``(a_forward, a_right, 0)`` in the ego frame [m/s^2]."""
        return np.array([self.accel_lon, self.accel_lat, 0.0])

    def gyro(self) -> NDArray[np.float64]:
        """Angular velocity ``(0, 0, yaw_rate)`` in the ego frame [rad/s] (planar model)."""
        return np.array([0.0, 0.0, self.yaw_rate])

    def rear_axle_xy(self) -> NDArray[np.float64]:
        """World position of the rear-axle midpoint [m]."""
        lr = self.params.rear_axle_offset
        return np.array([self.x - lr * math.cos(self.yaw), self.y - lr * math.sin(self.yaw)])

    def box(self) -> NDArray[np.float64]:
        """Oriented box row ``[x, y, yaw, length, width]`` for :mod:`tt_envs.geometry`."""
        p = self.params
        return np.array([self.x, self.y, self.yaw, p.length, p.width])


def _wrap(a: float) -> float:
    """Scalar version of :func:`tt_envs.geometry.wrap_angle` (to [-pi, pi))."""
    out = math.fmod(a + math.pi, 2.0 * math.pi)
    if out < 0.0:
        out += 2.0 * math.pi
    out -= math.pi
    return out - 2.0 * math.pi if out >= math.pi else out


def _clip01(u: float) -> float:
    u = float(u)
    if u != u:  # NaN
        return 0.0
    return min(max(u, 0.0), 1.0)
