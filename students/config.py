"""Typed configs of the student framework: training (shared by every student) and TCP's model, loss
and closed-loop control. Defaults are the shipped recipe; :data:`TCP_PRESETS` / :data:`THINKTWICE_PRESETS` are
named overrides (the registry, :mod:`students.registry`, pairs each student with its own).

Every value comes from SPEC §8 (TCP) / §9 (ThinkTwice) or the released code where the SPEC is silent
(noted per field). ``StudentConfig.from_dict`` refuses an unknown key with the key's dotted name.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, model_validator

from tt_data.schema import COLLECT_CAMERA_HEIGHT, COLLECT_CAMERA_WIDTH
from tt_envs.config import ConfigModel
from tt_envs.sensors.rig import DEFAULT_FOV

__all__ = ["PACKAGED_DIR", "ConfigModel", "TrainConfig", "ImageConfig", "TCPModelConfig", "TCPLossConfig", "TCPControlConfig", "TCPConfig",
           "ThinkTwiceModelConfig", "ThinkTwiceLossConfig", "ThinkTwiceControlConfig", "ThinkTwiceConfig",
           "PerceptionModelConfig", "PerceptionLossConfig", "PerceptionConfig", "LABEL_STRIDE",
           "TCP_PRESETS", "THINKTWICE_PRESETS", "PERCEPTION_PRESETS"]

#: where shipped student checkpoints live (package data): ``<model>.pt`` + ``<model>.provenance.json``
PACKAGED_DIR = Path(__file__).resolve().parent / "checkpoints"
#: the front camera as ``thinktwice collect`` stores it by default
STORED_CAMERA_HW = (COLLECT_CAMERA_HEIGHT, COLLECT_CAMERA_WIDTH)


class TrainConfig(ConfigModel):
    """The training loop (:mod:`students.train`)."""

    seed: int = 0
    epochs: int = Field(60, ge=1, description="passes over the training split (TCP: 60)")
    batch_size: int = Field(32, ge=1, description="global batch (split over DDP processes)")
    lr: float = Field(1e-4, gt=0.0, description="AdamW learning rate (TCP: 1e-4)")
    weight_decay: float = Field(1e-7, ge=0.0, description="AdamW weight decay (TCP: 1e-7)")
    schedule: Literal["step", "cosine"] = Field("step", description="TCP: lr x 0.5 every 30 epochs (step)")
    step_epochs: int = Field(30, ge=1)
    step_gamma: float = Field(0.5, gt=0.0, le=1.0)
    grad_clip: float | None = Field(None, gt=0.0)
    val_fraction: float = Field(0.1, ge=0.0, lt=1.0, description="share of episodes held out (episode-level split)")
    split_seed: int = 0
    num_workers: int = Field(1, ge=0, description="DataLoader worker processes per training process")
    torch_threads: int = Field(0, ge=0, description="intra-op threads per process (0: the cores left after the loader workers)")
    wall_budget_s: float | None = Field(None, gt=0.0, description="stop (after a checkpoint) once this much training time is spent")
    checkpoint_every_steps: int = Field(500, ge=1, description="also checkpoint every N optimizer steps (resume mid-epoch)")
    log_every_steps: int = Field(25, ge=1)
    max_train_batches: int | None = Field(None, ge=1, description="cap per epoch (tests, smoke runs)")
    max_val_batches: int | None = Field(None, ge=1)
    restart_repeat: int = Field(1, ge=1, description="frames where the teacher starts from standstill appear this many times per epoch")
    restart_speed: float = Field(0.5, gt=0.0, description="'standstill' for restart_repeat: speed below this (m/s)")
    closed_loop_every: int = Field(0, ge=0, description="closed-loop check every K epochs (0: never)")
    closed_loop_suite: str = Field("teacher_val", description="a suite in the training towns (never town05)")
    amp: Literal["auto", "off", "bf16", "fp16"] = Field("auto", description="auto: fp16 on CUDA, off on CPU")
    init_from: str | None = Field(None, description="start from this student checkpoint's weights (DAgger's next iteration: the "
                                  "last policy trained on the aggregate); its model config must equal this run's")
    teacher_init: Literal["off", "trained", "frozen", "warmup"] = Field(
        "off", description="start the layers with a teacher counterpart (TCP: value and Beta heads) from the teacher (released TCP's "
                           "_load_weight); frozen: never updated; warmup: frozen for teacher_init_warmup_steps, then trained")
    teacher_init_warmup_steps: int = Field(1000, ge=0, description="optimizer steps the teacher's layers stay frozen (warmup)")
    teacher_checkpoint: str | None = Field(None, description="teacher for teacher_init (None: the one that labelled the collection)")
    augment: Literal["off", "tcp"] = Field("off", description="tcp: released TCP's image augmentation on the training split "
                                           "(students.augment; at the middle of its schedule)")
    backbone_from: str | None = Field(None, description="start the image backbone from this student checkpoint's (a perception "
                                      "pretraining run: thinktwice student train --model perception)")


class ImageConfig(ConfigModel):
    """Which pixels of the stored front camera the network sees: a crop, then an area downscale. The
    agent declares its camera at ``source_hw`` and ``fov``, so it sees what the collection stored (the
    loaders refuse a collection whose front camera differs: :func:`students.data.check_front_camera`)."""

    source_hw: tuple[int, int] = Field(STORED_CAMERA_HW, description="(height, width) of the collection's cameras")
    fov: float = Field(DEFAULT_FOV, gt=0.0, lt=180.0, description="horizontal field of view (deg) of the collection's "
                                                                   "front camera (SPEC §6: 150; released TCP's: 100)")
    crop: tuple[int, int, int, int] = Field((0, 0, *STORED_CAMERA_HW), description="(top, left, height, width) in the stored image")
    scale: float = Field(1.0, gt=0.0, le=1.0, description="downscale factor after the crop (cv2 INTER_AREA)")

    @model_validator(mode="after")
    def _check(self) -> "ImageConfig":
        t, l, h, w = self.crop
        H, W = self.source_hw
        if t < 0 or l < 0 or h < 32 or w < 32 or t + h > H or l + w > W:
            raise ValueError(f"crop: {self.crop} is not inside the stored {W}x{H} front image (height, width >= 32)")
        oh, ow = self.out_hw
        if oh % 32 or ow % 32:
            raise ValueError(f"crop/scale: the network input {ow}x{oh} must be a multiple of 32 on both sides")
        return self

    @property
    def out_hw(self) -> tuple[int, int]:
        _, _, h, w = self.crop
        return int(round(h * self.scale)), int(round(w * self.scale))


#: the stride of the stored depth / semantic labels (tt_data.schema CollectConfig.label_stride default)
LABEL_STRIDE = 8


class TCPModelConfig(ConfigModel):
    """SPEC §8's network; hidden sizes from the released TCP model."""

    backbone_depth: Literal[18, 34] = 34
    backbone_width: int = Field(64, ge=8, description="channels of the first ResNet stage (torchvision: 64)")
    norm: Literal["batch", "group"] = "batch"
    image: ImageConfig = Field(default_factory=ImageConfig)
    image_embed: int = Field(1000, ge=8, description="pooled image feature -> this (TCP: ResNet's 1000-d fc)")
    measurement_hidden: int = Field(128, ge=8, description="[speed/12, target point, command] -> 128 -> 128")
    hidden: int = Field(256, ge=8, description="GRU / joint feature width; 256 = the teacher's feature, distilled")
    waypoints: int = Field(4, ge=1, le=4, description="ego waypoints at +0.5 ... s")
    future_steps: int = Field(3, ge=0, le=4, description="future control steps after the current one")
    dropout: float = Field(0.5, ge=0.0, lt=1.0)
    min_concentration: float = Field(1e-3, ge=0.0, description="added to the Beta head's alpha, beta")
    beta_head: Literal["exp", "softplus"] = Field("exp", description="softplus: TCP's and the teacher's head (train.teacher_init needs it)")
    speed_input: bool = Field(True, description="False: the measurement encoder sees speed 0 (copycat cure); the speed head stays")


