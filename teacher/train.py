"""Training the teacher: config, model, callbacks, the resumable train loop.

``train(config, out)`` runs, in ``OUT``:

1. the behaviour-cloning warm start (:mod:`teacher.bc`, when ``bc.enabled``), evaluated after every
   DAgger iteration and after the anneal (``bc.anneal_updates``), whose ``bc/anneal.zip`` then goes on;
2. SB3 PPO with :class:`~teacher.policy.RoachPolicy` on ``n_envs`` :class:`~teacher.env.MultiTownEnv`
   workers (``SubprocVecEnv``; ``DummyVecEnv`` with ``train.vec_env: dummy``), logging to
   ``OUT/logs`` (TensorBoard when installed, SB3's CSV logger + stdout always), checkpoints every
   ``train.checkpoint_freq`` steps to ``OUT/checkpoints/roach_<steps>_steps.zip`` (the last
   ``train.keep_checkpoints`` kept), and every ``train.eval_freq`` steps a leaderboard evaluation
   (:func:`tt_envs.leaderboard.runner.run_suite` with the ``roach`` agent on ``train.eval_suite``)
   whose best checkpoint by DS is copied to ``OUT/best.zip`` (``OUT/best.json`` says which);
   every evaluation is a line of ``OUT/evals.csv``.

``resume=True`` continues from the newest checkpoint (PPO phase) or the last finished DAgger
iteration (BC phase), with the config saved in ``OUT/config.yaml``.

Config: an RL-Zoo-style YAML (``teacher/configs/roach.yaml``): one top-level key (the env id
``ThinkTwice-Roach-v0``) whose mapping holds the PPO hyper-parameters under RL Zoo's names
(``n_envs``, ``n_timesteps``, ``learning_rate``, ``n_steps``, …, ``policy_kwargs``) plus the teacher's
sections ``bev``, ``env``, ``reward``, ``bc`` and ``train``.
"""

from __future__ import annotations

import copy
import csv
import json
import re
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np
import yaml

from teacher.bc import BCConfig, run_dagger
from teacher.bev import TeacherBevSpec
from teacher.env import EnvConfig, MultiTownEnv, RewardConfig, make_env_fn
from teacher.select import ANNEAL_TAG
from tt_envs.fileio import atomic_write_bytes

__all__ = ["ENV_ID", "DEFAULT_CONFIG", "load_config", "build_model", "train", "latest_checkpoint", "evaluate_checkpoint"]

ENV_ID = "ThinkTwice-Roach-v0"
DEFAULT_CONFIG = Path(__file__).resolve().parent / "configs" / "roach.yaml"
PPO_KEYS = (
    "learning_rate", "n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda", "clip_range", "clip_range_vf",
    "normalize_advantage", "ent_coef", "vf_coef", "max_grad_norm", "target_kl", "stats_window_size",
)
TOP_KEYS = set(PPO_KEYS) | {"n_envs", "n_timesteps", "policy", "policy_kwargs", "bev", "env", "reward", "bc", "train"}
TRAIN_DEFAULTS: dict[str, Any] = {
    "seed": 0,
    "vec_env": "subproc",
    "torch_threads": 1,
    "checkpoint_freq": 20000,
    "keep_checkpoints": 5,
    "eval_freq": 40000,
    "eval_suite": "teacher_val",
    "eval_benchmarks": "teacher/configs/benchmarks_teacher.yaml",
    "eval_workers": 1,
    "eval_after_bc_iterations": True,
    "verbose": 1,
    "time_budget_s": 0,  # wall-clock budget of the whole run, BC + PPO + evaluations (0: none)
}
POLICY_FE_KEYS = ("convs", "state_hidden", "fc_hidden", "state_mask")


# --------------------------------------------------------------------------------------------------
# config
# --------------------------------------------------------------------------------------------------
def _deep_update(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in (over or {}).items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _deep_update(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def load_config(path: str | Path | None = None, overrides: dict | None = None) -> dict:
    """The teacher config (the hyper-parameters under the env id), validated, with defaults."""
    p = Path(path) if path is not None else DEFAULT_CONFIG
    doc = yaml.safe_load(p.read_text())
    if not isinstance(doc, dict) or len(doc) != 1:
        raise ValueError(f"{p}: expected one top-level key (the env id {ENV_ID!r}) holding the hyper-parameters")
    (env_id, hp), = doc.items()
    if env_id != ENV_ID:
        raise ValueError(f"{p}: top-level key must be {ENV_ID!r}, got {env_id!r}")
    hp = _deep_update(hp or {}, overrides or {})
    bad = sorted(set(hp) - TOP_KEYS)
    if bad:
        raise ValueError(f"{p}: unknown key(s) {bad}; known: {sorted(TOP_KEYS)}")
    hp.setdefault("n_envs", 2)
    hp.setdefault("n_timesteps", 300000)
    hp.setdefault("policy", "teacher.policy:RoachPolicy")
    hp["train"] = {**TRAIN_DEFAULTS, **(hp.get("train") or {})}
    bad = sorted(set(hp["train"]) - set(TRAIN_DEFAULTS))
    if bad:
        raise ValueError(f"{p}: train: unknown key(s) {bad}; known: {sorted(TRAIN_DEFAULTS)}")
    # validate the sections early (raise here, not in a worker)
    TeacherBevSpec.from_dict(hp.get("bev"))
    EnvConfig.from_dict(hp.get("env"))
    RewardConfig.from_dict(hp.get("reward"))
    BCConfig.from_dict(hp.get("bc"))
    hp["_source"] = str(p)
    return hp


def _policy_class(name: str):
    import importlib

    mod, _, cls = name.partition(":")
    return getattr(importlib.import_module(mod), cls)


def policy_kwargs_of(cfg: dict) -> dict:
    pk = dict(cfg.get("policy_kwargs") or {})
    fe = {k: pk.pop(k) for k in POLICY_FE_KEYS if k in pk}
    for k in ("convs", "state_mask"):
        if k in fe and fe[k] is None:
            fe.pop(k)
    out = dict(pk)
    if fe:
        out["features_extractor_kwargs"] = fe
    return out


def teacher_meta_of(cfg: dict) -> dict:
    return {
        "bev": TeacherBevSpec.from_dict(cfg.get("bev")).as_dict(),
        "env": EnvConfig.from_dict(cfg.get("env")).as_dict(),
        "reward": RewardConfig.from_dict(cfg.get("reward")).__dict__.copy(),
        "config": cfg.get("_source"),
    }


def make_single_env(cfg: dict, reward_over: dict | None = None, **traffic) -> MultiTownEnv:
    reward = {**(cfg.get("reward") or {}), **(reward_over or {})}
    return MultiTownEnv(cfg.get("env"), reward, cfg.get("bev"), **traffic)


def make_vec_env(cfg: dict, n_envs: int | None = None, seed: int | None = None, **traffic):
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    n = int(n_envs if n_envs is not None else cfg["n_envs"])
    s = int(seed if seed is not None else cfg["train"]["seed"])
    fns = [make_env_fn(cfg.get("env"), cfg.get("reward"), cfg.get("bev"), rank=i, seed=s, **traffic) for i in range(n)]
    if cfg["train"]["vec_env"] == "dummy" or n == 1 and cfg["train"]["vec_env"] != "subproc":
        return DummyVecEnv(fns)
    if cfg["train"]["vec_env"] not in ("subproc", "dummy"):
        raise ValueError(f"train.vec_env: 'subproc' or 'dummy', got {cfg['train']['vec_env']!r}")
    return SubprocVecEnv(fns)


def build_model(cfg: dict, env, *, seed: int | None = None, verbose: int | None = None):
    """A fresh PPO (or :class:`~teacher.ppo.RoachPPO` when ``explore_coef`` > 0) on ``env``."""
    from stable_baselines3 import PPO

    kwargs = {k: cfg[k] for k in PPO_KEYS if k in cfg}
    model = PPO(
        _policy_class(cfg["policy"]),
        env,
        policy_kwargs=policy_kwargs_of(cfg),
        seed=int(seed if seed is not None else cfg["train"]["seed"]),
        verbose=int(verbose if verbose is not None else cfg["train"]["verbose"]),
        device="cpu",
        **kwargs,
    )
    model.teacher_meta = teacher_meta_of(cfg)
    return model


# --------------------------------------------------------------------------------------------------
# checkpoints and evaluation
# --------------------------------------------------------------------------------------------------
_CK_RE = re.compile(r"roach_(\d+)_steps\.zip$")


def latest_checkpoint(out: str | Path) -> Path | None:
    d = Path(out) / "checkpoints"
    if not d.is_dir():
        return None
    cks = sorted((int(m.group(1)), f) for f in d.iterdir() if (m := _CK_RE.search(f.name)))
    return cks[-1][1] if cks else None


def evaluate_checkpoint(path: str | Path, cfg: dict, out_dir: str | Path) -> dict:
    """DS / RC / IS of a checkpoint on ``train.eval_suite`` (LB 1.0 via run_suite, agent ``roach``)."""
    from tt_agents.registry import agent_factory
    from tt_envs.leaderboard.runner import run_suite

    t = cfg["train"]
    bench = t.get("eval_benchmarks")
    if bench and not Path(bench).is_absolute():
        root = Path(__file__).resolve().parent.parent
        bench = str(root / bench)
    t0 = time.perf_counter()
    res = run_suite(agent_factory("roach", {"checkpoint": str(path)}), t["eval_suite"], workers=int(t["eval_workers"]),
                    out=str(out_dir), benchmarks_path=bench)
    sc = res["global_record"]["scores"]
    return {
        "ds": float(sc["score_composed"]),
        "rc": float(sc["score_route"]),
        "is": float(sc["score_penalty"]),
        "eval_s": round(time.perf_counter() - t0, 1),
        "infractions": res["global_record"]["meta"].get("infraction_counts", {}),
    }


def _git_commit() -> str | None:
    import subprocess

    try:
        root = Path(__file__).resolve().parent.parent
        r = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10)
        if r.returncode != 0:
            return None
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root, capture_output=True,
                               text=True, timeout=10).stdout.strip()
        return r.stdout.strip() + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return None


def _note_session(out: Path, cfg: dict) -> None:
    """Append this session (command line, commit, start time, seed) to ``OUT/run.json`` (provenance)."""
    import sys

    f = out / "run.json"
    doc = json.loads(f.read_text()) if f.exists() else {"sessions": []}
    doc["sessions"].append({"command": " ".join([Path(sys.argv[0]).name, *sys.argv[1:]]),
                            "commit": _git_commit(), "started": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
                            "seed": int(cfg["train"]["seed"])})
    atomic_write_bytes(f, json.dumps(doc, indent=1).encode())


class _Clock:
    """Wall time spent on a run folder over all its sessions (``OUT/wall.json``), so a resumed run
    keeps counting against ``train.time_budget_s``."""

    def __init__(self, out: Path) -> None:
        self.path = out / "wall.json"
        self.before = float(json.loads(self.path.read_text())["elapsed_s"]) if self.path.exists() else 0.0
        self.t0 = time.perf_counter()

    def elapsed(self) -> float:
        return self.before + time.perf_counter() - self.t0

    def save(self) -> float:
        e = self.elapsed()
        atomic_write_bytes(self.path, json.dumps({"elapsed_s": round(e, 1)}).encode())
        return e


class _Book:
    """Best-by-DS bookkeeping and the evals.csv log of a run folder."""

    def __init__(self, out: Path) -> None:
        self.out = out
        self.best_path = out / "best.json"
        self.best = json.loads(self.best_path.read_text()) if self.best_path.exists() else None

    def record(self, tag: str, ckpt: Path, res: dict, **extra: Any) -> bool:
        row = {"tag": tag, "checkpoint": str(ckpt), "time": time.strftime("%Y-%m-%d %H:%M:%S"), **extra,
               "ds": res["ds"], "rc": res["rc"], "is": res["is"], "eval_s": res["eval_s"]}
        f = self.out / "evals.csv"
        new = not f.exists()
        with f.open("a", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(row))
            if new:
                w.writeheader()
            w.writerow(row)
        if self.best is None or res["ds"] > self.best["ds"]:
            atomic_write_bytes(self.out / "best.zip", Path(ckpt).read_bytes())
            self.best = {**row, "infractions": res.get("infractions", {})}
            atomic_write_bytes(self.best_path, json.dumps(self.best, indent=1).encode())
            return True
        return False


