"""Background vehicles as a struct of arrays: IDM along planned lane paths, signals, stop signs,
junction yielding, pedestrians.

Why our own and not highway-env's ``IDMVehicle``: highway-env steps every vehicle as a Python object
and searches neighbours per vehicle per tick; with 120 vehicles that alone is far slower than our
whole tick budget. Here every rule is an array operation over all vehicles:

* **Lane paths.** Each vehicle drives along lane centre lines at arc length ``s``; ``path[:, 0]`` is
  its lane and ``path[:, 1:]`` the next lanes of a shortest path to a random destination (an
  all-pairs Dijkstra predecessor table per town makes re-planning a table walk). On arrival it
  gets a new destination.
* **Longitudinal control.** IDM (Treiber) with the tightest of: the leader on the path (vehicles
  and the tails of vehicles still hanging over a lane end), any vehicle or pedestrian whose body is
  near the next 15 m of the path (a geometric net that also catches diverging turners and crossing
  traffic), a virtual stop at the stop line while not cleared to enter the junction, and the lower
  speed limit of the next lanes. A final clamp never lets a vehicle advance past its leader gap.
* **Junctions.** A vehicle near its stop line asks to enter. It is cleared when its light is green
  (or yellow and it cannot stop), after a full stop at stop signs, when the road after the junction
  has room (up to the next junction), when no cleared vehicle on a conflicting connector is still
  inside the conflict zone, and when no conflicting request has priority (straight/right before left
  at signals, first stopped first at stop signs, then the nearest; at an uncontrolled junction with a
  priority road, a roundabout's ring, the other roads wait while a ring vehicle asks for a conflicting
  connector or the same exit). Clearance is held until the vehicle's tail leaves the junction.
  A vehicle first in its queue that has waited STARVATION_S for cleared conflicting traffic alone
  reserves the junction (no new conflicting clearance until it enters): a left turner is not starved
  by a steady oncoming stream.
"""

from __future__ import annotations

import weakref

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

from tt_envs.constants import RoadOption, STOPPED_SPEED_MS
from tt_envs.towns.compiled import CompiledMap
from tt_envs.traffic.conflicts import ConnectorConflicts

#: Lanes kept in the path buffer.
PATH_SLOTS = 6
#: Vehicle classes: (name, length, width, share, speed factor range).
VEHICLE_TYPES = (
    ("car", 4.6, 1.9, 0.68, (0.85, 1.1)),
    ("van", 5.3, 2.1, 0.14, (0.8, 1.0)),
    ("truck", 8.0, 2.5, 0.10, (0.7, 0.9)),
    ("bicycle", 1.8, 0.7, 0.08, (0.45, 0.6)),
)
# IDM parameters (Treiber et al.)
IDM_MIN_GAP_M = 2.0
IDM_TIME_HEADWAY_S = 1.2
IDM_ACCEL = 2.0
IDM_COMFORT_DECEL = 3.0
IDM_DELTA = 4.0
MAX_DECEL = 8.0
#: Distance before the stop line at which a vehicle asks to enter the junction (m).
REQUEST_DISTANCE_M = 30.0
#: A vehicle this close to its stop line, slower than STOPPED_SPEED_MS, has completed a stop (m).
STOP_SIGN_DISTANCE_M = 4.0
#: Free space needed on the exit lane beyond the vehicle's own length (m).
EXIT_ROOM_M = 3.0
#: seconds a vehicle first in its queue may wait at its line, its light green (or its stop done) and
#: its exit free, only for vehicles cleared on conflicting connectors, before it reserves the junction:
#: then no new clearance is given on a connector conflicting with its own until it has entered. Without
#: it a left turner facing a steady oncoming stream waits for ever (and so does the queue behind it).
STARVATION_S = 10.0
#: Geometric look-ahead: path sample distances ahead of the front bumper (m).
LOOKAHEAD_SAMPLES_M = np.array([1.0, 3.0, 5.5, 8.5, 12.0, 17.0, 24.0])  # 24 m: ~comfortable stop from 50 km/h
PED_CLEARANCE_M = 0.8
_COS_ONCOMING = float(np.cos(np.radians(150.0)))
_KEY = 1.0e5  # lane-id multiplier of the (lane, s) sort key; longer than any lane
VEH_CLEARANCE_M = 0.3


def _idm(v, v0, gap, dv):
    """IDM acceleration; ``gap`` may be inf (free road)."""
    s_star = IDM_MIN_GAP_M + np.maximum(v * IDM_TIME_HEADWAY_S + v * dv / (2.0 * np.sqrt(IDM_ACCEL * IDM_COMFORT_DECEL)), 0.0)
    free = 1.0 - (v / np.maximum(v0, 0.1)) ** IDM_DELTA
    inter = (s_star / np.maximum(gap, 0.05)) ** 2
    return IDM_ACCEL * (free - inter)


