"""Routes on a :class:`~tt_envs.towns.compiled.CompiledMap`: lane-graph planning, the 1 m dense route,
the ≤ 50 m global plan and the TCP/ThinkTwice target-point planner (SPEC §2).

Planning graph. Nodes are lanes; a node's cost means "arrived at the *end* of that lane". A successor
edge ``a -> b`` costs ``length(b)``; a lane-change edge to the same-direction neighbour costs
:data:`LANE_CHANGE_COST_M` and means "changed lanes somewhere along this road". Lane changes exist
between road lanes only, never on connectors or inside junctions, and only where the lane is at least
:data:`LANE_CHANGE_MIN_M` long. A leg between two snapped keypoints is one Dijkstra search (``heapq``,
with early exit) from a virtual source to a virtual target:

* source: the start lane and its neighbours on the same road, at cost ``rest of the lane + changes``
  (changes there happen between the keypoint and the lane end, so they need room for themselves);
* target: reached from any predecessor of the target lane or of its neighbours (the changes then
  happen between the road start and the keypoint), or straight from the source when both keypoints
  lie on the same road and the target is ahead.

highway-env's own ``RoadNetwork.shortest_path`` is not used: it enumerates paths and is exponential on
graphs with cycles. The graph is built once per map and cached (a ``WeakKeyDictionary`` on the map).

Densification. The lane path becomes pieces: along-lane stretches (interpolated with
``CompiledMap.position``) and lane changes, a smoothstep blend between the two parallel lanes over
:data:`LANE_CHANGE_LENGTH_M` (less when the road offers less), after a lead-in of up to
:data:`LANE_CHANGE_LEAD_IN_M`. The polyline is resampled by arc length to equally spaced points no more
than ``DENSE_ROUTE_SPACING_M`` (1 m) apart. Labels: connector points carry the connector's movement
(LEFT / RIGHT / STRAIGHT; LANEFOLLOW on bends), lane-change points CHANGELANELEFT / CHANGELANERIGHT,
all others LANEFOLLOW. During a change a point's lane is the lane it is nearer to.

The lane graph is built once per map and cached, so planning a route is a shortest-path search plus a
resampling; ``perf/bench_route.py`` times both.
"""

from __future__ import annotations

import heapq
import math
import weakref
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from tt_envs.constants import (
    COMMAND_PLANNER,
    DENSE_ROUTE_SPACING_M,
    GLOBAL_PLAN_MAX_SPACING_M,
    GNSS_REF_LAT,
    GNSS_REF_LON,
    TARGET_POINT_PLANNER,
    RoadOption,
)
from tt_envs.geometry import world_to_ego
from tt_envs.sensors.measurements import location_to_gnss
from tt_envs.towns.compiled import CompiledMap

try:  # the map's own tolerance for "a lane starts where another ends"
    from tt_envs.towns.compiled import SUCCESSOR_TOLERANCE_M
except ImportError:  # pragma: no cover
    SUCCESSOR_TOLERANCE_M = 0.5

__all__ = [
    "LANE_CHANGE_COST_M",
    "LANE_CHANGE_LENGTH_M",
    "LANE_CHANGE_MIN_M",
    "LANE_CHANGE_LEAD_IN_M",
    "DenseRoute",
    "plan_route",
    "random_route",
    "route_keypoint_indices",
    "route_keypoints",
    "global_plan",
    "global_plan_gnss",
    "carla_gps_plan",
    "RoutePlanner",
    "ego_frame_target",
]

#: Planning cost of one lane change (m of extra driving it is worth): lanes are changed only when needed.
LANE_CHANGE_COST_M = 20.0
#: Length of the lateral transition of one lane change (m), shortened to what the road offers.
LANE_CHANGE_LENGTH_M = 15.0
#: A lane change needs at least this much road (m); shorter lanes offer none.
LANE_CHANGE_MIN_M = 5.0
#: Straight driving kept before a lane change when the road has room for it (m).
LANE_CHANGE_LEAD_IN_M = 10.0
#: Sampling step of the fine polyline across a lane change (m), before resampling.
_LC_STEP_M = 0.5
#: Snapped keypoints farther than this from every lane are an error (m).
MAX_SNAP_DISTANCE_M = 15.0
#: How far into the exit road a junction-exit keypoint is placed (m), clear of the connectors' ends.
KEYPOINT_EXIT_OFFSET_M = 2.0

_SUCC, _LEFT, _RIGHT = 0, 1, 2
_LC_OPTIONS = (int(RoadOption.CHANGELANELEFT), int(RoadOption.CHANGELANERIGHT))
_TURN_OPTIONS = (int(RoadOption.LEFT), int(RoadOption.RIGHT), int(RoadOption.STRAIGHT))

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


