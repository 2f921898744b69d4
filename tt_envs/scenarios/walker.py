"""Shared machinery of the scenarios where someone crosses the road in front of the ego (3 and 4).

The walker is a member of the world's pedestrian crowd, added at reset on a sidewalk beside the
route and standing still. Once the scenario runs and the ego is within ``start_distance`` of the
crossing line (route distance from the ego's centre; with ``timing = "eta"`` also only once the ego
would reach the line about when the walker reaches the ego's lane, or once the ego is a stopping
distance from it, whichever comes first: :func:`avoid_distance`), it crosses the road perpendicularly to the
sidewalk opposite at ``speed``, without gap acceptance towards the ego — but only when no background
vehicle is on the crossing or would reach it within :data:`BACKGROUND_GAP_S`, and no fast one
(> :data:`FAST_VEHICLE_MS`, too fast to stop once it sees the walker) before the walker is across;
a walker held back that way sets off later only while the ego is still a stopping distance away
(:func:`avoid_distance`; else its start would be a collision no driver could avoid),
and on the road it stands still whenever its next steps would take it into a background vehicle's
way (:data:`STEP_LOOK_S`), so scenario walkers never run into background traffic; background
vehicles yield to it like to any pedestrian on the road. On the far side it walks on as an
ordinary pedestrian.
"""

from __future__ import annotations

import math

import numpy as np

from tt_envs.geometry import boxes_overlap
from tt_envs.scenarios.base import Scenario, ego_route_s
from tt_envs.scenarios.tools import SidewalkSpot, eta
from tt_envs.traffic.pedestrians import gap_clear

#: Background vehicles must not reach the crossing within this time when the walker sets off (s).
BACKGROUND_GAP_S = 1.5
#: The walker gives up once the ego is closer than this to the crossing line (m).
MIN_START_DISTANCE_M = 2.0
#: Background vehicles faster than this cannot stop for a pedestrian they see only within their
#: look-ahead (15 m at 8 m/s²): none may reach the crossing before the walker is across (m/s).
FAST_VEHICLE_MS = 12.0
#: While crossing, the walker stands still when its next this-many seconds of walking would meet
#: a background vehicle's next this-many seconds of driving (s).
STEP_LOOK_S = 0.6
#: After this long on the road the walker stops yielding and walks on (s).
CROSSING_TIMEOUT_S = 60.0
#: With ``timing = "eta"`` the walker sets off at the latest when an attentive driver could still
#: stop before the crossing line: once the ego's front is within ``v · AVOID_REACTION_S +
#: v² / (2 · AVOID_DECEL_MS2) + AVOID_MARGIN_M`` of it. The ETA rule alone lets a fast walker (scenario
#: 4's 4.5 m/s cyclist needs 0.5 s to reach the lane) set off 5 m in front of an ego at 7 m/s, a
#: collision no driver can avoid; the conflict stays (the walker is in the ego's lane when the ego
#: would arrive), only its warning is a stopping distance.
AVOID_REACTION_S = 0.5
AVOID_DECEL_MS2 = 5.0
AVOID_MARGIN_M = 1.0


def avoid_distance(speed: float, half_length: float) -> float:
    """Distance from the ego's centre to the crossing line below which an attentive driver at
    ``speed`` (m/s) could no longer stop before it (m)."""
    v = max(float(speed), 0.0)
    return half_length + AVOID_MARGIN_M + v * AVOID_REACTION_S + v * v / (2.0 * AVOID_DECEL_MS2)


