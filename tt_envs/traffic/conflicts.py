"""Precomputed conflicts between junction connector lanes (crossings, merges, diverges).

Two connectors of one junction conflict when their centre lines come closer than
``CONFLICT_DISTANCE_M`` anywhere; for each ordered pair we keep how far along the second lane a
vehicle must have driven (tail included) before the first lane is free of it. Computed once per
town and cached; the per-tick junction logic only indexes these arrays.
"""

from __future__ import annotations

import numpy as np

from tt_envs.towns.compiled import CompiledMap

#: Centre lines closer than this (m) conflict: the widest vehicle (2.6 m) plus a margin.
CONFLICT_DISTANCE_M = 3.0


class ConnectorConflicts:
    """``conflict[a, b]``: lanes a and b conflict; ``clear_s[a, b]``: s on b past which b no longer blocks a."""

    def __init__(self, cmap: CompiledMap) -> None:
        L = cmap.num_lanes
        self.conflict = np.zeros((L, L), dtype=bool)
        self.clear_s = np.full((L, L), -np.inf)
        conn = np.nonzero(cmap.lane_junction >= 0)[0]
        by_junction: dict[int, list[int]] = {}
        for c in conn:
            by_junction.setdefault(int(cmap.lane_junction[c]), []).append(int(c))
        for lanes in by_junction.values():
            polys = [cmap.lane_polyline(c) for c in lanes]
            svals = [cmap.sample_s[cmap.lane_start[c] : cmap.lane_start[c] + cmap.lane_count[c]] for c in lanes]
            for ia, a in enumerate(lanes):
                for ib, b in enumerate(lanes):
                    if ia == ib:
                        continue
                    d = np.linalg.norm(polys[ia][:, None, :] - polys[ib][None, :, :], axis=2)
                    close_b = (d < CONFLICT_DISTANCE_M).any(axis=0)
                    if close_b.any():
                        self.conflict[a, b] = True
                        self.clear_s[a, b] = float(svals[ib][close_b].max())
