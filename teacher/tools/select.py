"""Choosing the checkpoint to ship: re-score a run's best few on the long validation suite.

A run keeps ``OUT/best.zip``, the best checkpoint by DS on ``train.eval_suite`` (``teacher_val``, 8
short routes, scored after every DAgger iteration). The maximum of a dozen noisy scores is biased
upward (the winner's curse) and short routes say little about the infraction rate per km that
decides long routes, so before shipping, :func:`select_checkpoint` re-scores the ``top`` checkpoints
of ``OUT/evals.csv`` on ``teacher_val_long`` (training towns, 1-2 km routes, :mod:`teacher.val_suites`)
and picks the best there. Still training towns only: the held-out town05 never takes part in a choice.

The anneal (``bc.anneal_updates``: ``OUT/bc/anneal.zip``, the run's final policy) is a candidate
whether or not its teacher_val DS is among the ``top``: it is the policy the recipe trains toward, and
one noisy 8-route score should not drop it.

``average_last=k`` adds one more candidate: the uniform average of the weights of the last ``k`` DAgger
iterations (:func:`average_checkpoints`, stochastic weight averaging over iterates). With a decaying
learning rate the late iterates sit close together and differ mostly by the noise of their last
updates, which an average cancels; the network has no normalisation layers, so averaging is exact.

Writes ``OUT/selection/<tag>/`` (resumable leaderboard folders), ``OUT/selection.json`` and
``OUT/selected.zip`` (all named by :class:`~teacher.run_dir.RunDir`), which :func:`teacher.tools.ship.ship`
takes by default.
"""

from __future__ import annotations

import csv
import time
from pathlib import Path
from typing import Any

from teacher.checkpoint import load_model, policy_state
from teacher.run_dir import RunDir
from teacher.val_suites import LONG_SUITE, TEACHER_BENCHMARKS
from tt_agents.registry import agent_factory
from tt_envs.fileio import atomic_write_bytes
from tt_leaderboard.runner import run_suite

__all__ = ["average_checkpoints", "select_checkpoint", "ANNEAL_TAG"]

#: the evals.csv tag of ``bc/anneal.zip`` (``bc.anneal_updates``), always a candidate when it exists
ANNEAL_TAG = "bc_anneal"


def average_checkpoints(paths: list[Path], out: str | Path) -> Path:
    """Write ``out``: the last of ``paths`` with its policy weights replaced by the mean over ``paths``."""
    import torch as th

    if not paths:
        raise ValueError("average_checkpoints: no checkpoints to average")
    states = [policy_state(p) for p in paths]
    keys = states[0].keys()
    for p, st in zip(paths, states):
        if st.keys() != keys or any(st[k].shape != states[0][k].shape for k in keys):
            raise ValueError(f"average_checkpoints: {p} has another architecture than {paths[0]}")
    mean = {k: th.stack([st[k].double() for st in states]).mean(0).to(states[0][k].dtype) for k in keys}
    model = load_model(paths[-1])
    model.policy.load_state_dict(mean)
    out = Path(out)
    tmp = out.with_name(out.name + ".tmp.zip")
    model.save(tmp)
    tmp.replace(out)
    return out


def select_checkpoint(run: str | Path | RunDir, *, top: int = 3, suite: str = LONG_SUITE, workers: int = 1,
                      benchmarks: str | Path = TEACHER_BENCHMARKS, average_last: int = 0,
                      agent: str = "roach") -> dict[str, Any]:
    """Re-score the run's ``top`` checkpoints by validation DS (and, with ``average_last``, the average
    of the last DAgger iterations) on ``suite`` with the agent ``agent``; returns ``selection.json``."""
    rd = run if isinstance(run, RunDir) else RunDir(run, name=agent)
    f = rd.evals_csv
    if not f.is_file():
        raise FileNotFoundError(f"run: {f} does not exist (no evaluations to select from)")
    if top < 1:
        raise ValueError(f"top: must be >= 1, got {top}")
    rows = sorted(csv.DictReader(f.open()), key=lambda r: -float(r["ds"]))  # stable: earlier first on ties
    picked, missing = [], []
    for r in rows:
        if len(picked) == top:
            break
        (picked if Path(r["checkpoint"]).is_file() else missing).append(r)
    if not picked:
        raise FileNotFoundError(f"run: none of the checkpoints in {f} exists any more")
    if average_last > 0:
        done = int((rd.read_json(rd.bc_state) or {}).get("done_iterations", 0))
        if done < average_last:
            raise ValueError(f"average_last: {average_last}, but {rd.bc} holds {done} finished DAgger iterations")
        its = list(range(done - average_last, done))
        avg = average_checkpoints([rd.bc_iteration(k) for k in its], rd.bc_average(its[0], its[-1]))
        picked.append({"tag": f"bc_avg_{its[0]}_{its[-1]}", "checkpoint": str(avg), "ds": None})
    if rd.bc_anneal.is_file() and all(r["tag"] != ANNEAL_TAG for r in picked):
        ds = next((r["ds"] for r in rows if r["tag"] == ANNEAL_TAG), None)
        picked.append({"tag": ANNEAL_TAG, "checkpoint": str(rd.bc_anneal), "ds": ds})
    t0 = time.perf_counter()
    candidates = []
    for r in picked:
        res = run_suite(agent_factory(agent, {"checkpoint": r["checkpoint"]}), suite, workers=workers,
                        out=str(rd.selection_dir(r["tag"])), resume=True, benchmarks_path=str(benchmarks))
        sc = res["global_record"]["scores"]
        candidates.append({"tag": r["tag"], "checkpoint": r["checkpoint"], "val_ds": None if r["ds"] is None else float(r["ds"]),
                           "ds": float(sc["score_composed"]), "rc": float(sc["score_route"]), "is": float(sc["score_penalty"]),
                           "infractions": res["global_record"]["meta"].get("infraction_counts", {})})
    best = max(candidates, key=lambda c: c["ds"])  # first of equals: the higher validation DS
    # (val_ds is None for the average, which no per-iteration evaluation scored)
    doc = {"suite": suite, "benchmarks": str(benchmarks), "top": top, "selected": best["tag"],
           "checkpoint": best["checkpoint"], "candidates": candidates,
           "skipped_missing": [r["tag"] for r in missing], "wall_s": round(time.perf_counter() - t0, 1)}
    atomic_write_bytes(rd.selected, Path(best["checkpoint"]).read_bytes())
    rd.write_json(rd.selection_json, doc)
    return doc
