"""Turn a :class:`~tt_envs.towns.spec.TownSpec` into a highway-env ``RoadNetwork`` plus its layout.

Geometry, for right-hand traffic in the world frame of :mod:`tt_envs.constants` (y is to the right of x):

* A road a→b is a set of ``StraightLane`` s; lane 0 is the leftmost (next to the centre line), lane k
  lies ``(k + 0.5) · lane_width`` to the right of the road's centre line (a one-way road's lanes are
  centred on the line between its nodes instead). Lanes stop ``box_radius`` short of each node; that
  end is the stop line.
* Inside a junction every legal movement gets a connector lane from the end of an incoming lane to
  the start of an outgoing lane: straight lanes k→k, right turns from the rightmost lane, left turns
  from the leftmost lane, no U-turns. Turns are cubic Bézier curves sampled at 1 m and stored as
  highway-env ``PolyLaneFixedWidth``; straight movements are ``StraightLane``.
* Each junction arm has a crosswalk just inside the junction box and two sidewalk corner points;
  sidewalks run along both sides of every road, forming the pedestrian graph.

highway-env names road nodes; ours are ``"{a}>{b}:s"`` / ``"{a}>{b}:e"`` for the start and end of the
directed road a→b, so a connector is the lane ``("{a}>{b}:e", "{b}>{c}:s", i)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from highway_env.road.lane import LineType, PolyLaneFixedWidth, StraightLane
from highway_env.road.road import RoadNetwork

from tt_envs.constants import RoadOption
from tt_envs.towns.spec import CROSSWALK_WIDTH_M, TownSpec

LaneIndex = tuple[str, str, int]

#: Length of the stop-sign trigger area before the stop line (m), like CARLA's trigger volumes.
STOP_TRIGGER_LENGTH_M = 6.0
#: Clearance kept between the junction box and the outer edge of the crossing roads (m).
JUNCTION_MARGIN_M = 1.0
#: Maximum lateral acceleration used to derive connector speed limits (m/s²).
TURN_LATERAL_ACCEL = 2.5
#: Building setback from the sidewalk's outer edge (m), depth range and spacing along a road.
BUILDING_SETBACK_M = 2.0
BUILDING_DEPTH_M = (8.0, 16.0)
BUILDING_LENGTH_M = (12.0, 30.0)
POLE_SPACING_M = 30.0
POLE_SIZE_M = 0.4


@dataclass
class Approach:
    """One incoming road at a junction: its lanes, stop line and signal group."""

    id: int
    junction: int
    road: tuple[str, str]
    lanes: list[LaneIndex]
    stop_line: np.ndarray  # (2, 2) world segment across all incoming lanes at their ends
    direction: np.ndarray  # (2,) unit heading of traffic entering the junction
    group: int  # signal phase group (0/1); -1 for unsignalized
    trigger_area: np.ndarray  # (4, 2) polygon of the stop-sign trigger area before the stop line
    priority: bool = False  # arrives on a priority road (RoadSpec.priority)


@dataclass
class Junction:
    id: int
    name: str
    center: np.ndarray
    radius: float
    control: str  # "signal" | "stop" | "none"
    approaches: list[int]
    polygon: np.ndarray  # (P, 2) junction area


@dataclass
class Crosswalk:
    """A zebra crossing on one junction arm, walked between sidewalk nodes ``a`` and ``b``."""

    polygon: np.ndarray  # (4, 2)
    a: int
    b: int
    junction: int
    approach: int  # approach on the same arm (its signal group decides the walk phase); -1 if none


@dataclass
class TownLayout:
    """Everything beside the lanes that the simulator needs, in world coordinates."""

    name: str
    description: str
    lane_kind: dict[LaneIndex, str]  # "road" | "connector"
    lane_junction: dict[LaneIndex, int]
    lane_movement: dict[LaneIndex, int]  # RoadOption of the lane
    lane_road: dict[LaneIndex, tuple[str, str]]  # directed road (a, b) for road lanes
    lane_approach: dict[LaneIndex, int]  # approach id entered by a connector
    junctions: list[Junction]
    approaches: list[Approach]
    crosswalks: list[Crosswalk]
    sidewalk_nodes: np.ndarray  # (Q, 2)
    sidewalk_edges: np.ndarray  # (E, 2) int node pairs (crosswalk edges included, flagged below)
    sidewalk_edge_crosswalk: np.ndarray  # (E,) int crosswalk id or -1
    sidewalk_polygons: list[np.ndarray]
    buildings: np.ndarray  # (B, 5) boxes [x, y, yaw, length, width]
    poles: np.ndarray  # (P, 5)
    signal_timing: tuple[float, float, float] = (15.0, 3.0, 2.0)
    signal_offsets: np.ndarray = field(default_factory=lambda: np.zeros(0))  # per junction (s)
    node_radius: dict[str, float] = field(default_factory=dict)  # junction box / bend arc radius per node (m)
    generator: str = ""  # the generator version of a generated town (tt_envs.towns.generator), "" for presets


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _right(d: np.ndarray) -> np.ndarray:
    """The unit vector to the right of heading ``d`` in the y-right world frame."""
    return np.array([-d[1], d[0]])


def _bezier(p0, t0, p3, t1, step: float = 1.0) -> np.ndarray:
    """Cubic Bézier from p0 (tangent t0) to p3 (tangent t1), resampled to ``step`` metres."""
    chord = float(np.linalg.norm(p3 - p0))
    cos_turn = float(np.clip(np.dot(t0, t1), -1.0, 1.0))
    turn = math.acos(cos_turn)
    # control length of a circular arc of that turn spanning the chord
    k = chord * (4.0 / 3.0) * math.tan(turn / 4.0) / max(2.0 * math.sin(turn / 2.0), 1e-6) if turn > 1e-3 else chord / 3.0
    p1, p2 = p0 + t0 * k, p3 - t1 * k
    u = np.linspace(0.0, 1.0, 200)[:, None]
    pts = (1 - u) ** 3 * p0 + 3 * (1 - u) ** 2 * u * p1 + 3 * (1 - u) * u**2 * p2 + u**3 * p3
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    n = max(int(math.ceil(s[-1] / step)), 2)
    si = np.linspace(0.0, s[-1], n + 1)
    return np.stack([np.interp(si, s, pts[:, 0]), np.interp(si, s, pts[:, 1])], axis=1)


def min_radius(pts: np.ndarray) -> float:
    h = np.unwrap(np.arctan2(np.diff(pts[:, 1]), np.diff(pts[:, 0])))
    ds = np.linalg.norm(np.diff(pts, axis=0), axis=1)[:-1]
    curv = np.abs(np.diff(h)) / np.maximum(ds, 1e-6)
    return float(1.0 / max(curv.max(initial=0.0), 1e-6))


def _movement(d_in: np.ndarray, d_out: np.ndarray) -> int | None:
    """RoadOption of turning from heading d_in to d_out (None for U-turns)."""
    turn = math.atan2(d_in[0] * d_out[1] - d_in[1] * d_out[0], float(np.dot(d_in, d_out)))
    if abs(turn) < math.radians(30):
        return int(RoadOption.STRAIGHT)
    if abs(turn) > math.radians(150):
        return None
    return int(RoadOption.RIGHT) if turn > 0 else int(RoadOption.LEFT)


def _lane_pairs(lanes_in: int, moves: dict[int, tuple[int, int]]) -> dict[int, list[tuple[int, int]]]:
    """Incoming → outgoing lane pairs per exit arm: straight k→k, right turns from the rightmost
    lane, left turns from the leftmost; an incoming lane left with no movement (e.g. the middle
    lane of a T junction's stem) becomes an extra turn lane (double left / double right), so every
    lane has somewhere to go."""
    pairs: dict[int, list[tuple[int, int]]] = {}
    for bi, (move, lanes_out) in moves.items():
        if move in (RoadOption.STRAIGHT, RoadOption.LANEFOLLOW):
            pairs[bi] = [(k, k) for k in range(min(lanes_in, lanes_out))]
        elif move == RoadOption.RIGHT:
            pairs[bi] = [(lanes_in - 1, lanes_out - 1)]
        else:
            pairs[bi] = [(0, 0)]
    covered = {ki for ps in pairs.values() for ki, _ in ps}
    for ki in range(lanes_in):
        if ki in covered:
            continue
        want = RoadOption.LEFT if ki < lanes_in / 2 else RoadOption.RIGHT
        options = [bi for bi, (m, _) in moves.items() if m == want] or [bi for bi, (m, _) in moves.items() if m in (RoadOption.LEFT, RoadOption.RIGHT)]
        if not options:
            continue
        bi = options[0]
        move, lanes_out = moves[bi]
        ko = min(ki, lanes_out - 1) if move == RoadOption.LEFT else max(lanes_out - (lanes_in - ki), 0)
        pairs[bi].append((ki, ko))
    return pairs


def build_town(spec: TownSpec) -> tuple[RoadNetwork, TownLayout]:
    """Build the highway-env road network and the layout of a town (deterministic): the road lanes,
    then node by node its approaches, connectors and sidewalk corners, then the sidewalks along the
    roads, the static scenery and the signal offsets (this order is the town's identity: a generated
    town's digest depends on it)."""
    spec.validate()
    b = _TownBuilder(spec)
    for r in spec.roads:
        two_way = r.lanes_ab > 0 and r.lanes_ba > 0
        if r.lanes_ab:
            b.add_road_lanes(r.a, r.b, r.lanes_ab, two_way, r.speed_limit)
        if r.lanes_ba:
            b.add_road_lanes(r.b, r.a, r.lanes_ba, two_way, r.speed_limit)
    for n in spec.nodes:
        b.add_node(n)
    for r in spec.roads:
        if r.sidewalks:
            b.add_road_sidewalks(r)
    return b.net, b.layout()


#: one arm of a node: (neighbour, lanes out of the node towards it, lanes in from it, the road)
_Arm = tuple[str, int, int, object]


class _TownBuilder:
    """The accumulators of :func:`build_town`: the road network and every layout table, filled by one
    method per step (lanes of a road, a node, the sidewalks of a road)."""

    def __init__(self, spec: TownSpec) -> None:
        self.spec, self.w, self.sw = spec, spec.lane_width, spec.sidewalk_width
        self.pos = {n.name: np.array([n.x, n.y], dtype=float) for n in spec.nodes}
        self.arms: dict[str, list[_Arm]] = {n.name: [] for n in spec.nodes}
        for r in spec.roads:
            self.arms[r.a].append((r.b, r.lanes_ab, r.lanes_ba, r))
            self.arms[r.b].append((r.a, r.lanes_ba, r.lanes_ab, r))
        # junction box radius: clears the widest crossing road plus a crosswalk
        self.radius: dict[str, float] = {}
        for n in spec.nodes:
            hw = max(self.half_width(a[3]) for a in self.arms[n.name])
            if len(self.arms[n.name]) == 2:
                self.radius[n.name] = max(n.bend_radius, hw + 2.0)
            else:
                self.radius[n.name] = hw + self.sw + JUNCTION_MARGIN_M + CROSSWALK_WIDTH_M
        self.net = RoadNetwork()
        self.lane_kind: dict[LaneIndex, str] = {}
        self.lane_junction: dict[LaneIndex, int] = {}
        self.lane_movement: dict[LaneIndex, int] = {}
        self.lane_road: dict[LaneIndex, tuple[str, str]] = {}
        self.lane_approach: dict[LaneIndex, int] = {}
        self.junctions: list[Junction] = []
        self.approaches: list[Approach] = []
        self.crosswalks: list[Crosswalk] = []
        self.sw_nodes: list[np.ndarray] = []
        self.sw_edges: list[tuple[int, int]] = []
        self.sw_edge_cw: list[int] = []
        self.sw_side_node: dict[tuple[str, str, str], int] = {}  # (node, neighbour, "L"/"R") -> sidewalk node
        self.sidewalk_polys: list[np.ndarray] = []

    def half_width(self, road) -> float:
        return (road.lanes_ab + road.lanes_ba) * self.w / 2.0

    # --- road lanes ---------------------------------------------------------------------------
    def add_road_lanes(self, a: str, b: str, n_lanes: int, two_way: bool, speed: float) -> None:
        """The ``n_lanes`` straight lanes of the directed road a→b, each stopping at the junction boxes."""
        w, pos, radius = self.w, self.pos, self.radius
        d = _unit(pos[b] - pos[a])
        rt = _right(d)
        p0 = pos[a] + d * radius[a]
        p1 = pos[b] - d * radius[b]
        base = 0.0 if two_way else -n_lanes * w / 2.0  # a one-way road is centred on its node line
        for k in range(n_lanes):
            off = base + (k + 0.5) * w
            left = LineType.CONTINUOUS if (k == 0 and two_way) else (LineType.CONTINUOUS_LINE if k == 0 else LineType.STRIPED)
            right = LineType.CONTINUOUS_LINE if k == n_lanes - 1 else LineType.NONE
            lane = StraightLane(p0 + rt * off, p1 + rt * off, width=w, line_types=(left, right), speed_limit=speed)
            idx = (f"{a}>{b}:s", f"{a}>{b}:e", k)
            self.net.add_lane(idx[0], idx[1], lane)
            self.lane_kind[idx] = "road"
            self.lane_junction[idx] = -1
            self.lane_movement[idx] = int(RoadOption.LANEFOLLOW)
            self.lane_road[idx] = (a, b)

    # --- a node: junction, approaches, connectors, crosswalks, sidewalk corners ----------------
    def add_node(self, n) -> None:
        name = n.name
        c = self.pos[name]
        is_junction = len(self.arms[name]) >= 3
        control = n.control if is_junction else "none"
        jid = len(self.junctions)
        # sort arms clockwise by their heading away from the node
        arm_list = sorted(self.arms[name], key=lambda a: math.atan2(*(self.pos[a[0]] - c)[::-1]))
        dirs = [_unit(self.pos[a[0]] - c) for a in arm_list]
        app_ids = self._add_approaches(name, arm_list, dirs, control, jid) if is_junction else []
        self._add_connectors(name, arm_list, dirs, app_ids, is_junction, jid)
        self._add_sidewalk_corners(name, arm_list, dirs, app_ids, is_junction, jid)
        if is_junction:
            ring = np.linspace(0, 2 * math.pi, 16, endpoint=False)
            r_box = self.radius[name]
            poly = c + r_box * np.stack([np.cos(ring), np.sin(ring)], axis=1)
            self.junctions.append(Junction(jid, name, c.copy(), r_box, control, app_ids, poly))

    def _add_approaches(self, name: str, arm_list: list[_Arm], dirs: list[np.ndarray], control: str, jid: int) -> list[int]:
        """One :class:`Approach` per incoming arm of junction ``name`` (stop line, stop trigger, phase
        group: arms roughly collinear with the first arm share group 0); their ids."""
        w, c, r_box = self.w, self.pos[name], self.radius[name]
        groups = [0 if abs(float(np.dot(d, dirs[0]))) > math.cos(math.radians(45)) else 1 for d in dirs]
        app_ids: list[int] = []
        for ai, (nb, _lo, lanes_in, road) in enumerate(arm_list):
            if lanes_in == 0:
                continue
            d_in = -dirs[ai]  # traffic enters the junction heading towards c
            rt = _right(d_in)
            end = c - d_in * r_box
            a_lanes = [(f"{nb}>{name}:s", f"{nb}>{name}:e", k) for k in range(lanes_in)]
            base = 0.0 if (road.lanes_ab and road.lanes_ba) else -lanes_in * w / 2.0
            end = end + rt * base
            stop_line = np.stack([end, end + rt * (lanes_in * w)])
            back = end - d_in * STOP_TRIGGER_LENGTH_M
            trigger = np.stack([end, end + rt * lanes_in * w, back + rt * lanes_in * w, back])
            aid = len(self.approaches)
            self.approaches.append(
                Approach(aid, jid, (nb, name), a_lanes, stop_line, d_in, groups[ai] if control == "signal" else -1, trigger,
                         bool(road.priority))
            )
            app_ids.append(aid)
        return app_ids

    def _add_connectors(self, name: str, arm_list: list[_Arm], dirs: list[np.ndarray], app_ids: list[int],
                        is_junction: bool, jid: int) -> None:
        """A connector lane for every legal movement through node ``name`` (straight lanes, Bézier turns
        with a speed limit from :data:`TURN_LATERAL_ACCEL`)."""
        net, w = self.net, self.w
        for ai, (nb_in, _lo, lanes_in, road_in) in enumerate(arm_list):
            if lanes_in == 0:
                continue
            d_in = -dirs[ai]
            aid = next((a for a in app_ids if self.approaches[a].road == (nb_in, name)), -1)
            moves: dict[int, tuple[int, int]] = {}
            for bi, (_nb_out, lanes_out, _li, _road_out) in enumerate(arm_list):
                if bi == ai or lanes_out == 0:
                    continue
                move = _movement(d_in, dirs[bi])
                if move is not None:
                    moves[bi] = (int(RoadOption.LANEFOLLOW) if not is_junction else move, lanes_out)
            for bi, pairs in _lane_pairs(lanes_in, moves).items():
                nb_out, _lo2, _li2, road_out = arm_list[bi]
                d_out = dirs[bi]
                move = moves[bi][0]
                speed = min(road_in.speed_limit, road_out.speed_limit)
                for ki, ko in pairs:
                    src = net.get_lane((f"{nb_in}>{name}:s", f"{nb_in}>{name}:e", ki))
                    dst = net.get_lane((f"{name}>{nb_out}:s", f"{name}>{nb_out}:e", ko))
                    p0 = src.position(src.length, 0.0)
                    p3 = dst.position(0.0, 0.0)
                    frm, to = f"{nb_in}>{name}:e", f"{name}>{nb_out}:s"
                    nones = (LineType.NONE, LineType.NONE)
                    if move == RoadOption.STRAIGHT or abs(float(np.dot(d_in, d_out))) > 0.999:
                        lane = StraightLane(p0, p3, width=w, line_types=nones, speed_limit=speed)
                    else:
                        pts = _bezier(p0, d_in, p3, d_out)
                        lane_speed = min(speed, math.sqrt(TURN_LATERAL_ACCEL * min_radius(pts)))
                        lane = PolyLaneFixedWidth([tuple(p) for p in pts], width=w, line_types=nones, speed_limit=lane_speed)
                    k_idx = len(net.graph.get(frm, {}).get(to, []))
                    net.add_lane(frm, to, lane)
                    idx = (frm, to, k_idx)
                    self.lane_kind[idx] = "connector"
                    self.lane_junction[idx] = jid if is_junction else -1
                    self.lane_movement[idx] = int(move)
                    if aid >= 0:
                        self.lane_approach[idx] = aid

    def _add_sidewalk_corners(self, name: str, arm_list: list[_Arm], dirs: list[np.ndarray], app_ids: list[int],
                              is_junction: bool, jid: int) -> None:
        """Two sidewalk nodes per arm at the crosswalk centre line, the crosswalk across each arm of a
        junction, and the corner edges (the right side of an arm meets the left side of the next arm
        clockwise)."""
        c, r_box = self.pos[name], self.radius[name]
        r_cw = r_box - CROSSWALK_WIDTH_M / 2.0 if is_junction else r_box
        nodes = self.sw_side_node
        for ai, (nb, _lo, _li, road) in enumerate(arm_list):
            if not road.sidewalks:
                continue
            d = dirs[ai]
            rt = _right(d)
            off = self.half_width(road) + self.sw / 2.0
            for side, sgn in (("R", 1.0), ("L", -1.0)):
                nodes[(name, nb, side)] = len(self.sw_nodes)
                self.sw_nodes.append(c + d * r_cw + rt * sgn * off)
            if is_junction:
                a_id, b_id = nodes[(name, nb, "L")], nodes[(name, nb, "R")]
                hw = self.half_width(road)
                p_in, p_out = c + d * (r_box - CROSSWALK_WIDTH_M), c + d * r_box
                poly = np.stack([p_in - rt * hw, p_out - rt * hw, p_out + rt * hw, p_in + rt * hw])
                app_on_arm = next((a for a in app_ids if self.approaches[a].road == (nb, name)), -1)
                self.crosswalks.append(Crosswalk(poly, a_id, b_id, jid, app_on_arm))
                self.sw_edges.append((a_id, b_id))
                self.sw_edge_cw.append(len(self.crosswalks) - 1)
        for ai in range(len(arm_list)):
            bi = (ai + 1) % len(arm_list)
            ka, kb = (name, arm_list[ai][0], "R"), (name, arm_list[bi][0], "L")
            if ka in nodes and kb in nodes and len(arm_list) > 1:
                self.sw_edges.append((nodes[ka], nodes[kb]))
                self.sw_edge_cw.append(-1)

    # --- sidewalks along a road -----------------------------------------------------------------
    def add_road_sidewalks(self, r) -> None:
        """The two sidewalk edges of road ``r`` (the right side of a→b at a joins the left side of b→a
        at b) and their polygons."""
        for side_a, side_b in (("R", "L"), ("L", "R")):
            ka, kb = (r.a, r.b, side_a), (r.b, r.a, side_b)
            self.sw_edges.append((self.sw_side_node[ka], self.sw_side_node[kb]))
            self.sw_edge_cw.append(-1)
        pos, radius = self.pos, self.radius
        d = _unit(pos[r.b] - pos[r.a])
        rt = _right(d)
        hw = self.half_width(r)
        for sgn in (1.0, -1.0):
            p0, p1 = pos[r.a] + d * radius[r.a], pos[r.b] - d * radius[r.b]
            inner, outer = hw, hw + self.sw
            self.sidewalk_polys.append(np.stack([p0 + rt * sgn * inner, p1 + rt * sgn * inner, p1 + rt * sgn * outer,
                                                 p0 + rt * sgn * outer]))

    # --- the layout -----------------------------------------------------------------------------
    def layout(self) -> TownLayout:
        """The :class:`TownLayout` of what was built, with the static scenery and signal offsets drawn
        from the spec's seed."""
        spec = self.spec
        rng = np.random.default_rng(spec.seed)
        buildings, poles = _place_static(spec, self.pos, self.radius, self.half_width, rng)
        g, y, ar = spec.signal_timing
        offsets = rng.uniform(0.0, 2 * (g + y + ar), size=len(self.junctions))
        return TownLayout(
            name=spec.name,
            description=spec.description,
            lane_kind=self.lane_kind,
            lane_junction=self.lane_junction,
            lane_movement=self.lane_movement,
            lane_road=self.lane_road,
            lane_approach=self.lane_approach,
            junctions=self.junctions,
            approaches=self.approaches,
            crosswalks=self.crosswalks,
            sidewalk_nodes=np.array(self.sw_nodes, dtype=float).reshape(-1, 2),
            sidewalk_edges=np.array(self.sw_edges, dtype=np.int64).reshape(-1, 2),
            sidewalk_edge_crosswalk=np.array(self.sw_edge_cw, dtype=np.int64),
            sidewalk_polygons=self.sidewalk_polys,
            buildings=buildings,
            poles=poles,
            signal_timing=spec.signal_timing,
            signal_offsets=offsets,
            node_radius=dict(self.radius),
            generator=str(spec.extra.get("generator", "")),
        )


def _place_static(spec: TownSpec, pos, radius, half_width, rng: np.random.Generator):
    """Buildings set back behind the sidewalks and street-lamp poles on the sidewalks' outer edge.

    Candidates that come within 3 m of any road or sidewalk are dropped, so the layout never blocks
    a lane whatever the town's shape.
    """
    sw = spec.sidewalk_width
    cand_b: list[list[float]] = []
    cand_p: list[list[float]] = []
    for r in spec.roads:
        a, b = pos[r.a], pos[r.b]
        d = _unit(b - a)
        rt = _right(d)
        yaw = math.atan2(d[1], d[0])
        hw = half_width(r)
        length = float(np.linalg.norm(b - a))
        s0, s1 = radius[r.a] + sw + 4.0, length - radius[r.b] - sw - 4.0
        for sgn in (1.0, -1.0):
            s = s0
            while s < s1:
                blen = rng.uniform(*BUILDING_LENGTH_M)
                depth = rng.uniform(*BUILDING_DEPTH_M)
                if s + blen > s1:
                    break
                lat = hw + sw + BUILDING_SETBACK_M + depth / 2.0
                cen = a + d * (s + blen / 2.0) + rt * sgn * lat
                cand_b.append([cen[0], cen[1], yaw, blen, depth])
                s += blen + rng.uniform(3.0, 10.0)
            s = radius[r.a] + 6.0
            while s < length - radius[r.b] - 6.0:
                cen = a + d * s + rt * sgn * (hw + sw - 0.4)
                cand_p.append([cen[0], cen[1], yaw, POLE_SIZE_M, POLE_SIZE_M])
                s += POLE_SPACING_M
    # keep-out: every road segment and junction disc, inflated by the sidewalk + clearance
    segs_a, segs_b, segs_r = [], [], []
    for r in spec.roads:
        segs_a.append(pos[r.a])
        segs_b.append(pos[r.b])
        segs_r.append(half_width(r) + sw)
    segs_a, segs_b, segs_r = np.array(segs_a), np.array(segs_b), np.array(segs_r)

    def clear(boxes: list[list[float]], margin: float) -> np.ndarray:
        if not boxes:
            return np.zeros((0, 5))
        bx = np.array(boxes, dtype=float)
        # distance from each box corner and centre to each road centre segment
        c, s_ = np.cos(bx[:, 2]), np.sin(bx[:, 2])
        hl, hw_ = bx[:, 3] / 2, bx[:, 4] / 2
        pts = [bx[:, :2]]
        for sl, sw_ in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            pts.append(bx[:, :2] + np.stack([c * sl * hl - s_ * sw_ * hw_, s_ * sl * hl + c * sw_ * hw_], 1))
        ok = np.ones(len(bx), dtype=bool)
        ab = segs_b - segs_a
        ab2 = np.maximum((ab**2).sum(1), 1e-9)
        for p in pts:
            t = np.clip(((p[:, None, :] - segs_a[None]) * ab[None]).sum(2) / ab2[None], 0, 1)
            proj = segs_a[None] + t[..., None] * ab[None]
            dist = np.linalg.norm(p[:, None, :] - proj, axis=2)
            ok &= (dist >= segs_r[None] + margin).all(1)
        nodes = np.array(list(pos.values()))
        rad = np.array([radius[k] for k in pos])
        dn = np.linalg.norm(bx[:, None, :2] - nodes[None], axis=2)
        ok &= (dn >= rad[None] + sw + margin + np.hypot(hl, hw_)[:, None]).all(1)
        return bx[ok]

    return clear(cand_b, 1.5), clear(cand_p, -sw + 0.05)