class TCPLossConfig(ConfigModel):
    """SPEC §8's weights (TCP's train.py)."""

    action: float = 1.0
    speed: float = 0.05
    value: float = 0.001
    feature: float = 0.05
    feature_norm: Literal["none", "rms"] = Field("none", description="rms: teacher features divided by their RMS over the training split")
    future_action: float = 1.0
    future_feature: float = 0.05
    waypoint: float = 1.0


class TCPControlConfig(ConfigModel):
    """The closed-loop controller (SPEC §8; thresholds the SPEC leaves out from TCP's config)."""

    turn_kp: float = 0.75
    turn_ki: float = 0.75
    turn_kd: float = 0.3
    turn_n: int = Field(40, ge=1)
    speed_kp: float = 5.0
    speed_ki: float = 0.5
    speed_kd: float = 1.0
    speed_n: int = Field(40, ge=1)
    aim_dist: float = Field(4.0, gt=0.0, description="steer toward the waypoint pair midpoint nearest this distance (m)")
    angle_thresh: float = Field(0.3, ge=0.0, description="TCP: aim at the target point when it and the last segment disagree by more")
    dist_thresh: float = Field(10.0, ge=0.0, description="... and the target point is nearer than this (m)")
    brake_speed: float = Field(0.4, ge=0.0, description="brake when the desired speed is below (m/s)")
    brake_ratio: float = Field(1.1, gt=0.0, description="brake when speed / desired speed is above")
    clip_delta: float = Field(0.25, gt=0.0, description="speed error fed to the PID at most (m/s)")
    max_throttle: float = Field(0.75, gt=0.0, le=1.0)
    control_weight: float = Field(0.5, ge=0.0, le=1.0, description="share of the control head in the fused control (SPEC: 0.5)")
    brake_cut: float = Field(0.5, ge=0.0, le=1.0, description="throttle 0 when the fused brake exceeds this (TCP)")
    blend: Literal["paper", "released"] = Field("paper", description="paper: control_weight to the head; released: tcp_agent.py's "
                                                "0.3 head / 0.7 PID, swapped while turning")
    released_alpha: float = Field(0.3, ge=0.0, le=1.0, description="released: the secondary branch's share (tcp_agent.py alpha)")
    turn_steer: float = Field(0.1, ge=0.0, description="released: |steer| above this counts as turning")
    turn_window_s: float = Field(1.0, gt=0.0, description="released: the last 20 ticks at 20 Hz")
    turn_share: float = Field(0.5, ge=0.0, lt=1.0, description="released: turning when more than this share of the window turns (10 of 20)")
    creep_s: float | None = Field(1.0, gt=0.0, description="after standing longer (s), drive on at creep_throttle whenever either branch "
                                  "asks for any acceleration (released ThinkTwice: 1.0); None: released TCP, no creep")
    creep_speed: float = Field(0.5, ge=0.0, description="creep: m/s; slower counts as standing (released ThinkTwice)")
    creep_throttle: float = Field(0.6, ge=0.0, le=1.0, description="creep: the throttle (released ThinkTwice's cap on a straight road)")


