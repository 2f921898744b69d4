"""The records folder of a run (``OUT/records/``): writing, resuming and merging records.

Records are written atomically as they finish (a torn write never is a record, and a leftover
``.name.tmp`` file of a killed write is not one), so a killed run loses at most the records in flight.
Each record carries its agent, agent-config digest, suite digest, route, repetition and seed; resume
(:func:`resumable_records`) and :func:`merge_results` refuse records made under anything else
(:class:`RecordMismatchError`), and on resume an unreadable record is moved aside to
``OUT/records_unreadable/`` and run again. :func:`write_results` writes a run's ``results.json`` and
``summary.md``; :func:`write_record` writes one record. :func:`compare_results` pairs the records of two
runs of a suite by (route, repetition) and gives the paired B − A differences of DS, RC and IS with
their standard error and 95 % interval, and the infraction totals (``thinktwice compare``).
"""

from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path
from typing import Any, Callable

import numpy as np

from tt_envs.fileio import atomic_write_bytes
from tt_envs.leaderboard.scoring import INFRACTION_KEYS, MIN_DRIVEN_KM, aggregate, driven_km, summary_markdown
from tt_leaderboard.route import FAIL_SIMULATION, Job, agent_config_digest

RECORDS_DIR = "records"
#: The ``meta`` fields every record of one run shares (merge and compare refuse a mix).
RUN_KEYS = ("agent", "agent_config_digest", "suite", "suite_digest")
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


def write_record(out_dir: Path, filename: str, rec: dict) -> Path:
    """Write one finished record to ``out_dir/records/filename`` (atomically: a torn write never is a
    record); ``filename`` is its :attr:`~tt_leaderboard.route.Job.filename`. The one writer of records."""
    return atomic_write_bytes(Path(out_dir) / RECORDS_DIR / filename, json.dumps(rec, indent=1).encode())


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
        found, expect = _folder_records(d / RECORDS_DIR, expect, problems)
        for rec, f in found:
            i = int(rec["index"])
            if i in records and _strip_timing(records[i][0]) != _strip_timing(rec):
                problems.append(f"{f}: it differs from {records[i][1]}, which holds the same record")
                continue
            records.setdefault(i, (rec, f))
        res = d / "results.json"
        if meta is None and res.exists():
            meta = json.loads(res.read_text()).get("meta")
    if problems:
        raise RecordMismatchError("merge: these records cannot be merged:" + _listing(problems))
    if not records:
        raise ValueError(f"merge: no records found under {', '.join(map(str, inputs))}")
    out_dir = Path(out)
    (out_dir / RECORDS_DIR).mkdir(parents=True, exist_ok=True)
    for rec, f in records.values():
        write_record(out_dir, f.name, rec)
    ordered = [records[k][0] for k in sorted(records)]
    results = aggregate(ordered, total if total is not None else len(ordered), entry_status_hint=entry_hint(ordered))
    results["meta"] = {**(meta or {}), **(expect or {}), "shard": None, "merged_from": [str(p) for p in inputs]}
    write_results(out_dir, results)
    return results


def _run_identity(rec: dict) -> dict[str, Any]:
    """What every record of one run shares (:data:`RUN_KEYS` of its ``meta``)."""
    return {k: rec["meta"].get(k) for k in RUN_KEYS}


def _folder_records(records_dir: Path, expect: dict[str, Any] | None, problems: list[str]) -> tuple[list[tuple[dict, Path]], dict[str, Any] | None]:
    """(the readable records of ``records_dir`` that lie under their own file name and match ``expect``,
    with their files, in file order; ``expect``, the first record's :func:`_run_identity` when given
    None). Each other file is a line appended to ``problems``."""
    found = []
    for f in record_files(records_dir):
        rec = _read_record(f)
        if rec is None:
            problems.append(f"{f}: not a readable record")
            continue
        if expect is None:
            expect = _run_identity(rec)
        why = _record_problem(rec, expect, f.name)
        if why is not None:
            problems.append(f"{f}: {why}")
            continue
        found.append((rec, f))
    return found, expect


