"""SB3 PPO for the teacher: the model, its env workers, its callbacks and logger.

:func:`build_model` builds ``PPO`` with :class:`~teacher.policy.RoachPolicy` from a
:class:`~teacher.config.TeacherConfig` and attaches ``teacher_meta`` (:func:`teacher.checkpoint.checkpoint_meta`)
so every saved zip carries the raster it was trained on. With a fine-tuning key of ``ppo`` on (a critic
warm-up or a KL toward the clone, :attr:`~teacher.config.PPOConfig.finetunes`) the model is
:class:`~teacher.finetune.FinetunePPO`, otherwise plain SB3 ``PPO``. The callbacks are plain classes that get the
run folder, the evaluation book and the clock from :mod:`teacher.pipeline`.
"""

from __future__ import annotations

import importlib
import importlib.util
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.logger import Logger, configure
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv

from teacher.checkpoint import checkpoint_meta
from teacher.config import TeacherConfig
from teacher.env import MultiTownEnv, make_env_fn
from teacher.finetune import FinetunePPO
from teacher.run_dir import RunDir

__all__ = ["policy_class", "build_model", "make_single_env", "make_vec_env", "spaces_env", "run_logger",
           "EveryNSteps", "Checkpoints", "Evaluations", "EpisodeStats"]


def policy_class(path: str) -> type:
    """The class at ``"module:Class"``."""
    mod, _, cls = path.partition(":")
    return getattr(importlib.import_module(mod), cls)


def build_model(cfg: TeacherConfig, env, *, seed: int | None = None, verbose: int | None = None,
                source: str | None = None, finetune: bool = True) -> PPO:
    """A fresh PPO on ``env`` with the config's policy and arguments, ``teacher_meta`` attached:
    :class:`~teacher.finetune.FinetunePPO` when ``cfg.ppo.finetunes`` (and ``finetune``), else SB3's ``PPO``
    (``finetune=False``: the DAgger phase's model, which only holds the weights)."""
    cls, extra = (FinetunePPO, cfg.ppo.finetune_kwargs()) if finetune and cfg.ppo.finetunes else (PPO, {})
    model = cls(
        policy_class(cfg.policy.cls),
        env,
        policy_kwargs=cfg.policy.sb3_kwargs(),
        seed=int(seed if seed is not None else cfg.train.seed),
        verbose=int(verbose if verbose is not None else cfg.train.verbose),
        device="cpu",
        **cfg.ppo.sb3_kwargs(),
        **extra,
    )
    model.teacher_meta = checkpoint_meta(cfg, source)
    return model


def make_single_env(cfg: TeacherConfig, **traffic: Any) -> MultiTownEnv:
    """One in-process training env (the DAgger phase: the expert reads its world)."""
    return MultiTownEnv(cfg.env, cfg.reward, cfg.bev, **traffic)


def make_vec_env(cfg: TeacherConfig, n_envs: int | None = None, seed: int | None = None, **traffic: Any) -> VecEnv:
    """``ppo.n_envs`` training envs (``SubprocVecEnv``; ``DummyVecEnv`` with ``train.vec_env: dummy``)."""
    n = int(n_envs if n_envs is not None else cfg.ppo.n_envs)
    s = int(seed if seed is not None else cfg.train.seed)
    fns = [make_env_fn(cfg.env, cfg.reward, cfg.bev, rank=i, seed=s, **traffic) for i in range(n)]
    return DummyVecEnv(fns) if cfg.train.vec_env == "dummy" else SubprocVecEnv(fns)


class _SpacesOnly(gym.Env):
    """An env with given spaces that is never stepped for real (the DAgger phase's PPO model)."""

    def __init__(self, observation_space: gym.Space, action_space: gym.Space) -> None:
        self.observation_space, self.action_space = observation_space, action_space

    def reset(self, *, seed=None, options=None):
        return self.observation_space.sample(), {}

    def step(self, action):
        return self.observation_space.sample(), 0.0, True, False, {}


def spaces_env(env: gym.Env) -> DummyVecEnv:
    """A 1-env DummyVecEnv with ``env``'s spaces (the PPO model of the BC phase needs no workers)."""
    obs_space, act_space = env.observation_space, env.action_space
    return DummyVecEnv([lambda: _SpacesOnly(obs_space, act_space)])


