"""``train.teacher_init``: a student's layers that have a counterpart in the teacher start from its weights.

Released TCP (``TCP/train.py``, ``_load_weight``) copies Roach's value head and Beta heads into the
student before training: the student learns to produce a 256-d feature the teacher's own heads can read,
instead of learning those heads from the action KL alone. A model lists its counterparts with
``teacher_counterparts() -> list[Counterpart]``.

The students regress the teacher's feature (ThinkTwice: and maps) divided by its RMS
(``loss.feature_norm: rms``), so a loaded layer's weight is rescaled by the scales of its input and
output (:class:`Counterpart`): ``(W s)(f / s) = W f``, and the loaded heads give exactly the teacher's
outputs once the student's feature equals the scaled teacher's (tested).

Modes (``train.teacher_init``): ``off``; ``trained`` (loaded, then trained as any layer); ``frozen``
(never updated); ``warmup`` (frozen for ``train.teacher_init_warmup_steps`` optimizer steps, then
trained). Freezing drops the gradients of those parameters after the backward pass (so AdamW skips them:
no moment, no weight decay), which also works under DDP, where ``requires_grad`` cannot change mid-run.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import torch
from torch import nn

from teacher.checkpoint import PACKAGED_CHECKPOINT, policy_state

__all__ = ["TEACHER_INIT_MODES", "Counterpart", "teacher_checkpoint_for", "load_teacher_layers", "teacher_parameters", "frozen_now"]

TEACHER_INIT_MODES = ("off", "trained", "frozen", "warmup")


@dataclass(frozen=True)
class Counterpart:
    """A student layer (``Linear`` or ``Conv2d``) that starts as the teacher's ``teacher`` layer.

    ``rows`` / ``cols`` take a block of the teacher's weight (output rows: the α or β half of its Beta
    layer; input columns: the conv part of its fc, whose other columns read the state the student does
    not have). ``scale_in`` / ``scale_out`` name the training targets the layer's input and output are
    divided by (``feature_scale`` facts); the weight is multiplied by ``s_in / s_out`` and the bias divided
    by ``s_out``, so with ReLUs between (positive scaling commutes with them) a stack of loaded layers
    gives the teacher's outputs in the student's scaled units."""

    student: str
    teacher: str
    rows: tuple[int | None, int | None] | None = None
    cols: tuple[int | None, int | None] | None = None
    scale_in: str | None = None
    scale_out: str | None = None


def teacher_checkpoint_for(data: str | Path, explicit: str | None) -> Path:
    """The teacher whose layers a student starts from: ``explicit``, else the one that labelled the
    collection (its index's ``config.checkpoint``; a combined collection's, ``data combine``, from its
    ``sources``, which must agree), else the shipped ``roach.zip``: the student must start from the
    network whose features and Betas it is trained on."""
    if explicit:
        return Path(explicit)
    index = Path(data) / "index.json"
    if not index.is_file():
        return PACKAGED_CHECKPOINT
    doc = json.loads(index.read_text())
    configs = [doc.get("config")] if doc.get("config") is not None else [s.get("config") or {} for s in doc.get("sources") or []]
    found = {str((c or {}).get("checkpoint") or PACKAGED_CHECKPOINT) for c in configs}
    if len(found) > 1:
        raise ValueError(f"train.teacher_checkpoint: {data} combines collections labelled by different teachers "
                         f"({', '.join(sorted(found))}); name the one to start from")
    return Path(found.pop()) if found else PACKAGED_CHECKPOINT


def _counterparts(net: nn.Module) -> list[Counterpart]:
    fn = getattr(net, "teacher_counterparts", None)
    if fn is None:
        raise ValueError(f"train.teacher_init: the {type(net).__name__} student defines no teacher counterparts (teacher_counterparts)")
    return list(fn())


def _block(t: torch.Tensor, rows, cols) -> torch.Tensor:
    if rows is not None:
        t = t[slice(*rows)]
    if cols is not None and t.dim() > 1:
        t = t[:, slice(*cols)]
    return t


def load_teacher_layers(net: nn.Module, teacher_path: str | Path, scales: dict[str, float] | None = None) -> list[str]:
    """Copy the teacher's weights into ``net``'s counterpart layers (in place); returns the parameter
    names loaded. ``scales``: what each training target was divided by (missing: 1). Shapes must match
    exactly (the error names the layer)."""
    path = Path(teacher_path)
    if not path.is_file():
        raise FileNotFoundError(f"train.teacher_checkpoint: {path} does not exist")
    dist = getattr(net, "dist", None)
    if dist is not None and getattr(dist, "kind", "softplus") != "softplus":
        raise ValueError("train.teacher_init: the teacher's Beta layer is a softplus head; set model.beta_head=softplus")
    scales = dict(scales or {})
    state = policy_state(path)
    modules = dict(net.named_modules())
    loaded: list[str] = []
    with torch.no_grad():
        for c in _counterparts(net):
            mod = modules.get(c.student)
            if not isinstance(mod, (nn.Linear, nn.Conv2d)):
                raise ValueError(f"teacher_counterparts: {c.student!r} is not a Linear or Conv2d layer of {type(net).__name__}")
            s_in = float(scales.get(c.scale_in, 1.0)) if c.scale_in else 1.0
            s_out = float(scales.get(c.scale_out, 1.0)) if c.scale_out else 1.0
            for leaf in ("weight", "bias"):
                key = f"{c.teacher}.{leaf}"
                if key not in state:
                    raise ValueError(f"train.teacher_init: {path} has no {key!r} (not a Roach-like teacher?)")
                src = _block(state[key], c.rows, c.cols if leaf == "weight" else None).to(mod.weight.dtype)
                dst = getattr(mod, leaf)
                if tuple(src.shape) != tuple(dst.shape):
                    raise ValueError(f"train.teacher_init: {c.student}.{leaf} is {tuple(dst.shape)}, the teacher's {key} block "
                                     f"{tuple(src.shape)}")
                dst.copy_(src * (s_in / s_out) if leaf == "weight" else src / s_out)
                loaded.append(f"{c.student}.{leaf}")
    return loaded


def teacher_parameters(net: nn.Module) -> list[nn.Parameter]:
    """The parameters :func:`load_teacher_layers` writes (what ``frozen`` / ``warmup`` hold still)."""
    modules = dict(net.named_modules())
    return [p for c in _counterparts(net) for p in modules[c.student].parameters(recurse=False)]


def frozen_now(mode: str, step: int, warmup_steps: int) -> bool:
    """Whether the teacher's layers are held still before optimizer step ``step`` (0-based)."""
    if mode not in TEACHER_INIT_MODES:
        raise ValueError(f"train.teacher_init: unknown {mode!r}; known: {', '.join(TEACHER_INIT_MODES)}")
    return mode == "frozen" or (mode == "warmup" and step < warmup_steps)
