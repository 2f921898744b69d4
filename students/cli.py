"""``thinktwice student train|curves|ship|layers``."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Optional

import typer

from students.registry import config_for
from tt_data.integrity import check_collection
from tt_envs.config import parse_set_options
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
