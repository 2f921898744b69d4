"""Numbers of the GNSS / IMU conversions (tt_envs.sensors.measurements) against CARLA's formulas."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.constants import EARTH_RADIUS_EQUA, GNSS_SCALE
from tt_envs.sensors.measurements import (
    GRAVITY,
    IMU_NOISE_ACCEL_STD,
    IMU_NOISE_GYRO_STD,
    compass_from_yaw,
    gnss_reading,
    gnss_to_local,
    gnss_to_location,
    imu_reading,
    location_to_gnss,
    speedometer_reading,
    yaw_from_compass,
)

DEG_PER_M_EQUATOR = 180.0 / (math.pi * EARTH_RADIUS_EQUA)  # 8.983152841e-6 deg/m


def test_reference_point_maps_to_reference():
    lat, lon, alt = location_to_gnss(0.0, 0.0, 1.5)
    assert float(lat) == pytest.approx(42.0, abs=1e-12)
    assert float(lon) == pytest.approx(2.0, abs=1e-12)
    assert float(alt) == 1.5


def test_gnss_hand_values_and_y_flip():
    # Equator reference: 1 km east is 1000 * 180 / (pi R) deg of longitude; 1 km north (y = -1000) is
    # the Gudermannian of u = 1000 / R, gd(u) = u - u^3 / 6 + O(u^5) (the u^3 term is 4e-9 relative).
    lat, lon, _ = location_to_gnss(1000.0, -1000.0, lat_ref=0.0, lon_ref=0.0)
    assert float(lon) == pytest.approx(0.008983152841195214, rel=1e-12)
    u = 1000.0 / EARTH_RADIUS_EQUA
    assert float(lat) == pytest.approx(math.degrees(u - u**3 / 6), rel=1e-12)
    assert float(lat) != pytest.approx(math.degrees(u), rel=1e-9)
    # At 42 deg the Mercator x scale is 1 / cos(42 deg): 1 km east = 0.0120880 deg of longitude.
    lat, lon, _ = location_to_gnss(1000.0, 0.0)
    assert float(lon) - 2.0 == pytest.approx(1000 * DEG_PER_M_EQUATOR / math.cos(math.radians(42)), rel=1e-12)
    assert float(lat) == pytest.approx(42.0, abs=1e-12)
    # South (+y) lowers the latitude.
    lat_s, _, _ = location_to_gnss(0.0, 100.0)
    assert float(lat_s) < 42.0
    assert (42.0 - float(lat_s)) == pytest.approx(100 * DEG_PER_M_EQUATOR, rel=1e-3)


def test_exact_inverse_round_trip():
    rng = np.random.default_rng(0)
    x, y, z = rng.uniform(-5000, 5000, (3, 200))
    lat, lon, alt = location_to_gnss(x, y, z)
    xb, yb, zb = gnss_to_location(lat, lon, alt)
    np.testing.assert_allclose(xb, x, atol=1e-6)
    np.testing.assert_allclose(yb, y, atol=1e-6)
    np.testing.assert_allclose(zb, z)


@pytest.mark.parametrize("lat_ref,lon_ref,tol_1km", [(0.0, 0.0, 0.05), (42.0, 2.0, 0.12), (49.0, 8.0, 0.14)])
def test_agent_side_round_trip_within_centimetres(lat_ref, lon_ref, tol_1km):
    g = np.linspace(-1000, 1000, 21)
    x, y = np.meshgrid(g, g)
    lat, lon, _ = location_to_gnss(x, y, lat_ref=lat_ref, lon_ref=lon_ref)
    local = gnss_to_local(lat, lon, lat_ref, lon_ref)
    err = np.hypot(local[..., 0] - x, local[..., 1] - y)
    assert err.max() < tol_1km
    near = (np.abs(x) <= 100) & (np.abs(y) <= 100)
    assert err[near].max() < 0.01  # < 1 cm within 100 m of the reference
    # The sign flip: a point 1 km south comes back with y ~ +1000.
    assert local[-1, 10, 1] == pytest.approx(1000.0, abs=tol_1km)


def test_agent_side_literal_formula_is_tcp():
    lat, lon = 42.01, 2.02
    literal = gnss_to_local(lat, lon, correct_lon_scale=False)
    np.testing.assert_allclose(literal, [0.02 * GNSS_SCALE[1], -0.01 * GNSS_SCALE[0]], rtol=1e-9)
    # At the equator reference the corrected and literal formulas are identical.
    np.testing.assert_array_equal(gnss_to_local(0.001, 0.002, 0.0, 0.0),
                                  gnss_to_local(0.001, 0.002, 0.0, 0.0, correct_lon_scale=False))


def _carla_compass(yaw: np.ndarray) -> np.ndarray:
    """CARLA's ComputeCompass: acos(north . forward), mirrored when cross(north, forward).z < 0."""
    north = np.array([0.0, -1.0])
    fwd = np.stack([np.cos(yaw), np.sin(yaw)], axis=-1)
    dot = np.clip(fwd @ north, -1.0, 1.0)
    c = np.arccos(dot)
    cross_z = north[0] * fwd[:, 1] - north[1] * fwd[:, 0]
    return np.where(cross_z < 0.0, 2 * math.pi - c, c)


