"""Infer a :class:`TownLayout` for a plain highway-env ``RoadNetwork`` so its maps can be driven.

highway-env networks carry lanes only. Junction lanes are recognised from the graph: a lane is a
connector when its start node branches (several outgoing roads) or its end node merges (several
incoming roads); connectors sharing nodes form one uncontrolled junction. Movements come from the
heading change along the lane. There are no signals, sidewalks or buildings.
"""

from __future__ import annotations

import math

import numpy as np
from highway_env.road.road import RoadNetwork

from tt_envs.constants import RoadOption
from tt_envs.towns.build import Approach, Junction, LaneIndex, TownLayout


def _movement(lane) -> int:
    h0, h1 = lane.heading_at(0.0), lane.heading_at(lane.length)
    turn = math.atan2(math.sin(h1 - h0), math.cos(h1 - h0))
    if abs(turn) < math.radians(30):
        return int(RoadOption.STRAIGHT)
    return int(RoadOption.RIGHT) if turn > 0 else int(RoadOption.LEFT)


def layout_from_network(net: RoadNetwork, name: str) -> TownLayout:
    lanes: list[LaneIndex] = [(a, b, i) for a, tos in net.graph.items() for b, ls in tos.items() for i in range(len(ls))]
    incoming: dict[str, set[str]] = {}
    for a, tos in net.graph.items():
        for b in tos:
            incoming.setdefault(b, set()).add(a)
    is_conn = {idx: len(net.graph[idx[0]]) >= 2 or len(incoming.get(idx[1], ())) >= 2 for idx in lanes}
    # union-find over nodes touched by connectors
    parent: dict[str, str] = {}

    def find(x: str) -> str:
        parent.setdefault(x, x)
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for idx, c in is_conn.items():
        if c:
            parent[find(idx[0])] = find(idx[1])
    roots = sorted({find(idx[0]) for idx, c in is_conn.items() if c})
    jid_of = {r: k for k, r in enumerate(roots)}
    kind, junc, move, road, appr = {}, {}, {}, {}, {}
    members: dict[int, list[np.ndarray]] = {k: [] for k in range(len(roots))}
    for idx in lanes:
        lane = net.get_lane(idx)
        if is_conn[idx]:
            j = jid_of[find(idx[0])]
            kind[idx], junc[idx], move[idx] = "connector", j, _movement(lane)
            members[j].extend([lane.position(0.0, 0.0), lane.position(lane.length, 0.0)])
        else:
            kind[idx], junc[idx], move[idx] = "road", -1, int(RoadOption.LANEFOLLOW)
            road[idx] = (idx[0], idx[1])
    junctions: list[Junction] = []
    approaches: list[Approach] = []
    for j in range(len(roots)):
        pts = np.array(members[j])
        c = pts.mean(0)
        r = float(np.linalg.norm(pts - c, axis=1).max())
        ring = np.linspace(0, 2 * math.pi, 16, endpoint=False)
        junctions.append(Junction(j, f"j{j}", c, r, "none", [], c + r * np.stack([np.cos(ring), np.sin(ring)], 1)))
    for idx in lanes:
        if is_conn[idx]:
            continue
        nxt = [(idx[1], b, i) for b, ls in net.graph.get(idx[1], {}).items() for i in range(len(ls))]
        conns = [n for n in nxt if is_conn[n]]
        if not conns:
            continue
        j = junc[conns[0]]
        lane = net.get_lane(idx)
        end = lane.position(lane.length, 0.0)
        h = lane.heading_at(lane.length)
        d = np.array([math.cos(h), math.sin(h)])
        rt = np.array([-d[1], d[0]])
        w = lane.width_at(lane.length)
        line = np.stack([end - rt * w / 2, end + rt * w / 2])
        back = end - d * 6.0
        trig = np.stack([line[0], line[1], back + rt * w / 2, back - rt * w / 2])
        aid = len(approaches)
        approaches.append(Approach(aid, j, (idx[0], idx[1]), [idx], line, d, -1, trig))
        junctions[j].approaches.append(aid)
        for n in conns:
            appr[n] = aid
    return TownLayout(
        name=name,
        description="a highway-env road network",
        lane_kind=kind,
        lane_junction=junc,
        lane_movement=move,
        lane_road=road,
        lane_approach=appr,
        junctions=junctions,
        approaches=approaches,
        crosswalks=[],
        sidewalk_nodes=np.zeros((0, 2)),
        sidewalk_edges=np.zeros((0, 2), np.int64),
        sidewalk_edge_crosswalk=np.zeros(0, np.int64),
        sidewalk_polygons=[],
        buildings=np.zeros((0, 5)),
        poles=np.zeros((0, 5)),
        signal_offsets=np.zeros(len(junctions)),
    )
