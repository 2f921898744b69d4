"""Roach's reward and terminal conditions (SPEC §7) over ``ThinkTwice-Privileged-v0``.

:class:`RoachEnvWrapper` turns one privileged env into Roach's training env:

* observation ``{"bev": (15, H, W) uint8, "state": (6,) float32}`` (the teacher raster of
  :mod:`teacher.bev`, Roach's geometry at the chosen resolution);
* action ``(acc, steer) ∈ [−1, 1]²``: ``acc ≥ 0`` → throttle ``acc``, brake 0; ``acc < 0`` →
  throttle 0, brake ``−acc`` (Roach's ``process_act``);
* reward ``r_speed + r_position + r_rotation + r_action + r_terminal`` (see :func:`desired_speed`,
  :func:`step_reward_terms`, :func:`terminal_reward`);
* terminal (``terminated=True``, ``info["reason"]``): ``collision``, ``red_light``, ``stop_sign`` (the
  ego's centre crossed a stop line of its route without a full stop in the trigger area),
  ``blocked`` (< 0.1 m/s for ``blocked_s``), ``lateral_deviation`` (Roach's adaptive threshold,
  :class:`LateralDeviation`); the base env adds ``route_completed`` (terminated, no penalty) and
  ``timeout`` / ``deviated`` (truncated);
* optional per-episode traffic density: the town's default vehicle / pedestrian counts times a
  factor drawn uniformly from ``density_range``.

:class:`MultiTownEnv` draws a training town per episode (the training towns by default; ``town05`` is
refused: it is the held-out town) and keeps one wrapped env per town.

Hazards for the desired speed (SPEC §7, Roach's ``valeo`` reward): v_des = 6 m/s, lowered linearly to
0 as a hazard comes from ``stop + 5`` m to ``stop`` m (vehicle 8, pedestrian 6, red / yellow light 5,
un-completed stop sign 5). Departure from Roach: Roach finds hazard vehicles with LBC's cone test
(±30° within 9.5 m), which also fires on cars in the next lane; here vehicles and (on-road)
pedestrians count when they are in the ego's corridor (|lateral| ≤ ``corridor_m`` in the ego frame,
pedestrians now or 1 s ahead on their velocity), and lights / stop signs are the ones of the ego's
route (its junction approaches), measured along the route from the ego.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from teacher.bev import TeacherBevSpec, make_renderer
from teacher.config import EnvConfig, RewardConfig
from tt_envs.towns import heldout_of
import tt_envs  # noqa: F401  (registers the envs)
from tt_envs import constants as C
from tt_envs.controls import acc_to_control
from tt_envs.envs.route_env import checked_action
from tt_envs.geometry import points_in_boxes
from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_envs.traffic.signals import RED, YELLOW

__all__ = [
    "desired_speed",
    "hazard_speed",
    "step_reward_terms",
    "terminal_reward",
    "LateralDeviation",
    "vehicle_hazard_distance",
    "pedestrian_hazard_distance",
    "route_stops",
    "RoachEnvWrapper",
    "MultiTownEnv",
    "FAILURE_REASONS",
]

#: Terminal reasons whose penalty also subtracts the ego speed.
SPEED_PENALTY_REASONS = ("collision", "red_light", "stop_sign")
FAILURE_REASONS = ("collision", "red_light", "stop_sign", "blocked", "lateral_deviation")


# --------------------------------------------------------------------------------------------------
# reward terms (pure functions: tested on hand-made states)
# --------------------------------------------------------------------------------------------------
def hazard_speed(distance: float | None, stop_m: float, slow_m: float, max_speed: float) -> float:
    """Desired speed for one hazard at ``distance`` (None: no hazard): 0 within ``stop_m``, then
    linear up to ``max_speed`` at ``stop_m + slow_m`` (Roach: ``vmax · clip(d − stop, 0, slow)/slow``)."""
    if distance is None:
        return float(max_speed)
    return float(max_speed) * float(np.clip(float(distance) - stop_m, 0.0, slow_m)) / slow_m


def desired_speed(cfg: RewardConfig, *, vehicle: float | None = None, pedestrian: float | None = None,
                  light: float | None = None, stop_sign: float | None = None) -> float:
    """v_des: the minimum over the hazards (distances in metres, None = none of that kind)."""
    return min(
        hazard_speed(vehicle, cfg.vehicle_stop_m, cfg.slow_zone_m, cfg.max_speed),
        hazard_speed(pedestrian, cfg.pedestrian_stop_m, cfg.slow_zone_m, cfg.max_speed),
        hazard_speed(light, cfg.light_stop_m, cfg.slow_zone_m, cfg.max_speed),
        hazard_speed(stop_sign, cfg.stop_sign_stop_m, cfg.slow_zone_m, cfg.max_speed),
    )


def step_reward_terms(cfg: RewardConfig, *, speed: float, v_des: float, lateral_m: float, heading_error: float,
                      steer: float, last_steer: float) -> dict[str, float]:
    """Roach's per-step terms: speed, position, rotation (rad), action-change."""
    return {
        "r_speed": 1.0 - abs(float(speed) - float(v_des)) / cfg.max_speed,
        "r_position": -abs(float(lateral_m)) / cfg.position_scale_m,
        "r_rotation": -abs(math.remainder(float(heading_error), 2 * math.pi)),
        "r_action": -cfg.action_penalty if abs(float(steer) - float(last_steer)) > cfg.steer_change else 0.0,
    }


