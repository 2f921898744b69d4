"""The validated schema of ``benchmarks.yaml``: suites, their routes, scenarios, traffic and rules.

Layout (every mapping rejects unknown keys)::

    version: 1
    description: "..."                       # optional
    rules: {tick_hz: 10.0, penalties: {stop_sign: 0.8, ...}, blocked_time_s: 180.0, ...}
    suites:
      town05_long:
        description: "..."
        towns: [town05]                      # tt_envs.towns.town_names(), gen:SEED[:FAMILY] or gen:A-B
        routes: tt_envs/leaderboard/data/routes_town05_long.xml      # relative to the YAML file
        scenarios: tt_envs/leaderboard/data/scenarios_town05_long.json
        traffic: {vehicles: 120, pedestrians: default, density: 1.0}
        repetitions: 3                       # >= 1
        seeds: [0, 1, 2]                     # one per repetition, or one base seed (base + r)
        weathers: null                       # optional override, see Suite.weather_for
        rules: {penalties: {stop_sign: 1.0}} # merged over the top-level rules
        training: false                      # training suites must not use the held-out town05

``rules`` at either level may name any field of :class:`~tt_envs.leaderboard.rules.Rules` (and of
its ``penalties``); what is not named keeps the code default, so the effective rules of a suite are
``Rules()`` ⊕ top-level ``rules`` ⊕ the suite's ``rules`` (:meth:`Suite.rules_for`). Besides the
schema, loading checks that the route and scenario files exist and parse, that the routes' towns are
the suite's towns, that the scenario file names only routes of the route file, and that ``seeds``
has one entry per repetition.

Every problem is a :class:`BenchmarkError` (a ``ValueError``) whose lines read
``<file>: <field path>: <what is wrong> (got <value>)``, e.g.
``benchmarks.yaml: suites.smoke.repetitions: must be >= 1 (got 0)``.

:func:`suite_digest` hashes the exact effective rules and the bytes of the suite's route and scenario
files: every result records it, so a score always names what it was measured on.
"""

from __future__ import annotations

import hashlib
import json
import re
import types
import typing
from functools import cached_property
from pathlib import Path
from typing import Annotated, Any, Literal, Union

import yaml
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, ValidationError, create_model, field_validator

from tt_envs.leaderboard.routes_io import (DATA_DIR, DAYLIGHTS, KNOWN_WEATHERS, RouteDef, ScenarioDef, load_routes,
                                           load_scenarios)
from tt_envs.config import ConfigModel, deep_update
from tt_envs.fileio import sha256_file
from tt_envs.leaderboard.rules import Penalties, Rules
from tt_envs.towns import expand_towns, heldout_of, town_names
from tt_envs.world import default_density

__all__ = [
    "BENCHMARKS_FILENAME",
    "BenchmarkError",
    "Benchmarks",
    "Suite",
    "Traffic",
    "default_benchmarks_path",
    "load_benchmarks",
    "suite_digest",
]

BENCHMARKS_FILENAME = "benchmarks.yaml"
_REPO_ROOT = Path(__file__).resolve().parents[2]
CHECKOUT_YAML = _REPO_ROOT / BENCHMARKS_FILENAME
PACKAGED_YAML = DATA_DIR / BENCHMARKS_FILENAME
SCHEMA_VERSION = 1


class BenchmarkError(ValueError):
    """A problem in a benchmarks file; ``errors`` holds one ``file: path: message`` line per problem."""

    def __init__(self, errors: list[str] | str) -> None:
        self.errors = [errors] if isinstance(errors, str) else list(errors)
        super().__init__("\n".join(self.errors))


def default_benchmarks_path() -> Path:
    """``benchmarks.yaml`` at the top of a source checkout (a link to the packaged file, so results
    name the path a user sees), else the packaged file in ``data/``."""
    if CHECKOUT_YAML.is_file() and (_REPO_ROOT / "pyproject.toml").is_file():
        return CHECKOUT_YAML
    return PACKAGED_YAML


