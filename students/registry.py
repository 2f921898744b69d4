"""The students the framework trains: one :class:`StudentSpec` each, the only place a student is named.

A student is its typed config (with named presets), its network, its frames (the training / val
datasets of a collection), its loss, its forward on a batch and its leaderboard agent. ``students.train``,
``students.checkpoint`` and the CLI reach a student only through :func:`student`, so adding a third one
is one :func:`register` call (its own modules, no edit to the training loop). Entries name their code as
``"module:attribute"`` strings, imported on first use: listing the students imports no network.

Interface of the named attributes:

* ``model``: ``Class(cfg.model) -> nn.Module``;
* ``frames``: ``fn(cfg, data) -> (train_set, val_set, facts)``; the sets are ``torch`` datasets with a
  ``base`` :class:`tt_data.dataset.DemoDataset`, the training set optionally with ``set_epoch(epoch)``
  (called before each epoch: augmentations draw from it); ``facts`` go to the run's ``config.json``
  (``feature_scale``: what the teacher features were divided by, for ``train.teacher_init``);
* ``loss``: ``fn(pred, batch, cfg.loss) -> (total, {term: float})``;
* ``forward``: ``fn(net, batch) -> pred`` (``net`` may be a DDP wrapper: call it, not its module);
* ``agent``: the ``tt_agents`` registry name of its agent (``None`` for a student that does not drive).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

from students.config import (PERCEPTION_PRESETS, TCP_PRESETS, THINKTWICE_PRESETS, ConfigModel, PerceptionConfig, TCPConfig,
                             ThinkTwiceConfig)
from tt_envs.config import deep_update

__all__ = ["StudentSpec", "STUDENTS", "register", "student", "config_for"]


def _load(target: str) -> Any:
    mod, _, attr = target.partition(":")
    obj: Any = importlib.import_module(mod)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


@dataclass(frozen=True)
class StudentSpec:
    name: str
    config: type[ConfigModel]
    presets: Mapping[str, dict] = field(default_factory=dict)
    model: str = ""
    frames: str = ""
    loss: str = ""
    forward: str = ""
    agent: str | None = None

    def build(self, cfg: ConfigModel):
        return _load(self.model)(cfg.model)  # type: ignore[attr-defined]

    def frames_for(self, cfg: ConfigModel, data) -> tuple[Any, Any, dict]:
        return _load(self.frames)(cfg, data)

    def loss_fn(self) -> Callable:
        return _load(self.loss)

    def forward_fn(self) -> Callable:
        return _load(self.forward)


STUDENTS: dict[str, StudentSpec] = {}


def register(spec: StudentSpec) -> StudentSpec:
    """Add a student (an existing name is an error: one entry per student)."""
    if spec.name in STUDENTS:
        raise ValueError(f"register: a student named {spec.name!r} exists already")
    STUDENTS[spec.name] = spec
    return spec


def student(name: str) -> StudentSpec:
    if name not in STUDENTS:
        raise ValueError(f"model: unknown {name!r}; known: {', '.join(STUDENTS)}")
    return STUDENTS[name]


def config_for(model: str, preset: str = "cpu", overrides: dict | None = None) -> ConfigModel:
    """The typed config of ``model`` under ``preset`` plus ``overrides`` (nested dict)."""
    s = student(model)
    if preset not in s.presets:
        raise ValueError(f"preset: {preset!r} is not a preset of {model!r}; known: {', '.join(s.presets)}")
    d = deep_update({}, s.presets[preset])
    if overrides:
        d = deep_update(d, overrides)
    return s.config.from_dict(d)


register(StudentSpec("tcp", TCPConfig, TCP_PRESETS, model="students.tcp.model:TCP", frames="students.data:tcp_frames",
                     loss="students.tcp.loss:tcp_loss", forward="students.tcp.model:forward_batch", agent="tcp"))
register(StudentSpec("thinktwice", ThinkTwiceConfig, THINKTWICE_PRESETS, model="students.thinktwice.model:ThinkTwice",
                     frames="students.thinktwice.data:thinktwice_frames", loss="students.thinktwice.loss:thinktwice_loss",
                     forward="students.thinktwice.model:forward_batch", agent="thinktwice"))
register(StudentSpec("perception", PerceptionConfig, PERCEPTION_PRESETS,
                     model="students.perception:Perception", frames="students.perception:perception_frames",
                     loss="students.perception:perception_loss", forward="students.perception:forward_batch"))
