"""The scenario base class (the manager is :mod:`tt_envs.scenarios.manager`).

A scenario is one entry of a route's scenario list, in the format of
:mod:`tt_envs.leaderboard.routes_io`::

    {"type": 3, "trigger": {"x": 12.0, "y": -4.5, "yaw": 1.57}, "route_index": 412, "params": {...}}

``route_index`` is the trigger's index on the dense route planned from the route's keypoints and
``trigger`` repeats that point (yaw in rad). Life cycle: ``idle`` → ``running`` → ``done``. A scenario
fires once (SPEC §4), when the ego comes within :data:`TRIGGER_RADIUS_M` of its trigger point or its
route index (the leaderboard's route-completion index, :attr:`World.route_index`) reaches the
trigger's, whichever comes first, so an ego passing the trigger a little off the route still fires it.

The world calls the manager at two points of its tick (``World.step``)::

    control = manager.before_ego(world, control)   # before the ego dynamics: control loss (type 1)
    ...ego dynamics, signals...
    manager.before_traffic(world)                  # triggers; spawn / steer scenario actors
    ...vehicles, pedestrians, events, history...

Scenario actors are ordinary members of the world's :class:`~tt_envs.traffic.vehicles.VehicleFleet`
and :class:`~tt_envs.traffic.pedestrians.PedestrianCrowd` (appended with ``spawn`` / ``add``), so
collisions, the BEV, sensors and background traffic see them with no special case; scenarios only
steer them through the fleet's per-vehicle hooks (speed override, ``ignore_signals``) and the crowd's
``cross``. Static props (:meth:`Scenario.props`) are layout obstacles (``World.scenario_props``).

Determinism: every random draw of a scenario comes from its own generator, spawned from the world's
seeded episode generator, so the same seed gives the same scenario episode bit for bit.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

IDLE, RUNNING, DONE = "idle", "running", "done"
#: A scenario fires when the ego comes this close to its trigger point (m), SPEC §4.
TRIGGER_RADIUS_M = 1.5
#: A trigger point farther than this from every route point is an error (m).
MAX_TRIGGER_OFFSET_M = 5.0
#: Scenario types implemented (LB 1.0 numbering).
SCENARIO_TYPE_IDS = (1, 2, 3, 4, 7, 8, 9, 10)


def param(params: Mapping[str, Any], keys: str | Sequence[str], default: float, lo: float | None = None,
          hi: float | None = None) -> float:
    """The first of ``keys`` present in ``params`` as a float (``default`` if none), checked in [lo, hi]."""
    keys = (keys,) if isinstance(keys, str) else tuple(keys)
    for k in keys:
        if k in params and params[k] is not None:
            try:
                v = float(params[k])
            except (TypeError, ValueError):
                raise ValueError(f"scenario param {k!r}: expected a number, got {params[k]!r}") from None
            break
    else:
        k, v = keys[0], float(default)
    if not math.isfinite(v) or (lo is not None and v < lo) or (hi is not None and v > hi):
        raise ValueError(f"scenario param {k!r}: must be in [{lo}, {hi}], got {v!r}")
    return v


def ego_route_s(world) -> float:
    """The ego's distance along the dense route: its route index plus its offset along that point."""
    return world.route.along(world.route_index, (world.ego.x, world.ego.y))


def index_at_s(route, s: float) -> int:
    """First dense index at or after route distance ``s`` (clamped to the route)."""
    return int(min(np.searchsorted(route.s_along, s - 1e-9, side="left"), len(route.s_along) - 1))


