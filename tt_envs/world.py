"""The simulation core: one town, its signals, background vehicles and pedestrians, and the ego.

:class:`World` owns every part and runs the tick in a fixed order (ego dynamics → signals →
vehicles → pedestrians → events → history), so the same seed gives the same episode bit for bit.
Everything expensive and static (the compiled town, its conflict table, routing table, BEV rasters)
is built once per process and cached; :meth:`World.reset` only draws a new episode.
"""

from __future__ import annotations

import math
import warnings
import weakref
from collections import deque
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from pydantic import Field, field_validator

from tt_envs import constants as C
from tt_envs.config import ConfigModel
from tt_envs.ego_dynamics import EgoDynamics, EgoParams
from tt_envs.events import Collision, RedLight, StopSignPass, TickEvents
from tt_envs.leaderboard.rules import Rules
from tt_envs.geometry import boxes_overlap, points_in_boxes, segments_intersect, world_to_ego
from tt_envs.route.planning import DenseRoute, RoutePlanner, global_plan, plan_route, random_route
from tt_envs.sensors.bev import BevConfig, BevRenderer, StaticLayers, rasterize_static_layers
from tt_envs.sensors.measurements import imu_reading, location_to_gnss
from tt_envs.scenarios import ScenarioManager
from tt_envs.towns import CompiledMap, check_town_name, get_town
from tt_envs.traffic.pedestrians import JAYWALK_SHARE, PedestrianCrowd
from tt_envs.traffic.signals import GREEN, RED, YELLOW, SignalController
from tt_envs.traffic.vehicles import VehicleFleet

#: Default traffic of the held-out town (SPEC §5: ≈120 vehicles); other towns scale by lane length.
TOWN05_VEHICLES = 120
TOWN05_PEDESTRIANS = 60
#: Keep-out radius around the ego's start when spawning traffic (m).
SPAWN_KEEP_OUT_M = 25.0
#: History frames kept for the BEV (SPEC §7: up to 16 ticks back).
HISTORY_LEN = 17
#: CARLA's RunningStopTest only considers signs whose post is this close to the ego (m).
STOP_SIGN_PROXIMITY_M = 50.0
#: Route deviation: the distance to the route is to the nearest of the current dense point and the
#: next ones, this many in all (LB 1.0's InRouteTest checks 6: WINDOWS_SIZE 5 after the current).
DEVIATION_WINDOW_POINTS = 5
#: Shortest random route a world draws (m).
MIN_ROUTE_LENGTH_M = 50.0


class WorldConfig(ConfigModel):
    """Configuration of a world; every field is also a ``gym.make`` keyword of the envs.

    ``vehicles`` / ``pedestrians`` ``None`` mean the town's default density (120 / 60 in
    ``town05``, other towns scaled by their total lane length). ``route_length`` is the (min, max)
    length in metres of the random route drawn at each reset when no route is given.
    ``rules``: the leaderboard rules the per-tick events are measured under (red-light distance,
    stop-sign look-ahead and stopped speed, outside-lane margin, wrong-way angle, route window,
    completion and timeout); the tick itself is ``tick_hz`` (the runner passes ``rules.tick_hz``).
    """

    town: str = "town05"
    vehicles: int | None = Field(default=None, ge=0)
    pedestrians: int | None = Field(default=None, ge=0)
    tick_hz: float = Field(default=C.DEFAULT_TICK_HZ, ge=1.0, le=100.0)
    bev_size: int = Field(default=C.BEV_SIZE_PX, ge=32, le=1024)
    bev_pixels_per_meter: float = Field(default=C.BEV_PIXELS_PER_METER, ge=0.5, le=20.0)
    route_length: tuple[float, float] = (400.0, 1200.0)
    jaywalk_share: float = Field(default=JAYWALK_SHARE, ge=0.0, le=1.0)
    rules: Rules = Field(default_factory=Rules)

    @field_validator("route_length")
    @classmethod
    def _route_length_order(cls, v: tuple[float, float]) -> tuple[float, float]:
        lo, hi = v
        if not (MIN_ROUTE_LENGTH_M <= lo <= hi):
            raise ValueError(f"need {MIN_ROUTE_LENGTH_M:g} <= min <= max")
        return v

    @classmethod
    def from_kwargs(cls, **kwargs: Any) -> "WorldConfig":
        """The config of ``gym.make`` keywords; a :class:`~tt_envs.config.ConfigError` naming an
        unknown keyword or a bad value (``WorldConfig.vehicles: ... (got -3)``)."""
        return cls.from_dict(kwargs)


