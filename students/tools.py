"""``thinktwice student curves`` and ``ship``: a run's learning curves, and a checkpoint into the package.

``ship`` copies ``RUN/best.pt`` (or ``--checkpoint``) to ``students/checkpoints/<model>.pt`` and writes
``<model>.provenance.json``: the data index hash, the config, the sessions' commands and commits, the
training wall time, the per-epoch metrics and the leaderboard results of each ``--eval`` folder, which
must have scored these very bytes (the teacher's rule, :func:`teacher.tools.ship.suite_result`).
"""

from __future__ import annotations

import csv
import json
import time
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from students.config import PACKAGED_DIR
from students.train import RunFolder
from teacher.tools.ship import scored_results
from tt_envs.fileio import atomic_write_bytes, sha256_file
from tt_envs.provenance import session_machines

__all__ = ["curves", "ship", "MAX_SHIPPED_BYTES"]

MAX_SHIPPED_BYTES = 50 * 1024 * 1024


def _rows(p: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(p.open())) if p.is_file() else []


def _empty(ax, why: str) -> None:
    """Say on an empty panel why it is empty (a plot with one point draws no line)."""
    ax.text(0.5, 0.5, why, ha="center", va="center", transform=ax.transAxes, color="0.4")


def curves(run: str | Path, out: str | Path | None = None) -> Path:
    """Train loss per logged step, train / val loss per epoch (and closed-loop DS) to a PNG: ``out``,
    by default ``RUN/curves.png`` (a run's outputs stay in its folder)."""
    rf = RunFolder(run)
    log, met = _rows(rf.log), _rows(rf.metrics)
    if not log and not met:
        raise FileNotFoundError(f"{rf.root}: no train_log.csv or metrics.csv (not a student run folder?)")
    has_cl = any(r.get("closed_loop_ds") for r in met)
    fig, axes = plt.subplots(1, 3 if has_cl else 2, figsize=(15 if has_cl else 10, 4))
    ax = axes[0]
    if log:
        ax.plot([int(r["step"]) for r in log], [float(r["loss"]) for r in log], lw=0.8, marker="." if len(log) < 20 else None,
                label="train (logged steps)")
        ax.set_yscale("log"), ax.legend()
    if len(log) < 2:
        _empty(ax, f"{len(log)} logged step{'' if len(log) == 1 else 's'} (a row every train.log_every_steps)")
    ax.set_xlabel("step"), ax.set_ylabel("loss")
    ax = axes[1]
    ep = [int(r["epoch"]) for r in met]
    for key in ("train_loss", "val_loss", "val_action", "val_waypoint"):
        if met and key in met[0]:
            ax.plot(ep, [float(r[key]) for r in met], marker="o", label=key)
    if met:
        ax.set_yscale("log"), ax.legend()
    else:
        _empty(ax, "no finished epoch yet")
    ax.set_xlabel("epoch")
    if has_cl:
        pts = [(int(r["epoch"]), float(r["closed_loop_ds"])) for r in met if r.get("closed_loop_ds")]
        axes[2].plot(*zip(*pts), marker="o")
        axes[2].set_xlabel("epoch"), axes[2].set_ylabel("closed-loop DS")
    fig.suptitle(str(rf.root))
    fig.tight_layout()
    out = Path(out) if out is not None else rf.root / "curves.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def ship(run: str | Path, evals: list[str | Path], *, checkpoint: str | Path | None = None, dest: str | Path | None = None,
         note: str = "") -> dict[str, Any]:
    rf = RunFolder(run)
    if not rf.config.is_file():
        raise FileNotFoundError(f"{rf.root}: no config.json (not a student run folder)")
    doc = json.loads(rf.config.read_text())
    name = doc["model"]
    src = Path(checkpoint) if checkpoint else rf.best
    if not src.is_file():
        raise FileNotFoundError(f"checkpoint: {src} does not exist")
    size = src.stat().st_size
    if size > MAX_SHIPPED_BYTES:
        raise ValueError(f"checkpoint: {src} is {size / 2**20:.1f} MiB, over the {MAX_SHIPPED_BYTES / 2**20:.0f} MiB limit")
    dest = Path(dest) if dest else PACKAGED_DIR / f"{name}.pt"
    digest = sha256_file(src)
    if not evals and name != "perception":
        raise ValueError(f"--eval: a driving student ({name}) ships with the leaderboard folder(s) that scored it")
    # the perception backbone does not drive: its evidence is the val semantic / depth rows in metrics
    results = scored_results(evals, name, src, digest, dest) if evals else []
    sessions = json.loads(rf.sessions.read_text())["sessions"] if rf.sessions.is_file() else []
    state_wall = sum(float(s.get("wall_s") or 0.0) for s in sessions)
    prov = {
        "checkpoint": dest.name, "sha256": digest, "bytes": size, "shipped": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
        "model": name, "source": {"run": str(rf.root), "checkpoint": str(src)},
        "data": {"folder": doc.get("data"), "index_sha256": doc.get("data_index_sha256"),
                 "train_frames": doc.get("train_frames"), "val_frames": doc.get("val_frames")},
        "training": {"commands": [s.get("command") for s in sessions], "commits": [s.get("commit") for s in sessions],
                     "seed": doc["config"]["train"]["seed"], "wall_time_s": round(state_wall, 1),
                     "machines": session_machines(sessions), "metrics": _rows(rf.metrics)},
        "evaluation": results, "config": doc["config"], "note": note,
    }
    atomic_write_bytes(dest, src.read_bytes())
    atomic_write_bytes(dest.with_name(dest.stem + ".provenance.json"), json.dumps(prov, indent=1).encode())
    return prov
