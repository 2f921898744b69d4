"""The pinned CARLA Leaderboard 1.0 rules (SPEC §3) as one frozen, hashable, validated record.

Every number the simulation core's events and the scorer use lives here once (the event limits the
core shares with traffic, e.g. the 0.1 m/s "stopped" speed, are taken from :mod:`tt_envs.constants`):
the world reads the event fields through ``WorldConfig.rules``, the scorer the rest.
``benchmarks.yaml`` overrides them per suite with only the values that differ, and every result
records :meth:`Rules.digest` so a score always names the exact rules it was made under.

The bounds below are the only validation of a rule value: ``benchmarks.yaml`` patches are checked
against these same fields (:mod:`tt_envs.leaderboard.benchmarks`).
"""

from __future__ import annotations

import hashlib
import json

from pydantic import ConfigDict, Field

from tt_envs import constants as C
from tt_envs.config import ConfigModel

__all__ = ["Penalties", "Rules"]

#: frozen: a Rules value is a hashable key (the runner caches worlds per rules); strict: a rule given
#: as a string or a float route window is an error, not a silent conversion; every number is finite
_FROZEN_STRICT = ConfigDict(frozen=True, strict=True, allow_inf_nan=False)


class Penalties(ConfigModel):
    """Infraction Score factors, multiplied once per event (SPEC §3); each in [0, 1]."""

    model_config = _FROZEN_STRICT

    collision_pedestrian: float = Field(default=0.50, ge=0.0, le=1.0)
    collision_vehicle: float = Field(default=0.60, ge=0.0, le=1.0)
    collision_layout: float = Field(default=0.65, ge=0.0, le=1.0)
    red_light: float = Field(default=0.70, ge=0.0, le=1.0)
    stop_sign: float = Field(default=0.80, ge=0.0, le=1.0)  # Longest6 uses 1.00 (still logged)


class Rules(ConfigModel):
    """The rule numbers of one benchmark suite.

    Read by the simulation core (:class:`tt_envs.world.World`, via ``WorldConfig.rules``):
    ``red_light_distance_m``, ``stop_lookahead_m``, ``stopped_speed_ms``, ``outside_lane_margin_m``,
    ``wrong_way_heading_deg``, ``route_window``, ``completion_*`` (its ``route_completed`` flag) and
    ``timeout_*`` (``World.timeout_s``). Read by :class:`tt_envs.leaderboard.scoring.RouteScorer`:
    ``tick_hz`` (comfort derivatives), ``penalties``, ``collision_*``, ``deviation_*``,
    ``blocked_*``, ``timeout_*`` and ``completion_*``. The runner builds the world's tick from
    ``tick_hz``.
    """

    model_config = _FROZEN_STRICT

    tick_hz: float = Field(default=C.DEFAULT_TICK_HZ, ge=1.0, le=100.0)
    penalties: Penalties = Field(default_factory=Penalties)
    # collisions: repeats on the same actor within this time are ignored; so is a hit within
    # `collision_location_m` of the previous one, until the ego is `collision_forget_m` away
    collision_repeat_s: float = Field(default=5.0, ge=0.0)
    collision_location_m: float = Field(default=3.0, ge=0.0)
    collision_forget_m: float = Field(default=5.0, ge=0.0)
    # red lights: only lights whose stop line's middle is closer than this to the ego are checked
    red_light_distance_m: float = Field(default=C.RED_LIGHT_CHECK_DISTANCE_M, ge=0.0)
    # stop signs: a sign applies while the ego or its route points up to this far ahead are in its
    # trigger area; the ego has stopped when its speed is below stopped_speed_ms at any tick then
    stop_lookahead_m: float = Field(default=C.STOP_SIGN_LOOKAHEAD_M, ge=0.0)
    stopped_speed_ms: float = Field(default=C.STOPPED_SPEED_MS, ge=0.0)
    # outside route lanes: > lane_width / 2 + this from the nearest driving-lane centre
    outside_lane_margin_m: float = Field(default=C.OUTSIDE_LANE_MARGIN_M, ge=0.0)
    # wrong way: heading off the nearest lane by more than this (outside junctions)
    wrong_way_heading_deg: float = Field(default=C.WRONG_WAY_HEADING_DEG, gt=0.0, le=180.0)
    # route end conditions
    deviation_distance_m: float = Field(default=30.0, gt=0.0)  # from the nearest of the next 5 route points
    deviation_far_m: float = Field(default=15.0, ge=0.0)
    deviation_far_share: float = Field(default=0.30, gt=0.0, le=1.0)  # of the route length driven while > deviation_far_m away
    blocked_speed_ms: float = Field(default=0.1, ge=0.0)
    blocked_time_s: float = Field(default=180.0, gt=0.0)  # ThinkTwice's own code uses 90 s
    timeout_s_per_m: float = Field(default=0.8, gt=0.0)
    timeout_offset_s: float = Field(default=5.0, ge=0.0)
    completion_percent: float = Field(default=99.0, gt=0.0, le=100.0)
    completion_distance_m: float = Field(default=10.0, ge=0.0)
    route_window: int = Field(default=3, ge=1)  # RC checks the current dense point and the 2 after it
    # the runner's watchdog: a run_step slower than this (wall s) ends the route, "Failed - Agent took
    # too long" (CARLA LB 1.0 stops a route whose tick outlasts its --timeout, 60 s by default); 0: off
    agent_step_limit_s: float = Field(default=60.0, ge=0.0)

    def timeout_s(self, route_length_m: float) -> float:
        """int(0.8 s/m · length + 5 s) of simulation time (SPEC §3)."""
        return float(int(self.timeout_s_per_m * route_length_m + self.timeout_offset_s))

    def digest(self) -> str:
        """sha256 of the canonical JSON of the rules (first 16 hex digits)."""
        blob = json.dumps(self.as_dict(), sort_keys=True, separators=(",", ":")).encode()
        return hashlib.sha256(blob).hexdigest()[:16]