class RoutingTable:
    """All-pairs shortest lane paths (successor edges only, cost = lane length)."""

    def __init__(self, cmap: CompiledMap) -> None:
        L = cmap.num_lanes
        rows = np.repeat(np.arange(L), np.diff(cmap.succ_ptr))
        g = csr_matrix((cmap.lane_length[cmap.succ] + 1e-3, (rows, cmap.succ)), shape=(L, L))
        self.dist, self.pred = dijkstra(g, directed=True, return_predecessors=True)
        self.road_lanes = np.nonzero(~cmap.lane_is_connector)[0]
        has_succ = np.diff(cmap.succ_ptr) > 0
        self.continues = has_succ[self.road_lanes]
        no_pred = np.diff(cmap.pred_ptr) == 0
        entries = self.road_lanes[no_pred[self.road_lanes]]
        self.entries = entries if len(entries) else self.road_lanes

    def path(self, a: int, b: int) -> list[int]:
        """Lanes after ``a`` up to and including ``b``."""
        out = []
        while b != a and b >= 0:
            out.append(int(b))
            b = int(self.pred[a, b])
        return out[::-1]


_TABLES: "weakref.WeakKeyDictionary[CompiledMap, tuple[ConnectorConflicts, RoutingTable]]" = weakref.WeakKeyDictionary()


