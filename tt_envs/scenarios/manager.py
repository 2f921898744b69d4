"""The per-episode scenario manager the :class:`~tt_envs.world.World` calls twice per tick."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from tt_envs.scenarios.base import DONE, RUNNING, Scenario
from tt_envs.scenarios.catalog import make_scenario

__all__ = ["ScenarioManager"]


class ScenarioManager:
    """All scenarios of one episode. Built by ``World.reset(..., scenarios=entries)``."""

    def __init__(self, world, entries: Sequence[Mapping[str, Any]], rng: np.random.Generator) -> None:
        self.scenarios: list[Scenario] = [make_scenario(e) for e in entries]
        for sc, r in zip(self.scenarios, rng.spawn(len(self.scenarios))):
            sc.bind(world, r)
        self.agent_control: tuple[float, float, float] | None = None
        self.applied_control: tuple[float, float, float] | None = None
        props = [sc.props() for sc in self.scenarios if len(sc.props())]
        self._props = np.concatenate(props) if props else np.zeros((0, 5))

    def before_ego(self, world, control: tuple[float, float, float]) -> tuple[float, float, float]:
        """The control the ego dynamics get this tick (the agent's, perturbed by running scenarios)."""
        c = (float(control[0]), float(control[1]), float(control[2]))
        self.agent_control = c
        for sc in self.scenarios:
            if sc.state == RUNNING:
                c = sc.control(world, c)
        c = (min(max(c[0], 0.0), 1.0), min(max(c[1], -1.0), 1.0), min(max(c[2], 0.0), 1.0))
        self.applied_control = c
        return c

    def before_traffic(self, world) -> None:
        """Triggers and scenario actors, after the ego moved and the signals updated."""
        for sc in self.scenarios:
            if sc.state != DONE:
                sc.tick(world)

    def props(self) -> np.ndarray:
        """(K, 5) boxes of every scenario prop of the episode."""
        return self._props

    @property
    def states(self) -> list[str]:
        return [sc.state for sc in self.scenarios]

    def summary(self) -> list[dict[str, Any]]:
        return [sc.summary() for sc in self.scenarios]
