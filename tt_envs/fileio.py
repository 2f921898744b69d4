"""Crash-safe file writes shared by the leaderboard, the teacher and the students.

Every result, checkpoint copy, run state and record is written through :func:`atomic_write_bytes`:
a temporary file in the destination folder, ``fsync``, then ``os.replace``. A reader therefore sees
either the old file or the whole new one, never a torn write, which is what makes ``--resume`` safe
after a kill.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import tempfile
from pathlib import Path
from typing import Any

__all__ = ["append_csv_row", "atomic_write_bytes", "atomic_write_json", "atomic_write_text", "sha256_file"]


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder and ``os.replace``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file the usual mode
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """:func:`atomic_write_bytes` of UTF-8 text."""
    return atomic_write_bytes(path, text.encode())


def atomic_write_json(path: str | os.PathLike, doc: Any, *, indent: int | None = 1) -> Path:
    """:func:`atomic_write_bytes` of ``json.dumps(doc, indent=indent)``."""
    return atomic_write_bytes(path, json.dumps(doc, indent=indent).encode())


def sha256_file(path: str | os.PathLike, chunk: int = 1 << 20) -> str:
    """Hex sha256 of a file's bytes, read in chunks (checkpoints and episode files are large)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while b := f.read(chunk):
            h.update(b)
    return h.hexdigest()


def append_csv_row(path: str | os.PathLike, row: dict[str, Any]) -> None:
    """Append one row to a CSV log, writing the header (the row's keys) when the file is new. Logs grow a
    row at a time, so a crash loses at most the row being written, never the file. A row with a column
    the header lacks (a run resumed by newer code) rewrites the file, atomically, under the union of
    both headers, the old rows' new cells empty; a column the row lacks is written empty."""
    p = Path(path)
    header: list[str] = []
    if p.is_file():
        with p.open(newline="") as fh:
            reader = csv.DictReader(fh)
            header = list(reader.fieldnames or [])
            extra = [k for k in row if k not in header]
            if header and extra:
                buf = io.StringIO()
                w = csv.DictWriter(buf, fieldnames=header + extra, restval="")
                w.writeheader()
                w.writerows(reader)
                w.writerow(row)
        if header and extra:
            atomic_write_text(p, buf.getvalue())
            return
    with p.open("a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=header or list(row), restval="")
        if not header:
            w.writeheader()
        w.writerow(row)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask
