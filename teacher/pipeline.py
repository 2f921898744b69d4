"""The whole teacher recipe in one resumable run within one wall-clock budget.

``train(config, out)`` runs, in the run folder (:class:`~teacher.run_dir.RunDir`):

1. the DAgger warm start (:mod:`teacher.dagger`, when ``bc.enabled``) on one in-process env, every
   iteration (and the anneal) scored on ``train.eval_suite``;
2. SB3 PPO (:mod:`teacher.ppo`) for ``ppo.n_timesteps`` steps on ``ppo.n_envs`` workers, warm-started
   from the DAgger policy (with the ``ppo`` fine-tuning keys: a critic warm-up and a KL toward that
   policy, :mod:`teacher.finetune`), with step checkpoints and an evaluation every ``train.eval_freq`` steps;
3. ``final.zip``: PPO's last policy, or the warm start's when PPO has no steps or no time left.

Every evaluation is a row of ``evals.csv``; the best by DS is copied to ``best.zip`` (``best.json``).
``train.time_budget_s`` counts the wall time of all the run's sessions (``wall.json``): the DAgger loop
stops before an iteration that would overrun it, PPO stops when it is spent. ``resume=True`` goes on
from the newest PPO checkpoint or the last finished DAgger iteration, with the run's ``config.yaml``.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import torch as th

from teacher.checkpoint import checkpoint_meta, load_model
from teacher.config import DEFAULT_CONFIG, TeacherConfig, load_config
from teacher.dagger.loop import run_dagger
from teacher.ppo import (Checkpoints, EpisodeStats, Evaluations, StepProgress, build_model, make_single_env,
                         make_vec_env, run_logger, spaces_env)
from teacher.run_dir import RunDir
from teacher.tools.select import ANNEAL_TAG
from tt_agents.registry import agent_factory
from tt_envs.config import ConfigError, deep_update
from tt_envs.fileio import append_csv_row, atomic_write_bytes
from tt_envs.provenance import REPO_ROOT, git_commit, machine
from tt_leaderboard.runner import run_suite

__all__ = ["REPO_ROOT", "train", "evaluate_checkpoint", "WallClock", "EvalBook"]



def evaluate_checkpoint(path: str | Path, cfg: TeacherConfig, out_dir: str | Path, agent: str = "roach") -> dict:
    """DS / RC / IS of a checkpoint on ``train.eval_suite`` (the leaderboard runner, agent ``agent``)."""
    t = cfg.train
    bench = t.eval_benchmarks
    if bench and not Path(bench).is_absolute():
        bench = str(REPO_ROOT / bench)
    t0 = time.perf_counter()
    res = run_suite(agent_factory(agent, {"checkpoint": str(path)}), t.eval_suite, workers=t.eval_workers,
                    out=str(out_dir), benchmarks_path=bench)
    sc = res["global_record"]["scores"]
    return {
        "ds": float(sc["score_composed"]),
        "rc": float(sc["score_route"]),
        "is": float(sc["score_penalty"]),
        "eval_s": round(time.perf_counter() - t0, 1),
        "infractions": res["global_record"]["meta"].get("infraction_counts", {}),
    }


def _note_session(run: RunDir, seed: int) -> None:
    """Append this session (command line, commit, machine, start time, seed) to ``run.json`` (provenance)."""
    doc = run.read_json(run.sessions) or {"sessions": []}
    doc["sessions"].append({"command": " ".join([Path(sys.argv[0]).name, *sys.argv[1:]]),
                            "commit": git_commit(), "machine": machine(),
                            "started": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "seed": int(seed)})
    run.write_json(run.sessions, doc)


class WallClock:
    """Wall time spent on a run folder over all its sessions (``wall.json``), so a resumed run keeps
    counting against ``train.time_budget_s``."""

    def __init__(self, run: RunDir, budget_s: float) -> None:
        self.run, self.budget_s = run, float(budget_s)
        doc = run.read_json(run.wall)
        self.before = float(doc["elapsed_s"]) if doc else 0.0
        self.t0 = time.perf_counter()

    def elapsed(self) -> float:
        return self.before + time.perf_counter() - self.t0

    def save(self) -> float:
        e = self.elapsed()
        self.run.write_json(self.run.wall, {"elapsed_s": round(e, 1)})
        return e

    def out_of_time(self, estimate_s: float = 0.0) -> bool:
        """Would a step taking ``estimate_s`` more seconds overrun the budget (0: none)?"""
        return self.budget_s > 0 and self.elapsed() + estimate_s > self.budget_s

    def spent(self) -> bool:
        """Is the budget used up (PPO's stop test)?"""
        return self.budget_s > 0 and self.elapsed() >= self.budget_s


class EvalBook:
    """Best-by-DS bookkeeping and the ``evals.csv`` log of a run folder."""

    def __init__(self, run: RunDir) -> None:
        self.run = run
        self.best = run.read_json(run.best_json)

    def record(self, tag: str, ckpt: Path, res: dict, **extra: Any) -> bool:
        """Append the evaluation; copy ``ckpt`` to ``best.zip`` when it is the best so far (returns whether)."""
        row = {"tag": tag, "checkpoint": str(ckpt), "time": time.strftime("%Y-%m-%d %H:%M:%S"), **extra,
               "ds": res["ds"], "rc": res["rc"], "is": res["is"], "eval_s": res["eval_s"]}
        append_csv_row(self.run.evals_csv, row)
        if self.best is None or res["ds"] > self.best["ds"]:
            atomic_write_bytes(self.run.best, Path(ckpt).read_bytes())
            self.best = {**row, "infractions": res.get("infractions", {})}
            self.run.write_json(self.run.best_json, self.best)
            return True
        return False


def _resolve_config(config: str | Path | Mapping | TeacherConfig | None, run: RunDir, resume: bool,
                    overrides: Mapping[str, Any] | None) -> tuple[TeacherConfig, str | None]:
    """The run's config and the file it came from (None for one given in code)."""
    over = overrides or {}
    if resume and run.config.exists() and config is None:
        return load_config(run.config, over), str(run.config)
    if isinstance(config, TeacherConfig):
        return TeacherConfig.from_dict(deep_update(config.as_dict(), over)), None
    if isinstance(config, Mapping):
        return TeacherConfig.from_dict(deep_update(dict(config), over)), None
    return load_config(config, over), str(config if config is not None else DEFAULT_CONFIG)


def train(config: str | Path | Mapping | TeacherConfig | None = None, out: str | Path = "runs/roach", *,
          resume: bool = False, total_timesteps: int | None = None, overrides: Mapping[str, Any] | None = None,
          log: Callable[[str], None] = print, agent: str = "roach",
          progress: Callable[[str, float, float], None] | None = None) -> dict:
    """The recipe (see the module docstring); returns the best evaluation record (``best.json``).
    ``progress(phase, done, total)`` follows the DAgger ticks (``"bc"``) and the PPO steps (``"ppo"``)."""
    run = RunDir(out, name=agent)
    cfg, source = _resolve_config(config, run, resume, overrides)
    n_total = int(total_timesteps if total_timesteps is not None else cfg.ppo.n_timesteps)
    bc_cfg, t = cfg.bc, cfg.train
    if n_total <= 0 and not bc_cfg.enabled:
        raise ConfigError(f"TeacherConfig.ppo.n_timesteps: {n_total} with bc.enabled false trains nothing; "
                          "pass --total-timesteps N (or --set ppo.n_timesteps=N) for PPO from scratch")
    if run.root.exists() and not resume and any(run.root.iterdir()):
        raise FileExistsError(f"out: {run.root} is not empty; pass --resume to continue it or use a new folder")
    run.root.mkdir(parents=True, exist_ok=True)
    run.write_config(cfg.as_dict())
    th.set_num_threads(int(t.torch_threads))
    book = EvalBook(run)
    clock = WallClock(run, t.time_budget_s)
    _note_session(run, t.seed)
    ck = run.latest_checkpoint() if resume else None

    def say(msg: str) -> None:
        line = f"{time.strftime('%H:%M:%S')} {msg}"
        log(line)
        with run.log.open("a") as fh:
            fh.write(line + "\n")

    def scored(tag: str, ckp: Path, what: str, timesteps: int = 0) -> dict:
        """Score a checkpoint on the eval suite, book it in evals.csv / best.zip and say so."""
        res = evaluate_checkpoint(ckp, cfg, run.eval_dir(tag), agent)
        best = book.record(tag, ckp, res, timesteps=timesteps)
        say(f"[eval] {what}: DS {res['ds']:.1f} RC {res['rc']:.1f} IS {res['is']:.3f}{' (best)' if best else ''}"
            f" in {res['eval_s']} s (run wall {clock.save():.0f} s)")
        return res

    model = None
    bc_final: Path | None = None
    if ck is None and bc_cfg.enabled:
        env = make_single_env(cfg.replace(reward=cfg.reward.replace(blocked_s=bc_cfg.blocked_s)))
        model = build_model(cfg, spaces_env(env), verbose=0, source=source, finetune=False)

        def after(k: int, _m) -> dict:
            if not t.eval_after_bc_iterations and k != bc_cfg.iterations - 1:
                return {}
            res = scored(f"bc_{k}", run.bc_iteration(k), f"bc iteration {k}")
            return {key: res[key] for key in ("ds", "rc", "is")}

        def after_anneal(path: Path, _m) -> dict:
            if not t.eval_after_bc_iterations:
                return {}
            res = scored(ANNEAL_TAG, path, "bc anneal")
            return {key: res[key] for key in ("ds", "rc", "is")}

        bc_state = run_dagger(model, env, bc_cfg, run, log=say, after_iteration=after, out_of_time=clock.out_of_time,
                              progress=None if progress is None else (lambda d, n: progress("bc", d, n)),
                              after_anneal=after_anneal)
        env.close()
        done = int(bc_state["done_iterations"])
        if done == 0:
            raise ValueError(f"train.time_budget_s: {t.time_budget_s:g} s was spent before the first DAgger iteration")
        bc_final = run.bc_anneal if "anneal" in bc_state else run.bc_iteration(done - 1)
        if n_total <= 0 or clock.out_of_time():
            atomic_write_bytes(run.final, bc_final.read_bytes())
            why = "n_timesteps is 0" if n_total <= 0 else f"the time budget of {t.time_budget_s:.0f} s is spent"
            say(f"[ppo] skipped: {why}; final.zip = {bc_final.name}; run wall {clock.save():.0f} s")
            return book.best or {}
    venv = make_vec_env(cfg)
    if ck is not None:
        say(f"[ppo] resuming from {ck}")
        model = load_model(ck, env=venv)
        if not getattr(model, "teacher_meta", None):
            model.teacher_meta = checkpoint_meta(cfg, source)
        reset = False
    else:
        fresh = build_model(cfg, venv, source=source)
        if model is not None:
            fresh.policy.load_state_dict(model.policy.state_dict())
            say(f"[ppo] warm start from {bc_final}")
        model = fresh
        reset = True
    model.set_logger(run_logger(run, t.verbose))
    remaining = max(n_total - (model.num_timesteps if not reset else 0), 0)
    say(f"[ppo] learning {remaining} steps ({model.num_timesteps} done), n_envs={cfg.ppo.n_envs}")
    t0 = time.perf_counter()
    start_steps = model.num_timesteps
    if remaining > 0:
        callbacks = [EpisodeStats(), *([] if progress is None else [StepProgress(lambda d, n: progress("ppo", d, n), n_total)]),
                     Checkpoints(t.checkpoint_freq, run, t.keep_checkpoints, clock.save, clock.spent, say),
                     Evaluations(t.eval_freq, run, lambda tag, ckp, steps: scored(tag, ckp, f"{steps} steps", steps))]
        model.learn(total_timesteps=remaining, callback=callbacks, reset_num_timesteps=reset, progress_bar=False)
    dt = time.perf_counter() - t0
    run.checkpoints.mkdir(parents=True, exist_ok=True)
    model.save(run.checkpoint(model.num_timesteps))
    model.save(run.final)
    say(f"[ppo] done: {model.num_timesteps - start_steps} steps in {dt:.0f} s "
        f"({(model.num_timesteps - start_steps) / max(dt, 1e-9):.1f} steps/s); run wall {clock.save():.0f} s")
    venv.close()
    return book.best or {}
