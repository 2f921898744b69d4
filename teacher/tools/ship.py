"""Shipping a trained checkpoint: into the package, with its provenance file.

``thinktwice teacher ship RUN --eval EVAL_DIR ...`` copies a checkpoint of the run folder (default
``RUN/selected.zip`` when ``thinktwice teacher select RUN`` chose one, else ``RUN/best.zip``, the best
by DS on the run's validation suite) to ``dest`` (the teacher's: ``teacher/checkpoints/roach.zip``) and
writes ``<dest stem>.provenance.json`` next to it with what a user needs to trust and reproduce it: the
training command(s) and commit(s), the seed, the run's wall time, its evaluations, its config, and the
leaderboard results of the shipped file (``results.json`` of each ``--eval`` folder, written by
``thinktwice eval --agent AGENT --suite S --out EVAL_DIR``), which must have scored these very bytes.
Nothing here is teacher-specific: a student ships with its own ``agent`` name and ``dest``.
"""

from __future__ import annotations

import csv
import json
import time
from pathlib import Path
from typing import Any

from teacher.checkpoint import PACKAGED_CHECKPOINT
from teacher.run_dir import RunDir
from tt_envs.fileio import atomic_write_bytes, sha256_file
from tt_envs.provenance import session_machines

__all__ = ["PACKAGED_PROVENANCE", "MAX_SHIPPED_BYTES", "suite_result", "scored_results", "ship"]

PACKAGED_PROVENANCE = PACKAGED_CHECKPOINT.with_name("roach.provenance.json")
MAX_SHIPPED_BYTES = 20 * 1024 * 1024  # the project's limit on a shipped checkpoint


def suite_result(eval_dir: str | Path, agent: str = "roach") -> dict[str, Any]:
    """The summary of one leaderboard run folder (its ``results.json``)."""
    d = Path(eval_dir)
    f = d / "results.json"
    if not f.is_file():
        raise FileNotFoundError(f"--eval: {f} does not exist (run `thinktwice eval --agent {agent} --suite S --out {d}`)")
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


def scored_results(evals: list[str | Path], agent: str, src: Path, digest: str,
                   default_checkpoint: str | Path | None) -> list[dict[str, Any]]:
    """The :func:`suite_result` of each ``--eval`` folder, each checked to have scored agent ``agent``
    on the file of sha256 ``digest`` (an eval without a checkpoint in its agent config scored
    ``default_checkpoint``, the agent's packaged one)."""
    results = [suite_result(e, agent) for e in evals]
    for r in results:
        if r["agent"] != agent:
            raise ValueError(f"--eval {r['folder']}: scored agent {r['agent']!r}, not {agent!r}")
        ac = r["agent_config"]
        ck = ac.get("checkpoint") if isinstance(ac, dict) else ac
        scored = Path(ck) if ck else (Path(default_checkpoint) if default_checkpoint else None)
        if scored is None or not scored.is_file() or sha256_file(scored) != digest:
            raise ValueError(f"--eval {r['folder']}: it scored {scored}, which is not {src} (missing or sha256 differ)")
    return results


def ship(run: str | Path | RunDir, evals: list[str | Path], *, checkpoint: str | Path | None = None,
         dest: str | Path = PACKAGED_CHECKPOINT, note: str = "", agent: str = "roach",
         default_checkpoint: str | Path | None = PACKAGED_CHECKPOINT) -> dict[str, Any]:
    """Copy the run's checkpoint to ``dest`` and write ``<dest stem>.provenance.json``; returns it.

    Each ``--eval`` folder must have scored agent ``agent`` on exactly these bytes (an eval without a
    checkpoint in its agent config scored ``default_checkpoint``, the agent's packaged one)."""
    rd = run if isinstance(run, RunDir) else RunDir(run, name=agent)
    if checkpoint is not None:
        src = Path(checkpoint)
    else:
        src = rd.selected if rd.selected.is_file() else rd.best
    if not src.is_file():
        raise FileNotFoundError(f"checkpoint: {src} does not exist")
    size = src.stat().st_size
    if size > MAX_SHIPPED_BYTES:
        raise ValueError(f"checkpoint: {src} is {size / 2**20:.1f} MiB, over the {MAX_SHIPPED_BYTES / 2**20:.0f} MiB limit")
    digest = sha256_file(src)
    results = scored_results(evals, agent, src, digest, default_checkpoint)
    cfg = rd.read_config()
    curve = list(csv.DictReader(rd.evals_csv.open())) if rd.evals_csv.is_file() else []
    sessions = (rd.read_json(rd.sessions) or {}).get("sessions", [])
    seed = ((cfg or {}).get("train") or {}).get("seed")
    prov = {
        "checkpoint": Path(dest).name,
        "sha256": digest,
        "bytes": size,
        "shipped": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
        "source": {"run": str(rd.root), "checkpoint": str(src), "selected_by": rd.read_json(rd.best_json),
                   "selection": rd.read_json(rd.selection_json)},
        "training": {
            "commands": [s.get("command") for s in sessions],
            "commits": [s.get("commit") for s in sessions],
            "seed": seed,
            "wall_time_s": (rd.read_json(rd.wall) or {}).get("elapsed_s"),
            "machines": session_machines(sessions),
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
