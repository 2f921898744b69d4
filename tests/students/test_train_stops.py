"""Every stop of ``student train`` says what happened: SIGTERM (and Ctrl-C) finish the step, save the
state, print the step and the exact ``--resume`` command and exit 143 (130); ``--steps`` says the same
and exits 0; the resumed run goes on from the saved step."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import torch

ROOT = Path(__file__).resolve().parents[2]
#: the tiny TCP of test_tcp_student, many epochs so that the signal lands mid-run
SETS = ["model.backbone_depth=18", "model.backbone_width=8", "model.norm=group", "model.image_embed=32",
        "model.measurement_hidden=16", "model.dropout=0.0", "model.image.source_hw=[64,128]", "model.image.crop=[0,0,64,128]",
        "train.batch_size=8", "train.epochs=200", "train.num_workers=0", "train.torch_threads=1", "train.log_every_steps=1",
        "train.checkpoint_every_steps=1000", "train.val_fraction=0.2"]


def _cmd(demo: Path, run: Path) -> list[str]:
    argv = [sys.executable, "-m", "tt_cli.main", "student", "train", "--model", "tcp", "--data", str(demo), "--out", str(run)]
    for s in SETS:
        argv += ["--set", s]
    return argv


def _start(demo: Path, run: Path, *sets: str, **popen: object) -> subprocess.Popen:
    """``student train`` in a subprocess, returned once its log holds two steps (training is under way)."""
    argv = _cmd(demo, run)
    for s in sets:
        argv += ["--set", s]
    p = subprocess.Popen(argv, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)}, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True, **popen)
    log = run / "train_log.csv"
    t0 = time.monotonic()
    while not (log.is_file() and len(log.read_text().splitlines()) >= 3):  # header + 2 steps
        assert p.poll() is None and time.monotonic() - t0 < 180, p.communicate()[0] if p.poll() is not None else "no step in 180 s"
        time.sleep(0.2)
    return p


def _saved_step(run: Path) -> int:
    return int(torch.load(run / "state.pt", map_location="cpu", weights_only=False)["progress"]["step"])


def test_sigterm_saves_the_state_and_prints_the_resume_command(demo, tmp_path):
    run = tmp_path / "run"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    p = _start(demo, run)
    p.send_signal(signal.SIGTERM)
    out, _ = p.communicate(timeout=120)
    assert p.returncode == 143, out
    step = _saved_step(run)
    assert step >= 2
    line = next(x for x in out.splitlines() if x.startswith("stopped on SIGTERM"))
    assert f"at step {step} " in line and str(run / "state.pt") in line
    resume = line.split("continue with: ")[1]
    assert resume == f"thinktwice student train --model tcp --data {demo} --out {run} --resume"

    again = [sys.executable, "-m", "tt_cli.main", *resume.split()[1:], "--steps", "2"]  # the printed command
    r = subprocess.run(again, cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert _saved_step(run) == step + 2
    assert f"stopped after --steps 2 at step {step + 2} " in r.stdout and "--resume" in r.stdout


def test_a_stop_sent_to_the_process_group_saves_too(demo, tmp_path):
    """``pkill -f``, a terminal's Ctrl-C or a scheduler signal every process of the group, the DataLoader's
    worker included: the worker exits with status 0, so the main process finishes its step and saves as
    above instead of dying on a killed worker at the last periodic checkpoint."""
    run = tmp_path / "run"
    p = _start(demo, run, "train.num_workers=1", start_new_session=True)
    os.killpg(p.pid, signal.SIGTERM)
    out, _ = p.communicate(timeout=120)
    assert p.returncode == 143, out
    assert "DataLoader worker" not in out, out
    step = _saved_step(run)
    assert step >= 2
    line = next(x for x in out.splitlines() if x.startswith("stopped on SIGTERM"))
    assert f"at step {step} " in line


def test_a_loader_left_open_does_not_hang_the_interpreters_exit():
    """At exit, multiprocessing terminates every worker still alive (SIGTERM) and joins it; a loader whose
    iterator outlives its run (a traceback kept by ``pytest.raises`` holds one) must let that join end."""
    code = ("from torch.utils.data import DataLoader\n"
            "from students.train import worker_stop_handlers\n"
            "it = iter(DataLoader(list(range(100)), batch_size=2, num_workers=1, worker_init_fn=worker_stop_handlers))\n"
            "assert next(it).tolist() == [0, 1]\n"
            "KEEP = it\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)},
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def test_the_split_line_says_when_ten_percent_is_out_of_reach():
    import pytest

    from students.train import split_line
    from tt_data.dataset import split_episodes

    class Frames:  # what split_line reads of a student's frame set: len and base.episodes
        def __init__(self, episodes: int, frames: int) -> None:
            self.base = type("B", (), {"episodes": [None] * episodes})()
            self.n = frames

        def __len__(self) -> int:
            return self.n

    two = split_line(Frames(1, 40), Frames(1, 38), 0.1)
    assert two.startswith("split: 1 of 2 episodes are val (38 of 78 frames, 49 %") and "10 % is out of reach with 2 episodes" in two
    many = split_line(Frames(90, 900), Frames(10, 100), 0.1)
    assert "10 of 100 episodes" in many and "out of reach" not in many
    assert split_episodes(["a", "b"], 0.1) == (["a"], ["b"]) or split_episodes(["a", "b"], 0.1) == (["b"], ["a"])
    with pytest.raises(ValueError, match="1 episode: a split by episode needs at least 2"):
        split_episodes(["a"], 0.1)
    assert split_episodes(["a"], 0.0) == (["a"], [])
