"""``thinktwice student restarts``: the go / stay decision at standstill, the one that stalled TCP.

On the frames of a split where the ego stands (speed below ``restart_speed``), split by what the
teacher's acc label says (Beta mean above 0: go), the share where the student agrees, for each branch
that decides it in closed loop:

* ``head``: the control head's Beta-mode acceleration is positive;
* ``waypoints``: the waypoint PID would not brake (desired speed = mean waypoint spacing × 2 at least
  ``brake_speed``, TCP's rule; :class:`students.common.WaypointPID`).

A student that says stop at most of the teacher's restarts stalls in closed loop whatever its val loss;
this separates that failure from the others without a closed-loop run. Any student whose forward gives
``alpha`` / ``beta`` (now) and ``waypoints`` works (its registry entry's frames and forward are used).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from students.checkpoint import load_model
from students.common import beta_mode
from students.registry import student

__all__ = ["restart_report", "format_restart_report"]


def restart_report(checkpoint: str | Path, data: str | Path, *, split: str = "val", restart_speed: float = 0.5,
                   brake_speed: float | None = None, batch_size: int = 32, frames: int | None = None) -> dict[str, Any]:
    """The shares of the module doc over the standing frames of ``split`` (the checkpoint's own split;
    ``frames``: at most this many standing frames, spread evenly)."""
    name, cfg, net, _ = load_model(checkpoint)
    spec = student(name)
    train_set, val_set, _ = spec.frames_for(cfg, data)
    ds = {"train": train_set, "val": val_set}.get(split)
    if ds is None:
        raise ValueError(f"--split: expected train or val, got {split!r}")
    brake = float(brake_speed if brake_speed is not None else getattr(getattr(cfg, "control", None), "brake_speed", 0.4))
    a, b = ds.base.column("label_alpha"), ds.base.column("label_beta")
    standing = np.flatnonzero(ds.base.column("speed") < restart_speed)
    if frames is not None and len(standing) > frames:
        standing = standing[np.unique(np.linspace(0, len(standing) - 1, frames).round().astype(int))]
    if len(standing) == 0:
        raise ValueError(f"data: split {split!r} of {data} has no standing frames")
    teacher_go = a[standing, 0] > b[standing, 0]
    forward = spec.forward_fn()
    head_go, wp_go = [], []
    net.eval()
    with torch.inference_mode():
        for s in range(0, len(standing), batch_size):
            batch = torch.utils.data.default_collate([ds[int(i)] for i in standing[s : s + batch_size]])
            out = forward(net, batch)
            head_go.append((beta_mode(out["alpha"][:, 0], out["beta"][:, 0]) > 0.5).numpy())
            wp = out["waypoints"].double().numpy()
            desired = np.linalg.norm(np.diff(wp, axis=1), axis=-1).mean(axis=1) * 2.0
            wp_go.append(desired >= brake)
    h, w = np.concatenate(head_go), np.concatenate(wp_go)
    go, stop = teacher_go, ~teacher_go

    def share(x: np.ndarray, m: np.ndarray) -> float | None:
        return round(float(x[m].mean()), 4) if m.any() else None

    return {"checkpoint": str(checkpoint), "split": split, "standing_frames": int(len(standing)), "teacher_go": int(go.sum()),
            "head_go_when_teacher_go": share(h, go), "head_stop_when_teacher_stop": share(~h, stop),
            "waypoints_go_when_teacher_go": share(w, go), "waypoints_stop_when_teacher_stop": share(~w, stop),
            "both_go_when_teacher_go": share(h & w, go)}


def format_restart_report(r: dict[str, Any]) -> str:
    rows = [("standing frames", r["standing_frames"]), ("teacher says go", r["teacher_go"]),
            ("head goes when the teacher goes", r["head_go_when_teacher_go"]),
            ("head stays when the teacher stays", r["head_stop_when_teacher_stop"]),
            ("waypoints go when the teacher goes", r["waypoints_go_when_teacher_go"]),
            ("waypoints stay when the teacher stays", r["waypoints_stop_when_teacher_stop"]),
            ("both go when the teacher goes", r["both_go_when_teacher_go"])]
    return "\n".join(f"{k:<40} {v}" for k, v in rows)
