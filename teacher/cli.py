"""``thinktwice teacher ...``: train / resume the Roach-like teacher, evaluate, diagnose, export, select, ship.

``teacher_app`` is a ``typer.Typer()``; the main CLI mounts it with
``app.add_typer(teacher_app, name="teacher")``. Standalone: ``python -m teacher.cli train ...``.
Importing it does not import torch: :mod:`teacher.pipeline` and :mod:`teacher.policy` are imported by
the commands that run them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import numpy as np
import typer

from teacher.checkpoint import PACKAGED_CHECKPOINT, load_teacher
from teacher.run_dir import RunDir
from teacher.tools.curves import curve_lines
from teacher.tools.diagnose import diagnose_suite, format_report, parse_expert_config
from teacher.tools.select import select_checkpoint
from teacher.tools.ship import ship
from teacher.val_suites import benchmarks_for
from tt_agents.registry import agent_factory
from tt_envs.config import parse_set_options
from tt_envs.fileio import atomic_write_bytes
from tt_envs.progress import ProgressCallback, on_stop
from tt_leaderboard.runner import run_suite

teacher_app = typer.Typer(help="Train, select, evaluate, ship and diagnose the Roach-like teacher (privileged BEV expert).", no_args_is_help=True)


@teacher_app.command("train")
def train_cmd(
    out: Path = typer.Option(Path("runs/roach"), "--out", "-o", help="run folder (checkpoints, logs, evals, best.zip)"),
    config: Optional[Path] = typer.Option(None, "--config", "-c", help="YAML of config values (default teacher/configs/roach.yaml; on --resume the run's config.yaml)"),
    resume: bool = typer.Option(False, "--resume", help="continue the run in --out from its newest checkpoint"),
    total_timesteps: Optional[int] = typer.Option(None, "--total-timesteps", "-n", help="PPO steps (default: n_timesteps of the config)"),
    n_envs: Optional[int] = typer.Option(None, "--n-envs", help="SubprocVecEnv workers"),
    no_bc: bool = typer.Option(False, "--no-bc", help="skip the behaviour-cloning warm start (PPO from scratch, as Roach)"),
    set_: Optional[list[str]] = typer.Option(None, "--set", help="override a config value, e.g. --set bc.iterations=3"),
) -> None:
    """Train the teacher: BC warm start (DAgger from the autopilot), then PPO; resumable."""
    over = parse_set_options(set_)
    if n_envs is not None:
        over.setdefault("ppo", {})["n_envs"] = int(n_envs)
    if no_bc:
        over.setdefault("bc", {})["enabled"] = False
    phase = "ppo" if no_bc else "bc"  # the phase under way, for the stop line
    with (on_stop(lambda: train_stop_report(RunDir(out), phase)),
          ProgressCallback("teacher BC warm start (DAgger)", "ticks", close_when_done=False) as bc,
          ProgressCallback("teacher PPO", "steps", close_when_done=False) as ppo):

        def progress(now: str, done: float, total: float) -> None:
            nonlocal phase
            phase = now
            if now == "ppo":
                bc.close()
            (ppo if now == "ppo" else bc)(done, total)

        (ppo if no_bc else bc)(0, None)  # shown now: torch, the config and the envs take seconds to load
        from teacher.pipeline import train  # torch

        best = train(config, out, resume=resume, total_timesteps=total_timesteps, overrides=over or None, log=typer.echo,
                     progress=progress)
    typer.echo(json.dumps({"best": {k: best.get(k) for k in ("tag", "ds", "rc", "is", "checkpoint")}}, indent=1))


def train_stop_report(run: RunDir, phase: str) -> str:
    """What a stopped ``teacher train`` keeps, read from the run folder: the newest PPO checkpoint,
    else the last finished DAgger iteration (``bc/state.json``), which is where ``--resume`` goes on;
    the PPO steps or the DAgger iteration under way (``phase``: ``bc`` or ``ppo``) are not saved."""
    cks = run.step_checkpoints()
    if cks:
        steps, path = cks[-1]
        return f"the newest checkpoint is {path} ({steps:,} PPO steps), --resume goes on from it (the PPO steps since are not saved)"
    state = run.read_json(run.bc_state) or {}
    done = int(state.get("done_iterations", 0))
    if done == 0:
        if phase == "ppo":
            return "no PPO checkpoint yet, so nothing is saved: --resume starts PPO again from scratch"
        return "no DAgger iteration had finished, so nothing is saved yet: --resume starts with iteration 0"
    warm = run.bc_anneal if "anneal" in state else run.bc_iteration(done - 1)
    if phase == "ppo":
        return f"no PPO checkpoint yet, so the PPO steps so far are not saved: --resume starts PPO again from {warm}"
    bc = (run.read_config() or {}).get("bc") or {}
    iterations, anneals = int(bc.get("iterations", done + 1)), int(bc.get("anneal_updates", 1)) > 0
    if "anneal" in state or (done >= iterations and not anneals):
        return f"the DAgger warm start is saved ({warm}), --resume goes on to PPO"
    under_way = f"iteration {done}" if done < iterations else "the anneal"
    return f"DAgger iteration {done - 1} is the last saved ({warm}), --resume goes on with {under_way} (the one under way is not saved)"


@teacher_app.command("eval")
def eval_cmd(
    checkpoint: Path = typer.Argument(..., help="a teacher checkpoint zip"),
    suite: str = typer.Option("teacher_val", "--suite", "-s"),
    benchmarks: Optional[Path] = typer.Option(None, "--benchmarks", help="benchmarks YAML (default: teacher/configs/benchmarks_teacher.yaml for its suites teacher_val / teacher_val_long, else the package's)"),
    out: Optional[Path] = typer.Option(None, "--out", "-o"),
    workers: int = typer.Option(1, "--workers", "-j"),
    repetitions: Optional[int] = typer.Option(None, "--repetitions", "-r", help="default: the suite's"),
) -> None:
    """Score a checkpoint with the leaderboard runner (agent ``roach``)."""
    _check_checkpoint(checkpoint)
    bench = benchmarks_for(suite, benchmarks)
    res = run_suite(agent_factory("roach", {"checkpoint": str(checkpoint)}), suite, workers=workers, repetitions=repetitions,
                    out=str(out) if out else None, benchmarks_path=str(bench) if bench else None)
    sc = res["global_record"]["scores"]
    typer.echo(json.dumps({"suite": suite, "ds": sc["score_composed"], "rc": sc["score_route"], "is": sc["score_penalty"],
                           "infractions": res["global_record"]["meta"].get("infraction_counts")}, indent=1))


def _check_checkpoint(checkpoint: Path) -> None:
    """A missing checkpoint is a usage error here: the leaderboard runner would score every route as
    "Failed - Agent couldn't be set up" (CARLA's semantics) and report DS 0 with exit status 0."""
    if not checkpoint.is_file():
        raise typer.BadParameter(f"checkpoint: {checkpoint} is not a file", param_hint="CHECKPOINT")


@teacher_app.command("diagnose")
def diagnose_cmd(
    checkpoint: Path = typer.Argument(..., help="a teacher checkpoint zip"),
    suite: str = typer.Option("town05_long", "--suite", "-s"),
    benchmarks: Optional[Path] = typer.Option(None, "--benchmarks", help="as for eval"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="write the full report (JSON, with each collision's history)"),
    workers: int = typer.Option(1, "--workers", "-j"),
    repetitions: int = typer.Option(1, "--repetitions", "-r"),
    route: Optional[list[str]] = typer.Option(None, "--route", help="only these route ids (repeatable)"),
    expert: Optional[str] = typer.Option(None, "--expert", help="the shadow autopilot's config as JSON (default: the recipe's DAgger expert)"),
    window_s: float = typer.Option(3.0, "--window-s", help="seconds of history kept before each collision"),
    stall_s: float = typer.Option(10.0, "--stall-s", help="report standstills of the checkpoint at least this long"),
) -> None:
    """Drive the checkpoint with the DAgger expert riding along; for each collision and each long standstill,
    what each of them did."""
    try:
        expert_config = parse_expert_config(expert)
    except ValueError as e:
        raise typer.BadParameter(str(e)) from e
    _check_checkpoint(checkpoint)
    bench = benchmarks_for(suite, benchmarks)
    doc = diagnose_suite("roach", suite, agent_config={"checkpoint": str(checkpoint)}, expert_config=expert_config,
                         repetitions=repetitions, workers=workers, benchmarks_path=str(bench) if bench else None,
                         window_s=window_s, stall_s=stall_s, route_ids=route)
    if out is not None:
        atomic_write_bytes(out, json.dumps(doc, indent=1).encode())
    typer.echo(format_report(doc))


@teacher_app.command("export")
def export_cmd(
    checkpoint: Path = typer.Argument(..., help="a teacher checkpoint zip"),
    frames: Path = typer.Argument(..., help=".npz with 'bev' (N, 15, H, W) uint8 and 'state' (N, 6)"),
    out: Path = typer.Option(..., "--out", "-o", help="output .npz (action, value, alpha, beta, feature, map0..map5)"),
) -> None:
    """Teacher outputs for a batch of frames (the distillation targets)."""
    from teacher.policy import export_features  # torch

    t = load_teacher(checkpoint)
    z = np.load(frames)
    res = export_features(t.policy, z["bev"], z["state"])
    maps = res.pop("maps")
    out.parent.mkdir(parents=True, exist_ok=True)  # np.savez does not make it
    np.savez(out, **res, **{f"map{i}": m for i, m in enumerate(maps)})
    typer.echo(f"wrote {out}: " + ", ".join(f"{k} {tuple(v.shape)}" for k, v in res.items()) + ", maps " + ", ".join(str(tuple(m.shape[1:])) for m in maps))


@teacher_app.command("ship")
def ship_cmd(
    run: Path = typer.Argument(..., help="the run folder the checkpoint comes from"),
    eval_: list[Path] = typer.Option(..., "--eval", "-e", help="leaderboard folder(s) that scored this checkpoint (thinktwice teacher eval ... --out DIR)"),
    checkpoint: Optional[Path] = typer.Option(None, "--checkpoint", help="default: RUN/selected.zip (teacher select), else RUN/best.zip"),
    dest: Optional[Path] = typer.Option(None, "--dest", help="default: the package's teacher/checkpoints/roach.zip"),
    note: str = typer.Option("", "--note", help="free text for the provenance file"),
) -> None:
    """Copy a checkpoint into the package with its provenance file (command, seed, commit, wall time, results)."""
    prov = ship(run, list(eval_), checkpoint=checkpoint, dest=dest or PACKAGED_CHECKPOINT, note=note)
    typer.echo(f"shipped {prov['source']['checkpoint']} -> {dest or PACKAGED_CHECKPOINT} ({prov['bytes'] / 2**20:.1f} MiB)")
    for r in prov["evaluation"]:
        typer.echo(f"  {r['suite']}: DS {r['ds']:.2f} RC {r['rc']:.2f} IS {r['is']:.3f} ({r['records']} records)")


@teacher_app.command("select")
def select_cmd(
    run: Path = typer.Argument(..., help="a run folder (its evals.csv and checkpoints)"),
    top: int = typer.Option(3, "--top", help="how many of the best checkpoints by validation DS to re-score"),
    suite: str = typer.Option("teacher_val_long", "--suite", "-s", help="a suite of teacher/configs/benchmarks_teacher.yaml"),
    workers: int = typer.Option(1, "--workers", "-j"),
    average_last: int = typer.Option(0, "--average-last", help="also score the weight average of the last N DAgger iterations"),
) -> None:
    """Re-score the run's best checkpoints on the long validation suite; RUN/selected.zip is the winner."""
    doc = select_checkpoint(run, top=top, suite=suite, workers=workers, average_last=average_last)
    for c in doc["candidates"]:
        val = "-" if c["val_ds"] is None else f"{c['val_ds']:.1f}"
        typer.echo(f"  {c['tag']:>10}: {suite} DS {c['ds']:.2f} RC {c['rc']:.2f} IS {c['is']:.3f} (validation DS {val})")
    typer.echo(f"selected {doc['selected']} -> {RunDir(run).selected}")


@teacher_app.command("curves")
def curves_cmd(
    out: Path = typer.Argument(Path("runs/roach"), help="a run folder"),
    every: int = typer.Option(5, "--every", help="print every n-th PPO log row"),
) -> None:
    """The run's evaluations (evals.csv) and PPO training curve (logs/progress.csv), as text."""
    for line in curve_lines(RunDir(out), every):
        typer.echo(line)


if __name__ == "__main__":
    teacher_app()