# --------------------------------------------------------------------------------------------------
# The dense route
# --------------------------------------------------------------------------------------------------
@dataclass
class DenseRoute:
    """A route densified at ≤ 1 m: world points with their heading, RoadOption and lane."""

    xy: FloatArray  # (N, 2) world metres
    yaw: FloatArray  # (N,) rad, heading of the route polyline at each point
    option: IntArray  # (N,) RoadOption value per point
    lane: IntArray  # (N,) lane id (during a lane change: the nearer lane)
    s_along: FloatArray  # (N,) cumulative distance from the first point (m)
    #: (K,) dense index of each planning keypoint (first 0, last N - 1)
    keypoint_index: IntArray = field(default_factory=lambda: np.zeros(0, np.int64))

    @property
    def length(self) -> float:
        return float(self.s_along[-1]) if len(self.s_along) else 0.0

    def __len__(self) -> int:
        return len(self.xy)

    def _clip(self, index: int) -> int:
        return min(max(int(index), 0), len(self.xy) - 1)

    def offset(self, index: int, xy: ArrayLike, yaw: float) -> tuple[float, float]:
        """A pose's lateral offset (m, right > 0 as in :func:`world_to_ego`) from route point ``index``
        (clipped to the route) and its heading error (rad, in [-pi, pi]) against that point's heading.

        One definition for every consumer of "how far off its route is the ego": Roach's reward and
        deviation terminal, the autopilot's off-route corridor and the diagnose stall reports.
        """
        i = self._clip(index)
        lat = float(world_to_ego(np.asarray(xy, np.float64), self.xy[i], float(self.yaw[i]))[1])
        return lat, math.remainder(float(yaw) - float(self.yaw[i]), 2.0 * math.pi)

    def along(self, index: int, xy: ArrayLike) -> float:
        """A point's distance along the route (m): route point ``index`` (clipped to the route) plus the
        point's offset along that point's heading. The along-route twin of :meth:`offset`."""
        i = self._clip(index)
        x, y = (float(v) for v in np.asarray(xy, np.float64))
        yaw = float(self.yaw[i])
        return float(self.s_along[i] + (x - self.xy[i, 0]) * math.cos(yaw) + (y - self.xy[i, 1]) * math.sin(yaw))


# --------------------------------------------------------------------------------------------------
# Lane graph (cached per map)
# --------------------------------------------------------------------------------------------------
@dataclass
class _LaneGraph:
    adj: list[list[tuple[int, int]]]  # lane -> [(neighbour node, edge kind)]
    length: list[float]
    succ: list[list[int]]  # drivable successors (start where the lane ends)
    pred: list[list[int]]
    left: list[int]
    right: list[int]
    can_change: list[bool]


_GRAPHS: weakref.WeakKeyDictionary[CompiledMap, _LaneGraph] = weakref.WeakKeyDictionary()


def _graph(cmap: CompiledMap) -> _LaneGraph:
    g = _GRAPHS.get(cmap)
    if g is not None:
        return g
    L = cmap.num_lanes
    length = [float(x) for x in cmap.lane_length]
    conn = cmap.lane_is_connector
    junc = cmap.lane_junction
    can_change = [bool(not conn[k] and junc[k] < 0 and length[k] >= LANE_CHANGE_MIN_M) for k in range(L)]

    def ok(k: int, n: int) -> bool:
        return n >= 0 and can_change[k] and can_change[n]

    left = [int(n) if ok(k, int(n)) else -1 for k, n in enumerate(cmap.left_neighbor)]
    right = [int(n) if ok(k, int(n)) else -1 for k, n in enumerate(cmap.right_neighbor)]
    # CompiledMap falls back to the nearest lane start when no lane starts where a lane ends (e.g.
    # the middle lane of a three-lane road at a T junction); such a hop sideways is no route
    first = cmap.pts[cmap.lane_start]
    last = cmap.pts[cmap.lane_start + cmap.lane_count - 1]
    succ: list[list[int]] = []
    for k in range(L):
        nxt = cmap.successors(k)
        gap = np.hypot(*(first[nxt] - last[k]).T) if len(nxt) else np.zeros(0)
        succ.append([int(j) for j, d in zip(nxt, gap) if d <= SUCCESSOR_TOLERANCE_M])
    pred: list[list[int]] = [[] for _ in range(L)]
    for k, s in enumerate(succ):
        for j in s:
            pred[j].append(k)
    adj: list[list[tuple[int, int]]] = []
    for k in range(L):
        edges = [(j, _SUCC) for j in succ[k]]
        if left[k] >= 0:
            edges.append((left[k], _LEFT))
        if right[k] >= 0:
            edges.append((right[k], _RIGHT))
        adj.append(edges)
    g = _LaneGraph(adj, length, succ, pred, left, right, can_change)
    _GRAPHS[cmap] = g
    return g


def _road_group(g: _LaneGraph, lane: int) -> list[tuple[int, list[int], int]]:
    """Lanes reachable from ``lane`` by changes on its road: (lane, chain from ``lane``, change kind)."""
    out = [(lane, [lane], _SUCC)]
    for side, kind in ((g.left, _LEFT), (g.right, _RIGHT)):
        chain = [lane]
        while side[chain[-1]] >= 0 and side[chain[-1]] not in chain:
            chain.append(side[chain[-1]])
            out.append((chain[-1], list(chain), kind))
    return out


