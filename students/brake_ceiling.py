"""``thinktwice student brake-ceiling``: how well a student's sensors (the front image, the LiDAR) tell the teacher's
hard brakes from its go frames.

A student that drives on through the teacher's hard brakes collides whatever its val loss
(:mod:`students.decisions`). When its features decode that brake badly there are two explanations with
different remedies: the imitation loss (or the student's size) does not learn a cue the image holds,
or one front image does not hold it at this resolution. This trains a network for that decision
alone, on the same pixels (the student's :class:`~students.config.ImageConfig` crop), the same
backbone (optionally started from a ``perception`` checkpoint, as the students are) and TCP's
augmentation, and scores it as the students are scored: recall on the val split's hard brakes at
a fixed rate of false brakes on its go frames. Its recall is the ceiling the image offers a network
of that size; a student far below it can learn more from the image, one at it cannot.

Frames (both with the ego moving, speed at least ``min_speed``): a hard brake is
:func:`tt_data.dataset.brake_mask` (acc label Beta mean below ``-brake_acc``), a go frame has its acc
label's mean above 0. Hard brakes are about 1 % of a collection, so training batches are balanced:
half drawn from the training split's hard brakes, half from up to ``go_pool`` go frames spread over
it, both with replacement, from an RNG seeded by ``(seed, step)`` (a resumed run draws the same
batches). The frames are read into memory once (the crop, about 100 KB each), so the two cores go to
the network rather than to decoding.

Network: the backbone's stride-32 map, a 1 × 1 conv to 32 channels, flattened (the hazard's place in
the image matters: in the lane or beside it), a 256-d layer, dropout, one logit. Binary cross-entropy,
AdamW, cosine learning rate over ``steps``.

``inputs`` adds the LiDAR (``front+lidar``) or uses it alone (``lidar``), to measure what a fused
student (ThinkTwice's cameras + LiDAR) could gain over the front camera on the same frames: the
points as TransFuser feeds them to its LiDAR branch, a two-bin height histogram (ground returns below
:data:`LIDAR_SPLIT_Z`, obstacles from it to :data:`LIDAR_TOP_Z`, ego frame; counts clipped at
:data:`LIDAR_MAX_COUNT` and scaled to [0, 1]) over Roach's extent on a
:class:`~students.thinktwice.geometry.BEVGrid` of ``lidar_cells`` cells a side, computed once per
frame (no learned point encoder: the histogram is what TransFuser learns from, and it is cheap to
hold in memory), three stride-2 convs, a 256-d layer, concatenated with the image's before the dropout.

The report (``OUT/report.json``, rewritten at each evaluation) holds for each evaluation the val AUC
and the recall at the false-brake rates of :data:`FALSE_BRAKE_RATES`, and the frame and event counts
(an event: a run of hard-brake frames of one episode, at most :data:`EVENT_GAP` frames apart; the
frames of an event are not independent, so the events say how much the recall can be trusted);
``--test`` collections (e.g. a DAgger one, whose frames are the student's own states) are scored by
the final network into ``report["tests"]``.
"""

from __future__ import annotations

import io
import json
import math
import time
from pathlib import Path
from typing import Callable, Literal, Sequence

import numpy as np
import torch
from pydantic import Field, model_validator
from torch import nn
from torch.nn import functional as F

from students.augment import augment
from students.backbone import ResNet
from students.checkpoint import load_backbone
from students.common import image_stats, normalise_image
from students.config import ImageConfig
from students.data import check_front_camera, front_image
from students.decisions import pair_auc, spread
from students.registry import config_for
from students.thinktwice.geometry import LIDAR_XYZ, BEVGrid
from tt_data.dataset import DemoDataset, brake_mask, critical_items, go_mask
from tt_envs.config import ConfigModel
from tt_envs.fileio import atomic_write_bytes, atomic_write_json

