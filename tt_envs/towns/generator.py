"""Procedurally generated towns: ``gen:SEED`` and ``gen:SEED:FAMILY``.

CARLA has eight hand-made towns; a generator has as many as a training set wants. MetaDrive (Li et
al., TPAMI 2022) shows that generalisation to unseen maps grows with the number of generated training
maps, so the generator is what lets a student see more than the four or five layouts of the presets.

:func:`generate` returns a :class:`~tt_envs.towns.spec.TownSpec`, the same declarative description the
presets use, so every generated town goes through the one builder (:mod:`tt_envs.towns.build`): lanes,
junction connectors, signals, stop signs, sidewalks, crosswalks, buildings and poles come out exactly
as in the presets. The families cover the road types of CARLA's towns and a few the presets lack:

``grid``
    irregular blocks (60-200 m), 1-3 lanes per direction street by street, removed edges (T-junctions),
    jittered junctions and kinked roads;
``ring``
    a 2-3 lane highway loop with ramps around a small town (CARLA's Town04);
``oneway``
    a grid whose inner streets are one-way, alternating in direction, inside a two-way frame;
``roundabout``
    a grid with a one- or two-lane roundabout in place of one junction (CARLA's Town03);
``curved``
    a distorted grid whose roads bow between junctions (bend nodes along a curve).

Every junction control occurs: traffic lights, all-way stop signs on 1-, 2- and 3-lane roads, and
uncontrolled T-junctions (and roundabout entries, where one yields to the traffic inside). Speed limits
follow the lane count as in the presets (30 / 40 / 50 km/h; highways 60 / 80 km/h).

Determinism: a town is a pure function of ``(seed, family, GENERATOR_VERSION)``; it draws from its
own ``numpy`` generator seeded by the pair, never from global state. :data:`GENERATOR_VERSION` is
recorded in the spec (``extra["generator"]``), in the built layout and so in every dataset index and
suite made on it: bump it whenever a change would alter the towns some seed gives.

town05 stays unseen: a draw whose layout matches town05's (:func:`tt_envs.towns.heldout.matches_heldout`)
is redrawn from the next sub-seed, and the attempt is recorded; so is a draw with two junction arms
closer than :data:`MIN_ARM_ANGLE_DEG`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable

import numpy as np

from tt_envs.towns.heldout import matches_heldout
from tt_envs.towns.spec import Control, NodeSpec, RoadSpec, TownSpec

__all__ = ["FAMILIES", "GENERATOR_VERSION", "GEN_PREFIX", "generate", "parse_generated"]

#: Recorded in every generated town; bump it with any change that alters the town some seed gives.
GENERATOR_VERSION = "thinktwice-gym towns.generator/2"
#: A town name ``gen:SEED`` or ``gen:SEED:FAMILY``.
GEN_PREFIX = "gen:"
FAMILIES = ("grid", "ring", "oneway", "roundabout", "curved")
#: Largest seed (seeds are unsigned 32-bit, like the simulator's episode seeds).
MAX_SEED = 2**32 - 1
#: How often a draw that matches a held-out town is redrawn before giving up.
MAX_ATTEMPTS = 16

KMH = 1.0 / 3.6
#: Urban speed limit by lanes per direction (the presets' rule).
URBAN_SPEED = {1: 30 * KMH, 2: 40 * KMH, 3: 50 * KMH}
#: Highway speed limit by lanes per direction (town04 / town06).
HIGHWAY_SPEED = {2: 60 * KMH, 3: 80 * KMH}
#: Lanes per direction of a street and their odds.
LANE_CHOICES, LANE_ODDS = (1, 2, 3), (0.45, 0.35, 0.20)
#: Block lengths of the grid families (m).
BLOCK_M = (60.0, 200.0)
#: Junction control odds: (signal, stop, none) at 4-way and at 3-way junctions.
CONTROL_ODDS_4WAY = (0.6, 0.4, 0.0)
CONTROL_ODDS_TJUNCTION = (0.4, 0.3, 0.3)
#: Smallest angle between neighbouring arms of a junction (deg); bends are softened to keep it.
MIN_ARM_ANGLE_DEG = 82.0

_NAME = re.compile(r"^gen:(?P<seed>[^:]*)(?::(?P<family>[^:]*))?$")


def parse_generated(name: str) -> tuple[int, str | None] | None:
    """``(seed, family)`` of a ``gen:`` town name, ``None`` for any other name.

    Raises a ``ValueError`` naming the value for a malformed one: ``gen:abc``, ``gen:-1``,
    ``gen:3:nosuchfamily``.
    """
    if not name.startswith(GEN_PREFIX):
        return None
    m = _NAME.match(name)
    if m is None:
        raise ValueError(f"town: {name!r} is not gen:SEED or gen:SEED:FAMILY")
    s = m.group("seed")
    if not s.isdigit() or int(s) > MAX_SEED:
        raise ValueError(f"town: seed {s!r} in {name!r} must be an integer in 0..{MAX_SEED}")
    family = m.group("family")
    if family is not None and family not in FAMILIES:
        raise ValueError(f"town: unknown family {family!r} in {name!r}; families: {', '.join(FAMILIES)}")
    return int(s), family


def canonical_name(seed: int, family: str | None) -> str:
    return f"{GEN_PREFIX}{seed}" + (f":{family}" if family else "")


def _drawn_family(seed: int) -> str:
    """The family of ``gen:SEED``: each block of five consecutive seeds holds every family once, in
    an order drawn from the block, so a range of seeds covers the families evenly."""
    order = np.random.default_rng([seed // len(FAMILIES), 0]).permutation(len(FAMILIES))
    return FAMILIES[int(order[seed % len(FAMILIES)])]


def generate(seed: int, family: str | None = None) -> TownSpec:
    """The generated town of ``seed`` (its family drawn from the seed unless named); deterministic."""
    if not (isinstance(seed, (int, np.integer)) and 0 <= int(seed) <= MAX_SEED):
        raise ValueError(f"generate: seed must be an integer in 0..{MAX_SEED}, got {seed!r}")
    if family is not None and family not in FAMILIES:
        raise ValueError(f"generate: unknown family {family!r}; families: {', '.join(FAMILIES)}")
    seed = int(seed)
    fam = family if family is not None else _drawn_family(seed)
    name = canonical_name(seed, family)
    for attempt in range(MAX_ATTEMPTS):
        rng = np.random.default_rng([seed, 1 + FAMILIES.index(fam), attempt])
        nodes, roads, what = _BUILDERS[fam](rng)
        spec = TownSpec(
            name,
            f"generated {fam} town: {what}",
            nodes,
            roads,
            seed=int(rng.integers(2**31)),
            extra={"generator": GENERATOR_VERSION, "family": fam, "seed": seed, "attempt": attempt},
        )
        if matches_heldout(spec) is None and _sharpest_arm_angle(spec) >= MIN_ARM_ANGLE_DEG:
            spec.validate()
            return spec
    raise RuntimeError(f"generate: {name} matched a held-out town or had acute junction arms in {MAX_ATTEMPTS} draws")


def _sharpest_arm_angle(spec: TownSpec) -> float:
    """The smallest angle (degrees) between neighbouring arms at any junction of ``spec``. Jittered
    nodes can leave two arms closer than :data:`MIN_ARM_ANGLE_DEG` (bends are softened, straight roads
    cannot be), and the turn between them is then tighter than a car turns; such a draw is redrawn."""
    pos = {n.name: (n.x, n.y) for n in spec.nodes}
    bearings: dict[str, list[float]] = {n.name: [] for n in spec.nodes}
    for r in spec.roads:
        (ax, ay), (bx, by) = pos[r.a], pos[r.b]
        bearings[r.a].append(math.atan2(by - ay, bx - ax))
        bearings[r.b].append(math.atan2(ay - by, ax - bx))
    sharpest = 180.0
    for b in bearings.values():
        if len(b) < 3:
            continue
        t = np.sort(np.asarray(b))
        gaps = np.diff(np.append(t, t[0] + 2 * math.pi))
        sharpest = min(sharpest, float(np.degrees(gaps.min())))
    return sharpest


# --- shared pieces ---------------------------------------------------------------------------------

Edge = tuple[tuple[int, int], tuple[int, int]]


def _lanes(rng: np.random.Generator, choices=LANE_CHOICES, odds=LANE_ODDS) -> int:
    return int(rng.choice(choices, p=np.asarray(odds) / np.sum(odds)))


def _blocks(rng: np.random.Generator, n: int, lo: float = BLOCK_M[0], hi: float = BLOCK_M[1]) -> list[float]:
    """``n`` coordinates with gaps drawn uniformly in [lo, hi]."""
    return [0.0] + np.cumsum(rng.uniform(lo, hi, size=n - 1)).tolist()


def _control(rng: np.random.Generator, degree: int) -> Control:
    odds = CONTROL_ODDS_4WAY if degree >= 4 else CONTROL_ODDS_TJUNCTION
    return ("signal", "stop", "none")[int(rng.choice(3, p=odds))]


def _strongly_connected(nodes: set, arcs: set[tuple]) -> bool:
    """Whether the directed graph ``arcs`` over ``nodes`` is strongly connected."""
    if not nodes:
        return False
    out: dict = {n: [] for n in nodes}
    inn: dict = {n: [] for n in nodes}
    for a, b in arcs:
        out[a].append(b)
        inn[b].append(a)
    start = next(iter(sorted(nodes)))
    for adj in (out, inn):
        seen, stack = {start}, [start]
        while stack:
            for m in adj[stack.pop()]:
                if m not in seen:
                    seen.add(m)
                    stack.append(m)
        if seen != nodes:
            return False
    return True


def _grid_edges(nx: int, ny: int) -> list[Edge]:
    edges = [((i, j), (i + 1, j)) for j in range(ny) for i in range(nx - 1)]
    return edges + [((i, j), (i, j + 1)) for i in range(nx) for j in range(ny - 1)]


def _remove_edges(rng: np.random.Generator, edges: list[Edge], n_remove: int,
                  oneway: Callable[[Edge], int] | None = None, keep: set[Edge] = frozenset()) -> list[Edge]:
    """Drop up to ``n_remove`` random edges, keeping every node of degree ≥ 2 (no dead ends) and the
    street graph strongly connected; ``oneway(e)`` gives +1 / -1 for one-way edges, 0 for two-way."""
    edges = list(edges)
    for e in [edges[k] for k in rng.permutation(len(edges))]:
        if n_remove <= 0:
            break
        if e in keep:
            continue
        trial = [x for x in edges if x != e]
        degree: dict = {}
        for a, b in trial:
            degree[a] = degree.get(a, 0) + 1
            degree[b] = degree.get(b, 0) + 1
        if any(degree.get(v, 0) < 2 for v in e):
            continue
        if oneway and any(degree[v] == 2 and len({oneway(x) != 0 for x in trial if v in x}) > 1 for v in e):
            continue  # a bend cannot join a one-way road to a two-way one
        arcs = set()
        for x in trial:
            d = oneway(x) if oneway else 0
            if d >= 0:
                arcs.add((x[0], x[1]))
            if d <= 0:
                arcs.add((x[1], x[0]))
        if _strongly_connected(set(degree), arcs):
            edges = trial
            n_remove -= 1
    return edges


def _lane_table(edges: list[Edge], lanes: Callable[[Edge], int]) -> dict[Edge, int]:
    """Lanes per edge, equalised through degree-2 nodes (a bend joins its two roads lane by lane)."""
    table = {e: lanes(e) for e in edges}
    at: dict = {}
    for e in edges:
        for v in e:
            at.setdefault(v, []).append(e)
    changed = True
    while changed:
        changed = False
        for v in sorted(at):
            if len(at[v]) == 2:
                n = min(table[x] for x in at[v])
                for x in at[v]:
                    if table[x] != n:
                        table[x], changed = n, True
    return table


class _Plan:
    """Nodes and roads under construction, named ``n{i}_{j}`` on a grid and ``b{k}`` for bends."""

    def __init__(self) -> None:
        self.nodes: dict[str, list] = {}  # name -> [x, y, control, bend_radius]
        self.roads: list[RoadSpec] = []
        self._bends = 0
        #: bend chains: (a, b, [(t, lateral)], [bend names]) so that their offsets can be softened
        self._chains: list[tuple[str, str, list[tuple[float, float]], list[str]]] = []

    def node(self, name: str, x: float, y: float, control: Control = "none", bend_radius: float = 18.0) -> str:
        self.nodes[name] = [float(x), float(y), control, float(bend_radius)]
        return name

    def road(self, a: str, b: str, lanes_ab: int, lanes_ba: int, speed: float, sidewalks: bool = True,
             bends: list[tuple[float, float]] = (), bend_radius: float = 18.0, priority: bool = False) -> None:
        """A road a→b, through bend nodes at the given (along, lateral) fractions of its chord."""
        pa, pb = np.array(self.nodes[a][:2]), np.array(self.nodes[b][:2])
        d = pb - pa
        right = np.array([-d[1], d[0]]) / max(np.linalg.norm(d), 1e-9)
        chain = [a]
        for t, lat in bends:
            p = pa + d * t + right * lat
            self._bends += 1
            chain.append(self.node(f"b{self._bends}", p[0], p[1], "none", bend_radius))
        chain.append(b)
        if bends:
            self._chains.append((a, b, list(bends), chain[1:-1]))
        for u, v in zip(chain, chain[1:]):
            self.roads.append(RoadSpec(u, v, lanes_ab, lanes_ba, speed, sidewalks, priority))

    def soften(self, min_angle_deg: float = MIN_ARM_ANGLE_DEG, passes: int = 4) -> None:
        """Halve the bends of roads that leave a junction less than ``min_angle_deg`` from a
        neighbouring arm (flatten them after ``passes``): acute arms make turns tighter than a car's
        turning circle inside the junction box."""
        attempt = 0
        while True:
            # chains already straight cannot help; the loop ends once every culprit is straight
            bad = {k for k in self._acute_chains(math.radians(min_angle_deg)) if any(lat for _t, lat in self._chains[k][2])}
            if not bad:
                return
            attempt += 1
            for k in bad:
                a, b, bends, names = self._chains[k]
                scale = 0.5 if attempt <= passes else 0.0
                bends = [(t, lat * scale) for t, lat in bends]
                self._chains[k] = (a, b, bends, names)
                pa, pb = np.array(self.nodes[a][:2]), np.array(self.nodes[b][:2])
                d = pb - pa
                right = np.array([-d[1], d[0]]) / max(np.linalg.norm(d), 1e-9)
                for (t, lat), name in zip(bends, names):
                    p = pa + d * t + right * lat
                    self.nodes[name][0], self.nodes[name][1] = float(p[0]), float(p[1])

    def _acute_chains(self, min_angle: float) -> set[int]:
        first_hop = {}
        for k, (a, _b, _bends, names) in enumerate(self._chains):
            first_hop[(a, names[0])] = k
            first_hop[(self._chains[k][1], names[-1])] = k
        arms: dict[str, list[str]] = {n: [] for n in self.nodes}
        for r in self.roads:
            arms[r.a].append(r.b)
            arms[r.b].append(r.a)
        bad: set[int] = set()
        for n, nbs in arms.items():
            if len(nbs) < 3:
                continue
            c = self.nodes[n]
            ang = sorted((math.atan2(self.nodes[m][1] - c[1], self.nodes[m][0] - c[0]), m) for m in nbs)
            for (t0, m0), (t1, m1) in zip(ang, ang[1:] + [(ang[0][0] + 2 * math.pi, ang[0][1])]):
                if t1 - t0 < min_angle:
                    bad |= {first_hop[(n, m)] for m in (m0, m1) if (n, m) in first_hop}
        return bad

    def set_controls(self, rng: np.random.Generator, fixed: dict[str, Control] = {}) -> None:
        """Junction controls by degree (bends get none); ``fixed`` overrides."""
        degree = {n: 0 for n in self.nodes}
        for r in self.roads:
            degree[r.a] += 1
            degree[r.b] += 1
        for n in sorted(self.nodes):
            if n in fixed:
                self.nodes[n][2] = fixed[n]
            elif degree[n] >= 3:
                self.nodes[n][2] = _control(rng, degree[n])
            else:
                self.nodes[n][2] = "none"

    def finish(self, rng: np.random.Generator, fixed: dict[str, Control] = {}, soften: bool = False
               ) -> tuple[list[NodeSpec], list[RoadSpec]]:
        """The spec's nodes and roads, after softening acute bends (``soften``) and drawing the
        junction controls (``fixed`` overrides)."""
        if soften:
            self.soften()
        self.set_controls(rng, fixed)
        return self.spec_parts()

    def spec_parts(self) -> tuple[list[NodeSpec], list[RoadSpec]]:
        used = {r.a for r in self.roads} | {r.b for r in self.roads}
        nodes = [NodeSpec(n, x, y, c, br) for n, (x, y, c, br) in self.nodes.items() if n in used]
        return nodes, self.roads


def _street_lanes(rng: np.random.Generator, nx: int, ny: int, choices=LANE_CHOICES, odds=LANE_ODDS
                  ) -> Callable[[Edge], int]:
    """Lanes per direction street by street, changed at a junction one segment in seven."""
    rows = [_lanes(rng, choices, odds) for _ in range(ny)]
    cols = [_lanes(rng, choices, odds) for _ in range(nx)]
    per_edge: dict[Edge, int] = {}
    for e in _grid_edges(nx, ny):
        (i, j), _ = e
        base = rows[j] if e[0][1] == e[1][1] else cols[i]
        per_edge[e] = _lanes(rng, choices, odds) if rng.random() < 1 / 7 else base
    return per_edge.__getitem__


def _grid_nodes(plan: _Plan, rng: np.random.Generator, xs: list[float], ys: list[float], edges: list[Edge],
                jitter: float) -> None:
    used = {v for e in edges for v in e}
    nx, ny = len(xs), len(ys)
    for j in range(ny):
        for i in range(nx):
            if (i, j) not in used:
                continue
            interior = 0 < i < nx - 1 and 0 < j < ny - 1
            dx, dy = rng.uniform(-jitter, jitter, size=2) if interior else (0.0, 0.0)
            plan.node(f"n{i}_{j}", xs[i] + dx, ys[j] + dy)


def _kinks(rng: np.random.Generator, length: float, share: float = 0.3) -> list[tuple[float, float]]:
    """A mid-road kink (one bend node offset 6-14 m sideways) on a share of the long roads."""
    if length >= 140.0 and rng.random() < share:
        return [(0.5, float(rng.uniform(6.0, 14.0) * rng.choice([-1.0, 1.0])))]
    return []


def _dist(plan: _Plan, a: str, b: str) -> float:
    return float(math.dist(plan.nodes[a][:2], plan.nodes[b][:2]))


# --- the families ----------------------------------------------------------------------------------


def _street_grid(rng: np.random.Generator, nx: int, ny: int, xs: list[float], ys: list[float],
                 lanes: Callable[[Edge], int], jitter: tuple[float, float]) -> tuple[list[Edge], dict[Edge, int], _Plan]:
    """The street grid of the grid and curved families: up to an eighth of its edges removed, lanes per
    edge, and a plan holding its jittered nodes (draws in this order, so a seed keeps its town)."""
    edges = _grid_edges(nx, ny)
    edges = _remove_edges(rng, edges, int(rng.integers(0, len(edges) // 8 + 1)))
    table = _lane_table(edges, lanes)
    plan = _Plan()
    _grid_nodes(plan, rng, xs, ys, edges, jitter=float(rng.uniform(*jitter)))
    return edges, table, plan


def _grid(rng: np.random.Generator) -> tuple[list[NodeSpec], list[RoadSpec], str]:
    nx, ny = int(rng.integers(4, 8)), int(rng.integers(3, 7))
    xs, ys = _blocks(rng, nx), _blocks(rng, ny)
    lanes = _street_lanes(rng, nx, ny)
    edges, table, plan = _street_grid(rng, nx, ny, xs, ys, lanes, (0.0, 8.0))
    for a, b in edges:
        na, nb = f"n{a[0]}_{a[1]}", f"n{b[0]}_{b[1]}"
        n = table[(a, b)]
        plan.road(na, nb, n, n, URBAN_SPEED[n], bends=_kinks(rng, _dist(plan, na, nb)))
    nodes, roads = plan.finish(rng, soften=True)
    return nodes, roads, f"{nx}x{ny} irregular grid, {len(_grid_edges(nx, ny)) - len(edges)} edges removed"


def _oneway(rng: np.random.Generator) -> tuple[list[NodeSpec], list[RoadSpec], str]:
    nx, ny = int(rng.integers(4, 8)), int(rng.integers(4, 7))
    xs, ys = _blocks(rng, nx, 80.0, 180.0), _blocks(rng, ny, 80.0, 180.0)
    lanes = _street_lanes(rng, nx, ny)
    flip = int(rng.integers(2))

    def direction(e: Edge) -> int:
        """+1: one-way a→b, -1: one-way b→a, 0: two-way (the outer frame)."""
        (i, j), (i2, j2) = e
        if j == j2 and 0 < j < ny - 1:
            return 1 if (j + flip) % 2 else -1
        if i == i2 and 0 < i < nx - 1:
            return 1 if (i + flip) % 2 else -1
        return 0

    edges = _remove_edges(rng, _grid_edges(nx, ny), int(rng.integers(0, len(_grid_edges(nx, ny)) // 10 + 1)), direction)
    table = _lane_table(edges, lanes)
    plan = _Plan()
    _grid_nodes(plan, rng, xs, ys, edges, jitter=float(rng.uniform(0.0, 5.0)))
    for e in edges:
        (a, b), d = e, direction(e)
        na, nb = f"n{a[0]}_{a[1]}", f"n{b[0]}_{b[1]}"
        n = table[e]
        ab, ba = (n, n) if d == 0 else ((n, 0) if d > 0 else (0, n))
        plan.road(na, nb, ab, ba, URBAN_SPEED[n], bends=_kinks(rng, _dist(plan, na, nb), share=0.15))
    nodes, roads = plan.finish(rng, soften=True)
    return nodes, roads, f"{nx}x{ny} grid of one-way streets in a two-way frame"


def _ring(rng: np.random.Generator) -> tuple[list[NodeSpec], list[RoadSpec], str]:
    nx, ny = int(rng.integers(3, 5)), int(rng.integers(3, 5))
    xs, ys = _blocks(rng, nx, 90.0, 140.0), _blocks(rng, ny, 90.0, 140.0)
    cx, cy = xs[-1] / 2.0, ys[-1] / 2.0
    xs, ys = [x - cx for x in xs], [y - cy for y in ys]
    lanes = _street_lanes(rng, nx, ny, (1, 2), (0.7, 0.3))
    edges = _remove_edges(rng, _grid_edges(nx, ny), int(rng.integers(0, 2)))
    table = _lane_table(edges, lanes)
    plan = _Plan()
    _grid_nodes(plan, rng, xs, ys, edges, jitter=float(rng.uniform(0.0, 5.0)))
    for a, b in edges:
        n = table[(a, b)]
        plan.road(f"n{a[0]}_{a[1]}", f"n{b[0]}_{b[1]}", n, n, URBAN_SPEED[n])
    hl = int(rng.choice([2, 3]))
    hx, hy = xs[-1] + float(rng.uniform(150.0, 260.0)), ys[-1] + float(rng.uniform(150.0, 260.0))
    corner_r = float(rng.uniform(40.0, 70.0))
    # the loop: corners and one hub per side, on the column / row of an inner boundary node
    mid_i, mid_j = nx // 2, ny // 2
    hubs = {"N": (xs[mid_i], -hy, (mid_i, 0)), "S": (xs[mid_i], hy, (mid_i, ny - 1)),
            "W": (-hx, ys[mid_j], (0, mid_j)), "E": (hx, ys[mid_j], (nx - 1, mid_j))}
    ring = [("NW", -hx, -hy), ("N",) + hubs["N"][:2], ("NE", hx, -hy), ("E",) + hubs["E"][:2],
            ("SE", hx, hy), ("S",) + hubs["S"][:2], ("SW", -hx, hy), ("W",) + hubs["W"][:2]]
    for k, x, y in ring:
        plan.node(f"h{k}", x, y, "none", bend_radius=corner_r if len(k) == 2 else 18.0)
    for (a, *_), (b, *_) in zip(ring, ring[1:] + ring[:1]):
        plan.road(f"h{a}", f"h{b}", hl, hl, HIGHWAY_SPEED[hl], sidewalks=False)
    n_ramps = int(rng.integers(2, 5))
    ramp_sides = [str(s) for s in rng.permutation(list(hubs))[:n_ramps]]
    for side in ramp_sides:
        i, j = hubs[side][2]
        plan.road(f"n{i}_{j}", f"h{side}", 1, 1, 50 * KMH, sidewalks=False)
    nodes, roads = plan.finish(rng, {f"h{s}": "signal" for s in ramp_sides})
    return nodes, roads, f"{hl}-lane highway loop with {n_ramps} ramps around a {nx}x{ny} town"


def _roundabout(rng: np.random.Generator) -> tuple[list[NodeSpec], list[RoadSpec], str]:
    nx, ny = int(rng.integers(3, 6)), int(rng.integers(3, 5))
    xs, ys = _blocks(rng, nx, 120.0, 190.0), _blocks(rng, ny, 120.0, 190.0)
    ring_lanes = int(rng.choice([1, 2]))
    lanes = _street_lanes(rng, nx, ny, (1, 2), (0.6, 0.4))
    ci, cj = int(rng.integers(1, nx - 1)), int(rng.integers(1, ny - 1))
    centre = (ci, cj)
    arms = [e for e in _grid_edges(nx, ny) if centre in e]
    edges = _remove_edges(rng, _grid_edges(nx, ny), int(rng.integers(0, 3)), keep=set(arms))
    table = _lane_table(edges, lanes)
    plan = _Plan()
    _grid_nodes(plan, rng, xs, ys, edges, jitter=0.0)
    c = np.array(plan.nodes.pop(f"n{ci}_{cj}")[:2])
    radius = float(rng.uniform(36.0, 44.0)) + 4.0 * (ring_lanes - 1)
    # one ring junction per arm, at the arm's bearing; the ring runs clockwise in this y-right frame
    # (towards decreasing bearing), which keeps the island on the driver's left
    entries = []
    for a, b in arms:
        other = b if a == centre else a
        p = np.array(plan.nodes[f"n{other[0]}_{other[1]}"][:2])
        entries.append((math.atan2(p[1] - c[1], p[0] - c[0]), f"n{other[0]}_{other[1]}", table[(a, b)]))
    entries.sort()
    ring_nodes: list[str] = []
    for k, (theta, _nb, _n) in enumerate(entries):
        nxt = entries[(k + 1) % len(entries)][0] + (2 * math.pi if k + 1 == len(entries) else 0.0)
        ring_nodes.append(plan.node(f"r{k}", c[0] + radius * math.cos(theta), c[1] + radius * math.sin(theta)))
        n_bends = max(1, int(round((nxt - theta) / (math.pi / 4))) - 1)
        for m in range(1, n_bends + 1):
            t = theta + (nxt - theta) * m / (n_bends + 1)
            ring_nodes.append(plan.node(f"r{k}_{m}", c[0] + radius * math.cos(t), c[1] + radius * math.sin(t),
                                        bend_radius=6.0))
    for u, v in zip(ring_nodes, ring_nodes[1:] + ring_nodes[:1]):
        plan.road(v, u, ring_lanes, 0, URBAN_SPEED[1], priority=True)  # entries yield to the ring
    for k, (_theta, nb, n) in enumerate(entries):
        plan.road(nb, f"r{k}", n, n, URBAN_SPEED[n])
    for a, b in edges:
        if centre in (a, b):
            continue
        n = table[(a, b)]
        plan.road(f"n{a[0]}_{a[1]}", f"n{b[0]}_{b[1]}", n, n, URBAN_SPEED[n])
    nodes, roads = plan.finish(rng, {f"r{k}": "none" for k in range(len(entries))})
    return nodes, roads, f"{nx}x{ny} grid with a {ring_lanes}-lane roundabout of radius {radius:.0f} m"


def _curved(rng: np.random.Generator) -> tuple[list[NodeSpec], list[RoadSpec], str]:
    nx, ny = int(rng.integers(3, 6)), int(rng.integers(3, 5))
    xs, ys = _blocks(rng, nx, 150.0, 230.0), _blocks(rng, ny, 150.0, 230.0)
    lanes = _street_lanes(rng, nx, ny, (1, 2, 3), (0.5, 0.35, 0.15))
    edges, table, plan = _street_grid(rng, nx, ny, xs, ys, lanes, (6.0, 15.0))
    for a, b in edges:
        na, nb = f"n{a[0]}_{a[1]}", f"n{b[0]}_{b[1]}"
        n = table[(a, b)]
        m = int(np.clip(_dist(plan, na, nb) // 60.0, 1, 3))
        amp = float(rng.uniform(10.0, 25.0) * rng.choice([-1.0, 1.0]))
        bends = [((k + 1) / (m + 1), amp * math.sin(math.pi * (k + 1) / (m + 1))) for k in range(m)]
        plan.road(na, nb, n, n, URBAN_SPEED[n], bends=bends, bend_radius=14.0)
    nodes, roads = plan.finish(rng, soften=True)
    return nodes, roads, f"{nx}x{ny} distorted grid of curved roads"


_BUILDERS: dict[str, Callable[[np.random.Generator], tuple[list[NodeSpec], list[RoadSpec], str]]] = {
    "grid": _grid,
    "ring": _ring,
    "oneway": _oneway,
    "roundabout": _roundabout,
    "curved": _curved,
}
