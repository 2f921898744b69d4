"""Per-tick events of the ego: the one record the leaderboard scorer consumes.

Everything a CARLA Leaderboard 1.0 criterion looks at is measured here, in the simulation core, once
per tick: collisions (exact oriented-box overlap), red-light crossings, stop-sign passes, lane
distance / wrong way, and the position along the dense route. The scorer turns these into
infractions, penalties and route completion; nothing else computes them.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field


@dataclass
class Collision:
    kind: str  # "vehicle" | "pedestrian" | "layout"
    actor_id: int  # vehicle / pedestrian index, or static object index
    x: float
    y: float


@dataclass
class RedLight:
    approach: int
    x: float
    y: float


@dataclass
class StopSignPass:
    """The ego left the influence of a stop sign (CARLA's RunningStopTest, see ``World._stop_signs``).

    It ran the stop (an infraction) when it was passed by the sign's post without having stopped.
    ``x, y``: the sign post (CARLA reports the sign's location).
    """

    approach: int
    stopped: bool  # the ego came below rules.stopped_speed_ms at a tick while the sign applied
    x: float
    y: float
    post_area: bool = True  # the ego's box entered the area around the sign post

    @property
    def infraction(self) -> bool:
        """A stop infraction: passed by the post and never stopped."""
        return self.post_area and not self.stopped


@dataclass
class TickEvents:
    """What happened to the ego during one tick."""

    frame: int
    time: float  # simulation seconds at the end of the tick
    x: float
    y: float
    yaw: float
    speed: float
    collisions: list[Collision] = field(default_factory=list)
    red_lights: list[RedLight] = field(default_factory=list)
    stop_signs: list[StopSignPass] = field(default_factory=list)
    lane_distance: float = 0.0  # to the nearest driving-lane centre (m)
    lane_width: float = 3.5  # of that lane
    outside_lane: bool = False  # lane_distance > lane_width / 2 + rules.outside_lane_margin_m
    wrong_way: bool = False  # heading > rules.wrong_way_heading_deg off the nearest lane (outside junctions)
    in_junction: bool = False
    route_index: int = 0  # current dense-route index (SPEC §3 rule, next rules.route_window points)
    route_progress_m: float = 0.0  # distance along the dense route of route_index
    route_length_m: float = 0.0
    route_distance_m: float = 0.0  # to the nearest of the next world.DEVIATION_WINDOW_POINTS route points (deviation)
    route_completed: bool = False  # RC > rules.completion_percent and within rules.completion_distance_m of the end

    def as_dict(self) -> dict:
        return asdict(self)
