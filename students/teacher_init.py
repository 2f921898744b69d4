"""``train.teacher_init``: a student's layers that have a counterpart in the teacher start from its weights.

Released TCP (``TCP/train.py``, ``_load_weight``) copies Roach's value head and Beta heads into the
student before training: the student learns to produce a 256-d feature the teacher's own heads can read,
instead of learning those heads from the action KL alone. A model lists its counterparts with
``teacher_counterparts()`` -> ``[(student module, teacher parameter prefix, reads the feature), ...]``;
a prefix may end in a row slice (``action_net.linear[:2]``: the α rows of the teacher's Beta layer).

The students regress the teacher's feature divided by ``feature_scale`` (``loss.feature_norm: rms``), so
the weight of every loaded layer that reads the feature is multiplied by that scale: ``(W s)(f / s) = W f``,
and the loaded heads give exactly the teacher's outputs once the student's feature equals the scaled
teacher's (tested).

Modes (``train.teacher_init``): ``off``; ``trained`` (loaded, then trained as any layer); ``frozen``
(never updated); ``warmup`` (frozen for ``train.teacher_init_warmup_steps`` optimizer steps, then
trained). Freezing drops the gradients of those parameters after the backward pass (so AdamW skips them:
no moment, no weight decay), which also works under DDP, where ``requires_grad`` cannot change mid-run.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import torch
from torch import nn

from teacher.checkpoint import PACKAGED_CHECKPOINT, policy_state

__all__ = ["TEACHER_INIT_MODES", "teacher_checkpoint_for", "load_teacher_layers", "teacher_parameters", "frozen_now"]

TEACHER_INIT_MODES = ("off", "trained", "frozen", "warmup")
_SLICE = re.compile(r"^(?P<prefix>[\w.]+?)(\[(?P<lo>\d*):(?P<hi>\d*)\])?$")


def teacher_checkpoint_for(data: str | Path, explicit: str | None) -> Path:
    """The teacher whose layers a student starts from: ``explicit``, else the one that labelled the
    collection (its index's ``config.checkpoint``), else the shipped ``roach.zip``: the student must
    start from the network whose features and Betas it is trained on."""
    if explicit:
        return Path(explicit)
    index = Path(data) / "index.json"
    if index.is_file():
        ck = json.loads(index.read_text()).get("config", {}).get("checkpoint")
        if ck:
            return Path(ck)
    return PACKAGED_CHECKPOINT


def _counterparts(net: nn.Module) -> list[tuple[str, str, bool]]:
    fn = getattr(net, "teacher_counterparts", None)
    if fn is None:
        raise ValueError(f"train.teacher_init: the {type(net).__name__} student defines no teacher counterparts (teacher_counterparts)")
    return list(fn())


def _teacher_tensor(state: dict[str, torch.Tensor], spec: str, leaf: str, where: Path) -> torch.Tensor:
    m = _SLICE.match(spec)
    if m is None:
        raise ValueError(f"teacher_counterparts: bad teacher prefix {spec!r}")
    key = f"{m['prefix']}.{leaf}"
    if key not in state:
        raise ValueError(f"train.teacher_init: {where} has no {key!r} (not a Roach-like teacher?)")
    t = state[key]
    if m.group(3) is not None:
        lo = int(m["lo"]) if m["lo"] else None
        hi = int(m["hi"]) if m["hi"] else None
        t = t[lo:hi]
    return t


def load_teacher_layers(net: nn.Module, teacher_path: str | Path, feature_scale: float = 1.0) -> list[str]:
    """Copy the teacher's weights into ``net``'s counterpart layers (in place); returns the parameter
    names loaded. Shapes must match exactly (the error names the layer)."""
    path = Path(teacher_path)
    if not path.is_file():
        raise FileNotFoundError(f"train.teacher_checkpoint: {path} does not exist")
    dist = getattr(net, "dist", None)
    if dist is not None and getattr(dist, "kind", "softplus") != "softplus":
        raise ValueError("train.teacher_init: the teacher's Beta layer is a softplus head; set model.beta_head=softplus")
    state = policy_state(path)
    modules = dict(net.named_modules())
    loaded: list[str] = []
    with torch.no_grad():
        for mod_name, spec, reads_feature in _counterparts(net):
            mod = modules.get(mod_name)
            if not isinstance(mod, nn.Linear):
                raise ValueError(f"teacher_counterparts: {mod_name!r} is not a Linear layer of {type(net).__name__}")
            for leaf in ("weight", "bias"):
                src = _teacher_tensor(state, spec, leaf, path).to(mod.weight.dtype)
                dst = getattr(mod, leaf)
                if tuple(src.shape) != tuple(dst.shape):
                    raise ValueError(f"train.teacher_init: {mod_name}.{leaf} is {tuple(dst.shape)}, the teacher's {spec}.{leaf} "
                                     f"{tuple(src.shape)}")
                if leaf == "weight" and reads_feature:
                    src = src * float(feature_scale)
                dst.copy_(src)
                loaded.append(f"{mod_name}.{leaf}")
    return loaded


def teacher_parameters(net: nn.Module) -> list[nn.Parameter]:
    """The parameters :func:`load_teacher_layers` writes (what ``frozen`` / ``warmup`` hold still)."""
    modules = dict(net.named_modules())
    return [p for name, _, _ in _counterparts(net) for p in modules[name].parameters(recurse=False)]


def frozen_now(mode: str, step: int, warmup_steps: int) -> bool:
    """Whether the teacher's layers are held still before optimizer step ``step`` (0-based)."""
    if mode not in TEACHER_INIT_MODES:
        raise ValueError(f"train.teacher_init: unknown {mode!r}; known: {', '.join(TEACHER_INIT_MODES)}")
    return mode == "frozen" or (mode == "warmup" and step < warmup_steps)
