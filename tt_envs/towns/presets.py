"""The six named towns ``town01`` … ``town06``: deterministic specs, each with its own character.

They mimic the roles of CARLA's towns in the benchmarks (SPEC §5): ``town05`` is the held-out
test town (a large multi-lane grid), ``town01/02/03/04/06`` are training towns. Every town has roads
enough for 2–3 km routes that do not revisit a road.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from tt_envs.towns.spec import NodeSpec, RoadSpec, TownSpec

KMH = 1.0 / 3.6


def _grid_town(
    name: str,
    description: str,
    xs: list[float],
    ys: list[float],
    row_lanes: Callable[[int], int],
    col_lanes: Callable[[int], int],
    speed: Callable[[int], float],
    removed: set[tuple[tuple[int, int], tuple[int, int]]] = frozenset(),
    stop_share: float = 0.3,
    stop_max_lanes: int = 1,
    jitter: float = 0.0,
    seed: int = 0,
    bend_radius: float = 18.0,
) -> TownSpec:
    """A rectangular grid of junctions (i = column, j = row) with some edges removed.

    Junctions whose roads have at most ``stop_max_lanes`` lanes per direction get all-way stop signs
    with probability ``stop_share``; every other junction has traffic lights. Grid corners become bends.
    """
    rng = np.random.default_rng(seed)
    nodes: dict[tuple[int, int], NodeSpec] = {}
    nx, ny = len(xs), len(ys)
    edges: list[tuple[tuple[int, int], tuple[int, int], int]] = []
    for j in range(ny):
        for i in range(nx - 1):
            edges.append(((i, j), (i + 1, j), row_lanes(j)))
    for i in range(nx):
        for j in range(ny - 1):
            edges.append(((i, j), (i, j + 1), col_lanes(i)))
    edges = [e for e in edges if (e[0], e[1]) not in removed and (e[1], e[0]) not in removed]
    degree: dict[tuple[int, int], int] = {}
    max_lanes: dict[tuple[int, int], int] = {}
    for a, b, n in edges:
        for v in (a, b):
            degree[v] = degree.get(v, 0) + 1
            max_lanes[v] = max(max_lanes.get(v, 0), n)
    for j in range(ny):
        for i in range(nx):
            if degree.get((i, j), 0) == 0:
                continue
            interior = 0 < i < nx - 1 and 0 < j < ny - 1
            jx, jy = (rng.uniform(-jitter, jitter, size=2) if (jitter and interior) else (0.0, 0.0))
            if degree[(i, j)] <= 2:
                control = "none"
            elif max_lanes[(i, j)] <= stop_max_lanes and rng.random() < stop_share:
                control = "stop"
            else:
                control = "signal"
            nodes[(i, j)] = NodeSpec(f"n{i}_{j}", xs[i] + jx, ys[j] + jy, control, bend_radius)
    roads = []
    for a, b, n in edges:
        sp = speed(n)
        roads.append(RoadSpec(nodes[a].name, nodes[b].name, n, n, sp))
    return TownSpec(name, description, list(nodes.values()), roads, seed=seed)


def _speed_by_lanes(n: int) -> float:
    return {1: 30 * KMH, 2: 40 * KMH, 3: 50 * KMH}[n]


def town01() -> TownSpec:
    return _grid_town(
        "town01",
        "small single-lane grid with stop signs and lights (a CARLA Town01-like village)",
        xs=[0, 110, 220, 330, 440, 550],
        ys=[0, 100, 200, 300, 400],
        row_lanes=lambda j: 1,
        col_lanes=lambda i: 1,
        speed=_speed_by_lanes,
        removed={((1, 1), (2, 1)), ((3, 2), (3, 3)), ((4, 1), (4, 2))},
        stop_share=0.5,
        jitter=4.0,
        seed=101,
    )


def town02() -> TownSpec:
    return _grid_town(
        "town02",
        "dense two-lane grid with short blocks, mostly signalized",
        xs=[0, 85, 170, 255, 340, 425, 510],
        ys=[0, 85, 170, 255, 340, 425],
        row_lanes=lambda j: 2,
        col_lanes=lambda i: 2,
        speed=_speed_by_lanes,
        removed={((2, 2), (3, 2)), ((4, 3), (4, 4))},
        seed=102,
    )


def town03() -> TownSpec:
    return _grid_town(
        "town03",
        "a three-lane arterial crossing a mixed one/two-lane grid",
        xs=[0, 120, 240, 360, 480, 600],
        ys=[0, 110, 220, 330, 440],
        row_lanes=lambda j: 3 if j == 2 else 1,
        col_lanes=lambda i: 2 if i in (2, 4) else 1,
        speed=_speed_by_lanes,
        removed={((0, 3), (1, 3)), ((4, 0), (4, 1))},
        stop_share=0.6,
        jitter=5.0,
        seed=103,
    )


def town04() -> TownSpec:
    """A three-lane highway loop with ramps to a small single-lane town in its middle."""
    inner = [-110.0, 0.0, 110.0]
    L = 420.0
    nodes: list[NodeSpec] = []
    for j, y in enumerate(inner):
        for i, x in enumerate(inner):
            deg = 2 + (0 < i < 2) + (0 < j < 2)
            ctrl = "none" if deg == 2 else ("signal" if (i == 1 or j == 1) else "stop")
            nodes.append(NodeSpec(f"c{i}_{j}", x, y, ctrl))
    loop = {
        "NW": (-L, -L), "N": (0.0, -L), "NE": (L, -L), "E": (L, 0.0),
        "SE": (L, L), "S": (0.0, L), "SW": (-L, L), "W": (-L, 0.0),
    }
    for k, (x, y) in loop.items():
        nodes.append(NodeSpec(f"h{k}", x, y, "signal" if len(k) == 1 else "none", bend_radius=60.0))
    roads: list[RoadSpec] = []
    for j in range(3):
        for i in range(2):
            roads.append(RoadSpec(f"c{i}_{j}", f"c{i + 1}_{j}", 1, 1, 30 * KMH))
            roads.append(RoadSpec(f"c{j}_{i}", f"c{j}_{i + 1}", 1, 1, 30 * KMH))
    ring = ["NW", "N", "NE", "E", "SE", "S", "SW", "W"]
    for a, b in zip(ring, ring[1:] + ring[:1]):
        roads.append(RoadSpec(f"h{a}", f"h{b}", 3, 3, 80 * KMH, sidewalks=False))
    for hub, c in (("N", "c1_0"), ("E", "c2_1"), ("S", "c1_2"), ("W", "c0_1")):
        roads.append(RoadSpec(c, f"h{hub}", 1, 1, 50 * KMH, sidewalks=False))
    return TownSpec("town04", "a three-lane highway loop with ramps around a small town", nodes, roads, seed=104)


def town05() -> TownSpec:
    return _grid_town(
        "town05",
        "large multi-lane grid with three-lane arterials: the held-out test town",
        xs=[0, 115, 230, 345, 460, 575, 690],
        ys=[0, 105, 210, 315, 420, 525],
        row_lanes=lambda j: 3 if j == 2 else 2,
        col_lanes=lambda i: 3 if i == 3 else 2,
        speed=_speed_by_lanes,
        removed={((1, 3), (2, 3)), ((5, 0), (5, 1)), ((4, 4), (5, 4))},
        stop_share=0.25,
        stop_max_lanes=2,
        seed=105,
    )


def town06() -> TownSpec:
    return _grid_town(
        "town06",
        "long straight three-lane avenues joined by a few cross streets",
        xs=[0, 320, 640, 960, 1280, 1600],
        ys=[0, 160, 320],
        row_lanes=lambda j: 3,
        col_lanes=lambda i: 3 if i in (0, 5) else (2 if i % 2 else 1),
        speed=lambda n: 60 * KMH if n == 3 else _speed_by_lanes(n),
        stop_share=0.0,
        seed=106,
        bend_radius=30.0,
    )


PRESETS: dict[str, Callable[[], TownSpec]] = {
    "town01": town01,
    "town02": town02,
    "town03": town03,
    "town04": town04,
    "town05": town05,
    "town06": town06,
}

#: The towns students and the teacher train in (SPEC §5: every town but the held-out town05). town02
#: comes last because it joined last: suites built town by town from this tuple (``teacher_val``,
#: ``teacher_val_long``) keep their earlier routes, and a seed's collection plan over the first four
#: towns is unchanged when ``--towns`` names them.
TRAINING_TOWNS = ("town01", "town03", "town04", "town06", "town02")
