"""Agents by short name (``autopilot``, ``roach``, ...), ``package.module:Class``, or a CARLA-style
file path ``path/to/agent.py:Class``.

Registering an agent stores only its import path, so importing the registry never imports torch or a
model::

    from tt_agents.registry import register_agent, load_agent
    register_agent("roach", "teacher.agent:RoachAgent")
    agent = load_agent("roach", config="runs/roach/best.zip")
    agent = load_agent("my_pkg.my_agent:MyAgent", config={"foo": 1})   # a user's own agent
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tt_leaderboard.agent import Agent

__all__ = ["AgentLoadError", "RegisteredAgent", "agent_class", "agent_factory", "known_agents", "load_agent", "register_agent"]

_REGISTRY: dict[str, str] = {
    "autopilot": "tt_agents.autopilot:Autopilot",
    "roach": "teacher.agent:RoachAgent",
    "roach_eb": "tt_data.driver:RoachEBAgent",
    "student_dagger": "tt_data.dagger:StudentDAggerAgent",
    "tcp": "students.tcp.agent:TCPAgent",
    "thinktwice": "students.thinktwice.agent:ThinkTwiceAgent",
}


class AgentLoadError(ValueError):
    """An agent name or ``module:Class`` path that cannot be loaded."""


def register_agent(name: str, target: str, *, overwrite: bool = False) -> None:
    """Register ``name`` for the agent class at ``target`` (``"package.module:Class"``)."""
    if not isinstance(name, str) or not name or ":" in name:
        raise ValueError(f"register_agent: name must be a non-empty string without ':', got {name!r}")
    if not isinstance(target, str) or target.count(":") != 1:
        raise ValueError(f"register_agent: target must be 'module:Class', got {target!r}")
    if name in _REGISTRY and _REGISTRY[name] != target and not overwrite:
        raise ValueError(f"register_agent: {name!r} is already registered as {_REGISTRY[name]!r}")
    _REGISTRY[name] = target


def known_agents() -> dict[str, str]:
    """Short name -> ``module:Class`` of every registered agent."""
    return dict(_REGISTRY)


def agent_class(name_or_path: str) -> type[Agent]:
    """The agent class for a short name or a ``module:Class`` path (not instantiated)."""
    if not isinstance(name_or_path, str) or not name_or_path:
        raise AgentLoadError(f"agent: expected a name or 'module:Class', got {name_or_path!r}")
    if ":" in name_or_path:
        target = name_or_path
    elif name_or_path in _REGISTRY:
        target = _REGISTRY[name_or_path]
    else:
        raise AgentLoadError(
            f"agent: unknown agent {name_or_path!r}; known agents: {', '.join(sorted(_REGISTRY))} "
            f"(or give your own as 'package.module:Class')"
        )
    mod_name, _, cls_name = target.rpartition(":")
    if not mod_name or not cls_name:
        raise AgentLoadError(f"agent: {target!r} is not of the form 'package.module:Class' or 'path/to/file.py:Class'")
    if mod_name.endswith(".py") or "/" in mod_name:
        mod = _module_from_file(mod_name, name_or_path)
    else:
        try:
            mod = importlib.import_module(mod_name)
        except ImportError as e:
            raise AgentLoadError(f"agent: cannot import module {mod_name!r} for {name_or_path!r}: {e}") from e
    obj = mod
    for part in cls_name.split("."):
        if not hasattr(obj, part):
            raise AgentLoadError(f"agent: module {mod_name!r} has no attribute {cls_name!r}")
        obj = getattr(obj, part)
    if not (isinstance(obj, type) and issubclass(obj, Agent)):
        raise AgentLoadError(f"agent: {target!r} is not a subclass of tt_leaderboard.Agent")
    return obj


def _module_from_file(path: str, name_or_path: str):
    """The module of a CARLA-style agent file (``path/to/agent.py``), imported once per process under a
    name unique to its resolved path (worker processes import it the same way)."""
    file = Path(path).expanduser().resolve()
    if not file.is_file():
        raise AgentLoadError(f"agent: no agent file {path!r} (resolved to {file}) for {name_or_path!r}")
    name = f"tt_user_agent_{file.stem}_{hashlib.sha256(str(file).encode()).hexdigest()[:8]}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, file)
    if spec is None or spec.loader is None:
        raise AgentLoadError(f"agent: cannot import {file} for {name_or_path!r}")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    try:
        spec.loader.exec_module(mod)
    except Exception as e:  # noqa: BLE001 - whatever the user's file raises on import
        del sys.modules[name]
        raise AgentLoadError(f"agent: importing {file} failed: {type(e).__name__}: {e}") from e
    return mod


def load_agent(name_or_path: str, config: dict | str | None = None) -> Agent:
    """Instantiate an agent (its ``setup(config)`` runs in the constructor)."""
    return agent_class(name_or_path)(config)


@dataclass(frozen=True)
class RegisteredAgent:
    """A picklable :class:`~tt_leaderboard.agent.AgentFactory` for a registered name or ``module:Class``."""

    name: str
    config: Any = None

    def __call__(self) -> Agent:
        return load_agent(self.name, self.config)


def agent_factory(name_or_path: str, config: Any = None) -> RegisteredAgent:
    """The factory the leaderboard runner takes; resolves the class now, so a bad name fails here."""
    agent_class(name_or_path)
    return RegisteredAgent(name_or_path, config)

