"""``thinktwice student train|curves|ship|diagnose|layers|decisions``."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Optional

import typer

from students.registry import config_for, student
from teacher.tools.diagnose import diagnose_suite, format_report, parse_expert_config
from teacher.val_suites import benchmarks_for
from tt_data.integrity import check_collection
from tt_envs.config import parse_json_object, parse_set_options
from tt_envs.fileio import atomic_write_bytes
from tt_envs.progress import ProgressCallback

student_app = typer.Typer(help="Train, plot, diagnose and ship the students (TCP, ThinkTwice).", no_args_is_help=True)


def hash_progress() -> ProgressCallback:
    """A ``progress(bytes_done, bytes_total)`` for :mod:`tt_data.integrity`, shown in MiB; it appears
    with the first hashed file and closes when the last is done."""
    return ProgressCallback("checking the data's sha256", "MiB", scale=1 / 2**20)


@student_app.command("train")
def train_cmd(
    model: str = typer.Option("tcp", "--model", "-m", help="tcp | thinktwice"),
    data: Path = typer.Option(..., "--data", "-d", help="a collection folder (thinktwice collect --out DATA)"),
    out: Path = typer.Option(..., "--out", "-o", help="the run folder"),
    preset: str = typer.Option("cpu", "--preset", "-p", help="cpu (this 2-core machine) or paper (SPEC sizes, a GPU)"),
    set_: Optional[list[str]] = typer.Option(None, "--set", help="override a config value, e.g. --set train.epochs=3"),
    resume: bool = typer.Option(False, "--resume", help="continue the run in --out with its stored config (--preset is ignored; "
                                "a --set equal to the stored value is a no-op, so the original command may be repeated; "
                                "only train.closed_loop_every, closed_loop_suite, wall_budget_s, num_workers, torch_threads, "
                                "log_every_steps, checkpoint_every_steps may change)"),
    steps: Optional[int] = typer.Option(None, "--steps", help="stop this session after N optimizer steps (resume later)"),
    trust_data: bool = typer.Option(False, "--trust-data", help="skip the sha256 check of every episode file before "
                                    "the first step (after `thinktwice data verify DATA`)"),
) -> None:
    """Train a student; resumable, DDP under torchrun, TensorBoard logs in OUT/tb."""
    with hash_progress() as check, ProgressCallback("train", "samples", close_when_done=False) as bar:

        def progress(done: float, total: float, rate: float, note: str) -> None:
            check.close()  # one display at a time: the data check is over once training reports
            bar(done, total, rate, note)

        kw = {"trust_data": trust_data, "data_progress": check, "progress": progress,
              "command": "thinktwice " + " ".join(sys.argv[1:])}
        if not trust_data:
            check(0, None)  # shown now: torch and the data take seconds to load before the first file is hashed
        from students.train import train  # torch

        over = parse_set_options(set_)
        if resume:  # the run's stored config; students.train.resume_config checks every --set against it
            train(model, config_for(model, preset), data, out, resume=True, resume_overrides=over, session_steps=steps, **kw)
        else:
            train(model, config_for(model, preset, over), data, out, session_steps=steps, **kw)


@student_app.command("curves")
def curves_cmd(run: Path = typer.Argument(..., help="a student run folder"),
               out: Optional[Path] = typer.Option(None, "--out", "-o", help="the PNG (default RUN/curves.png)")) -> None:
    """Loss curves (and closed-loop DS) of a run to a PNG."""
    from students.tools import curves  # torch, matplotlib

    typer.echo(f"wrote {curves(run, out).resolve()}")


@student_app.command("ship")
def ship_cmd(
    run: Path = typer.Argument(..., help="the run folder the checkpoint comes from"),
    eval_: list[Path] = typer.Option([], "--eval", "-e", help="leaderboard folder(s) that scored this checkpoint "
                                     "(required for a driving student; the perception backbone has none)"),
    checkpoint: Optional[Path] = typer.Option(None, "--checkpoint", help="default RUN/best.pt"),
    note: str = typer.Option("", "--note"),
) -> None:
    """Copy the checkpoint into the package (students/checkpoints/) with its provenance file."""
    from students.tools import ship  # torch

    prov = ship(run, eval_, checkpoint=checkpoint, note=note)
    typer.echo(f"shipped {prov['checkpoint']} ({prov['bytes'] / 2**20:.1f} MiB, sha256 {prov['sha256'][:12]})")


@student_app.command("diagnose")
def diagnose_cmd(
    checkpoint: Path = typer.Argument(..., help="a student checkpoint (RUN/best.pt)"),
    suite: str = typer.Option("teacher_val", "--suite", "-s", help="a validation suite of the training towns (town05's "
                              "suites are for reporting)"),
    benchmarks: Optional[Path] = typer.Option(None, "--benchmarks", help="benchmarks YAML (default: the teacher's for "
                                              "teacher_val / teacher_val_long, else the package's)"),
    out: Optional[Path] = typer.Option(None, "--out", "-o", help="write the full report (JSON, with each collision's history); "
                                       "thinktwice compare reads it"),
    workers: int = typer.Option(1, "--workers", "-j"),
    repetitions: int = typer.Option(1, "--repetitions", "-r"),
    route: Optional[list[str]] = typer.Option(None, "--route", help="only these route ids (repeatable)"),
    config: Optional[str] = typer.Option(None, "--config", help="more agent options as a JSON object (the checkpoint's "
                                         "is set from CHECKPOINT)"),
    expert: Optional[str] = typer.Option(None, "--expert", help="the shadow autopilot's config as JSON (default: the "
                                         "recipe's DAgger expert)"),
    window_s: float = typer.Option(3.0, "--window-s", help="seconds of history kept before each collision"),
    stall_s: float = typer.Option(10.0, "--stall-s", help="report standstills of the student at least this long"),
) -> None:
    """Drive the student with the teacher's DAgger expert riding along: for each collision and each long
    standstill, what each of them did (the teacher's ``diagnose``, for a student checkpoint)."""
    from students.checkpoint import load_model  # torch

    try:
        expert_config = parse_expert_config(expert)
        extra = parse_json_object(config, "--config", "agent options") or {}
    except ValueError as e:
        raise typer.BadParameter(str(e)) from e
    try:
        name = load_model(checkpoint)[0]
    except (FileNotFoundError, ValueError) as e:
        raise typer.BadParameter(str(e), param_hint="CHECKPOINT") from e
    agent = student(name).agent
    if agent is None:  # the perception backbone does not drive
        raise typer.BadParameter(f"{checkpoint} holds a {name!r} model, which does not drive (a tcp or thinktwice "
                                 "checkpoint does)", param_hint="CHECKPOINT")
    bench = benchmarks_for(suite, benchmarks)
    doc = diagnose_suite(agent, suite, agent_config={**extra, "checkpoint": str(checkpoint)},
                         expert_config=expert_config, repetitions=repetitions, workers=workers,
                         benchmarks_path=str(bench) if bench else None, window_s=window_s, stall_s=stall_s, route_ids=route)
    if out is not None:
        atomic_write_bytes(out, json.dumps(doc, indent=1).encode())
    typer.echo(format_report(doc))


@student_app.command("layers")
def layers_cmd(
    checkpoint: Path = typer.Argument(..., help="a thinktwice checkpoint (RUN/best.pt)"),
    data: Path = typer.Option(..., "--data", "-d", help="the collection it was trained on"),
    split: str = typer.Option("val", "--split", help="val | train | all (the checkpoint's own split)"),
    frames: int = typer.Option(480, "--frames", help="frames spread evenly over the split (0: all)"),
) -> None:
    """ThinkTwice's open-loop errors layer by layer: waypoints per horizon, controls, restarts."""
    from students.thinktwice.layers import format_layer_errors, layer_errors  # torch

    check_collection(data, progress=hash_progress())
    typer.echo(format_layer_errors(layer_errors(checkpoint, data, split=split, frames=frames or None)))


@student_app.command("decisions")
def decisions_cmd(
    checkpoint: Path = typer.Argument(..., help="a student checkpoint (RUN/best.pt)"),
    data: Path = typer.Option(..., "--data", "-d", help="the collection it was trained on"),
    split: str = typer.Option("val", "--split", help="val | train (the checkpoint's own split)"),
    frames: int = typer.Option(0, "--frames", help="at most this many frames of each kind, spread evenly (0: all)"),
) -> None:
    """The restart at standstill and the brake in motion, head and waypoints, against the teacher's."""
    from students.decisions import decision_report, format_decision_report  # torch

    check_collection(data, progress=hash_progress())
    typer.echo(format_decision_report(decision_report(checkpoint, data, split=split, frames=frames or None)))


@student_app.command("brake-ceiling")
def brake_ceiling_cmd(
    data: Path = typer.Option(..., "--data", "-d", help="a collection folder (its train split trains, its val split scores)"),
    out: Path = typer.Option(..., "--out", "-o", help="the run folder (report.json, state.pt)"),
    set_: Optional[list[str]] = typer.Option(None, "--set", help="override a value of BrakeCeilingConfig, e.g. "
                                             "--set backbone_from=students/checkpoints/perception.pt"),
    resume: bool = typer.Option(False, "--resume", help="continue the run in --out (the same --set options)"),
    steps: Optional[int] = typer.Option(None, "--steps", help="stop this session after N steps, a multiple of eval_every "
                                        "(resume later)"),
    test: Optional[list[Path]] = typer.Option(None, "--test", help="also score the final network on all of this collection "
                                              "(repeatable; e.g. a DAgger collection: the student's own states)"),
) -> None:
    """Train a classifier of the teacher's hard brakes against its go frames on the front image (or with the
    LiDAR: --set inputs=front+lidar): the recall at a fixed false-brake rate that the sensors offer a
    network of the student's size."""
    from students.brake_ceiling import FALSE_BRAKE_RATES, BrakeCeilingConfig, brake_ceiling  # torch

    for d in (data, *(test or ())):
        check_collection(d, progress=hash_progress())
    try:
        cfg = BrakeCeilingConfig.from_dict(parse_set_options(set_))
        report = brake_ceiling(data, out, cfg, resume=resume, session_steps=steps, tests=test or (), log=typer.echo)
    except (FileExistsError, FileNotFoundError, ValueError) as e:
        raise typer.BadParameter(str(e)) from e
    last = report["evaluations"][-1]
    typer.echo(f"val: {report['frames']['val_hard']} hard brakes ({report['events']['val_hard']} events), "
               f"{report['frames']['val_go']} go frames; AUC {last['val_auc']}; "
               + ", ".join(f"recall {last[f'recall_at_{r}']} at {r:.1%} false brakes" for r in FALSE_BRAKE_RATES))
