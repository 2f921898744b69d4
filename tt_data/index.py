"""The collection index ``DATA/index.json``: episodes, frames, towns, drivers, per-file sha256, the
collection config and the git commit of the code that collected it.

It is rewritten atomically (temp + rename, :func:`tt_envs.fileio.atomic_write_json`) after every
finished episode, so it always lists exactly the episode files that are complete. The episode files
themselves are the truth: ``--resume`` re-reads an episode file it finds on disk that the index
does not list yet (a run killed between the file's rename and the index update).
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path
from typing import Any

from tt_envs.fileio import atomic_write_json

__all__ = ["INDEX_NAME", "FORMAT", "episode_filename", "read_index", "write_index", "git_commit", "totals"]

INDEX_NAME = "index.json"
FORMAT = "thinktwice-demos"


def episode_filename(k: int) -> str:
    return f"ep_{int(k):06d}.h5"


def read_index(root: str | Path) -> dict | None:
    """The index of ``root``, or None when there is none; a malformed one raises naming the file."""
    p = Path(root) / INDEX_NAME
    try:
        doc = json.loads(p.read_text())
    except FileNotFoundError:
        return None
    except (OSError, json.JSONDecodeError) as e:
        raise ValueError(f"{p}: unreadable index: {e}") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise ValueError(f"{p}: not a {FORMAT} index (format={doc.get('format') if isinstance(doc, dict) else None!r})")
    return doc


def totals(episodes: list[dict]) -> dict[str, Any]:
    """Frames (kept), rows, bytes, bytes per kept frame, towns and drivers of a list of index entries."""
    frames = sum(int(e["frames"]) for e in episodes)
    size = sum(int(e["bytes"]) for e in episodes)
    return {
        "frames": frames,
        "rows": sum(int(e["rows"]) for e in episodes),
        "bytes": size,
        "bytes_per_frame": size / frames if frames else 0.0,
        "towns": sorted({e["town"] for e in episodes}),
        "drivers": sorted({e["driver"] for e in episodes}),
    }


def write_index(root: str | Path, config: dict, episodes: list[dict], fields: list[dict], extra: dict | None = None) -> dict:
    eps = sorted(episodes, key=lambda e: int(e["episode"]))
    doc = {
        "format": FORMAT,
        "schema_version": 1,
        "git_commit": git_commit(),
        "config": config,
        "fields": fields,
        **totals(eps),
        "episodes": eps,
        **(extra or {}),
    }
    atomic_write_json(Path(root) / INDEX_NAME, doc)
    return doc


def git_commit() -> str:
    """HEAD of the checkout this package runs from (``+dirty`` with local changes), or ``unknown``."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
        if rev.returncode != 0:
            return "unknown"
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5)
        return rev.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
