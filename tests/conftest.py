"""Fixtures shared across the test tree (which mirrors the package layout: tests/<package>/...).

Towns compile once per process (``get_town`` caches), so the session-scoped ``town05`` costs one
compile for the whole run; worlds are module-scoped where a test module reuses one.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tt_envs.towns import CompiledMap, get_town
from tt_envs.world import World, WorldConfig

#: The source checkout (tests read packaged data files relative to it).
REPO_ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO_ROOT


@pytest.fixture(scope="session")
def town05() -> CompiledMap:
    """The compiled held-out town."""
    return get_town("town05")


@pytest.fixture(scope="module")
def empty_town05() -> World:
    """town05 without background traffic (scenario actors or hand-placed ones only)."""
    return World(WorldConfig(town="town05", vehicles=0, pedestrians=0))