@lru_cache(maxsize=None)
def default_density(town: str) -> tuple[int, int]:
    ref = get_town("town05").lane_length[~get_town("town05").lane_is_connector].sum()
    m = get_town(town)
    share = m.lane_length[~m.lane_is_connector].sum() / ref
    return int(round(TOWN05_VEHICLES * share)), int(round(TOWN05_PEDESTRIANS * share))


_STATIC_CACHE: "weakref.WeakKeyDictionary[CompiledMap, dict[float, StaticLayers]]" = weakref.WeakKeyDictionary()


def static_layers(cmap: CompiledMap, pixels_per_meter: float) -> StaticLayers:
    """Road and lane-marking rasters of a town (cached per town and resolution)."""
    per_map = _STATIC_CACHE.setdefault(cmap, {})
    ppm = float(pixels_per_meter)
    if ppm not in per_map:
        solid, broken = cmap.marking_polylines
        per_map[ppm] = rasterize_static_layers(cmap.lane_polygons(), solid, broken, cmap.bounds, ppm)
    return per_map[ppm]


@dataclass
class _Frame:
    vehicles: np.ndarray
    pedestrians: np.ndarray
    light_values: np.ndarray
    stop_mask: np.ndarray


@dataclass
class EgoMeasurements:
    speed: float
    velocity: np.ndarray  # ego frame (x forward, y right)
    control: np.ndarray  # previous (throttle, steer, brake)
    target_point: np.ndarray  # ego frame
    command: int  # RoadOption
    gnss: np.ndarray  # (lat, lon, alt)
    imu: np.ndarray  # (7,)
    extra: dict = field(default_factory=dict)