class TCPConfig(ConfigModel):
    model: TCPModelConfig = Field(default_factory=TCPModelConfig)
    loss: TCPLossConfig = Field(default_factory=TCPLossConfig)
    control: TCPControlConfig = Field(default_factory=TCPControlConfig)
    train: TrainConfig = Field(default_factory=TrainConfig)


class ThinkTwiceModelConfig(ConfigModel):
    """SPEC §9's student; the paper's sizes where the stored data allows (``paper`` preset)."""

    source_hw: tuple[int, int] = Field(STORED_CAMERA_HW, description="(height, width) of the collection's 4 cameras")
    image_scale: float = Field(1.0, gt=0.0, le=1.0, description="every camera is downscaled by this (cv2 INTER_AREA)")
    backbone_depth: Literal[18, 34] = Field(34, description="paper: ResNet-50 (we have basic-block ResNets only)")
    backbone_width: int = Field(64, ge=8)
    norm: Literal["batch", "group"] = "batch"
    depth_stride: Literal[8, 16] = Field(16, description="feature stride of the depth / context / semantic head (released: 16)")
    depth_bins: int = Field(80, ge=4, description="SPEC §9: 80 bins over 1-41 m")
    depth_min: float = Field(1.0, gt=0.0)
    depth_max: float = Field(41.0, gt=1.0)
    context_channels: int = Field(64, ge=4, description="lifted camera features per pixel")
    history_gradient: bool = Field(True, description="False: the t - 0.5 s frame's encoder pass gets no gradient (about a third less compute)")
    lidar_cells: int = Field(42, ge=21, description="LiDAR BEV grid side (the Look samples it; pooled to 21 for the fusion)")
    lidar_channels: int = Field(32, ge=4)
    lidar_max_points: int = Field(16384, ge=64, description="points per sweep the loader keeps (every k-th)")
    bev_channels: int = Field(32, description="fused BEV = the teacher's conv map 2 (32 x 21 x 21)")
    measurement_hidden: int = Field(128, ge=8)
    hidden: int = Field(256, description="the 256-d feature (the teacher's)")
    head_hidden: int = Field(512, ge=16, description="width of the coarse head's MLPs (released: 512)")
    waypoints: int = Field(4, ge=4, le=4)
    decoder_layers: int = Field(5, ge=0, description="stacked Look / Predict / Refine layers (0: the TCP-style coarse head alone)")
    look: bool = Field(True, description="False: no Look module (its feature is zeros, its parameters unused)")
    predict: bool = Field(True, description="False: no Predict module")
    capacity_control: Literal["none", "mlp", "backbone"] = Field(
        "none", description="the paper's controls: no decoder, its parameters spent on a wider coarse head (mlp) or backbone")
    teacher_forcing: bool = Field(True, description="training: a second decoder pass on the ground truth, its future maps supervised by the teacher's")
    look_embed: int = Field(256, ge=8, description="camera features / queries of the deformable attention")
    look_heads: int = Field(8, ge=1)
    look_levels: int = Field(4, ge=1, le=4)
    look_points: int = Field(8, ge=1)
    look_heights: tuple[float, float, int] = Field((-4.0, 10.0, 15), description="(z min, z max, count) of each waypoint's pillar of reference points (released)")
    refine_hidden: int = Field(512, ge=16, description="Refine MLP width (released: 512)")
    bev_update_hidden: int = Field(128, ge=8, description="channels of the Refine's residual BEV update (released: 128)")
    released_lidar_look_zero: bool = Field(False, description="released code: LiDAR look features are zeroed")
    released_single_camera_look: bool = Field(False, description="released code: one camera-look vector (an unmasked mean) repeated for all waypoints")
    released_unused_prediction_residual: bool = Field(False, description="released code: the prediction residual is computed, not used")
    dropout: float = Field(0.0, ge=0.0, lt=1.0)
    min_concentration: float = Field(1e-3, ge=0.0)

    @model_validator(mode="after")
    def _check(self) -> "ThinkTwiceModelConfig":
        H, W = self.image_hw
        if H % 32 or W % 32:
            raise ValueError(f"model.image_scale: cameras of {W}x{H} must be a multiple of 32 on both sides")
        if self.look_embed % self.look_heads:
            raise ValueError(f"model.look_heads: {self.look_heads} does not divide look_embed {self.look_embed}")
        return self

    @property
    def image_hw(self) -> tuple[int, int]:
        return int(round(self.source_hw[0] * self.image_scale)), int(round(self.source_hw[1] * self.image_scale))


