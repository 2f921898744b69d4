"""Pedestrians walking the town's sidewalk graph, as a struct of arrays.

Why our own model: highway-env simulates vehicles only. Its ``Road`` holds ``Vehicle`` s and static
``RoadObject`` s (``Obstacle``, ``Landmark``); it has no pedestrians, no sidewalks, no crosswalks and
nothing like CARLA's walker AI. ThinkTwice/Roach need them (pedestrian collisions in the score, the
pedestrian BEV channels, scenario 3 and the "pedestrian ahead" reward term), so this module walks
pedestrians over the sidewalk graph that :mod:`tt_envs.towns.build` lays out. One Python object per
pedestrian would cost far more per tick than the whole vehicle simulation, so the crowd is a handful
of numpy arrays and every tick is a fixed number of whole-array operations; Python runs only for the
few pedestrians that reach a node or start a crossing that tick, and then for all of them at once.

Model. Each pedestrian walks a straight *segment*: ``xy = seg_start + seg_dir · s`` with ``s`` the
distance walked on it (0 … ``seg_len``). On a sidewalk edge the segment runs from where the
pedestrian is to the far node of the edge shifted by its lateral offset (``lateral``, + = right of
the walking direction, |lateral| ≤ 0.6 m), so the path is continuous at corners and stays within
0.6 m of the edge's centre line. At a node it picks a random next edge (never straight back unless
the node is a dead end). A crosswalk edge is entered by stopping at the kerb (``waiting``) until the
crosswalk's ``walk_allowed`` and no vehicle would reach the crossing within ``gap_s`` seconds (gap
acceptance, see :func:`gap_clear`); on the crosswalk it walks ``crossing_speed_factor`` faster and
never stops. Jaywalkers (``jaywalker``, a ``jaywalk_share`` of the crowd) at rate ``jaywalk_rate``
(1/s) cross mid-block, perpendicular to the road, from an along-road sidewalk edge to the opposite
sidewalk edge (precomputed from the geometry, :attr:`PedestrianCrowd.opposite_edge`), only when no
vehicle would reach the crossing within ``jaywalk_gap_s``; they then walk on along the opposite side.

Determinism: every random draw comes from the generator given at construction / :meth:`reset`, in a
fixed order, so the same seed and the same inputs give the same trajectories bit for bit.
"""

from __future__ import annotations


import numpy as np

#: Lateral offset range from the sidewalk centre line (m).
LATERAL_MAX_M = 0.6
#: Body size range (m); pedestrians are ~0.5 × 0.5 m.
BODY_SIZE_M = (0.45, 0.6)
#: Speed multipliers on a crosswalk and while jaywalking.
CROSSING_SPEED_FACTOR = 1.2
JAYWALK_SPEED_FACTOR = 1.3
#: Gap acceptance horizons (s): crosswalks and mid-block crossings.
GAP_S = 3.0
JAYWALK_GAP_S = 4.0
#: Share of the crowd that jaywalks (crosses away from crosswalks), the world's default.
JAYWALK_SHARE = 0.05
#: Speed assumed for vehicles when the caller gives none (m/s): conservative.
DEFAULT_VEHICLE_SPEED_MS = 8.0
#: Half width of the walking corridor used for gap acceptance (m): body plus a margin.
CORRIDOR_HALF_M = 0.6
#: Opposite-sidewalk search: perpendicular distance range (m) and minimum parallelism |cos|.
OPPOSITE_RANGE_M = (3.0, 25.0)
OPPOSITE_MIN_COS = 0.985
#: A jaywalk starts and ends at least this far from the ends of both sidewalk edges (m).
JAYWALK_END_MARGIN_M = 6.0


