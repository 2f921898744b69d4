"""The DAgger loop: collect, aggregate, update, per iteration; then the anneal; resumable from ``RUN/bc``.

Iteration ``k`` collects ``bc.steps_per_iter`` ticks with the expert driving a share
``beta0 · beta_decay**k`` of the episodes (:func:`teacher.dagger.collect.collect`), aggregates them,
and runs ``updates_per_iter`` Adam steps on the whole aggregate at a rate decaying geometrically from
``lr`` to ``lr_final`` over the iterations (a constant rate kept moving the policy as much late as
early, which showed as large score swings between iterations). Each iteration's randomness comes
from ``(bc.seed, k)`` alone, so a resumed run collects what an uninterrupted one does.

After the last iteration (or when the time budget stops the loop), ``bc.anneal_updates`` more steps
on the final aggregate at a rate falling along a half cosine to ``anneal_lr_final`` settle the policy
on the aggregate's fit rather than on the noise of its last large steps; ``bc/anneal.zip`` is then
the warm start's policy.

Files (:class:`teacher.run_dir.RunDir`): ``bc/iter_k.zip`` and ``bc/data_k.npz`` after each iteration
(the previous aggregate is deleted once ``bc/state.json`` points past it), ``bc/anneal.zip``.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from teacher.checkpoint import load_policy_weights
from teacher.config import BCConfig
from teacher.dagger.collect import collect
from teacher.dagger.store import FrameStore
from teacher.dagger.update import optimizer_of, run_updates, use_bf16
from teacher.run_dir import RunDir
from tt_agents.registry import load_agent

__all__ = ["ANNEAL_TIME_MARGIN", "run_dagger", "iteration_lr", "anneal_lr", "anneal_estimate_s"]

#: headroom on the anneal's time estimate: measured anneals ran ~30 % slower per update than the last
#: iteration's updates, and their evaluation longer
ANNEAL_TIME_MARGIN = 1.3


def iteration_lr(cfg: BCConfig, k: int) -> float:
    """Adam's rate in iteration ``k``: ``lr`` decayed geometrically to ``lr_final`` at the last iteration."""
    if cfg.lr_final is None or cfg.iterations <= 1:
        return float(cfg.lr)
    frac = min(max(k / (cfg.iterations - 1), 0.0), 1.0)
    return float(cfg.lr) * (float(cfg.lr_final) / float(cfg.lr)) ** frac


def anneal_lr(lr_start: float, lr_end: float, n: int, u: int) -> float:
    """The anneal's rate at update ``u`` of ``n``: a half cosine from ``lr_start`` (u = 0) to ``lr_end`` (u = n − 1)."""
    frac = u / (n - 1) if n > 1 else 1.0
    return float(lr_end + 0.5 * (lr_start - lr_end) * (1.0 + np.cos(np.pi * frac)))


def anneal_estimate_s(cfg: BCConfig, history: list[dict]) -> float:
    """Seconds to keep for the anneal, judged by the last iteration in ``history``: its updates at that
    iteration's pace, plus what it spent beyond collecting and updating (saving, the evaluation), times
    :data:`ANNEAL_TIME_MARGIN`."""
    if cfg.anneal_updates <= 0 or not history:
        return 0.0
    rec = history[-1]
    per_update = float(rec["train_s"]) / max(int(rec["updates"]), 1)
    overhead = max(float(rec.get("wall_s", 0.0)) - float(rec["collect_s"]) - float(rec["train_s"]), 0.0)
    return ANNEAL_TIME_MARGIN * (cfg.anneal_updates * per_update + overhead)


def _mean_tail(agg: dict[str, list[float]]) -> dict[str, float]:
    return {key: round(float(np.mean(v[-100:])), 4) for key, v in agg.items()}


