"""``thinktwice data ablate DATA``: what the teacher's hard brakes answer, one group of BEV channels at a time.

A collection stores the teacher's BEV and 6-d state of every frame, so its decisions can be re-asked
offline with parts of its input removed. For each group of Roach's channels (:data:`BEV_GROUPS`:
road, route, lane markings, and the vehicles, pedestrians and lights / stop signs at every history
slot, plus the three hazard groups together) the group is zeroed on

* the hard brakes (moving at ≥ ``min_speed`` m/s, acc label Beta mean below ``-brake_acc``:
  :func:`tt_data.dataset.brake_mask`, the frames ``student decisions`` scores): the share the teacher
  no longer brakes hard for (``released``);
* go frames (:func:`tt_data.dataset.go_mask`, a seeded draw): the share it now brakes hard for
  (``turned``), the ablation's own artefact: an input the teacher never saw without that group.

Removing the hazards releases nearly every brake a hazard causes; a brake that survives it answers the
road's layout. ``none`` (nothing zeroed) measures the labels the teacher does not give itself: the
emergency-brake frames, whose label is the brake the privileged check applied. On a DAgger collection
with Roach's critical frames (:func:`tt_data.dataset.critical_items`) the same shares are given for its
teacher-driven and learner-critical frames apart.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from tt_data.dataset import DemoDataset, brake_mask, critical_items, go_mask
from tt_data.teacher_io import DEFAULT_CHECKPOINT, TeacherIO, load
from tt_envs.sensors.bev import BevConfig

__all__ = ["BEV_GROUPS", "ablate", "format_ablation"]


def _groups(cfg: BevConfig) -> dict[str, list[int]]:
    k = cfg.num_slots
    slots = lambda first: list(range(first, first + k))  # noqa: E731
    veh, ped, tl = slots(cfg.channel_vehicles), slots(cfg.channel_pedestrians), slots(cfg.channel_lights)
    return {"none": [], "road": [0], "route": [1], "lanes": [2], "route+lanes": [1, 2], "vehicles": veh,
            "pedestrians": ped, "lights+stops": tl, "hazards": veh + ped + tl}


#: channel groups of the default 15-channel BEV (tt_envs.sensors.bev's layout)
BEV_GROUPS: dict[str, list[int]] = _groups(BevConfig())


def _acc_mean(teacher: TeacherIO, bev: np.ndarray, state: np.ndarray) -> np.ndarray:
    a, b = teacher.betas(bev, state)
    return 2.0 * a[:, 0] / (a[:, 0] + b[:, 0]) - 1.0


def _read_bev(ds: DemoDataset, items: np.ndarray) -> np.ndarray:
    return np.stack([ds[int(i)]["bev"].numpy() for i in items])


def ablate(data: str | Path, *, split: str = "all", go_frames: int = 2000, min_speed: float = 1.0, brake_acc: float = 0.3,
           checkpoint: str | Path = DEFAULT_CHECKPOINT, seed: int = 0) -> dict[str, Any]:
    """The shares described in the module docstring; ``go_frames``: how many go frames (drawn with ``seed``;
    0: all). Returns ``{"hard": {...}, "go": {...}}`` (and ``teacher_driven`` / ``learner_critical``
    entries on a DAgger collection), each ``{"n": frames, group: share}``."""
    if go_frames < 0:
        raise ValueError(f"go_frames: {go_frames} must be >= 0")
    ds = DemoDataset(data, split, fields=("bev",), future_fields=())  # type: ignore[arg-type]
    hard = np.flatnonzero(brake_mask(ds, min_speed, brake_acc))
    go = np.flatnonzero(go_mask(ds, min_speed))
    if go_frames and len(go) > go_frames:
        go = np.sort(np.random.default_rng(seed).choice(go, go_frames, replace=False))
    if not len(hard) or not len(go):
        raise ValueError(f"{data}: {len(hard)} hard-brake and {len(go)} go frames in split {split!r} at min_speed={min_speed}, "
                         f"brake_acc={brake_acc} (need both)")
    teacher = load(checkpoint)
    if teacher.bev_shape[0] != BevConfig().num_channels:
        raise ValueError(f"checkpoint: a {teacher.bev_shape[0]}-channel BEV; the groups are the default {BevConfig().num_channels}-channel layout's")
    crit = critical_items(ds)
    out: dict[str, Any] = {"data": str(data), "split": split, "checkpoint": str(checkpoint), "min_speed": min_speed,
                           "brake_acc": brake_acc, "groups": BEV_GROUPS}
    for kind, items in (("hard", hard), ("go", go)):
        bev, state = _read_bev(ds, items), ds.column("teacher_state")[items]
        shares: dict[str, np.ndarray] = {}
        for name, channels in BEV_GROUPS.items():
            b = bev.copy()
            b[:, channels] = 0
            m = _acc_mean(teacher, b, state)
            shares[name] = m >= -brake_acc if kind == "hard" else m < -brake_acc
        parts = {kind: np.ones(len(items), bool)}
        if crit.any():
            parts |= {f"{kind}_teacher_driven": ~crit[items], f"{kind}_learner_critical": crit[items]}
        for key, sel in parts.items():
            if sel.any():
                out[key] = {"n": int(sel.sum()), **{g: round(float(v[sel].mean()), 4) for g, v in shares.items()}}
    return out


def format_ablation(doc: dict[str, Any]) -> str:
    """One row per group, one column per frame set (hard brakes: released; go frames: turned into a brake)."""
    cols = [k for k in doc if k.startswith(("hard", "go")) and isinstance(doc[k], dict)]
    head = "zeroed".ljust(14) + "".join(f"{c} ({doc[c]['n']})".rjust(28) for c in cols)
    rows = [head] + [g.ljust(14) + "".join(f"{doc[c][g]:.3f}".rjust(28) for c in cols) for g in BEV_GROUPS]
    return "\n".join(rows + ["hard: share no longer a hard brake; go: share turned into one"])
