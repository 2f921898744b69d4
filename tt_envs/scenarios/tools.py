"""Map, route and traffic helpers shared by the scenarios: junction crossings of the route, conflict
points between connectors, arrival-time estimates, clear spawn places and sidewalk spots."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tt_envs.constants import RoadOption
from tt_envs.geometry import boxes_overlap
from tt_envs.traffic.conflicts import CONFLICT_DISTANCE_M
from tt_envs.traffic.vehicles import IDM_COMFORT_DECEL, VEHICLE_TYPES

#: Acceleration assumed for the ego when estimating its arrival time (m/s²).
EGO_ETA_ACCEL = 2.0
#: Free distance kept around a spawned vehicle's body (m): along and across.
SPAWN_MARGIN_M = (2.0, 0.4)
#: Minimum bumper gap to a vehicle ahead or behind a spawned one, plus its braking need (m).
SPAWN_MIN_GAP_M = 4.0
#: Spawn shifts tried along the lane when the preferred place is taken (m).
SPAWN_SHIFTS_M = (0.0, 3.0, -3.0, 6.0, -6.0, 9.0, -9.0)


def eta(distance: float, speed: float, cruise: float, accel: float = EGO_ETA_ACCEL) -> float:
    """Time to cover ``distance`` from ``speed``, accelerating at ``accel`` up to ``cruise`` (s)."""
    d = max(float(distance), 0.0)
    v = max(float(speed), 0.0)
    vc = max(float(cruise), v, 0.5)
    d_acc = (vc * vc - v * v) / (2.0 * accel)
    if d <= d_acc:
        return (-v + math.sqrt(v * v + 2.0 * accel * d)) / accel
    return (vc - v) / accel + (d - d_acc) / vc


@dataclass
class Crossing:
    """The route's passage through one junction: dense indices [entry, exit) on its connector."""

    junction: int
    entry: int
    exit: int
    connector: int
    approach: int
    movement: int
    control: int  # 0 none, 1 signal, 2 stop


def find_crossing(cmap, route, start: int, params=None, ahead_m: float = 80.0, back_m: float = 20.0) -> Crossing | None:
    """The first junction crossing of ``route`` from ``back_m`` before dense index ``start`` to
    ``ahead_m`` after it; ``params['junction_entry_index']`` (the suite generator's) is used when valid."""
    lane = route.lane
    jid = cmap.lane_junction[lane]
    n = len(lane)
    i0 = None
    if params and params.get("junction_entry_index") is not None:
        k = int(params["junction_entry_index"])
        if 0 <= k < n and jid[k] >= 0:
            i0 = k
    if i0 is None:
        s = route.s_along
        lo = int(np.searchsorted(s, s[start] - back_m))
        hi = int(np.searchsorted(s, s[start] + ahead_m, side="right"))
        hits = np.flatnonzero(jid[lo:hi] >= 0)
        if not len(hits):
            return None
        i0 = lo + int(hits[0])
    j = int(jid[i0])
    while i0 > 0 and jid[i0 - 1] == j:
        i0 -= 1
    i1 = i0
    while i1 < n and jid[i1] == j:
        i1 += 1
    lanes, counts = np.unique(lane[i0:i1], return_counts=True)
    conn = int(lanes[np.argmax(counts)])
    return Crossing(j, i0, i1, conn, int(cmap.lane_approach[conn]), int(cmap.lane_movement[conn]), int(cmap.junction_control[j]))


def conflict_point(cmap, lane_a: int, lane_b: int) -> tuple[float, float, float]:
    """(s on a, s on b, distance) where two lanes' centre lines first come within
    ``CONFLICT_DISTANCE_M`` along a (the start of a merge, just before a crossing point), else
    their closest approach."""
    pa, pb = cmap.lane_polyline(lane_a), cmap.lane_polyline(lane_b)
    d = np.linalg.norm(pa[:, None, :] - pb[None, :, :], axis=2)
    close = np.flatnonzero(d.min(axis=1) < CONFLICT_DISTANCE_M)
    if len(close):
        ia = int(close[0])
        ib = int(np.argmin(d[ia]))
    else:
        ia, ib = np.unravel_index(int(np.argmin(d)), d.shape)
    sa = cmap.sample_s[cmap.lane_start[lane_a] + ia]
    sb = cmap.sample_s[cmap.lane_start[lane_b] + ib]
    return float(sa), float(sb), float(d[ia, ib])


def approach_connectors(cmap, approach: int) -> np.ndarray:
    return np.flatnonzero((cmap.lane_approach == approach) & (cmap.lane_junction >= 0))