@dataclass
class _Snap:
    lane: int
    s: float
    xy: FloatArray


def _snap(cmap: CompiledMap, xy: FloatArray, yaw: FloatArray | None, max_distance: float) -> list[_Snap]:
    g = _graph(cmap)
    proj = cmap.project(xy, yaw)
    out = []
    tol = 0.05
    for k in range(len(xy)):
        lane, s = int(proj.lane[k]), float(proj.s[k])
        if proj.distance[k] > max_distance:
            raise ValueError(
                f"plan_route: keypoint {k} at ({xy[k, 0]:.2f}, {xy[k, 1]:.2f}) is {proj.distance[k]:.1f} m from the "
                f"nearest lane (more than {max_distance:.1f} m)"
            )
        # a point shared by a connector's end and a road lane's start belongs to the road lane
        if cmap.lane_is_connector[lane]:
            succ, pred = g.succ[lane], g.pred[lane]
            if s >= cmap.lane_length[lane] - tol and len(succ) == 1:
                lane, s = succ[0], 0.0
            elif s <= tol and len(pred) == 1:
                lane, s = pred[0], float(cmap.lane_length[pred[0]])
        s = float(np.clip(s, 0.0, cmap.lane_length[lane]))
        out.append(_Snap(lane, s, xy[k]))
    return out


# --------------------------------------------------------------------------------------------------
# Search
# --------------------------------------------------------------------------------------------------
@dataclass
class _Run:
    """Lanes of one road joined by lane changes, driven over the lane fractions [u0, u1]."""

    lanes: list[int]
    kinds: list[int]  # change kind into lanes[i] (kinds[0] unused)
    u0: float
    u1: float


def _dijkstra(
    g: _LaneGraph,
    sources: dict[int, float],
    target_entry: dict[int, float] | None,
    direct: float,
    lc_cost: float,
) -> tuple[list[float], list[int], list[int], float, int]:
    """Dijkstra over lane-end nodes from a virtual source.

    ``target_entry[p]``: extra cost from the end of lane ``p`` to the target; ``direct``: cost of the
    source-to-target edge (``inf`` if none). Returns (dist, parent, parent_kind, target cost, target
    parent lane (-1 direct)). With ``target_entry=None`` the whole graph is searched.
    """
    L = len(g.length)
    inf = math.inf
    dist = [inf] * L
    parent = [-2] * L  # -1: from the virtual source
    pkind = [-1] * L
    done = [False] * L
    heap: list[tuple[float, int]] = []
    for lane, c in sources.items():
        if c < dist[lane]:
            dist[lane], parent[lane] = c, -1
            heapq.heappush(heap, (c, lane))
    best, best_par = direct, -1
    length, adj = g.length, g.adj
    while heap:
        d, u = heapq.heappop(heap)
        if done[u] or d > dist[u]:
            continue
        if d >= best:
            break
        done[u] = True
        if target_entry is not None and u in target_entry:
            c = d + target_entry[u]
            if c < best:
                best, best_par = c, u
        from_source = parent[u] == -1
        for v, kind in adj[u]:
            if kind != _SUCC and from_source:
                continue  # changes on the start road are part of the source edges
            nd = d + (length[v] if kind == _SUCC else lc_cost)
            if nd < dist[v]:
                dist[v], parent[v], pkind[v] = nd, u, kind
                heapq.heappush(heap, (nd, v))
    return dist, parent, pkind, best, best_par


def _source_costs(g: _LaneGraph, start: _Snap, lc_cost: float) -> tuple[dict[int, float], dict[int, tuple[list[int], int]]]:
    costs, chains = {}, {}
    frac = start.s / g.length[start.lane] if g.length[start.lane] > 0 else 1.0
    for lane, chain, kind in _road_group(g, start.lane):
        k = len(chain) - 1
        rest = (1.0 - frac) * g.length[lane]
        if k and rest < k * LANE_CHANGE_MIN_M:
            continue
        costs[lane] = rest + k * lc_cost
        chains[lane] = (chain, kind)
    return costs, chains


