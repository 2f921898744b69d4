"""Towns: named presets, generated towns (``gen:SEED[:FAMILY]``), the builder, the compiled array form,
and highway-env networks as towns."""

from __future__ import annotations

from functools import lru_cache

from tt_envs.towns.build import build_town
from tt_envs.towns.compiled import CompiledMap
from tt_envs.towns.foreign import layout_from_network
from tt_envs.towns.generator import FAMILIES, GEN_PREFIX, GENERATOR_VERSION, canonical_name, generate, parse_generated
from tt_envs.towns.heldout import HELDOUT_TOWNS, matches_heldout
from tt_envs.towns.presets import PRESETS, TRAINING_TOWNS
from tt_envs.towns.spec import TownSpec

__all__ = ["CompiledMap", "FAMILIES", "GEN_PREFIX", "GENERATOR_VERSION", "HELDOUT_TOWNS", "PRESETS", "TRAINING_TOWNS", "build_town",
           "check_town_name", "expand_towns", "from_highway_env", "generate", "get_town", "heldout_of", "town_names",
           "town_spec"]


def town_names() -> list[str]:
    """The named (preset) towns; ``gen:SEED`` towns are valid names too (:func:`check_town_name`)."""
    return sorted(PRESETS)


def check_town_name(name: str) -> str:
    """``name`` in canonical form (``gen:007`` → ``gen:7``); a ``ValueError`` naming the value if it is
    neither a preset nor a well-formed ``gen:SEED[:FAMILY]``."""
    if not isinstance(name, str):
        raise ValueError(f"town: expected a town name, got {name!r}")
    gen = parse_generated(name)
    if gen is not None:
        return canonical_name(*gen)
    if name not in PRESETS:
        raise ValueError(f"town: unknown town {name!r}; known towns: {', '.join(town_names())} or gen:SEED[:FAMILY]")
    return name


def expand_towns(names: str | list[str]) -> list[str]:
    """Town names from a list or a comma-separated string, where ``gen:A-B`` stands for the generated
    towns ``gen:A`` … ``gen:B``; each checked (:func:`check_town_name`)."""
    items = [t.strip() for t in names.split(",")] if isinstance(names, str) else list(names)
    out: list[str] = []
    for item in items:
        if item.startswith("gen:") and "-" in item.split(":")[1]:
            lo, _, hi = item.split(":")[1].partition("-")
            rest = item.split(":")[2:]
            if not (lo.isdigit() and hi.isdigit() and int(lo) <= int(hi)):
                raise ValueError(f"towns: bad range {item!r}; expected gen:A-B with integers A <= B")
            out += [check_town_name(":".join([f"gen:{s}", *rest])) for s in range(int(lo), int(hi) + 1)]
        else:
            out.append(check_town_name(item))
    return out


@lru_cache(maxsize=1024)
def _spec(name: str) -> TownSpec:
    gen = parse_generated(name)
    return generate(*gen) if gen is not None else PRESETS[name]()


def town_spec(name: str) -> TownSpec:
    """The declarative description of town ``name`` (cached per process)."""
    return _spec(check_town_name(name))


def heldout_of(name: str) -> str | None:
    """The held-out town that ``name`` is or whose layout it matches (:mod:`tt_envs.towns.heldout`)."""
    name = check_town_name(name)
    return name if name in HELDOUT_TOWNS else matches_heldout(town_spec(name))


#: Generated towns kept compiled per process (the presets are all kept): a collection over hundreds
#: of ``gen:`` towns would otherwise hold every one of them in memory.
GENERATED_CACHE_SIZE = 16


def get_town(name: str) -> CompiledMap:
    """The compiled town ``name``, a preset or ``gen:SEED[:FAMILY]`` (built once per process and
    cached; the :data:`GENERATED_CACHE_SIZE` most recent generated towns stay cached)."""
    name = check_town_name(name)
    return _compiled_generated(name) if parse_generated(name) is not None else _compiled_preset(name)


def _compile(name: str) -> CompiledMap:
    net, layout = build_town(_spec(name))
    return CompiledMap(net, layout)


_compiled_preset = lru_cache(maxsize=None)(_compile)
_compiled_generated = lru_cache(maxsize=GENERATED_CACHE_SIZE)(_compile)


def from_highway_env(network, name: str = "highway_env") -> CompiledMap:
    """Compile a plain highway-env ``RoadNetwork`` (e.g. ``intersection-v0``'s) as a town."""
    return CompiledMap(network, layout_from_network(network, name))
