"""The one config mechanism of the project: typed pydantic models whose defaults *are* the recipe.

World, agent, teacher, student and benchmark configs all derive from :class:`ConfigModel`:

* unknown keys are an error (a typo never silently trains another recipe);
* values are validated on construction and on assignment, and an error names the section, the
  field and the value given (``WorldConfig.vehicles: Input should be ... (got -3)``);
* :meth:`ConfigModel.from_dict` accepts ``None``, a mapping or an instance; :meth:`as_dict` gives
  the plain-JSON form a checkpoint, provenance file or results file stores.

YAML files hold values only: anything a YAML file leaves out keeps the model's default.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

__all__ = ["ConfigError", "ConfigModel", "deep_update", "parse_json_object", "parse_set_options"]

C = TypeVar("C", bound="ConfigModel")


class ConfigError(ValueError):
    """A config value that does not validate; the message names the model, the field and the value."""


class ConfigModel(BaseModel):
    """Base of every config model: strict keys, validated assignment, readable errors."""

    model_config = ConfigDict(extra="forbid", validate_assignment=True, frozen=False, arbitrary_types_allowed=True)

    @classmethod
    def from_dict(cls: type[C], d: "Mapping[str, Any] | C | None" = None, **overrides: Any) -> C:
        """An instance from ``d`` (``None`` = the defaults) with ``overrides`` on top; a
        :class:`ConfigError` naming ``Model.field`` and the value when one does not validate."""
        if isinstance(d, cls):
            base = d.model_dump()
        elif d is None:
            base = {}
        elif isinstance(d, Mapping):
            base = dict(d)
        else:
            raise ConfigError(f"{cls.__name__}: expected a mapping, got {type(d).__name__} {d!r}")
        base.update(overrides)
        try:
            return cls(**base)
        except ValidationError as e:
            raise ConfigError(describe_errors(cls.__name__, e)) from None

    def as_dict(self) -> dict[str, Any]:
        """Plain JSON-able values (tuples become lists), e.g. for a checkpoint's metadata."""
        return self.model_dump(mode="json")

    def replace(self: C, **changes: Any) -> C:
        """A validated copy with ``changes`` applied."""
        return type(self).from_dict(self.model_dump(), **changes)


def describe_errors(name: str, e: ValidationError) -> str:
    """One line per problem: ``Model.field.sub: message (got value)``."""
    lines = []
    for err in e.errors():
        loc = ".".join(str(p) for p in err.get("loc", ()))
        where = f"{name}.{loc}" if loc else name
        if err.get("type") == "extra_forbidden":
            lines.append(f"{where}: unknown key (got {err.get('input')!r})")
        else:
            lines.append(f"{where}: {err.get('msg')} (got {err.get('input')!r})")
    return "\n".join(lines)


def deep_update(base: Mapping[str, Any], over: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with ``over`` merged in, recursing into nested mappings (YAML overrides, ``--set``)."""
    out = dict(base)
    for k, v in over.items():
        out[k] = deep_update(out[k], v) if isinstance(v, Mapping) and isinstance(out.get(k), Mapping) else v
    return out


def parse_json_object(text: str | None, option: str, what: str) -> dict | None:
    """A CLI option's JSON object (``{"checkpoint": "x.pt"}``) of ``what``; None for None; a ``ValueError``
    naming ``option`` for text that is not JSON or not an object."""
    if text is None:
        return None
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as e:
        raise ValueError(f"{option}: not JSON ({e}): {text!r}") from e
    if not isinstance(obj, dict):
        raise ValueError(f"{option}: expected a JSON object of {what}, got {text!r}")
    return obj


def parse_set_options(values: "list[str] | None") -> dict[str, Any]:
    """``--set a.b=1 --set c=[1,2]`` → ``{"a": {"b": 1}, "c": [1, 2]}`` (values parsed as YAML; the
    config models validate them)."""
    out: dict[str, Any] = {}
    for item in values or []:
        if "=" not in item:
            raise ConfigError(f"--set: expected key=value, got {item!r}")
        key, val = item.split("=", 1)
        cur = out
        parts = key.split(".")
        for part in parts[:-1]:
            cur = cur.setdefault(part, {})
        cur[parts[-1]] = yaml.safe_load(val)
    return out