def _listing(problems: list[str], shown: int = 5) -> str:
    """``problems`` as indented lines, the first ``shown`` of them and a count of the rest."""
    more = f"\n  ... and {len(problems) - shown} more" if len(problems) > shown else ""
    return "\n  " + "\n  ".join(problems[:shown]) + more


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


# --------------------------------------------------------------------------------------------------
# Comparing two runs of one suite, record by record
# --------------------------------------------------------------------------------------------------
#: The scores :func:`compare_results` pairs: (the name it prints, the field of a record's ``scores``).
COMPARED_SCORES: tuple[tuple[str, str], ...] = (("DS", "score_composed"), ("RC", "score_route"), ("IS", "score_penalty"))
#: Two scores closer than this are equal (neither run is better on that record).
EQUAL_TOL = 1e-9
#: Unpaired records named in a message, per side (the rest are counted).
_LISTED = 10


def load_run(path: str | Path) -> dict:
    """The records of one run, for :func:`compare_results`, from one of:

    * a folder ``thinktwice eval --out`` (or ``merge``) wrote: its ``records/``, every record
      readable, under its own file name, and of one agent, config, suite and suite digest (as
      :func:`merge_results` checks them); a ``records_unreadable/`` beside it is not read;
    * such a folder's ``results.json`` (its ``_checkpoint.records``);
    * the JSON ``thinktwice teacher diagnose --out`` writes (``teacher.tools.diagnose.diagnose_suite``):
      its ``routes`` carry the same three scores, the route length, the status and the record's
      infraction counts per kind (a report written before they were kept has none; its collision
      reports are per collided actor, not the leaderboard's counted infractions).

    Returns ``{"path", "format" ("eval" | "results" | "diagnose"), "agent", "agent_config_digest",
    "suite", "suite_digest", "records"}``; each record is ``{"route", "repetition", "seed", "scores"
    (DS / RC / IS fields), "length_m", "status", "infractions" ({kind: count}, None for a diagnose report without them)}``,
    in the run's order. A missing path is a FileNotFoundError, anything else unusable a ValueError
    naming the file."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"compare: {path}: no such file or folder")
    if path.is_dir():
        return _load_eval_folder(path)
    try:
        doc = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ValueError(f"compare: {path}: not a readable JSON file ({e})") from e
    if isinstance(doc, dict) and isinstance(doc.get("_checkpoint"), dict) and isinstance(doc["_checkpoint"].get("records"), list):
        return _load_results_json(path, doc)
    if isinstance(doc, dict) and isinstance(doc.get("routes"), list) and "summary" in doc:
        return _load_diagnose_json(path, doc)
    raise ValueError(f"compare: {path}: neither a folder written by thinktwice eval --out, nor its results.json, "
                     "nor a thinktwice teacher diagnose report")


def _load_eval_folder(path: Path) -> dict:
    records_dir = path / RECORDS_DIR
    if not records_dir.is_dir():
        raise ValueError(f"compare: {path}: no {RECORDS_DIR}/ folder (not a folder written by thinktwice eval --out)")
    problems: list[str] = []
    recs, expect = _folder_records(records_dir, None, problems)
    if problems:
        raise RecordMismatchError(f"compare: {path} does not hold the records of one run:" + _listing(problems))
    if not recs:
        raise ValueError(f"compare: {path}: no records in {records_dir}")
    return _run(path, "eval", expect or {}, [_lb_entry(rec, str(f)) for rec, f in recs])


def _load_results_json(path: Path, doc: dict) -> dict:
    raw = doc["_checkpoint"]["records"]
    if not raw:
        raise ValueError(f"compare: {path}: no records in _checkpoint.records")
    recs = []
    for i, rec in enumerate(raw):
        if not isinstance(rec, dict) or any(k not in rec for k in RECORD_KEYS) or not isinstance(rec.get("meta"), dict):
            raise ValueError(f"compare: {path}: _checkpoint.records[{i}] is not a record")
        recs.append(rec)
    expect = _run_identity(recs[0])
    for i, rec in enumerate(recs):
        why = _record_problem(rec, expect)
        if why is not None:
            raise RecordMismatchError(f"compare: {path}: _checkpoint.records[{i}]: {why}")
    return _run(path, "results", expect, [_lb_entry(rec, f"{path}: _checkpoint.records[{i}]") for i, rec in enumerate(recs)])


def _load_diagnose_json(path: Path, doc: dict) -> dict:
    if not doc["routes"]:
        raise ValueError(f"compare: {path}: the diagnose report holds no routes")
    entries = []
    for i, r in enumerate(doc["routes"]):
        where = f"{path}: routes[{i}]"
        if not isinstance(r, dict) or any(k not in r for k in ("route", "repetition", "scores")):
            raise ValueError(f"{where}: not a diagnose route record (route, repetition, scores)")
        inf = r.get("infractions")
        if inf is not None and (not isinstance(inf, dict) or not all(isinstance(v, int) and v >= 0 for v in inf.values())):
            raise ValueError(f"{where}: its infractions are not counts per kind: {inf!r}")
        entries.append(_entry(where, r["route"], r["repetition"], None, r["scores"], r.get("length_m"), r.get("status"), inf))
    expect = {"agent": doc.get("agent"), "agent_config_digest": agent_config_digest(doc.get("agent_config")),
              "suite": doc.get("suite"), "suite_digest": None}
    return _run(path, "diagnose", expect, entries)


def _lb_entry(rec: dict, where: str) -> dict:
    inf = rec["infractions"]
    if not isinstance(inf, dict) or not all(isinstance(v, list) for v in inf.values()):
        raise ValueError(f"compare: {where}: its infractions are not lists per kind")
    meta = rec["meta"]
    return _entry(where, rec["route_id"], meta.get("repetition"), meta.get("seed"), rec["scores"], meta.get("route_length"),
                  rec.get("status"), {k: len(v) for k, v in inf.items()})


def _entry(where: str, route: Any, repetition: Any, seed: Any, scores: Any, length_m: Any, status: Any,
           infractions: dict[str, int] | None) -> dict:
    try:
        sc = {f: float(scores[f]) for _, f in COMPARED_SCORES}
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"compare: {where}: its scores lack a number for {e}; a record has "
                         + ", ".join(f for _, f in COMPARED_SCORES)) from e
    try:
        rep = int(repetition)
    except (TypeError, ValueError) as e:
        raise ValueError(f"compare: {where}: its repetition is {repetition!r}, not a number") from e
    return {"route": str(route), "repetition": rep, "seed": seed, "scores": sc,
            "length_m": float(length_m) if isinstance(length_m, (int, float)) else None, "status": status,
            "infractions": infractions}


def _run(path: Path, fmt: str, expect: dict, records: list[dict]) -> dict:
    seen: dict[tuple[str, int], int] = {}
    for i, r in enumerate(records):
        key = (r["route"], r["repetition"])
        if key in seen:
            raise ValueError(f"compare: {path} holds route {key[0]} repetition {key[1]} twice (records {seen[key]} and {i})")
        seen[key] = i
    return {"path": str(path), "format": fmt, **{k: expect.get(k) for k in RUN_KEYS},
            "records": records}


def _keys_text(keys: list[tuple[str, int]]) -> str:
    shown = ", ".join(f"route {r} rep {k}" for r, k in keys[:_LISTED])
    return (shown + (f", ... and {len(keys) - _LISTED} more" if len(keys) > _LISTED else "")) if keys else "none"


def _t_quantile(df: int) -> float:
    """The two-sided 95 % quantile of Student's t with ``df`` degrees of freedom (scipy, a dependency)."""
    from scipy.special import stdtrit  # scipy is imported only where it is used (tests/test_layers.py)

    return float(stdtrit(df, 0.975))