def run_logger(run: RunDir, verbose: int) -> Logger:
    """SB3's CSV logger in ``RUN/logs`` (+ stdout when verbose, + TensorBoard when installed)."""
    fmts = ["csv"] + (["stdout"] if verbose else [])
    if importlib.util.find_spec("tensorboard") is not None:
        fmts.append("tensorboard")
    return configure(str(run.logs), fmts)


class EveryNSteps(BaseCallback):
    """Due once per ``freq`` steps, counted from the first step it sees."""

    def __init__(self, freq: int) -> None:
        super().__init__()
        self.freq = int(freq)
        self.last: int | None = None

    def _due(self) -> bool:
        if self.last is None:
            self.last = self.num_timesteps
        if self.num_timesteps - self.last >= self.freq:
            self.last = self.num_timesteps
            return True
        return False

    def _on_step(self) -> bool:
        return True


class StepProgress(BaseCallback):
    """``report(steps_done, steps_total)`` after every vectorized step (the progress bar)."""

    def __init__(self, report: Callable[[float, float], None], total: int) -> None:
        super().__init__()
        self.report, self.total = report, int(total)

    def _on_step(self) -> bool:
        self.report(self.num_timesteps, self.total)
        return True


class Checkpoints(EveryNSteps):
    """Save ``RUN/checkpoints/<name>_<steps>_steps.zip`` every ``freq`` steps (the last ``keep`` kept),
    and stop learning once ``out_of_time()``."""

    def __init__(self, freq: int, run: RunDir, keep: int, save_clock: Callable[[], float],
                 out_of_time: Callable[[], bool], log: Callable[[str], None]) -> None:
        super().__init__(freq)
        self.run, self.keep, self.save_clock, self.out_of_time, self.log = run, int(keep), save_clock, out_of_time, log

    def _on_step(self) -> bool:
        if self._due():
            self.run.checkpoints.mkdir(parents=True, exist_ok=True)
            self.model.save(self.run.checkpoint(self.num_timesteps))
            for _, f in self.run.step_checkpoints()[: -self.keep]:
                f.unlink()
            self.save_clock()
        if self.out_of_time():
            self.log(f"[ppo] time budget reached at {self.num_timesteps} steps")
            return False
        return True


class Evaluations(EveryNSteps):
    """Every ``freq`` steps (0: never), save ``RUN/evals/<name>_<steps>_steps.zip`` and hand it to
    ``score(tag, checkpoint, timesteps)``, which evaluates and books it."""

    def __init__(self, freq: int, run: RunDir, score: Callable[[str, Any, int], dict]) -> None:
        super().__init__(freq)
        self.run, self.score = run, score

    def _on_step(self) -> bool:
        if self.freq > 0 and self._due():
            ck = self.run.eval_checkpoint(self.num_timesteps)
            ck.parent.mkdir(parents=True, exist_ok=True)
            self.model.save(ck)
            res = self.score(f"ppo_{self.num_timesteps}", ck, self.num_timesteps)
            for k in ("ds", "rc", "is"):
                self.logger.record(f"eval/{k}", res[k])
        return True


class EpisodeStats(BaseCallback):
    """Episode outcomes of the rollout: route completion and terminal reasons."""

    def __init__(self) -> None:
        super().__init__()
        self.reasons: dict[str, int] = {}
        self.completion: list[float] = []

    def _on_step(self) -> bool:
        for done, info in zip(self.locals["dones"], self.locals["infos"]):
            if done:
                r = info.get("reason") or "other"
                self.reasons[r] = self.reasons.get(r, 0) + 1
                self.completion.append(float(info.get("route_completion", 0.0)))
        return True

    def _on_rollout_end(self) -> None:
        n = sum(self.reasons.values())
        if n:
            self.logger.record("roach/episodes", n)
            self.logger.record("roach/completion", float(np.mean(self.completion)))
            for k, v in self.reasons.items():
                self.logger.record(f"roach/reason_{k}", v / n)
        self.reasons, self.completion = {}, []
