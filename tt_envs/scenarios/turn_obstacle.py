"""Scenario 4, obstacle after a turn (SPEC §4; LB 1.0 VehicleTurningRoute).

The route turns LEFT or RIGHT at a junction (the crossing nearest the trigger: the suite generator puts the
trigger just past the exit, ``junction_exit_index`` names it). ``obstacle_distance_m`` (default 10 m,
at least 8 m, more where the walker could not reach the ego's lane in time otherwise) past the
junction exit a pedestrian or cyclist (``actor``, default ``"pedestrian"``)
stands on the ``side`` (default right) sidewalk of the exit road from the episode start. Once the
scenario fires and the ego has entered the turn, it crosses the road at ``speed_ms`` (pedestrian
2 m/s, cyclist 4.5 m/s), setting off when the ego would reach the crossing about when the walker
reaches the ego's lane (at once if that moment has passed; never with the ego farther than
``start_distance_m``, default 40 m), and at the latest when the ego is a stopping distance from
the crossing (:func:`~tt_envs.scenarios.walker.avoid_distance`), so that the collision is avoidable.

The cyclist is a 1.8 × 0.7 m body of the pedestrian crowd (our traffic has no cyclists that leave
the lanes), so a collision with it counts as a pedestrian collision and the BEV draws it on the
pedestrian channel.
"""

from __future__ import annotations

import numpy as np

from tt_envs.constants import RoadOption
from tt_envs.scenarios.base import index_at_s, param
from tt_envs.scenarios.occluded_pedestrian import opposite_spot
from tt_envs.scenarios.tools import right_sidewalk_point, sidewalk_spot
from tt_envs.scenarios.walker import CrossingWalkerScenario
from tt_envs.towns.spec import SIDEWALK_WIDTH_M

#: Minimum distance of the crossing past the junction exit (m), SPEC §4.
MIN_AFTER_EXIT_M = 8.0
CYCLIST_SIZE_M = (1.8, 0.7)
_TURNS = (int(RoadOption.LEFT), int(RoadOption.RIGHT))


def find_turn_exit(cmap, route, idx: int, params, back_m: float = 40.0, ahead_m: float = 80.0) -> int | None:
    """Dense index of the first point after the turn connector nearest ``idx`` (before it first)."""
    lane = route.lane
    turn = (cmap.lane_junction[lane] >= 0) & np.isin(cmap.lane_movement[lane], _TURNS)
    n = len(lane)
    k = params.get("junction_exit_index")
    if k is not None and 0 < int(k) < n and turn[int(k) - 1]:
        return int(k)
    s = route.s_along
    lo = int(np.searchsorted(s, s[idx] - back_m))
    hi = int(np.searchsorted(s, s[idx] + ahead_m, side="right"))
    ends = [i for i in range(max(lo, 1), min(hi, n)) if turn[i - 1] and not turn[i]]
    if not ends:
        return None
    before = [i for i in ends if i <= idx + 1]
    return before[-1] if before else ends[0]


class TurnObstacle(CrossingWalkerScenario):
    type_id = 4
    name = "obstacle_after_turn"
    timing = "eta"

    def configure(self, p) -> None:
        actor = str(p.get("actor", "pedestrian"))
        if actor not in ("pedestrian", "cyclist"):
            raise ValueError(f"scenario 4: actor must be 'pedestrian' or 'cyclist', got {actor!r}")
        self.actor = actor
        cyclist = actor == "cyclist"
        self.distance = max(param(p, ("obstacle_distance_m", "distance_m"), 10.0, 0.0, 200.0), MIN_AFTER_EXIT_M)
        self.start_distance = param(p, "start_distance_m", 40.0, 1.0, 200.0)
        self.speed = param(p, "speed_ms", 4.5 if cyclist else 2.0, 0.3, 12.0)
        self.side = str(p.get("side", "right"))
        if self.side not in ("right", "left"):
            raise ValueError(f"scenario 4: side must be 'right' or 'left', got {self.side!r}")

    def setup(self, world) -> None:
        p, actor, side, dist = self.params, self.actor, self.side, self.distance
        cyclist = actor == "cyclist"
        cm, r, crowd = world.cmap, world.route, world.crowd
        self.exit_index = find_turn_exit(cm, r, self.trigger_index, p)
        self.info["actor"] = actor
        if self.exit_index is None:
            self.info["skipped"] = "no turn near the trigger"
            return
        # far enough past the exit that the walker can reach the ego's lane before the ego does,
        # for an ego driving from the trigger at 0.8 × the mean of the turn's and the exit road's limits
        k = index_at_s(r, float(r.s_along[self.exit_index]) + dist)
        pt, _ = right_sidewalk_point(cm, r, k, SIDEWALK_WIDTH_M)
        pt = pt if side == "right" else 2.0 * r.xy[k] - pt  # rough: mirrored across the ego's lane
        t_walk = max(float(np.linalg.norm(pt - r.xy[k])) - world.ego.params.width / 2.0, 0.0) / self.speed
        v_nom = 0.4 * float(cm.lane_speed[r.lane[self.exit_index - 1]] + cm.lane_speed[r.lane[k]])
        lead = max(float(r.s_along[self.trigger_index] - r.s_along[self.exit_index]), 0.0)
        dist = max(dist, lead + v_nom * t_walk)
        self.info["obstacle_distance_m"] = dist
        base = float(r.s_along[self.exit_index]) + dist
        spot = None
        for ds in (0.0, 2.0, 4.0, 6.0, 9.0, 12.0):
            k = index_at_s(r, base + ds)
            if cm.lane_is_connector[r.lane[k]] or k <= self.exit_index:
                continue
            pt, u = right_sidewalk_point(cm, r, k, SIDEWALK_WIDTH_M)
            sp = sidewalk_spot(crowd, pt, u)
            if sp is not None and sp.opposite >= 0:
                spot = sp if side == "right" else opposite_spot(crowd, sp)
                break
        if spot is None:
            self.info["skipped"] = "no sidewalk with one across the road past the turn"
            return
        self.place_walker(
            world, spot, 0.0, size=CYCLIST_SIZE_M if cyclist else None, base_speed=self.speed if cyclist else None
        )
        self.info["exit_index"] = self.exit_index
        turn = cm.lane_junction[r.lane[: self.exit_index]] >= 0
        k = self.exit_index - 1
        while k > 0 and turn[k - 1]:
            k -= 1
        self.turn_entry = k

    def ready(self, world) -> bool:
        return world.route_index >= self.turn_entry


