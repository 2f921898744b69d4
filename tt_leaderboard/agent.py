"""The agent API of the leaderboard (CARLA's ``leaderboard.autoagents.autonomous_agent``): every agent
subclasses :class:`Agent` (CARLA's ``AutonomousAgent``) and returns a :class:`Control`; the runner is
given an :class:`AgentFactory` and checks the agent's sensors with :func:`validate_sensors`.

Life cycle (what the leaderboard runner and :mod:`tt_agents.gym_adapter` do, in this order)::

    agent = load_agent("autopilot")          # __init__ + setup(config)
    validate_sensors(agent.sensors(), privileged=agent.privileged)
    for route in routes:
        world.reset(seed, keypoints)
        if agent.privileged:
            agent.set_world(world)            # CARLA's CarlaDataProvider: the whole world state
        agent.set_global_plan(gps_plan, world_plan)
        while not done:
            control = agent(input_data, timestamp)   # run_step, output validated
            world.step(control.throttle, control.steer, control.brake)
    agent.destroy()

``input_data[sensor_id] = (frame, data)`` with CARLA's layouts (:mod:`tt_leaderboard.sensor_interface`):
GNSS ``[lat, lon, alt]``, IMU ``[ax, ay, az, gx, gy, gz, compass]``, speedometer ``{'speed': m/s}``,
privileged BEV ``(15, H, W) uint8``.

Sensor rules (:func:`validate_sensors`), mirroring the leaderboard's ``AgentWrapper.validate_sensor_configuration``:

* every spec has a unique ``id`` and a known ``type``;
* cameras and the LiDAR need ``x, y, z, roll, pitch, yaw`` (m / degrees, CARLA's ego frame: x forward,
  y right, z up); cameras also ``width, height, fov``; GNSS and IMU default their pose to 0;
* every sensor with a pose lies within 3 m of the vehicle centre, ``sqrt(x² + y² + z²) <= 3``
  (the leaderboard's ``MAX_ALLOWED_RADIUS_SENSOR``, z included);
* counts per type, as the leaderboard's ``SENSORS_LIMITS`` (which count each sensor *type*): at most
  4 ``sensor.camera.rgb``, 1 ``sensor.lidar.ray_cast``, 1 GNSS, 1 IMU, 1 speedometer.
  Decision: depth and semantic cameras are *supervision* sensors (ThinkTwice's training targets at
  the RGB poses, SPEC §6); the leaderboard does not allow them at all, so they are allowed only with
  ``supervision=True`` (data collection), at most 4 of each type, and never count against the 4 RGB
  cameras. ``sensor.privileged.bev`` (at most 1) is allowed only for ``privileged`` agents.

Errors are :class:`SensorConfigError` (a ``ValueError``) naming the sensor id and the field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from tt_envs.constants import RoadOption

__all__ = [
    "Agent",
    "AgentFactory",
    "Control",
    "SensorConfigError",
    "SENSOR_TYPES",
    "SENSOR_LIMITS",
    "MAX_SENSOR_RADIUS_M",
    "validate_sensors",
]

#: The leaderboard's MAX_ALLOWED_RADIUS_SENSOR (m), measured from the vehicle centre with z included.
MAX_SENSOR_RADIUS_M = 3.0

CAMERA_TYPES = ("sensor.camera.rgb", "sensor.camera.depth", "sensor.camera.semantic_segmentation")
SUPERVISION_TYPES = ("sensor.camera.depth", "sensor.camera.semantic_segmentation")
LIDAR_TYPE = "sensor.lidar.ray_cast"
BEV_TYPE = "sensor.privileged.bev"
SENSOR_TYPES = (*CAMERA_TYPES, LIDAR_TYPE, "sensor.other.gnss", "sensor.other.imu", "sensor.speedometer", BEV_TYPE)
#: Maximum number of sensors of each type (the leaderboard's SENSORS_LIMITS plus ours).
SENSOR_LIMITS = {
    "sensor.camera.rgb": 4,
    "sensor.camera.depth": 4,
    "sensor.camera.semantic_segmentation": 4,
    LIDAR_TYPE: 1,
    "sensor.other.gnss": 1,
    "sensor.other.imu": 1,
    "sensor.speedometer": 1,
    BEV_TYPE: 1,
}
_POSE = ("x", "y", "z", "roll", "pitch", "yaw")
#: Fields every spec of a type must carry (others are optional).
_REQUIRED = {
    **{t: (*_POSE, "width", "height", "fov") for t in CAMERA_TYPES},
    LIDAR_TYPE: _POSE,
    "sensor.other.gnss": (),
    "sensor.other.imu": (),
    "sensor.speedometer": (),
    BEV_TYPE: (),
}


class SensorConfigError(ValueError):
    """An invalid sensor configuration; the message names the sensor id and the field."""


def _number(spec: dict, sid: str, key: str) -> float:
    v = spec[key]
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not math.isfinite(float(v)):
        raise SensorConfigError(f"sensor {sid!r}: field {key!r} must be a finite number, got {v!r}")
    return float(v)


def validate_sensors(specs: list[dict], *, privileged: bool = False, supervision: bool = True) -> list[dict]:
    """Check a ``sensors()`` list as the leaderboard does (see the module docstring).

    Returns the specs with defaults filled in (GNSS / IMU pose 0); raises :class:`SensorConfigError`.
    """
    if not isinstance(specs, (list, tuple)):
        raise SensorConfigError(f"sensors(): must return a list of dicts, got {type(specs).__name__}")
    out: list[dict] = []
    seen: set[str] = set()
    counts: dict[str, int] = {}
    for n, spec in enumerate(specs):
        if not isinstance(spec, dict):
            raise SensorConfigError(f"sensor #{n}: must be a dict, got {type(spec).__name__}")
        if "id" not in spec:
            raise SensorConfigError(f"sensor #{n}: missing field 'id'")
        sid = spec["id"]
        if not isinstance(sid, str) or not sid:
            raise SensorConfigError(f"sensor #{n}: field 'id' must be a non-empty string, got {sid!r}")
        if sid in seen:
            raise SensorConfigError(f"sensor {sid!r}: duplicate id")
        seen.add(sid)
        if "type" not in spec:
            raise SensorConfigError(f"sensor {sid!r}: missing field 'type'")
        typ = spec["type"]
        if typ not in SENSOR_TYPES:
            raise SensorConfigError(f"sensor {sid!r}: field 'type': unknown sensor type {typ!r}; known: {', '.join(SENSOR_TYPES)}")
        if typ == BEV_TYPE and not privileged:
            raise SensorConfigError(f"sensor {sid!r}: field 'type': {BEV_TYPE} is only for privileged agents (privileged = True)")
        if typ in SUPERVISION_TYPES and not supervision:
            raise SensorConfigError(f"sensor {sid!r}: field 'type': {typ} is a supervision sensor, not allowed on the leaderboard")
        for key in _REQUIRED[typ]:
            if key not in spec:
                raise SensorConfigError(f"sensor {sid!r}: missing field {key!r} (required for {typ})")
        s = dict(spec)
        if typ in ("sensor.other.gnss", "sensor.other.imu"):
            for key in _POSE:
                s.setdefault(key, 0.0)
        if all(k in s for k in ("x", "y", "z")):
            x, y, z = (_number(s, sid, k) for k in ("x", "y", "z"))
            for k in ("roll", "pitch", "yaw"):
                if k in s:
                    _number(s, sid, k)
            r = math.sqrt(x * x + y * y + z * z)
            if r > MAX_SENSOR_RADIUS_M:
                raise SensorConfigError(
                    f"sensor {sid!r}: fields 'x', 'y', 'z': {r:.2f} m from the vehicle centre, more than {MAX_SENSOR_RADIUS_M:.1f} m"
                )
        if typ in CAMERA_TYPES:
            for key in ("width", "height"):
                v = s[key]
                if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 1 <= int(v) <= 8192:
                    raise SensorConfigError(f"sensor {sid!r}: field {key!r} must be an int in [1, 8192], got {v!r}")
            fov = _number(s, sid, "fov")
            if not 0.0 < fov < 180.0:
                raise SensorConfigError(f"sensor {sid!r}: field 'fov' must be in (0, 180) degrees, got {fov!r}")
        counts[typ] = counts.get(typ, 0) + 1
        if counts[typ] > SENSOR_LIMITS[typ]:
            raise SensorConfigError(
                f"sensor {sid!r}: field 'type': too many {typ} (at most {SENSOR_LIMITS[typ]} allowed)"
            )
        out.append(s)
    return out


@dataclass
class Control:
    """CARLA's ``VehicleControl`` (SPEC §1): throttle in [0, 1], steer in [-1, 1], brake in [0, 1].

    Out-of-range values are clipped; NaN (or a non-number) raises ``ValueError`` naming the field.
    Infinities are clipped like any out-of-range value.
    """

    throttle: float = 0.0
    steer: float = 0.0
    brake: float = 0.0

    def __post_init__(self) -> None:
        for name, lo in (("throttle", 0.0), ("steer", -1.0), ("brake", 0.0)):
            v = getattr(self, name)
            try:
                f = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"Control.{name}: must be a number, got {v!r}") from None
            if f != f:
                raise ValueError(f"Control.{name}: NaN")
            setattr(self, name, min(max(f, lo), 1.0))

    def as_array(self) -> np.ndarray:
        """``[throttle, steer, brake]`` as float32 (the envs' action)."""
        return np.array([self.throttle, self.steer, self.brake], np.float32)


class Agent:
    """Base class of every agent (CARLA's ``AutonomousAgent``).

    Subclasses override :meth:`setup`, :meth:`sensors` and :meth:`run_step`; privileged agents set
    ``privileged = True`` and read the world given to :meth:`set_world` (as CARLA agents read
    ``CarlaDataProvider``). ``name`` is the short registry name.
    """

    name: str = "agent"
    privileged: bool = False

    def __init__(self, config: dict | str | None = None) -> None:
        self.config: dict | str | None = config
        self.world = None
        self._global_plan: list[tuple[dict, RoadOption]] = []
        self._global_plan_world_coord: list[tuple[np.ndarray, RoadOption]] = []
        self.wallclock_t0: float | None = None
        self.setup(config)

    # --- leaderboard API ------------------------------------------------------------------------
    def setup(self, config: dict | str | None) -> None:
        """Initialise from a config (a dict, or a path to a config / checkpoint file, or None)."""

    def sensors(self) -> list[dict]:
        """The sensor specs (see the module docstring); the default agent uses none."""
        return []

    def set_world(self, world) -> None:
        """Privileged agents only: the :class:`~tt_envs.world.World` of the route about to run."""
        if not self.privileged:
            raise RuntimeError(f"{type(self).__name__}: set_world is for privileged agents (privileged = True)")
        self.world = world

    def set_global_plan(self, gps_plan: list, world_plan: list) -> None:
        """The ≤ 50 m global plan: ``[({'lat','lon','z'}, RoadOption)]`` and ``[(world xy (2,), RoadOption)]``."""
        self._global_plan = list(gps_plan)
        self._global_plan_world_coord = [(np.asarray(p, float), RoadOption(int(o))) for p, o in world_plan]

    def run_step(self, input_data: dict[str, tuple[int, Any]], timestamp: float) -> Control:
        """One control for the sensor data of this tick (``timestamp``: simulation seconds)."""
        raise NotImplementedError(f"{type(self).__name__}.run_step")

    def destroy(self) -> None:
        """Release resources at the end of the evaluation."""

    def draw(self, camera: str, image: np.ndarray) -> np.ndarray:
        """The RGB ``image`` of camera ``camera`` (``front``, ``left``, ``right``, ``back``; any size)
        with what the agent wants to show of its last step drawn on it (``thinktwice drive --video``).
        The default draws nothing."""
        return image

    # --- wrapper --------------------------------------------------------------------------------
    def __call__(self, input_data: dict[str, tuple[int, Any]], timestamp: float) -> Control:
        """``run_step`` with its output checked: a :class:`Control` (or a 3-sequence) back."""
        c = self.run_step(input_data, timestamp)
        if isinstance(c, Control):
            return Control(c.throttle, c.steer, c.brake)
        if hasattr(c, "throttle") and hasattr(c, "steer") and hasattr(c, "brake"):
            return Control(c.throttle, c.steer, c.brake)
        try:
            t, s, b = c
        except (TypeError, ValueError):
            raise TypeError(f"{type(self).__name__}.run_step: must return a Control, got {type(c).__name__}") from None
        return Control(t, s, b)


@runtime_checkable
class AgentFactory(Protocol):
    """What the leaderboard runner is given: a picklable callable that builds a fresh agent.

    ``name`` and ``config`` are recorded in every result. :func:`tt_agents.registry.agent_factory`
    makes one for a registered name or ``module:Class``; the runner itself never imports agents.
    """

    name: str
    config: Any

    def __call__(self) -> Agent: ...

