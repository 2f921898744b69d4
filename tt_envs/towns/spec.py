"""Declarative town descriptions: a graph of junction nodes joined by two-way multi-lane roads.

A :class:`TownSpec` says *what* a town is (where its junctions are, how many lanes each road has,
which junctions have traffic lights); :mod:`tt_envs.towns.build` turns it into a highway-env
``RoadNetwork`` plus the layout the simulator needs (signals, stop signs, sidewalks, crosswalks,
buildings). Keeping the description separate keeps the six presets short and readable.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

Control = Literal["signal", "stop", "none"]

#: Default lane width of urban CARLA towns (m).
LANE_WIDTH_M = 3.5
#: Sidewalk width (m).
SIDEWALK_WIDTH_M = 3.0
#: Crosswalk width along the road (m); the crosswalk lies between the junction box and the stop line.
CROSSWALK_WIDTH_M = 3.0
#: Radius of a degree-2 bend node (m): the corner's connector arcs start this far from the node.
DEFAULT_BEND_RADIUS_M = 18.0


@dataclass(frozen=True)
class NodeSpec:
    """A junction (degree ≥ 3) or a bend (degree 2) at world position (x, y).

    ``control`` is ``"signal"`` (traffic lights), ``"stop"`` (all-way stop signs) or ``"none"``
    (bends, and junctions where nobody stops: only yielding to vehicles already inside applies).
    """

    name: str
    x: float
    y: float
    control: Control = "signal"
    bend_radius: float = DEFAULT_BEND_RADIUS_M


@dataclass(frozen=True)
class RoadSpec:
    """A road between nodes ``a`` and ``b``: ``lanes_ab`` lanes driving a→b, ``lanes_ba`` driving b→a.

    ``priority``: at an uncontrolled junction, traffic arriving on this road goes first and traffic
    from the junction's other roads yields to it (a roundabout's ring). Without that rule a full ring
    locks: every ring vehicle waits for room that only the next one's move would make.
    """

    a: str
    b: str
    lanes_ab: int = 1
    lanes_ba: int = 1
    speed_limit: float = 30.0 / 3.6
    sidewalks: bool = True
    priority: bool = False


@dataclass
class TownSpec:
    """A whole town. ``seed`` drives the placement of buildings and poles, nothing else."""

    name: str
    description: str
    nodes: list[NodeSpec]
    roads: list[RoadSpec]
    lane_width: float = LANE_WIDTH_M
    sidewalk_width: float = SIDEWALK_WIDTH_M
    seed: int = 0
    #: signal timing (s): green, yellow, all-red per phase group
    signal_timing: tuple[float, float, float] = (15.0, 3.0, 2.0)
    extra: dict = field(default_factory=dict)

    def validate(self) -> None:
        names = [n.name for n in self.nodes]
        if len(set(names)) != len(names):
            raise ValueError(f"town {self.name!r}: duplicate node names")
        known = set(names)
        degree = {n: 0 for n in names}
        lanes_at: dict[str, set[tuple[int, int]]] = {n: set() for n in names}
        for r in self.roads:
            for end in (r.a, r.b):
                if end not in known:
                    raise ValueError(f"town {self.name!r}: road {r.a}-{r.b} names unknown node {end!r}")
                degree[end] += 1
                lanes_at[end].add(tuple(sorted((r.lanes_ab, r.lanes_ba))))
            if not (0 <= r.lanes_ab <= 3 and 0 <= r.lanes_ba <= 3 and r.lanes_ab + r.lanes_ba >= 1):
                raise ValueError(f"town {self.name!r}: road {r.a}-{r.b} lane counts must be 0..3")
        for n, d in degree.items():
            if d < 2:
                raise ValueError(f"town {self.name!r}: node {n!r} has degree {d}; dead ends are not supported")
            if d == 2 and len(lanes_at[n]) > 1:
                # a bend joins its two roads lane by lane; unequal counts would leave dead-end lanes
                raise ValueError(f"town {self.name!r}: bend {n!r} joins roads with different lane counts")
