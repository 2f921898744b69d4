"""``perception``: an image backbone pretrained on the simulator's exact labels, our stand-in for the
ImageNet weights the references start from (nothing may be downloaded here).

The collection stores, for every camera pixel block of ``label_stride`` (8), the semantic class of its
nearest surface and its min-pooled depth (:mod:`tt_data.schema`). This student sees the front camera
exactly as TCP does (the same :class:`~students.config.ImageConfig` crop, the same ResNet) and predicts
both at stride 8: semantic logits over :data:`~tt_envs.sensors.scene.SEMANTIC_CLASSES` (traffic-light
colours included: the cue a student needs to start again at a light) and log depth. TCP then starts its
backbone from this one with ``train.backbone_from: PERCEPTION_RUN/best.pt``.

Decoder: lateral 1 × 1 convs on the stride-8, 16 and 32 stages, upsampled and summed (an FPN's top-down
sum without its smoothing convs), one 3 × 3 conv, then 1 × 1 heads. It is dropped after pretraining, so
it is kept small: the backbone is what carries over.

Loss: cross-entropy of the classes (× ``semantic``) and L1 of log depth, clamped to [``depth_min``,
``depth_max``] m (sky is stored as 1000 m), × ``depth``. ``semantic_acc`` (pixel accuracy) is logged, not
optimised.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F
from torch.utils.data import Dataset

from students.backbone import ResNet
from students.common import image_stats, normalise_image
from students.config import LABEL_STRIDE
from students.config import PERCEPTION_PRESETS, ImageConfig, PerceptionConfig, PerceptionLossConfig, PerceptionModelConfig
from students.data import check_fields, check_front_camera, front_image
from tt_data.dataset import DemoDataset
from tt_envs.sensors.scene import SEMANTIC_CLASSES

__all__ = ["PerceptionConfig", "Perception", "PerceptionFrames", "perception_frames", "perception_loss", "forward_batch",
           "PERCEPTION_PRESETS", "LABEL_STRIDE", "class_shares"]

class Perception(nn.Module):
    def __init__(self, cfg: PerceptionModelConfig) -> None:
        super().__init__()
        self.cfg = cfg
        self.backbone = ResNet(cfg.backbone_depth, cfg.backbone_width, cfg.norm)  # type: ignore[arg-type]
        w, D = cfg.backbone_width, cfg.decoder_channels
        self.lateral = nn.ModuleList(nn.Conv2d(c, D, 1) for c in (2 * w, 4 * w, 8 * w))
        self.smooth = nn.Sequential(nn.Conv2d(D, D, 3, padding=1), nn.ReLU(inplace=True))
        self.semantic = nn.Conv2d(D, len(SEMANTIC_CLASSES), 1)
        self.depth = nn.Conv2d(D, 1, 1)
        mean, std = image_stats()
        self.register_buffer("mean", mean, persistent=False)
        self.register_buffer("std", std, persistent=False)

    def forward(self, image: torch.Tensor) -> dict[str, torch.Tensor]:
        stages = self.backbone.stages(normalise_image(image, self.mean, self.std))[1:]  # strides 8, 16, 32
        x = self.lateral[0](stages[0])
        for lat, s in zip(self.lateral[1:], stages[1:]):
            x = x + F.interpolate(lat(s), size=x.shape[2:], mode="nearest")
        x = self.smooth(x)
        return {"semantic_logits": self.semantic(x), "log_depth": self.depth(x).squeeze(1)}


class PerceptionFrames(Dataset):
    """Item ``i``: the front ``image`` (3, h, w) uint8 as TCP sees it, its ``semantic`` (h/8, w/8) int64
    labels and ``depth`` (h/8, w/8) float32 (m), and ``speed`` (the training loop counts batches by it)."""

    def __init__(self, root: str | Path, split: str, image: ImageConfig, *, val_fraction: float = 0.1, split_seed: int = 0) -> None:
        root = Path(root)
        if not root.is_dir():
            raise FileNotFoundError(f"--data: {root} is not a folder (collect one with `thinktwice collect --out {root}`)")
        self.base = DemoDataset(root, split, val_fraction=val_fraction, split_seed=split_seed,  # type: ignore[arg-type]
                                fields=("rgb", "semantic", "depth"))
        check_fields(self.base, ("speed",), ("rgb", "semantic", "depth"))
        check_front_camera(self.base, image)
        self.image = image
        t, l, h, w = image.crop
        s = LABEL_STRIDE
        self.rows, self.cols = slice(t // s, (t + h) // s), slice(l // s, (l + w) // s)

    def __len__(self) -> int:
        return len(self.base)

    def __getitem__(self, i: int) -> dict[str, torch.Tensor]:
        x = self.base[i]
        return {"image": torch.from_numpy(front_image(x["rgb"][0].numpy(), self.image)),
                "semantic": x["semantic"][0][self.rows, self.cols].long(),
                "depth": x["depth"][0][self.rows, self.cols].float(), "speed": x["speed"]}


def perception_frames(cfg: PerceptionConfig, data: str | Path) -> tuple[PerceptionFrames, PerceptionFrames, dict]:
    t = cfg.train
    kw = {"val_fraction": t.val_fraction, "split_seed": t.split_seed}
    return PerceptionFrames(data, "train", cfg.model.image, **kw), PerceptionFrames(data, "val", cfg.model.image, **kw), {}


def forward_batch(net: nn.Module, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    return net(batch["image"])


def perception_loss(pred: dict[str, torch.Tensor], batch: dict[str, torch.Tensor], w: PerceptionLossConfig) -> tuple[torch.Tensor, dict[str, float]]:
    """(total, terms) plus ``semantic_acc`` (pixel accuracy, not in the total) for the log."""
    logits, sem = pred["semantic_logits"], batch["semantic"]
    if logits.shape[2:] != sem.shape[1:]:
        raise ValueError(f"perception: labels {tuple(sem.shape[1:])} and logits {tuple(logits.shape[2:])} differ (crop off the label grid?)")
    lo, hi = math.log(w.depth_min), math.log(w.depth_max)
    target = batch["depth"].float().clamp(w.depth_min, w.depth_max).log()
    terms = {"semantic": F.cross_entropy(logits, sem) * w.semantic,
             "depth": (pred["log_depth"].clamp(lo - 1.0, hi + 1.0) - target).abs().mean() * w.depth}
    total = terms["semantic"] + terms["depth"]
    acc = float((logits.argmax(1) == sem).float().mean())
    return total, {**{k: float(v.detach()) for k, v in terms.items()}, "semantic_acc": acc}


def class_shares(ds: PerceptionFrames, frames: int = 200) -> np.ndarray:
    """Share of each class among the labels of ``frames`` items spread over ``ds`` (for the docs)."""
    idx = np.unique(np.linspace(0, len(ds) - 1, min(frames, len(ds))).round().astype(int))
    counts = np.zeros(len(SEMANTIC_CLASSES))
    for i in idx:
        counts += np.bincount(ds[int(i)]["semantic"].flatten().numpy(), minlength=len(SEMANTIC_CLASSES))
    return counts / counts.sum()