class Scenario:
    """One LB 1.0 scenario instance on the world's route. Subclasses set :attr:`type_id` and override
    :meth:`setup` (at reset: pre-placed actors, props), :meth:`start` (once, at the trigger),
    :meth:`update` (every tick while running) and, for control loss, :meth:`control`."""

    type_id = 0
    name = "scenario"

    def __init__(self, entry: Mapping[str, Any]) -> None:
        if not isinstance(entry, Mapping):
            raise ValueError(f"scenario entry must be a dict, got {type(entry).__name__}")
        unknown = set(entry) - {"type", "trigger", "route_index", "params"}
        if unknown:
            raise ValueError(f"scenario entry: unknown key(s) {sorted(unknown)}")
        t = entry.get("trigger")
        if not isinstance(t, Mapping) or "x" not in t or "y" not in t:
            raise ValueError(f"scenario entry: 'trigger' must be a dict with x and y, got {t!r}")
        self.trigger_xy = np.array([float(t["x"]), float(t["y"])])
        self.trigger_yaw = float(t.get("yaw", 0.0))
        ri = entry.get("route_index", 0)
        if isinstance(ri, bool) or not isinstance(ri, (int, np.integer)) or ri < 0:
            raise ValueError(f"scenario entry: 'route_index' must be an int >= 0, got {ri!r}")
        self.route_index = int(ri)
        params = entry.get("params") or {}
        if not isinstance(params, Mapping):
            raise ValueError(f"scenario entry: 'params' must be a dict, got {params!r}")
        self.params: dict[str, Any] = dict(params)
        self.configure(self.params)
        self.state = IDLE
        self.reason = ""
        self.trigger_index = self.route_index
        self.trigger_time: float | None = None
        self.done_time: float | None = None
        #: fleet indices of this scenario's vehicles, crowd indices of its pedestrians
        self.vehicles: list[int] = []
        self.pedestrians: list[int] = []
        self._props = np.zeros((0, 5))
        #: free-form record of what the scenario did (positions, times), for tests and logs
        self.info: dict[str, Any] = {}
        self.rng: np.random.Generator | None = None

    # --- life cycle ----------------------------------------------------------------------------
    def bind(self, world, rng: np.random.Generator) -> None:
        """Attach to a freshly reset world: resolve the trigger on its route, then :meth:`setup`."""
        self.rng = rng
        self.trigger_index = self.resolve_trigger(world.route)
        self.setup(world)

    def resolve_trigger(self, route) -> int:
        n = len(route.xy)
        i = self.route_index
        if i < n and np.linalg.norm(route.xy[i] - self.trigger_xy) < MAX_TRIGGER_OFFSET_M:
            return i
        d = np.linalg.norm(route.xy - self.trigger_xy, axis=1)
        j = int(np.argmin(d))
        if d[j] < MAX_TRIGGER_OFFSET_M:
            return j
        raise ValueError(
            f"scenario type {self.type_id}: trigger ({self.trigger_xy[0]:.1f}, {self.trigger_xy[1]:.1f}) "
            f"is {d[j]:.1f} m from the route (route_index {i}, route has {n} points)"
        )

    def triggered(self, world) -> bool:
        if world.route_index >= self.trigger_index:
            return True
        e = world.ego
        return math.hypot(e.x - self.trigger_xy[0], e.y - self.trigger_xy[1]) < TRIGGER_RADIUS_M

    def tick(self, world) -> None:
        """Called by the manager once per tick, before the background traffic moves."""
        if self.state == IDLE and self.triggered(world):
            self.state = RUNNING
            self.trigger_time = float(world.time)
            self.info["trigger_ego_xy"] = (float(world.ego.x), float(world.ego.y))
            self.start(world)
        if self.state == RUNNING:
            self.update(world)

    def finish(self, world, reason: str = "done") -> None:
        """End the scenario: its vehicles become ordinary background traffic."""
        if self.state == DONE:
            return
        self.state = DONE
        self.reason = reason
        self.done_time = float(world.time)
        if self.vehicles:
            world.fleet.clear_overrides(np.array(self.vehicles, np.int64))

    # --- hooks for subclasses ------------------------------------------------------------------
    def configure(self, params: dict[str, Any]) -> None:
        """Read and check ``params`` (at construction: bad values raise ``ValueError`` early)."""

    def setup(self, world) -> None:
        """At reset, after the traffic is spawned (pre-placed pedestrians and props)."""

    def start(self, world) -> None:
        """Once, at the tick the scenario fires."""

    def update(self, world) -> None:
        """Every tick while running, before the background traffic moves."""

    def control(self, world, control: tuple[float, float, float]) -> tuple[float, float, float]:
        """The ego's (throttle, steer, brake) for this tick, given the agent's (while running)."""
        return control

    def props(self) -> np.ndarray:
        """(K, 5) static prop boxes of this scenario (present for the whole episode)."""
        return self._props

    def summary(self) -> dict[str, Any]:
        return {
            "type": self.type_id, "name": self.name, "state": self.state, "reason": self.reason,
            "trigger_index": self.trigger_index, "trigger_time": self.trigger_time, "done_time": self.done_time,
            "vehicles": list(self.vehicles), "pedestrians": list(self.pedestrians),
        }
