"""Check a collection's episode files against the sha256 its index recorded, before anything reads them.

Every episode file's sha256 is written into ``index.json`` when the file is finished
(:class:`tt_data.episode.EpisodeWriter`). A file that changed since (a bad disk, a copy cut short, a
stray edit) is not always caught by the reader: HDF5's chunk filters catch a flip inside a compressed
chunk only when that row is read, possibly hours into a training run, and nothing catches one in the
small unfiltered datasets (calibration tables) or the metadata. So every command that reads a
collection checks the files it will read first (:func:`check_episodes`) and refuses a mismatch with one
line naming the file and both hashes (:class:`IntegrityError`, a ``ValueError``: the CLI's ``error:``
line and exit 2).

A file is hashed once per process: a verified ``(path, size, mtime, sha256)`` is remembered, so the
train and val datasets of one run, or a DataLoader's dataset copies, do not hash it again.
:func:`trust` marks a collection verified without hashing it (``--trust-data``, for a user who just ran
``thinktwice data verify``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Callable, Iterable

from tt_data.index import read_index
from tt_envs.fileio import sha256_file

__all__ = ["IntegrityError", "check_episodes", "check_collection", "trust", "forget"]


class IntegrityError(ValueError):
    """An episode file whose bytes differ from the sha256 its collection's index recorded."""


#: (resolved path, size, mtime_ns, sha256) of every file this process verified or was told to trust
_VERIFIED: set[tuple[str, int, int, str]] = set()


def _key(path: Path, sha: str) -> tuple[str, int, int, str]:
    st = os.stat(path)  # follows the links of a combined collection
    return (str(path.resolve()), int(st.st_size), int(st.st_mtime_ns), sha)


def _entries(root: Path, files: Iterable[str] | None) -> list[dict]:
    doc = read_index(root)
    if doc is None:
        raise FileNotFoundError(f"{root}: no index.json (not a collection folder, or nothing collected yet)")
    eps = doc["episodes"]
    if files is None:
        return eps
    want = set(files)
    return [e for e in eps if e["file"] in want]


def check_episodes(root: str | Path, entries: Iterable[dict], *,
                   progress: Callable[[int, int], None] | None = None) -> int:
    """Hash each index entry's file (``root / entry["file"]``) and compare it with ``entry["sha256"]``;
    raise :class:`IntegrityError` at the first mismatch, :class:`FileNotFoundError` for a missing file.
    Files verified earlier in this process are skipped. ``progress(bytes_done, bytes_total)`` is called
    after each file. Returns the bytes hashed."""
    root = Path(root)
    entries = list(entries)
    paths = [root / e["file"] for e in entries]
    for p in paths:
        if not p.is_file():
            raise FileNotFoundError(f"{p}: listed in {root / 'index.json'} but missing")
    todo = [(p, e) for p, e in zip(paths, entries) if _key(p, e["sha256"]) not in _VERIFIED]
    total = sum(p.stat().st_size for p, _ in todo)
    done = 0
    for p, e in todo:
        key = _key(p, e["sha256"])
        got = sha256_file(p)
        if got != e["sha256"]:
            raise IntegrityError(f"{p}: sha256 {got} but the index says {e['sha256']}; the file changed after it was "
                                 f"collected (check them all: thinktwice data verify {root})")
        _VERIFIED.add(key)
        done += key[1]
        if progress is not None:
            progress(done, total)
    return done


def check_collection(root: str | Path, files: Iterable[str] | None = None, *,
                     progress: Callable[[int, int], None] | None = None) -> int:
    """:func:`check_episodes` on every episode of ``root``'s index (or only those named in ``files``)."""
    root = Path(root)
    return check_episodes(root, _entries(root, files), progress=progress)


def trust(root: str | Path) -> int:
    """Mark every episode of ``root``'s index verified without hashing it (``--trust-data``); returns
    how many. A file changed on disk since then (size or mtime) is checked again when next used."""
    root = Path(root)
    n = 0
    for e in _entries(root, None):
        p = root / e["file"]
        if p.is_file():
            _VERIFIED.add(_key(p, e["sha256"]))
            n += 1
    return n


def forget() -> None:
    """Drop every remembered verification (tests; a long-lived process that wants to hash again)."""
    _VERIFIED.clear()