# --------------------------------------------------------------------------------------------------
# Rules patches: every field of Rules / Penalties, optional, with the same type and bounds
# --------------------------------------------------------------------------------------------------
class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


def _patch_model(model: type[ConfigModel]) -> type[BaseModel]:
    """A model accepting any subset of ``model``'s fields (unset = keep the default), each validated
    by that field's own type and bounds, so a YAML value is checked exactly as ``model`` checks it."""
    spec: dict[str, Any] = {}
    for name, info in model.model_fields.items():
        ann = info.annotation
        if isinstance(ann, type) and issubclass(ann, ConfigModel):
            spec[name] = (_patch_model(ann), Field(default=None))
        else:
            typ = Annotated[(ann, *info.metadata)] if info.metadata else ann
            spec[name] = (Union[typ, None], Field(default=None))
    return create_model(f"{model.__name__}Patch", __base__=_Model, **spec)


PenaltiesPatch = _patch_model(Penalties)
RulesPatch = _patch_model(Rules)


def _patch_dict(p: BaseModel | None) -> dict:
    return p.model_dump(exclude_unset=True) if p is not None else {}


# --------------------------------------------------------------------------------------------------
# Schema
# --------------------------------------------------------------------------------------------------
def _count_or_default(v: Any) -> Any:
    if v == "default" and isinstance(v, str):
        return v
    if isinstance(v, int) and not isinstance(v, bool) and v >= 0:
        return v
    raise ValueError("must be a non-negative integer or 'default'")


class Traffic(_Model):
    """Background traffic. ``"default"`` is the town's own density (120 vehicles / 60 pedestrians in
    town05, other towns scaled by lane length), multiplied by ``density``; integers are used as is."""

    vehicles: Union[int, Literal["default"]] = "default"
    pedestrians: Union[int, Literal["default"]] = "default"
    density: float = Field(default=1.0, gt=0.0, le=10.0)

    @field_validator("vehicles", "pedestrians", mode="before")
    @classmethod
    def _check_counts(cls, v: Any) -> Any:
        return _count_or_default(v)

    def resolve(self, town: str) -> tuple[int, int]:
        """``(vehicles, pedestrians)`` for ``town``."""
        dv, dp = default_density(town)
        v = int(round(dv * self.density)) if self.vehicles == "default" else int(self.vehicles)
        p = int(round(dp * self.density)) if self.pedestrians == "default" else int(self.pedestrians)
        return v, p


_WEATHER_NAMES = frozenset(KNOWN_WEATHERS) | {w + d for w in KNOWN_WEATHERS for d in DAYLIGHTS}


