"""The one way to read a checkpoint (an SB3 ``PPO`` zip): for inference, for its weights, or to go on training.

The teacher adds ``teacher_meta`` to the model before saving (its BEV raster, env and reward config,
:func:`checkpoint_meta`), so an agent renders the raster the checkpoint was trained on. Reading a
checkpoint validates that metadata with the config models; keys of removed experiment switches
(:data:`teacher.config.REMOVED_KEYS`) are dropped, any other unknown key is an error.

torch / stable-baselines3 are imported on first use: the ``roach`` agent imports this module.
"""

from __future__ import annotations

import json
import os
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from teacher.bev import TeacherBevSpec, make_renderer, render_bev, roach_state
from tt_envs.sensors.bev import BevRenderer
from teacher.config import EnvConfig, RewardConfig, TeacherConfig, drop_removed

__all__ = ["PACKAGED_CHECKPOINT", "Teacher", "load_teacher", "read_checkpoint", "policy_state", "load_policy_weights", "load_model", "saved_by_finetune",
           "checkpoint_meta", "parse_meta"]

#: the shipped teacher (``thinktwice teacher ship`` writes it, the ``roach`` agent's default)
PACKAGED_CHECKPOINT = Path(__file__).resolve().parent / "checkpoints" / "roach.zip"
#: the raster's field of view (m) that a checkpoint without metadata is assumed to have (Roach's)
ROACH_VIEW_M = 38.4


@dataclass
class Teacher:
    """A checkpoint loaded for inference."""

    policy: Any  # teacher.policy.RoachPolicy, eval mode
    bev_spec: TeacherBevSpec
    env: EnvConfig | None = None
    reward: RewardConfig | None = None
    meta: dict = field(default_factory=dict)
    path: str = ""
    _renderers: dict[str, BevRenderer] = field(default_factory=dict, repr=False)

    def observe(self, world) -> tuple[np.ndarray, np.ndarray]:
        """The teacher's inputs for the world's current tick: its BEV (15, S, S) uint8, drawn with one
        renderer per town, and the 6-d state."""
        renderer = self._renderers.get(world.cmap.name)
        if renderer is None:
            renderer = self._renderers[world.cmap.name] = make_renderer(world, self.bev_spec)
        return render_bev(world, renderer), roach_state(world)


_CACHE: dict[tuple, Teacher] = {}


def checkpoint_meta(cfg: TeacherConfig, source: str | None = None) -> dict[str, Any]:
    """The ``teacher_meta`` a model of ``cfg`` is saved with (``source``: the config file it came from)."""
    return {"bev": cfg.bev.as_dict(), "env": cfg.env.as_dict(), "reward": cfg.reward.as_dict(), "config": source}


def parse_meta(meta: dict, where: str) -> tuple[TeacherBevSpec | None, EnvConfig | None, RewardConfig | None]:
    """The validated bev / env / reward sections of a checkpoint's ``teacher_meta`` (None where absent)."""
    unknown = sorted(set(meta) - {"bev", "env", "reward", "config"})
    if unknown:
        raise ValueError(f"{where}: teacher_meta has unknown section(s) {unknown}")
    out = []
    for name, cls in (("bev", TeacherBevSpec), ("env", EnvConfig), ("reward", RewardConfig)):
        d = meta.get(name)
        out.append(None if d is None else cls.from_dict(drop_removed(name, d)))
    return tuple(out)  # type: ignore[return-value]


def read_checkpoint(path: str | os.PathLike, device: str = "cpu") -> tuple[dict, dict]:
    """``(data, params)`` of the zip at ``path`` (its saved attributes and its state dicts)."""
    from stable_baselines3.common.save_util import load_from_zip_file

    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"checkpoint: {p} does not exist")
    data, params, _ = load_from_zip_file(str(p), device=device, print_system_info=False)
    if data is None or "policy_class" not in data:
        raise ValueError(f"{p}: not an SB3 model zip (no policy_class)")
    return data, params


def policy_state(path: str | os.PathLike) -> dict:
    """The policy's state dict in the zip at ``path``."""
    return read_checkpoint(path)[1]["policy"]


def load_policy_weights(policy, path: str | os.PathLike) -> None:
    """``policy`` ← the policy weights of the zip at ``path`` (a resume, an average)."""
    policy.load_state_dict(policy_state(path))


def saved_by_finetune(path: str | os.PathLike) -> bool:
    """Was the zip at ``path`` saved by :class:`teacher.finetune.FinetunePPO` (its data has the marker key)?"""
    from teacher.finetune import FINETUNE_MARKER

    with zipfile.ZipFile(path) as z:
        return FINETUNE_MARKER in json.loads(z.read("data"))


def load_model(path: str | os.PathLike, env=None):
    """The whole PPO model (optimizer, step count, ``teacher_meta``) to go on training or to re-save:
    a :class:`teacher.finetune.FinetunePPO` (its clone and schedule included) when that class saved it,
    else SB3's ``PPO``."""
    from stable_baselines3 import PPO

    from teacher.finetune import FinetunePPO

    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"checkpoint: {p} does not exist")
    cls = FinetunePPO if saved_by_finetune(p) else PPO
    return cls.load(p, env=env, device="cpu")


def load_teacher(path: str | os.PathLike, *, torch_threads: int | None = 1, device: str = "cpu") -> Teacher:
    """The checkpoint's policy in eval mode and its raster; cached by (path, mtime, size, device)."""
    import torch as th

    p = Path(path)
    st = p.stat()
    key = (str(p.resolve()), st.st_mtime_ns, st.st_size, device)
    if torch_threads:
        th.set_num_threads(int(torch_threads))
    if key in _CACHE:
        return _CACHE[key]
    data, params = read_checkpoint(p, device)
    cls = data["policy_class"]
    kwargs = dict(data.get("policy_kwargs") or {})
    policy = cls(data["observation_space"], data["action_space"], lambda _: 0.0, **kwargs)
    policy.load_state_dict(params["policy"])
    policy.to(device)
    policy.set_training_mode(False)
    meta = dict(data.get("teacher_meta") or {})
    bev, env, reward = parse_meta(meta, str(p))
    if bev is None:  # no metadata: the raster size from the observation space, Roach's geometry, SPEC's pedestrians
        size = int(data["observation_space"]["bev"].shape[-1])
        bev = TeacherBevSpec(size_px=size, pixels_per_meter=size / ROACH_VIEW_M, pedestrian_min_side_m=None)
    t = Teacher(policy=policy, bev_spec=bev, env=env, reward=reward, meta=meta, path=str(p))
    if len(_CACHE) > 8:
        _CACHE.clear()
    _CACHE[key] = t
    return t
