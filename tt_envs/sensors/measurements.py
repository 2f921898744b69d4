"""GNSS, IMU and speedometer readings in CARLA's units and conventions (SPEC §1, §6).

GNSS. CARLA's leaderboard turns a world location into latitude/longitude with a spherical Mercator
projection about a reference (``_location_to_gps`` in ``leaderboard/utils/route_manipulation.py``,
reference parsed from the map's OpenDRIVE ``geoReference``, 42.0 / 2.0 when absent). The world y
axis points *south* while latitude grows northwards, hence ``my -= y``. :func:`location_to_gnss`
reproduces that formula bit for bit.

Agents (TCP, ThinkTwice, TransFuser) go back to metres with a flat-earth scale,
``(lat, lon) * (111324.60662786, 111319.490945)``. Those numbers are the metres per degree at the
equator, i.e. they assume the CARLA >= 0.9.10 towns' ``lat_0 = lon_0 = 0``; the older LBC code for
CARLA 0.9.9 (``lat_0 = 49``) used ``111319.49 * cos(49 deg) = 73032.16`` for longitude. Since a
Mercator projection at reference latitude ``phi0`` scales x by ``1 / cos(phi0)`` in degrees,
:func:`gnss_to_local` applies the ``cos(lat_ref)`` factor to the longitude scale by default, which
reduces *exactly* to the TCP/ThinkTwice formula at ``lat_ref = 0``. The round-trip error left over
+-1 km is all in y: the 0.0046 % excess of the latitude scale (<= 4.6 cm, the whole error at
``lat_ref = 0``) plus the Mercator curvature, which grows with ``tan(lat_ref)`` (<= 12 cm in total at
the default 42 deg). Without the cos factor x would be off by 1/cos(42 deg) - 1 = 35 % at the default
reference; pass ``correct_lon_scale=False`` for the agents' literal formula.

IMU. CARLA's ``sensor.other.imu`` returns ``[ax, ay, az, gx, gy, gz, compass]``: acceleration in
the sensor (ego) frame *including* gravity (``+9.81`` on z at rest, since the accelerometer measures
specific force), angular velocity in rad/s in the ego frame (gz positive when turning right, as
yaw is positive clockwise) and the compass in radians from north ``(0, -1, 0)``, clockwise, in
``[0, 2 pi)``: east (yaw 0) is ``pi / 2``, so ``compass = (yaw + pi / 2) mod 2 pi``.

Noise is off by default; the leaderboard's levels (``leaderboard/autoagents/agent_wrapper.py``)
are provided as constants and are drawn from a caller-supplied ``numpy.random.Generator`` so an
episode stays reproducible from its seed.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tt_envs.constants import EARTH_RADIUS_EQUA, GNSS_REF_LAT, GNSS_REF_LON, GNSS_SCALE

FloatArray = NDArray[np.float64]

__all__ = [
    "GNSS_NOISE_LAT_STD_DEG",
    "GNSS_NOISE_LON_STD_DEG",
    "GNSS_NOISE_ALT_STD_M",
    "IMU_NOISE_ACCEL_STD",
    "IMU_NOISE_GYRO_STD",
    "GRAVITY",
    "location_to_gnss",
    "gnss_to_location",
    "gnss_to_local",
    "gnss_reading",
    "compass_from_yaw",
    "yaw_from_compass",
    "imu_reading",
    "speedometer_reading",
]

# --- Leaderboard sensor noise (agent_wrapper.py, LB 1.0) ------------------------------------------
#: GNSS latitude noise standard deviation [deg].
GNSS_NOISE_LAT_STD_DEG = 0.000005
#: GNSS longitude noise standard deviation [deg].
GNSS_NOISE_LON_STD_DEG = 0.000005
#: GNSS altitude noise standard deviation [m].
GNSS_NOISE_ALT_STD_M = 0.000005
#: IMU accelerometer noise standard deviation per axis (x, y, z) [m/s^2]: z is the noisy one.
IMU_NOISE_ACCEL_STD = (0.001, 0.001, 0.015)
#: IMU gyroscope noise standard deviation per axis (x, y, z) [rad/s].
IMU_NOISE_GYRO_STD = (0.001, 0.001, 0.001)

#: Gravity CARLA adds to the accelerometer's z reading [m/s^2].
GRAVITY = 9.81

_TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------------------------------
# GNSS
# --------------------------------------------------------------------------------------------------
def _mercator_ref(lat_ref: float, lon_ref: float) -> tuple[float, float, float]:
    """``(scale, mx0, my0)`` of CARLA's Mercator projection about a reference."""
    scale = math.cos(lat_ref * math.pi / 180.0)
    mx0 = scale * lon_ref * math.pi * EARTH_RADIUS_EQUA / 180.0
    my0 = scale * EARTH_RADIUS_EQUA * math.log(math.tan((90.0 + lat_ref) * math.pi / 360.0))
    return scale, mx0, my0