def test_compass_matches_carla():
    np.testing.assert_allclose(compass_from_yaw([0.0, math.pi / 2, -math.pi / 2, math.pi, -math.pi]),
                               [math.pi / 2, math.pi, 0.0, 1.5 * math.pi, 1.5 * math.pi], atol=1e-12)
    yaw = np.random.default_rng(1).uniform(-math.pi, math.pi, 500)
    np.testing.assert_allclose(compass_from_yaw(yaw), _carla_compass(yaw), atol=1e-7)
    # Same as (CARLA yaw in degrees + 90) mod 360, in radians.
    np.testing.assert_allclose(compass_from_yaw(yaw), np.radians(np.mod(np.degrees(yaw) + 90, 360)), atol=1e-9)
    np.testing.assert_allclose(yaw_from_compass(compass_from_yaw(yaw)), yaw, atol=1e-12)
    c = compass_from_yaw(yaw)
    assert np.all(c >= 0) and np.all(c < 2 * math.pi)


def test_imu_reading_layout_and_gravity():
    r = imu_reading([1.5, -0.3, 0.0], [0.0, 0.0, 0.2], 0.0)
    np.testing.assert_allclose(r, [1.5, -0.3, GRAVITY, 0.0, 0.0, 0.2, math.pi / 2])
    r = imu_reading(np.zeros(3), np.zeros(3), math.pi / 2, add_gravity=False)
    np.testing.assert_allclose(r, [0, 0, 0, 0, 0, 0, math.pi])


def test_noise_is_off_by_default_deterministic_and_at_leaderboard_levels():
    base = imu_reading([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.0)
    assert np.array_equal(base, imu_reading([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.0))
    r1 = imu_reading(np.zeros(3), np.zeros(3), 0.0, rng=np.random.default_rng(7), noise=True)
    r2 = imu_reading(np.zeros(3), np.zeros(3), 0.0, rng=np.random.default_rng(7), noise=True)
    np.testing.assert_array_equal(r1, r2)
    rng = np.random.default_rng(11)
    zero = np.zeros(3)
    samples = np.array([imu_reading(zero, zero, 0.3, rng=rng, noise=True) for _ in range(4000)])
    std = samples[:, :6].std(axis=0)
    assert samples[:, 2].mean() == pytest.approx(GRAVITY, abs=1e-3)
    np.testing.assert_allclose(std, IMU_NOISE_ACCEL_STD + IMU_NOISE_GYRO_STD, rtol=0.06)
    assert np.all(samples[:, 6] == compass_from_yaw(0.3))  # compass noise-free
    with pytest.raises(ValueError):
        imu_reading(np.zeros(3), np.zeros(3), 0.0, noise=True)

    g0 = gnss_reading(10.0, 20.0)
    lat, lon, _ = location_to_gnss(10.0, 20.0)
    np.testing.assert_array_equal(g0, [lat, lon, 0.0])
    rng = np.random.default_rng(5)
    g = np.array([gnss_reading(10.0, 20.0, rng=rng, noise=True) for _ in range(4000)])
    np.testing.assert_allclose(g.std(axis=0), [5e-6, 5e-6, 5e-6], rtol=0.06)
    np.testing.assert_allclose(g.mean(axis=0), g0, atol=1e-6)


def test_speedometer_is_forward_component():
    assert speedometer_reading([3.0, 4.0], 0.0) == pytest.approx(3.0)
    assert speedometer_reading([3.0, 4.0], math.pi / 2) == pytest.approx(4.0)
    assert speedometer_reading([-2.0, 0.0], 0.0) == pytest.approx(-2.0)
