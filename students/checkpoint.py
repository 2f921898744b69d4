"""A student's model file: its config and weights, the one thing an agent loads.

``save_model`` writes ``{"format", "model", "config", "state_dict", "meta"}`` with ``torch.save``
(atomically); ``load_model`` rebuilds the network in eval mode from the stored config alone, so a
checkpoint outlives changes of the defaults. The training state (optimizer, schedule, RNG, position in
the data) lives in a separate file of the run folder (:mod:`students.train`).
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import torch

from students.config import PACKAGED_DIR, ConfigModel
from students.registry import student
from tt_envs.fileio import atomic_write_bytes

__all__ = ["FORMAT", "PACKAGED_DIR", "save_model", "load_model", "build_model", "load_backbone"]

FORMAT = "thinktwice-student/1"


def build_model(name: str, cfg: ConfigModel) -> torch.nn.Module:
    return student(name).build(cfg)


def save_model(path: str | Path, name: str, cfg: ConfigModel, model: torch.nn.Module, meta: dict | None = None) -> Path:
    m = getattr(model, "module", model)  # a DDP wrapper
    buf = io.BytesIO()
    torch.save({"format": FORMAT, "model": name, "config": cfg.as_dict(), "state_dict": m.state_dict(), "meta": meta or {}}, buf)
    p = Path(path)
    atomic_write_bytes(p, buf.getvalue())
    return p


def load_model(path: str | Path, expect: str | None = None, device: str = "cpu") -> tuple[str, ConfigModel, torch.nn.Module, dict[str, Any]]:
    """(model name, config, network in eval mode, meta) of a student file; clear errors for a missing
    file, a file that is not a student checkpoint, or one of another model than ``expect``."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"checkpoint: {p} does not exist")
    try:
        d = torch.load(p, map_location=device, weights_only=True)
    except Exception as e:  # noqa: BLE001 - corrupt / not a torch file
        raise ValueError(f"checkpoint: {p} is not a readable student checkpoint ({type(e).__name__}: {e})") from e
    if not isinstance(d, dict) or d.get("format") != FORMAT:
        raise ValueError(f"checkpoint: {p} is not a student checkpoint (format {d.get('format') if isinstance(d, dict) else None!r}, expected {FORMAT!r})")
    name = d["model"]
    if expect is not None and name != expect:
        raise ValueError(f"checkpoint: {p} holds a {name!r} model, not {expect!r}")
    cfg = student(name).config.from_dict(d["config"])
    net = build_model(name, cfg)
    net.load_state_dict(d["state_dict"])
    net.to(device).eval()
    return name, cfg, net, d.get("meta", {})


def load_backbone(net: torch.nn.Module, path: str | Path) -> int:
    """``net.backbone`` ← the backbone of the student checkpoint at ``path`` (``train.backbone_from``: a
    ``perception`` pretraining run's); returns the number of tensors. Every tensor's name and shape
    must match (the error names the first that does not)."""
    _, _, src, _ = load_model(path)
    mine, theirs = getattr(net, "backbone", None), getattr(src, "backbone", None)
    if mine is None or theirs is None:
        who = type(net).__name__ if mine is None else f"{path}'s {type(src).__name__}"
        raise ValueError(f"train.backbone_from: {who} has no backbone module")
    sd, own = theirs.state_dict(), mine.state_dict()
    bad = [k for k in own if k not in sd or tuple(sd[k].shape) != tuple(own[k].shape)]
    if bad or set(sd) - set(own):
        k = bad[0] if bad else sorted(set(sd) - set(own))[0]
        raise ValueError(f"train.backbone_from: {path}'s backbone differs from this model's at {k!r} "
                         f"({tuple(sd[k].shape) if k in sd else 'absent'} there, {tuple(own[k].shape) if k in own else 'absent'} here)")
    mine.load_state_dict(sd)
    return len(sd)