def _plan_leg(g: _LaneGraph, a: _Snap, b: _Snap, lc_cost: float) -> list[_Run] | None:
    """Lane runs of the cheapest path from snap ``a`` to snap ``b`` (None if unreachable)."""
    sources, chains = _source_costs(g, a, lc_cost)
    fa = a.s / g.length[a.lane] if g.length[a.lane] > 0 else 1.0
    fb = b.s / g.length[b.lane] if g.length[b.lane] > 0 else 0.0
    # target side: enter lane j of b's road at its start, change over to b.lane before b.s
    target_entry: dict[int, float] = {}
    target_chain: dict[int, tuple[list[int], int]] = {}
    direct, direct_chain = math.inf, None
    for lane, chain, kind in _road_group(g, b.lane):
        k = len(chain) - 1
        room = fb * g.length[lane]
        if k and room < k * LANE_CHANGE_MIN_M:
            continue
        add = room + k * lc_cost
        for p in g.pred[lane]:
            if add < target_entry.get(p, math.inf):
                target_entry[p] = add
                target_chain[p] = (chain, kind)
        if lane == a.lane:  # same road: drive straight to b, changing lanes on the way
            span = (fb - fa) * g.length[lane]
            if span >= -1e-9 and (k == 0 or span >= k * LANE_CHANGE_MIN_M):
                c = max(span, 0.0) + k * lc_cost
                if c < direct:
                    direct, direct_chain = c, (chain, kind)
    _dist, parent, pkind, best, best_par = _dijkstra(g, sources, target_entry, direct, lc_cost)
    if not math.isfinite(best):
        return None
    if best_par < 0:  # straight along the start road
        chain, kind = direct_chain
        # the chain runs from b.lane to a.lane; reverse it and flip the change direction
        lanes = chain[::-1]
        rk = {_LEFT: _RIGHT, _RIGHT: _LEFT}.get(kind, _SUCC)
        return [_Run(lanes, [_SUCC] + [rk] * (len(lanes) - 1), fa, fb)]
    # walk back from the last lane before the target to a source
    nodes, kinds = [], []
    u = best_par
    while u != -1:
        nodes.append(u)
        kinds.append(pkind[u])
        u = parent[u]
    nodes.reverse()
    kinds.reverse()
    chain0, kind0 = chains[nodes[0]]
    runs = [_Run(list(chain0), [_SUCC] + [kind0] * (len(chain0) - 1), fa, 1.0)]
    for lane, kind in zip(nodes[1:], kinds[1:]):
        if kind == _SUCC:
            runs.append(_Run([lane], [_SUCC], 0.0, 1.0))
        else:
            runs[-1].lanes.append(lane)
            runs[-1].kinds.append(kind)
    chain, kind = target_chain[best_par]
    rk = {_LEFT: _RIGHT, _RIGHT: _LEFT}.get(kind, _SUCC)
    lanes = chain[::-1]
    runs.append(_Run(lanes, [_SUCC] + [rk] * (len(lanes) - 1), 0.0, fb))
    return runs


# --------------------------------------------------------------------------------------------------
# Densification
# --------------------------------------------------------------------------------------------------
def _smoothstep(t: FloatArray) -> FloatArray:
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


# A piece of the fine polyline: points, option, (from lane, to lane) and blend weight per vertex.
_Piece = tuple[FloatArray, IntArray, IntArray, IntArray, FloatArray]


def _traverse(cmap: CompiledMap, lane: int, s0: float, s1: float) -> _Piece:
    st = cmap.lane_start[lane]
    ss = cmap.sample_s[st : st + cmap.lane_count[lane]]
    inner = ss[(ss > s0 + 1e-9) & (ss < s1 - 1e-9)]
    s = np.concatenate([[s0], inner, [s1]]) if s1 > s0 else np.array([s0])
    xy, _ = cmap.position(np.full(len(s), lane), s)
    n = len(s)
    ln = np.full(n, lane, np.int64)
    # weight 1 (on the "to" lane, the same lane here) so a segment leaving a lane change stays on its lane
    return xy, np.full(n, cmap.lane_movement[lane], np.int64), ln, ln, np.ones(n)


def _change(cmap: CompiledMap, a: int, b: int, kind: int, u0: float, u1: float) -> _Piece:
    La, Lb = cmap.lane_length[a], cmap.lane_length[b]
    n = max(int(math.ceil((u1 - u0) * La / _LC_STEP_M)), 2) + 1
    u = np.linspace(u0, u1, n)
    w = _smoothstep((u - u0) / max(u1 - u0, 1e-12))[:, None]
    pa, _ = cmap.position(np.full(n, a), u * La)
    pb, _ = cmap.position(np.full(n, b), u * Lb)
    xy = (1.0 - w) * pa + w * pb
    opt = int(RoadOption.CHANGELANELEFT) if kind == _LEFT else int(RoadOption.CHANGELANERIGHT)
    return xy, np.full(n, opt, np.int64), np.full(n, a, np.int64), np.full(n, b, np.int64), w[:, 0]


def _run_pieces(cmap: CompiledMap, run: _Run, lc_length: float) -> list[_Piece]:
    k = len(run.lanes) - 1
    L0 = float(cmap.lane_length[run.lanes[0]])
    if k == 0:
        lane = run.lanes[0]
        return [_traverse(cmap, lane, run.u0 * L0, run.u1 * L0)]
    room = max(run.u1 - run.u0, 0.0) * L0
    t = min(lc_length, room / k)
    # start changing LANE_CHANGE_LEAD_IN_M into the road (not into the run, which may begin at a
    # keypoint), or halfway through the slack when the run is too short for that
    lead = min(max(LANE_CHANGE_LEAD_IN_M - run.u0 * L0, 0.0), max(room - k * t, 0.0) / 2.0)
    pieces = []
    u = run.u0
    for m in range(k):
        c0 = run.u0 + (lead + m * t) / L0
        c1 = c0 + t / L0
        a, b = run.lanes[m], run.lanes[m + 1]
        La = float(cmap.lane_length[a])
        if c0 > u:
            pieces.append(_traverse(cmap, a, u * La, c0 * La))
        pieces.append(_change(cmap, a, b, run.kinds[m + 1], c0, c1))
        u = c1
    last = run.lanes[-1]
    Ll = float(cmap.lane_length[last])
    if run.u1 > u:
        pieces.append(_traverse(cmap, last, u * Ll, run.u1 * Ll))
    return pieces