class Suite(_Model):
    """One benchmark suite (see the module docstring for the fields)."""

    description: str = ""
    towns: list[str] = Field(min_length=1)
    routes: str
    scenarios: str
    traffic: Traffic = Field(default_factory=Traffic)
    repetitions: int = Field(default=1, ge=1, le=1000)
    seeds: Union[list[int], int] = 0
    weathers: Union[list[str], None] = None
    rules: RulesPatch = Field(default_factory=RulesPatch)  # type: ignore[valid-type]
    training: bool = False

    _name: str = PrivateAttr(default="")
    _base_dir: Path = PrivateAttr(default_factory=Path.cwd)
    _base_rules: dict = PrivateAttr(default_factory=dict)
    _file: str = PrivateAttr(default="")

    @field_validator("towns")
    @classmethod
    def _known_towns(cls, v: list[str]) -> list[str]:
        known = town_names()
        bad: list[str] = []
        names: list[str] = []
        for t in v:  # a generated range gen:A-B stands for its towns
            try:
                names += expand_towns([t])
            except ValueError:
                bad.append(t)
        if bad:
            raise ValueError(f"unknown town(s) {', '.join(map(repr, bad))}; known towns: {', '.join(known)}, "
                             "gen:SEED[:FAMILY] or gen:A-B")
        v = names
        if len(set(v)) != len(v):
            raise ValueError(f"duplicate towns in {v}")
        return v

    @field_validator("seeds", mode="before")
    @classmethod
    def _seed_values(cls, v: Any) -> Any:
        def ok(x: Any) -> bool:
            return isinstance(x, int) and not isinstance(x, bool) and 0 <= x < 2**32

        if ok(v) or (isinstance(v, list) and v and all(ok(x) for x in v)):
            return v
        raise ValueError("must be a seed (integer in [0, 2**32)) or a non-empty list of such seeds, one per repetition")

    @field_validator("weathers", mode="before")
    @classmethod
    def _weather_names(cls, v: Any) -> Any:
        if v is None:
            return v
        if not isinstance(v, list) or not v or not all(isinstance(w, str) for w in v):
            raise ValueError("must be a non-empty list of weather names, or null")
        bad = [w for w in v if w not in _WEATHER_NAMES]
        if bad:
            raise ValueError(
                f"unknown weather(s) {', '.join(map(repr, bad))}; a weather is one of {', '.join(KNOWN_WEATHERS)}, "
                f"optionally followed by a daylight ({', '.join(DAYLIGHTS)}), e.g. 'CloudyNoon'"
            )
        return v

    # --- derived ---------------------------------------------------------------------------------
    @property
    def name(self) -> str:
        return self._name

    @property
    def routes_path(self) -> Path:
        return (self._base_dir / self.routes).resolve()

    @property
    def scenarios_path(self) -> Path:
        return (self._base_dir / self.scenarios).resolve()

    def rules_for(self) -> Rules:
        """The effective rules: ``Rules()`` ⊕ the file's top-level rules ⊕ this suite's rules."""
        merged = deep_update(Rules().as_dict(), self._base_rules)
        merged = deep_update(merged, _patch_dict(self.rules))
        return Rules.from_dict(merged)

    def seed_list(self) -> list[int]:
        """One seed per repetition: the listed ones, or ``base + r``."""
        if isinstance(self.seeds, list):
            return list(self.seeds)
        return [self.seeds + r for r in range(self.repetitions)]

    def weather_for(self, route: RouteDef, repetition: int) -> tuple[str, str]:
        """``(weather, daylight)`` of ``route`` in ``repetition``: the route's own unless ``weathers``
        overrides it (repetition r uses ``weathers[r % len]``; a bare weather keeps the route's daylight)."""
        if not self.weathers:
            return route.weather, route.daylight
        w = self.weathers[repetition % len(self.weathers)]
        for d in DAYLIGHTS:
            if w.endswith(d) and w[: -len(d)] in KNOWN_WEATHERS:
                return w[: -len(d)], d
        return w, route.daylight

    @cached_property
    def route_defs(self) -> list[RouteDef]:
        return load_routes(self.routes_path)

    @cached_property
    def scenario_defs(self) -> dict[str, list[ScenarioDef]]:
        return load_scenarios(self.scenarios_path)

    def route(self, route_id: str | int) -> RouteDef:
        rid = str(route_id)
        for r in self.route_defs:
            if r.id == rid:
                return r
        raise KeyError(f"suite {self.name!r}: no route {rid!r}; routes: {', '.join(r.id for r in self.route_defs)}")

    def traffic_for(self, town: str) -> tuple[int, int]:
        return self.traffic.resolve(town)

    def digest(self) -> str:
        return suite_digest(self)

    def provenance(self) -> dict:
        """What a result should record about the suite it was measured on."""
        return {
            "suite": self.name,
            "suite_digest": suite_digest(self),
            "rules_digest": self.rules_for().digest(),
            "routes_sha256": sha256_file(self.routes_path),
            "scenarios_sha256": sha256_file(self.scenarios_path),
            "benchmarks_file": self._file,
        }


