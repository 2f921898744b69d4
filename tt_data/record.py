"""Drive one planned episode at 10 Hz, save every ``frame_every``-th tick, apply the drop rules, write it.

The episode plan (:func:`plan_episode`) is a pure function of ``(config, seed, episode number)``: town,
route (a training-suite route with its scenarios, or a random route), weather × daylight, traffic
density, world seed and steer-noise seed. :func:`record_episode` then depends on nothing else — not
on which process runs it or what it ran before — so the same seed gives the same frames.

Per tick (the order matters for the labels): the driver sees the world at tick ``t`` and returns
the control; on a saved tick the frame stores the sensors, measurements and teacher outputs at ``t``
and that executed control; then the world steps. The episode ends at the first collision or red
light (like Roach's terminal events), when the ego is stuck (standing ``stuck_s``), at route
completion, timeout, route deviation or ``episode_frames``.

Drop rules (SPEC §7, :func:`drop_rules`): the last ``drop_before_infraction`` frames before a
collision / red light, and the frames of the final standstill of a stuck episode after its first
``stuck_keep_s``. The first 4 dropped frames stay in the file with ``keep = False`` (they are the
futures of the last kept frames, read by index), the rest are not stored; each rule's count is in the
episode's metadata (``dropped``), with ``recorded`` (frames recorded) and ``rows`` (frames stored).
A driver with an ``expert_in_control`` flag (DAgger's, :mod:`tt_data.dagger`) adds one rule,
``learner_control``: frames whose next 2 s the learner drove in part (:func:`expert_mask`) stay in the
file, as history and futures, but are not kept, except, with ``critical_acc`` set, Roach's critical frames
(:func:`critical_mask`): a frame the learner drove whose acc differs from the teacher's by more than
that. Those keep the teacher's labels of that frame (action, value, feature), and their waypoints and
future labels are masked (``future_index`` −1: the pose reached next is the learner's, not a label).

Recovery views (``view_shift_share`` > 0; TransFuser++'s camera augmentation, which shifts half its
samples up to ±1 m sideways and ±5°, rendered here exactly instead of warped): on a drawn share of the
saved frames the ego is moved sideways and turned for that frame's reads only (:func:`shifted_ego`),
so its sensors, measurements (target point, GNSS, compass) and the teacher's BEV, outputs and action
labels are the shifted pose's, and its waypoints are the ego's true path seen from there: the way back
to the lane, labelled by the teacher from its own view, which a demonstration never shows. The drive
itself (every control, every tick) is the one without shifts, so the unshifted frames are those of the
same collection made with ``view_shift_share`` 0. The draws come from their own generator, seeded by
``(seed, episode)``.
"""

from __future__ import annotations

from collections import OrderedDict
from contextlib import contextmanager

import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from tt_agents.registry import load_agent
from tt_data import teacher_io
from tt_data.driver import FrameLabels, labels_for
from tt_data.episode import EpisodeWriter, encode_lidar, lidar_tables
from tt_data.schema import (
    CAMERAS,
    FUTURE_STEPS,
    MAP_LEVELS,
    SCHEMA_VERSION,
    CollectConfig,
    frame_fields,
    meas_dtype,
)
from tt_envs import constants as C
from tt_envs.controls import executed_acc
from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_envs.progress import Heartbeat
from tt_envs.sensors.rig import default_rig, lidar2img
from tt_envs.sensors.lidar import LidarSpec
from tt_envs.sensors.suite import SensorSuite, SuiteConfig
from tt_envs.sensors.weather import WeatherSpec
from tt_envs.towns import GEN_PREFIX
from tt_envs.world import World, WorldConfig
from tt_leaderboard.sensor_interface import SensorInterface, global_plans

__all__ = ["EpisodePlan", "plan_episode", "record_episode", "drop_rules", "expert_mask", "critical_mask", "futures_from_poses", "downsample_labels",
           "shifted_ego", "shift_pose", "view_shifts"]

#: Distance from the route that ends the episode (the envs' ROUTE_DEVIATION_M).
ROUTE_DEVIATION_M = 30.0
STANDING_MS = 0.1


@dataclass(frozen=True)
class EpisodePlan:
    episode: int
    town: str
    route: str  # "train_town01/17" or "random"
    seed: int  # world seed
    noise_seed: int
    weather: str
    daylight: str
    traffic_scale: float


