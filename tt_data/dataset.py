"""The student-side reader: a ``torch.utils.data.Dataset`` over a collection (imports no agent code).

``DemoDataset(DATA, split="train")`` indexes the *kept* frames of the index's episodes; item ``i`` is a
dict of tensors:

* every ``meas`` field (speed, target_point, command, gnss, imu, pose, control, teacher_* outputs,
  label_alpha / label_beta, waypoints, future_index, ...), see :func:`tt_data.schema.frame_fields`;
* the big fields asked for in ``fields`` (default all): ``rgb`` (4, H, W, 3) uint8, ``depth`` /
  ``semantic`` (4, h, w), ``bev`` (15, S, S) uint8, ``teacher_feature`` (256,), ``teacher_map2..5``
  (float16) and ``lidar`` -> ``lidar_points`` (rays, 4) float32 + ``lidar_count``;
* ``future_valid`` (4,) and ``future_<name>`` (4, ...) for each name in ``future_fields``: the
  teacher outputs of the frames at +0.5 … +2.0 s, read from those frames' rows (never copied; rows
  past the episode end are zeros with ``future_valid`` False);
* ``view_shift`` (2,) (zeros for a collection without recovery views, :data:`tt_data.schema.OPTIONAL_MEAS`)
  and ``future_label_valid`` (4,): ``future_valid`` where neither this frame nor that future frame is a
  recovery view. A shifted frame's future rows are the teacher along the true path, not the path back
  from where the frame stands, and a shifted future row labels a pose the ego never took: the waypoints
  stay labels there (``future_valid``), the future teacher outputs do not;
* with ``history=True``, ``hist_rgb`` / ``hist_lidar_points`` / ``hist_lidar_count`` / ``hist_pose`` /
  ``hist_speed`` of the frame at t − 0.5 s and ``history_valid`` (False on an episode's first frame, which
  then repeats frame t).

The split is by episode (a hash of the file name and ``split_seed``), so no val frame shares an
episode with a train frame. Before any row is read, each chosen episode file is checked against the
sha256 the index recorded, once per process (:mod:`tt_data.integrity`: a mismatch raises
:class:`~tt_data.integrity.IntegrityError` naming the file and both hashes). A file that goes bad
after that check, or a decode error, raises :class:`~tt_data.episode.ShardError` naming the file, the
frame and the field.
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Iterable, Literal, Sequence

import numpy as np
import torch
from torch.utils.data import Dataset

from tt_data.episode import EpisodeFile, ShardError
from tt_data.index import read_index
from tt_data.integrity import check_episodes
from tt_data.schema import FUTURE_STEPS, MAP_LEVELS, OPTIONAL_MEAS, ROACH_CRITICAL_ACC
from tt_envs.controls import executed_acc

__all__ = ["DemoDataset", "split_episodes", "brake_mask", "go_mask", "critical_items", "DEFAULT_FUTURE_FIELDS", "BIG_FIELDS"]

BIG_FIELDS = ("rgb", "depth", "semantic", "lidar", "bev", "teacher_feature", *(f"teacher_map{k}" for k in MAP_LEVELS))
#: Teacher outputs of the next 4 frames (future actions and the future BEV map the Predict module is
#: supervised with, SPEC §9).
DEFAULT_FUTURE_FIELDS = ("teacher_action", "teacher_alpha", "teacher_beta", "teacher_value", "label_alpha", "label_beta",
                         "teacher_feature", "teacher_map2")


def _frac(name: str, seed: int) -> float:
    d = hashlib.sha256(f"{seed}:{name}".encode()).digest()
    return int.from_bytes(d[:8], "little") / 2**64


def split_episodes(files: Sequence[str], val_fraction: float, seed: int = 0) -> tuple[list[str], list[str]]:
    """(train, val) file names: the ``ceil(val_fraction · n)`` files of lowest hash are val (none if 0),
    at most all but one. One file cannot be split: with ``val_fraction > 0`` that is an error."""
    if not 0.0 <= val_fraction < 1.0:
        raise ValueError(f"val_fraction: must be in [0, 1), got {val_fraction}")
    if val_fraction > 0 and len(files) == 1:
        raise ValueError(f"val_fraction: {val_fraction} of 1 episode: a split by episode needs at least 2 "
                         "(collect more, or set train.val_fraction=0 to train without a val split)")
    order = sorted(files, key=lambda f: _frac(f, seed))
    n_val = int(np.ceil(val_fraction * len(order))) if val_fraction > 0 else 0
    if len(order) > 1:
        n_val = min(n_val, len(order) - 1)
    val = set(order[:n_val])
    return [f for f in files if f not in val], [f for f in files if f in val]


class DemoDataset(Dataset):
    """Random access to the kept frames of a collection (see the module docstring)."""

    def __init__(self, root: str | Path, split: Literal["train", "val", "all"] = "train", *, val_fraction: float = 0.1,
                 split_seed: int = 0, fields: Iterable[str] | None = None,
                 future_fields: Iterable[str] = DEFAULT_FUTURE_FIELDS, history: bool = False) -> None:
        self.root = Path(root)
        doc = read_index(self.root)
        if doc is None:
            raise FileNotFoundError(f"{self.root}: no index.json (not a collection folder, or nothing collected yet)")
        files = [e["file"] for e in doc["episodes"]]
        if split == "all":
            chosen = files
        elif split in ("train", "val"):
            chosen = split_episodes(files, val_fraction, split_seed)[0 if split == "train" else 1]
        else:
            raise ValueError(f"split: expected 'train', 'val' or 'all', got {split!r}")
        self.fields = tuple(BIG_FIELDS if fields is None else fields)
        bad = [f for f in self.fields if f not in BIG_FIELDS]
        if bad:
            raise ValueError(f"fields: unknown {bad}; known: {', '.join(BIG_FIELDS)}")
        self.future_fields = tuple(future_fields)
        self.history = bool(history)
        by_name = {e["file"]: e for e in doc["episodes"]}
        check_episodes(self.root, [by_name[f] for f in chosen])
        self.episodes = [EpisodeFile(self.root / f) for f in chosen]
        ep_idx, row_idx = [], []
        for k, ep in enumerate(self.episodes):
            keep = ep.meas["keep"]
            if int(keep.sum()) != int(by_name[ep.path.name]["frames"]):
                raise ShardError(f"{ep.path}: {int(keep.sum())} kept frames, the index says {by_name[ep.path.name]['frames']}")
            rows = np.flatnonzero(keep)
            ep_idx.append(np.full(len(rows), k, np.int32))
            row_idx.append(rows.astype(np.int32))
        self._ep = np.concatenate(ep_idx) if ep_idx else np.zeros(0, np.int32)
        self._row = np.concatenate(row_idx) if row_idx else np.zeros(0, np.int32)
        names = self.episodes[0].meas.dtype.names if self.episodes else ()
        bad = [f for f in self.future_fields if f not in names and f not in BIG_FIELDS]
        if bad and self.episodes:  # no episodes (an empty val split): no fields to check
            raise ValueError(f"future_fields: unknown {bad}")

    def __len__(self) -> int:
        return len(self._row)

    def column(self, name: str) -> np.ndarray:
        """``meas[name]`` of every item, in item order (samplers and statistics; reads no big field)."""
        if not self.episodes:
            return np.zeros(0)
        offsets = np.cumsum([0] + [len(ep.meas) for ep in self.episodes[:-1]])
        cols = [ep.meas[name] if name in ep.meas.dtype.names or name not in OPTIONAL_MEAS
                else np.broadcast_to(OPTIONAL_MEAS[name], (len(ep.meas), *OPTIONAL_MEAS[name].shape)) for ep in self.episodes]
        return np.concatenate(cols)[offsets[self._ep] + self._row]

    def field_rms(self, field: str) -> float:
        """Root mean square of big field ``field`` over every kept frame (float64 sums, so it is exact
        enough to be the same on every run over the same files)."""
        sq, n = 0.0, 0
        for k, ep in enumerate(self.episodes):
            rows = self._row[self._ep == k]
            a = np.asarray(ep.read(field, slice(None)), np.float64)[rows]
            sq += float((a * a).sum())
            n += a.size
        return float(np.sqrt(sq / max(n, 1)))

    def locate(self, i: int) -> tuple[Path, int]:
        """(episode file, row) of item ``i``."""
        return self.episodes[int(self._ep[i])].path, int(self._row[i])

    def __getitem__(self, i: int) -> dict[str, torch.Tensor]:
        if not -len(self) <= i < len(self):
            raise IndexError(f"DemoDataset: index {i} out of range for {len(self)} frames")
        ep = self.episodes[int(self._ep[i])]
        t = int(self._row[i])
        m = ep.meas
        rec = m[t]
        out: dict[str, np.ndarray] = {name: np.asarray(rec[name]) for name in m.dtype.names}
        for name, default in OPTIONAL_MEAS.items():
            out.setdefault(name, default)
        for f in self.fields:
            if f == "lidar":
                out["lidar_points"], n = ep.lidar(t)
                out["lidar_count"] = np.array(n, np.int64)
            else:
                out[f] = ep.read(f, t)
        # futures: rows t+1..t+4 are contiguous in the file; read them as one slice
        fi = rec["future_index"]
        valid = fi >= 0
        out["future_valid"] = valid
        nv = int(valid.sum())  # valid futures are a prefix (the episode ends once)
        label_valid = valid.copy()
        if "view_shift" in m.dtype.names:
            label_valid[:nv] &= ~m["view_shift"][t + 1 : t + 1 + nv].any(-1) & (not rec["view_shift"].any())
        out["future_label_valid"] = label_valid
        for f in self.future_fields:
            if f in m.dtype.names:
                src = m[f][t + 1 : t + 1 + nv]
                dt, shape = m.dtype[f].base, m.dtype[f].shape
            else:
                src = ep.read(f, slice(t + 1, t + 1 + nv)) if nv else None
                ds = ep.dataset(f)
                dt, shape = ds.dtype, ds.shape[1:]
            a = np.zeros((FUTURE_STEPS, *shape), dt)
            if nv:
                a[:nv] = src
            out[f"future_{f}"] = a
        if self.history:
            hv = t > 0
            h = t - 1 if hv else t
            out["history_valid"] = np.array(hv)
            out["hist_pose"] = np.asarray(m["pose"][h])
            out["hist_speed"] = np.asarray(m["speed"][h])
            if "rgb" in self.fields:
                out["hist_rgb"] = ep.read("rgb", h)
            if "lidar" in self.fields:
                out["hist_lidar_points"], n = ep.lidar(h)
                out["hist_lidar_count"] = np.array(n, np.int64)
        return {k: torch.from_numpy(_contiguous(v)) for k, v in out.items()}


def brake_mask(base: DemoDataset, speed_at_least: float, acc_below: float) -> np.ndarray:
    """Items where the ego moves (speed at least ``speed_at_least`` m/s) and the teacher's acc label
    brakes hard (Beta mean in [-1, 1] below ``-acc_below``). About 1 % of a collection (the hazard and red
    light stops), they are the frames that show whether a student brakes before it stands
    (``thinktwice student decisions``, ``thinktwice data ablate``)."""
    if not base.episodes:
        return np.zeros(0, bool)
    a, b = base.column("label_alpha")[:, 0], base.column("label_beta")[:, 0]
    return (base.column("speed") >= speed_at_least) & (2.0 * a / (a + b) - 1.0 < -acc_below)


def go_mask(base: DemoDataset, speed_at_least: float) -> np.ndarray:
    """Items where the ego moves (speed at least ``speed_at_least`` m/s) and the teacher's acc label says
    go (Beta mean above 0): the frames a hard brake (:func:`brake_mask`) is told apart from."""
    if not base.episodes:
        return np.zeros(0, bool)
    a, b = base.column("label_alpha")[:, 0], base.column("label_beta")[:, 0]
    return (base.column("speed") >= speed_at_least) & (a > b)


def critical_items(ds: DemoDataset, threshold: float | None = None) -> np.ndarray:
    """Items the learner drove (Roach's critical frames a DAgger collection keeps, ``CollectConfig.critical_acc``):
    the executed acc (``-brake`` when braking, else throttle) differs from the teacher's by more than ``threshold``
    (default: the collection's ``critical_acc``, else :data:`~tt_data.schema.ROACH_CRITICAL_ACC`), the safety
    driver's emergency brakes excepted. A frame the teacher drove executes its own action, so a collection
    without a learner has none. They are selected for the learner's errors: a measure taken over a DAgger
    collection mixes them with the teacher-driven frames unless it splits them out."""
    if not ds.episodes:
        return np.zeros(0, bool)
    if threshold is None:
        cfg = (read_index(ds.root) or {}).get("config") or {}
        threshold = cfg.get("critical_acc") or ROACH_CRITICAL_ACC
    acc = executed_acc(ds.column("control"))
    return (np.abs(acc - ds.column("teacher_action")[:, 0]) > float(threshold)) & ~ds.column("emergency_brake").astype(bool)


def _contiguous(v) -> np.ndarray:
    a = np.asarray(v)
    return a if a.flags.c_contiguous and a.flags.writeable else a.copy()
