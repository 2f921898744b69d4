"""``data stats`` and ``data verify``: what a collection holds and whether its files are intact."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import h5py
import numpy as np
import hdf5plugin  # noqa: F401 - registers the Blosc filter for reading

from tt_data.episode import EpisodeFile, ShardError, sha256_file
from tt_data.index import read_index

__all__ = ["collection_stats", "beta_concentration", "verify_collection"]


def _index(root: Path) -> dict:
    doc = read_index(root)
    if doc is None:
        raise FileNotFoundError(f"{root}: no index.json (not a collection folder)")
    return doc


def collection_stats(root: str | Path, by_field: bool = True) -> dict[str, Any]:
    """Totals from the index, plus the stored bytes of every field (summed over the files) per kept frame."""
    root = Path(root)
    doc = _index(root)
    frames = int(doc["frames"])
    out: dict[str, Any] = {"episodes": len(doc["episodes"]),
                           **{k: doc[k] for k in ("frames", "rows", "bytes", "bytes_per_frame", "towns", "drivers")}}
    out["git_commit"] = doc.get("git_commit")
    ends: dict[str, int] = {}
    dropped: dict[str, int] = {}
    eb = critical = 0
    for e in doc["episodes"]:
        ends[e["end"]] = ends.get(e["end"], 0) + 1
        critical += int(e.get("critical_frames", 0))
        for k, v in e["dropped"].items():
            dropped[k] = dropped.get(k, 0) + int(v)
        eb += int(e.get("emergency_brake_frames", 0))
    out["episode_ends"] = ends
    out["dropped_frames"] = dropped
    out["emergency_brake_frames"] = eb
    out["critical_frames"] = critical  # kept DAgger frames the learner drove (CollectConfig.critical_acc)
    if by_field:
        sizes: dict[str, int] = {}
        for e in doc["episodes"]:
            with h5py.File(root / e["file"], "r") as h:
                def visit(name, obj):
                    if isinstance(obj, h5py.Dataset):
                        key = name if not name.startswith("calib/") else "calib"
                        sizes[key] = sizes.get(key, 0) + int(obj.id.get_storage_size())
                h.visititems(visit)
        total = sum(sizes.values())
        sizes["hdf5_overhead"] = int(doc["bytes"]) - total
        out["bytes_per_frame_by_field"] = {k: round(v / max(frames, 1), 1) for k, v in sorted(sizes.items(), key=lambda kv: -kv[1])}
    return out


def beta_concentration(root: str | Path) -> dict[str, Any]:
    """Median α + β of the teacher's acc and steer Betas (``teacher_alpha`` + ``teacher_beta``, the
    network's, before any emergency-brake label) over the kept frames of a collection. The
    concentration says how sharp the distillation targets are: Roach's are soft (tens), a clone of
    a deterministic expert's can be in the thousands, and the students' action KL to a sharp Beta is
    ill-conditioned."""
    root = Path(root)
    sums = []
    for e in _index(root)["episodes"]:
        ep = EpisodeFile(root / e["file"])
        try:
            m = ep.meas
            sums.append((m["teacher_alpha"] + m["teacher_beta"])[m["keep"]].astype(np.float64))
        finally:
            ep.close()
    a = np.concatenate(sums) if sums else np.zeros((0, 2))
    med = np.median(a, axis=0) if len(a) else np.full(2, np.nan)
    return {"frames": int(len(a)), "acc": float(med[0]), "steer": float(med[1])}


def verify_collection(root: str | Path, deep: bool = False) -> list[str]:
    """Problems found (empty: intact): every listed file exists with its sha256, opens, has the rows
    and kept frames the index says; ``deep`` also decodes every chunk of every dataset."""
    root = Path(root)
    doc = _index(root)
    problems: list[str] = []
    for e in doc["episodes"]:
        p = root / e["file"]
        if not p.is_file():
            problems.append(f"{p}: missing")
            continue
        digest = sha256_file(p)
        if digest != e["sha256"]:
            problems.append(f"{p}: sha256 {digest[:12]}… differs from the index's {e['sha256'][:12]}…")
            continue
        ep = EpisodeFile(p)
        try:
            if ep.rows != int(e["rows"]) or int(ep.meas["keep"].sum()) != int(e["frames"]):
                problems.append(f"{p}: {ep.rows} rows / {int(ep.meas['keep'].sum())} kept, index says {e['rows']} / {e['frames']}")
            if deep:
                ep.check()
        except ShardError as err:
            problems.append(str(err))
        finally:
            ep.close()
    return problems
