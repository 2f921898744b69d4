"""The one check behind every ``from_dict`` of the teacher's config sections (bev, env, reward, bc)."""

from __future__ import annotations

from dataclasses import fields
from typing import Any, Mapping

__all__ = ["checked_fields"]


def checked_fields(section: str, given: Mapping[str, Any] | None, cls: type) -> dict[str, Any]:
    """A copy of ``given`` whose keys are all fields of the dataclass ``cls``; else a ``ValueError``
    that names the section, the unknown keys and the known ones."""
    d = dict(given or {})
    known = {f.name for f in fields(cls)}
    bad = sorted(set(d) - known)
    if bad:
        raise ValueError(f"{section}: unknown key(s) {bad}; known: {sorted(known)}")
    return d