class ThinkTwiceLossConfig(ConfigModel):
    """SPEC §9 (the released config's weights)."""

    action: float = 15.0
    future_action: float = 3.75
    waypoint: float = 15.0
    speed: float = 1.0
    value: float = 0.001
    feature: float = 0.05
    refine_feature: float = 0.005
    map2: float = 0.25
    map3: float = 1.0 / 3.0
    map4: float = 0.25
    map5: float = 1.0 / 11.0
    refine_map: float = 0.25
    forced_future_map: float = 0.25
    forced_offset: float = 1.0
    semantic: float = 10.0
    depth: float = 1.0
    focal_gamma: float = 2.0
    map_clamp: float = Field(5.0, gt=0.0, description="released: smooth-L1 of the maps clamped at 5 per element")
    feature_norm: Literal["none", "rms"] = Field("none", description="rms: teacher feature and maps divided by their RMS over the training split")


class ThinkTwiceControlConfig(ConfigModel):
    """The released ThinkTwice agent's control (SPEC §9); the PID is TCP's (same gains)."""

    pid: TCPControlConfig = Field(default_factory=TCPControlConfig)
    brake_threshold: float = Field(0.2, ge=0.0, le=1.0, description="brake if either head brakes more")
    turn_steer: float = Field(0.07, ge=0.0, description="|steer| above: turning")
    speed_cap_turn: float = Field(1.5, ge=0.0, description="m/s; above it the throttle is capped at crawl_throttle (turning)")
    speed_cap: float = Field(3.5, ge=0.0, description="m/s; the same when not turning")
    crawl_throttle: float = Field(0.05, ge=0.0, le=1.0)
    throttle_turn: float = Field(0.4, ge=0.0, le=1.0)
    throttle: float = Field(0.6, ge=0.0, le=1.0)
    stuck_speed: float = Field(0.5, ge=0.0, description="m/s; slower counts as standing")
    stuck_s: float = Field(1.0, gt=0.0, description="released: 20 ticks at 20 Hz; creep once standing longer")


