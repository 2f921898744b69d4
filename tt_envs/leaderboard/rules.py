"""The pinned CARLA Leaderboard 1.0 rules (SPEC §3) as one frozen, hashable record.

Every number the scorer uses lives here once; ``benchmarks.yaml`` may override them per suite, and
every result records :meth:`Rules.digest` so a score always names the exact rules it was made under.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field


@dataclass(frozen=True)
class Penalties:
    """Infraction Score factors, multiplied once per event (SPEC §3)."""

    collision_pedestrian: float = 0.50
    collision_vehicle: float = 0.60
    collision_layout: float = 0.65
    red_light: float = 0.70
    stop_sign: float = 0.80  # Longest6 uses 1.00 (still logged)


@dataclass(frozen=True)
class Rules:
    tick_hz: float = 10.0
    penalties: Penalties = field(default_factory=Penalties)
    # collisions: repeats on the same actor within this time are ignored; so is a hit within
    # `collision_location_m` of the previous one, until the ego is `collision_forget_m` away
    collision_repeat_s: float = 5.0
    collision_location_m: float = 3.0
    collision_forget_m: float = 5.0
    red_light_distance_m: float = 15.0
    stop_lookahead_m: float = 20.0
    stopped_speed_ms: float = 0.1
    outside_lane_margin_m: float = 1.3
    wrong_way_heading_deg: float = 120.0
    # route end conditions
    deviation_distance_m: float = 30.0  # from the nearest of the next 5 route points
    deviation_far_m: float = 15.0
    deviation_far_share: float = 0.30  # of the route length driven while > deviation_far_m away
    blocked_speed_ms: float = 0.1
    blocked_time_s: float = 180.0  # ThinkTwice's own code uses 90 s
    timeout_s_per_m: float = 0.8
    timeout_offset_s: float = 5.0
    completion_percent: float = 99.0
    completion_distance_m: float = 10.0
    route_window: int = 3  # RC checks the current dense point and the 2 after it
    # the runner's watchdog: a run_step slower than this (wall s) ends the route, "Failed - Agent took
    # too long" (CARLA LB 1.0 stops a route whose tick outlasts its --timeout, 60 s by default); 0: off
    agent_step_limit_s: float = 60.0

    def timeout_s(self, route_length_m: float) -> float:
        """int(0.8 s/m · length + 5 s) of simulation time (SPEC §3)."""
        return float(int(self.timeout_s_per_m * route_length_m + self.timeout_offset_s))

    def as_dict(self) -> dict:
        return asdict(self)

    def digest(self) -> str:
        """sha256 of the canonical JSON of the rules (first 16 hex digits)."""
        blob = json.dumps(self.as_dict(), sort_keys=True, separators=(",", ":")).encode()
        return hashlib.sha256(blob).hexdigest()[:16]

    @classmethod
    def from_dict(cls, d: dict) -> "Rules":
        d = dict(d)
        pen = d.pop("penalties", {})
        return cls(penalties=Penalties(**pen), **d)
