"""What one demonstration frame holds: the collection config and the one typed table of fields.

A *frame* is one 2 Hz sample (every ``frame_every``-th tick of the 10 Hz simulation) of an episode.
:func:`frame_fields` is the single table of every stored field (name, dtype, shape, where it lives,
codec, meaning); the writer (:mod:`tt_data.episode`), the loader (:mod:`tt_data.dataset`), ``data
stats`` and ``docs/dataset.md`` all read it, so a field exists in exactly one place.

Storage classes:

* ``meas`` fields are packed into one compound HDF5 dataset (one row per frame): one read gives a
  frame's every small value, and ``meas[t + 1 : t + 5]`` gives its 4 futures in one read;
* the other fields are one chunked dataset each (one chunk per frame, so a random read decodes one
  frame), compressed losslessly with Blosc (zstd, byte shuffle) — float16 where stated.

Student camera resolution (the default ``camera_width``): a pinhole of horizontal FOV 150° has focal
``f = (W / 2) / tan(75°) = W / 7.46`` px; a 1.8 m pedestrian 20 m ahead is ``f · 1.8 / 20`` px tall,
so ``≥ 4 px`` needs ``W ≥ 332``. We take **384 × 192** (2:1 like ThinkTwice's 896 × 448, both sides
multiples of 32 for the image backbone's strides): the pedestrian is 4.6 px tall.

Depth and semantics are stored at ``1 / label_stride`` of the camera (default 8: 48 × 24), the grid
the student's lift-splat depth head and semantic head predict on (ThinkTwice's 896 × 448 input at
stride 16 gives 56 × 28; our 384 × 192 at stride 8 gives the nearest grid, 48 × 24). Each cell holds
the *nearest* surface of its 8 × 8 block (min-pooled depth, BEVDepth's rule, so thin objects survive)
and the semantic class of that same pixel.

LiDAR: every ray of the ray-cast LiDAR returns at most one point on a fixed (channel, azimuth) grid,
so a scan is stored as the horizontal range of each ray (float16, 0 = no return), XOR-ed with the
float16 range of the ray's flat-ground return (stored once per file): every ray that hits the ground
— most of them — stores 0, which compresses to almost nothing. The reader rebuilds the fixed-size
``(rays, 4)`` ``[x, y, z, intensity]`` array (sensor frame, rows past ``count`` zero) from the ray
tables: coordinates carry float16 range precision (≤ 2⁻¹² relative), intensity is CARLA's
``exp(-a · range)`` of that range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from pydantic import Field, ValidationInfo, field_validator, model_validator

from tt_envs import constants as C
from tt_envs.config import ConfigModel
from tt_envs.sensors.rig import DEFAULT_FOV
from tt_envs.sensors.weather import DAYLIGHTS, WEATHERS
from tt_envs.towns import HELDOUT_TOWNS, TRAINING_TOWNS, expand_towns, heldout_of, town_names

__all__ = [
    "CollectConfig",
    "FieldSpec",
    "frame_fields",
    "meas_dtype",
    "CAMERAS",
    "TRAINING_TOWNS",
    "HELDOUT_TOWNS",
    "MAP_LEVELS",
    "FUTURE_STEPS",
    "SCHEMA_VERSION",
    "OPTIONAL_MEAS",
    "VIEW_SHIFT_KEYS",
    "pedestrian_height_px",
]

SCHEMA_VERSION = 1
#: The four cameras of SPEC §6, in storage order.
CAMERAS = ("front", "left", "right", "back")
#: The teacher conv maps (0-based index into ``export_features(...)["maps"]``) the ThinkTwice pyramid
#: distils (SPEC §7/§9: 32×21², 64×10², 128×4², 256×2²).
MAP_LEVELS = (2, 3, 4, 5)
#: Future frames (+0.5 … +2.0 s at 2 Hz).
FUTURE_STEPS = 4


#: The cameras a collection stores by default (see the module docstring for why 384 x 192).
COLLECT_CAMERA_WIDTH = 384
COLLECT_CAMERA_HEIGHT = 192


def pedestrian_height_px(width: int, fov_deg: float = DEFAULT_FOV, height_m: float = 1.8, distance_m: float = 20.0) -> float:
    """Image height (px) of a ``height_m`` tall pedestrian ``distance_m`` ahead, square pixels."""
    f = (width / 2.0) / math.tan(math.radians(fov_deg) / 2.0)
    return f * height_m / distance_m


class CollectConfig(ConfigModel):
    """Everything that decides the frames of a collection (stored in the index and every file)."""

    seed: int = 0
    frames: int = Field(1000, ge=1, description="kept frames to collect at least (a prefix of the episode plan)")
    towns: list[str] = Field(default_factory=lambda: list(TRAINING_TOWNS))
    allow_heldout: bool = False
    driver: str = "roach_eb"
    driver_config: dict | None = None
    checkpoint: str | None = Field(None, description="teacher checkpoint for the labels (None: the shipped roach.zip)")
    # sensors
    camera_width: int = Field(COLLECT_CAMERA_WIDTH, ge=16, le=4096)
    camera_height: int = Field(COLLECT_CAMERA_HEIGHT, ge=8, le=4096)
    camera_fov: float = Field(DEFAULT_FOV, gt=0.0, lt=180.0)
    label_stride: int = Field(8, ge=1, le=64)
    lidar_channels: int = Field(32, ge=1, le=128)
    lidar_horizontal_resolution: int = Field(1024, ge=8, le=8192)
    # time
    tick_hz: float = Field(C.DEFAULT_TICK_HZ, ge=1.0, le=100.0)
    frame_every: int = Field(5, ge=1, description="ticks per saved frame (10 Hz / 5 = 2 Hz)")
    episode_frames: int = Field(240, ge=8, description="saved frames per episode at most (240 = 120 s)")
    # episode draw
    suite_route_share: float = Field(0.5, ge=0.0, le=1.0, description="share of episodes on the training suites' routes")
    generated_share: float | None = Field(None, ge=0.0, le=1.0, description="share of episodes in the gen: towns of `towns` "
                                          "(the rest in its presets); None: every town equally likely")
    suite_holdout: int = Field(2, ge=0, description="the last routes of each training suite are teacher_val's (the teacher's "
                               "EnvConfig.suite_holdout): never collected; a draw that lands on one drives a random route")
    route_length: tuple[float, float] = (300.0, 1000.0)
    weathers: list[str] = Field(default_factory=lambda: ["Clear", "Cloudy", "Wet", "WetCloudy", "MidRain", "HardRain", "SoftRain"])
    daylights: list[str] = Field(default_factory=lambda: ["Noon", "Morning", "Sunset", "Dawn", "Twilight", "Night"])
    traffic_scale: tuple[float, float] = Field((0.5, 1.5), description="density drawn per episode x the town default")
    vehicles: int | None = Field(None, ge=0, description="fixed vehicle count (overrides traffic_scale)")
    pedestrians: int | None = Field(None, ge=0, description="fixed pedestrian count (overrides traffic_scale)")
    # drop rules (SPEC §7)
    drop_before_infraction: int = Field(10, ge=0, description="frames dropped before a collision / red light")
    stuck_s: float = Field(30.0, gt=0.0, description="standing (< 0.1 m/s) this long ends the episode as stuck")
    stuck_keep_s: float = Field(3.0, ge=0.0, description="of that final standstill, the first seconds are kept")
    compression_level: int = Field(1, ge=1, le=9, description="Blosc zstd level (1: 2 ms less per frame than 3 for ~5 KiB more)")
    # recovery views (TransFuser++'s camera augmentation, rendered exactly; see tt_data.record)
    view_shift_share: float = Field(0.0, ge=0.0, le=1.0, description="share of saved frames seen from a shifted pose: "
                                    "sensors, measurements and teacher labels at the ego moved sideways and turned")
    view_shift_m: float = Field(1.0, ge=0.0, le=3.0, description="lateral shift drawn uniform in [-m, m] (m, ego y right)")
    view_shift_deg: float = Field(5.0, ge=0.0, le=30.0, description="yaw shift drawn uniform in [-deg, deg] (clockwise)")
    # Roach's DAgger rule (tt_data.record, SPEC: ROACH_CRITICAL_ACC = 0.2)
    critical_acc: float | None = Field(None, gt=0.0, le=2.0, description="a DAgger driver: also keep the frames the learner "
                                       "drove where |acc_learner - acc_teacher| exceeds this (Roach's critical frames: 0.2), "
                                       "their waypoints and future labels masked; None: only the teacher's frames")

    @field_validator("towns", mode="before")
    @classmethod
    def _town_names(cls, v: Any) -> list[str]:
        """Presets and ``gen:SEED[:FAMILY]`` towns; ``gen:A-B`` ranges and comma-separated strings expand."""
        towns = expand_towns(v) if isinstance(v, (str, list, tuple)) else v
        if not towns:
            raise ValueError(f"need at least one town; known: {', '.join(town_names())} or gen:SEED[:FAMILY]")
        return towns

    @field_validator("weathers", "daylights")
    @classmethod
    def _known_names(cls, v: list[str], info: ValidationInfo) -> list[str]:
        what, known = {"weathers": ("weather", WEATHERS), "daylights": ("daylight", DAYLIGHTS)}[info.field_name]
        bad = [x for x in v if x not in known]
        if bad or not v:
            raise ValueError(f"unknown {what}(s) {bad}; known: {', '.join(known)}")
        return v

    @model_validator(mode="after")
    def _check(self) -> "CollectConfig":
        held = [t for t in self.towns if heldout_of(t)]
        if held and not self.allow_heldout:
            raise ValueError(f"towns: {held} held out for evaluation; collecting there needs allow_heldout (--allow-heldout)")
        s = self.label_stride
        if self.camera_width % s or self.camera_height % s:
            raise ValueError(f"label_stride: {s} must divide the camera size {self.camera_width}x{self.camera_height}")
        lo, hi = self.traffic_scale
        if not 0.0 <= lo <= hi:
            raise ValueError(f"traffic_scale: need 0 <= min <= max, got {self.traffic_scale}")
        lo, hi = self.route_length
        if not 50.0 <= lo <= hi:
            raise ValueError(f"route_length: need 50 <= min <= max, got {self.route_length}")
        return self

    # --- derived sizes ----------------------------------------------------------------------------
    @property
    def label_hw(self) -> tuple[int, int]:
        return self.camera_height // self.label_stride, self.camera_width // self.label_stride

    @property
    def lidar_rays(self) -> int:
        return self.lidar_channels * self.lidar_horizontal_resolution

    @property
    def frame_dt(self) -> float:
        return self.frame_every / self.tick_hz

    def plan_dict(self) -> dict:
        """The fields that decide the episode plan and every frame (all but ``frames``): two
        collections agree on their common episodes iff these agree."""
        d = self.as_dict()
        d.pop("frames")
        if self.view_shift_share == 0.0:  # no recovery views: the plan (and the files) of a collection made before them
            for k in VIEW_SHIFT_KEYS:
                d.pop(k)
        if self.critical_acc is None:  # likewise for collections made before the critical-frame rule
            d.pop("critical_acc")
        return d


#: Roach's critical-frame threshold (SPEC: its IL student's DAgger keeps the on-policy frames where
#: |acc_student - acc_teacher| > 0.2), the value ``critical_acc`` is meant to take.
ROACH_CRITICAL_ACC = 0.2

#: The recovery-view settings (left out of :meth:`CollectConfig.plan_dict` while ``view_shift_share`` is 0).
VIEW_SHIFT_KEYS = ("view_shift_share", "view_shift_m", "view_shift_deg")

Codec = Literal["meas", "blosc"]


@dataclass(frozen=True)
class FieldSpec:
    """One stored field of a frame. ``shape`` excludes the leading frame axis."""

    name: str
    dtype: str
    shape: tuple[int, ...]
    codec: Codec
    doc: str

    @property
    def nbytes(self) -> int:
        return int(np.dtype(self.dtype).itemsize * int(np.prod(self.shape, dtype=np.int64)))


def frame_fields(cfg: CollectConfig, bev_shape: tuple[int, int, int] = (15, 96, 96),
                 map_shapes: dict[int, tuple[int, int, int]] | None = None) -> list[FieldSpec]:
    """The table of every frame field for ``cfg`` (``bev_shape`` / ``map_shapes`` come from the teacher)."""
    n = len(CAMERAS)
    H, W = cfg.camera_height, cfg.camera_width
    h, w = cfg.label_hw
    maps = map_shapes or {2: (32, 21, 21), 3: (64, 10, 10), 4: (128, 4, 4), 5: (256, 2, 2)}
    F = FieldSpec
    rows = [
        # measurements (packed)
        F("tick", "int32", (), "meas", "simulation tick of the frame (10 Hz)"),
        F("time", "float32", (), "meas", "simulation time (s)"),
        F("keep", "bool", (), "meas", "False: dropped by a SPEC §7 rule (still stored as a future of earlier frames)"),
        F("pose", "float64", (3,), "meas", "ego (x, y, yaw) in the world frame (x east, y south, yaw clockwise, rad); "
          "a recovery view's shifted pose (see view_shift)"),
        F("speed", "float32", (), "meas", "forward speed (m/s)"),
        F("velocity", "float32", (2,), "meas", "ego-frame velocity (x forward, y right, m/s)"),
        F("target_point", "float32", (2,), "meas", "route target point in the ego frame (planner 4 m / 50 m)"),
        F("command", "int8", (), "meas", "RoadOption - 1 (0..5, VOID -> LANEFOLLOW), planner 7.5 m / 25 m"),
        F("gnss", "float64", (3,), "meas", "latitude, longitude (deg), altitude (m)"),
        F("imu", "float32", (7,), "meas", "ax, ay, az, gx, gy, gz, compass (rad)"),
        F("control", "float32", (3,), "meas", "executed (throttle, steer, brake) at this frame (after EB / steer noise)"),
        F("emergency_brake", "bool", (), "meas", "the privileged hazard check overrode the teacher"),
        F("teacher_state", "float32", (6,), "meas", "the teacher's 6-d state input (prev throttle, steer, brake, gear/5, vx, vy)"),
        F("teacher_action", "float32", (2,), "meas", "teacher (acc, steer), Beta mode"),
        F("teacher_value", "float32", (), "meas", "teacher value"),
        F("teacher_alpha", "float32", (2,), "meas", "teacher Beta alpha of (acc, steer), as the network gives it"),
        F("teacher_beta", "float32", (2,), "meas", "teacher Beta beta of (acc, steer), as the network gives it"),
        F("label_alpha", "float32", (2,), "meas", "action label alpha: the teacher's, acc = 0.8 on emergency-brake frames"),
        F("label_beta", "float32", (2,), "meas", "action label beta: the teacher's, acc = 5.5 on emergency-brake frames"),
        F("waypoints", "float32", (FUTURE_STEPS, 2), "meas", "ego position at +0.5 ... +2.0 s in this frame's ego frame (0 where future_index < 0)"),
        F("future_index", "int32", (FUTURE_STEPS,), "meas", "row of the frames at +0.5 ... +2.0 s in this file, -1 past the episode end "
          "and on a learner-driven critical frame (its future is the learner's, not a label)"),
        F("lidar_count", "int32", (), "meas", "valid LiDAR points"),
        *([F("view_shift", "float32", (2,), "meas", "recovery view: (lateral m, yaw rad) of this frame's pose from the ego's; "
             "pose, sensors, measurements and labels are the shifted pose's, waypoints the ego's true path seen from it")]
          if cfg.view_shift_share > 0 else []),
        # big fields
        F("rgb", "uint8", (n, H, W, 3), "blosc", f"RGB of {', '.join(CAMERAS)} (lossless)"),
        F("depth", "float16", (n, h, w), "blosc", f"depth (m, 1000 = sky) min-pooled over {cfg.label_stride}x{cfg.label_stride} blocks"),
        F("semantic", "uint8", (n, h, w), "blosc", "semantic class (tt_envs.sensors.scene.SEMANTIC_CLASSES) of the nearest pixel of each block"),
        F("lidar", "uint16", (cfg.lidar_rays,), "blosc", "per-ray float16 horizontal range XOR the ray's ground range (0: ground return or none)"),
        F("bev", "uint8", tuple(bev_shape), "blosc", "the teacher's privileged BEV (SPEC §7 channels)"),
        F("teacher_feature", "float32", (256,), "blosc", "teacher 256-d feature"),
    ]
    for k in MAP_LEVELS:
        rows.append(F(f"teacher_map{k}", "float16", tuple(maps[k]), "blosc", f"teacher conv map {k} (post-ReLU), distilled by the pyramid"))
    return rows


#: ``meas`` fields a collection stores only when its config uses them, and the value a reader gives a
#: frame of a collection without them (:class:`tt_data.dataset.DemoDataset`, ``data combine``).
OPTIONAL_MEAS = {"view_shift": np.zeros(2, np.float32)}


def meas_dtype(fields: list[FieldSpec]) -> np.dtype:
    """The compound dtype of the packed ``meas`` dataset."""
    return np.dtype([(f.name, f.dtype, f.shape) for f in fields if f.codec == "meas"])
