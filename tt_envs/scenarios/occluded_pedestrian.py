"""Scenario 3, pedestrian crossing from occlusion (SPEC §4; LB 1.0 DynamicObjectCrossing).

From the episode start a static prop (a parked van / bus-stop box, ``prop_length_m`` × ``prop_width_m``
= 4 × 2 m) stands on the ``side`` (default right) sidewalk ``pedestrian_distance_m`` (default 12 m) of
route past the trigger, and a pedestrian waits right behind it (seen from the ego), hidden. Once the
scenario fires and the ego is within ``trigger_distance_m`` (default 12 m) of the pedestrian, the
pedestrian steps out and crosses the whole road at ``speed_ms`` (default 3 m/s).

The prop is a layout obstacle (``World.scenario_props``: collisions count as layout, traffic avoids
it). The place is moved along the road by a few metres when there is no sidewalk with one across the
road at the preferred one; without any, the scenario ends at its trigger (``reason`` says why).
"""

from __future__ import annotations

import math

import numpy as np

from tt_envs.scenarios.base import index_at_s, param
from tt_envs.scenarios.tools import SidewalkSpot, right_sidewalk_point, sidewalk_spot
from tt_envs.scenarios.walker import CrossingWalkerScenario
from tt_envs.towns.spec import SIDEWALK_WIDTH_M

#: Clearance between the road edge and the prop (m).
PROP_KERB_GAP_M = 0.3
#: The pedestrian stands this far behind the prop's far end (m).
HIDE_GAP_M = 0.8
SHIFTS_M = (0.0, 3.0, -3.0, 6.0, -6.0, 9.0, -9.0)


def opposite_spot(crowd, spot: SidewalkSpot) -> SidewalkSpot:
    """The same place seen from the sidewalk across the road."""
    o = spot.opposite
    a = crowd.nodes[crowd.edges[o, 0]]
    es = float(np.dot(spot.xy - a, crowd.edge_dir[o]))
    foot = a + crowd.edge_dir[o] * es
    return SidewalkSpot(o, es, foot, spot.edge, -spot.outward)


class OccludedPedestrian(CrossingWalkerScenario):
    type_id = 3
    name = "pedestrian_crossing_from_occlusion"

    def configure(self, p) -> None:
        self.distance = param(p, ("pedestrian_distance_m", "distance_m"), 12.0, 0.0, 200.0)
        self.start_distance = param(p, ("trigger_distance_m", "start_distance_m"), 12.0, 1.0, 100.0)
        self.speed = param(p, "speed_ms", 3.0, 0.3, 10.0)
        self.prop_size = (param(p, "prop_length_m", 4.0, 0.5, 15.0), param(p, "prop_width_m", 2.0, 0.3, SIDEWALK_WIDTH_M))
        self.side = str(p.get("side", "right"))
        if self.side not in ("right", "left"):
            raise ValueError(f"scenario 3: side must be 'right' or 'left', got {self.side!r}")

    def setup(self, world) -> None:
        dist, side = self.distance, self.side
        plen, pwid = self.prop_size
        cm, r, crowd = world.cmap, world.route, world.crowd
        base = float(r.s_along[self.trigger_index]) + dist
        spot = None
        for ds in SHIFTS_M:
            k = index_at_s(r, base + ds)
            if cm.lane_is_connector[r.lane[k]] or k <= self.trigger_index:
                continue
            pt, u = right_sidewalk_point(cm, r, k, SIDEWALK_WIDTH_M)
            sp = sidewalk_spot(crowd, pt, u, margin=plen)
            if sp is not None and sp.opposite >= 0:
                spot = sp if side == "right" else opposite_spot(crowd, sp)
                break
        if spot is None:
            self.info["skipped"] = "no sidewalk with one across the road near the place"
            return
        # the prop: on the sidewalk, its inner edge PROP_KERB_GAP_M from the road edge
        k0 = self.trigger_index
        near = k0 + int(np.argmin(np.linalg.norm(r.xy[k0:] - spot.xy, axis=1)))
        u = np.array([math.cos(r.yaw[near]), math.sin(r.yaw[near])])
        inward = SIDEWALK_WIDTH_M / 2.0 - PROP_KERB_GAP_M - pwid / 2.0
        c = spot.xy - spot.outward * inward
        self._props = np.array([[c[0], c[1], math.atan2(u[1], u[0]), plen, pwid]])
        self.info["prop"] = tuple(map(float, self._props[0]))
        self.place_walker(world, spot, plen / 2.0 + HIDE_GAP_M)
