"""Whether a town's layout is a held-out town's (town05's): the check that keeps the test town unseen.

A generated grid can come out close to town05, a 7 x 6 grid of 105-115 m blocks with two- and three-lane
streets. Training on such a town would be training on the test town under another name. The check
compares a **layout descriptor**: the junctions of a town (nodes of degree ≥ 3), each with its position
and its lane signature (the sorted total lane counts of its arms).

Two towns match when they have about the same number of junctions (within 10 %) and, for one of the
eight axis symmetries (rotations by 90° and mirrors) after the junction centroids are aligned, at least
:data:`MATCH_SHARE` of the held-out town's junctions have a junction of the same lane signature within
:data:`MATCH_TOLERANCE_M`.

Why this is enough: what a driving policy learns of a town is its junction geometry (where the turns
are, how far apart, how many lanes to cross and to choose from); the routes of a suite are drawn on that
graph. Junction positions and lane counts fix the graph up to the bends of its roads. Symmetries and a
translation do not make a new town, so they are factored out. The tolerance (20 m, a fifth of a town05
block) is wider than the presets' and the generator's jitter (≤ 20 m), so a jittered copy still matches.
Junction controls are left out on purpose: town05's roads with other lights are still town05's roads,
so ignoring them makes the check stricter, not looser.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.spatial import cKDTree

from tt_envs.towns.presets import PRESETS
from tt_envs.towns.spec import TownSpec

__all__ = ["HELDOUT_TOWNS", "MATCH_SHARE", "MATCH_TOLERANCE_M", "Descriptor", "descriptor", "layout_match", "matches_heldout"]

#: Towns kept out of every training set (SPEC §5).
HELDOUT_TOWNS = ("town05",)
MATCH_TOLERANCE_M = 20.0
MATCH_SHARE = 0.8
#: Junction counts within this relative difference can match.
COUNT_TOLERANCE = 0.10

Descriptor = tuple[np.ndarray, list[tuple[int, ...]]]

_SYMMETRIES = [np.array(m, dtype=float) for m in (
    ((1, 0), (0, 1)), ((0, -1), (1, 0)), ((-1, 0), (0, -1)), ((0, 1), (-1, 0)),
    ((-1, 0), (0, 1)), ((1, 0), (0, -1)), ((0, 1), (1, 0)), ((0, -1), (-1, 0)),
)]


def descriptor(spec: TownSpec) -> Descriptor:
    """Junction positions ``(J, 2)`` and their lane signatures, in node order."""
    arms: dict[str, list[int]] = {n.name: [] for n in spec.nodes}
    for r in spec.roads:
        arms[r.a].append(r.lanes_ab + r.lanes_ba)
        arms[r.b].append(r.lanes_ab + r.lanes_ba)
    junctions = [n for n in spec.nodes if len(arms[n.name]) >= 3]
    pos = np.array([[n.x, n.y] for n in junctions], dtype=float).reshape(-1, 2)
    return pos, [tuple(sorted(arms[n.name])) for n in junctions]


def layout_match(a: Descriptor, ref: Descriptor) -> float:
    """The best share of ``ref``'s junctions matched by ``a``'s over the eight symmetries (0 if the
    junction counts differ by more than :data:`COUNT_TOLERANCE`)."""
    pa, sa = a
    pr, sr = ref
    if len(pr) == 0 or abs(len(pa) - len(pr)) > COUNT_TOLERANCE * len(pr):
        return 0.0
    best = 0.0
    for m in _SYMMETRIES:
        q = pa @ m.T
        q = q - q.mean(axis=0) + pr.mean(axis=0)
        dist, idx = cKDTree(q).query(pr, k=min(4, len(q)))
        dist, idx = np.atleast_2d(dist.T).T, np.atleast_2d(idx.T).T
        hit = 0
        for k in range(len(pr)):
            hit += any(d <= MATCH_TOLERANCE_M and sa[i] == sr[k] for d, i in zip(dist[k], idx[k]))
        best = max(best, hit / len(pr))
    return best


@lru_cache(maxsize=None)
def _heldout_descriptors() -> dict[str, Descriptor]:
    return {name: descriptor(PRESETS[name]()) for name in HELDOUT_TOWNS}


def matches_heldout(spec: TownSpec) -> str | None:
    """The held-out town whose layout ``spec`` matches, or ``None``."""
    d = descriptor(spec)
    for name, ref in _heldout_descriptors().items():
        if layout_match(d, ref) >= MATCH_SHARE:
            return name
    return None