class Benchmarks(_Model):
    """The whole benchmarks file."""

    version: Literal[1]
    description: str = ""
    rules: RulesPatch = Field(default_factory=RulesPatch)  # type: ignore[valid-type]
    suites: dict[str, Suite] = Field(min_length=1)

    _path: Path | None = PrivateAttr(default=None)

    @field_validator("suites")
    @classmethod
    def _suite_names(cls, v: dict[str, Suite]) -> dict[str, Suite]:
        bad = [k for k in v if not re.fullmatch(r"[a-z0-9][a-z0-9_]*", k)]
        if bad:
            raise ValueError(f"suite names must be lower-case letters, digits and '_': {', '.join(map(repr, bad))}")
        return v

    @property
    def path(self) -> Path | None:
        return self._path

    def names(self) -> list[str]:
        return list(self.suites)

    def suite(self, name: str) -> Suite:
        if name not in self.suites:
            raise BenchmarkError(f"{self._path}: suites: no suite {name!r}; suites: {', '.join(self.suites)}")
        return self.suites[name]

    def rules_for(self, name: str) -> Rules:
        return self.suite(name).rules_for()

    def base_rules(self) -> Rules:
        return Rules.from_dict(deep_update(Rules().as_dict(), _patch_dict(self.rules)))


# --------------------------------------------------------------------------------------------------
# Loading
# --------------------------------------------------------------------------------------------------
class _UniqueKeyLoader(yaml.SafeLoader):
    """SafeLoader that rejects duplicate mapping keys (PyYAML silently keeps the last one)."""


def _construct_mapping(loader: _UniqueKeyLoader, node: yaml.MappingNode, deep: bool = False) -> dict:
    seen: dict[Any, Any] = {}
    for key_node, _v in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                "while constructing a mapping", node.start_mark, f"found duplicate key {key!r}", key_node.start_mark
            )
        seen[key] = True
    return loader.construct_mapping(node, deep=deep)


_UniqueKeyLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _loc(loc: tuple) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def _unwrap(ann: Any) -> list[Any]:
    origin = typing.get_origin(ann)
    if origin in (Union, types.UnionType):
        return [a for x in typing.get_args(ann) for a in _unwrap(x)]
    return [ann]


def _allowed_keys(loc: tuple) -> list[str] | None:
    """Keys allowed where an unknown key ``loc`` was found (walks the schema along ``loc[:-1]``)."""
    cur: Any = Benchmarks
    for part in loc[:-1]:
        nxt = None
        for ann in _unwrap(cur):
            if isinstance(ann, type) and issubclass(ann, BaseModel) and isinstance(part, str) and part in ann.model_fields:
                nxt = ann.model_fields[part].annotation
            elif typing.get_origin(ann) is dict:
                nxt = typing.get_args(ann)[1]
            elif typing.get_origin(ann) is list and isinstance(part, int):
                nxt = typing.get_args(ann)[0]
            if nxt is not None:
                break
        if nxt is None:
            return None
        cur = nxt
    for ann in _unwrap(cur):
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            return list(ann.model_fields)
    return None


def _message(err: dict) -> str:
    t, ctx = err["type"], err.get("ctx") or {}
    got = f" (got {err['input']!r})" if "input" in err and t not in ("missing", "extra_forbidden") else ""
    if t == "extra_forbidden":
        allowed = _allowed_keys(tuple(err["loc"]))
        return "unknown key" + (f"; allowed keys: {', '.join(allowed)}" if allowed else "")
    if t == "missing":
        return "required key is missing"
    if t == "value_error":
        return f"{ctx.get('error', err['msg'])}{got}"
    bounds = {"greater_than_equal": ">=", "greater_than": ">", "less_than_equal": "<=", "less_than": "<"}
    if t in bounds:
        bound = next(iter(ctx.values()), "?")
        return f"must be {bounds[t]} {bound}{got}"
    if t == "literal_error":
        return f"must be {ctx.get('expected', '?')}{got}"
    names = {"int_type": "an integer", "float_type": "a number", "string_type": "a string", "bool_type": "true or false",
             "list_type": "a list", "dict_type": "a mapping", "model_type": "a mapping"}
    if t in names:
        return f"must be {names[t]}{got}"
    if t == "too_short":
        return f"must not be empty{got}"
    return f"{err['msg']}{got}"