class World:
    """A town with traffic and one ego vehicle driving a route."""

    def __init__(self, config: WorldConfig | None = None, cmap: CompiledMap | None = None) -> None:
        self.config = config if config is not None else WorldConfig()
        self.cmap = cmap if cmap is not None else get_town(self.config.town)
        self.dt = 1.0 / float(self.config.tick_hz)
        self.signals = SignalController(self.cmap)
        self.fleet = VehicleFleet(self.cmap)
        if self.config.vehicles is None or self.config.pedestrians is None:
            dv, dp = default_density(self.cmap.name) if _is_town_name(self.cmap.name) else (20, 0)
        self.n_vehicles = self.config.vehicles if self.config.vehicles is not None else dv
        self._capped_warned: set[int] = set()
        self.n_pedestrians = self.config.pedestrians if self.config.pedestrians is not None else dp
        #: weather and daylight of the agent API's cameras (a tt_envs.sensors.weather.WeatherSpec; None:
        #: ClearNoon); the leaderboard sets each route's (Suite.weather_for)
        self.camera_weather = None
        # the ego sits Roach's 8 m above the bottom edge at any resolution (40 px at 5 px/m)
        ego_px = min(int(round(C.BEV_EGO_FROM_BOTTOM_PX / C.BEV_PIXELS_PER_METER * self.config.bev_pixels_per_meter)),
                     self.config.bev_size - 1)
        self.bev_config = BevConfig(size_px=self.config.bev_size, pixels_per_meter=self.config.bev_pixels_per_meter,
                                    ego_from_bottom_px=ego_px)
        self.bev = BevRenderer(self.bev_config, static_layers(self.cmap, self.config.bev_pixels_per_meter))
        self.ego = EgoDynamics(EgoParams())
        self.crowd: PedestrianCrowd | None = None
        m = self.cmap
        self._sig_app = np.nonzero(m.approach_control == 1)[0]
        self._stop_app = np.nonzero(m.approach_control == 2)[0]
        self._light_segments = m.approach_stop_line[self._sig_app]
        self._light_mid = self._light_segments.mean(axis=1)
        self._stop_boxes = m.approach_trigger_box[self._stop_app]
        # CARLA's RunningStopTest measures two areas per sign: the trigger volume (where the sign
        # applies) and a box of the trigger volume's size around the sign actor itself (which the
        # ego must have entered for a missed stop to count). Our towns have no sign actors: the post
        # stands at the right road edge of the stop line (corner 1 of the trigger quad), and its
        # area is the trigger box centred there.
        self._stop_post = m.approach_trigger[self._stop_app, 1] if len(self._stop_app) else np.zeros((0, 2))
        self._stop_post_area = self._stop_boxes.copy()
        self._stop_post_area[:, :2] = self._stop_post
        self._light_value = np.array([C.BEV_LIGHT_GREEN, C.BEV_LIGHT_YELLOW, C.BEV_LIGHT_RED, 0], np.uint8)
        self.route: DenseRoute | None = None
        #: scenario hook: the active :class:`tt_envs.scenarios.ScenarioManager` (None: no scenarios)
        self.scenario_manager = None

    # --- episode ------------------------------------------------------------------------------
    def reset(self, seed: int | None = None, route_keypoints: np.ndarray | None = None, scenarios=None) -> None:
        """New episode. ``scenarios``: LB 1.0 scenario entries of the route (dicts ``{"type",
        "trigger": {"x", "y", "yaw"}, "route_index", "params"}``, see :mod:`tt_envs.scenarios`)."""
        rng = np.random.default_rng(seed)
        # the 5th child only feeds scenarios: the first four are those of rng.spawn(4)
        route_rng, fleet_rng, ped_rng, self.noise_rng, scenario_rng = rng.spawn(5)
        if route_keypoints is not None:
            self.route = plan_route(self.cmap, np.asarray(route_keypoints, dtype=float))
        else:
            lo, hi = self.config.route_length
            self.route = random_route(self.cmap, route_rng, lo, hi)
        r = self.route
        self.ego.reset(float(r.xy[0, 0]), float(r.xy[0, 1]), float(r.yaw[0]), 0.0)
        self.fleet.reset(self.n_vehicles, fleet_rng, keep_out=r.xy[: int(SPAWN_KEEP_OUT_M)], keep_out_radius=SPAWN_KEEP_OUT_M)
        if self.fleet.n < self.n_vehicles and self.n_vehicles not in self._capped_warned:
            self._capped_warned.add(self.n_vehicles)
            warnings.warn(f"vehicles: {self.n_vehicles} requested but {self.cmap.name} has room for {self.fleet.n} "
                          f"(12 m apart, away from the ego's start); {self.fleet.n} spawned (world.spawned)", stacklevel=2)
        if self.crowd is None:
            self.crowd = PedestrianCrowd(self.cmap, self.n_pedestrians, ped_rng, jaywalk_share=self.config.jaywalk_share)
        else:
            self.crowd.reset(ped_rng, self.n_pedestrians)
        #: the background traffic actually spawned (a town holds only so many vehicles)
        self.spawned = {"vehicles": int(self.fleet.n), "vehicles_requested": int(self.n_vehicles),
                        "pedestrians": int(self.crowd.n)}
        self.scenario_manager = None
        if scenarios:  # scenario hook: pre-placed actors and props exist from the first frame
            self.scenario_manager = ScenarioManager(self, scenarios, scenario_rng)
        self.time = 0.0
        self.frame = 0
        self.episode = getattr(self, "episode", -1) + 1  # counts resets: per-tick caches key on it
        self.control = np.zeros(3)
        idx, gxy, gopt = global_plan(r)
        self.plan_xy, self.plan_options = gxy, gopt
        self.target_planner = RoutePlanner(*C.TARGET_POINT_PLANNER)
        self.target_planner.set_route(gxy, gopt)
        self.command_planner = RoutePlanner(*C.COMMAND_PLANNER)
        self.command_planner.set_route(gxy, gopt)
        self.route_index = 0
        self._ran_lights: set[int] = set()
        self._stop_target = -1  # index into the stop approaches of the sign being dealt with
        self._stop_completed = False  # the ego came below stopped_speed_ms while it applied
        self._stop_post_entered = False  # the ego's box entered the area around its post
        self._approach_state = self.signals.approach_states(self.time)
        self.history: deque[_Frame] = deque(maxlen=HISTORY_LEN)
        self._rear = self._rear_point()
        self._push_history()
        self.last_events = self._events([], self.cmap.project(np.array([[self.ego.x, self.ego.y]])))
        self._target, self._command = self._plan_step()

    # --- tick ---------------------------------------------------------------------------------
    def step(self, throttle: float, steer: float, brake: float) -> TickEvents:
        """Advance one tick with a CARLA-style control (already validated and clipped)."""
        dt = self.dt
        rear_prev = self._rear
        sm = self.scenario_manager
        if sm is not None:  # scenario hook: control loss perturbs the agent's control
            throttle, steer, brake = sm.before_ego(self, (throttle, steer, brake))
        self.ego.step(throttle, steer, brake, dt)
        self.control = np.array([throttle, steer, brake])
        self.time += dt
        self.frame += 1
        m = self.cmap
        self._approach_state = st = self.signals.approach_states(self.time)
        if sm is not None:  # scenario hook: triggers, spawning and steering scenario actors
            sm.before_traffic(self)
        ego_box = self.ego.box()[None, :]
        # one nearest-lane query per tick (two in a junction) serves the fleet (the ego as an obstacle on its lane,
        # when it drives along it) and the lane events
        proj = fp = m.project(ego_box[:, :2])
        lane = int(proj.lane[0])
        along = abs(math.remainder(self.ego.yaw - float(proj.heading[0]), 2 * math.pi)) < math.pi / 2
        if m.lane_junction[lane] >= 0 or not along:
            # connectors overlap inside a junction: the nearest can be one that crosses the ego's
            # heading, while the fleet must know the connector the ego drives along (it holds off
            # clearances across it); the lane events keep the heading-free projection
            fp = m.project(ego_box[:, :2], ego_box[:, 2])
            lane = int(fp.lane[0])
            along = abs(math.remainder(self.ego.yaw - float(fp.heading[0]), 2 * math.pi)) < math.pi / 2
        on_lane = along and fp.distance[0] < m.lane_width[lane] / 2.0 + 0.5
        # sidewalk pedestrians are out of every lane's reach: only those on the road matter
        peds = self.crowd.boxes()[self.crowd.on_road_mask()]
        ob_box, ob_lane, ob_s, ob_v = ego_box, np.array([lane if on_lane else -1]), fp.s, np.array([self.ego.speed])
        props = self.scenario_props() if sm is not None else None
        if props is not None and len(props):  # scenario props are static obstacles for traffic
            k = len(props)
            ob_box = np.concatenate([ob_box, props])
            ob_lane, ob_s, ob_v = np.concatenate([ob_lane, np.full(k, -1)]), np.concatenate([ob_s, np.zeros(k)]), np.concatenate([ob_v, np.zeros(k)])
        self.fleet.step(dt, self.time, st, ob_box, ob_lane, ob_s, ob_v, peds)
        vb = np.concatenate([self.fleet.boxes(), ego_box])
        vs = np.concatenate([self.fleet.v, [self.ego.speed]])
        self.crowd.step(dt, self.time, self.signals.walk_allowed(self.time), vb, vs)
        self._rear = self._rear_point()
        events = self._events([(rear_prev, self._rear)], proj)
        self._push_history()
        self._target, self._command = self._plan_step()
        self.last_events = events
        return events

    # --- events -------------------------------------------------------------------------------
    def _rear_point(self) -> np.ndarray:
        e = self.ego
        return np.array([e.x, e.y]) - np.array([math.cos(e.yaw), math.sin(e.yaw)]) * e.params.length / 2.0

    def _events(self, moves: list[tuple[np.ndarray, np.ndarray]], p) -> TickEvents:
        m = self.cmap
        e = self.ego
        box = e.box()
        xy = box[:2]
        ev = TickEvents(frame=self.frame, time=self.time, x=e.x, y=e.y, yaw=e.yaw, speed=e.speed)
        # collisions (exact oriented-box overlap, after a cheap distance cull)
        reach = 12.0
        layout = m.static_boxes
        if self.scenario_manager is not None:  # scenario props count as layout (ids after the town's)
            props = self.scenario_props()
            if len(props):
                layout = np.concatenate([layout, props])
        for kind, boxes in (("vehicle", self.fleet.boxes()), ("pedestrian", self.crowd.boxes()), ("layout", layout)):
            if len(boxes) == 0:
                continue
            near = np.nonzero((np.abs(boxes[:, 0] - xy[0]) < reach + boxes[:, 3]) & (np.abs(boxes[:, 1] - xy[1]) < reach + boxes[:, 3]))[0]
            if len(near):
                hit = near[boxes_overlap(box, boxes[near])]
                ev.collisions.extend(Collision(kind, int(i), float(boxes[i, 0]), float(boxes[i, 1])) for i in hit)
        rules = self.config.rules
        # red lights: the rear point crosses the stop line of a red light, moving along its lane
        fwd = np.array([math.cos(e.yaw), math.sin(e.yaw)])
        if moves and len(self._sig_app):
            p0, p1 = moves[0]
            near = np.nonzero(np.linalg.norm(self._light_mid - xy, axis=1) < rules.red_light_distance_m)[0]
            for k in near:
                a = int(self._sig_app[k])
                if a in self._ran_lights or self._approach_state[a] != RED:
                    continue
                seg = self._light_segments[k]
                if float(np.dot(fwd, m.approach_direction[a])) <= 0.0:
                    continue
                if segments_intersect(p0[None], p1[None], seg[0][None], seg[1][None])[0]:
                    self._ran_lights.add(a)
                    ev.red_lights.append(RedLight(a, float(xy[0]), float(xy[1])))
        if len(self._stop_app):
            self._stop_signs(ev, box, xy, fwd, p, rules)
        # lane distance / wrong way (p: the ego's nearest-lane projection)
        lane = int(p.lane[0])
        ev.lane_distance = float(p.distance[0])
        ev.lane_width = float(m.lane_width[lane])
        ev.outside_lane = ev.lane_distance > ev.lane_width / 2.0 + rules.outside_lane_margin_m
        ev.in_junction = bool(m.lane_junction[lane] >= 0 or m.in_junction(xy[None])[0] >= 0)
        dh = abs(math.remainder(e.yaw - float(p.heading[0]), 2 * math.pi))
        ev.wrong_way = (not ev.in_junction) and dh > math.radians(rules.wrong_way_heading_deg)
        # route position (SPEC §3: the current index advances over the next route_window points
        # once passed)
        r = self.route
        i0 = self.route_index
        cand = np.arange(i0, min(i0 + rules.route_window, len(r.xy)))
        passed = ((xy - r.xy[cand]) * np.column_stack([np.cos(r.yaw[cand]), np.sin(r.yaw[cand])])).sum(1) > 0
        if passed.any():
            self.route_index = int(cand[np.nonzero(passed)[0].max()])
        ev.route_index = self.route_index
        ev.route_progress_m = float(r.s_along[self.route_index])
        ev.route_length_m = float(r.length)
        nxt = r.xy[self.route_index : self.route_index + DEVIATION_WINDOW_POINTS]
        ev.route_distance_m = float(np.linalg.norm(nxt - xy, axis=1).min())
        ev.route_completed = bool(
            ev.route_progress_m / max(r.length, 1e-6) > rules.completion_percent / 100.0
            and np.linalg.norm(r.xy[-1] - xy) < rules.completion_distance_m
        )
        return ev

    def _stop_signs(self, ev: TickEvents, box: np.ndarray, xy: np.ndarray, fwd: np.ndarray, p, rules: Rules) -> None:
        """CARLA LB 1.0's RunningStopTest, one state machine over all stop signs (arrays over signs).

        A sign *applies* while the ego is within STOP_SIGN_PROXIMITY_M of its post and the ego's
        position or any of its route points up to ``stop_lookahead_m`` ahead (1 m apart) lies in the
        sign's trigger box. With no sign targeted, the first sign that applies becomes the target,
        but only while the ego heads along its lane (CARLA ignores signs when driving the wrong way);
        nothing else is judged on that tick. While targeted: a speed below ``stopped_speed_ms`` at
        any tick completes the stop, wherever the ego is; the ego's box overlapping the area around
        the post marks it as passed by the sign. On the first tick the sign no longer applies, one
        :class:`StopSignPass` is reported (an infraction when it was passed by but not stopped for)
        and the next tick may target a sign again.
        """
        e = self.ego
        target = self._stop_target
        if target < 0:
            if math.cos(e.yaw - float(p.heading[0])) <= 0.0:
                return
            applies = self._stop_applies(xy)
            if applies.any():
                self._stop_target = int(np.argmax(applies))
                self._stop_completed = False
                self._stop_post_entered = False
            return
        if e.speed < rules.stopped_speed_ms:
            self._stop_completed = True
        if not self._stop_post_entered:
            self._stop_post_entered = bool(boxes_overlap(box, self._stop_post_area[target : target + 1])[0])
        if not self._stop_applies(xy)[target]:
            post = self._stop_post[target]
            ev.stop_signs.append(
                StopSignPass(int(self._stop_app[target]), self._stop_completed, float(post[0]), float(post[1]), self._stop_post_entered)
            )
            self._stop_target = -1
            self._stop_completed = False
            self._stop_post_entered = False

    def _stop_applies(self, xy: np.ndarray) -> np.ndarray:
        """(S,) bool: each stop sign applies to the ego now (see :meth:`_stop_signs`)."""
        near = np.linalg.norm(self._stop_post - xy, axis=1) <= STOP_SIGN_PROXIMITY_M
        inside = points_in_boxes(np.concatenate([xy[None], self._lookahead_points()]), self._stop_boxes)  # (1+K, S)
        return near & inside.any(axis=0)

    def scenario_props(self) -> np.ndarray:
        """(K, 5) boxes ``[x, y, yaw, length, width]`` of the scenarios' static props (e.g. the van
        hiding scenario 3's pedestrian): layout obstacles for collisions, obstacles for traffic, and
        for sensors/BEV to draw. Collision ids of props follow the town's static boxes."""
        sm = self.scenario_manager
        return sm.props() if sm is not None else np.zeros((0, 5))

    def _lookahead_points(self) -> np.ndarray:
        """The ego's route points over the next ``rules.stop_lookahead_m`` (1 m apart), CARLA's
        stop-sign look-ahead (CARLA walks the lane, taking the first branch at a junction)."""
        r = self.route
        j = self.route_index + int(self.config.rules.stop_lookahead_m / C.DENSE_ROUTE_SPACING_M) + 1
        return r.xy[self.route_index : j]

    # --- observation parts --------------------------------------------------------------------
    def _push_history(self) -> None:
        st = self._approach_state
        stop_mask = np.ones(len(self._stop_app), bool)
        if self._stop_target >= 0 and self._stop_completed:
            stop_mask[self._stop_target] = False
        self.history.append(
            _Frame(self.fleet.boxes(), self.crowd.boxes(), self._light_value[st[self._sig_app]], stop_mask)
        )

    def _plan_step(self) -> tuple[np.ndarray, int]:
        xy = np.array([self.ego.x, self.ego.y])
        target, _ = self.target_planner.run_step(xy)
        _, command = self.command_planner.run_step(xy)
        return np.asarray(target, float), int(command)

    def render_bev(self) -> np.ndarray:
        """The 15-channel privileged BEV (SPEC §7) at the current tick."""
        h = self.history
        frames = [h[max(len(h) + k, 0)] for k in C.BEV_HISTORY_TICKS]
        e = self.ego
        r = self.route
        route_xy = r.xy[self.route_index : self.route_index + C.BEV_ROUTE_POINTS]
        # only lights and stop areas around the ego can land in the view
        view_r = self.bev_config.size_px / self.bev_config.pixels_per_meter + 10.0
        near_l = np.abs(self._light_mid - (e.x, e.y)).max(axis=1) < view_r
        stop_quads = self.cmap.approach_trigger[self._stop_app]
        near_s = np.abs(stop_quads.mean(axis=1) - (e.x, e.y)).max(axis=1) < view_r if len(stop_quads) else np.zeros(0, bool)
        segs = self._light_segments[near_l]
        return self.bev.render(
            (e.x, e.y),
            e.yaw,
            route_xy,
            [f.vehicles for f in frames],
            [f.pedestrians for f in frames],
            [(segs, f.light_values[near_l]) for f in frames],
            [stop_quads[f.stop_mask & near_s] for f in frames],
        )

    def measurements(self) -> EgoMeasurements:
        e = self.ego
        lat, lon, alt = location_to_gnss(e.x, e.y, 0.0)
        tp = world_to_ego(self._target[None], np.array([e.x, e.y]), e.yaw)[0]
        return EgoMeasurements(
            speed=float(e.forward_speed),
            velocity=np.asarray(e.velocity_ego(), float),
            control=self.control.copy(),
            target_point=tp,
            command=self._command,
            gnss=np.array([lat, lon, alt], float),
            imu=np.asarray(imu_reading(e.accel_ego(), e.gyro(), e.yaw), float),
        )

    @property
    def timeout_s(self) -> float:
        """Leaderboard route timeout (SPEC §3): int(0.8 s/m · length + 5 s) under ``config.rules``."""
        return self.config.rules.timeout_s(float(self.route.length))


def _is_town_name(name: str) -> bool:
    """Whether ``name`` is a preset or ``gen:`` town (a map compiled from a foreign network is not)."""
    try:
        check_town_name(name)
    except ValueError:
        return False
    return True


__all__ = ["World", "WorldConfig", "static_layers", "GREEN", "YELLOW", "RED"]
