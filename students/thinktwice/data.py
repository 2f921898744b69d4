"""What the ThinkTwice student reads from a demonstration collection, as training batches.

:class:`ThinkTwiceFrames` wraps :class:`tt_data.dataset.DemoDataset` with the t − 0.5 s frame
(``history``) and gives, per item, the 4 cameras of both frames downscaled as the model sees them
(:func:`camera_images`, also used by the agent), both LiDAR sweeps thinned to a fixed size
(:func:`thin_lidar`), the world poses of both frames (for the ego-motion alignment), the cameras'
``ego2img`` at the model's image size, the depth / semantic labels pooled to the depth head's
resolution, and every teacher target of SPEC §7 (action Betas now and at the next frames, value, the
256-d feature, the conv maps 2–5 and the map 2 of the next 4 frames).

With ``scales`` the teacher's feature and maps are divided by their RMS over the training split (the
released losses clamp a smooth-L1 at 5 per element, which assumes targets of order 1; ours are ~40).
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import torch
from torch.utils.data import Dataset

from students.config import ThinkTwiceModelConfig
from students.data import check_fields
from tt_data.dataset import DemoDataset
from tt_data.schema import CAMERAS, MAP_LEVELS
from tt_data.teacher_io import load as load_teacher_io

__all__ = ["ThinkTwiceFrames", "thinktwice_frames", "check_map_shapes", "camera_images", "thin_lidar", "scaled_ego2img", "TEACHER_TARGETS", "pooled_labels"]

#: teacher outputs that a scale divides (feature and conv maps)
TEACHER_TARGETS = ("teacher_feature", *(f"teacher_map{k}" for k in MAP_LEVELS))
_MEAS = ("speed", "target_point", "command", "label_alpha", "label_beta", "teacher_value", "waypoints", "future_index", "pose")
_BIG = ("rgb", "depth", "semantic", "lidar", *TEACHER_TARGETS)
_FUTURES = ("label_alpha", "label_beta", "teacher_map2")


def camera_images(rgb: np.ndarray, hw: tuple[int, int]) -> np.ndarray:
    """``(4, H, W, 3)`` uint8 cameras → ``(4, 3, h, w)`` uint8 at the model's size (area downscale)."""
    h, w = hw
    out = np.empty((rgb.shape[0], 3, h, w), np.uint8)
    for i, img in enumerate(rgb):
        if img.shape[:2] != (h, w):
            img = cv2.resize(img, (w, h), interpolation=cv2.INTER_AREA)
        out[i] = img.transpose(2, 0, 1)
    return out