def run_dagger(model, env, cfg: BCConfig, run: RunDir | str | Path, *, log: Callable[[str], None] = print,
               after_iteration: Callable[[int, Any], dict | None] | None = None,
               out_of_time: Callable[[float], bool] | None = None,
               after_anneal: Callable[[Path, Any], dict | None] | None = None,
               progress: Callable[[float, float], None] | None = None) -> dict:
    """DAgger warm start of ``model.policy`` (see the module docstring); returns ``bc/state.json``'s document.

    ``out_of_time(estimate_s)`` is asked before each iteration with the previous iteration's wall time
    plus the anneal's estimate (:func:`anneal_estimate_s`); when it answers True the iterations stop there
    (``state["stopped"] = "time_budget"``). Then, with ``bc.anneal_updates``, the anneal runs (once, unless
    its own estimate overruns) and writes ``bc/anneal.zip``; ``after_anneal(path, model)`` adds to its record.
    A resume after the anneal loads ``anneal.zip`` into the policy and returns: the warm start is over.
    ``progress(ticks_done, ticks_total)`` follows the collection ticks of all iterations.
    """
    rd = run if isinstance(run, RunDir) else RunDir(run)
    rd.bc.mkdir(parents=True, exist_ok=True)
    state = rd.read_json(rd.bc_state) or {"done_iterations": 0, "history": []}
    policy = model.policy
    start = int(state["done_iterations"])
    if "anneal" in state:
        # the warm start ended with its anneal: its policy is the run's BC policy (PPO warm-starts from it),
        # and neither iterations nor the aggregate are needed again
        _resume_weights(policy, rd.bc_anneal, rd)
        log(f"[bc] resumed after the anneal ({rd.bc_anneal})")
        return state
    if start > 0:
        _resume_weights(policy, rd.bc_iteration(start - 1), rd)
        store = FrameStore.load(rd.bc_data(start - 1))
        log(f"[bc] resumed after iteration {start - 1} ({len(store)} frames)")
    else:
        store = FrameStore(env.observation_space["bev"].shape)
    if start >= cfg.iterations:
        return _anneal(model, store, optimizer_of(policy, cfg), cfg, state, rd, log, after_anneal, out_of_time)
    optimizer = optimizer_of(policy, cfg)
    expert_config = dict(cfg.expert_config)
    expert_factory = lambda: load_agent(cfg.expert, dict(expert_config))  # noqa: E731
    last_s = float(state["history"][-1].get("wall_s", 0.0)) if state["history"] else 0.0
    bf16 = use_bf16(cfg)
    log(f"[bc] updates in {'bf16 autocast' if bf16 else 'float32'} (autocast_bf16={cfg.autocast_bf16!r})")
    if progress is not None:
        progress(start * cfg.steps_per_iter, cfg.iterations * cfg.steps_per_iter)
    for k in range(start, cfg.iterations):
        if out_of_time is not None and out_of_time(last_s + anneal_estimate_s(cfg, state["history"])):
            state["stopped"] = "time_budget"
            log(f"[bc] time budget: stopping before iteration {k} (the last one took {last_s:.0f} s)")
            break
        beta = cfg.beta0 * cfg.beta_decay**k
        lr = iteration_lr(cfg, k)
        for group in optimizer.param_groups:
            group["lr"] = lr
        t0 = time.perf_counter()
        rng = np.random.default_rng([cfg.seed, k])
        policy.set_training_mode(False)
        on_tick = None if progress is None else (
            lambda s, k=k: progress(k * cfg.steps_per_iter + min(s, cfg.steps_per_iter), cfg.iterations * cfg.steps_per_iter))
        stats = collect(env, model, expert_factory, cfg.steps_per_iter, beta, cfg, rng, store, log,
                        seed=int(rng.integers(2**31)), on_tick=on_tick)
        store.trim(cfg.max_frames)
        t1 = time.perf_counter()
        n_up = cfg.first_updates if (k == 0 and cfg.first_updates) else cfg.updates_per_iter
        agg = run_updates(policy, optimizer, store, cfg, rng, n_up, log=log, tag=f"iter {k}")
        t2 = time.perf_counter()
        rec = {
            "iteration": k,
            "beta": beta,
            "lr": lr,
            "frames": len(store),
            "collect_s": round(t1 - t0, 1),
            "train_s": round(t2 - t1, 1),
            "ticks_per_s": round(stats["ticks"] / max(t1 - t0, 1e-9), 1),
            "updates": n_up,
            "bf16": bf16,
            "episodes": stats["episodes"],
            "expert_episodes": stats["expert_episodes"],
            "reasons": stats["reasons"],
            "blocked_hold": stats["blocked_hold"],
            "completion": round(stats["completion"], 3),
            **_mean_tail(agg),
        }
        model.save(rd.bc_iteration(k))
        store.save(rd.bc_data(k))
        if after_iteration is not None:
            rec.update(after_iteration(k, model) or {})
        rec["wall_s"] = last_s = round(time.perf_counter() - t0, 1)
        state["done_iterations"] = k + 1
        state["history"].append(rec)
        state.pop("anneal", None)  # a resumed run that iterates on anneals again after its new last iteration
        rd.write_json(rd.bc_state, state)
        prev = rd.bc_data(k - 1)  # only once the state points past it
        if prev.exists():
            prev.unlink()
        log(f"[bc] iteration {k}: " + json.dumps(rec))
    return _anneal(model, store, optimizer, cfg, state, rd, log, after_anneal, out_of_time)


def _resume_weights(policy, path: Path, rd: RunDir) -> None:
    if not path.is_file():
        raise FileNotFoundError(f"{rd.bc_state}: the resume needs {path}, which is missing")
    load_policy_weights(policy, path)


def _anneal(model, store: FrameStore, optimizer, cfg: BCConfig, state: dict, rd: RunDir, log: Callable[[str], None],
            after_anneal: Callable[[Path, Any], dict | None] | None, out_of_time: Callable[[float], bool] | None) -> dict:
    """The consolidation updates after the last iteration (``bc.anneal_updates``); ``state["anneal"]`` records them."""
    n = int(cfg.anneal_updates)
    done = int(state["done_iterations"])
    if n <= 0 or done == 0:
        return state
    if out_of_time is not None and out_of_time(anneal_estimate_s(cfg, state["history"])):
        log(f"[bc] time budget: no anneal ({n} updates) after iteration {done - 1}")
        return state
    lr_start, lr_end = float(state["history"][-1]["lr"]), float(cfg.anneal_lr_final)
    t0 = time.perf_counter()
    rng = np.random.default_rng([cfg.seed, done, 1])  # not an iteration's stream ([seed, k])
    agg = run_updates(model.policy, optimizer, store, cfg, rng, n, log=log, tag="anneal",
                      lr_of=lambda u: anneal_lr(lr_start, lr_end, n, u))
    t1 = time.perf_counter()
    path = rd.bc_anneal
    model.save(path)
    rec: dict[str, Any] = {"from_iteration": done - 1, "updates": n, "lr_start": lr_start, "lr_end": lr_end,
                           "frames": len(store), "train_s": round(t1 - t0, 1), **_mean_tail(agg)}
    if after_anneal is not None:
        rec.update(after_anneal(path, model) or {})
    rec["wall_s"] = round(time.perf_counter() - t0, 1)
    state["anneal"] = rec
    rd.write_json(rd.bc_state, state)
    log("[bc] anneal: " + json.dumps(rec))
    return state