def _callbacks(cfg: dict, out: Path, book: _Book, log: Callable[[str], None], clock: _Clock):
    from stable_baselines3.common.callbacks import BaseCallback

    t = cfg["train"]
    budget = float(t.get("time_budget_s") or 0.0)

    class Every(BaseCallback):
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

    class Checkpoints(Every):
        def _on_step(self) -> bool:
            if self._due():
                d = out / "checkpoints"
                d.mkdir(parents=True, exist_ok=True)
                self.model.save(d / f"roach_{self.num_timesteps}_steps.zip")
                cks = sorted((int(m.group(1)), f) for f in d.iterdir() if (m := _CK_RE.search(f.name)))
                for _, f in cks[: -int(t["keep_checkpoints"])]:
                    f.unlink()
                clock.save()
            if budget > 0 and clock.elapsed() >= budget:
                log(f"[ppo] time budget of {budget:.0f} s reached at {self.num_timesteps} steps")
                return False
            return True

    class Evals(Every):
        def _on_step(self) -> bool:
            if self.freq > 0 and self._due():
                d = out / "evals"
                d.mkdir(parents=True, exist_ok=True)
                ck = d / f"roach_{self.num_timesteps}_steps.zip"
                self.model.save(ck)
                res = evaluate_checkpoint(ck, cfg, d / f"ppo_{self.num_timesteps}")
                best = book.record(f"ppo_{self.num_timesteps}", ck, res, timesteps=self.num_timesteps)
                for k in ("ds", "rc", "is"):
                    self.logger.record(f"eval/{k}", res[k])
                log(f"[eval] {self.num_timesteps} steps: DS {res['ds']:.1f} RC {res['rc']:.1f} IS {res['is']:.3f}"
                    f"{' (best)' if best else ''} in {res['eval_s']} s")
            return True

    class Stats(BaseCallback):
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

    return [Stats(), Checkpoints(t["checkpoint_freq"]), Evals(t["eval_freq"])]


def _logger(out: Path, verbose: int):
    from stable_baselines3.common.logger import configure

    fmts = ["csv"] + (["stdout"] if verbose else [])
    try:
        import tensorboard  # noqa: F401

        fmts.append("tensorboard")
    except ImportError:
        pass
    return configure(str(out / "logs"), fmts)