def gap_clear(
    p0: np.ndarray,
    p1: np.ndarray,
    vehicle_boxes: np.ndarray,
    vehicle_speeds: np.ndarray | None,
    horizon_s: float,
    corridor_half: float = CORRIDOR_HALF_M,
    default_speed: float = DEFAULT_VEHICLE_SPEED_MS,
) -> np.ndarray:
    """(K,) bool: may a pedestrian walk the segments p0 → p1 (K, 2) now?

    False when a vehicle box overlaps the corridor (segment ± ``corridor_half``) or is heading towards
    it and would reach it within ``horizon_s`` at the point where it would cross it. Vehicles are
    (M, 5) world boxes ``[x, y, yaw, length, width]``; speeds (M,) default to ``default_speed``.
    """
    K = len(p0)
    vb = np.asarray(vehicle_boxes, dtype=float).reshape(-1, 5)
    if K == 0 or len(vb) == 0:
        return np.ones(K, bool)
    v = np.full(len(vb), default_speed) if vehicle_speeds is None else np.abs(np.asarray(vehicle_speeds, float))
    c = p1 - p0
    lc = np.maximum(np.hypot(c[:, 0], c[:, 1]), 1e-9)
    cu = c / lc[:, None]  # (K, 2) along the crossing
    hx, hy = np.cos(vb[:, 2]), np.sin(vb[:, 2])  # (M,)
    rx = vb[None, :, 0] - p0[:, 0:1]
    ry = vb[None, :, 1] - p0[:, 1:2]
    cx, cy = cu[:, 0:1], cu[:, 1:2]
    along = rx * cx + ry * cy  # (K, M) vehicle centre along the crossing
    perp = ry * cx - rx * cy  # signed distance from the crossing line (normal (-cy, cx))
    va = hx[None] * cx + hy[None] * cy  # heading · along
    vn = hy[None] * cx - hx[None] * cy  # heading · normal
    ava, avn = np.abs(va), np.abs(vn)
    hl, hw = vb[None, :, 3] * 0.5, vb[None, :, 4] * 0.5
    ext_n = avn * hl + ava * hw  # box half extent across the crossing line
    ext_a = ava * hl + avn * hw  # and along it
    gap = np.abs(perp) - ext_n - corridor_half  # free distance to the corridor
    closing = -np.sign(perp) * vn * v[None]  # > 0: moving towards the crossing line
    t_hit = np.where(closing > 0.05, np.maximum(gap, 0.0) / np.maximum(closing, 1e-9), np.inf)
    along_hit = along + va * v[None] * np.minimum(t_hit, horizon_s)
    inside = (along_hit > -ext_a - corridor_half) & (along_hit < lc[:, None] + ext_a + corridor_half)
    overlap = (gap <= 0.0) & (along > -ext_a - corridor_half) & (along < lc[:, None] + ext_a + corridor_half)
    danger = overlap | ((t_hit < horizon_s) & inside)
    return ~danger.any(axis=1)