def terminal_reward(reason: str | None, speed: float) -> float:
    """−1 on a failure terminal, minus the ego speed for collision / red light / stop sign; 0 otherwise."""
    if reason is None or reason not in FAILURE_REASONS:
        return 0.0
    return -1.0 - (float(speed) if reason in SPEED_PENALTY_REASONS else 0.0)


class LateralDeviation:
    """Roach's adaptive lateral-distance terminal: a jump of > ``jump`` m in one tick (the route
    switched lanes) allows ``lat + margin``; otherwise the threshold is ``max(min_m, last lat)``."""

    def __init__(self, min_m: float = 3.5, jump: float = 0.8, margin: float = 0.5) -> None:
        self.min_m, self.jump, self.margin = float(min_m), float(jump), float(margin)
        self.reset()

    def reset(self, lat: float = 0.0) -> None:
        self.last = float(lat)

    def update(self, lat: float) -> bool:
        lat = float(lat)
        thresh = lat + self.margin if lat - self.last > self.jump else max(self.min_m, self.last)
        self.last = lat
        return lat > thresh + 1e-2


def _ego_frame(xy: np.ndarray, ego_xy, ego_yaw: float) -> np.ndarray:
    d = np.asarray(xy, float).reshape(-1, 2) - np.asarray(ego_xy, float)
    c, s = math.cos(ego_yaw), math.sin(ego_yaw)
    return np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])


def vehicle_hazard_distance(ego_xy, ego_yaw: float, boxes: np.ndarray, reach: float, corridor_m: float) -> float | None:
    """Centre distance to the nearest vehicle whose centre is ahead (0 < x ≤ reach) in the corridor
    |y| ≤ corridor_m (ego frame: x forward, y right); None when there is none."""
    boxes = np.asarray(boxes, float).reshape(-1, 5)
    if len(boxes) == 0:
        return None
    p = _ego_frame(boxes[:, :2], ego_xy, ego_yaw)
    hit = (p[:, 0] > 0) & (p[:, 0] <= reach) & (np.abs(p[:, 1]) <= corridor_m)
    if not hit.any():
        return None
    return float(np.hypot(p[hit, 0], p[hit, 1]).min())


def pedestrian_hazard_distance(ego_xy, ego_yaw: float, boxes: np.ndarray, velocities: np.ndarray, reach: float,
                               corridor_m: float, lookahead_s: float = 1.0) -> float | None:
    """Like :func:`vehicle_hazard_distance` for pedestrians, testing their position now and
    ``lookahead_s`` ahead on their velocity; the distance is the one now."""
    boxes = np.asarray(boxes, float).reshape(-1, 5)
    if len(boxes) == 0:
        return None
    vel = np.asarray(velocities, float).reshape(-1, 2)
    p0 = _ego_frame(boxes[:, :2], ego_xy, ego_yaw)
    p1 = _ego_frame(boxes[:, :2] + lookahead_s * vel, ego_xy, ego_yaw)
    ahead = (p0[:, 0] > 0) & (p0[:, 0] <= reach)
    inside = (np.abs(p0[:, 1]) <= corridor_m) | (np.abs(p1[:, 1]) <= corridor_m) | (np.sign(p0[:, 1]) != np.sign(p1[:, 1]))
    hit = ahead & inside
    if not hit.any():
        return None
    return float(np.hypot(p0[hit, 0], p0[hit, 1]).min())


