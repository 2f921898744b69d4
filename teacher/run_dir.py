"""The one owner of a run folder's paths: what a training run writes and its tools read.

Every file of a run is named here, so the trainer, ``select``, ``ship``, ``curves`` and a resume
agree on the layout without building paths by hand. ``name`` is the prefix of step checkpoints
(``roach`` for the teacher; a student passes its own)::

    RUN/config.yaml              the config the run trains (a resume reads it back)
    RUN/run.json  RUN/wall.json  sessions (command, commit, seed) and wall time over all sessions
    RUN/train.log                the run's log lines
    RUN/bc/state.json            DAgger progress; bc/iter_<k>.zip, bc/data_<k>.npz, bc/anneal.zip, bc/avg_<i>_<j>.zip
    RUN/checkpoints/<name>_<steps>_steps.zip    PPO checkpoints (the last few kept)
    RUN/logs/                    SB3's logger (progress.csv, TensorBoard)
    RUN/evals.csv  RUN/evals/<tag>/   every evaluation and its leaderboard folder (evals/<name>_<steps>_steps.zip)
    RUN/best.zip  RUN/best.json  the best checkpoint by validation DS
    RUN/selection/<tag>/  RUN/selection.json  RUN/selected.zip   ``teacher select``
    RUN/final.zip                the run's last policy
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import yaml

from tt_envs.fileio import atomic_write_bytes

__all__ = ["RunDir"]


class RunDir:
    """Paths (and small JSON / YAML reads and writes) of one run folder."""

    def __init__(self, root: str | Path, name: str = "roach") -> None:
        self.root = Path(root)
        self.name = str(name)
        self._step_re = re.compile(rf"{re.escape(self.name)}_(\d+)_steps\.zip$")

    def __repr__(self) -> str:
        return f"RunDir({str(self.root)!r}, name={self.name!r})"

    # --- top-level files ----------------------------------------------------------------------
    @property
    def config(self) -> Path:
        return self.root / "config.yaml"

    @property
    def sessions(self) -> Path:
        return self.root / "run.json"

    @property
    def wall(self) -> Path:
        return self.root / "wall.json"

    @property
    def log(self) -> Path:
        return self.root / "train.log"

    @property
    def evals_csv(self) -> Path:
        return self.root / "evals.csv"

    @property
    def best(self) -> Path:
        return self.root / "best.zip"

    @property
    def best_json(self) -> Path:
        return self.root / "best.json"

    @property
    def selected(self) -> Path:
        return self.root / "selected.zip"

    @property
    def selection_json(self) -> Path:
        return self.root / "selection.json"

    @property
    def final(self) -> Path:
        return self.root / "final.zip"

    @property
    def logs(self) -> Path:
        return self.root / "logs"

    @property
    def progress_csv(self) -> Path:
        return self.logs / "progress.csv"

    # --- folders of many files ---------------------------------------------------------------
    def eval_dir(self, tag: str) -> Path:
        return self.root / "evals" / tag

    def eval_checkpoint(self, steps: int) -> Path:
        return self.root / "evals" / f"{self.name}_{int(steps)}_steps.zip"

    def selection_dir(self, tag: str) -> Path:
        return self.root / "selection" / tag

    @property
    def checkpoints(self) -> Path:
        return self.root / "checkpoints"

    def checkpoint(self, steps: int) -> Path:
        return self.checkpoints / f"{self.name}_{int(steps)}_steps.zip"

    def step_checkpoints(self) -> list[tuple[int, Path]]:
        """``(steps, path)`` of the PPO checkpoints, oldest first."""
        d = self.checkpoints
        if not d.is_dir():
            return []
        return sorted((int(m.group(1)), f) for f in d.iterdir() if (m := self._step_re.search(f.name)))

    def latest_checkpoint(self) -> Path | None:
        cks = self.step_checkpoints()
        return cks[-1][1] if cks else None

    # --- the DAgger warm start ---------------------------------------------------------------
    @property
    def bc(self) -> Path:
        return self.root / "bc"

    @property
    def bc_state(self) -> Path:
        return self.bc / "state.json"

    def bc_iteration(self, k: int) -> Path:
        return self.bc / f"iter_{int(k)}.zip"

    def bc_data(self, k: int) -> Path:
        return self.bc / f"data_{int(k)}.npz"

    @property
    def bc_anneal(self) -> Path:
        return self.bc / "anneal.zip"

    def bc_average(self, first: int, last: int) -> Path:
        return self.bc / f"avg_{int(first)}_{int(last)}.zip"

    # --- reading and writing -----------------------------------------------------------------
    def read_json(self, path: Path) -> Any:
        """The JSON document at ``path`` (one of this run's files), None when it does not exist."""
        return json.loads(path.read_text()) if path.is_file() else None

    def write_json(self, path: Path, doc: Any) -> None:
        atomic_write_bytes(path, json.dumps(doc, indent=1).encode())

    def read_config(self) -> dict | None:
        """``config.yaml`` as a plain mapping (None when the run has none)."""
        return yaml.safe_load(self.config.read_text()) if self.config.is_file() else None

    def write_config(self, doc: dict) -> None:
        atomic_write_bytes(self.config, yaml.safe_dump(doc, sort_keys=False).encode())