__all__ = ["BrakeCeilingConfig", "BrakeClassifier", "brake_ceiling", "score_collection", "recall_at", "lidar_histogram", "FALSE_BRAKE_RATES",
           "EVENT_GAP", "LIDAR_SPLIT_Z", "LIDAR_TOP_Z", "LIDAR_MAX_COUNT"]

#: false-brake rates (share of go frames called brakes) at which the recall is reported; 1.3 % is
#: the students' logs' reference point (the teacher's own head's rate)
FALSE_BRAKE_RATES = (0.013, 0.02, 0.05, 0.1)
#: hard-brake frames of one episode at most this many frames apart are one event
EVENT_GAP = 5
#: the LiDAR histogram's bins (ego-frame height, m): ground below the split, obstacles from it to the top
LIDAR_SPLIT_Z, LIDAR_TOP_Z = 0.5, 3.0
#: points per cell and bin at which the histogram saturates (TransFuser's ``hist_max_per_pixel``)
LIDAR_MAX_COUNT = 5


class BrakeCeilingConfig(ConfigModel):
    """What ``brake-ceiling`` trains (``--set key=value``)."""

    inputs: Literal["front", "front+lidar", "lidar"] = "front"
    image: ImageConfig | None = Field(None, description="the pixels it sees (default: the tcp cpu preset's crop)")
    lidar_cells: int = Field(48, ge=8, description="the LiDAR histogram's cells a side over Roach's extent (0.8 m)")
    backbone_depth: Literal[18, 34] = 18
    backbone_width: int = Field(24, ge=8, description="the tcp cpu preset's 24; twice it for the capacity arm")
    norm: Literal["batch", "group"] = "group"
    backbone_from: str | None = Field(None, description="start the backbone from this student checkpoint's (a perception run)")
    steps: int = Field(3000, ge=1)
    batch_size: int = Field(32, ge=2, description="half hard brakes, half go frames")
    lr: float = Field(3e-4, gt=0.0)
    weight_decay: float = Field(1e-2, ge=0.0)
    dropout: float = Field(0.5, ge=0.0, lt=1.0)
    augment: Literal["off", "tcp"] = "tcp"
    go_pool: int = Field(12000, ge=1, description="go frames of the training split read into memory (spread evenly)")
    val_go_frames: int = Field(0, ge=0, description="go frames of the val split scored (spread evenly; 0: all)")
    min_speed: float = Field(1.0, ge=0.0, description="m/s; both kinds of frame move (students.decisions' brake_speed)")
    brake_acc: float = Field(0.3, ge=0.0, description="a hard brake's acc label mean is below minus this")
    eval_every: int = Field(500, ge=1)
    val_fraction: float = Field(0.1, gt=0.0, lt=1.0)
    split_seed: int = 0
    seed: int = 0
    torch_threads: int = Field(2, ge=1)

    @model_validator(mode="after")
    def _check(self) -> "BrakeCeilingConfig":
        if self.backbone_from and self.inputs == "lidar":
            raise ValueError(f"backbone_from: {self.backbone_from!r} starts the image backbone, but inputs='lidar' has none")
        return self


def lidar_histogram(points: np.ndarray, count: int, grid: BEVGrid) -> np.ndarray:
    """Sensor-frame ``points`` (P, 4), the first ``count`` valid → ``(2, rows, cols)`` float32: per cell the
    points below :data:`LIDAR_SPLIT_Z` and from it to :data:`LIDAR_TOP_Z` (ego frame), each count clipped
    at :data:`LIDAR_MAX_COUNT` and divided by it."""
    xyz = torch.from_numpy(np.asarray(points[: int(count), :3], np.float32)) + torch.tensor(LIDAR_XYZ)
    row, col, inside = grid.cell_of(xyz[:, :2])
    z = xyz[:, 2]
    keep = inside & (z < LIDAR_TOP_Z)
    upper = (z >= LIDAR_SPLIT_Z).long()
    flat = (upper * grid.rows * grid.cols + row * grid.cols + col)[keep]
    counts = torch.bincount(flat, minlength=2 * grid.rows * grid.cols).view(2, grid.rows, grid.cols)
    return (counts.clamp(max=LIDAR_MAX_COUNT).float() / LIDAR_MAX_COUNT).numpy()


