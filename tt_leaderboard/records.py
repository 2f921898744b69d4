"""The records folder of a run (``OUT/records/``): writing, resuming and merging records.

Records are written atomically as they finish (a torn write never is a record, and a leftover
``.name.tmp`` file of a killed write is not one), so a killed run loses at most the records in flight.
Each record carries its agent, agent-config digest, suite digest, route, repetition and seed; resume
(:func:`resumable_records`) and :func:`merge_results` refuse records made under anything else
(:class:`RecordMismatchError`), and on resume an unreadable record is moved aside to
``OUT/records_unreadable/`` and run again. :func:`write_results` writes a run's ``results.json`` and
``summary.md``.
"""

from __future__ import annotations

import json
import os
import time
from pathlib import Path
from typing import Any, Callable

from tt_envs.fileio import atomic_write_bytes
from tt_envs.leaderboard.scoring import aggregate, summary_markdown
from tt_leaderboard.route import FAIL_SIMULATION, Job

RECORDS_DIR = "records"
UNREADABLE_DIR = "records_unreadable"
#: top-level keys every record has (anything else in ``records/`` is not a record)
RECORD_KEYS = ("index", "route_id", "status", "infractions", "scores", "meta")


class RecordMismatchError(ValueError):
    """Records in an output folder were made under another agent, config, suite or route."""


def record_files(records_dir: Path) -> list[Path]:
    """The record files of a folder (leftover ``.name.tmp`` files of a killed write are not records)."""
    return sorted(p for p in records_dir.iterdir() if not p.name.startswith("."))


