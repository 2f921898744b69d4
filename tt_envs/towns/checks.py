"""Map checks: what every town, preset or generated, must satisfy to be drivable and well formed.

:func:`map_problems` returns one line per problem (empty when the town is sound). The checks are
independent of how a town was made, so the presets pass them as well as every generated town:

* the lane graph (successors plus lane changes between same-direction neighbours) is strongly
  connected, so every lane is reachable from every other and no route dead-ends;
* no two junction or bend areas overlap, and every road keeps a lane between the areas at its ends;
* roads do not cross or touch except at their shared nodes (their paved widths stay apart);
* lane widths lie in :data:`LANE_WIDTH_RANGE_M`;
* no connector curves tighter than :data:`MIN_CURVE_RADIUS_M` (a car's turning circle);
* every junction arm with sidewalks has a crosswalk.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from tt_envs.towns.build import min_radius
from tt_envs.towns.compiled import CompiledMap
from tt_envs.towns.spec import TownSpec

__all__ = ["LANE_WIDTH_RANGE_M", "MIN_CURVE_RADIUS_M", "MIN_ROAD_LANE_M", "map_problems"]

LANE_WIDTH_RANGE_M = (2.75, 4.0)
#: Tightest connector radius allowed (m), measured on the 1 m centre-line samples.
MIN_CURVE_RADIUS_M = 5.0
#: Shortest stretch of road lane between the junction areas at its two ends (m).
MIN_ROAD_LANE_M = 5.0


def _segment_distance(p: np.ndarray, q: np.ndarray, r: np.ndarray, s: np.ndarray) -> float:
    """Shortest distance between segments pq and rs (0 if they cross)."""
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    d1, d2, d3, d4 = cross(r, s, p), cross(r, s, q), cross(p, q, r), cross(p, q, s)
    if d1 * d2 < 0 and d3 * d4 < 0:
        return 0.0

    def point_seg(x, a, b):
        ab = b - a
        t = float(np.clip(np.dot(x - a, ab) / max(np.dot(ab, ab), 1e-12), 0.0, 1.0))
        return float(np.linalg.norm(x - (a + t * ab)))

    return min(point_seg(p, r, s), point_seg(q, r, s), point_seg(r, p, q), point_seg(s, p, q))


def map_problems(spec: TownSpec, cmap: CompiledMap) -> list[str]:
    """Problems of town ``spec`` built as ``cmap`` (empty: the town passes every check)."""
    problems: list[str] = []
    lay = cmap.layout
    L = cmap.num_lanes

    # strongly connected lane graph (successors + lane changes)
    rows = [np.repeat(np.arange(L), np.diff(cmap.succ_ptr)), np.arange(L), np.arange(L)]
    cols = [cmap.succ, cmap.left_neighbor, cmap.right_neighbor]
    r = np.concatenate(rows)
    c = np.concatenate(cols)
    keep = c >= 0
    graph = csr_matrix((np.ones(int(keep.sum())), (r[keep], c[keep])), shape=(L, L))
    n_comp, labels = connected_components(graph, directed=True, connection="strong")
    if n_comp != 1:
        sizes = np.bincount(labels)
        problems.append(f"lane graph has {n_comp} strongly connected components (sizes {sorted(sizes.tolist(), reverse=True)[:5]})")

    # node areas: junction boxes and bend arcs must not overlap; roads keep a lane between them
    pos = {n.name: np.array([n.x, n.y]) for n in spec.nodes}
    half = {}
    for rd in spec.roads:
        half[(rd.a, rd.b)] = (rd.lanes_ab + rd.lanes_ba) * spec.lane_width / 2.0
    radius = lay.node_radius
    names = list(pos)
    P = np.array([pos[k] for k in names])
    R = np.array([radius[k] for k in names])
    D = np.linalg.norm(P[:, None] - P[None], axis=2)
    linked = {(a, b) for a, b in half} | {(b, a) for a, b in half}
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            need = R[i] + R[j] + (MIN_ROAD_LANE_M if (names[i], names[j]) in linked else 0.0)
            if D[i, j] < need:
                what = "road between" if (names[i], names[j]) in linked else "areas of"
                problems.append(f"{what} {names[i]} and {names[j]}: {D[i, j]:.1f} m apart, need {need:.1f} m")

    # roads apart except at shared nodes (paved width + sidewalks)
    roads = list(half.items())
    for i in range(len(roads)):
        (a1, b1), h1 = roads[i]
        for j in range(i + 1, len(roads)):
            (a2, b2), h2 = roads[j]
            if {a1, b1} & {a2, b2}:
                continue
            d = _segment_distance(pos[a1], pos[b1], pos[a2], pos[b2])
            need = h1 + h2 + 2 * spec.sidewalk_width
            if d < need:
                problems.append(f"roads {a1}-{b1} and {a2}-{b2} come {d:.1f} m close, need {need:.1f} m")

    lo, hi = LANE_WIDTH_RANGE_M
    bad_w = np.flatnonzero((cmap.lane_width < lo) | (cmap.lane_width > hi))
    if len(bad_w):
        problems.append(f"{len(bad_w)} lanes with widths outside {lo}-{hi} m (e.g. {cmap.lane_width[bad_w[0]]:.2f})")

    for k in np.flatnonzero(cmap.lane_is_connector):
        pts = cmap.lane_polyline(int(k))
        if len(pts) > 3 and (rad := min_radius(pts)) < MIN_CURVE_RADIUS_M:
            problems.append(f"connector {cmap.lanes[k]} turns on a {rad:.1f} m radius (< {MIN_CURVE_RADIUS_M} m)")

    walked = {rd.a: 0 for rd in spec.roads} | {rd.b: 0 for rd in spec.roads}
    for rd in spec.roads:
        if rd.sidewalks:
            walked[rd.a] += 1
            walked[rd.b] += 1
    for j in lay.junctions:
        have = sum(cw.junction == j.id for cw in lay.crosswalks)
        if have != walked[j.name]:
            problems.append(f"junction {j.name}: {have} crosswalks for {walked[j.name]} arms with sidewalks")
    return problems