def thin_lidar(points: np.ndarray, count: int, max_points: int) -> np.ndarray:
    """The first ``count`` rows of ``points`` (the valid ones), every k-th so at most ``max_points``
    remain (deterministic: the agent and the loader thin alike), zero-padded to ``(max_points, 4)``;
    the number kept is ``ceil(count / k)``."""
    count = int(count)
    k = max(1, -(-count // max_points))
    kept = np.asarray(points[:count:k], np.float32)
    out = np.zeros((max_points, 4), np.float32)
    out[: len(kept)] = kept
    return out, len(kept)


def scaled_ego2img(ego2img: np.ndarray, scale: float) -> np.ndarray:
    """A camera's ``ego2img`` (rows: u·d, v·d, d, 1) for the image downscaled by ``scale``."""
    m = np.array(ego2img, np.float64, copy=True)
    m[:2] *= scale
    return m.astype(np.float32)


def pooled_labels(depth: np.ndarray, semantic: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Stored 1/8 depth (min over a block) and semantics (nearest) → one label per k × k block."""
    if k == 1:
        return depth.astype(np.float32), semantic.astype(np.int64)
    n, h, w = depth.shape
    d = depth.astype(np.float32).reshape(n, h // k, k, w // k, k).min(axis=(2, 4))
    s = semantic[:, k // 2 :: k, k // 2 :: k][:, : h // k, : w // k].astype(np.int64)
    return d, s


def check_map_shapes(base: DemoDataset, expected: dict[int, tuple[int, int, int]]) -> None:
    """The pyramid is built for ``expected`` (SPEC §7's maps 2–5): refuse a collection, or a shipped
    teacher, whose conv maps differ, naming the level and both shapes."""
    threads = torch.get_num_threads()
    teacher = load_teacher_io(torch_threads=None).map_shapes()  # type: ignore[arg-type]
    torch.set_num_threads(threads)
    ep = base.episodes[0] if base.episodes else None
    for k, shape in expected.items():
        if tuple(teacher[k]) != tuple(shape):
            raise ValueError(f"teacher: the shipped teacher's map {k} is {tuple(teacher[k])}, the ThinkTwice pyramid expects {tuple(shape)}")
        if ep is not None and tuple(ep.dataset(f"teacher_map{k}").shape[1:]) != tuple(shape):
            raise ValueError(f"dataset: {ep.path} stores teacher_map{k} as {tuple(ep.dataset(f'teacher_map{k}').shape[1:])}, "
                             f"the ThinkTwice pyramid expects {tuple(shape)}")


class ThinkTwiceFrames(Dataset):
    """Item ``i`` (see the module doc): ``images`` / ``hist_images`` (4, 3, h, w) uint8, ``lidar`` /
    ``hist_lidar`` (P, 4) with ``lidar_count`` / ``hist_lidar_count``, ``pose`` / ``hist_pose`` (3,)
    float64, ``history_valid``, ``ego2img`` (4, 4, 4), ``depth`` (4, hd, wd) m and ``semantic`` (4, hd, wd),
    the measurements and the teacher targets (``future_*`` over the next 4 frames, ``future_valid``)."""

    def __init__(self, root: str | Path, split: str, model: ThinkTwiceModelConfig, *, val_fraction: float = 0.1,
                 split_seed: int = 0, scales: dict[str, float] | None = None) -> None:
        root = Path(root)
        if not root.is_dir():
            raise FileNotFoundError(f"--data: {root} is not a folder (collect one with `thinktwice collect --out {root}`)")
        self.base = DemoDataset(root, split, val_fraction=val_fraction, split_seed=split_seed,  # type: ignore[arg-type]
                                fields=_BIG, future_fields=_FUTURES, history=True)
        check_fields(self.base, _MEAS, _BIG)
        self.cfg = model
        self.scales = dict(scales or {})
        self.ego2img = None
        self.label_k = 1
        if self.base.episodes:
            ep = self.base.episodes[0]
            hw = tuple(ep.dataset("rgb").shape[2:4])
            if hw != tuple(model.source_hw):
                raise ValueError(f"model.source_hw: {tuple(model.source_hw)} but {ep.path} stores {hw[1]}x{hw[0]} cameras "
                                 f"(--set model.source_hw=[{hw[0]},{hw[1]}])")
            missing = [c for c in CAMERAS if c not in ep.calibration]
            if missing:
                raise ValueError(f"dataset: {ep.path} has no calibration for cameras {missing} (ThinkTwice needs all 4)")
            self.ego2img = np.stack([scaled_ego2img(ep.calibration[c]["ego2img"], model.image_scale) for c in CAMERAS])
            lh = ep.dataset("depth").shape[2]
            fh = model.image_hw[0] // model.depth_stride
            if lh % fh:
                raise ValueError(f"model.depth_stride: the stored {lh}-row depth labels do not pool onto {fh} rows")
            self.label_k = lh // fh

    def __len__(self) -> int:
        return len(self.base)

    def __getitem__(self, i: int) -> dict[str, torch.Tensor]:
        x = self.base[i]
        c = self.cfg
        out: dict[str, torch.Tensor] = {k: x[k] for k in ("speed", "target_point", "label_alpha", "label_beta", "teacher_value",
                                                          "waypoints", "future_valid", "future_label_valid", "future_label_alpha", "future_label_beta",
                                                          "pose", "hist_pose", "history_valid")}
        out["command"] = x["command"].long()
        for k in TEACHER_TARGETS:
            out[k] = x[k].float() / self.scales.get(k, 1.0)
        out["future_teacher_map2"] = x["future_teacher_map2"].float() / self.scales.get("teacher_map2", 1.0)
        for pre in ("", "hist_"):
            out[f"{pre}images"] = torch.from_numpy(camera_images(x[f"{pre}rgb"].numpy(), c.image_hw))
            pts, n = thin_lidar(x[f"{pre}lidar_points"].numpy(), int(x[f"{pre}lidar_count"]), c.lidar_max_points)
            out[f"{pre}lidar"], out[f"{pre}lidar_count"] = torch.from_numpy(pts), torch.tensor(n, dtype=torch.long)
        d, s = pooled_labels(x["depth"].numpy(), x["semantic"].numpy(), self.label_k)
        out["depth"], out["semantic"] = torch.from_numpy(d), torch.from_numpy(s)
        out["ego2img"] = torch.from_numpy(self.ego2img)
        return out


def thinktwice_frames(cfg, data: str | Path) -> tuple[ThinkTwiceFrames, ThinkTwiceFrames, dict]:
    """ThinkTwice's (train split, val split, facts) of a collection (the student interface's ``frames``):
    the teacher's map shapes are checked first; with ``loss.feature_norm: rms`` the teacher feature and
    maps are divided by their RMS over the training split, in both splits."""
    from students.thinktwice.encoder import TEACHER_MAP_SHAPES

    t = cfg.train
    kw = {"val_fraction": t.val_fraction, "split_seed": t.split_seed}
    train_set = ThinkTwiceFrames(data, "train", cfg.model, **kw)
    check_map_shapes(train_set.base, TEACHER_MAP_SHAPES)
    scales = {k: train_set.base.field_rms(k) for k in TEACHER_TARGETS} if cfg.loss.feature_norm == "rms" else {}
    train_set.scales = scales
    val_set = ThinkTwiceFrames(data, "val", cfg.model, scales=scales, **kw)
    return train_set, val_set, {"target_scales": scales}
