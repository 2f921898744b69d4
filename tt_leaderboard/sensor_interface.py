"""``input_data`` for an agent's requested sensors, read from a :class:`~tt_envs.world.World`.

``input_data[id] = (frame, data)`` with CARLA's layouts:

=====================  ===============================================================
type                   data
=====================  ===============================================================
sensor.other.gnss      ``np.ndarray (3,)`` float64 ``[lat, lon, alt]`` (deg, deg, m)
sensor.other.imu       ``np.ndarray (7,)`` float64 ``[ax, ay, az, gx, gy, gz, compass]``
sensor.speedometer     ``{'speed': m/s}`` (forward speed)
sensor.privileged.bev  ``np.ndarray (15, H, W)`` uint8, Roach's BEV (SPEC §7), a copy
cameras / LiDAR        CARLA raw layouts from :mod:`tt_envs.sensors.carla_providers`
=====================  ===============================================================

Cameras and the LiDAR are rendered by the sensor suite, which plugs in with
:func:`register_sensor_provider` (``fn(world, spec) -> data``); this module registers
:mod:`tt_envs.sensors.carla_providers` on import. A type with no provider makes building a
:class:`SensorInterface` raise ``NotImplementedError`` naming the sensor id, so an agent fails at
setup time, never mid-route.

GNSS / IMU noise (the leaderboard's levels, :mod:`tt_envs.sensors.measurements`) is off by default;
with ``noise=True`` it is drawn from ``world.noise_rng`` so an episode stays reproducible.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from tt_envs.route.planning import carla_gps_plan, global_plan
from tt_envs.sensors.carla_providers import register_all
from tt_envs.sensors.measurements import (
    GNSS_NOISE_ALT_STD_M,
    GNSS_NOISE_LAT_STD_DEG,
    GNSS_NOISE_LON_STD_DEG,
    IMU_NOISE_ACCEL_STD,
    IMU_NOISE_GYRO_STD,
    location_to_gnss,
)
from tt_leaderboard.agent import validate_sensors

__all__ = ["SensorInterface", "register_sensor_provider", "sensor_providers", "global_plans"]

Provider = Callable[[Any, dict], Any]
_PROVIDERS: dict[str, Provider] = {}


def register_sensor_provider(sensor_type: str, fn: Provider, *, overwrite: bool = False) -> None:
    """Plug in the renderer of a sensor type (``fn(world, spec) -> data`` in CARLA's layout)."""
    if sensor_type in _PROVIDERS and not overwrite:
        raise ValueError(f"register_sensor_provider: {sensor_type!r} already has a provider")
    _PROVIDERS[sensor_type] = fn


def sensor_providers() -> dict[str, Provider]:
    return dict(_PROVIDERS)


def _gnss(world, spec, noise: bool) -> np.ndarray:
    m = world.measurements()
    out = np.asarray(m.gnss, np.float64).copy()
    if noise:
        out += world.noise_rng.normal(0.0, 1.0, 3) * np.array([GNSS_NOISE_LAT_STD_DEG, GNSS_NOISE_LON_STD_DEG, GNSS_NOISE_ALT_STD_M])
    return out


def _imu(world, spec, noise: bool) -> np.ndarray:
    out = np.asarray(world.measurements().imu, np.float64).copy()
    if noise:
        out[:6] += world.noise_rng.normal(0.0, 1.0, 6) * np.array(IMU_NOISE_ACCEL_STD + IMU_NOISE_GYRO_STD)
    return out


def _speed(world, spec, noise: bool) -> dict:
    return {"speed": float(world.ego.forward_speed)}


def _bev(world, spec, noise: bool) -> np.ndarray:
    return np.array(world.render_bev(), copy=True)


_BUILTIN = {
    "sensor.other.gnss": _gnss,
    "sensor.other.imu": _imu,
    "sensor.speedometer": _speed,
    "sensor.privileged.bev": _bev,
}


class SensorInterface:
    """Reads the sensors of validated ``specs`` from a world, every tick."""

    def __init__(self, specs: list[dict], *, privileged: bool = False, supervision: bool = True, noise: bool = False) -> None:
        self.specs = validate_sensors(specs, privileged=privileged, supervision=supervision)
        self.noise = bool(noise)
        for s in self.specs:
            if s["type"] not in _BUILTIN and s["type"] not in _PROVIDERS:
                raise NotImplementedError(
                    f"sensor {s['id']!r}: type {s['type']!r} has no renderer yet (cameras and LiDAR arrive with the "
                    f"sensor suite, which registers them with tt_leaderboard.sensor_interface.register_sensor_provider)"
                )

    def read(self, world, overrides: dict[str, Any] | None = None) -> dict[str, tuple[int, Any]]:
        """``{id: (frame, data)}`` for every spec; ``overrides[type]`` (e.g. from an env observation)
        replaces the world reading of that sensor type."""
        frame = int(world.frame)
        out: dict[str, tuple[int, Any]] = {}
        for s in self.specs:
            t = s["type"]
            if overrides is not None and t in overrides:
                data = overrides[t]
            elif t in _BUILTIN:
                data = _BUILTIN[t](world, s, self.noise)
            else:
                data = _PROVIDERS[t](world, s)
            out[s["id"]] = (frame, data)
        return out


def global_plans(world) -> tuple[list, list]:
    """The ≤ 50 m global plan of the world's route in CARLA's two forms (SPEC §2):
    ``[({'lat','lon','z'}, RoadOption)]`` and ``[(world xy (2,), RoadOption)]``."""
    xy, opt = getattr(world, "plan_xy", None), getattr(world, "plan_options", None)
    if xy is None or opt is None:
        _idx, xy, opt = global_plan(world.route)
    lat, lon, alt = location_to_gnss(xy[:, 0], xy[:, 1], 0.0)
    gps = carla_gps_plan(np.stack([lat, lon, alt], axis=1), opt)
    return gps, [(p.copy(), o) for p, (_g, o) in zip(xy, gps)]


def _register_sensor_suite() -> None:
    """Cameras and the LiDAR come from the sensor suite (:mod:`tt_envs.sensors.carla_providers`)."""
    register_all(lambda t, fn: register_sensor_provider(t, fn, overwrite=True))


_register_sensor_suite()
