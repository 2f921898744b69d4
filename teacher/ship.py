"""Shipping a trained teacher: the checkpoint into the package with its provenance file.

``thinktwice teacher ship RUN --eval EVAL_DIR ...`` copies a checkpoint of the run folder (default
``RUN/selected.zip`` when ``thinktwice teacher select RUN`` chose one (:mod:`teacher.select`), else
``RUN/best.zip``, the best by DS on the run's validation suite) to ``teacher/checkpoints/roach.zip``
and writes ``teacher/checkpoints/roach.provenance.json`` next to it with what a user needs to trust
and reproduce it: the training command(s) and commit(s) (``RUN/run.json``), the seed, the wall time
of the run (``RUN/wall.json``), the run's evaluations (``RUN/evals.csv``, ``RUN/best.json``), the
config, and the leaderboard results of the shipped file (``results.json`` of each ``--eval`` folder,
written by ``thinktwice eval --agent roach --suite S --out EVAL_DIR``). The sha256 in the provenance
file must match the shipped zip; a test checks it.
"""

from __future__ import annotations

import csv
import hashlib
import json
import time
from pathlib import Path
from typing import Any

import yaml

from tt_envs.fileio import atomic_write_bytes

__all__ = ["PACKAGED_CHECKPOINT", "PACKAGED_PROVENANCE", "MAX_SHIPPED_BYTES", "sha256_of", "suite_result", "ship"]

PACKAGED_CHECKPOINT = Path(__file__).resolve().parent / "checkpoints" / "roach.zip"
PACKAGED_PROVENANCE = PACKAGED_CHECKPOINT.with_name("roach.provenance.json")
MAX_SHIPPED_BYTES = 20 * 1024 * 1024  # the project's limit on a shipped checkpoint


def sha256_of(path: str | Path) -> str:
    h = hashlib.sha256()
    with Path(path).open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def suite_result(eval_dir: str | Path) -> dict[str, Any]:
    """The summary of one leaderboard run folder (its ``results.json``)."""
    d = Path(eval_dir)
    f = d / "results.json"
    if not f.is_file():
        raise FileNotFoundError(f"--eval: {f} does not exist (run `thinktwice eval --agent roach --suite S --out {d}`)")
    res = json.loads(f.read_text())
    g = res["global_record"]
    sc, meta, extras = g["scores"], res.get("meta") or {}, res.get("extras") or {}
    std = g.get("scores_std_dev") or {}
    return {
        "folder": str(d),
        "suite": meta.get("suite"),
        "agent": meta.get("agent"),
        "agent_config": meta.get("agent_config"),
        "ds": float(sc["score_composed"]),
        "rc": float(sc["score_route"]),
        "is": float(sc["score_penalty"]),
        "ds_std": std.get("score_composed"),
        "records": extras.get("records"),
        "entry_status": res.get("entry_status"),
        "driven_km": g.get("meta", {}).get("driven_km"),
        "infractions": g.get("meta", {}).get("infraction_counts"),
    }


def ship(run: str | Path, evals: list[str | Path], *, checkpoint: str | Path | None = None,
         dest: str | Path = PACKAGED_CHECKPOINT, note: str = "") -> dict[str, Any]:
    """Copy the run's checkpoint to ``dest`` and write ``<dest stem>.provenance.json``; returns it."""
    run = Path(run)
    if checkpoint is not None:
        src = Path(checkpoint)
    else:
        src = run / "selected.zip" if (run / "selected.zip").is_file() else run / "best.zip"
    if not src.is_file():
        raise FileNotFoundError(f"checkpoint: {src} does not exist")
    size = src.stat().st_size
    if size > MAX_SHIPPED_BYTES:
        raise ValueError(f"checkpoint: {src} is {size / 2**20:.1f} MiB, over the {MAX_SHIPPED_BYTES / 2**20:.0f} MiB limit")
    digest = sha256_of(src)
    results = [suite_result(e) for e in evals]
    for r in results:
        if r["agent"] != "roach":
            raise ValueError(f"--eval {r['folder']}: scored agent {r['agent']!r}, not 'roach'")
        ac = r["agent_config"]
        ck = ac.get("checkpoint") if isinstance(ac, dict) else ac
        scored = Path(ck) if ck else PACKAGED_CHECKPOINT
        if not scored.is_file() or sha256_of(scored) != digest:
            raise ValueError(f"--eval {r['folder']}: it scored {scored}, which is not {src} (missing or sha256 differ)")

    def _json(name: str) -> Any:
        f = run / name
        return json.loads(f.read_text()) if f.is_file() else None

    cfg_file = run / "config.yaml"
    cfg = yaml.safe_load(cfg_file.read_text()) if cfg_file.is_file() else None
    evals_csv = run / "evals.csv"
    curve = list(csv.DictReader(evals_csv.open())) if evals_csv.is_file() else []
    sessions = (_json("run.json") or {}).get("sessions", [])
    seed = None
    if cfg:
        (_k, hp), = cfg.items()
        seed = (hp.get("train") or {}).get("seed")
    prov = {
        "checkpoint": Path(dest).name,
        "sha256": digest,
        "bytes": size,
        "shipped": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
        "source": {"run": str(run), "checkpoint": str(src), "selected_by": _json("best.json"),
                   "selection": _json("selection.json")},
        "training": {
            "commands": [s.get("command") for s in sessions],
            "commits": [s.get("commit") for s in sessions],
            "seed": seed,
            "wall_time_s": (_json("wall.json") or {}).get("elapsed_s"),
            "machine": "2-core CPU (the project's dev machine), no GPU",
            "validation_curve": [{"tag": r["tag"], "timesteps": int(r["timesteps"] or 0),
                                  **{k: float(r[k]) for k in ("ds", "rc", "is")}} for r in curve],
        },
        "evaluation": results,
        "config": cfg,
        "note": note,
    }
    dest = Path(dest)
    atomic_write_bytes(dest, src.read_bytes())
    atomic_write_bytes(dest.with_name(dest.stem + ".provenance.json"), json.dumps(prov, indent=1).encode())
    return prov