def _check_suite(name: str, s: Suite, where: str) -> list[str]:
    """Checks that need files or several fields; returns error lines."""
    p = f"{where}: suites.{name}"
    errors: list[str] = []
    if isinstance(s.seeds, list) and len(s.seeds) != s.repetitions:
        errors.append(f"{p}.seeds: needs one seed per repetition ({s.repetitions}), got {len(s.seeds)} (got {s.seeds!r})")
    if s.training:
        held = [t for t in s.towns if heldout_of(t)]
        if held:
            errors.append(f"{p}.towns: a training suite must not use the held-out town(s) {', '.join(held)} (got {s.towns!r})")
    for key, path in (("routes", s.routes_path), ("scenarios", s.scenarios_path)):
        if not path.is_file():
            errors.append(f"{p}.{key}: file not found: {path} (got {getattr(s, key)!r})")
    if errors:
        return errors
    try:
        routes = load_routes(s.routes_path)
    except ValueError as e:
        return [f"{p}.routes: {e}"]
    route_ids = {r.id for r in routes}
    bad = sorted({r.town for r in routes} - set(s.towns))
    if bad:
        errors.append(f"{p}.routes: {s.routes_path.name} has routes in {', '.join(bad)}, not among the suite's towns {s.towns}")
    try:
        scen = load_scenarios(s.scenarios_path)
    except ValueError as e:
        return errors + [f"{p}.scenarios: {e}"]
    unknown = sorted(set(scen) - route_ids, key=str)
    if unknown:
        errors.append(f"{p}.scenarios: {s.scenarios_path.name} names routes not in {s.routes_path.name}: {', '.join(unknown)}")
    return errors


def load_benchmarks(path: str | Path | None = None) -> Benchmarks:
    """Load and validate a benchmarks file (default: :func:`default_benchmarks_path`).

    Relative ``routes`` / ``scenarios`` paths are resolved against the YAML file's folder. Raises
    :class:`BenchmarkError` listing every problem found, each naming the file and the field path.
    """
    path = Path(path) if path is not None else default_benchmarks_path()
    where = str(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise BenchmarkError(f"{where}: cannot read benchmarks file: {e.strerror or e}") from None
    try:
        data = yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(e, "problem", None) or str(e)
        raise BenchmarkError(f"{where}: invalid YAML{at}: {problem}") from None
    if not isinstance(data, dict):
        raise BenchmarkError(f"{where}: (top level): must be a mapping with version, rules and suites (got {type(data).__name__})")
    try:
        bm = Benchmarks.model_validate(data)
    except ValidationError as e:
        raise BenchmarkError([f"{where}: {_loc(tuple(err['loc']))}: {_message(err)}" for err in e.errors()]) from None
    bm._path = path.resolve()
    base_dir = path.resolve().parent
    base_rules = _patch_dict(bm.rules)
    errors: list[str] = []
    for name, s in bm.suites.items():
        s._name, s._base_dir, s._base_rules, s._file = name, base_dir, base_rules, where
        errors += _check_suite(name, s, where)
    if errors:
        raise BenchmarkError(errors)
    return bm


def suite_digest(suite: Suite) -> str:
    """sha256 (first 16 hex digits) of the suite's effective rules and its route and scenario file bytes."""
    h = hashlib.sha256()
    h.update(b"thinktwice-suite/1\nrules\n")
    h.update(json.dumps(suite.rules_for().as_dict(), sort_keys=True, separators=(",", ":")).encode())
    h.update(b"\nroutes\n")
    h.update(bytes.fromhex(sha256_file(suite.routes_path)))
    h.update(b"\nscenarios\n")
    h.update(bytes.fromhex(sha256_file(suite.scenarios_path)))
    return h.hexdigest()[:16]
