"""Numbers of the ego kinematic bicycle (tt_envs.ego_dynamics)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.ego_dynamics import EgoDynamics, EgoParams
from tt_envs.geometry import world_to_ego

DT = 0.1


def _fit_circle(xy: np.ndarray) -> tuple[np.ndarray, float]:
    """Algebraic least-squares circle fit: x^2 + y^2 + D x + E y + F = 0."""
    a = np.column_stack([xy[:, 0], xy[:, 1], np.ones(len(xy))])
    rhs = -(xy[:, 0] ** 2 + xy[:, 1] ** 2)
    d, e, f = np.linalg.lstsq(a, rhs, rcond=None)[0]
    centre = np.array([-d / 2, -e / 2])
    return centre, float(math.sqrt(centre @ centre - f))


def test_default_params_are_a_plausible_sedan():
    p = EgoParams()
    assert (p.length, p.width, p.wheelbase) == (4.9, 2.1, 2.9)
    assert p.rear_axle_offset + p.front_axle_offset == pytest.approx(p.wheelbase)
    assert math.degrees(p.max_steer_angle) == pytest.approx(35.0)
    # Kerb-to-kerb turning circle (outer front wheel) of a sedan: 10.5 .. 12.5 m.
    outer = math.hypot(p.min_turn_radius + p.width / 2, p.wheelbase)
    assert 10.5 < 2 * outer < 12.5
    with pytest.raises(ValueError):
        EgoParams(rear_axle_offset=3.0)


@pytest.mark.parametrize("steer", [0.3, -0.6])
def test_steady_state_turning_radius(steer):
    p = EgoParams()
    car = EgoDynamics(p, speed=4.0)
    rear, centre = [], []
    for k in range(300):
        throttle = min(max(0.13 + 2.0 * (4.0 - car.speed), 0.0), 1.0)  # hold ~4 m/s
        car.step(throttle, steer, 0.0, DT)
        if k >= 30:  # steering has settled
            rear.append(car.rear_axle_xy())
            centre.append((car.x, car.y))
    delta = steer * p.max_steer_angle
    assert car.steer_angle == pytest.approx(delta, abs=1e-9)
    r_rear = p.wheelbase / math.tan(abs(delta))
    _, r_fit = _fit_circle(np.array(rear))
    assert r_fit == pytest.approx(r_rear, rel=0.01)
    _, r_c = _fit_circle(np.array(centre))
    assert r_c == pytest.approx(math.hypot(r_rear, p.rear_axle_offset), rel=0.01)
    # Centripetal acceleration v^2 / R_c = v * yaw_rate, seen in the ego frame (rotated by beta).
    assert car.speed == pytest.approx(4.0, abs=0.01)
    assert car.accel_lat == pytest.approx(car.speed * car.yaw_rate * math.cos(car.slip_angle()), rel=0.01)
    assert math.copysign(1, car.accel_lat) == math.copysign(1, steer)


def test_traction_limits_lateral_acceleration_at_speed():
    car = EgoDynamics(speed=20.0)
    for _ in range(20):
        car.step(0.5, 1.0, 0.0, DT)
    assert car.accel_lat == pytest.approx(car.params.max_lateral_accel, rel=0.05)


def test_full_brake_stopping_distance():
    car = EgoDynamics(speed=10.0)
    t = 0.0
    while car.speed > 0.0:
        car.step(0.0, 0.0, 1.0, DT)
        t += DT
    expected = 10.0**2 / (2 * 8.0)  # 6.25 m
    assert car.x == pytest.approx(expected, rel=0.2)
    assert 1.0 <= t <= 1.5
    assert car.y == 0.0 and car.yaw == 0.0


def test_zero_to_hundred_and_top_speed():
    car = EgoDynamics()
    t = 0.0
    while car.speed < 100 / 3.6:
        car.step(1.0, 0.0, 0.0, DT)
        t += DT
        assert t < 30
    assert 6.0 <= t <= 12.0
    car.reset(0, 0, 0, speed=30.0)
    for _ in range(1200):
        car.step(1.0, 0.0, 0.0, DT)
    assert 37.0 <= car.speed <= 40.5


def test_launch_acceleration_and_coast_down():
    car = EgoDynamics()
    car.step(1.0, 0.0, 0.0, DT)
    # ~3.5-4 m/s^2 at standstill (3.8 minus rolling resistance).
    assert car.accel_lon == pytest.approx(3.8 - 0.15, abs=1e-9)
    car.reset(0, 0, 0, speed=20.0)
    for _ in range(10):
        car.step(0.0, 0.0, 0.0, DT)
    decel = 20.0 - car.speed  # over 1 s
    assert 0.3 < decel < 1.5


def test_no_reverse():
    car = EgoDynamics(x=5.0, y=-2.0, yaw=1.0)
    for _ in range(50):
        car.step(0.0, 0.3, 1.0, DT)
        assert car.speed == 0.0
    assert (car.x, car.y) == (5.0, -2.0)
    # Stopping inside a long step: the distance is the exact v^2 / 2a, not v * dt.
    car.reset(0, 0, 0, speed=1.0)
    a = -car.longitudinal_accel(0.0, 1.0, 1.0)
    car.step(0.0, 0.0, 1.0, 0.5)
    assert car.speed == 0.0
    assert car.x == pytest.approx(1.0 / (2 * a), rel=1e-12)


def test_steering_lag_and_rate_limit():
    p = EgoParams()
    car = EgoDynamics(p, speed=5.0)
    angles = []
    for _ in range(20):
        car.step(0.0, 1.0, 0.0, DT)
        angles.append(car.steer_angle)
    angles = np.array(angles)
    assert np.all(np.diff(angles) > 0) and np.all(angles <= p.max_steer_angle + 1e-12)
    assert angles[0] == pytest.approx(p.max_steer_rate * DT)  # rate-limited first step (6 deg)
    assert angles[-1] == pytest.approx(p.max_steer_angle, rel=1e-3)  # settled after 2 s
    # Small command: pure first-order lag, alpha = 1 - exp(-dt / tau).
    car.reset(0, 0, 0, speed=5.0)
    car.step(0.0, 0.1, 0.0, DT)
    alpha = 1 - math.exp(-DT / p.steer_time_constant)
    assert car.steer_angle == pytest.approx(alpha * 0.1 * p.max_steer_angle, rel=1e-12)


def test_positive_steer_turns_right():
    car = EgoDynamics(speed=5.0)  # heading east
    for _ in range(10):
        car.step(0.2, 0.5, 0.0, DT)
    assert car.yaw > 0.1 and car.y > 0.3 and car.x > 3.0 and car.yaw_rate > 0
    left = EgoDynamics(speed=5.0)
    for _ in range(10):
        left.step(0.2, -0.5, 0.0, DT)
    assert left.yaw == pytest.approx(-car.yaw) and left.y == pytest.approx(-car.y)


def test_straight_motion_along_heading_and_velocities():
    car = EgoDynamics(x=1.0, y=2.0, yaw=math.radians(30), speed=10.0)
    car.step(0.0, 0.0, 0.0, DT)
    d = math.hypot(car.x - 1.0, car.y - 2.0)
    assert math.atan2(car.y - 2.0, car.x - 1.0) == pytest.approx(math.radians(30))
    assert d == pytest.approx(0.5 * (10.0 + car.speed) * DT)
    # Velocities in a turn: world and ego agree through the frame conversion.
    for _ in range(10):
        car.step(0.3, 0.4, 0.0, DT)
    vw, ve = car.velocity_world(), car.velocity_ego()
    assert np.linalg.norm(vw) == pytest.approx(car.speed)
    np.testing.assert_allclose(world_to_ego(vw[None], np.zeros(2), car.yaw)[0], ve, atol=1e-12)
    assert ve[1] > 0  # the centre slides right (towards the turn) when steering right
    assert car.forward_speed == pytest.approx(ve[0])
    np.testing.assert_allclose(car.box(), [car.x, car.y, car.yaw, 4.9, 2.1])


def test_deterministic_and_tick_rate_insensitive():
    rng = np.random.default_rng(3)
    controls = rng.uniform([0, -1, 0], [1, 1, 0.3], (100, 3))
    a, b = EgoDynamics(), EgoDynamics()
    for th, st, br in controls:
        a.step(th, st, br, DT)
        b.step(th, st, br, DT)
    assert (a.x, a.y, a.yaw, a.speed, a.steer_angle) == (b.x, b.y, b.yaw, b.speed, b.steer_angle)
    # Same controls held over 10 s at 10 Hz and 20 Hz end within a few percent of each other.
    c10, c20 = EgoDynamics(), EgoDynamics()
    for k in range(100):
        c10.step(0.6, 0.2 if k < 50 else -0.1, 0.0, 0.1)
    for k in range(200):
        c20.step(0.6, 0.2 if k < 100 else -0.1, 0.0, 0.05)
    assert c20.speed == pytest.approx(c10.speed, rel=0.02)
    assert math.hypot(c20.x - c10.x, c20.y - c10.y) < 0.02 * math.hypot(c10.x, c10.y)


def test_nan_and_out_of_range_controls_are_clipped():
    car = EgoDynamics(speed=3.0)
    car.step(float("nan"), 5.0, -1.0, DT)
    assert car.last_control == (0.0, 1.0, 0.0)
    assert math.isfinite(car.x) and math.isfinite(car.speed)