def _densify(
    cmap: CompiledMap, legs: list[list[_Run]], lc_length: float, spacing: float
) -> DenseRoute:
    pieces: list[_Piece] = []
    leg_first: list[int] = []  # fine vertex index where each leg starts
    count = 0
    for runs in legs:
        leg_first.append(count)
        for run in runs:
            for piece in _run_pieces(cmap, run, lc_length):
                pieces.append(piece)
                count += len(piece[0])
    # pieces meet at shared points: the duplicate vertices make zero-length segments, so a sample on
    # a piece boundary takes the later piece's labels and one inside a piece its own
    fine, f_opt, f_a, f_b, f_w = (np.concatenate(x) for x in zip(*pieces))
    seg = np.hypot(*np.diff(fine, axis=0).T) if len(fine) > 1 else np.zeros(0)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    total = float(cum[-1])
    n_seg = max(int(math.ceil(total / spacing - 1e-9)), 1) if total > 1e-9 else 0
    s = np.linspace(0.0, total, n_seg + 1)
    if len(fine) > 1:
        j = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(fine) - 2)
        seg_len = cum[j + 1] - cum[j]
        frac = np.clip(np.divide(s - cum[j], seg_len, out=np.zeros_like(s), where=seg_len > 0), 0.0, 1.0)
        xy = fine[j] * (1.0 - frac[:, None]) + fine[j + 1] * frac[:, None]
        w = f_w[j] * (1.0 - frac) + f_w[j + 1] * frac
    else:
        j = np.zeros(1, np.int64)
        xy, w = fine.copy(), f_w.copy()
    # a sample takes the labels of the fine segment it lies on; during a change, the nearer lane
    option = f_opt[j]
    lane = np.where(w < 0.5, f_a[j], f_b[j])
    d = np.diff(xy, axis=0)
    if len(xy) >= 3:
        c = xy[2:] - xy[:-2]
        yaw = np.concatenate([[math.atan2(d[0, 1], d[0, 0])], np.arctan2(c[:, 1], c[:, 0]), [math.atan2(d[-1, 1], d[-1, 0])]])
    elif len(xy) == 2:
        yaw = np.full(2, math.atan2(d[0, 1], d[0, 0]))
    else:
        yaw = np.array([float(cmap.project(xy).heading[0])])
    s_along = np.concatenate([[0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))]) if len(xy) > 1 else np.zeros(1)
    key_s = [cum[i] for i in leg_first] + [total]
    step = total / n_seg if n_seg else 1.0
    key_idx = np.clip(np.rint(np.array(key_s) / step), 0, len(xy) - 1).astype(np.int64)
    return DenseRoute(xy, yaw.astype(np.float64), option.astype(np.int64), lane.astype(np.int64), s_along, key_idx)


# --------------------------------------------------------------------------------------------------
# Public planning API
# --------------------------------------------------------------------------------------------------
def _plan_snapped(
    cmap: CompiledMap,
    snaps: list[_Snap],
    lane_change_cost: float,
    lane_change_length: float,
    spacing: float,
) -> DenseRoute:
    g = _graph(cmap)
    legs: list[list[_Run]] = []
    for k in range(len(snaps) - 1):
        runs = _plan_leg(g, snaps[k], snaps[k + 1], lane_change_cost)
        if runs is None:
            a, b = snaps[k], snaps[k + 1]
            raise ValueError(
                f"plan_route: keypoint {k + 1} at ({b.xy[0]:.2f}, {b.xy[1]:.2f}) (lane {cmap.lanes[b.lane]}, "
                f"s={b.s:.1f}) is not reachable from keypoint {k} at ({a.xy[0]:.2f}, {a.xy[1]:.2f}) "
                f"(lane {cmap.lanes[a.lane]}, s={a.s:.1f}) along the lane graph"
            )
        legs.append(runs)
    if not legs:  # a single keypoint: a one-point route
        legs = [[_Run([snaps[0].lane], [_SUCC], *(2 * [snaps[0].s / max(cmap.lane_length[snaps[0].lane], 1e-9)]))]]
    return _densify(cmap, legs, lane_change_length, spacing)


