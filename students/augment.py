"""TCP's image augmentation (``train.augment: tcp``): released ``TCP/augment.py`` (COiLTRAiNE's ``hard``).

TCP applies to the front image, each with probability ``frequency``: a Gaussian blur, an additive
Gaussian noise, a coarse dropout (rectangles), a pixel dropout, a brightness shift, a brightness
multiplication, a linear contrast change and a grayscale blend. imgaug draws their order at random; we
keep that order fixed (blur and noise first, colour last). Its magnitudes grow with the iteration
its loader workers count (``TCP/data.py`` ``_batch_read_number``); we fix them at the values of the middle
of TCP's 60-epoch schedule (:data:`TCP_MID_SCHEDULE`: 189K frames × 60 epochs over 8 workers and batches
of 32 ≈ 44K iterations per worker at the end, 22K in the middle), because our runs are counted in
sessions and a schedule tied to a run length would change with every resume plan.

imgaug, which TCP used, is unmaintained and does not import with NumPy 2 (``np.bool``), so the same
operations come from albumentations, the field's maintained library. imgaug's coarse dropout drops
cells of a mask drawn at 8–20 % of the image size (holes of 5–12.5 px on our 256 px crop); it is
approximated by ``CoarseDropout`` holes of that size, as many as cover the same share of the image.

Deterministic: :func:`augment` draws from an RNG seeded by ``(seed, epoch, item)``, so an epoch's
augmentations are the same on every run and after ``--resume``.
"""

from __future__ import annotations

from dataclasses import dataclass

import albumentations as A
import numpy as np

__all__ = ["TCPAugmentation", "TCP_MID_SCHEDULE", "augment"]


@dataclass(frozen=True)
class TCPAugmentation:
    """``hard``'s factors at one iteration (see the module docstring for where each comes from)."""

    frequency: float
    blur_sigma: float
    noise: float  # std of the additive noise, pixel levels (imgaug's raw scale)
    dropout: float  # share of pixels dropped at most (coarse and fine)
    add: float  # brightness shift, pixel levels
    multiply: tuple[float, float]
    contrast: float  # linear contrast 1 ± this
    color: float  # share of per-channel draws

    @classmethod
    def at(cls, iteration: float) -> "TCPAugmentation":
        """The factors of released ``hard(image_iteration)`` at ``iteration = image_iteration / 32``."""
        it = float(iteration)
        return cls(frequency=min(0.05 + it / 200000.0, 1.0), blur_sigma=min(0.5 + 0.5 * it / 100000.0, 1.0),
                   noise=0.198667 + (0.03856658 - 0.198667) / (1 + (it / 196416.6) ** 1.863486),
                   dropout=0.198667 + (0.03856658 - 0.198667) / (1 + (it / 196416.6) ** 1.863486),
                   add=10 + 10 * it / 100000.0, multiply=(1 - 0.91 * it / 500000.0, 1 + 2.5 * it / 200000.0),
                   contrast=0.5 * it / 500000.0, color=min(it / 1000000.0, 1.0))


#: the middle of TCP's schedule (22K iterations per loader worker)
TCP_MID_SCHEDULE = TCPAugmentation.at(22000)

_PIPELINES: dict[tuple, A.Compose] = {}


def _pipeline(a: TCPAugmentation, hw: tuple[int, int]) -> A.Compose:
    key = (a, hw)
    if key not in _PIPELINES:
        h, w = hw
        p = a.frequency
        # imgaug's coarse mask at 8-20 % of the image: cells of h / (0.08 h) = 12.5 px down to 5 px
        cell = (max(1, int(round(h * 0.04))), max(1, int(round(h * 0.08))))
        holes = max(1, int(round(a.dropout * h * w / (cell[1] ** 2))))
        ops = [
            A.GaussianBlur(blur_limit=0, sigma_limit=(1e-3, a.blur_sigma), p=p),
            A.GaussNoise(std_range=(0.0, a.noise / 255.0), per_channel=True, p=p),
            A.CoarseDropout(num_holes_range=(1, holes), hole_height_range=cell, hole_width_range=cell, fill=0, p=p),
            A.PixelDropout(dropout_prob=a.dropout, p=p),
            A.RandomBrightnessContrast(brightness_limit=(-a.add / 255.0, a.add / 255.0), contrast_limit=(0.0, 0.0),
                                       brightness_by_max=True, p=p),
            A.MultiplicativeNoise(multiplier=a.multiply, per_channel=False, elementwise=False, p=p),
            A.RandomBrightnessContrast(brightness_limit=(0.0, 0.0), contrast_limit=(-a.contrast, a.contrast), p=p),
            A.ToGray(p=p),
        ]
        _PIPELINES[key] = A.Compose(ops)
    return _PIPELINES[key]


def augment(image: np.ndarray, seed: int, epoch: int, item: int, a: TCPAugmentation = TCP_MID_SCHEDULE) -> np.ndarray:
    """``image`` (3, h, w) uint8 (the network's input) → the same, augmented deterministically."""
    hwc = np.ascontiguousarray(image.transpose(1, 2, 0))
    pipe = _pipeline(a, hwc.shape[:2])
    draws = np.random.default_rng([int(seed), int(epoch), int(item)]).integers(2**31 - 1, size=len(pipe.transforms))
    for op, s in zip(pipe.transforms, draws):  # one seed per op: a Compose-wide seed makes them all fire together
        op.set_random_seed(int(s))
    out = pipe(image=hwc)["image"]
    return np.ascontiguousarray(out.transpose(2, 0, 1))
