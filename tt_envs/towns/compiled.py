"""A road network compiled once into numpy arrays, so every per-tick map query is vectorized.

highway-env lanes answer one position at a time through Python method calls; the simulator asks
hundreds of such questions per tick. :class:`CompiledMap` samples every lane centre line at ≤ 1 m,
stores the lane graph in CSR form and answers the hot queries (position at arc length, nearest lane,
what comes next on a lane path) on whole arrays. The highway-env ``RoadNetwork`` stays the source of
truth and is kept on the map for users who want it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from highway_env.road.lane import LineType
from highway_env.road.road import RoadNetwork
from scipy.spatial import cKDTree

from tt_envs.constants import RoadOption
from tt_envs.geometry import quads_to_boxes
from tt_envs.towns.build import LaneIndex, TownLayout

#: Centre-line sampling step (m).
SAMPLE_STEP_M = 1.0
CONTROL_CODES = {"none": 0, "signal": 1, "stop": 2}
#: A lane continues onto the lanes starting within this distance of its end (m).
SUCCESSOR_TOLERANCE_M = 0.5


@dataclass(frozen=True)
class Projection:
    """Nearest-lane answer for N query points."""

    lane: np.ndarray  # (N,) int lane id
    s: np.ndarray  # (N,) arc length along that lane
    lateral: np.ndarray  # (N,) signed offset, + = right of the lane direction
    heading: np.ndarray  # (N,) lane heading at s
    distance: np.ndarray  # (N,) |lateral|, metres to the lane centre


class CompiledMap:
    """Array form of a town: lanes, lane graph, junctions, approaches, static obstacles."""

    def __init__(self, network: RoadNetwork, layout: TownLayout) -> None:
        self.network = network
        self.layout = layout
        self.name = layout.name
        self.lanes: list[LaneIndex] = [(a, b, i) for a, tos in network.graph.items() for b, ls in tos.items() for i in range(len(ls))]
        self.lane_id: dict[LaneIndex, int] = {idx: k for k, idx in enumerate(self.lanes)}
        L = len(self.lanes)
        objs = [network.get_lane(idx) for idx in self.lanes]

        pts, starts, counts = [], np.zeros(L, np.int64), np.zeros(L, np.int64)
        length = np.zeros(L)
        width = np.zeros(L)
        speed = np.zeros(L)
        total = 0
        for k, lane in enumerate(objs):
            n = max(int(math.ceil(lane.length / SAMPLE_STEP_M)) + 1, 2)
            s = np.linspace(0.0, lane.length, n)
            pts.append(np.array([lane.position(float(si), 0.0) for si in s]))
            starts[k], counts[k] = total, n
            total += n
            length[k] = lane.length
            width[k] = float(lane.width_at(0.0))
            speed[k] = float(getattr(lane, "speed_limit", 20.0) or 20.0)
        self.pts = np.concatenate(pts).astype(np.float64)
        self.lane_start, self.lane_count, self.lane_length = starts, counts, length
        self.lane_ds = length / (counts - 1)
        self.lane_width, self.lane_speed = width, speed
        self.sample_lane = np.repeat(np.arange(L), counts)
        self.sample_s = np.concatenate([np.linspace(0.0, length[k], counts[k]) for k in range(L)])
        d = np.diff(self.pts, axis=0)
        seg_h = np.arctan2(d[:, 1], d[:, 0])
        last = starts + counts - 1
        hdg = np.empty(total)
        hdg[:-1] = seg_h
        hdg[last] = hdg[last - 1]  # a lane's last sample keeps its last segment's heading
        self.sample_heading = hdg

        # lane semantics
        self.lane_is_connector = np.array([layout.lane_kind.get(i, "road") == "connector" for i in self.lanes])
        self.lane_junction = np.array([layout.lane_junction.get(i, -1) for i in self.lanes], np.int64)
        self.lane_movement = np.array([layout.lane_movement.get(i, int(RoadOption.LANEFOLLOW)) for i in self.lanes], np.int64)
        self.lane_approach = np.array([layout.lane_approach.get(i, -1) for i in self.lanes], np.int64)

        # lane graph (CSR): successors start where a lane ends
        # highway-env links every lane ending at node b to every lane starting there; a vehicle can
        # only continue onto lanes that start where its lane ends, so keep the geometric successors
        succ: list[list[int]] = [[] for _ in range(L)]
        first_pt = self.pts[starts]
        last_pt = self.pts[starts + counts - 1]
        for k, (a, b, _i) in enumerate(self.lanes):
            cand = [self.lane_id[(b, c, i)] for c, ls in network.graph.get(b, {}).items() for i in range(len(ls))]
            if not cand:
                continue
            gap = np.linalg.norm(first_pt[cand] - last_pt[k], axis=1)
            succ[k] = [c for c, g in zip(cand, gap) if g <= SUCCESSOR_TOLERANCE_M]
        self.succ_ptr = np.concatenate([[0], np.cumsum([len(s) for s in succ])]).astype(np.int64)
        self.succ = np.array([j for s in succ for j in s], np.int64)
        pred: list[list[int]] = [[] for _ in range(L)]
        for k, s in enumerate(succ):
            for j in s:
                pred[j].append(k)
        self.pred_ptr = np.concatenate([[0], np.cumsum([len(p) for p in pred])]).astype(np.int64)
        self.pred = np.array([j for p in pred for j in p], np.int64)

        # same-direction neighbours on the same highway-env road (from, to): index ± 1
        self.left_neighbor = np.full(L, -1, np.int64)
        self.right_neighbor = np.full(L, -1, np.int64)
        for k, (a, b, i) in enumerate(self.lanes):
            if self.lane_is_connector[k]:
                continue
            if (a, b, i - 1) in self.lane_id:
                self.left_neighbor[k] = self.lane_id[(a, b, i - 1)]
            if (a, b, i + 1) in self.lane_id:
                self.right_neighbor[k] = self.lane_id[(a, b, i + 1)]

        # the approach a road lane ends at (its stop line), -1 where it ends at a bend
        self.lane_end_approach = np.full(L, -1, np.int64)
        for ap in layout.approaches:
            for idx in ap.lanes:
                self.lane_end_approach[self.lane_id[idx]] = ap.id

        # junctions and approaches
        J = layout.junctions
        self.junction_center = np.array([j.center for j in J]).reshape(-1, 2)
        self.junction_radius = np.array([j.radius for j in J])
        self.junction_control = np.array([CONTROL_CODES[j.control] for j in J], np.int64)
        A = layout.approaches
        self.approach_junction = np.array([a.junction for a in A], np.int64)
        self.approach_group = np.array([a.group for a in A], np.int64)
        self.approach_stop_line = np.array([a.stop_line for a in A]).reshape(-1, 2, 2)
        self.approach_direction = np.array([a.direction for a in A]).reshape(-1, 2)
        self.approach_trigger = np.array([a.trigger_area for a in A]).reshape(-1, 4, 2)
        self.approach_trigger_box = quads_to_boxes(self.approach_trigger)  # (A, 5) oriented boxes
        self.approach_control = self.junction_control[self.approach_junction] if len(A) else np.zeros(0, np.int64)
        # priority roads: at an uncontrolled junction with one, the other approaches yield to it
        self.approach_priority = np.array([a.priority for a in A], bool).reshape(-1)
        has_priority = np.zeros(len(J), bool)
        has_priority[self.approach_junction[self.approach_priority]] = True
        self.approach_yield = (~self.approach_priority & (self.approach_control == 0)
                               & has_priority[self.approach_junction]) if len(A) else np.zeros(0, bool)
        self.buildings = layout.buildings
        self.poles = layout.poles
        self.static_boxes = np.concatenate([layout.buildings.reshape(-1, 5), layout.poles.reshape(-1, 5)])
        self._tree = cKDTree(self.pts)
        self.bounds = (
            float(self.pts[:, 0].min()) - 60.0,
            float(self.pts[:, 1].min()) - 60.0,
            float(self.pts[:, 0].max()) + 60.0,
            float(self.pts[:, 1].max()) + 60.0,
        )

    @property
    def num_lanes(self) -> int:
        return len(self.lanes)

    def successors(self, lane: int) -> np.ndarray:
        return self.succ[self.succ_ptr[lane] : self.succ_ptr[lane + 1]]

    def predecessors(self, lane: int) -> np.ndarray:
        return self.pred[self.pred_ptr[lane] : self.pred_ptr[lane + 1]]

    # --- hot queries --------------------------------------------------------------------------
    def position(self, lane: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World (x, y) and heading at arc length ``s`` on ``lane`` (arrays), clamped to the lane."""
        ds = self.lane_ds[lane]
        u = np.clip(s, 0.0, self.lane_length[lane]) / ds
        i = np.minimum(u.astype(np.int64), self.lane_count[lane] - 2)
        frac = (u - i)[..., None]
        g = self.lane_start[lane] + i
        xy = self.pts[g] * (1.0 - frac) + self.pts[g + 1] * frac
        return xy, self.sample_heading[g]

    def project(self, xy: np.ndarray, yaw: np.ndarray | None = None, k: int = 8) -> Projection:
        """Nearest lane centre to each point; with ``yaw``, prefer lanes heading within 90° of it."""
        xy = np.atleast_2d(np.asarray(xy, dtype=np.float64))
        k = min(k, len(self.pts))
        dist, idx = self._tree.query(xy, k=k)
        dist, idx = dist.reshape(len(xy), k), idx.reshape(len(xy), k)
        if yaw is not None:
            dh = np.abs(np.angle(np.exp(1j * (self.sample_heading[idx] - np.asarray(yaw, float).reshape(-1, 1)))))
            dist = dist + (dh > math.pi / 2) * 1000.0
        best = idx[np.arange(len(xy)), np.argmin(dist, axis=1)]
        lane = self.sample_lane[best]
        # refine on the segment that starts or ends at the best sample
        g0 = np.clip(best - 1, self.lane_start[lane], None)
        g1 = np.minimum(best + 1, self.lane_start[lane] + self.lane_count[lane] - 1)
        a, b = self.pts[g0], self.pts[g1]
        ab = b - a
        t = np.clip(((xy - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-12), 0.0, 1.0)
        foot = a + ab * t[:, None]
        h = np.arctan2(ab[:, 1], ab[:, 0])
        rel = xy - foot
        lateral = -np.sin(h) * rel[:, 0] + np.cos(h) * rel[:, 1]
        s = self.sample_s[g0] + t * np.hypot(ab[:, 0], ab[:, 1])
        # points beyond the lane ends: the along-lane component is not part of the lateral distance
        return Projection(lane, s, lateral, h, np.abs(lateral))

    def in_junction(self, xy: np.ndarray) -> np.ndarray:
        """Junction id containing each point (disc test), -1 if none."""
        xy = np.atleast_2d(xy)
        if len(self.junction_center) == 0:
            return np.full(len(xy), -1, np.int64)
        d = np.linalg.norm(xy[:, None, :] - self.junction_center[None], axis=2)
        inside = d < self.junction_radius[None]
        return np.where(inside.any(1), np.argmax(inside, axis=1), -1)

    # --- drawing ------------------------------------------------------------------------------
    def lane_polyline(self, lane: int) -> np.ndarray:
        return self.pts[self.lane_start[lane] : self.lane_start[lane] + self.lane_count[lane]]

    def lane_boundaries(self, lane: int) -> tuple[np.ndarray, np.ndarray]:
        """Left and right boundary polylines of a lane."""
        p = self.lane_polyline(lane)
        h = self.sample_heading[self.lane_start[lane] : self.lane_start[lane] + self.lane_count[lane]]
        n = np.stack([-np.sin(h), np.cos(h)], axis=1) * (self.lane_width[lane] / 2.0)
        return p - n, p + n

    @cached_property
    def marking_polylines(self) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """(solid, broken) lane-marking polylines from highway-env's line types."""
        solid, broken = [], []
        for k, idx in enumerate(self.lanes):
            lane = self.network.get_lane(idx)
            types = getattr(lane, "line_types", None) or (LineType.NONE, LineType.NONE)
            left, right = self.lane_boundaries(k)
            for t, line in zip(types, (left, right)):
                if t in (LineType.CONTINUOUS, LineType.CONTINUOUS_LINE):
                    solid.append(line)
                elif t == LineType.STRIPED:
                    broken.append(line)
        return solid, broken

    def lane_polygons(self) -> list[np.ndarray]:
        polys = []
        for k in range(self.num_lanes):
            left, right = self.lane_boundaries(k)
            polys.append(np.concatenate([left, right[::-1]]))
        return polys