def plan_route(
    cmap: CompiledMap,
    keypoints: ArrayLike,
    keypoint_yaw: ArrayLike | None = None,
    *,
    lane_change_cost: float = LANE_CHANGE_COST_M,
    lane_change_length: float = LANE_CHANGE_LENGTH_M,
    spacing: float = DENSE_ROUTE_SPACING_M,
    max_snap_distance: float = MAX_SNAP_DISTANCE_M,
) -> DenseRoute:
    """Dense route through world ``keypoints (K, 2)`` along the lane graph (SPEC §2).

    Each keypoint is snapped to its nearest lane (``keypoint_yaw``, if given, keeps lanes heading
    within 90° of it); consecutive keypoints are joined by the cheapest lane path (lane changes
    allowed at ``lane_change_cost`` m each) and the result is sampled every ``spacing`` m (at most).
    Raises ``ValueError`` naming the keypoint that cannot be reached from the previous one.
    The first call on a map also builds its lane graph (``perf/bench_route.py`` times both).
    """
    kp = np.atleast_2d(np.asarray(keypoints, dtype=np.float64))
    if kp.ndim != 2 or kp.shape[1] != 2 or len(kp) == 0:
        raise ValueError(f"plan_route: keypoints must have shape (K, 2) with K >= 1, got {kp.shape}")
    yaw = None if keypoint_yaw is None else np.asarray(keypoint_yaw, dtype=np.float64).reshape(len(kp))
    snaps = _snap(cmap, kp, yaw, max_snap_distance)
    return _plan_snapped(cmap, snaps, lane_change_cost, lane_change_length, spacing)


def random_route(
    cmap: CompiledMap,
    rng: np.random.Generator,
    min_length: float,
    max_length: float,
    *,
    max_tries: int = 20,
    margin: float = 5.0,
    lane_change_length: float = LANE_CHANGE_LENGTH_M,
    spacing: float = DENSE_ROUTE_SPACING_M,
) -> DenseRoute:
    """A random route of length in ``[min_length, max_length]`` m, from a road-lane point to a road-lane point.

    The start is a uniform road lane and position (``margin`` m clear of its ends); the route then
    walks the lane graph, at every lane end taking a uniform successor among those reachable from
    any lane of the current road (changing lanes to get there), preferring roads it has not driven
    yet, until a length drawn uniformly in the range is reached; it ends on a road lane. The end is
    thus reachable by construction and the route may be longer than the shortest path between its
    ends (that is what :func:`route_keypoints` is for). Deterministic given ``rng``; raises
    ``RuntimeError`` after ``max_tries`` failed walks (dead ends).
    """
    if not 0.0 <= min_length <= max_length:
        raise ValueError(f"random_route: need 0 <= min_length <= max_length, got {min_length}, {max_length}")
    g = _graph(cmap)
    length = cmap.lane_length
    conn = cmap.lane_is_connector
    road = np.flatnonzero(~conn & (length > 2.0 * margin))
    if len(road) == 0:
        raise RuntimeError(f"random_route: map {cmap.name!r} has no road lane longer than {2 * margin} m")

    def next_road(c: int) -> int:
        if not conn[c]:
            return c
        s = g.succ[c]
        return int(s[0]) if len(s) else c

    for _ in range(max_tries):
        cur = int(road[rng.integers(len(road))])
        s0 = float(rng.uniform(margin, length[cur] - margin))
        goal = float(rng.uniform(min_length, max_length))
        u0, total = s0 / length[cur], 0.0
        runs: list[_Run] = []
        visited: set[int] = set()
        done = False
        for _step in range(10 * cmap.num_lanes):
            L = float(length[cur])
            rest = (1.0 - u0) * L
            if total + rest >= goal and not conn[cur]:
                end = min(max(goal - total, min(margin, rest)), rest)
                runs.append(_Run([cur], [_SUCC], u0, u0 + end / L))
                done = True
                break
            group = _road_group(g, cur) if not conn[cur] else [(cur, [cur], _SUCC)]
            visited.update(lane for lane, _c, _k in group)
            # candidate continuations by the road they lead to; per road, the fewest lane changes
            best: dict[tuple[str, str], tuple[int, list[int], int]] = {}
            for lane, chain, kind in group:
                k = len(chain) - 1
                if k and rest < k * LANE_CHANGE_MIN_M:
                    continue
                for c in g.succ[lane]:
                    key = cmap.lanes[next_road(c)][:2]
                    if key not in best or len(chain) < len(best[key][1]):
                        best[key] = (c, chain, kind)
            if not best:
                break  # dead end
            cands = list(best.values())
            fresh = [c for c in cands if next_road(c[0]) not in visited]
            pool = fresh or cands
            c, chain, kind = pool[int(rng.integers(len(pool)))]
            runs.append(_Run(list(chain), [_SUCC] + [kind] * (len(chain) - 1), u0, 1.0))
            total += rest
            cur, u0 = c, 0.0
        if not done:
            continue
        route = _densify(cmap, [runs], lane_change_length, spacing)
        if min_length <= route.length <= max_length:
            return route
    raise RuntimeError(
        f"random_route: no route of {min_length:.0f}-{max_length:.0f} m found in {max_tries} tries on {cmap.name!r}"
    )