def plan_episode(cfg: CollectConfig, k: int) -> EpisodePlan:
    """Episode ``k`` of the collection of ``cfg`` (every draw in a fixed order, whatever the branch)."""
    rng = np.random.default_rng([int(cfg.seed) & 0xFFFFFFFF, int(k)])
    if cfg.generated_share is None:
        town = cfg.towns[int(rng.integers(len(cfg.towns)))]
    else:  # two draws: which kind of town, then which town of that kind (one kind alone: that kind)
        generated = [t for t in cfg.towns if t.startswith(GEN_PREFIX)]
        presets = [t for t in cfg.towns if not t.startswith(GEN_PREFIX)]
        pool = generated if (rng.random() < cfg.generated_share and generated) or not presets else presets
        town = pool[int(rng.integers(len(pool)))]
    use_suite = bool(rng.random() < cfg.suite_route_share)
    pick = float(rng.random())
    weather = cfg.weathers[int(rng.integers(len(cfg.weathers)))]
    daylight = cfg.daylights[int(rng.integers(len(cfg.daylights)))]
    scale = float(rng.uniform(*cfg.traffic_scale))
    seed = int(rng.integers(2**31 - 1))
    noise_seed = int(rng.integers(2**31 - 1))
    route = "random"
    suite = _train_suite(town) if use_suite else None
    if suite is not None:
        ids = [r.id for r in suite.route_defs]
        i = min(int(pick * len(ids)), len(ids) - 1)
        if i < len(ids) - cfg.suite_holdout:  # the validation routes stay unseen (the same draws, so other episodes do not move)
            route = f"{suite.name}/{ids[i]}"
    return EpisodePlan(int(k), town, route, seed, noise_seed, weather, daylight, scale)


def _train_suite(town: str):
    bench = load_benchmarks()
    name = f"train_{town}"
    return bench.suite(name) if name in bench.names() else None


# --------------------------------------------------------------------------------------------------
# pure helpers (tested on hand-made data)
# --------------------------------------------------------------------------------------------------
def drop_rules(rows: int, end: str, stuck_start_row: int | None, cfg: CollectConfig) -> tuple[np.ndarray, dict[str, int]]:
    """``keep`` mask of an episode of ``rows`` frames that ended with ``end``, and the count per rule."""
    keep = np.ones(rows, bool)
    counts = {"before_collision": 0, "before_red_light": 0, "stuck": 0}
    if end in ("collision", "red_light") and cfg.drop_before_infraction > 0:
        lo = max(rows - cfg.drop_before_infraction, 0)
        counts["before_" + end] = rows - lo
        keep[lo:] = False
    elif end == "stuck" and stuck_start_row is not None:
        lo = min(stuck_start_row + int(round(cfg.stuck_keep_s / cfg.frame_dt)), rows)
        counts["stuck"] = rows - lo
        keep[lo:] = False
    return keep, counts


def expert_mask(row_ticks: np.ndarray, learner_ticks: np.ndarray, horizon_ticks: int) -> np.ndarray:
    """Rows whose tick ``t`` and the ``horizon_ticks - 1`` ticks after it were all executed by the
    expert (no tick of ``learner_ticks`` in ``[t, t + horizon_ticks)``): only there is the pose
    reached 0.5 … 2 s later the expert's, i.e. a true waypoint label (:mod:`tt_data.dagger`)."""
    lt = np.sort(np.asarray(learner_ticks, np.int64))
    t = np.asarray(row_ticks, np.int64)
    return np.searchsorted(lt, t, "left") == np.searchsorted(lt, t + int(horizon_ticks), "left")


def critical_mask(row_ticks: np.ndarray, learner_ticks: np.ndarray, control: np.ndarray, teacher_action: np.ndarray,
                  threshold: float) -> np.ndarray:
    """Roach's critical frames: rows whose own tick the learner executed and where its acc (``control``
    (rows, 3) throttle, steer, brake -> −brake when braking, else throttle: ``tt_envs.controls.executed_acc``) differs from the teacher's
    (``teacher_action[:, 0]``) by more than ``threshold``. Those states are where the learner goes wrong
    (drives on where the teacher slows, stands where it goes); the teacher's label there is the lesson."""
    acc = executed_acc(control)
    learner_row = np.isin(np.asarray(row_ticks, np.int64), np.asarray(learner_ticks, np.int64))
    return learner_row & (np.abs(acc - np.asarray(teacher_action, np.float64)[:, 0]) > float(threshold))