class BrakeClassifier(nn.Module):
    """``forward(image uint8 (N, 3, H, W) or None, lidar (N, 2, cells, cells) or None)`` → the hard-brake
    logit (N,); each branch exists only when ``cfg.inputs`` names it."""

    def __init__(self, cfg: BrakeCeilingConfig, out_hw: tuple[int, int]) -> None:
        super().__init__()
        self.backbone = self.image_fc = self.lidar_net = None
        width = 0
        if cfg.inputs != "lidar":
            self.backbone = ResNet(cfg.backbone_depth, cfg.backbone_width, cfg.norm)
            h, w = out_hw[0] // 32, out_hw[1] // 32
            self.image_fc = nn.Sequential(nn.Conv2d(self.backbone.channels, 32, 1), nn.ReLU(inplace=True), nn.Flatten(),
                                          nn.Linear(32 * h * w, 256), nn.ReLU(inplace=True))
            width += 256
        if cfg.inputs != "front":
            n = -(-cfg.lidar_cells // 8)  # three stride-2 convs, padding 1
            self.lidar_net = nn.Sequential(nn.Conv2d(2, 32, 3, 2, 1), nn.ReLU(inplace=True), nn.Conv2d(32, 64, 3, 2, 1),
                                           nn.ReLU(inplace=True), nn.Conv2d(64, 128, 3, 2, 1), nn.ReLU(inplace=True),
                                           nn.Flatten(), nn.Linear(128 * n * n, 256), nn.ReLU(inplace=True))
            width += 256
        self.out = nn.Sequential(nn.Dropout(cfg.dropout), nn.Linear(width, 1))
        mean, std = image_stats()
        self.register_buffer("mean", mean, persistent=False)
        self.register_buffer("std", std, persistent=False)

    def forward(self, image: torch.Tensor | None, lidar: torch.Tensor | None = None) -> torch.Tensor:
        parts = []
        if self.backbone is not None:
            parts.append(self.image_fc(self.backbone(normalise_image(image, self.mean, self.std))))
        if self.lidar_net is not None:
            parts.append(self.lidar_net(lidar))
        return self.out(torch.cat(parts, 1)).squeeze(1)


def recall_at(brakes: np.ndarray, goes: np.ndarray, rate: float) -> float:
    """Share of ``brakes`` scored above the threshold that calls ``rate`` of ``goes`` brakes."""
    return float((brakes > np.quantile(goes, 1.0 - rate)).mean())


def _events(base: DemoDataset, idx: np.ndarray) -> int:
    """Runs of the items ``idx`` of one episode at most :data:`EVENT_GAP` frames apart."""
    locs = [base.locate(int(i)) for i in idx]
    return sum(1 for k, (p, r) in enumerate(locs) if k == 0 or p != locs[k - 1][0] or r - locs[k - 1][1] > EVENT_GAP)


def _frames(base: DemoDataset, cfg: BrakeCeilingConfig, go_cap: int) -> tuple[np.ndarray, np.ndarray]:
    """(hard-brake items, go items) of a split, both moving; go spread evenly, at most ``go_cap`` (0: all)."""
    hard = np.flatnonzero(brake_mask(base, cfg.min_speed, cfg.brake_acc))
    return hard, spread(np.flatnonzero(go_mask(base, cfg.min_speed)), go_cap or None)


def _fields(cfg: BrakeCeilingConfig) -> tuple[str, ...]:
    """The collection fields ``cfg.inputs`` reads."""
    return {"front": ("rgb",), "front+lidar": ("rgb", "lidar"), "lidar": ("lidar",)}[cfg.inputs]


def _read(base: DemoDataset, idx: np.ndarray, cfg: BrakeCeilingConfig, image: ImageConfig) -> dict[str, np.ndarray]:
    """The inputs of items ``idx``: ``image`` (n, 3, h, w) uint8 and / or ``lidar`` (n, 2, cells, cells) float32."""
    h, w = image.out_hw
    grid = BEVGrid(rows=cfg.lidar_cells, cols=cfg.lidar_cells)
    out = {}
    if cfg.inputs != "lidar":
        out["image"] = np.empty((len(idx), 3, h, w), np.uint8)
    if cfg.inputs != "front":
        out["lidar"] = np.empty((len(idx), 2, grid.rows, grid.cols), np.float32)
    for k, i in enumerate(idx):
        x = base[int(i)]
        if "image" in out:
            out["image"][k] = front_image(x["rgb"][0].numpy(), image)
        if "lidar" in out:
            out["lidar"][k] = lidar_histogram(x["lidar_points"].numpy(), int(x["lidar_count"]), grid)
    return out


def _tensors(inputs: dict[str, np.ndarray], rows) -> tuple[torch.Tensor | None, torch.Tensor | None]:
    return tuple(torch.from_numpy(np.ascontiguousarray(inputs[k][rows])) if k in inputs else None  # type: ignore[return-value]
                 for k in ("image", "lidar"))


def _scores(net: BrakeClassifier, inputs: dict[str, np.ndarray], batch: int = 128) -> np.ndarray:
    n = len(next(iter(inputs.values())))
    net.eval()
    with torch.inference_mode():
        s = [net(*_tensors(inputs, slice(k, k + batch))).numpy() for k in range(0, n, batch)]
    net.train()
    return np.concatenate(s) if s else np.zeros(0, np.float32)


def brake_ceiling(data: str | Path, out: str | Path, cfg: BrakeCeilingConfig, *, resume: bool = False,
                  session_steps: int | None = None, tests: Sequence[str | Path] = (), log: Callable[[str], None] = print) -> dict:
    """Train the classifier on ``data``'s training split, score it on the val split; returns the report
    (also in ``OUT/report.json``; the weights, optimiser, RNG and step in ``OUT/state.pt`` at each
    evaluation, for ``resume``: a resumed run ends with the weights of an uninterrupted one).
    A resume may change ``torch_threads`` (the float sums then differ in their last bits from an
    uninterrupted run's); it is bit-identical with the same threads.
    ``tests``: collections scored with the final network (:func:`score_collection`, in ``report["tests"]``).
    ``session_steps``: stop after that many steps (a multiple of ``eval_every``, so the state is saved)."""
    data, out = Path(data), Path(out)
    if session_steps is not None and (session_steps < 1 or session_steps % cfg.eval_every):
        raise ValueError(f"--steps: {session_steps} is not a positive multiple of eval_every ({cfg.eval_every}): the state "
                         "is saved at each evaluation")
    if not data.is_dir():
        raise FileNotFoundError(f"--data: {data} is not a folder (collect one with `thinktwice collect --out {data}`)")
    state_path = out / "state.pt"
    if state_path.exists() and not resume:
        raise FileExistsError(f"--out: {out} holds a run already (--resume continues it)")
    if resume and not state_path.exists():
        raise FileNotFoundError(f"--resume: {state_path} does not exist")
    if resume:
        stored = torch.load(state_path, weights_only=False)
        # the stored config through the model: keys added since the run take their defaults
        mine, theirs = ({k: v for k, v in d.items() if k != "torch_threads"}
                        for d in (cfg.as_dict(), BrakeCeilingConfig.from_dict(stored["config"]).as_dict()))
        if mine != theirs:  # the threads change the speed (and the last bits of the sums), not the run
            diff = sorted(k for k in mine if mine[k] != theirs.get(k))
            raise ValueError(f"--resume: the config differs from the run's in {out} at {', '.join(diff)} (resume with the same "
                             "--set options; only torch_threads may change)")
    image = cfg.image or config_for("tcp", "cpu").model.image
    torch.set_num_threads(cfg.torch_threads)
    torch.manual_seed(cfg.seed)
    if resume and stored["step"] >= cfg.steps:  # finished: only the --test collections are left to score
        net = BrakeClassifier(cfg, image.out_hw)
        net.load_state_dict(stored["model"])
        return _score_tests(net, stored["report"], tests, cfg, image, out, log)
    kw = {"val_fraction": cfg.val_fraction, "split_seed": cfg.split_seed, "fields": _fields(cfg)}
    train_base, val_base = DemoDataset(data, "train", **kw), DemoDataset(data, "val", **kw)  # type: ignore[arg-type]
    if cfg.inputs != "lidar":
        check_front_camera(train_base, image)
    t_hard, t_go = _frames(train_base, cfg, cfg.go_pool)
    v_hard, v_go = _frames(val_base, cfg, cfg.val_go_frames)
    for split, n_hard, n_go in (("train", len(t_hard), len(t_go)), ("val", len(v_hard), len(v_go))):
        if not n_hard or not n_go:
            raise ValueError(f"--data: the {split} split of {data} has {n_hard} hard-brake and {n_go} go frames at "
                             f"min_speed={cfg.min_speed}, brake_acc={cfg.brake_acc} (need both)")
    t0 = time.monotonic()
    sets = {"train_hard": _read(train_base, t_hard, cfg, image), "train_go": _read(train_base, t_go, cfg, image),
            "val_hard": _read(val_base, v_hard, cfg, image), "val_go": _read(val_base, v_go, cfg, image)}
    log(f"read {len(t_hard) + len(t_go) + len(v_hard) + len(v_go)} frames in {time.monotonic() - t0:.0f} s")
    net = BrakeClassifier(cfg, image.out_hw)
    opt = torch.optim.AdamW(net.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lambda s: 0.5 * (1.0 + math.cos(math.pi * min(s, cfg.steps) / cfg.steps)))
    report = {"data": str(data), "config": cfg.as_dict(), "image": image.as_dict(),
              "frames": {"train_hard": len(t_hard), "train_go": len(t_go), "val_hard": len(v_hard), "val_go": len(v_go)},
              "events": {"train_hard": _events(train_base, t_hard), "val_hard": _events(val_base, v_hard)},
              "evaluations": [], "train_s": 0.0}
    step = 0
    if resume:
        net.load_state_dict(stored["model"])
        opt.load_state_dict(stored["optimizer"])
        sched.load_state_dict(stored["scheduler"])
        step, report = stored["step"], stored["report"]
        torch.set_rng_state(stored["torch_rng"])  # the dropout masks
    elif cfg.backbone_from:
        load_backbone(net, cfg.backbone_from)
    stop = cfg.steps if session_steps is None else min(cfg.steps, step + session_steps)
    half = cfg.batch_size // 2
    losses: list[float] = []
    t0 = time.monotonic()
    net.train()
    while step < stop:
        rng = np.random.default_rng([cfg.seed, step])
        ih, ig = rng.integers(len(t_hard), size=half), rng.integers(len(t_go), size=cfg.batch_size - half)
        batch = {k: np.concatenate([sets["train_hard"][k][ih], sets["train_go"][k][ig]]) for k in sets["train_hard"]}
        if cfg.augment == "tcp" and "image" in batch:
            batch["image"] = np.stack([augment(x, cfg.seed, step, k) for k, x in enumerate(batch["image"])])
        y = torch.cat([torch.ones(half), torch.zeros(cfg.batch_size - half)])
        loss = F.binary_cross_entropy_with_logits(net(*_tensors(batch, slice(None))), y)
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        sched.step()
        losses.append(float(loss.detach()))
        step += 1
        if step % cfg.eval_every == 0 or step == cfg.steps:
            sb, sg = _scores(net, sets["val_hard"]), _scores(net, sets["val_go"])
            report["train_s"] = round(report["train_s"] + time.monotonic() - t0, 1)
            t0 = time.monotonic()
            row = {"step": step, "train_loss": round(float(np.mean(losses)), 4), "val_auc": round(pair_auc(sb, sg), 4),
                   **{f"recall_at_{r}": round(recall_at(sb, sg, r), 4) for r in FALSE_BRAKE_RATES},
                   **{f"logit_at_{r}": round(float(np.quantile(sg, 1.0 - r)), 4) for r in FALSE_BRAKE_RATES}}
            losses = []
            report["evaluations"].append(row)
            buf = io.BytesIO()
            torch.save({"config": cfg.as_dict(), "step": step, "model": net.state_dict(), "optimizer": opt.state_dict(),
                        "scheduler": sched.state_dict(), "report": report, "torch_rng": torch.get_rng_state()}, buf)
            atomic_write_bytes(state_path, buf.getvalue())
            atomic_write_json(out / "report.json", report)
            log(" ".join(f"{k} {v}" for k, v in row.items()))
    return _score_tests(net, report, tests, cfg, image, out, log) if step == cfg.steps else report


def _score_tests(net: BrakeClassifier, report: dict, tests: Sequence[str | Path], cfg: BrakeCeilingConfig, image: ImageConfig,
                 out: Path, log: Callable[[str], None]) -> dict:
    """``report`` with the finished ``net``'s :func:`score_collection` of each of ``tests`` added (rewritten to disk)."""
    if tests:
        report["tests"] = {**report.get("tests", {}), **{str(d): score_collection(net, d, cfg, image) for d in tests}}
        atomic_write_json(out / "report.json", report)
        log(" ".join(f"{d}: {json.dumps(r)}" for d, r in report["tests"].items()))
    return report


def score_collection(net: BrakeClassifier, data: str | Path, cfg: BrakeCeilingConfig, image: ImageConfig) -> dict:
    """The trained ``net`` on every episode of another collection (``split: all``; e.g. a DAgger
    collection, whose frames are the student's own states): frame and event counts, AUC and the recall
    at :data:`FALSE_BRAKE_RATES` (thresholds from that collection's own go frames). A collection with
    learner-driven critical frames (:func:`~tt_data.dataset.critical_items`) also gets the same scores
    over its ``teacher_driven`` frames and its ``learner_critical`` ones (each against its own go frames):
    the latter are where the learner failed, so a classifier like it fails there by selection."""
    base = DemoDataset(data, "all", fields=_fields(cfg))
    hard, go = _frames(base, cfg, cfg.val_go_frames)
    if not len(hard) or not len(go):
        raise ValueError(f"--test: {data} has {len(hard)} hard-brake and {len(go)} go frames (need both)")
    sb, sg = _scores(net, _read(base, hard, cfg, image)), _scores(net, _read(base, go, cfg, image))
    out = _score(base, hard, sb, sg)
    crit = critical_items(base)
    if crit.any():  # a DAgger collection: its learner-driven frames are selected for the learner's errors
        for name, keep in (("teacher_driven", ~crit), ("learner_critical", crit)):
            h, g = keep[hard], keep[go]
            if h.any() and g.any():
                out[name] = _score(base, hard[h], sb[h], sg[g])
    return out


def _score(base: DemoDataset, hard: np.ndarray, sb: np.ndarray, sg: np.ndarray) -> dict:
    return {"hard": len(sb), "events": _events(base, hard), "go": len(sg), "auc": round(pair_auc(sb, sg), 4),
            **{f"recall_at_{r}": round(recall_at(sb, sg, r), 4) for r in FALSE_BRAKE_RATES}}

