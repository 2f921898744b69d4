"""``roach``: the trained Roach-like PPO teacher as a (privileged) leaderboard agent.

Registered in :mod:`tt_agents.registry` as ``teacher.agent:RoachAgent``; importing this module does
not import torch (the checkpoint is read in ``setup``, the network runs in ``run_step``).

Config (``load_agent("roach", config)``):

* ``None``: the packaged checkpoint ``teacher/checkpoints/roach.zip``;
* a path (``str``) to a checkpoint zip saved by ``thinktwice teacher train``;
* a dict ``{"checkpoint": path, "deterministic": True, "torch_threads": 1}``.

Each tick the agent renders the teacher's BEV raster from the world (the raster the checkpoint was
trained on, stored in the checkpoint's observation space and ``teacher_meta``; see :mod:`teacher.bev`)
and the 6-d Roach state, takes the Beta mode of (acc, steer) (or a sample when ``deterministic`` is
false) and maps it to (throttle, steer, brake). ``self.last_output`` holds the teacher outputs of the
last tick (action, value, α, β, feature; :func:`teacher.policy.export_features`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from teacher.checkpoint import PACKAGED_CHECKPOINT, load_teacher
from tt_envs.config import ConfigModel
from tt_envs.controls import acc_to_control
from tt_leaderboard.agent import Agent, Control

__all__ = ["RoachAgent", "RoachAgentConfig", "DEFAULT_CHECKPOINT"]

DEFAULT_CHECKPOINT = PACKAGED_CHECKPOINT


class RoachAgentConfig(ConfigModel):
    """The agent's config (a dict given to ``load_agent("roach", ...)``)."""

    checkpoint: Path | None = None  # None: DEFAULT_CHECKPOINT
    deterministic: bool = True  # the Beta mode; false: a sample
    torch_threads: int | None = 1


class RoachAgent(Agent):
    """Privileged PPO teacher (see the module docstring)."""

    name = "roach"
    privileged = True

    def setup(self, config: dict | str | None) -> None:
        cfg: dict[str, Any]
        if config is None:
            cfg = {}
        elif isinstance(config, (str, Path)):
            cfg = {"checkpoint": str(config)}
        elif isinstance(config, dict):
            cfg = dict(config)
        else:
            raise TypeError(f"roach: config must be None, a checkpoint path or a dict, got {type(config).__name__}")
        c = RoachAgentConfig.from_dict(cfg)
        path = Path(c.checkpoint or DEFAULT_CHECKPOINT)
        if not path.is_file():
            if c.checkpoint:
                raise FileNotFoundError(f"roach: checkpoint {path} does not exist")
            raise FileNotFoundError(
                f"roach: no teacher checkpoint is shipped yet ({DEFAULT_CHECKPOINT} is missing). Train one with "
                "`thinktwice teacher train --out runs/roach`, then score it with `thinktwice teacher eval "
                "runs/roach/best.zip --suite town05_long`, pass it as the agent config "
                "(load_agent('roach', 'runs/roach/best.zip')), or copy it to that path."
            )
        self.deterministic = c.deterministic
        self.teacher = load_teacher(path, torch_threads=c.torch_threads)
        self.checkpoint = path
        self.last_output: dict | None = None

    def sensors(self) -> list[dict]:
        # the BEV is the teacher's own raster, rendered from the world (set_world)
        return [{"type": "sensor.speedometer", "id": "SPEED"}]

    def run_step(self, input_data, timestamp) -> Control:
        if self.world is None:
            raise RuntimeError("roach: privileged agent without a world; call set_world(world) first")
        from teacher.policy import export_features  # torch: imported on first use

        bev, state = self.teacher.observe(self.world)
        out = export_features(self.teacher.policy, bev, state, deterministic=self.deterministic)
        out.pop("maps")
        self.last_output = out
        acc, steer = (float(v) for v in out["action"])
        return Control(*acc_to_control(acc, steer))
