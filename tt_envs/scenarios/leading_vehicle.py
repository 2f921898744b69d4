"""Scenario 2, leading vehicle brakes (SPEC §4; LB 1.0 FollowLeadingVehicle).

At the trigger a car appears ``vehicle_distance_m`` (default 25 m, centre to centre) ahead of the ego
on the ego's route lane, driving at ``speed_ms`` (default 0.7 × the lane's limit) along the route's
lanes. After ``drive_m`` (default 15 m) it brakes at ``decel`` (default 5 m/s²) to a stop, stands for
``hold_s`` (default 5 s) and then drives on as ordinary traffic. The spawn place is moved along the
lane by a few metres when the preferred one is taken (never onto anyone, with braking room to the
vehicles ahead and behind); if no place is clear within ``spawn_wait_s`` (2 s) the scenario ends.
"""

from __future__ import annotations

from tt_envs.scenarios.base import Scenario, ego_route_s, index_at_s, param
from tt_envs.scenarios.tools import lane_s, route_lanes_from, spawn_vehicle

SPAWN_SHIFTS_M = (0.0, 3.0, 6.0, -3.0, 9.0, 12.0, -6.0, 15.0)


class LeadingVehicleBrakes(Scenario):
    type_id = 2
    name = "leading_vehicle_brakes"

    def configure(self, p) -> None:
        self.distance = param(p, ("vehicle_distance_m", "distance_m"), 25.0, 8.0, 100.0)
        self.speed = param(p, "speed_ms", -1.0, -1.0, 40.0)
        self.drive_m = param(p, "drive_m", 15.0, 0.0, 500.0)
        self.decel = param(p, "decel", 5.0, 0.5, 10.0)
        self.hold_s = param(p, "hold_s", 5.0, 0.0, 600.0)
        self.spawn_wait_s = param(p, "spawn_wait_s", 2.0, 0.0, 60.0)

    def setup(self, world) -> None:
        self.phase = "spawn"

    def update(self, world) -> None:
        f = world.fleet
        if self.phase == "spawn":
            if world.time - self.trigger_time > self.spawn_wait_s:
                self.finish(world, "no clear spawn place")
                return
            r = world.route
            k = index_at_s(r, ego_route_s(world) + self.distance)
            if float(r.s_along[-1]) - float(r.s_along[k]) < 1.0 and k == len(r.xy) - 1:
                self.finish(world, "route too short")
                return
            path = route_lanes_from(world.cmap, r, k)
            lane = path[0]
            s = lane_s(world.cmap, lane, r.xy[k])
            v = self.speed if self.speed >= 0.0 else 0.7 * float(world.cmap.lane_speed[lane])
            i = spawn_vehicle(world, lane, s, v, path[1:], shifts=SPAWN_SHIFTS_M, speed_override=v)
            if i < 0:
                return
            self.vehicles.append(i)
            self.info.update(vehicle=i, spawn_time=float(world.time), spawn_xy=tuple(map(float, f.xy[i])), speed=v)
            self.travelled = 0.0
            self.phase = "drive"
            return
        i = self.vehicles[0]
        if self.phase == "drive":
            self.travelled += float(f.v[i]) * world.dt
            if self.travelled >= self.drive_m:
                f.set_speed_override(i, 0.0, self.decel)
                self.phase = "brake"
                self.info["brake_time"] = float(world.time)
        elif self.phase == "brake":
            if f.v[i] < 0.1:
                self.phase = "hold"
                self.info["stop_time"] = float(world.time)
                self.info["stop_xy"] = tuple(map(float, f.xy[i]))
        elif self.phase == "hold":
            if world.time - self.info["stop_time"] >= self.hold_s:
                self.finish(world)