class VehicleFleet:
    """All background vehicles of a world. The static conflict and routing tables are shared by
    every fleet on the same map (built on first use)."""

    def __init__(self, cmap: CompiledMap) -> None:
        self.cmap = cmap
        if cmap not in _TABLES:
            _TABLES[cmap] = (ConnectorConflicts(cmap), RoutingTable(cmap))
        self.conf, self.table = _TABLES[cmap]
        self.n = 0
        #: connectors and tail positions along them of the bodies inside a junction that hold no
        #: clearance of ours (the ego), as of the last :meth:`step`
        self.others_inside: tuple[np.ndarray, np.ndarray] = (np.zeros(0, np.int64), np.zeros(0))

    # --- spawning -------------------------------------------------------------------------------
    def reset(self, n: int, rng: np.random.Generator, keep_out: np.ndarray | None = None, keep_out_radius: float = 30.0) -> None:
        """Spawn ``n`` vehicles on road lanes, ≥ 12 m apart, away from ``keep_out`` points."""
        cm = self.cmap
        lanes = self.table.road_lanes
        slots_l, slots_s = [], []
        for lane in lanes:
            length = cm.lane_length[lane]
            ss = np.arange(8.0, length - 8.0, 12.0)
            slots_l.append(np.full(len(ss), lane))
            slots_s.append(ss)
        sl, ss = np.concatenate(slots_l), np.concatenate(slots_s)
        if keep_out is not None and len(keep_out):
            xy, _ = cm.position(sl, ss)
            d = np.min(np.linalg.norm(xy[:, None, :] - np.asarray(keep_out)[None], axis=2), axis=1)
            ok = d > keep_out_radius
            sl, ss = sl[ok], ss[ok]
        n = int(min(n, len(sl)))
        pick = rng.choice(len(sl), size=n, replace=False)
        self.n = n
        self.lane = sl[pick].astype(np.int64)
        self.s = ss[pick] + rng.uniform(-1.5, 1.5, size=n)
        shares = np.array([t[3] for t in VEHICLE_TYPES])
        self.kind = rng.choice(len(VEHICLE_TYPES), size=n, p=shares / shares.sum())
        self.length = np.array([VEHICLE_TYPES[k][1] for k in self.kind])
        self.width = np.array([VEHICLE_TYPES[k][2] for k in self.kind])
        lo = np.array([VEHICLE_TYPES[k][4][0] for k in self.kind])
        hi = np.array([VEHICLE_TYPES[k][4][1] for k in self.kind])
        self.speed_factor = rng.uniform(lo, hi)
        self.v = cm.lane_speed[self.lane] * self.speed_factor * rng.uniform(0.0, 0.8, size=n)
        self.prev_lane = np.full(n, -1, np.int64)
        self.grant = np.full(n, -1, np.int64)  # connector lane the vehicle is cleared to use
        self.others_inside = (np.zeros(0, np.int64), np.zeros(0))  # nothing of the last episode leaks in
        self.stop_done = np.zeros(n, dtype=bool)
        self.stop_time = np.full(n, np.inf)
        self.stopped_for = np.zeros(n)  # seconds below STOPPED_SPEED_MS (gridlock metric)
        self.starve_s = np.zeros(n)  # seconds at the head of the queue held only by cleared conflicting traffic
        # scenario hooks (see spawn / set_speed_override): inactive for background vehicles
        self.ignore_signals = np.zeros(n, dtype=bool)
        self.speed_override = np.full(n, np.nan)
        self.override_decel = np.full(n, IDM_COMFORT_DECEL)
        self.rng = rng
        self._time = 0.0
        self.routes: list[list[int]] = [[] for _ in range(n)]
        self.path = np.zeros((n, PATH_SLOTS), np.int64)
        for i in range(n):
            self.routes[i] = [int(self.lane[i])]
            self._refill(i)
        self.accel = np.zeros(n)
        self._update_pose()

    def _new_destination(self, frm: int) -> list[int]:
        """Lanes from ``frm`` to a random destination ≥ 150 m away that is not a dead end.

        On maps with dead ends (foreign highway-env networks, whose exits leave the map) a vehicle
        at a dead end re-enters at a random entry lane, as highway-env's own traffic respawns.
        """
        t = self.table
        d = t.dist[frm, t.road_lanes]
        ok = np.isfinite(d) & (t.road_lanes != frm) & t.continues
        reach = t.road_lanes[ok & (d > 150.0)]
        if len(reach) == 0:
            reach = t.road_lanes[ok]
        if len(reach) == 0:
            return [int(t.entries[self.rng.integers(len(t.entries))])]
        dest = int(reach[self.rng.integers(len(reach))])
        return t.path(frm, dest)

    def _refill(self, i: int) -> None:
        r = self.routes[i]
        while len(r) < PATH_SLOTS:
            r.extend(self._new_destination(r[-1]))
        self.path[i] = r[:PATH_SLOTS]

    # --- scenario hooks ------------------------------------------------------------------------
    def spawn(
        self,
        lane: int,
        s: float,
        v: float,
        path_lanes=(),
        kind: int = 0,
        ignore_signals: bool = False,
        speed_override: float | None = None,
        override_decel: float = IDM_COMFORT_DECEL,
    ) -> int:
        """Append one vehicle at arc length ``s`` on ``lane`` with speed ``v``; returns its index.

        ``path_lanes``: the lanes it drives after ``lane`` (each a successor of the one before; a
        leading ``lane`` itself is dropped); the path is then continued to random destinations like
        every background vehicle's. ``kind`` indexes :data:`VEHICLE_TYPES`; the vehicle drives at the
        lane speed (speed factor 1). ``ignore_signals``: it enters junctions regardless of lights and
        stop signs (still yielding to vehicles cleared inside and to bodies on its path) and wins
        every priority contest. ``speed_override``: see :meth:`set_speed_override`. Uses no random
        draw unless the given path is shorter than the path buffer, so spawning is deterministic.
        Only scenarios spawn vehicles; :meth:`reset` drops them.
        """
        cm = self.cmap
        lane = int(lane)
        if not 0 <= lane < cm.num_lanes:
            raise ValueError(f"spawn: lane {lane} out of range [0, {cm.num_lanes})")
        if not 0 <= int(kind) < len(VEHICLE_TYPES):
            raise ValueError(f"spawn: kind must be in [0, {len(VEHICLE_TYPES)}), got {kind!r}")
        path = [int(p) for p in path_lanes]
        if path and path[0] == lane:
            path = path[1:]
        prev = lane
        for p in path:
            if p not in cm.successors(prev):
                raise ValueError(f"spawn: lane {p} does not follow lane {prev}")
            prev = p
        if not hasattr(self, "rng"):
            raise RuntimeError("spawn: call reset() first")
        i = self.n
        _, length, width, _, _ = VEHICLE_TYPES[int(kind)]
        grant = lane if cm.lane_junction[lane] >= 0 else -1  # already inside: cleared
        append = {
            "lane": lane, "s": float(s), "v": max(float(v), 0.0), "kind": int(kind), "length": length,
            "width": width, "speed_factor": 1.0, "prev_lane": -1, "grant": grant, "stop_done": False,
            "stop_time": np.inf, "stopped_for": 0.0, "starve_s": 0.0, "accel": 0.0, "ignore_signals": bool(ignore_signals),
            "speed_override": np.nan, "override_decel": IDM_COMFORT_DECEL,
        }
        for name, value in append.items():
            arr = getattr(self, name)
            setattr(self, name, np.append(arr, np.array([value], dtype=arr.dtype)))
        self.path = np.vstack([self.path, np.zeros((1, PATH_SLOTS), np.int64)])
        self.routes.append([lane] + path)
        self.n += 1
        self._refill(i)
        if speed_override is not None:
            self.set_speed_override(i, speed_override, override_decel)
        self._update_pose()
        return i

    def set_speed_override(self, idx, speed, decel: float = IDM_COMFORT_DECEL) -> None:
        """Cap the speed of vehicles ``idx`` at ``speed`` (m/s): they track ``min(IDM, speed)``,
        braking towards it at no more than ``decel`` m/s² (every IDM safety term still applies, so
        an overridden vehicle never drives into anyone). ``speed = 0`` is a forced stop."""
        self.speed_override[idx] = np.maximum(np.asarray(speed, float), 0.0)
        self.override_decel[idx] = float(decel)

    def clear_overrides(self, idx) -> None:
        """Vehicles ``idx`` become ordinary background traffic again."""
        self.speed_override[idx] = np.nan
        self.override_decel[idx] = IDM_COMFORT_DECEL
        self.ignore_signals[idx] = False

    # --- geometry ----------------------------------------------------------------------------
    def _update_pose(self) -> None:
        self.xy, self.yaw = self.cmap.position(self.lane, self.s)
        # built once per tick (a new array, so earlier ticks' boxes held in histories stay valid)
        self._boxes = np.column_stack([self.xy, self.yaw, self.length, self.width])

    def boxes(self) -> np.ndarray:
        """(n, 5) [x, y, yaw, length, width] world boxes of this tick (do not modify)."""
        return self._boxes

    def velocity(self) -> np.ndarray:
        return self.v[:, None] * np.column_stack([np.cos(self.yaw), np.sin(self.yaw)])

    def path_offsets(self) -> np.ndarray:
        """off[i, k]: path distance from vehicle i to the start of path[i, k]."""
        lens = self.cmap.lane_length[self.path]
        off = np.zeros_like(lens)
        off[:, 1:] = np.cumsum(lens[:, :-1], axis=1)
        return off - self.s[:, None]

    # --- one tick ----------------------------------------------------------------------------
    def step(
        self,
        dt: float,
        t: float,
        approach_state: np.ndarray,
        obstacles: np.ndarray,
        obstacle_lane: np.ndarray,
        obstacle_s: np.ndarray,
        obstacle_speed: np.ndarray,
        pedestrians: np.ndarray,
    ) -> None:
        """Advance all vehicles by ``dt``; ``t`` is the simulation time (orders stop-sign queues).

        ``approach_state``: per-approach signal state (0 green, 1 yellow, 2 red, 3 uncontrolled).
        ``obstacles``: extra (M, 5) boxes the fleet must not hit (the ego), with their lane / s
        projection (lane -1 if off-road) and speed. ``pedestrians``: (P, 5) boxes.
        """
        if self.n == 0:
            return
        self._time = t
        cm = self.cmap
        path = self.path
        off = self.path_offsets()
        half = self.length / 2.0
        v = self.v

        # ---- 1. path leader: vehicles (and their tails) on the path lanes ahead
        gap_path, dv_path = self._path_leader(off, obstacles, obstacle_lane, obstacle_s, obstacle_speed)

        # ---- 2. geometric net: bodies near the next metres of the path
        look = self._lookahead_points(off)  # (n, S, 2)
        gap_geo, dv_geo = self._geometric_gaps(look, obstacles, obstacle_speed, pedestrians)

        # ---- 3. junction entry
        inside = (obstacle_lane >= 0) & (cm.lane_junction[np.maximum(obstacle_lane, 0)] >= 0)
        self.others_inside = (obstacle_lane[inside], obstacle_s[inside] - obstacles[inside, 3] / 2.0)
        gap_stop = self._junction_gaps(off, approach_state, gap_path, dt)

        # ---- 4. speed limits of this and the next lanes
        v0 = cm.lane_speed[path[:, 0]] * self.speed_factor
        for k in (1, 2):
            vk = cm.lane_speed[path[:, k]] * self.speed_factor
            dist = np.maximum(off[:, k] - half, 0.0)
            v0 = np.minimum(v0, np.sqrt(vk**2 + 2.0 * IDM_COMFORT_DECEL * dist))

        self.last_gaps = (gap_path, gap_geo, gap_stop)
        a = _idm(v, v0, gap_path, dv_path)
        a = np.minimum(a, _idm(v, v0, gap_geo, dv_geo))
        a = np.minimum(a, _idm(v, v0, gap_stop, v))
        a = np.clip(a, -MAX_DECEL, IDM_ACCEL)
        ov = np.isfinite(self.speed_override)
        if ov.any():  # scenario hook: track min(IDM, override), braking at most override_decel
            a[ov] = np.minimum(a[ov], np.maximum((self.speed_override[ov] - v[ov]) / dt, -self.override_decel[ov]))
        v_new = np.maximum(v + a * dt, 0.0)
        ds = v_new * dt
        # hard clamp: never advance into the leader or past a stop line we may not cross
        room = np.minimum(np.minimum(gap_path, gap_stop), gap_geo) - 0.25
        ds = np.minimum(ds, np.maximum(room, 0.0))
        v_new = np.minimum(v_new, ds / dt)
        self.accel = (v_new - v) / dt
        self.v = v_new
        self.s = self.s + ds
        self.stopped_for = np.where(v_new < STOPPED_SPEED_MS, self.stopped_for + dt, 0.0)
        self._advance_lanes()
        self._update_pose()

    def _path_leader(self, off, obstacles, obstacle_lane, obstacle_s, obstacle_speed):
        """Gap to the nearest body ahead on the lane path and the closing speed.

        Every body is an entry (lane, s); a vehicle whose tail still hangs over its previous lane
        is entered there too. Entries sorted by ``lane · KEY + s`` let one ``searchsorted`` find
        the first entry ahead on each path slot of every vehicle.
        """
        cm = self.cmap
        n = self.n
        half = self.length / 2.0
        hang = self.s - half < 0.0
        ent_lane = np.concatenate([self.lane, self.prev_lane[hang], obstacle_lane])
        ent_s = np.concatenate([self.s, self.s[hang] + cm.lane_length[self.prev_lane[hang]], obstacle_s])
        ent_half = np.concatenate([half, half[hang], obstacles[:, 3] / 2.0 if len(obstacles) else np.zeros(0)])
        ent_v = np.concatenate([self.v, self.v[hang], obstacle_speed])
        keep = ent_lane >= 0
        key = ent_lane[keep] * _KEY + ent_s[keep]
        order = np.argsort(key, kind="stable")
        key = key[order]
        e_lane = ent_lane[keep][order]
        e_s, e_half, e_v = ent_s[keep][order], ent_half[keep][order], ent_v[keep][order]
        # query: on slot 0 strictly ahead of ourselves, on later slots from the lane start
        q_s = np.zeros((n, PATH_SLOTS))
        q_s[:, 0] = self.s + 1e-6
        q = self.path * _KEY + q_s
        idx = np.searchsorted(key, q.ravel(), side="left").reshape(n, PATH_SLOTS)
        idx_c = np.minimum(idx, len(key) - 1)
        hit = (idx < len(key)) & (e_lane[idx_c] == self.path)
        d = np.where(hit, off + e_s[idx_c], np.inf)
        k = np.argmin(d, axis=1)
        rows = np.arange(n)
        j = idx_c[rows, k]
        found = hit[rows, k]
        gap = np.where(found, d[rows, k] - half - e_half[j], np.inf)
        dv = np.where(found, self.v - e_v[j], 0.0)
        return gap, dv

    def _lookahead_points(self, off: np.ndarray) -> np.ndarray:
        """World points at LOOKAHEAD_SAMPLES_M ahead of each front bumper along the path."""
        cm = self.cmap
        n = self.n
        target = self.length[:, None] / 2.0 + LOOKAHEAD_SAMPLES_M[None, :]  # path distance from centre
        # which slot holds each target distance: off[:, k] <= target < off[:, k+1]
        k = (off[:, None, :] <= target[:, :, None]).sum(axis=2) - 1  # (n, S)
        k = np.clip(k, 0, PATH_SLOTS - 1)
        rows = np.arange(n)[:, None]
        lane = self.path[rows, k]
        s = target - off[rows, k]
        xy, _ = cm.position(lane, s)
        return xy

    def _geometric_gaps(self, look, obstacles, obstacle_speed, pedestrians):
        """Distance along the path to the first body within reach of it, and the closing speed.

        Bodies are our vehicles, the extra obstacles (the ego) and the pedestrians on the road.
        Each body is its centre segment (rear to front, shortened by half its width) plus a radius;
        a look-ahead point of vehicle i is blocked when it lies within i's half width + that radius.
        """
        n = self.n
        gap = np.full(n, np.inf)
        dv = np.zeros(n)
        m_o, m_p = len(obstacles), len(pedestrians)
        B = np.concatenate([self.boxes(), obstacles, pedestrians]) if (m_o or m_p) else self.boxes()
        spd = np.concatenate([self.v, obstacle_speed, np.zeros(m_p)]) if (m_o or m_p) else self.v
        clr = np.concatenate([np.full(n + m_o, VEH_CLEARANCE_M), np.full(m_p, PED_CLEARANCE_M)])
        pairs = cKDTree(B[:, :2]).query_pairs(LOOKAHEAD_SAMPLES_M[-1] + 12.0, output_type="ndarray")
        if len(pairs) == 0:
            return gap, dv
        ii = np.concatenate([pairs[:, 0], pairs[:, 1]])
        jj = np.concatenate([pairs[:, 1], pairs[:, 0]])
        sel = ii < n  # the first n bodies are our vehicles
        ii, jj = ii[sel], jj[sel]
        if len(ii) == 0:
            return gap, dv
        # body segments, once per body
        cs = np.column_stack([np.cos(B[:, 2]), np.sin(B[:, 2])])
        hl = np.maximum(B[:, 3] - B[:, 4], 0.0)[:, None] / 2.0
        a_all = B[:, :2] - cs * hl
        ab_all = 2.0 * cs * hl
        ab2_all = np.maximum(4.0 * hl[:, 0] ** 2, 1e-9)
        a, ab = a_all[jj][:, None, :], ab_all[jj][:, None, :]
        rel = look[ii] - a  # (m, S, 2)
        t = np.clip((rel * ab).sum(2) / ab2_all[jj][:, None], 0.0, 1.0)
        d = rel - t[..., None] * ab
        dist2 = (d * d).sum(2)
        reach = self.width[ii] / 2.0 + B[jj, 4] / 2.0 + clr[jj]
        hit = dist2 < (reach * reach)[:, None]
        # ignore moving oncoming bodies beside us (e.g. on curves): heading differs > 150°
        cos_rel = cs[jj, 0] * cs[ii, 0] + cs[jj, 1] * cs[ii, 1]
        hit &= ~((cos_rel < _COS_ONCOMING) & (spd[jj] > 0.5))[:, None]
        any_hit = hit.any(1)
        if not any_hit.any():
            return gap, dv
        first = np.argmax(hit[any_hit], axis=1)
        g = LOOKAHEAD_SAMPLES_M[first] - 1.0
        ii_ok, jj_ok = ii[any_hit], jj[any_hit]
        along = spd[jj_ok] * cos_rel[any_hit]  # the body's speed along our heading
        order = np.lexsort((-g, ii_ok))  # per vehicle, its smallest gap is written last
        gap[ii_ok[order]] = g[order]
        dv[ii_ok[order]] = self.v[ii_ok[order]] - np.maximum(along[order], 0.0)
        return gap, dv

    def held_by_others(self, conn: np.ndarray) -> np.ndarray:
        """Whether a clearance onto each connector in ``conn`` is refused now for the bodies of
        :attr:`others_inside` (the ego inside a junction). They block conflicting clearances like a
        holder does: the ego asks no one before it enters, and a vehicle cleared across its path
        would stop at its body and wait while the ego waits for it. Public so that a privileged
        agent's forecast knows those vehicles stay at their line."""
        return self._held_off(np.asarray(conn, np.int64), *self.others_inside)

    def _held_off(self, conn: np.ndarray, h_lane: np.ndarray, h_tail: np.ndarray) -> np.ndarray:
        """Whether a clearance onto each connector in ``conn`` is refused by bodies on connectors
        ``h_lane`` whose tails are at ``h_tail`` along them: one on a conflicting connector whose tail
        has not passed where it clears the conflict (``clear_s``)."""
        if not len(h_lane) or not len(conn):
            return np.zeros(len(conn), bool)
        c, h = conn[:, None], h_lane[None, :]
        return (self.conf.conflict[c, h] & (h_tail[None, :] < self.conf.clear_s[c, h])).any(axis=1)

    def _junction_gaps(self, off: np.ndarray, approach_state: np.ndarray, gap_path: np.ndarray, dt: float) -> np.ndarray:
        """Distance to the stop line for vehicles not cleared to enter their next junction."""
        cm = self.cmap
        n = self.n
        path = self.path
        is_conn = cm.lane_junction[path] >= 0
        is_conn[:, 0] = False  # already inside: the current connector is granted
        pending = is_conn & (path != self.grant[:, None])
        has = pending.any(axis=1)
        k = np.argmax(pending, axis=1)
        rows = np.arange(n)
        conn = path[rows, k]
        dist = off[rows, k] - self.length / 2.0  # front bumper to stop line
        gap = np.where(has, dist, np.inf)

        # release clearance once the tail has left the connector
        held = self.grant >= 0
        on_it = self.lane == self.grant
        tail_out = held & ~on_it & (self.prev_lane == self.grant) & (self.s - self.length / 2.0 > 0.0)
        lost = held & ~on_it & (self.prev_lane != self.grant) & ~(path == self.grant[:, None]).any(axis=1)
        self.grant[tail_out | lost] = -1

        ask = has & (dist < REQUEST_DISTANCE_M) & (self.grant < 0)
        head = np.zeros(n, dtype=bool)  # first in the queue, near the line (where starvation is counted)
        if not ask.any():
            self.starve_s[:] = 0.0
            return gap
        cand = np.nonzero(ask)[0]
        c_lane = conn[cand]
        c_dist = dist[cand]
        c_app = cm.lane_approach[c_lane]
        c_ctrl = cm.approach_control[c_app]
        # stop signs: completed stop
        stopped_here = (c_ctrl == 2) & (self.v[cand] < STOPPED_SPEED_MS) & (c_dist < STOP_SIGN_DISTANCE_M)
        newly = stopped_here & ~self.stop_done[cand]
        self.stop_done[cand[newly]] = True
        self.stop_time[cand[newly]] = self._time
        state = approach_state[c_app]
        can_stop = c_dist > self.v[cand] ** 2 / (2.0 * IDM_COMFORT_DECEL) + 1.0
        ready = np.where(
            c_ctrl == 1,
            (state == 0) | ((state == 1) & ~can_stop),
            np.where(c_ctrl == 2, self.stop_done[cand], True),
        )
        ig = self.ignore_signals[cand] if self.ignore_signals.any() else None
        if ig is not None:  # scenario hook: lights and stop signs do not apply to these vehicles
            ready |= ig
        # must be first in the queue (no body between us and the line) and close to the line
        first = gap_path[cand] > c_dist
        ready &= first
        near = c_dist < np.maximum(self.v[cand] ** 2 / (2.0 * IDM_COMFORT_DECEL) + 6.0, 8.0)
        head[cand] = first & near
        ready &= near if ig is None else (near | ig)
        # exit room
        exit_lane = np.where(k[cand] + 1 < PATH_SLOTS, path[cand, np.minimum(k[cand] + 1, PATH_SLOTS - 1)], -1)
        # an entry onto a priority road (a roundabout's ring) leaves room for one more vehicle behind
        # it: entries then never fill a ring stretch, so the ring can never be full all round and lock
        room_for = np.where(cm.approach_yield[c_app], 2.0 * self.length[cand] + EXIT_ROOM_M, self.length[cand])
        ready &= self._exit_room(path[cand], k[cand] + 1, room_for)
        allowed = ready.copy()  # everything but the traffic cleared inside
        # conflicts with the ego inside a junction and with vehicles holding a clearance
        ready &= ~self.held_by_others(c_lane)
        holders = np.nonzero(self.grant >= 0)[0]
        if len(holders):
            h_lane = self.grant[holders]
            # position of each holder along its granted connector (negative before the line)
            on = self.lane[holders] == h_lane
            after = self.prev_lane[holders] == h_lane
            s_h = np.where(on, self.s[holders], np.where(after, self.s[holders] + cm.lane_length[h_lane], -1.0))
            ready &= ~self._held_off(c_lane, h_lane, s_h - self.length[holders] / 2.0)
        # priority roads (a roundabout's ring): a request from a yielding approach waits while a
        # vehicle of the same junction's priority approach asks for a conflicting connector or the same
        # exit, unless it can no longer stop before the line (it would stand in the ring's way)
        before_yield = ready.copy()
        yields = cm.approach_yield[c_app] & can_stop
        if yields.any():
            pri = np.nonzero(cm.approach_priority[c_app])[0]
            yi = np.nonzero(yields)[0]
            if len(pri):
                ly, lp = c_lane[yi][:, None], c_lane[pri][None, :]
                same_j = cm.lane_junction[ly] == cm.lane_junction[lp]
                cf = self.conf.conflict[ly, lp] | self.conf.conflict[lp, ly] | (exit_lane[yi][:, None] == exit_lane[pri][None, :])
                ready[yi[(same_j & cf).any(axis=1)]] = False
        # starvation: a head vehicle held only by cleared traffic, or by a priority road, long enough
        # reserves the junction (an entry is not starved by a steady stream on the ring either)
        self.starve_s = np.where(head, self.starve_s, 0.0)
        waiting = cand[allowed & ~ready]
        self.starve_s[waiting] += dt
        starved = allowed & (self.starve_s[cand] >= STARVATION_S)
        if starved.any():
            ready |= starved & before_yield  # a starved entry stops yielding
            sl = c_lane[starved]
            cf = self.conf.conflict[c_lane[:, None], sl[None, :]] | self.conf.conflict[sl[:, None], c_lane[None, :]].T
            ready &= starved | ~cf.any(axis=1)
        # priority among ready conflicting candidates
        r_idx = np.nonzero(ready)[0]
        if len(r_idx) > 1:
            rl = c_lane[r_idx]
            move_rank = (cm.lane_movement[rl] == int(RoadOption.LEFT)).astype(float)
            key = np.where(c_ctrl[r_idx] == 2, self.stop_time[cand[r_idx]] * 1e3, move_rank * 1e6 + c_dist[r_idx])
            key = key + cand[r_idx] * 1e-6
            key = np.where(starved[r_idx], key - 1e9, key)  # a starved vehicle goes first
            if ig is not None:  # vehicles ignoring signals take priority over every other request
                key = np.where(ig[r_idx], -1e12 + key, key)
            cf = self.conf.conflict[rl[:, None], rl[None, :]] | self.conf.conflict[rl[None, :], rl[:, None]]
            same_exit = exit_lane[r_idx][:, None] == exit_lane[r_idx][None, :]
            cf |= same_exit & (rl[:, None] != rl[None, :])
            cf |= rl[:, None] == rl[None, :]  # two lanes feeding one connector: one at a time
            np.fill_diagonal(cf, False)
            beaten = (cf & (key[None, :] < key[:, None])).any(axis=1)
            ready[r_idx[beaten]] = False
        go = cand[ready]
        self.starve_s[go] = 0.0
        self.grant[go] = c_lane[ready]
        self.stop_done[go] = False
        self.stop_time[go] = np.inf
        gap[go] = np.inf
        return gap

    def _exit_room(self, paths: np.ndarray, first: np.ndarray, own_length: np.ndarray) -> np.ndarray:
        """Whether each vehicle finds room for itself beyond its next connector: the free road from
        ``paths[:, first]`` (its exit lane, -1: none) on along its path up to the next junction or
        the rear of the first vehicle there, less what vehicles already cleared towards the exit lane
        will take. Counting the lanes after the exit lane matters where a road is a chain of short
        lanes (bends, a roundabout's ring): one vehicle fills an 8 m lane, and a rule that looked at
        that lane alone would lock a ring that still has room."""
        cm = self.cmap
        n = len(first)
        ok = np.ones(n, dtype=bool)
        rows = np.arange(n)
        exit_lane = np.where(first < PATH_SLOTS, paths[rows, np.minimum(first, PATH_SLOTS - 1)], -1)
        valid = exit_lane >= 0
        if not valid.any():
            return ok
        L = cm.num_lanes
        # rear of the last vehicle on each lane
        rear = np.full(L, np.inf)
        np.minimum.at(rear, self.lane, self.s - self.length / 2.0)
        # vehicles holding clearance and not yet on their exit lane count as load on it
        held = np.nonzero((self.grant >= 0) & (self.lane == self.grant))[0]
        load = np.zeros(L)
        if len(held):
            nxt = self._next_after_grant(held)
            np.add.at(load, nxt, self.length[held] + EXIT_ROOM_M)
        need = own_length + EXIT_ROOM_M + load[np.maximum(exit_lane, 0)]
        # free road along the path from the exit lane: whole empty lanes, then the gap on the first
        # occupied one; it ends at the next junction (the connector after that is another request)
        lanes = np.maximum(paths, 0)
        slot = np.arange(PATH_SLOTS)[None, :]
        on_road = (slot >= first[:, None]) & (paths >= 0) & (cm.lane_junction[lanes] < 0)
        stretch = np.cumprod(on_road | (slot < first[:, None]), axis=1).astype(bool) & (slot >= first[:, None])
        occupied = np.isfinite(rear[lanes]) & stretch
        before_occ = np.cumsum(occupied, axis=1) - occupied == 0  # slots up to the first occupied one
        lane_free = np.where(occupied, np.minimum(rear[lanes], cm.lane_length[lanes]), cm.lane_length[lanes])
        free = np.where(stretch & before_occ, lane_free, 0.0).sum(axis=1)
        ends_open = stretch[:, -1] & ~occupied.any(axis=1)  # the known path ends before any vehicle
        free = np.where(ends_open, np.inf, free)
        ok[valid] = (free >= need)[valid]
        return ok

    def _next_after_grant(self, idx: np.ndarray) -> np.ndarray:
        p = self.path[idx]
        k = np.argmax(p == self.grant[idx][:, None], axis=1)
        return p[np.arange(len(idx)), np.minimum(k + 1, PATH_SLOTS - 1)]

    def _advance_lanes(self) -> None:
        cm = self.cmap
        while True:
            over = self.s > cm.lane_length[self.lane]
            if not over.any():
                return
            idx = np.nonzero(over)[0]
            self.s[idx] -= cm.lane_length[self.lane[idx]]
            self.prev_lane[idx] = self.lane[idx]
            for i in idx:
                r = self.routes[i]
                del r[0]
                self._refill(int(i))
            self.lane[idx] = self.path[idx, 0]