def check_writable(folder: Path) -> None:
    """Create ``folder`` and write a probe file into it, so that an unwritable ``out`` is a
    ``PermissionError`` before the first route runs, not after it."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = atomic_write_bytes(folder / ".write-probe", b"")
        probe.unlink()
    except OSError as e:
        raise PermissionError(f"out: cannot write records to {folder}: {e.strerror or e}") from e


def _record_problem(rec: dict, expect: dict[str, Any], filename: str | None = None) -> str | None:
    """Why ``rec`` is not a record of this run (``expect``: agent, config digest, suite, digest), or None."""
    meta = rec.get("meta", {})
    for key, want in expect.items():
        if meta.get(key) != want:
            return f"{key} is {meta.get(key)!r}, this run's is {want!r}"
    if filename is not None:
        try:
            name = Job(int(rec["index"]), str(rec["route_id"]), int(meta["repetition"]), int(meta["seed"])).filename
        except (KeyError, TypeError, ValueError):
            return "it lacks its index, route, repetition or seed"
        if name != filename:
            return f"its content (index {rec['index']}, route {rec['route_id']}, repetition {meta['repetition']}) belongs in {name}"
    return None


def resumable_records(out_dir: Path, jobs: list[Job], expect: dict[str, Any], say: Callable[[str], None]) -> dict[int, dict]:
    """The finished records of ``jobs`` in ``out_dir``; unreadable ones are moved aside (to be run
    again); a record of another agent / config / suite / route is a :class:`RecordMismatchError`."""
    records_dir = out_dir / RECORDS_DIR
    by_name = {j.filename: j for j in jobs}
    done: dict[int, dict] = {}
    moved: list[str] = []
    problems: list[str] = []
    for f in record_files(records_dir):
        rec = _read_record(f)
        if rec is None:
            aside = out_dir / UNREADABLE_DIR / f"{f.name}.{time.strftime('%Y%m%d-%H%M%S')}"
            aside.parent.mkdir(parents=True, exist_ok=True)
            os.replace(f, aside)
            moved.append(f.name)
            continue
        job = by_name.get(f.name)
        why = "it is not a record of this suite / shard" if job is None else _record_problem(rec, expect, f.name)
        if why is None and (rec["meta"].get("seed") != job.seed):
            why = f"seed is {rec['meta'].get('seed')!r}, this run's is {job.seed}"
        if why is not None:
            problems.append(f"{f}: {why}")
            continue
        done[job.index] = rec
    if problems:
        raise RecordMismatchError("resume: records made under another run; use a new --out folder or remove them:\n  "
                                  + "\n  ".join(problems[:5]) + (f"\n  ... and {len(problems) - 5} more" if len(problems) > 5 else ""))
    if moved:
        say(f"resume: {len(moved)} unreadable record(s) moved to {out_dir / UNREADABLE_DIR} and run again: {', '.join(moved[:5])}")
    return done


def write_results(out_dir: Path, results: dict) -> None:
    """Write the LB 1.0 ``results`` of a run to ``out_dir/results.json`` and its ``summary.md`` (atomically)."""
    atomic_write_bytes(out_dir / "results.json", json.dumps(results, indent=1).encode())
    atomic_write_bytes(out_dir / "summary.md", summary_markdown(results).encode())


def merge_results(out: str | Path, inputs: list[str | Path], total: int | None = None) -> dict:
    """Merge the record folders of shards into one LB 1.0 result in ``out``.

    Every record must be readable, lie under its own file name, and share the first one's agent,
    agent-config digest, suite and suite digest; two shards may hold the same record only if it is
    identical. Anything else is a :class:`RecordMismatchError` naming the files."""
    records: dict[int, tuple[dict, Path]] = {}
    meta = None
    expect: dict[str, Any] | None = None
    problems: list[str] = []
    for d in inputs:
        d = Path(d)
        if not (d / RECORDS_DIR).is_dir():
            problems.append(f"{d}: no {RECORDS_DIR}/ folder")
            continue
        for f in record_files(d / RECORDS_DIR):
            rec = _read_record(f)
            if rec is None:
                problems.append(f"{f}: not a readable record")
                continue
            if expect is None:
                expect = {k: rec["meta"].get(k) for k in ("agent", "agent_config_digest", "suite", "suite_digest")}
            why = _record_problem(rec, expect, f.name)
            if why is None and int(rec["index"]) in records and _strip_timing(records[int(rec["index"])][0]) != _strip_timing(rec):
                why = f"it differs from {records[int(rec['index'])][1]}, which holds the same record"
            if why is not None:
                problems.append(f"{f}: {why}")
                continue
            records.setdefault(int(rec["index"]), (rec, f))
        res = d / "results.json"
        if meta is None and res.exists():
            meta = json.loads(res.read_text()).get("meta")
    if problems:
        raise RecordMismatchError("merge: these records cannot be merged:\n  " + "\n  ".join(problems[:5])
                                  + (f"\n  ... and {len(problems) - 5} more" if len(problems) > 5 else ""))
    if not records:
        raise ValueError(f"merge: no records found under {', '.join(map(str, inputs))}")
    out_dir = Path(out)
    (out_dir / RECORDS_DIR).mkdir(parents=True, exist_ok=True)
    for rec, f in records.values():
        atomic_write_bytes(out_dir / RECORDS_DIR / f.name, json.dumps(rec, indent=1).encode())
    ordered = [records[k][0] for k in sorted(records)]
    results = aggregate(ordered, total if total is not None else len(ordered), entry_status_hint=entry_hint(ordered))
    results["meta"] = {**(meta or {}), **(expect or {}), "shard": None, "merged_from": [str(p) for p in inputs]}
    write_results(out_dir, results)
    return results


def entry_hint(records: list[dict]) -> str | None:
    """A simulation crash makes the entry "Crashed" (LB 1.0 stops there; we record it and go on)."""
    return "Crashed" if any(r.get("status") == "Failed - " + FAIL_SIMULATION for r in records) else None


def _strip_timing(rec: dict) -> dict:
    """A record without its wall-clock fields (the same drive twice differs only in those)."""
    return {**rec, "meta": {k: v for k, v in rec["meta"].items() if k != "duration_system"}}


def _read_record(path: Path) -> dict | None:
    """A finished record, or None if it is not one (not JSON, not an object, keys missing, a folder).
    A torn write never is one: writes are atomic."""
    try:
        rec = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(rec, dict) or any(k not in rec for k in RECORD_KEYS) or not isinstance(rec.get("meta"), dict):
        return None
    return rec
