"""Loading a teacher checkpoint (an SB3 ``PPO`` zip) for inference, without an env or optimizer.

The zip is what :meth:`stable_baselines3.PPO.save` writes; the teacher adds ``teacher_meta`` (its BEV
raster, env and reward config) to the model before saving, so an agent renders the raster the
checkpoint was trained on. :func:`load_teacher` caches by (path, mtime, size).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from teacher.bev import TeacherBevSpec

__all__ = ["Teacher", "load_teacher", "teacher_meta"]


@dataclass
class Teacher:
    policy: Any  # teacher.policy.RoachPolicy, eval mode
    bev_spec: TeacherBevSpec
    meta: dict = field(default_factory=dict)
    path: str = ""


_CACHE: dict[tuple, Teacher] = {}


def teacher_meta(model) -> dict:
    return dict(getattr(model, "teacher_meta", None) or {})


def load_teacher(path: str | os.PathLike, *, torch_threads: int | None = 1, device: str = "cpu") -> Teacher:
    import torch as th
    from stable_baselines3.common.save_util import load_from_zip_file

    p = Path(path)
    st = p.stat()
    key = (str(p.resolve()), st.st_mtime_ns, st.st_size, device)
    if torch_threads:
        th.set_num_threads(int(torch_threads))
    if key in _CACHE:
        return _CACHE[key]
    data, params, _ = load_from_zip_file(str(p), device=device, print_system_info=False)
    if data is None or "policy_class" not in data:
        raise ValueError(f"{p}: not an SB3 model zip (no policy_class)")
    cls = data["policy_class"]
    kwargs = dict(data.get("policy_kwargs") or {})
    policy = cls(data["observation_space"], data["action_space"], lambda _: 0.0, **kwargs)
    policy.load_state_dict(params["policy"])
    policy.to(device)
    policy.set_training_mode(False)
    meta = dict(data.get("teacher_meta") or {})
    bev = meta.get("bev")
    if bev is None:  # no metadata: the raster size from the observation space, Roach geometry
        size = int(data["observation_space"]["bev"].shape[-1])
        spec = TeacherBevSpec(size_px=size, pixels_per_meter=size / 38.4)
    else:
        spec = TeacherBevSpec.from_dict(bev)
    t = Teacher(policy=policy, bev_spec=spec, meta=meta, path=str(p))
    if len(_CACHE) > 8:
        _CACHE.clear()
    _CACHE[key] = t
    return t
