"""Seconds from starting each long command to its first line of output, with output going to a file
(not a terminal): what a user who logs a job sees first, and when. Each command is stopped (SIGTERM)
once it has printed, so the whole check takes about a minute.

    python perf/bench_first_output.py [--data DATA]   # --data: also student train on that collection

Prints one line per command: the seconds and the line itself.
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def first_output(argv: list[str], limit_s: float = 60.0) -> tuple[float | None, str]:
    """(seconds to the first byte of stdout + stderr, the first line) of ``thinktwice ARGV``."""
    with tempfile.NamedTemporaryFile("w+", suffix=".log") as log:
        t0 = time.monotonic()
        proc = subprocess.Popen([sys.executable, "-m", "tt_cli.main", *argv], cwd=ROOT, stdout=log, stderr=subprocess.STDOUT,
                                env={**os.environ, "PYTHONPATH": str(ROOT)})
        first = None
        try:
            while time.monotonic() - t0 < limit_s and proc.poll() is None:
                if os.path.getsize(log.name) > 0:
                    first = time.monotonic() - t0
                    break
                time.sleep(0.05)
        finally:
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        log.seek(0)
        lines = log.read().splitlines()
        return first, (lines[0] if lines else "")


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--data", default=None, help="a collection, to time student train too")
    a = p.parse_args()
    tmp = Path(tempfile.mkdtemp())
    cmds = {
        "collect": ["collect", "--out", str(tmp / "c"), "--frames", "50"],
        "eval": ["eval", "--agent", "autopilot", "--suite", "smoke"],
        "routes generate": ["routes", "generate", "--town", "gen:5", "--n", "3", "--out", str(tmp / "routes")],
        "teacher train": ["teacher", "train", "--out", str(tmp / "teacher")],
    }
    if a.data:
        cmds["student train"] = ["student", "train", "--model", "tcp", "--data", a.data, "--out", str(tmp / "student"),
                                 "--set", "train.val_fraction=0"]
    for name, argv in cmds.items():
        s, line = first_output(argv)
        print(f"{name:16s} {'nothing in 60 s' if s is None else f'{s:5.1f} s'}  {line[:110]!r}")


if __name__ == "__main__":
    main()