def futures_from_poses(pose: np.ndarray, steps: int = FUTURE_STEPS, origin: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(rows, 3)`` world poses -> ``waypoints`` (rows, steps, 2) in each frame's ego frame (x forward,
    y right) and ``future_index`` (rows, steps) (-1 past the end, waypoints 0 there). With ``origin``
    (rows, 3) the waypoints are seen from those poses instead (a recovery view's shifted pose)."""
    n = len(pose)
    o = pose if origin is None else np.asarray(origin, np.float64)
    idx = np.arange(n)[:, None] + np.arange(1, steps + 1)[None, :]
    valid = idx < n
    fut = pose[np.minimum(idx, n - 1), :2]
    d = fut - o[:, None, :2]
    c, s = np.cos(o[:, 2])[:, None], np.sin(o[:, 2])[:, None]
    wp = np.stack([c * d[..., 0] + s * d[..., 1], -s * d[..., 0] + c * d[..., 1]], axis=-1)
    wp[~valid] = 0.0
    return wp.astype(np.float32), np.where(valid, idx, -1).astype(np.int32)


def shift_pose(pose: np.ndarray, shift: np.ndarray, sign: float = 1.0) -> np.ndarray:
    """World poses ``(..., 3)`` moved by ``shift`` ``(..., 2)`` = (lateral m along the ego's right, yaw rad);
    ``sign=-1`` undoes it (the lateral step is along the unshifted heading either way)."""
    pose = np.asarray(pose, np.float64)
    shift = np.asarray(shift, np.float64)
    yaw = pose[..., 2] - (shift[..., 1] if sign < 0 else 0.0)
    lat = sign * shift[..., 0]
    out = pose.copy()
    out[..., 0] = pose[..., 0] - np.sin(yaw) * lat  # the ego's right is (-sin yaw, cos yaw) (y south, yaw clockwise)
    out[..., 1] = pose[..., 1] + np.cos(yaw) * lat
    out[..., 2] = np.remainder(pose[..., 2] + sign * shift[..., 1] + np.pi, 2 * np.pi) - np.pi
    return out


@contextmanager
def shifted_ego(world, lateral_m: float, yaw_rad: float) -> Iterator[None]:
    """The world's ego moved ``lateral_m`` to its right and turned ``yaw_rad`` clockwise while inside,
    for reads (sensors, BEV, measurements) only: the pose is put back on exit, and nothing steps."""
    e = world.ego
    x, y, yaw = e.x, e.y, e.yaw
    p = shift_pose(np.array([x, y, yaw]), np.array([lateral_m, yaw_rad]))
    e.x, e.y, e.yaw = float(p[0]), float(p[1]), float(p[2])
    try:
        yield
    finally:
        e.x, e.y, e.yaw = x, y, yaw


def view_shifts(cfg: CollectConfig, episode: int, rows: int) -> np.ndarray:
    """``(rows, 2)`` (lateral m, yaw rad) of an episode's first ``rows`` saved frames: zero but on a
    ``view_shift_share`` of them, uniform in ±``view_shift_m`` and ±``view_shift_deg`` there. Drawn
    from ``(seed, episode)`` alone, 3 numbers per frame, so frame ``t``'s shift does not depend on how
    long the episode runs."""
    u = np.random.default_rng([int(cfg.seed) & 0xFFFFFFFF, int(episode), 0x5F1F7]).random((rows, 3))
    on = u[:, 0] < cfg.view_shift_share
    lat = (2.0 * u[:, 1] - 1.0) * cfg.view_shift_m
    yaw = (2.0 * u[:, 2] - 1.0) * math.radians(cfg.view_shift_deg)
    return np.where(on[:, None], np.stack([lat, yaw], -1), 0.0).astype(np.float32)


def downsample_labels(depth: np.ndarray, semantic: np.ndarray, stride: int) -> tuple[np.ndarray, np.ndarray]:
    """(N, H, W) depth / semantics -> (N, H/s, W/s): the nearest depth of each s×s block and the class
    of that nearest pixel."""
    n, H, W = depth.shape
    s = int(stride)
    if s == 1:
        return depth.astype(np.float16), semantic.astype(np.uint8)
    blk = depth.reshape(n, H // s, s, W // s, s).transpose(0, 1, 3, 2, 4).reshape(n, H // s, W // s, s * s)
    a = blk.argmin(axis=-1)[..., None]
    sb = semantic.reshape(n, H // s, s, W // s, s).transpose(0, 1, 3, 2, 4).reshape(n, H // s, W // s, s * s)
    return np.take_along_axis(blk, a, -1)[..., 0].astype(np.float16), np.take_along_axis(sb, a, -1)[..., 0].astype(np.uint8)


# --------------------------------------------------------------------------------------------------
# per-process runtime: one World + SensorSuite per town, the most recent RUNTIME_TOWNS of them kept
# --------------------------------------------------------------------------------------------------
#: Towns whose World + SensorSuite a worker keeps: enough for every preset, bounded for collections
#: over hundreds of generated towns (each holds its map, rasters and scene).
RUNTIME_TOWNS = 8


class _Runtime:
    def __init__(self, cfg: CollectConfig) -> None:
        self.cfg = cfg
        self.worlds: OrderedDict[str, Any] = OrderedDict()
        self.suites: dict[str, Any] = {}
        self.defaults: dict[str, tuple[int, int]] = {}
        self.tio = teacher_io.load(cfg.checkpoint)

    def get(self, town: str):
        if town in self.worlds:
            self.worlds.move_to_end(town)
        else:
            if len(self.worlds) >= RUNTIME_TOWNS:
                old, _ = self.worlds.popitem(last=False)
                self.suites.pop(old, None)
            c = self.cfg
            w = World(WorldConfig(town=town, tick_hz=c.tick_hz, route_length=tuple(c.route_length)))
            rig = {s.id: s for s in default_rig(c.camera_width, c.camera_height, c.camera_fov)}
            lidar = LidarSpec(channels=c.lidar_channels, horizontal_resolution=c.lidar_horizontal_resolution)
            self.suites[town] = SensorSuite(w, SuiteConfig(tuple(rig[k] for k in CAMERAS), ("rgb", "depth", "semantic"), lidar))
            self.defaults[town] = (int(w.n_vehicles), int(w.n_pedestrians))
            self.worlds[town] = w
        return self.worlds[town], self.suites[town]


_RUNTIMES: dict[str, _Runtime] = {}


def runtime(cfg: CollectConfig) -> _Runtime:
    key = json.dumps(cfg.plan_dict(), sort_keys=True)
    if key not in _RUNTIMES:
        _RUNTIMES.clear()
        _RUNTIMES[key] = _Runtime(cfg)
    return _RUNTIMES[key]


def calibration_of(suite) -> dict[str, dict[str, np.ndarray]]:
    lid = suite.lidar.spec
    cal = {sp.id: {"K": sp.K, "cam2ego": sp.cam2ego, "ego2img": sp.ego2img,
                   "lidar2img": lidar2img(sp, (lid.x, lid.y, lid.z))} for sp in suite.config.cameras}
    cal["lidar"] = lidar_tables(suite.lidar)
    return cal


# --------------------------------------------------------------------------------------------------
# the episode
# --------------------------------------------------------------------------------------------------
def record_episode(cfg: CollectConfig, plan: EpisodePlan, path: str | Path, heartbeats: str | None = None) -> dict:
    """Drive and write episode ``plan`` to ``path`` (atomically); return its index entry. With
    ``heartbeats`` (a :class:`~tt_envs.progress.LiveProgress` folder) the frames recorded so far are
    reported there as it drives."""

    t_start = time.perf_counter()
    rt = runtime(cfg)
    world, suite = rt.get(plan.town)
    setup_s = time.perf_counter() - t_start  # this process's first episode in a town compiles it
    dv, dp = rt.defaults[plan.town]
    world.n_vehicles = int(cfg.vehicles) if cfg.vehicles is not None else int(round(dv * plan.traffic_scale))
    world.n_pedestrians = int(cfg.pedestrians) if cfg.pedestrians is not None else int(round(dp * plan.traffic_scale))
    keypoints, scenarios = None, None
    if plan.route != "random":
        sname, rid = plan.route.split("/")
        s = _train_suite(plan.town)
        keypoints = s.route(rid).keypoints
        scenarios = [x.as_json() for x in s.scenario_defs.get(rid, [])] or None
    world.reset(plan.seed, route_keypoints=keypoints, scenarios=scenarios)
    suite.cameras.weather = WeatherSpec.from_names(plan.weather, plan.daylight)

    agent = load_agent(cfg.driver, cfg.driver_config)
    if not agent.privileged:
        raise ValueError(f"driver: {cfg.driver!r} is not a privileged agent; the collection needs the world (privileged = True)")
    sensors = SensorInterface(agent.sensors(), privileged=True)
    agent.set_world(world)
    agent.set_global_plan(*global_plans(world))
    if hasattr(agent, "seed_noise"):
        agent.seed_noise(plan.noise_seed)

    tio = rt.tio
    fields = frame_fields(cfg, tio.bev_shape, tio.map_shapes())
    mdt = meas_dtype(fields)
    tables = calibration_of(suite)
    lid_tab = tables["lidar"]
    rows: list[dict[str, Any]] = []
    every, dt = int(cfg.frame_every), world.dt
    stuck_ticks = int(math.ceil(cfg.stuck_s / dt))
    standing, stand_start_tick = 0, None
    learner_ticks: list[int] = []  # ticks a DAgger driver's learner executed (see expert_mask)
    tracks_control = hasattr(agent, "expert_in_control")
    if cfg.critical_acc is not None and not tracks_control:
        raise ValueError(f"critical_acc: {cfg.critical_acc} needs a DAgger driver (one with a learner, e.g. student_dagger); "
                         f"driver {cfg.driver!r} drives every frame itself")
    end = None
    writer = EpisodeWriter(path, fields, cfg.compression_level, capacity=cfg.episode_frames)
    beat = Heartbeat(heartbeats, f"{plan.episode:06d}", f"episode {plan.episode} ({plan.town})", cfg.episode_frames, "frames")
    shifts = view_shifts(cfg, plan.episode, cfg.episode_frames + 1) if cfg.view_shift_share > 0 else None
    try:
        while end is None:
            ctrl = agent(sensors.read(world), float(world.time))
            if world.frame % every == 0:
                lab = getattr(agent, "last_labels", None)
                if not (isinstance(lab, FrameLabels) and lab.frame == world.frame and lab.episode == world.episode):
                    lab = labels_for(tio, world, False)
                if shifts is None:
                    big, count = _big_row(suite, lab, cfg, lid_tab)
                    rows.append({**_meas_row(world, ctrl, lab, C), "lidar_count": count})
                else:
                    sh = shifts[len(rows)]
                    with shifted_ego(world, float(sh[0]), float(sh[1])):
                        if sh.any():  # the teacher labels the pose it sees; an emergency brake stays one
                            lab = labels_for(tio, world, lab.emergency_brake, (float(lab.label_alpha[0]), float(lab.label_beta[0])))
                        big, count = _big_row(suite, lab, cfg, lid_tab)
                        rows.append({**_meas_row(world, ctrl, lab, C), "lidar_count": count, "view_shift": sh})
                writer.append(big)
            if tracks_control and not agent.expert_in_control:
                learner_ticks.append(int(world.frame))
            ev = world.step(ctrl.throttle, ctrl.steer, ctrl.brake)
            if ev.speed < STANDING_MS:
                if standing == 0:
                    stand_start_tick = world.frame
                standing += 1
            else:
                standing = 0
            if ev.collisions:
                end = "collision"
            elif ev.red_lights:
                end = "red_light"
            elif ev.route_completed:
                end = "completed"
            elif standing >= stuck_ticks:
                end = "stuck"
            elif world.time >= world.timeout_s:
                end = "timeout"
            elif ev.route_distance_m >= ROUTE_DEVIATION_M:
                end = "deviation"
            elif len(rows) >= cfg.episode_frames and world.frame % every == 0:
                end = "max_frames"
            beat.beat(len(rows))
        recorded = len(rows)
        ticks = np.array([r["tick"] for r in rows], np.int64)
        stuck_row = None
        if end == "stuck" and stand_start_tick is not None:
            stuck_row = int(np.searchsorted(ticks, stand_start_tick))
        keep, dropped = drop_rules(recorded, end, stuck_row, cfg)
        critical = np.zeros(recorded, bool)
        if tracks_control:
            learner = np.asarray(learner_ticks, np.int64)
            expert = expert_mask(ticks, learner, FUTURE_STEPS * every)
            if cfg.critical_acc is not None:
                critical = keep & critical_mask(ticks, learner, np.stack([r["control"] for r in rows]),
                                                np.stack([r["teacher_action"] for r in rows]), cfg.critical_acc)
            dropped["learner_control"] = int((keep & ~expert & ~critical).sum())
            keep &= expert | critical
        # dropped frames are stored only as far as the kept ones need them as futures
        kept_rows = np.flatnonzero(keep)
        n = min(recorded, (int(kept_rows[-1]) + 1 if len(kept_rows) else 0) + FUTURE_STEPS)
        meas = np.zeros(n, mdt)
        for name in mdt.names:
            if name in rows[0]:
                meas[name] = np.stack([np.asarray(r[name]) for r in rows[:n]])
        if shifts is None:
            wp, fi = futures_from_poses(meas["pose"])
        else:  # the ego's true path, seen from each frame's (possibly shifted) pose
            wp, fi = futures_from_poses(shift_pose(meas["pose"], meas["view_shift"], -1.0), origin=meas["pose"])
        crit = critical[:n]
        wp[crit], fi[crit] = 0.0, -1  # a learner-driven frame's future is the learner's: no waypoint label
        meas["waypoints"], meas["future_index"] = wp, fi
        meas["keep"] = keep[:n]
        meta = {
            "schema_version": SCHEMA_VERSION, "episode": plan.episode, "plan": asdict(plan), "town": plan.town,
            "route": plan.route, "route_length_m": float(world.route.length), "weather": plan.weather,
            "town_generator": world.cmap.layout.generator,
            "daylight": plan.daylight, "vehicles": int(world.n_vehicles), "pedestrians": int(world.n_pedestrians),
            "driver": cfg.driver, "teacher_checkpoint": Path(tio.path).name, "bev_layout": tio.bev_layout(),
            "tick_hz": float(cfg.tick_hz), "frame_every": int(cfg.frame_every), "end": end, "rows": n, "recorded": recorded,
            "frames": int(keep.sum()), "critical_frames": int(critical.sum()), "dropped": dropped, "emergency_brake_frames": int(meas["emergency_brake"].sum()),
            "config": cfg.plan_dict(),
        }
        digest, size = writer.finish(meas, tables, meta)
    except BaseException:
        writer.abort()
        raise
    finally:
        beat.close()
    return {"episode": plan.episode, "file": Path(path).name, "town": plan.town, "town_generator": meta["town_generator"],
            "route": plan.route,
            "driver": cfg.driver, "weather": f"{plan.weather}{plan.daylight}", "vehicles": meta["vehicles"],
            "pedestrians": meta["pedestrians"], "rows": n, "frames": meta["frames"], "critical_frames": meta["critical_frames"],
            "dropped": dropped, "end": end,
            "emergency_brake_frames": meta["emergency_brake_frames"], "sha256": digest, "bytes": size,
            "wall_s": round(time.perf_counter() - t_start, 3), "setup_s": round(setup_s, 3)}


def _meas_row(world, ctrl, lab: FrameLabels, C) -> dict[str, Any]:
    m = world.measurements()
    e = world.ego
    o = lab.out
    return {
        "tick": world.frame, "time": world.time, "pose": np.array([e.x, e.y, e.yaw]), "speed": m.speed,
        "velocity": m.velocity, "target_point": m.target_point, "command": C.command_index(m.command),
        "gnss": m.gnss, "imu": m.imu, "control": ctrl.as_array(), "emergency_brake": lab.emergency_brake,
        "teacher_state": lab.state, "teacher_action": o["action"], "teacher_value": o["value"],
        "teacher_alpha": o["alpha"], "teacher_beta": o["beta"], "label_alpha": lab.label_alpha,
        "label_beta": lab.label_beta,
    }


def _big_row(suite, lab: FrameLabels, cfg: CollectConfig, lid_tab) -> tuple[dict[str, np.ndarray], int]:
    im = suite.images()
    rgb = np.stack([im[c]["rgb"] for c in CAMERAS])
    depth, sem = downsample_labels(np.stack([im[c]["depth"] for c in CAMERAS]), np.stack([im[c]["semantic"] for c in CAMERAS]),
                                   cfg.label_stride)
    pts, n = suite.scan()
    row = {"rgb": rgb, "depth": depth, "semantic": sem, "lidar": encode_lidar(pts, n, lid_tab), "bev": lab.bev,
           "teacher_feature": lab.out["feature"].astype(np.float32)}
    for k in MAP_LEVELS:
        row[f"teacher_map{k}"] = lab.out[f"map{k}"].astype(np.float16)
    return row, int(n)
