"""What a student reads from a demonstration collection (``thinktwice collect``), as training batches.

:class:`TCPFrames` wraps :class:`tt_data.dataset.DemoDataset`, reading only the fields TCP needs, and
crops the front camera in the loader's worker processes (:func:`front_image`, the same function the
agent applies to its camera, so training and driving see the same pixels). A collection without a
field the model needs is refused up front, naming the field and the file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Iterable

import cv2
import numpy as np
import torch
from torch.utils.data import Dataset

from students.augment import augment
from students.config import ImageConfig
from tt_data.dataset import DemoDataset
from tt_envs.sensors.rig import CameraSpec

__all__ = ["TCPFrames", "tcp_frames", "front_image", "restart_mask", "check_fields", "check_front_camera",
           "TCP_MEAS", "TCP_FUTURES"]

#: per-frame values TCP trains on (``meas`` fields of tt_data.schema)
TCP_MEAS = ("speed", "target_point", "command", "label_alpha", "label_beta", "teacher_value", "waypoints", "future_index")
#: teacher outputs of the next frames (by index into the episode)
TCP_FUTURES = ("label_alpha", "label_beta", "teacher_feature")


def front_image(rgb: np.ndarray, cfg: ImageConfig) -> np.ndarray:
    """``(H, W, 3)`` uint8 RGB front camera → the network's ``(3, h, w)`` uint8 (crop, then area downscale)."""
    t, l, h, w = cfg.crop
    img = rgb[t : t + h, l : l + w]
    if cfg.scale != 1.0:
        oh, ow = cfg.out_hw
        img = cv2.resize(img, (ow, oh), interpolation=cv2.INTER_AREA)
    return np.ascontiguousarray(img.transpose(2, 0, 1))


def restart_mask(base: DemoDataset, speed_below: float) -> np.ndarray:
    """Items where the ego stands (speed below ``speed_below`` m/s) and the teacher's acc label says go
    (Beta mean above 0: alpha > beta). Rare (about 4 % of a collection, against 16 % standing and
    braking), they are the only frames that teach a student to start again after a stop."""
    if not base.episodes:
        return np.zeros(0, bool)
    a, b = base.column("label_alpha"), base.column("label_beta")
    return (base.column("speed") < speed_below) & (a[:, 0] > b[:, 0])


def check_fields(ds: DemoDataset, meas: Iterable[str], big: Iterable[str]) -> None:
    if not ds.episodes:
        return
    ep = ds.episodes[0]
    names = set(ep.meas.dtype.names)
    for f in meas:
        if f not in names:
            raise ValueError(f"dataset: field {f!r} missing from {ep.path} (collected with an older schema?)")
    for f in big:
        try:
            ep.dataset(f)
        except Exception as e:  # noqa: BLE001 - ShardError / KeyError: name the field
            raise ValueError(f"dataset: field {f!r} missing from {ep.path}") from e


def check_front_camera(ds: DemoDataset, image: ImageConfig) -> None:
    """Refuse a collection whose front camera is not the one ``image`` describes: its stored size must
    be ``source_hw`` and its field of view (from the stored focal length) ``fov``, since the agent
    declares its camera from them and would otherwise drive on other pixels than it trained on."""
    if not ds.episodes:
        return
    ep = ds.episodes[0]
    hw = tuple(ep.dataset("rgb").shape[2:4])
    if hw != tuple(image.source_hw):
        raise ValueError(f"model.image.source_hw: {tuple(image.source_hw)} but {ep.path} stores {hw[1]}x{hw[0]} cameras "
                         f"(--set model.image.source_hw=[{hw[0]},{hw[1]}] and a crop inside it)")
    if "front" in ep.calibration:
        fov = CameraSpec.fov_of(hw[1], float(ep.calibration["front"]["K"][0, 0]))
        if abs(fov - image.fov) > 1e-3:
            raise ValueError(f"model.image.fov: {image.fov:g} but {ep.path}'s front camera has a {fov:.4g} deg field of "
                             f"view (--set model.image.fov={fov:.4g})")


class TCPFrames(Dataset):
    """Item ``i``: ``image`` (3, h, w) uint8, ``speed``, ``target_point``, ``command``, the labels
    (``label_alpha`` / ``label_beta`` (2,), ``teacher_value``, ``teacher_feature`` (256,), ``waypoints``
    (4, 2)), ``future_valid`` (4,) and ``future_label_alpha`` / ``future_label_beta`` / ``future_teacher_feature``.
    Both teacher features are divided by ``feature_scale``. With ``augment="tcp"`` the image gets TCP's
    augmentation (:mod:`students.augment`), drawn from ``(seed, epoch, i)``."""

    def __init__(self, root: str | Path, split: str, image: ImageConfig, *, val_fraction: float = 0.1, split_seed: int = 0,
                 feature_scale: float = 1.0, augment: str = "off", seed: int = 0) -> None:
        root = Path(root)
        if not root.is_dir():
            raise FileNotFoundError(f"--data: {root} is not a folder (collect one with `thinktwice collect --out {root}`)")
        self.base = DemoDataset(root, split, val_fraction=val_fraction, split_seed=split_seed,  # type: ignore[arg-type]
                                fields=("rgb", "teacher_feature"), future_fields=TCP_FUTURES)
        check_fields(self.base, TCP_MEAS, ("rgb", "teacher_feature"))
        check_front_camera(self.base, image)
        self.image = image
        self.feature_scale = float(feature_scale)
        if augment not in ("off", "tcp"):
            raise ValueError(f"train.augment: unknown {augment!r}; known: off, tcp")
        self.augment, self.seed, self.epoch = augment, int(seed), 0

    def set_epoch(self, epoch: int) -> None:
        """The epoch the augmentation draws from (the training loop calls it before each epoch)."""
        self.epoch = int(epoch)

    def __len__(self) -> int:
        return len(self.base)

    def __getitem__(self, i: int) -> dict[str, torch.Tensor]:
        x = self.base[i]
        out = {k: x[k] for k in ("speed", "target_point", "command", "label_alpha", "label_beta", "teacher_value",
                                 "teacher_feature", "waypoints", "future_valid", "future_label_valid", "view_shift",
                                 *(f"future_{f}" for f in TCP_FUTURES))}
        out["command"] = out["command"].long()
        if self.feature_scale != 1.0:
            for k in ("teacher_feature", "future_teacher_feature"):
                out[k] = out[k].float() / self.feature_scale
        img = front_image(x["rgb"][0].numpy(), self.image)
        if self.augment == "tcp":
            img = augment(img, self.seed, self.epoch, i)
        out["image"] = torch.from_numpy(img)
        return out


def tcp_frames(cfg, data: str | Path) -> tuple[TCPFrames, TCPFrames, dict]:
    """TCP's (train split, val split, facts) of a collection (the student interface's ``frames``). With
    ``loss.feature_norm: rms`` both splits' teacher features are divided by the training split's RMS
    (the val split must not set its own scale)."""
    t = cfg.train
    kw = {"val_fraction": t.val_fraction, "split_seed": t.split_seed}
    train_set = TCPFrames(data, "train", cfg.model.image, augment=t.augment, seed=t.seed, **kw)
    scale = train_set.base.field_rms("teacher_feature") if cfg.loss.feature_norm == "rms" else 1.0
    train_set.feature_scale = scale
    val_set = TCPFrames(data, "val", cfg.model.image, feature_scale=scale, **kw)
    return train_set, val_set, {"feature_scale": scale}