def location_to_gnss(
    x: ArrayLike,
    y: ArrayLike,
    z: ArrayLike = 0.0,
    lat_ref: float = GNSS_REF_LAT,
    lon_ref: float = GNSS_REF_LON,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """World location [m] -> ``(lat [deg], lon [deg], alt [m])``, CARLA's ``_location_to_gps``.

    Vectorized over ``x, y, z`` (broadcast); scalars give 0-d arrays.
    """
    scale, mx0, my0 = _mercator_ref(lat_ref, lon_ref)
    mx = mx0 + np.asarray(x, dtype=np.float64)
    my = my0 - np.asarray(y, dtype=np.float64)
    lon = mx * 180.0 / (math.pi * EARTH_RADIUS_EQUA * scale)
    lat = 360.0 * np.arctan(np.exp(my / (EARTH_RADIUS_EQUA * scale))) / math.pi - 90.0
    alt = np.asarray(z, dtype=np.float64) + np.zeros_like(lat)
    return lat, lon, alt


def gnss_to_location(
    lat: ArrayLike,
    lon: ArrayLike,
    alt: ArrayLike = 0.0,
    lat_ref: float = GNSS_REF_LAT,
    lon_ref: float = GNSS_REF_LON,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Exact inverse of :func:`location_to_gnss` (simulator side, e.g. for tests and tools)."""
    scale, mx0, my0 = _mercator_ref(lat_ref, lon_ref)
    lat = np.asarray(lat, dtype=np.float64)
    lon = np.asarray(lon, dtype=np.float64)
    mx = lon * (math.pi * EARTH_RADIUS_EQUA * scale) / 180.0
    my = EARTH_RADIUS_EQUA * scale * np.log(np.tan((lat + 90.0) * math.pi / 360.0))
    x = mx - mx0
    y = my0 - my
    return x, y, np.asarray(alt, dtype=np.float64) + np.zeros_like(x)


def gnss_to_local(
    lat: ArrayLike,
    lon: ArrayLike,
    lat_ref: float = GNSS_REF_LAT,
    lon_ref: float = GNSS_REF_LON,
    *,
    correct_lon_scale: bool = True,
) -> FloatArray:
    """Agent-side GNSS -> approximate world ``(x, y)`` [m], shape ``lat.shape + (2,)``.

    The TCP/ThinkTwice flat-earth conversion ``d = (lat - lat_ref, lon - lon_ref) * GNSS_SCALE``,
    mapped back to CARLA's world axes: x (east) comes from longitude and y (south) is *minus* the
    northward latitude offset, ``(x, y) = (d_lon, -d_lat)``. (The agents themselves keep the
    ``(d_lat, d_lon)`` order, a frame rotated by 90 deg; this function returns world axes so the
    rest of the code never sees that frame.) ``correct_lon_scale`` multiplies the longitude scale by
    ``cos(lat_ref)`` (exact for the Mercator x axis; a no-op at ``lat_ref = 0``).
    """
    lat = np.asarray(lat, dtype=np.float64)
    lon = np.asarray(lon, dtype=np.float64)
    scale_lat, scale_lon = GNSS_SCALE
    if correct_lon_scale:
        scale_lon = scale_lon * math.cos(math.radians(lat_ref))
    x = (lon - lon_ref) * scale_lon
    y = -(lat - lat_ref) * scale_lat
    return np.stack([x, y], axis=-1)


def gnss_reading(
    x: float,
    y: float,
    z: float = 0.0,
    lat_ref: float = GNSS_REF_LAT,
    lon_ref: float = GNSS_REF_LON,
    rng: np.random.Generator | None = None,
    noise: bool = False,
) -> FloatArray:
    """``[lat, lon, alt]`` as the GNSS sensor returns it, with the leaderboard's noise if asked.

    ``noise=True`` requires ``rng``; noise is drawn as one ``rng.normal`` call of 3 samples so the
    generator advances by a fixed amount per reading.
    """
    lat, lon, alt = location_to_gnss(x, y, z, lat_ref, lon_ref)
    out = np.array([lat, lon, alt], dtype=np.float64)
    if noise:
        if rng is None:
            raise ValueError("gnss_reading: noise=True needs a numpy.random.Generator")
        out += rng.normal(0.0, 1.0, 3) * np.array(
            [GNSS_NOISE_LAT_STD_DEG, GNSS_NOISE_LON_STD_DEG, GNSS_NOISE_ALT_STD_M]
        )
    return out


# --------------------------------------------------------------------------------------------------
# IMU / speedometer
# --------------------------------------------------------------------------------------------------
def compass_from_yaw(yaw: ArrayLike) -> FloatArray:
    """CARLA compass [rad, 0 = north = world -y, clockwise, in [0, 2 pi)] from a world yaw [rad]."""
    c = np.mod(np.asarray(yaw, dtype=np.float64) + 0.5 * math.pi, _TWO_PI)
    return np.where(c >= _TWO_PI, c - _TWO_PI, c)


def yaw_from_compass(compass: ArrayLike) -> FloatArray:
    """World yaw in [-pi, pi) from a CARLA compass reading (what agents do: ``compass - pi/2``)."""
    a = np.mod(np.asarray(compass, dtype=np.float64) - 0.5 * math.pi + math.pi, _TWO_PI) - math.pi
    return np.where(a >= math.pi, a - _TWO_PI, a)


def imu_reading(
    accel_ego: ArrayLike,
    gyro: ArrayLike,
    yaw: float,
    rng: np.random.Generator | None = None,
    noise: bool = False,
    add_gravity: bool = True,
) -> FloatArray:
    """``[ax, ay, az, gx, gy, gz, compass]`` as CARLA's IMU returns it.

    Args:
        accel_ego: kinematic acceleration of the car in the ego frame (x forward, y right, z up)
            [m/s^2], e.g. ``EgoDynamics.accel_ego()``.
        gyro: angular velocity in the ego frame [rad/s]; ``gz = d(yaw)/dt`` (positive turning right).
        yaw: world yaw [rad], turned into the compass.
        rng, noise: leaderboard noise (``IMU_NOISE_ACCEL_STD``, ``IMU_NOISE_GYRO_STD``) drawn as one
            ``rng.normal`` call of 6 samples; the compass is noise-free, as in CARLA.
        add_gravity: add CARLA's ``+9.81`` m/s^2 on z (the accelerometer reads specific force).
    """
    out = np.empty(7, dtype=np.float64)
    out[0:3] = np.asarray(accel_ego, dtype=np.float64).reshape(3)
    out[3:6] = np.asarray(gyro, dtype=np.float64).reshape(3)
    if add_gravity:
        out[2] += GRAVITY
    if noise:
        if rng is None:
            raise ValueError("imu_reading: noise=True needs a numpy.random.Generator")
        out[0:6] += rng.normal(0.0, 1.0, 6) * np.array(IMU_NOISE_ACCEL_STD + IMU_NOISE_GYRO_STD)
    out[6] = compass_from_yaw(yaw)
    return out


def speedometer_reading(velocity_world: ArrayLike, yaw: float) -> float:
    """Forward speed [m/s]: the world velocity projected on the heading (CARLA/TCP speedometer)."""
    v = np.asarray(velocity_world, dtype=np.float64)
    return float(v[0] * math.cos(yaw) + v[1] * math.sin(yaw))