class CrossingWalkerScenario(Scenario):
    """Base of scenarios 3 and 4: subclasses call :meth:`place_walker` in ``setup``."""

    start_distance = 12.0
    speed = 3.0
    #: "distance": set off once the ego is within ``start_distance``; "eta": set off when the ego
    #: would reach the crossing line about when the walker reaches the ego's lane (or at once if
    #: that moment has passed), the ego no farther than ``start_distance``
    timing = "distance"

    def place_walker(self, world, spot: SidewalkSpot, along: float, size=None, base_speed=None) -> None:
        """Add the walker on ``spot``'s edge, ``along`` m from the spot in the route's direction."""
        crowd = world.crowd
        e = spot.edge
        r = world.route
        k0 = self.trigger_index
        # direction of the route beside the spot
        near = k0 + int(np.argmin(np.linalg.norm(r.xy[k0:] - spot.xy, axis=1)))
        u = np.array([math.cos(r.yaw[near]), math.sin(r.yaw[near])])
        sign = 1.0 if float(np.dot(u, crowd.edge_dir[e])) >= 0.0 else -1.0
        edge_s = float(np.clip(spot.edge_s + sign * along, 0.5, crowd.edge_length[e] - 0.5))
        i = crowd.add(e, 1, edge_s, 0.0, 0.0, size=size, base_speed=base_speed)
        self.pedestrians.append(i)
        self.spot = spot
        # crossing line on the route: the route point nearest the walker
        xy = crowd.xy[i]
        j = k0 + int(np.argmin(np.linalg.norm(r.xy[k0:] - xy, axis=1)))
        self.cross_index = j
        self.cross_s = float(r.s_along[j])
        self.phase = "wait"
        self.info.update(pedestrian=i, pedestrian_xy=tuple(map(float, xy)), cross_index=j)

    def _step_clear(self, world, i: int) -> bool:
        """No background vehicle in the walker's next steps: its body swept ``STEP_LOOK_S`` ahead
        against every vehicle's body swept over its next ``STEP_LOOK_S``."""
        f, crowd = world.fleet, world.crowd
        if f.n == 0:
            return True
        p, u = crowd.xy[i], crowd.seg_dir[i]
        body = max(float(crowd.length[i]), float(crowd.width[i]))
        look = self.speed * STEP_LOOK_S + 0.3
        mine = np.array([p[0] + u[0] * look / 2.0, p[1] + u[1] * look / 2.0, math.atan2(u[1], u[0]), body + look, body + 0.4])
        near = np.flatnonzero(np.linalg.norm(f.xy - p, axis=1) < 25.0)
        if not len(near):
            return True
        vb = f.boxes()[near].copy()
        ahead = f.v[near] * STEP_LOOK_S
        vb[:, 0] += np.cos(vb[:, 2]) * ahead / 2.0
        vb[:, 1] += np.sin(vb[:, 2]) * ahead / 2.0
        vb[:, 3] += ahead + 0.6
        vb[:, 4] += 0.4
        return not boxes_overlap(mine, vb).any()

    def _background_clear(self, world, p0: np.ndarray, p1: np.ndarray) -> bool:
        f = world.fleet
        if f.n == 0:
            return True
        boxes = f.boxes()
        if not gap_clear(p0, p1, boxes, f.v, BACKGROUND_GAP_S)[0]:
            return False
        fast = f.v > FAST_VEHICLE_MS
        if fast.any():
            t_cross = float(np.linalg.norm(p1 - p0)) / self.speed + 1.0
            return bool(gap_clear(p0, p1, boxes[fast], f.v[fast], t_cross)[0])
        return True

    def ready(self, world) -> bool:
        """Extra start condition of a subclass (e.g. the ego has turned)."""
        return True

    def update(self, world) -> None:
        if not self.pedestrians:
            self.finish(world, self.info.get("skipped", "no walker"))
            return
        i = self.pedestrians[0]
        crowd = world.crowd
        if self.phase == "wait":
            d = self.cross_s - ego_route_s(world)
            if d < MIN_START_DISTANCE_M:
                blocked = self.info.get("blocked_ticks", 0)
                self.finish(world, "background traffic on the crossing" if blocked else "ego passed before the crossing could start")
                return
            if d > self.start_distance or not self.ready(world):
                return
            if self.timing == "eta":
                r = world.route
                lat = float(np.linalg.norm(crowd.xy[i] - r.xy[self.cross_index]))
                t_walk = max(lat - world.ego.params.width / 2.0, 0.0) / self.speed
                v = world.ego.speed
                cruise = max(v, 0.8 * float(world.cmap.lane_speed[r.lane[self.cross_index]]))
                if eta(d, v, cruise) > t_walk + 0.3 and d > avoid_distance(v, world.ego.params.length / 2.0):
                    return
            if self.info.get("blocked_ticks") and d < avoid_distance(world.ego.speed, world.ego.params.length / 2.0):
                # held by background traffic until the ego is too close to stop: it no longer sets off
                # (it gives up once the ego passes, or goes if the ego slows down enough)
                self.info["late_ticks"] = self.info.get("late_ticks", 0) + 1
                return
            p0 = crowd.xy[i][None].copy()
            opp = self.spot.opposite
            a = crowd.nodes[crowd.edges[opp, 0]]
            p1 = (a + crowd.edge_dir[opp] * float(np.dot(p0[0] - a, crowd.edge_dir[opp])))[None]
            if not self._background_clear(world, p0, p1):
                self.info["blocked_ticks"] = self.info.get("blocked_ticks", 0) + 1
                return
            crowd.cross(i, opp, self.speed, p1[0])
            self.phase = "crossing"
            self.info.update(start_time=float(world.time), start_ego_distance=float(d), target_xy=tuple(map(float, p1[0])))
        elif self.phase == "crossing":
            if not crowd.jaywalking[i]:
                self.info["end_time"] = float(world.time)
                self.finish(world, "crossed")
                return
            # never step into a background vehicle's way (the ego is not one of them)
            go = world.time - self.info["start_time"] > CROSSING_TIMEOUT_S or self._step_clear(world, i)
            crowd.speed[i] = self.speed if go else 0.0
            if not go:
                self.info["yield_ticks"] = self.info.get("yield_ticks", 0) + 1
