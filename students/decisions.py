"""``thinktwice student decisions``: the two rare go / stop decisions, each a failure that no val loss shows.

* **restart** (the one that stalled TCP): on the frames of a split where the ego stands (speed below
  ``train.restart_speed``), split by what the teacher's acc label says (Beta mean above 0: go), the
  share where the student agrees;
* **brake in motion** (the one behind the collisions where the teacher braked and the student did
  not): on the frames where the ego moves (speed at least ``brake_speed``, 1 m/s), the share of the
  teacher's hard brakes (acc label Beta mean below ``-brake_acc``, −0.3; :func:`tt_data.dataset.brake_mask`)
  where the student brakes, and of the teacher's go frames (mean above 0) where it brakes anyway, and
  the head's AUC between the two (threshold-free: a sampling change that only moves the head's
  threshold leaves it where it was).

Each for the branch that decides it in closed loop:

* ``head``: the control head's Beta-mode acceleration (go: positive; brake: negative);
* ``waypoints``: the waypoint PID's rule (:func:`students.common.pid_brakes`: desired speed = mean
  waypoint spacing × 2 below ``brake_speed``, or the speed above it by ``brake_ratio``).

A student that says stop at most of the teacher's restarts stalls in closed loop, and one that drives on
through most of its hard brakes collides, whatever its val loss; this separates those failures from the
others without a closed-loop run. Any student whose forward gives ``alpha`` / ``beta`` and ``waypoints``
works (its registry entry's frames and forward are used).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from students.checkpoint import load_model
from students.common import beta_mode, pid_brakes, waypoint_speed
from students.config import TCPControlConfig
from students.data import restart_mask
from students.registry import student
from tt_data.dataset import brake_mask, go_mask

__all__ = ["decision_report", "format_decision_report", "spread", "pair_auc"]


def spread(idx: np.ndarray, frames: int | None) -> np.ndarray:
    """At most ``frames`` of ``idx``, spread evenly over it (None: all)."""
    if frames is not None and len(idx) > frames:
        return idx[np.unique(np.linspace(0, len(idx) - 1, frames).round().astype(int))]
    return idx


def _share(x: np.ndarray, m: np.ndarray | None = None) -> float | None:
    """The share of True in ``x`` (over ``m`` when given); None over no frames."""
    x = x if m is None else x[m]
    return round(float(x.mean()), 4) if len(x) else None


def _auc(brakes: np.ndarray, goes: np.ndarray) -> float | None:
    """P(a hard-brake frame's acc < a go frame's acc), ties half: how well the head tells the two apart
    whatever its threshold (0.5: not at all). A change in the sampling that only moves the threshold
    trades false brakes for missed ones and leaves this where it was."""
    if not len(brakes) or not len(goes):
        return None
    return round(pair_auc(goes, brakes), 4)


def pair_auc(higher: np.ndarray, lower: np.ndarray) -> float:
    """P(a value of ``higher`` exceeds one of ``lower``), ties half: the AUC of a score meant to be
    higher on the first set (both non-empty)."""
    d = higher[:, None] - lower[None, :]
    return float((d > 0).mean() + 0.5 * (d == 0).mean())


def decision_report(checkpoint: str | Path, data: str | Path, *, split: str = "val", batch_size: int = 32,
                    frames: int | None = None, brake_speed: float = 1.0, brake_acc: float = 0.3) -> dict[str, Any]:
    """The shares of the module doc over ``split`` (the checkpoint's own split; ``frames``: at most this
    many frames of each of the three kinds (standing, teacher brakes moving, teacher goes moving),
    spread evenly). Standstill is the checkpoint's ``train.restart_speed``, the PID its ``control``'s
    (ThinkTwice: ``control.pid``)."""
    name, cfg, net, _ = load_model(checkpoint)
    spec = student(name)
    train_set, val_set, _ = spec.frames_for(cfg, data)
    ds = {"train": train_set, "val": val_set}.get(split)
    if ds is None:
        raise ValueError(f"--split: expected train or val, got {split!r}")
    t = cfg.train
    control = getattr(cfg, "control", None)
    pid = getattr(control, "pid", control) or TCPControlConfig()  # ThinkTwice's control holds TCP's PID
    speed = ds.base.column("speed")
    standing = spread(np.flatnonzero(speed < t.restart_speed), frames)
    if len(standing) == 0:
        raise ValueError(f"data: split {split!r} of {data} has no standing frames")
    hard = spread(np.flatnonzero(brake_mask(ds.base, brake_speed, brake_acc)), frames)
    going = spread(np.flatnonzero(go_mask(ds.base, brake_speed)), frames)
    idx = np.concatenate([standing, hard, going])
    forward = spec.forward_fn()
    acc, desired = [], []
    net.eval()
    with torch.inference_mode():
        for s in range(0, len(idx), batch_size):
            batch = torch.utils.data.default_collate([ds[int(i)] for i in idx[s : s + batch_size]])
            out = forward(net, batch)
            acc.append(beta_mode(out["alpha"][:, 0], out["beta"][:, 0]).double().numpy() * 2.0 - 1.0)
            desired.append(waypoint_speed(out["waypoints"].double().numpy()))
    acc_all, des_all = np.concatenate(acc), np.concatenate(desired)
    head_brake = acc_all < 0.0
    wp_brake = pid_brakes(des_all, speed[idx], pid)
    n_s, n_h = len(standing), len(hard)
    st, hd, go = slice(0, n_s), slice(n_s, n_s + n_h), slice(n_s + n_h, len(idx))
    # restart: "go" is the PID not braking at standstill (speed 0: only the desired-speed clause)
    teacher_go = restart_mask(ds.base, t.restart_speed)[standing]
    h_go, w_go = ~head_brake[st], des_all[st] >= pid.brake_speed
    return {"checkpoint": str(checkpoint), "split": split,
            "standing_frames": int(n_s), "teacher_go": int(teacher_go.sum()),
            "head_go_when_teacher_go": _share(h_go, teacher_go), "head_stop_when_teacher_stop": _share(~h_go, ~teacher_go),
            "waypoints_go_when_teacher_go": _share(w_go, teacher_go), "waypoints_stop_when_teacher_stop": _share(~w_go, ~teacher_go),
            "both_go_when_teacher_go": _share(h_go & w_go, teacher_go),
            "teacher_brakes_moving": int(n_h), "teacher_goes_moving": int(len(idx) - n_s - n_h),
            "head_brakes_when_teacher_brakes": _share(head_brake[hd]),
            "waypoints_brake_when_teacher_brakes": _share(wp_brake[hd]),
            "either_brakes_when_teacher_brakes": _share(head_brake[hd] | wp_brake[hd]),
            "head_brakes_when_teacher_goes": _share(head_brake[go]),
            "head_brake_auc": _auc(acc_all[hd], acc_all[go]),
            "waypoints_brake_when_teacher_goes": _share(wp_brake[go])}


def format_decision_report(r: dict[str, Any]) -> str:
    rows = [("restart: standing frames", r["standing_frames"]), ("teacher says go", r["teacher_go"]),
            ("head goes when the teacher goes", r["head_go_when_teacher_go"]),
            ("head stays when the teacher stays", r["head_stop_when_teacher_stop"]),
            ("waypoints go when the teacher goes", r["waypoints_go_when_teacher_go"]),
            ("waypoints stay when the teacher stays", r["waypoints_stop_when_teacher_stop"]),
            ("both go when the teacher goes", r["both_go_when_teacher_go"]),
            ("brake in motion: teacher brakes hard", r["teacher_brakes_moving"]),
            ("head brakes when the teacher brakes", r["head_brakes_when_teacher_brakes"]),
            ("waypoints brake when the teacher brakes", r["waypoints_brake_when_teacher_brakes"]),
            ("either brakes when the teacher brakes", r["either_brakes_when_teacher_brakes"]),
            ("teacher goes (moving)", r["teacher_goes_moving"]),
            ("head brakes when the teacher goes", r["head_brakes_when_teacher_goes"]),
            ("head tells brake from go (AUC)", r["head_brake_auc"]),
            ("waypoints brake when the teacher goes", r["waypoints_brake_when_teacher_goes"])]
    return "\n".join(f"{k:<42} {v}" for k, v in rows)