def route_keypoint_indices(route: DenseRoute, spacing: float | None = None) -> IntArray:
    """Dense indices of sparse keypoints from which :func:`plan_route` rebuilds ``route``.

    Start, end, a point :data:`KEYPOINT_EXIT_OFFSET_M` into the road after every junction exit
    (which pins the lanes the route takes) and the points just before and after every lane change
    (which pin the road it happens on). With ``spacing``, also a keypoint once ``spacing`` m have
    passed since the previous one, at the first point after that which is on a road lane and not
    in a lane change (a safe place to snap to).
    """
    opt = route.option
    n = len(route)
    if n <= 1:
        return np.zeros(n, np.int64)
    step = route.length / (n - 1)
    off = max(int(math.ceil(KEYPOINT_EXIT_OFFSET_M / step)), 1)
    plain = opt == int(RoadOption.LANEFOLLOW)
    is_turn = np.isin(opt, _TURN_OPTIONS)
    is_lc = np.isin(opt, _LC_OPTIONS)
    # bracket every lane change (a run of CHANGELANE* points) by the plain points next to it, so
    # the change happens on the same road when replanned
    lc_pins: set[int] = set()
    for i in range(1, n - 1):
        if is_lc[i] and not is_lc[i - 1] and plain[i - 1]:
            lc_pins.add(i - 1)
        if is_lc[i] and not is_lc[i + 1] and plain[i + 1]:
            lc_pins.add(i + 1)
    keep = [0]
    last_s = 0.0
    pending_exit = -1
    for i in range(1, n - 1):
        if is_turn[i - 1] and not is_turn[i]:
            pending_exit = i + off
        if i == pending_exit:
            if is_turn[i]:  # already the next junction: nothing to pin
                pending_exit = -1
            elif not plain[i]:  # inside a lane change: pin the lane after it
                pending_exit = i + 1
            else:
                if route.s_along[n - 1] - route.s_along[i] > KEYPOINT_EXIT_OFFSET_M:
                    keep.append(i)
                    last_s = route.s_along[i]
                pending_exit = -1
        elif i in lc_pins:
            keep.append(i)
            last_s = route.s_along[i]
        elif spacing is not None and plain[i] and route.s_along[i] - last_s >= spacing and not is_turn[i]:
            if route.s_along[n - 1] - route.s_along[i] > KEYPOINT_EXIT_OFFSET_M:
                keep.append(i)
                last_s = route.s_along[i]
    keep.append(n - 1)
    return np.asarray(keep, np.int64)


def route_keypoints(route: DenseRoute, spacing: float | None = None) -> FloatArray:
    """World keypoints ``(K, 2)`` of :func:`route_keypoint_indices` (route XML waypoints)."""
    return route.xy[route_keypoint_indices(route, spacing)].copy()


# --------------------------------------------------------------------------------------------------
# Global plan (SPEC §2)
# --------------------------------------------------------------------------------------------------
def global_plan(
    route: DenseRoute, max_spacing: float = GLOBAL_PLAN_MAX_SPACING_M, *, leaderboard_rule: bool = False
) -> tuple[IntArray, FloatArray, IntArray]:
    """Downsample the dense route to the plan the agent gets: ``(indices (M,), xy (M, 2), options (M,))``.

    Kept: the first point, every lane-change point, each point where the RoadOption changes, the
    farthest point within ``max_spacing`` of the previous kept one (so gaps along the route never
    exceed it), and the last point. ``leaderboard_rule=True`` runs the leaderboard's
    ``downsample_route`` literally instead: a point is kept once the distance accumulated *up to the
    previous point* exceeds ``max_spacing`` (gaps of ~52 m at 1 m spacing), and an option change
    right after a lane change is not kept.
    """
    opt = route.option
    n = len(opt)
    d = np.hypot(*np.diff(route.xy, axis=0).T) if n > 1 else np.zeros(0)
    keep: list[int] = []
    if leaderboard_rule:
        prev, dist = None, 0.0
        for i in range(n):
            cur = int(opt[i])
            if cur in _LC_OPTIONS:
                keep.append(i)
                dist = 0.0
            elif prev != cur and prev not in _LC_OPTIONS:
                keep.append(i)
                dist = 0.0
            elif dist > max_spacing:
                keep.append(i)
                dist = 0.0
            elif i == n - 1:
                keep.append(i)
                dist = 0.0
            else:
                dist += float(d[i - 1])
            prev = cur
    else:
        acc = 0.0
        for i in range(n):
            cur = int(opt[i])
            if i > 0:
                acc += float(d[i - 1])
            if i == 0 or i == n - 1 or cur in _LC_OPTIONS or cur != int(opt[i - 1]) or acc + float(d[i]) > max_spacing + 1e-6:
                keep.append(i)
                acc = 0.0
    idx = np.asarray(keep, np.int64)
    return idx, route.xy[idx].copy(), opt[idx].copy()


