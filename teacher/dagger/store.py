"""An aggregate of frames: one zlib-compressed uint8 image per frame plus named per-frame arrays.

DAgger keeps every frame it has collected (~2 KB per compressed 96 px BEV, so 300k frames fit in
memory) and draws weighted minibatches from all of them. The store knows nothing about what the
arrays mean: the teacher's are :data:`TEACHER_FIELDS` (state, label, return, expert-driven); a
student declares its own (waypoints, teacher maps, ...) with the same class and file format.

File (``np.savez``): ``blob`` (the compressed images, concatenated), ``lens``, ``bev_shape`` (the
image shape), ``weights``, and one array per field.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

__all__ = ["Field", "FrameStore", "TEACHER_FIELDS"]


@dataclass(frozen=True)
class Field:
    """One per-frame array: its shape (without the frame axis) and dtype."""

    shape: tuple[int, ...]
    dtype: str = "float32"


#: the teacher's frames: the Roach state, the expert's (acc, steer) label, the discounted return, and
#: whether the expert drove the episode
TEACHER_FIELDS: dict[str, Field] = {
    "states": Field((6,)),
    "labels": Field((2,)),
    "returns": Field(()),
    "by_expert": Field((), "bool"),
}


class FrameStore:
    """Compressed images + named per-frame arrays + sampling weights, drawn in minibatches."""

    def __init__(self, image_shape: Sequence[int], fields: Mapping[str, Field] = TEACHER_FIELDS) -> None:
        self.image_shape = tuple(int(v) for v in image_shape)
        self.fields = dict(fields)
        self.images: list[bytes] = []
        self.arrays: dict[str, list[np.ndarray]] = {name: [] for name in self.fields}
        self.weights: list[float] = []

    def __len__(self) -> int:
        return len(self.images)

    def add(self, images, weights=None, **arrays) -> None:
        """Append ``len(images)`` frames; ``arrays`` holds one sequence per field, ``weights`` default 1."""
        n = len(images)
        if set(arrays) != set(self.fields):
            raise ValueError(f"FrameStore.add: fields {sorted(arrays)}, expected {sorted(self.fields)}")
        w = np.ones(n) if weights is None else np.asarray(weights, np.float64).reshape(-1)
        if len(w) != n:
            raise ValueError(f"FrameStore.add: {n} frames but {len(w)} weights")
        cols = {}
        for name, f in self.fields.items():
            a = np.asarray(arrays[name], f.dtype).reshape((-1, *f.shape))
            if len(a) != n:
                raise ValueError(f"FrameStore.add: {n} frames but {len(a)} values of {name!r}")
            cols[name] = a
        for b in images:
            self.images.append(zlib.compress(np.ascontiguousarray(b, np.uint8).tobytes(), 3))
        for name, a in cols.items():
            self.arrays[name].extend(a)
        self.weights.extend(float(v) for v in w)

    def sampler(self, rng: np.random.Generator) -> Callable[[int], np.ndarray]:
        """Indices drawn with probability ∝ weight (uniform when all weights are equal)."""
        cw = np.cumsum(np.asarray(self.weights, np.float64))
        total = float(cw[-1])
        return lambda k: np.minimum(np.searchsorted(cw, rng.random(k) * total, side="right"), len(cw) - 1)

    def trim(self, max_frames: int) -> None:
        """Drop the oldest frames beyond ``max_frames``."""
        extra = len(self) - int(max_frames)
        if extra > 0:
            self.images = self.images[extra:]
            self.weights = self.weights[extra:]
            self.arrays = {name: v[extra:] for name, v in self.arrays.items()}

    def image(self, i: int) -> np.ndarray:
        return np.frombuffer(zlib.decompress(self.images[i]), np.uint8).reshape(self.image_shape)

    def column(self, name: str) -> np.ndarray:
        """All frames' values of field ``name``, stacked."""
        f = self.fields[name]
        return np.asarray(self.arrays[name], f.dtype).reshape((-1, *f.shape))

    def batch(self, idx: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """The images (N, *image_shape) and each field's values of the frames ``idx``."""
        images = np.stack([self.image(i) for i in idx])
        return images, {name: np.stack([self.arrays[name][i] for i in idx]).astype(f.dtype, copy=False)
                        for name, f in self.fields.items()}

    def save(self, path: str | Path) -> None:
        """Write the store (``np.savez`` to a temporary file, then renamed)."""
        lens = np.array([len(b) for b in self.images], np.int64)
        blob = np.frombuffer(b"".join(self.images), np.uint8) if self.images else np.zeros(0, np.uint8)
        tmp = Path(str(path) + ".tmp.npz")
        np.savez(tmp, blob=blob, lens=lens, weights=np.asarray(self.weights, np.float32),
                 bev_shape=np.asarray(self.image_shape), **{name: self.column(name) for name in self.fields})
        tmp.replace(path)

    @classmethod
    def load(cls, path: str | Path, fields: Mapping[str, Field] = TEACHER_FIELDS) -> "FrameStore":
        """A store written by :meth:`save` (files without ``weights`` load with weight 1)."""
        z = np.load(path)
        fs = cls(tuple(int(v) for v in z["bev_shape"]), fields)
        blob, lens = z["blob"].tobytes(), z["lens"]
        off = np.concatenate([[0], np.cumsum(lens)])
        fs.images = [blob[off[i] : off[i + 1]] for i in range(len(lens))]
        for name, f in fs.fields.items():
            if name not in z:
                raise ValueError(f"{path}: no field {name!r} (it holds {sorted(z.files)})")
            fs.arrays[name] = list(np.asarray(z[name], f.dtype).reshape((-1, *f.shape)))
        fs.weights = [float(w) for w in z["weights"]] if "weights" in z else [1.0] * len(fs.images)
        return fs
