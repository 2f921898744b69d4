"""``thinktwice data combine A B ... --out C``: one collection folder over the episodes of several (DAgger's
aggregate D ∪ D₁ ∪ …), as ``minari.combine_datasets`` does for Minari datasets.

The episode files are linked (symlinks to the resolved source files), not copied: a 30K-frame
collection is ~3 GB. The first source's files keep their names, so its train / val split (a hash of the
file name, :func:`tt_data.dataset.split_episodes`) keeps its episodes where they were; every later
source's files are prefixed with its folder name (``dagger_v1--ep_000003.h5``). ``C/index.json`` lists
them with each one's sha256 and source, the sources' own configs and index digests under ``sources``,
and the union of the sources' field lists; sources whose fields (names, shapes, dtypes) differ are
refused, naming the field, except for an optional field one of them lacks
(:data:`tt_data.schema.OPTIONAL_MEAS`, e.g. ``view_shift``: the reader gives that source's frames its
default). A combined folder is read like any collection (``DemoDataset``, ``student train``,
``data verify``); it is not resumable by ``collect`` (its ``config`` is ``None``). Every source episode is checked
against its index's sha256 first (:mod:`tt_data.integrity`).
"""

from __future__ import annotations

import os
from pathlib import Path

from tt_data.episode import sha256_file
from tt_data.index import INDEX_NAME, read_index, write_index
from tt_data.integrity import check_episodes
from tt_data.schema import OPTIONAL_MEAS

__all__ = ["combine", "CombineError", "SEPARATOR"]

#: between a later source's folder name and its episode file name
SEPARATOR = "--"


class CombineError(ValueError):
    """Sources that cannot be combined, or an output folder that is not empty."""


def _fields(doc: dict) -> dict[str, tuple]:
    """name -> (dtype, shape) of an index's field list."""
    return {f["name"]: (f["dtype"], tuple(f["shape"])) for f in doc["fields"]}


def combine(sources: list[str | Path], out: str | Path) -> dict:
    """Link the episodes of ``sources`` into ``out`` and write its index (see the module docstring)."""
    if len(sources) < 2:
        raise CombineError(f"sources: need at least 2 collection folders, got {len(sources)}")
    out = Path(out)
    if out.exists() and any(out.iterdir()):
        raise CombineError(f"--out: {out} is not empty")
    docs = []
    for s in sources:
        doc = read_index(s)
        if doc is None:
            raise CombineError(f"sources: {s} has no {INDEX_NAME} (not a collection folder)")
        check_episodes(s, doc["episodes"])  # an aggregate never inherits a changed file
        docs.append((Path(s).resolve(), doc))
    names = [p.name for p, _ in docs]
    if len(set(names)) != len(names):
        raise CombineError(f"sources: folder names must differ (they prefix the file names), got {names}")
    ref = _fields(docs[0][1])
    fields = list(docs[0][1]["fields"])
    for p, doc in docs[1:]:
        mine = _fields(doc)
        for name in sorted(set(ref) | set(mine)):
            if ref.get(name) != mine.get(name) and not (name in OPTIONAL_MEAS and None in (ref.get(name), mine.get(name))):
                raise CombineError(f"sources: field {name!r} is {mine.get(name)} in {p} but {ref.get(name)} in {docs[0][0]}")
        fields += [f for f in doc["fields"] if f["name"] not in {g["name"] for g in fields}]
    out.mkdir(parents=True, exist_ok=True)
    episodes, meta = [], []
    for i, (p, doc) in enumerate(docs):
        for e in doc["episodes"]:
            src = p / e["file"]
            if not src.is_file():
                raise CombineError(f"sources: {src} is listed in {p / INDEX_NAME} but missing")
            name = e["file"] if i == 0 else f"{p.name}{SEPARATOR}{e['file']}"
            os.symlink(src, out / name)
            episodes.append({**e, "episode": len(episodes), "file": name, "source": p.name, "source_episode": e["episode"]})
        meta.append({"root": str(p), "index_sha256": sha256_file(p / INDEX_NAME), "frames": doc["frames"],
                     "episodes": len(doc["episodes"]), "config": doc.get("config")})
    return write_index(out, None, episodes, fields, {"sources": meta})