def conflicting_connectors(cmap, conf, crossing: Crossing, relation: str, movements=(int(RoadOption.STRAIGHT),)) -> list[int]:
    """Connectors of other approaches of the crossing's junction that conflict with the ego's.

    ``conf``: the map's :class:`~tt_envs.traffic.conflicts.ConnectorConflicts` (``fleet.conf``).
    ``relation``: ``"crossing"`` (approaches roughly perpendicular to the ego's) or ``"opposite"``.
    Connectors with a movement in ``movements`` come first; the others follow as a fallback.
    """
    cm = cmap
    ce = crossing.connector
    d_e = cm.approach_direction[crossing.approach]
    pref, other = [], []
    for a in np.flatnonzero(cm.approach_junction == crossing.junction):
        if a == crossing.approach:
            continue
        dot = float(np.dot(cm.approach_direction[a], d_e))
        if relation == "crossing" and abs(dot) > 0.5:
            continue
        if relation == "opposite" and dot > -0.7:
            continue
        for c in approach_connectors(cm, int(a)):
            if not (conf.conflict[ce, c] or conf.conflict[c, ce]):
                continue
            if conflict_point(cm, ce, int(c))[2] >= CONFLICT_DISTANCE_M:
                continue
            (pref if int(cm.lane_movement[c]) in movements else other).append(int(c))
    return pref + other


def back_along(cmap, lane: int, s: float, distance: float) -> tuple[int, float, list[int], float]:
    """The place ``distance`` m before arc length ``s`` on ``lane``, walking back over predecessors
    (straight / lane-follow ones first) but never into a junction connector.

    Returns (lane, s, lanes from that lane up to ``lane`` inclusive, distance actually gone back).
    """
    lanes = [int(lane)]
    rem = float(distance)
    cur, cs = int(lane), float(s)
    gone = 0.0
    while rem > cs:
        preds = [int(p) for p in cmap.predecessors(cur) if cmap.lane_junction[p] < 0]
        if not preds:
            gone += cs
            return cur, 0.0, lanes, gone
        preds.sort(key=lambda p: (cmap.lane_movement[p] not in (int(RoadOption.STRAIGHT), int(RoadOption.LANEFOLLOW)), p))
        rem -= cs
        gone += cs
        cur = preds[0]
        cs = float(cmap.lane_length[cur])
        lanes.insert(0, cur)
    gone += rem
    return cur, cs - rem, lanes, gone


def route_lanes_from(cmap, route, idx: int, max_lanes: int = 8) -> list[int]:
    """Consecutive lanes of the route from dense index ``idx``, up to the first lane change."""
    out: list[int] = []
    for ln in route.lane[idx:]:
        ln = int(ln)
        if out and ln == out[-1]:
            continue
        if out and ln not in cmap.successors(out[-1]):
            break
        out.append(ln)
        if len(out) >= max_lanes:
            break
    return out


def lane_s(cmap, lane: int, xy) -> float:
    """Arc length of the point of ``lane`` nearest to ``xy``."""
    p = cmap.lane_polyline(lane)
    k = int(np.argmin(np.linalg.norm(p - np.asarray(xy, float), axis=1)))
    s = cmap.sample_s[cmap.lane_start[lane] : cmap.lane_start[lane] + cmap.lane_count[lane]]
    # refine on the neighbouring segments
    best_s, best_d = float(s[k]), float(np.linalg.norm(p[k] - xy))
    for a, b in ((k - 1, k), (k, k + 1)):
        if a < 0 or b >= len(p):
            continue
        ab = p[b] - p[a]
        t = float(np.clip(np.dot(np.asarray(xy) - p[a], ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
        d = float(np.linalg.norm(p[a] + ab * t - xy))
        if d < best_d:
            best_s, best_d = float(s[a] + t * (s[b] - s[a])), d
    return best_s


def spawn_clear(world, lane: int, s: float, kind: int, v: float, path: list[int]) -> bool:
    """Whether a vehicle of ``kind`` can appear at (lane, s) driving ``v`` along ``[lane] + path``
    without touching anyone, and with room to brake for whoever is ahead of or behind it."""
    cm, f = world.cmap, world.fleet
    _, length, width, _, _ = VEHICLE_TYPES[kind]
    xy, yaw = cm.position(np.array([lane]), np.array([s]))
    box = np.array([xy[0, 0], xy[0, 1], yaw[0], length + 2 * SPAWN_MARGIN_M[0], width + 2 * SPAWN_MARGIN_M[1]])
    others = [f.boxes(), world.ego.box()[None], world.crowd.boxes()[world.crowd.on_road_mask()], world.scenario_props()]
    others = np.concatenate([o for o in others if len(o)]) if any(len(o) for o in others) else np.zeros((0, 5))
    if len(others) and boxes_overlap(box, others).any():
        return False
    # bodies on the same lanes: fleet vehicles and the ego (projected on its lane)
    e = world.ego
    pr = cm.project(np.array([[e.x, e.y]]), np.array([e.yaw]))
    b_lane = np.concatenate([f.lane, pr.lane])
    b_s = np.concatenate([f.s, pr.s])
    b_v = np.concatenate([f.v, [e.speed]])
    b_half = np.concatenate([f.length / 2.0, [e.params.length / 2.0]])
    half = length / 2.0
    # ahead of the new vehicle along its path
    lanes = [int(lane)] + [int(p) for p in path]
    off = -float(s)
    for ln in lanes[:4]:
        on = np.flatnonzero(b_lane == ln)
        d = off + b_s[on]
        ahead = d > 0.0
        gap = d[ahead] - half - b_half[on][ahead]
        need = SPAWN_MIN_GAP_M + np.maximum(v * v - b_v[on][ahead] ** 2, 0.0) / (2.0 * IDM_COMFORT_DECEL)
        if (gap < need).any():
            return False
        off += float(cm.lane_length[ln])
        if off > 80.0:
            break
    # behind it: vehicles whose path reaches (lane, s)
    if f.n:
        offs = f.path_offsets()
        d = np.where(f.path == lane, offs + s, np.inf)
        d = np.where(d >= 0.0, d, np.inf).min(axis=1)
        behind = np.isfinite(d)
        gap = d[behind] - half - f.length[behind] / 2.0
        need = SPAWN_MIN_GAP_M + np.maximum(f.v[behind] ** 2 - v * v, 0.0) / (2.0 * IDM_COMFORT_DECEL)
        if (gap < need).any():
            return False
    if pr.lane[0] == lane and pr.s[0] < s:
        gap = s - pr.s[0] - half - e.params.length / 2.0
        if gap < SPAWN_MIN_GAP_M + max(e.speed**2 - v * v, 0.0) / (2.0 * IDM_COMFORT_DECEL):
            return False
    return True


def spawn_vehicle(world, lane: int, s: float, v: float, path: list[int], shifts=SPAWN_SHIFTS_M, kind: int = 0, **kw) -> int:
    """Spawn at the first clear place among ``s + shifts`` on ``lane`` (fleet index) or -1."""
    L = float(world.cmap.lane_length[lane])
    for ds in shifts:
        si = s + ds
        if not 0.5 <= si <= L - 0.5:
            continue
        if spawn_clear(world, lane, si, kind, v, path):
            return world.fleet.spawn(lane, si, v, path, kind=kind, **kw)
    return -1


@dataclass
class SidewalkSpot:
    edge: int
    edge_s: float
    xy: np.ndarray  # foot on the edge centre line
    opposite: int  # the sidewalk edge across the road (-1: none)
    outward: np.ndarray  # unit normal pointing away from the road


def sidewalk_spot(crowd, point, road_dir, max_distance: float = 2.5, margin: float = 1.0) -> SidewalkSpot | None:
    """The sidewalk edge running beside ``point`` parallel to ``road_dir`` (nearest within
    ``max_distance``), with the foot of the point on it."""
    p = np.asarray(point, float)
    u = np.asarray(road_dir, float) / max(float(np.linalg.norm(road_dir)), 1e-9)
    E = len(crowd.edges)
    if E == 0:
        return None
    a = crowd.nodes[crowd.edges[:, 0]]
    rel = p[None] - a
    along = (rel * crowd.edge_dir).sum(1)
    perp = np.abs((rel * crowd.edge_normal).sum(1))
    ok = ~crowd.edge_is_crosswalk & (np.abs(crowd.edge_dir @ u) > 0.95)
    ok &= (along > margin) & (along < crowd.edge_length - margin) & (perp < max_distance)
    if not ok.any():
        return None
    e = int(np.flatnonzero(ok)[np.argmin(perp[ok])])
    foot = a[e] + crowd.edge_dir[e] * along[e]
    opp = int(crowd.opposite_edge[e])
    if opp >= 0:
        a_o = crowd.nodes[crowd.edges[opp, 0]]
        foot_o = a_o + crowd.edge_dir[opp] * float(np.dot(foot - a_o, crowd.edge_dir[opp]))
        out = foot - foot_o
    else:
        out = foot - p if np.linalg.norm(foot - p) > 1e-6 else crowd.edge_normal[e]
    out = out / max(float(np.linalg.norm(out)), 1e-9)
    return SidewalkSpot(e, float(along[e]), foot, opp, out)


def right_sidewalk_point(cmap, route, idx: int, sidewalk_width: float = 3.0) -> tuple[np.ndarray, np.ndarray]:
    """(approximate point on the right sidewalk's centre line beside dense index ``idx``, road
    direction): beyond the rightmost lane of the route's direction of travel."""
    lane = int(route.lane[idx])
    yaw = float(route.yaw[idx])
    u = np.array([math.cos(yaw), math.sin(yaw)])
    r = np.array([-u[1], u[0]])
    cur = lane
    while cmap.right_neighbor[cur] >= 0:
        cur = int(cmap.right_neighbor[cur])
    s = lane_s(cmap, cur, route.xy[idx])
    c, _ = cmap.position(np.array([cur]), np.array([s]))
    return c[0] + r * (cmap.lane_width[cur] / 2.0 + sidewalk_width / 2.0), u