def _paired(a: np.ndarray, b: np.ndarray) -> dict:
    d = b - a
    n = len(d)
    se = float(d.std(ddof=1) / math.sqrt(n)) if n > 1 else None
    mean = float(d.mean())
    half = _t_quantile(n - 1) * se if se is not None else None
    return {"mean_a": float(a.mean()), "mean_b": float(b.mean()), "mean_diff": mean, "se": se,
            "ci95": [mean - half, mean + half] if half is not None else None,
            "b_better": int((d > EQUAL_TOL).sum()), "b_worse": int((d < -EQUAL_TOL).sum()),
            "equal": int((np.abs(d) <= EQUAL_TOL).sum())}


def compare_results(a: str | Path, b: str | Path, *, common: bool = False) -> dict:
    """Compare two runs of one suite record by record (:func:`load_run` reads each).

    Records are paired by (route id, repetition). Why paired: a suite's per-route DS spreads by ~30, so
    the difference of two means is mostly which routes are hard; the mean of the per-pair differences
    B − A, with its standard error (std of the differences, ddof 1, / √n) and a 95 % Student-t
    interval (n − 1 degrees of freedom), is what tells two agents apart.

    The two runs must hold the same records: otherwise a :class:`RecordMismatchError` names the ones
    only A or only B holds (an unfinished run, another ``--repetitions``, a shard); with ``common=True``
    the records both hold are compared and ``warnings`` names the others. Runs of differently named
    suites are refused; differing suite digests (rules, routes or scenarios changed) or seeds are a
    warning.

    Returns (plain JSON): ``a`` / ``b`` (path, format, agent, config digest, suite, digest, records),
    ``paired``, ``only_a`` / ``only_b``, ``warnings``, ``interval``, ``metrics`` (``DS`` / ``RC`` /
    ``IS``: ``field``, ``mean_a``, ``mean_b``, ``mean_diff``, ``se``, ``ci95``, ``b_better``,
    ``b_worse``, ``equal``; ``se`` and ``ci95`` are None for one pair), ``infractions`` (per kind,
    as the records spell it: totals ``a``, ``b``, ``diff`` and ``a_per_km`` / ``b_per_km`` over the
    driven km Σ RC/100 · length, as :func:`~tt_envs.leaderboard.scoring.aggregate`; None when a run's
    records carry no infraction lists, with ``infractions_note`` saying why) and ``pairs`` (route,
    repetition, ``ds_a``, ``ds_b``, ``diff``), in A's order."""
    ra, rb = load_run(a), load_run(b)
    warnings: list[str] = []
    if ra["suite"] and rb["suite"] and ra["suite"] != rb["suite"]:
        raise RecordMismatchError(f"compare: A ({ra['path']}) is a run of suite {ra['suite']!r} and B ({rb['path']}) of suite "
                                  f"{rb['suite']!r}: a paired comparison needs two runs of the same suite")
    if ra["suite_digest"] and rb["suite_digest"] and ra["suite_digest"] != rb["suite_digest"]:
        warnings.append(f"the suite differs between the runs (digest {ra['suite_digest']} in A, {rb['suite_digest']} in B: "
                        "its rules, routes or scenarios changed); pairs may not be the same drives")
    by_b = {(r["route"], r["repetition"]): r for r in rb["records"]}
    keys_a = {(r["route"], r["repetition"]) for r in ra["records"]}
    pairs = [(r, by_b[(r["route"], r["repetition"])]) for r in ra["records"] if (r["route"], r["repetition"]) in by_b]
    only_a = [(r["route"], r["repetition"]) for r in ra["records"] if (r["route"], r["repetition"]) not in by_b]
    only_b = [(r["route"], r["repetition"]) for r in rb["records"] if (r["route"], r["repetition"]) not in keys_a]
    if only_a or only_b:
        what = (f"A ({ra['path']}) holds {len(ra['records'])} records and B ({rb['path']}) {len(rb['records'])}; "
                f"only in A: {_keys_text(only_a)}; only in B: {_keys_text(only_b)}")
        if not common:
            raise RecordMismatchError(f"compare: A and B hold different records (route, repetition): {what}. "
                                      f"--common compares the {len(pairs)} records both hold")
        if not pairs:
            raise RecordMismatchError(f"compare: A and B hold no record in common: {what}")
        warnings.append(f"comparing only the {len(pairs)} records both hold: {what}")
    reseeded = [(x["route"], x["repetition"]) for x, y in pairs if x["seed"] is not None and y["seed"] is not None and x["seed"] != y["seed"]]
    if reseeded:
        warnings.append(f"{len(reseeded)} pairs were driven with different seeds: {_keys_text(reseeded)}")
    n = len(pairs)
    metrics = {}
    for name, field in COMPARED_SCORES:
        va = np.array([x["scores"][field] for x, _ in pairs], float)
        vb = np.array([y["scores"][field] for _, y in pairs], float)
        metrics[name] = {"field": field, **_paired(va, vb)}
    infractions, note = _infraction_totals(pairs, ra, rb)
    return {
        "a": {k: v for k, v in ra.items() if k != "records"} | {"records": len(ra["records"])},
        "b": {k: v for k, v in rb.items() if k != "records"} | {"records": len(rb["records"])},
        "paired": n,
        "only_a": [{"route": r, "repetition": k} for r, k in only_a],
        "only_b": [{"route": r, "repetition": k} for r, k in only_b],
        "warnings": warnings,
        "interval": {"level": 0.95, "method": "Student t" if n > 1 else None, "df": n - 1 if n > 1 else None},
        "metrics": metrics,
        "infractions": infractions,
        "infractions_note": note,
        "pairs": [{"route": x["route"], "repetition": x["repetition"], "ds_a": x["scores"]["score_composed"],
                   "ds_b": y["scores"]["score_composed"], "diff": y["scores"]["score_composed"] - x["scores"]["score_composed"]}
                  for x, y in pairs],
    }