def route_stops(world) -> list[tuple[float, int, int]]:
    """``(s along the route of the stop line, approach, control)`` of every junction approach the
    route enters (control 1 = traffic light, 2 = stop sign), in route order."""
    r, m = world.route, world.cmap
    lanes = r.lane
    conn = m.lane_junction[lanes] >= 0
    entry = np.nonzero(conn & np.r_[True, lanes[1:] != lanes[:-1]])[0]
    out = []
    for i in entry:
        a = int(m.lane_approach[lanes[i]])
        if a < 0 or int(m.approach_control[a]) not in (1, 2):
            continue
        mid = m.approach_stop_line[a].mean(axis=0)
        lo = max(int(i) - 15, 0)
        j = lo + int(np.argmin(np.linalg.norm(r.xy[lo : int(i) + 4] - mid, axis=1)))
        out.append((float(r.s_along[j]), a, int(m.approach_control[a])))
    return out


# --------------------------------------------------------------------------------------------------
# the wrapper
# --------------------------------------------------------------------------------------------------
class RoachEnvWrapper(gym.Wrapper):
    """Roach's observation, action, reward and terminals over one ``ThinkTwice-Privileged-v0`` env."""

    def __init__(self, env: gym.Env, reward: RewardConfig | None = None, bev: TeacherBevSpec | None = None,
                 density_range: Sequence[float] | None = None, seed: int | None = None) -> None:
        super().__init__(env)
        self.cfg = reward if reward is not None else RewardConfig()
        self.bev_spec = bev if bev is not None else TeacherBevSpec()
        world = self.env.unwrapped.world
        self.renderer = make_renderer(world, self.bev_spec)
        # the teacher raster replaces the world's (the base env then observes it)
        world.bev, world.bev_config = self.renderer, self.renderer.config
        self.density_range = tuple(float(v) for v in density_range) if density_range is not None else None
        self._default_traffic = (world.n_vehicles, world.n_pedestrians)
        self._rng = np.random.default_rng(seed)
        self.observation_space = spaces.Dict(
            {
                "bev": spaces.Box(0, 255, self.bev_spec.shape, np.uint8),
                "state": spaces.Box(-np.inf, np.inf, (6,), np.float32),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.lateral = LateralDeviation(self.cfg.min_lateral_threshold_m, self.cfg.lateral_jump_m, self.cfg.lateral_margin_m)
        self._stops: list[tuple[float, int, int]] = []
        self._stop_boxes: dict[int, np.ndarray] = {}
        self._stops_done: set[int] = set()
        self._blocked_t = 0.0

    @property
    def world(self):
        return self.env.unwrapped.world

    # --- gym API --------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        if seed is not None:
            self._rng = np.random.default_rng([int(seed), 7])
        w = self.world
        if self.density_range is not None:
            f = float(self._rng.uniform(*self.density_range))
            w.n_vehicles = int(round(self._default_traffic[0] * f))
            w.n_pedestrians = int(round(self._default_traffic[1] * f))
        obs, info = self.env.reset(seed=seed, options=options)
        self._stops = route_stops(w)
        m = w.cmap
        self._stop_boxes = {a: m.approach_trigger_box[a] for _s, a, c in self._stops if c == 2}
        self._stops_done = set()
        self._blocked_t = 0.0
        lat, _ = self._route_errors()
        self.lateral.reset(lat)
        info = dict(info)
        info["traffic"] = (w.n_vehicles, w.n_pedestrians)
        return self._obs(obs), info

    def step(self, action):
        a = checked_action(action, 2, "(acc, steer)")
        w = self.world
        last_steer = float(w.control[1])
        throttle, steer, brake = acc_to_control(a[0], a[1])
        obs, _r, terminated, truncated, info = self.env.step(np.array([throttle, steer, brake], np.float32))
        ev = info["events"]
        terms, hazards, reason = self._reward(ev, steer, last_steer)
        speed = float(w.ego.forward_speed)
        r_terminal = terminal_reward(reason, speed)
        reward = terms["r_speed"] + terms["r_position"] + terms["r_rotation"] + terms["r_action"] + r_terminal
        if reason is not None:
            terminated, truncated = True, False
        elif terminated:
            reason = "route_completed"
        elif truncated:
            reason = "timeout" if info.get("timeout") else "deviated"
        info = dict(info)
        info.update(terms)
        info["r_terminal"] = r_terminal
        info["v_des"] = hazards.pop("v_des")
        info["hazards"] = hazards
        info["reason"] = reason
        info["route_completion"] = float(ev.route_progress_m / max(ev.route_length_m, 1e-6))
        return self._obs(obs), float(reward), bool(terminated), bool(truncated), info

    # --- internals ------------------------------------------------------------------------------
    def _obs(self, obs: dict) -> dict[str, np.ndarray]:
        return {"bev": obs["bev"], "state": obs["state"]}

    def _route_errors(self) -> tuple[float, float]:
        w = self.world
        lat, head = w.route.offset(w.route_index, (w.ego.x, w.ego.y), w.ego.yaw)
        return abs(lat), head

    def hazards(self) -> dict[str, float | None]:
        """Distances (m) of the hazards that lower v_des now (None: none)."""
        w, cfg = self.world, self.cfg
        e = w.ego
        xy, yaw = (e.x, e.y), float(e.yaw)
        out: dict[str, float | None] = {}
        out["vehicle"] = vehicle_hazard_distance(xy, yaw, w.fleet.boxes(), cfg.vehicle_stop_m + cfg.slow_zone_m, cfg.corridor_m)
        crowd = w.crowd
        on_road = crowd.on_road_mask() if crowd is not None and crowd.n else np.zeros(0, bool)
        out["pedestrian"] = (
            pedestrian_hazard_distance(xy, yaw, crowd.boxes()[on_road], crowd.velocity[on_road],
                                       cfg.pedestrian_stop_m + cfg.slow_zone_m, cfg.pedestrian_corridor_m,
                                       cfg.pedestrian_lookahead_s)
            if on_road.any() else None
        )
        s_ego = float(w.route.s_along[min(int(w.route_index), len(w.route.s_along) - 1)])
        states = w.signals.approach_states(w.time)
        light = stop = None
        reach_l = cfg.light_stop_m + cfg.slow_zone_m
        reach_s = cfg.stop_sign_stop_m + cfg.slow_zone_m
        speed = float(e.forward_speed)
        for s_stop, a, control in self._stops:
            d = s_stop - s_ego
            if d < 0.0 or d > max(reach_l, reach_s) + 1.0:
                continue
            if control == 1 and light is None and int(states[a]) in (RED, YELLOW) and d <= reach_l:
                light = d
            elif control == 2 and stop is None and a not in self._stops_done:
                box = self._stop_boxes[a]
                if speed < C.STOPPED_SPEED_MS and points_in_boxes(np.array([[e.x, e.y]]), box[None])[0, 0]:
                    self._stops_done.add(a)
                elif d <= reach_s:
                    stop = d
        out["light"], out["stop_sign"] = light, stop
        return out

    def _ran_stop(self) -> bool:
        """Roach's stop-sign terminal: the ego passed, by up to 5 m along its route, the stop line of a
        stop sign of its route without a full stop in its trigger area. It is the training signal the
        recipe was tuned with, so it stays the teacher's own; the leaderboard's stop-sign infraction
        (CARLA's RunningStopTest, in ``TickEvents.stop_signs``) is what evaluation scores."""
        w = self.world
        s_ego = float(w.route.s_along[min(int(w.route_index), len(w.route.s_along) - 1)])
        for s_stop, a, control in self._stops:
            if control == 2 and a not in self._stops_done and s_stop < s_ego <= s_stop + 5.0:
                self._stops_done.add(a)
                return True
        return False

    def _reward(self, ev, steer: float, last_steer: float):
        cfg = self.cfg
        w = self.world
        hz = self.hazards()
        v_des = desired_speed(cfg, vehicle=hz["vehicle"], pedestrian=hz["pedestrian"], light=hz["light"], stop_sign=hz["stop_sign"])
        lat, head = self._route_errors()
        speed = float(w.ego.forward_speed)
        terms = step_reward_terms(cfg, speed=speed, v_des=v_des, lateral_m=lat, heading_error=head, steer=steer, last_steer=last_steer)
        # terminals (in Roach's order of importance)
        reason = None
        if ev.collisions:
            reason = "collision"
        elif ev.red_lights:
            reason = "red_light"
        elif self._ran_stop():
            reason = "stop_sign"
        self._blocked_t = self._blocked_t + w.dt if speed < cfg.blocked_speed_ms else 0.0
        off = self.lateral.update(lat)
        if reason is None and self._blocked_t >= cfg.blocked_s:
            reason = "blocked"
        if reason is None and off:
            reason = "lateral_deviation"
        hz["v_des"] = v_des
        return terms, hz, reason


# --------------------------------------------------------------------------------------------------
# training env over several towns
# --------------------------------------------------------------------------------------------------
class MultiTownEnv(gym.Env):
    """A :class:`RoachEnvWrapper` per training town; each episode draws its town."""

    metadata = {"render_modes": []}

    def __init__(self, env: EnvConfig | dict | None = None, reward: RewardConfig | dict | None = None,
                 bev: TeacherBevSpec | dict | None = None, vehicles: int | None = None, pedestrians: int | None = None) -> None:
        super().__init__()
        self.env_cfg = env if isinstance(env, EnvConfig) else EnvConfig.from_dict(env)
        self.reward_cfg = reward if isinstance(reward, RewardConfig) else RewardConfig.from_dict(reward)
        self.bev_spec = bev if isinstance(bev, TeacherBevSpec) else TeacherBevSpec.from_dict(bev)
        self._traffic = (vehicles, pedestrians)
        self.observation_space = spaces.Dict(
            {
                "bev": spaces.Box(0, 255, self.bev_spec.shape, np.uint8),
                "state": spaces.Box(-np.inf, np.inf, (6,), np.float32),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self._envs: dict[str, RoachEnvWrapper] = {}
        self.current: RoachEnvWrapper | None = None
        self.town: str | None = None
        w = np.asarray(self.env_cfg.town_weights if self.env_cfg.town_weights is not None else [1.0] * len(self.env_cfg.towns), float)
        self._p = w / w.sum()

    def _env(self, town: str) -> RoachEnvWrapper:
        if town not in self._envs:
            c = self.env_cfg
            base = gym.make(
                "ThinkTwice-Privileged-v0",
                town=town,
                vehicles=self._traffic[0],
                pedestrians=self._traffic[1],
                tick_hz=c.tick_hz,
                bev_size=int(self.bev_spec.size_px),
                bev_pixels_per_meter=float(self.bev_spec.pixels_per_meter),
                route_length=tuple(c.route_length),
                jaywalk_share=c.jaywalk_share,
                disable_env_checker=True,
            )
            # every reset passes the wrapper a seed from this env's RNG, so its own seed is only a default;
            # it is not drawn from that RNG, which would make the episodes depend on which towns exist yet
            self._envs[town] = RoachEnvWrapper(base, self.reward_cfg, self.bev_spec, c.density_range,
                                               seed=zlib.crc32(town.encode()))
        return self._envs[town]

    @property
    def world(self):
        return self.current.world if self.current is not None else None

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        options = dict(options or {})
        town = options.pop("town", None)
        if town is None:
            town = str(self.np_random.choice(list(self.env_cfg.towns), p=self._p))
        elif heldout_of(town):
            raise ValueError(f"reset: {town} is (or matches) the held-out evaluation town {heldout_of(town)}; never train in it")
        self.town = town
        self.current = self._env(town)
        if "route" not in options and self.env_cfg.suite_share > 0 and self.np_random.random() < self.env_cfg.suite_share:
            picked = self._suite_route(town)
            if picked is not None:
                options["route"], options["scenarios"], _rid = picked
        obs, info = self.current.reset(seed=int(self.np_random.integers(2**31)), options=options or None)
        info["town"] = town
        return obs, info

    def _suite_route(self, town: str):
        """A random (keypoints, scenarios, id) of the town's training suite (hold-out excluded)."""
        if not hasattr(self, "_suite_cache"):
            self._suite_cache: dict[str, list] = {}
        if town not in self._suite_cache:
            items = []
            try:
                suite = load_benchmarks(self.env_cfg.benchmarks_path).suite(f"train_{town}")
            except Exception:  # noqa: BLE001 - no training suite for this town: random routes only
                suite = None
            if suite is not None:
                defs = suite.route_defs
                keep = defs[: max(len(defs) - int(self.env_cfg.suite_holdout), 0)]
                scen = suite.scenario_defs
                items = [(r.keypoints, [sc.as_json() for sc in scen.get(r.id, [])], r.id) for r in keep]
            self._suite_cache[town] = items
        items = self._suite_cache[town]
        if not items:
            return None
        return items[int(self.np_random.integers(len(items)))]

    def step(self, action):
        if self.current is None:
            raise RuntimeError("MultiTownEnv: call reset() first")
        obs, r, te, tr, info = self.current.step(action)
        info["town"] = self.town
        return obs, r, te, tr, info

    def close(self) -> None:
        for e in self._envs.values():
            e.close()
        self._envs.clear()


def make_env_fn(env: EnvConfig | dict | None, reward: RewardConfig | dict | None, bev: TeacherBevSpec | dict | None,
                rank: int = 0, seed: int = 0,
                monitor: bool = True, **traffic: Any):
    """A picklable factory for SubprocVecEnv workers (each worker gets its own seed)."""

    def _init():
        import torch

        torch.set_num_threads(1)
        e: gym.Env = MultiTownEnv(env, reward, bev, **traffic)
        e.reset(seed=seed + 1000 * rank)
        if monitor:
            from stable_baselines3.common.monitor import Monitor

            e = Monitor(e, info_keywords=("reason", "route_completion", "town"))
        return e

    return _init
