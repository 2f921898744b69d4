"""Towns: named presets, the builder, the compiled array form, and highway-env networks as towns."""

from __future__ import annotations

from functools import lru_cache

from tt_envs.towns.compiled import CompiledMap
from tt_envs.towns.foreign import layout_from_network
from tt_envs.towns.build import build_town
from tt_envs.towns.presets import PRESETS

__all__ = ["CompiledMap", "PRESETS", "build_town", "get_town", "town_names", "from_highway_env"]


def town_names() -> list[str]:
    return sorted(PRESETS)


@lru_cache(maxsize=None)
def get_town(name: str) -> CompiledMap:
    """The compiled town ``name`` (built once per process and cached)."""
    if name not in PRESETS:
        raise ValueError(f"town: unknown town {name!r}; known towns: {', '.join(town_names())}")
    net, layout = build_town(PRESETS[name]())
    return CompiledMap(net, layout)


def from_highway_env(network, name: str = "highway_env") -> CompiledMap:
    """Compile a plain highway-env ``RoadNetwork`` (e.g. ``intersection-v0``'s) as a town."""
    return CompiledMap(network, layout_from_network(network, name))