class ThinkTwiceConfig(ConfigModel):
    model: ThinkTwiceModelConfig = Field(default_factory=ThinkTwiceModelConfig)
    loss: ThinkTwiceLossConfig = Field(default_factory=ThinkTwiceLossConfig)
    control: ThinkTwiceControlConfig = Field(default_factory=ThinkTwiceControlConfig)
    train: TrainConfig = Field(default_factory=lambda: TrainConfig(epochs=60, schedule="cosine"))


#: Named overrides of each student's defaults (:func:`students.registry.config_for`). ``paper``: SPEC's
#: sizes for a GPU; ``cpu``: what trains on this project's 2-core machine in 2 h (README).
TCP_PRESETS: dict[str, dict] = {
    "paper": {},
    "cpu": {
        "model": {"backbone_depth": 18, "backbone_width": 24, "norm": "group", "image_embed": 256,
                  "image": {"crop": (32, 64, 128, 256), "scale": 1.0}},
        "loss": {"feature_norm": "rms"},
        "train": {"epochs": 10, "batch_size": 32, "lr": 3e-4, "schedule": "cosine", "wall_budget_s": 7200.0,
                  "torch_threads": 2, "num_workers": 1, "closed_loop_every": 5, "restart_repeat": 4},
    },
}
THINKTWICE_PRESETS: dict[str, dict] = {
    "paper": {},
    "cpu": {
        "model": {"image_scale": 0.5, "backbone_depth": 18, "backbone_width": 16, "norm": "group", "depth_stride": 8,
                  "depth_bins": 40, "context_channels": 32, "lidar_max_points": 8192, "head_hidden": 256,
                  "history_gradient": False, "look_embed": 32, "look_heads": 4, "look_levels": 3, "look_points": 4, "look_heights": (-1.0, 3.0, 5), "refine_hidden": 256, "bev_update_hidden": 32,
                  # 2 decoder layers: the depth that keeps the agent's step <= 25 ms on one core (training:
                  # ~19 samples/s on two; docs/experiments/thinktwice.md, "Cost"); the ablation sets
                  # 0 / 1 / 3 / 5 with --set model.decoder_layers=L
                  "decoder_layers": 2},
        "loss": {"feature_norm": "rms"},
        "train": {"epochs": 1, "batch_size": 16, "lr": 3e-4, "schedule": "cosine", "wall_budget_s": 7200.0,
                  "torch_threads": 2, "num_workers": 1, "closed_loop_every": 1, "restart_repeat": 4},
    },
}


class PerceptionModelConfig(ConfigModel):
    """:mod:`students.perception`. The backbone's keys are TCP's (same names, same defaults), so a TCP config's backbone matches."""

    backbone_depth: Literal[18, 34] = 34
    backbone_width: int = Field(64, ge=8)
    norm: Literal["batch", "group"] = "batch"
    image: ImageConfig = Field(default_factory=ImageConfig)
    decoder_channels: int = Field(64, ge=8)

    @model_validator(mode="after")
    def _check(self) -> "PerceptionModelConfig":
        t, l, h, w = self.image.crop
        if any(v % LABEL_STRIDE for v in (t, l, h, w)) or self.image.scale != 1.0:
            raise ValueError(f"model.image: the crop {self.image.crop} must lie on the {LABEL_STRIDE}-pixel label grid, unscaled")
        return self


class PerceptionLossConfig(ConfigModel):
    semantic: float = Field(1.0, ge=0.0)
    depth: float = Field(1.0, ge=0.0)
    depth_min: float = Field(1.0, gt=0.0)
    depth_max: float = Field(100.0, gt=1.0, description="m; farther (and sky, stored as 1000 m) counts as this")


class PerceptionConfig(ConfigModel):
    model: PerceptionModelConfig = Field(default_factory=PerceptionModelConfig)
    loss: PerceptionLossConfig = Field(default_factory=PerceptionLossConfig)
    train: TrainConfig = Field(default_factory=lambda: TrainConfig(epochs=10, schedule="cosine"))


#: Each preset takes TCP's backbone and crop of the same preset (what it will initialise); ``cpu``: 2 epochs.
PERCEPTION_PRESETS: dict[str, dict] = {
    name: {"model": {k: v for k, v in TCP_PRESETS[name].get("model", {}).items() if k in PerceptionModelConfig.model_fields},
           "train": train}
    for name, train in (("paper", {}), ("cpu", {"epochs": 2, "batch_size": 32, "lr": 3e-4, "schedule": "cosine", "torch_threads": 2,
                                                "num_workers": 1}))
}