def global_plan_gnss(
    route: DenseRoute,
    max_spacing: float = GLOBAL_PLAN_MAX_SPACING_M,
    *,
    z: float = 0.0,
    lat_ref: float = GNSS_REF_LAT,
    lon_ref: float = GNSS_REF_LON,
    leaderboard_rule: bool = False,
) -> tuple[IntArray, FloatArray, IntArray]:
    """:func:`global_plan` with the points as GNSS: ``(indices, gnss (M, 3) [lat, lon, z], options)``.

    Uses CARLA's Mercator conversion ``tt_envs.sensors.measurements.location_to_gnss``;
    :func:`carla_gps_plan` turns the result into the leaderboard's ``[({'lat','lon','z'}, option)]``.
    """
    idx, xy, opt = global_plan(route, max_spacing, leaderboard_rule=leaderboard_rule)
    lat, lon, alt = location_to_gnss(xy[:, 0], xy[:, 1], z, lat_ref=lat_ref, lon_ref=lon_ref)
    return idx, np.stack([lat, lon, alt], axis=1), opt


def carla_gps_plan(gnss: ArrayLike, options: ArrayLike) -> list[tuple[dict[str, float], RoadOption]]:
    """The leaderboard's ``global_plan`` form: ``[({'lat': .., 'lon': .., 'z': ..}, RoadOption), ...]``."""
    g = np.asarray(gnss, dtype=np.float64).reshape(-1, 3)
    return [({"lat": float(a), "lon": float(b), "z": float(c)}, RoadOption(int(o))) for (a, b, c), o in zip(g, np.asarray(options))]


# --------------------------------------------------------------------------------------------------
# Route planner: target point + command (TCP / ThinkTwice)
# --------------------------------------------------------------------------------------------------
class RoutePlanner:
    """TCP's ``RoutePlanner`` in world metres: a queue of global-plan points consumed as the ego drives.

    ``run_step`` walks the queue while the distance accumulated along it is ≤ ``max_distance``,
    finds the farthest queue point within ``min_distance`` of the ego, pops every point before it
    (keeping at least 2) and returns the next point ``queue[1]`` and its command. TCP / ThinkTwice
    use ``(4.0, 50.0)`` for the target point and ``(7.5, 25.0)`` for the command
    (:meth:`for_target_point`, :meth:`for_command`).
    """

    def __init__(self, min_distance: float, max_distance: float) -> None:
        self.min_distance = float(min_distance)
        self.max_distance = float(max_distance)
        self.route: deque[tuple[FloatArray, int]] = deque()

    @classmethod
    def for_target_point(cls) -> RoutePlanner:
        return cls(*TARGET_POINT_PLANNER)

    @classmethod
    def for_command(cls) -> RoutePlanner:
        return cls(*COMMAND_PLANNER)

    def set_route(self, xy: ArrayLike, options: ArrayLike) -> None:
        """Queue the global plan: world points ``(M, 2)`` and their RoadOptions ``(M,)``."""
        p = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        o = np.asarray(options).reshape(-1)
        if len(p) != len(o) or len(p) == 0:
            raise ValueError(f"RoutePlanner.set_route: need M >= 1 points and M options, got {len(p)} and {len(o)}")
        self.route.clear()
        for pt, op in zip(p, o):
            self.route.append((pt.copy(), int(op)))

    def __len__(self) -> int:
        return len(self.route)

    def run_step(self, ego_xy: ArrayLike) -> tuple[FloatArray, RoadOption]:
        """Advance the queue for the ego at world ``ego_xy``; return ``(target_xy, option)``."""
        if not self.route:
            raise RuntimeError("RoutePlanner.run_step: empty route; call set_route first")
        if len(self.route) == 1:
            p, o = self.route[0]
            return p.copy(), RoadOption(o)
        gx, gy = (float(v) for v in np.asarray(ego_xy, dtype=np.float64).reshape(2))
        to_pop = 0
        farthest_in_range = -np.inf
        cumulative_distance = 0.0
        for i in range(1, len(self.route)):
            if cumulative_distance > self.max_distance:
                break
            (x1, y1), (x0, y0) = self.route[i][0], self.route[i - 1][0]
            cumulative_distance += math.hypot(x1 - x0, y1 - y0)  # scalar maths: this runs every tick
            distance = math.hypot(x1 - gx, y1 - gy)
            if distance <= self.min_distance and distance > farthest_in_range:
                farthest_in_range = distance
                to_pop = i
        for _ in range(to_pop):
            if len(self.route) > 2:
                self.route.popleft()
        p, o = self.route[1]
        return p.copy(), RoadOption(o)

    @staticmethod
    def ego_frame_target(target_xy: ArrayLike, ego_xy: ArrayLike, ego_yaw: float) -> FloatArray:
        return ego_frame_target(target_xy, ego_xy, ego_yaw)


def ego_frame_target(target_xy: ArrayLike, ego_xy: ArrayLike, ego_yaw: float) -> FloatArray:
    """World target point(s) ``(..., 2)`` in the ego frame (x forward, y right), SPEC §1/§2."""
    return world_to_ego(np.asarray(target_xy, dtype=np.float64), ego_xy, ego_yaw)