def _infraction_totals(pairs: list[tuple[dict, dict]], ra: dict, rb: dict) -> tuple[dict | None, str | None]:
    """Per infraction kind, the totals of A and B over the paired records (and per driven km)."""
    lacking = [r["path"] for side, r in enumerate((ra, rb)) if any(p[side]["infractions"] is None for p in pairs)]
    if lacking:
        return None, (f"{' and '.join(lacking)}: a diagnose report written before its records kept infraction counts "
                      "(re-run it, or compare thinktwice eval --out folders)")
    found = {k for x, y in pairs for k in (*x["infractions"], *y["infractions"])}
    kinds = [k for k in INFRACTION_KEYS if k in found] + sorted(found - set(INFRACTION_KEYS))

    def km(side: int) -> float | None:
        recs = [p[side] for p in pairs]
        if any(r["length_m"] is None for r in recs):
            return None
        return driven_km((r["scores"]["score_route"], r["length_m"]) for r in recs)

    km_a, km_b = km(0), km(1)
    out: dict[str, Any] = {"driven_km_a": km_a, "driven_km_b": km_b, "kinds": {}}
    for k in kinds:
        ta = sum(x["infractions"].get(k, 0) for x, _ in pairs)
        tb = sum(y["infractions"].get(k, 0) for _, y in pairs)
        out["kinds"][k] = {"a": ta, "b": tb, "diff": tb - ta,
                           "a_per_km": ta / max(km_a, MIN_DRIVEN_KM) if km_a is not None else None,
                           "b_per_km": tb / max(km_b, MIN_DRIVEN_KM) if km_b is not None else None}
    return out, None
