"""``thinktwice student layers``: what each of ThinkTwice's decoder layers does to the open-loop error.

The issue's fallback question when the closed-loop gap is missing: does the decoder refine at all, and
where is it lost? For the coarse head (layer 0) and every decoder layer of a checkpoint, on frames of
a collection's split (the run's own val split by default, never town05):

* ``wp_l1`` — waypoint error (m, |Δx| + |Δy|) over the valid waypoints, and ``wp_l1_t1..t4`` per
  horizon (0.5 … 2 s), the same number as training's ``val_wp_l1_layer{i}``;
* ``acc_l1`` / ``steer_l1`` — the control step now: the Beta mode on [−1, 1] against the teacher's;
* ``restart_go`` — on the frames where the ego stands and the teacher says go
  (:func:`students.data.restart_mask`), the share whose predicted acceleration is positive: the
  decision that stalled TCP.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import torch

from students.checkpoint import load_model
from students.data import restart_mask
from students.thinktwice.data import ThinkTwiceFrames
from students.common import beta_mode

__all__ = ["layer_errors", "format_layer_errors"]


def layer_errors(checkpoint: str | Path, data: str | Path, *, split: str = "val", frames: int | None = 480,
                 batch_size: int = 16, restart_speed: float = 0.5) -> list[dict[str, Any]]:
    """One row per layer (0 = the coarse head) of the errors listed in the module doc, over ``frames``
    frames spread evenly over ``split`` (``None``: all of it). The split is the checkpoint's own
    (its ``val_fraction`` and ``split_seed``)."""
    _, cfg, net, _ = load_model(checkpoint, expect="thinktwice")
    net.eval()
    t = cfg.train
    ds = ThinkTwiceFrames(data, split, cfg.model, val_fraction=t.val_fraction, split_seed=t.split_seed)
    n = len(ds)
    if n == 0:
        raise ValueError(f"data: split {split!r} of {data} has no frames")
    idx = np.arange(n) if frames is None or frames >= n else np.unique(np.linspace(0, n - 1, frames).round().astype(int))
    restart = restart_mask(ds.base, restart_speed)[idx]
    wp_err, acc_err, steer_err, acc_pred, valid = [], [], [], [], []
    with torch.inference_mode():
        for s in range(0, len(idx), batch_size):
            b = torch.utils.data.default_collate([ds[int(i)] for i in idx[s : s + batch_size]])
            out = net(b)
            W = out["waypoints_layers"]  # (B, L+1, 4, 2)
            wp_err.append((W - b["waypoints"][:, None].float()).abs().sum(-1))  # (B, L+1, 4)
            valid.append(b["future_valid"].bool())
            pred = beta_mode(out["alpha_layers"][:, :, 0], out["beta_layers"][:, :, 0]) * 2.0 - 1.0  # (B, L+1, 2)
            ref = beta_mode(b["label_alpha"].float(), b["label_beta"].float()) * 2.0 - 1.0  # (B, 2)
            err = (pred - ref[:, None]).abs()
            acc_err.append(err[..., 0])
            steer_err.append(err[..., 1])
            acc_pred.append(pred[..., 0])
    E, V = torch.cat(wp_err), torch.cat(valid)  # (N, L+1, 4), (N, 4)
    A, S, P = torch.cat(acc_err), torch.cat(steer_err), torch.cat(acc_pred)
    r = torch.from_numpy(restart)
    rows = []
    for layer in range(E.shape[1]):
        e = E[:, layer]
        row: dict[str, Any] = {"layer": layer, "frames": int(len(idx)), "wp_l1": float(e[V].mean())}
        for k in range(e.shape[1]):
            row[f"wp_l1_t{k + 1}"] = float(e[:, k][V[:, k]].mean())
        row["acc_l1"], row["steer_l1"] = float(A[:, layer].mean()), float(S[:, layer].mean())
        row["restart_frames"] = int(r.sum())
        row["restart_go"] = float((P[r, layer] > 0).float().mean()) if r.any() else float("nan")
        rows.append(row)
    return rows


def format_layer_errors(rows: list[dict[str, Any]]) -> str:
    """A markdown table of :func:`layer_errors`."""
    keys = [k for k in rows[0] if k not in ("frames", "restart_frames")]
    head = "| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n"
    body = "".join("| " + " | ".join(str(r[k]) if k == "layer" else f"{r[k]:.4f}" for k in keys) + " |\n" for r in rows)
    return f"{rows[0]['frames']} frames, {rows[0]['restart_frames']} of them restarts (layer 0 = the coarse head)\n\n" + head + body