class PedestrianCrowd:
    """``n`` pedestrians on the sidewalks of a compiled town (struct of arrays).

    State arrays (length n): ``edge`` current sidewalk edge (the target edge while jaywalking),
    ``direction`` ±1 (+1 walks edge node 0 → node 1), ``s`` metres walked on the current segment,
    ``seg_start`` (n, 2), ``seg_dir`` (n, 2), ``seg_len``, ``seg_yaw`` the segment, ``lateral`` offset
    (+ right of travel), ``base_speed`` (drawn from ``speed_range``), ``speed`` current speed
    (0 while waiting), ``waiting`` at a kerb, ``jaywalker`` (tends to jaywalk), ``jaywalking`` (doing it
    now), ``length``/``width`` body size. Derived each step: ``xy`` (n, 2), ``yaw``, ``velocity`` (n, 2).
    """

    def __init__(
        self,
        cmap,
        n: int,
        rng: np.random.Generator,
        jaywalk_share: float = JAYWALK_SHARE,
        speed_range: tuple[float, float] = (0.9, 1.7),
        jaywalk_rate: float = 0.02,
        gap_s: float = GAP_S,
        jaywalk_gap_s: float = JAYWALK_GAP_S,
        crossing_speed_factor: float = CROSSING_SPEED_FACTOR,
        jaywalk_speed_factor: float = JAYWALK_SPEED_FACTOR,
        default_vehicle_speed: float = DEFAULT_VEHICLE_SPEED_MS,
    ) -> None:
        if not 0.0 <= jaywalk_share <= 1.0:
            raise ValueError(f"pedestrians: jaywalk_share must be in [0, 1], got {jaywalk_share!r}")
        if not 0.0 < speed_range[0] <= speed_range[1]:
            raise ValueError(f"pedestrians: speed_range must be 0 < lo <= hi, got {speed_range!r}")
        if jaywalk_rate < 0.0:
            raise ValueError(f"pedestrians: jaywalk_rate must be >= 0, got {jaywalk_rate!r}")
        self.cmap = cmap
        self.jaywalk_share = float(jaywalk_share)
        self.speed_range = (float(speed_range[0]), float(speed_range[1]))
        self.jaywalk_rate = float(jaywalk_rate)
        self.gap_s = float(gap_s)
        self.jaywalk_gap_s = float(jaywalk_gap_s)
        self.crossing_speed_factor = float(crossing_speed_factor)
        self.jaywalk_speed_factor = float(jaywalk_speed_factor)
        self.default_vehicle_speed = float(default_vehicle_speed)
        self._build_graph(cmap.layout)
        self._cap = -1
        self.reset(rng, n)

    # --- static graph -------------------------------------------------------------------------
    def _build_graph(self, lay) -> None:
        nodes = np.asarray(lay.sidewalk_nodes, dtype=float).reshape(-1, 2)
        edges = np.asarray(lay.sidewalk_edges, dtype=np.int64).reshape(-1, 2)
        self.nodes, self.edges = nodes, edges
        self.edge_crosswalk = np.asarray(lay.sidewalk_edge_crosswalk, dtype=np.int64).reshape(-1)
        self.edge_is_crosswalk = self.edge_crosswalk >= 0
        E = len(edges)
        a, b = (nodes[edges[:, 0]], nodes[edges[:, 1]]) if E else (np.zeros((0, 2)), np.zeros((0, 2)))
        vec = b - a
        self.edge_length = np.hypot(vec[:, 0], vec[:, 1])
        self.edge_dir = vec / np.maximum(self.edge_length, 1e-9)[:, None]
        self.edge_normal = np.stack([-self.edge_dir[:, 1], self.edge_dir[:, 0]], axis=1) if E else np.zeros((0, 2))
        # padded node → incident edges table
        Q = len(nodes)
        deg = np.bincount(edges.reshape(-1), minlength=Q) if E else np.zeros(Q, np.int64)
        D = int(deg.max(initial=1))
        table = np.full((Q, max(D, 1)), -1, np.int64)
        fill = np.zeros(Q, np.int64)
        for e, (u, w) in enumerate(edges):
            for node in (u, w):
                table[node, fill[node]] = e
                fill[node] += 1
        self.node_edges, self.node_degree = table, deg
        spawnable = (~self.edge_is_crosswalk) & (self.edge_length > 1.0)
        self.spawn_edges = np.flatnonzero(spawnable)
        w = self.edge_length[self.spawn_edges]
        self._spawn_p = w / w.sum() if len(w) else w
        self.opposite_edge = self._opposite_edges()
        self.jaywalk_edge = self.opposite_edge >= 0

    def _opposite_edges(self) -> np.ndarray:
        """For each along-road sidewalk edge the parallel sidewalk edge across the road, else -1.

        Candidates are non-crosswalk edges parallel within ``OPPOSITE_MIN_COS``, their midpoint
        ``OPPOSITE_RANGE_M`` away across the edge, overlapping it over half the shorter length; the
        nearest wins. The pair must span a road: the middle of the crossing lies on a road (not a
        junction connector) lane, which drops bends and junction corners.
        """
        E = len(self.edges)
        out = np.full(E, -1, np.int64)
        cand = np.flatnonzero((~self.edge_is_crosswalk) & (self.edge_length > 2.0 * JAYWALK_END_MARGIN_M))
        if len(cand) < 2:
            return out
        a = self.nodes[self.edges[cand, 0]]
        mid = a + self.edge_dir[cand] * (self.edge_length[cand] / 2.0)[:, None]
        u = self.edge_dir[cand]
        nrm = self.edge_normal[cand]
        cos = np.abs(u @ u.T)  # (K, K)
        rel = mid[None, :, :] - a[:, None, :]  # other's midpoint relative to my start
        perp = np.abs((rel * nrm[:, None, :]).sum(2))
        # projection of the other edge's ends on my axis → overlap
        oa, ob = self.nodes[self.edges[cand, 0]], self.nodes[self.edges[cand, 1]]
        pa = ((oa[None] - a[:, None]) * u[:, None]).sum(2)
        pb = ((ob[None] - a[:, None]) * u[:, None]).sum(2)
        lo, hi = np.minimum(pa, pb), np.maximum(pa, pb)
        L = self.edge_length[cand]
        overlap = np.minimum(hi, L[:, None]) - np.maximum(lo, 0.0)
        ok = (cos > OPPOSITE_MIN_COS) & (perp > OPPOSITE_RANGE_M[0]) & (perp < OPPOSITE_RANGE_M[1])
        ok &= overlap > 0.5 * np.minimum(L[:, None], L[None, :])
        np.fill_diagonal(ok, False)
        score = np.where(ok, perp, np.inf)
        best = np.argmin(score, axis=1)
        has = np.isfinite(score[np.arange(len(cand)), best])
        if not has.any():
            return out
        i = np.flatnonzero(has)
        j = best[i]
        # the crossing's middle must lie on a road lane
        foot = a[j] + u[j] * ((mid[i] - a[j]) * u[j]).sum(1)[:, None]
        cm = (mid[i] + foot) / 2.0
        pr = self.cmap.project(cm)
        on_road = (pr.distance <= self.cmap.lane_width[pr.lane] / 2.0 + 0.25) & ~self.cmap.lane_is_connector[pr.lane]
        out[cand[i[on_road]]] = cand[j[on_road]]
        return out

    # --- reset ---------------------------------------------------------------------------------
    _FIELDS = (
        ("edge", np.int64, ()),
        ("direction", np.int8, ()),
        ("s", float, ()),
        ("seg_start", float, (2,)),
        ("seg_dir", float, (2,)),
        ("seg_len", float, ()),
        ("seg_yaw", float, ()),
        ("lateral", float, ()),
        ("base_speed", float, ()),
        ("speed", float, ()),
        ("waiting", bool, ()),
        ("jaywalker", bool, ()),
        ("jaywalking", bool, ()),
        ("length", float, ()),
        ("width", float, ()),
        ("xy", float, (2,)),
        ("yaw", float, ()),
        ("velocity", float, (2,)),
    )

    def _alloc(self, n: int) -> None:
        if n > self._cap:
            self._buf = {name: np.zeros((n,) + shape, dtype) for name, dtype, shape in self._FIELDS}
            self._cap = n
        for name, _dtype, _shape in self._FIELDS:
            setattr(self, name, self._buf[name][:n])

    def reset(self, rng: np.random.Generator, n: int | None = None) -> None:
        """Respawn ``n`` pedestrians (default: as many as before) from ``rng``, reusing the arrays."""
        n = self.n if n is None else int(n)
        if n < 0:
            raise ValueError(f"pedestrians: n must be >= 0, got {n!r}")
        if n > 0 and len(self.spawn_edges) == 0:
            raise ValueError(f"pedestrians: town {self.cmap.name!r} has no sidewalks to spawn {n} pedestrians on")
        self.rng = rng
        self.n = n
        self._alloc(n)
        if n == 0:
            self._boxes = np.zeros((0, 5))
            return
        e = self.spawn_edges[rng.choice(len(self.spawn_edges), size=n, p=self._spawn_p)]
        pos = rng.random(n) * self.edge_length[e]
        d = np.where(rng.random(n) < 0.5, 1, -1).astype(np.int8)
        lat = rng.uniform(-LATERAL_MAX_M, LATERAL_MAX_M, n)
        self.base_speed[:] = rng.uniform(self.speed_range[0], self.speed_range[1], n)
        self.jaywalker[:] = rng.random(n) < self.jaywalk_share
        self.length[:] = rng.uniform(*BODY_SIZE_M, n)
        self.width[:] = rng.uniform(*BODY_SIZE_M, n)
        self.edge[:] = e
        self.direction[:] = d
        self.lateral[:] = lat
        self.waiting[:] = False
        self.jaywalking[:] = False
        right = self.edge_normal[e] * (d * lat)[:, None]
        start = self.nodes[self.edges[e, 0]] + self.edge_dir[e] * pos[:, None] + right
        far = self.nodes[np.where(d > 0, self.edges[e, 1], self.edges[e, 0])] + right
        self._set_segment(np.arange(n), start, far)
        self.s[:] = 0.0
        self.speed[:] = self.base_speed
        self._update_pose()

    def place(self, idx, edge, direction, edge_s, lateral=0.0, wait: bool = False) -> None:
        """Put pedestrians ``idx`` on sidewalk ``edge`` at arc length ``edge_s`` (from node 0), heading
        ``direction`` (±1) with ``lateral`` offset, walking (not jaywalking).

        For scenarios and tests; arguments broadcast over ``idx``. On a crosswalk edge they walk across
        it, or with ``wait`` stand there at the kerb until the usual walk-signal and gap checks let
        them go.
        """
        idx = np.atleast_1d(np.asarray(idx, np.int64))
        k = len(idx)
        e = np.broadcast_to(np.asarray(edge, np.int64), (k,)).copy()
        d = np.broadcast_to(np.where(np.asarray(direction) > 0, 1, -1).astype(np.int8), (k,)).copy()
        pos = np.clip(np.broadcast_to(np.asarray(edge_s, float), (k,)), 0.0, self.edge_length[e])
        self.lateral[idx] = np.broadcast_to(np.asarray(lateral, float), (k,))
        self.edge[idx] = e
        self.direction[idx] = d
        self.waiting[idx] = False
        self.jaywalking[idx] = False
        right = self.edge_normal[e] * (d * self.lateral[idx])[:, None]
        start = self.nodes[self.edges[e, 0]] + self.edge_dir[e] * pos[:, None] + right
        self._set_far(idx, e, d, start)
        self.s[idx] = 0.0
        cw = self.edge_is_crosswalk[e]
        self.speed[idx] = self.base_speed[idx] * np.where(cw, self.crossing_speed_factor, 1.0)
        if wait:
            self.waiting[idx] = cw
            self.speed[idx] = np.where(cw, 0.0, self.speed[idx])
        self._update_pose()

    # --- scenario hooks --------------------------------------------------------------------------
    def add(self, edge: int, direction: int, edge_s: float, lateral: float = 0.0, speed: float = 0.0,
            size: tuple[float, float] | None = None, base_speed: float | None = None) -> int:
        """Append one pedestrian on sidewalk ``edge`` (like :meth:`place`) and return its index.

        It stands still (``speed = 0``, never jaywalking on its own) until :meth:`cross` or a
        positive ``speed`` sets it walking; ``size`` (length, width) defaults to the middle of
        :data:`BODY_SIZE_M`, ``base_speed`` (its walking speed afterwards) to the middle of
        ``speed_range``. Existing pedestrians keep their state; :meth:`reset` drops added ones.
        """
        i = self.n
        self._grow(i + 1)
        mid = sum(BODY_SIZE_M) / 2.0
        length, width = size if size is not None else (mid, mid)
        self.length[i], self.width[i] = float(length), float(width)
        self.base_speed[i] = float(base_speed) if base_speed is not None else sum(self.speed_range) / 2.0
        self.jaywalker[i] = False
        self.seg_dir[i] = (1.0, 0.0)
        self.place([i], edge, direction, edge_s, lateral)
        self.speed[i] = max(float(speed), 0.0)
        self._update_pose()
        return i

    def cross(self, idx, target_edge, speed, target_xy=None) -> None:
        """Pedestrians ``idx`` start crossing the road now, straight to sidewalk ``target_edge`` (to
        ``target_xy``, default the foot of their position on that edge), at ``speed`` m/s, without
        gap acceptance; they then walk on along that edge like a jaywalker that has crossed."""
        idx = np.atleast_1d(np.asarray(idx, np.int64))
        f = np.broadcast_to(np.asarray(target_edge, np.int64), idx.shape).copy()
        xy = self.xy[idx].copy()
        if target_xy is None:
            a_f = self.nodes[self.edges[f, 0]]
            s_f = np.clip(((xy - a_f) * self.edge_dir[f]).sum(1), 0.0, self.edge_length[f])
            target = a_f + self.edge_dir[f] * s_f[:, None]
        else:
            target = np.broadcast_to(np.asarray(target_xy, float), (len(idx), 2))
        self.waiting[idx] = False
        self.jaywalking[idx] = True
        self.edge[idx] = f
        self._set_segment(idx, xy, target)
        self.s[idx] = 0.0
        self.speed[idx] = np.broadcast_to(np.asarray(speed, float), idx.shape)
        self._update_pose()

    def _grow(self, n: int) -> None:
        """Resize to ``n`` pedestrians keeping the first ``self.n`` (the buffers grow geometrically)."""
        if n > self._cap:
            cap = max(n, 2 * self._cap, 8)
            buf = {name: np.zeros((cap,) + shape, dtype) for name, dtype, shape in self._FIELDS}
            for name, _dtype, _shape in self._FIELDS:
                buf[name][: self.n] = self._buf[name][: self.n]
            self._buf, self._cap = buf, cap
        self.n = n
        for name, _dtype, _shape in self._FIELDS:
            setattr(self, name, self._buf[name][:n])

    # --- geometry helpers ------------------------------------------------------------------------
    def _set_segment(self, idx: np.ndarray, start: np.ndarray, end: np.ndarray) -> None:
        vec = end - start
        ln = np.hypot(vec[:, 0], vec[:, 1])
        safe = np.maximum(ln, 1e-9)
        dirv = vec / safe[:, None]
        # a zero-length segment keeps the previous heading
        dirv = np.where((ln > 1e-9)[:, None], dirv, self.seg_dir[idx])
        self.seg_start[idx] = start
        self.seg_dir[idx] = dirv
        self.seg_len[idx] = ln
        self.seg_yaw[idx] = np.arctan2(dirv[:, 1], dirv[:, 0])

    def _update_pose(self) -> None:
        np.multiply(self.seg_dir, self.s[:, None], out=self.xy)
        self.xy += self.seg_start
        np.multiply(self.seg_dir, self.speed[:, None], out=self.velocity)
        self.yaw[:] = self.seg_yaw
        # built once per tick (a new array, so earlier ticks' boxes held in histories stay valid)
        self._boxes = np.column_stack([self.xy, self.yaw, self.length, self.width])

    def boxes(self) -> np.ndarray:
        """(n, 5) world boxes ``[x, y, yaw, length, width]`` of this tick (do not modify)."""
        return self._boxes

    @property
    def edge_s(self) -> np.ndarray:
        """(n,) arc length of each pedestrian's projection on its edge, from the edge's node 0."""
        a = self.nodes[self.edges[self.edge, 0]]
        return ((self.xy - a) * self.edge_dir[self.edge]).sum(1)

    def crossing_mask(self) -> np.ndarray:
        """(n,) walking on a crosswalk (waiting at the kerb excluded)."""
        return self.edge_is_crosswalk[self.edge] & ~self.waiting & ~self.jaywalking

    def on_road_mask(self) -> np.ndarray:
        """(n,) on the carriageway: crossing at a crosswalk or jaywalking (vehicles must watch them)."""
        return (self.edge_is_crosswalk[self.edge] & ~self.waiting) | self.jaywalking

    # --- tick ----------------------------------------------------------------------------------
    def step(
        self,
        dt: float,
        t: float = 0.0,
        walk_allowed: np.ndarray | None = None,
        vehicle_boxes: np.ndarray | None = None,
        vehicle_speeds: np.ndarray | None = None,
    ) -> None:
        """Advance every pedestrian by ``dt`` seconds.

        ``walk_allowed`` (C,) bool per crosswalk (None: all allowed) is the signal state at this tick
        (:meth:`~tt_envs.traffic.signals.SignalController.walk_allowed`); ``vehicle_boxes`` (M, 5) and
        optional ``vehicle_speeds`` (M,) feed gap acceptance. ``t`` is accepted for symmetry with the
        other simulation parts; the crowd itself is time-invariant.
        """
        if self.n == 0:
            return
        vb = np.zeros((0, 5)) if vehicle_boxes is None else vehicle_boxes
        # 1. waiting pedestrians step onto the crosswalk when allowed and the gap is clear
        if self.waiting.any():
            idx = np.flatnonzero(self.waiting)
            if walk_allowed is not None:
                idx = idx[np.asarray(walk_allowed, bool)[self.edge_crosswalk[self.edge[idx]]]]
            if len(idx):
                p0 = self.seg_start[idx]
                p1 = p0 + self.seg_dir[idx] * self.seg_len[idx, None]
                go = idx[gap_clear(p0, p1, vb, vehicle_speeds, self.gap_s, default_speed=self.default_vehicle_speed)]
                if len(go):
                    self.waiting[go] = False
                    self.speed[go] = self.base_speed[go] * self.crossing_speed_factor
        # 2. jaywalkers occasionally cross mid-block
        if self.jaywalk_rate > 0.0 and self.jaywalker.any():
            r = self.rng.random(self.n)
            cand = (r < self.jaywalk_rate * dt) & self.jaywalker & ~self.jaywalking & ~self.waiting
            if cand.any():
                cand &= self.jaywalk_edge[self.edge]
                if cand.any():
                    self._start_jaywalk(np.flatnonzero(cand), vb, vehicle_speeds)
        # 3. walk
        self.s += self.speed * dt
        # 4. reach the end of the segment
        arrived = self.s >= self.seg_len
        if arrived.any():
            self._arrive(np.flatnonzero(arrived))
        self._update_pose()

    def _start_jaywalk(self, idx: np.ndarray, vb: np.ndarray, vehicle_speeds) -> None:
        e = self.edge[idx]
        f = self.opposite_edge[e]
        xy = self.seg_start[idx] + self.seg_dir[idx] * self.s[idx, None]
        a_e = self.nodes[self.edges[e, 0]]
        s_e = ((xy - a_e) * self.edge_dir[e]).sum(1)
        a_f = self.nodes[self.edges[f, 0]]
        s_f = ((xy - a_f) * self.edge_dir[f]).sum(1)
        m = JAYWALK_END_MARGIN_M
        ok = (s_e > m) & (s_e < self.edge_length[e] - m) & (s_f > m) & (s_f < self.edge_length[f] - m)
        if not ok.any():
            return
        idx, f, xy, s_f = idx[ok], f[ok], xy[ok], s_f[ok]
        target = a_f[ok] + self.edge_dir[f] * s_f[:, None]
        clear = gap_clear(xy, target, vb, vehicle_speeds, self.jaywalk_gap_s, default_speed=self.default_vehicle_speed)
        if not clear.any():
            return
        idx, f, xy, target = idx[clear], f[clear], xy[clear], target[clear]
        self.jaywalking[idx] = True
        self.edge[idx] = f
        self._set_segment(idx, xy, target)
        self.s[idx] = 0.0
        self.speed[idx] = self.base_speed[idx] * self.jaywalk_speed_factor

    def _arrive(self, idx: np.ndarray) -> None:
        end = self.seg_start[idx] + self.seg_dir[idx] * self.seg_len[idx, None]
        leftover = self.s[idx] - self.seg_len[idx]
        jay = self.jaywalking[idx]
        # pedestrians done jaywalking walk on along the opposite edge in a random direction
        if jay.any():
            j = idx[jay]
            self.jaywalking[j] = False
            d = np.where(self.rng.random(len(j)) < 0.5, 1, -1).astype(np.int8)
            self.direction[j] = d
            self._continue_on_edge(j, self.edge[j], d, end[jay], leftover[jay])
        k = idx[~jay]
        if len(k) == 0:
            return
        e = self.edge[k]
        node = np.where(self.direction[k] > 0, self.edges[e, 1], self.edges[e, 0])
        cand = self.node_edges[node]  # (K, D)
        valid = (cand >= 0) & (cand != e[:, None])
        dead = ~valid.any(1)
        if dead.any():
            valid[dead] = cand[dead] == e[dead, None]
        cnt = valid.sum(1)
        pick = np.minimum((self.rng.random(len(k)) * cnt).astype(np.int64), cnt - 1)
        col = np.argmax(valid & (np.cumsum(valid, axis=1) == (pick + 1)[:, None]), axis=1)
        f = cand[np.arange(len(k)), col]
        d = np.where(self.edges[f, 0] == node, 1, -1).astype(np.int8)
        self.edge[k] = f
        self.direction[k] = d
        cw = self.edge_is_crosswalk[f]
        if cw.any():  # stop at the kerb; the next step decides when to go
            c = k[cw]
            self._set_far(c, f[cw], d[cw], end[~jay][cw])
            self.s[c] = 0.0
            self.speed[c] = 0.0
            self.waiting[c] = True
        if (~cw).any():
            self._continue_on_edge(k[~cw], f[~cw], d[~cw], end[~jay][~cw], leftover[~jay][~cw])

    def _set_far(self, idx: np.ndarray, f: np.ndarray, d: np.ndarray, start: np.ndarray) -> None:
        far = self.nodes[np.where(d > 0, self.edges[f, 1], self.edges[f, 0])]
        far = far + self.edge_normal[f] * (d * self.lateral[idx])[:, None]
        self._set_segment(idx, start, far)

    def _continue_on_edge(self, idx, f, d, start, leftover) -> None:
        self._set_far(idx, f, d, start)
        self.s[idx] = np.minimum(leftover, self.seg_len[idx])
        self.speed[idx] = self.base_speed[idx]