# --------------------------------------------------------------------------------------------------
# the run
# --------------------------------------------------------------------------------------------------
def train(config: str | Path | dict | None = None, out: str | Path = "runs/roach", *, resume: bool = False,
          total_timesteps: int | None = None, overrides: dict | None = None, log: Callable[[str], None] = print) -> dict:
    """BC warm start + PPO (see the module docstring). Returns the best evaluation record."""
    import torch as th
    from stable_baselines3 import PPO

    out = Path(out)
    saved = out / "config.yaml"
    if resume and saved.exists() and config is None:
        cfg = load_config(saved, overrides)
    elif isinstance(config, dict):
        cfg = config
    else:
        cfg = load_config(config, overrides)
    n_total = int(total_timesteps if total_timesteps is not None else cfg["n_timesteps"])
    bc_cfg = BCConfig.from_dict(cfg.get("bc"))
    if n_total <= 0 and not bc_cfg.enabled:
        raise ValueError(f"n_timesteps: {n_total} with bc.enabled false trains nothing; "
                         "pass --total-timesteps N (or --set n_timesteps=N) for PPO from scratch")
    if out.exists() and not resume and any(out.iterdir()):
        raise FileExistsError(f"out: {out} is not empty; pass --resume to continue it or use a new folder")
    out.mkdir(parents=True, exist_ok=True)
    cfg_save = {k: v for k, v in cfg.items() if not k.startswith("_")}
    atomic_write_bytes(saved, yaml.safe_dump({ENV_ID: cfg_save}, sort_keys=False).encode())
    t = cfg["train"]
    th.set_num_threads(int(t["torch_threads"]))
    book = _Book(out)
    clock = _Clock(out)
    _note_session(out, cfg)
    ck = latest_checkpoint(out) if resume else None
    run_log = out / "train.log"

    def say(msg: str) -> None:
        line = f"{time.strftime('%H:%M:%S')} {msg}"
        log(line)
        with run_log.open("a") as fh:
            fh.write(line + "\n")

    budget = float(t.get("time_budget_s") or 0.0)

    def out_of_time(estimate_s: float) -> bool:
        """Would a step taking ``estimate_s`` more seconds overrun ``train.time_budget_s``?"""
        return budget > 0 and clock.elapsed() + estimate_s > budget

    model = None
    if ck is None and bc_cfg.enabled:
        # BC warm start on a single in-process env (the expert reads the world)
        env = make_single_env(cfg, {"blocked_s": bc_cfg.blocked_s})
        model = build_model(cfg, _spaces_env(env), verbose=0)

        def scored(tag: str, ckp: Path, what: str) -> dict:
            """Score a warm-start checkpoint on the eval suite, log it to evals.csv / best.zip and say so."""
            res = evaluate_checkpoint(ckp, cfg, out / "evals" / tag)
            best = book.record(tag, ckp, res, timesteps=0)
            say(f"[eval] bc {what}: DS {res['ds']:.1f} RC {res['rc']:.1f} IS {res['is']:.3f}{' (best)' if best else ''}"
                f" (run wall {clock.save():.0f} s)")
            return {"ds": res["ds"], "rc": res["rc"], "is": res["is"]}

        def after(k: int, m) -> dict:
            if not t["eval_after_bc_iterations"] and k != bc_cfg.iterations - 1:
                return {}
            return scored(f"bc_{k}", out / "bc" / f"iter_{k}.zip", f"iteration {k}")

        def after_anneal(path: Path, m) -> dict:
            return scored(ANNEAL_TAG, path, "anneal") if t["eval_after_bc_iterations"] else {}

        bc_state = run_dagger(model, env, bc_cfg, out, log=say, after_iteration=after, out_of_time=out_of_time,
                              after_anneal=after_anneal)
        env.close()
        if int(bc_state["done_iterations"]) == 0:
            raise ValueError(f"train.time_budget_s: {budget:g} s was spent before the first DAgger iteration")
        bc_final = out / "bc" / ("anneal.zip" if "anneal" in bc_state else f"iter_{int(bc_state['done_iterations']) - 1}.zip")
        if n_total <= 0 or out_of_time(0.0):
            atomic_write_bytes(out / "final.zip", bc_final.read_bytes())
            why = "n_timesteps is 0" if n_total <= 0 else f"the time budget of {budget:.0f} s is spent"
            say(f"[ppo] skipped: {why}; final.zip = {bc_final.name}; run wall {clock.save():.0f} s")
            return book.best or {}
    venv = make_vec_env(cfg)
    if ck is not None:
        say(f"[ppo] resuming from {ck}")
        model = PPO.load(ck, env=venv, device="cpu")
        if not getattr(model, "teacher_meta", None):
            model.teacher_meta = teacher_meta_of(cfg)
        reset = False
    else:
        fresh = build_model(cfg, venv)
        if bc_cfg.enabled and model is not None:
            fresh.policy.load_state_dict(model.policy.state_dict())
            say(f"[ppo] warm start from {bc_final}")
        model = fresh
        reset = True
    model.set_logger(_logger(out, int(t["verbose"])))
    remaining = max(n_total - (model.num_timesteps if not reset else 0), 0)
    say(f"[ppo] learning {remaining} steps ({model.num_timesteps} done), n_envs={cfg['n_envs']}")
    t0 = time.perf_counter()
    start_steps = model.num_timesteps
    if remaining > 0:
        model.learn(total_timesteps=remaining, callback=_callbacks(cfg, out, book, say, clock), reset_num_timesteps=reset,
                    progress_bar=False)
    dt = time.perf_counter() - t0
    d = out / "checkpoints"
    d.mkdir(parents=True, exist_ok=True)
    model.save(d / f"roach_{model.num_timesteps}_steps.zip")
    model.save(out / "final.zip")
    say(f"[ppo] done: {model.num_timesteps - start_steps} steps in {dt:.0f} s "
        f"({(model.num_timesteps - start_steps) / max(dt, 1e-9):.1f} steps/s); run wall {clock.save():.0f} s")
    venv.close()
    return book.best or {}


def _spaces_env(env):
    """A 1-env DummyVecEnv with ``env``'s spaces (the PPO model of the BC phase needs no workers)."""
    import gymnasium as gym
    from stable_baselines3.common.vec_env import DummyVecEnv

    obs_space, act_space = env.observation_space, env.action_space

    class _Spaces(gym.Env):
        observation_space = obs_space
        action_space = act_space

        def reset(self, *, seed=None, options=None):
            return obs_space.sample(), {}

        def step(self, action):
            return obs_space.sample(), 0.0, True, False, {}

    return DummyVecEnv([_Spaces])
