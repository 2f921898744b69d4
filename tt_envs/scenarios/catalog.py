"""The LB 1.0 scenario catalogue: type number → class, and building a scenario from its entry."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from tt_envs.scenarios.base import Scenario
from tt_envs.scenarios.control_loss import ControlLoss
from tt_envs.scenarios.junction import JunctionScenario
from tt_envs.scenarios.leading_vehicle import LeadingVehicleBrakes
from tt_envs.scenarios.left_turn import UnprotectedLeftTurn
from tt_envs.scenarios.occluded_pedestrian import OccludedPedestrian
from tt_envs.scenarios.red_light import RedLightRunner
from tt_envs.scenarios.right_turn import RightTurnCrossingTraffic
from tt_envs.scenarios.turn_obstacle import TurnObstacle
from tt_envs.scenarios.unsignalized import UnsignalizedCrossing

#: LB 1.0 scenario number → class.
SCENARIO_CLASSES: dict[int, type[Scenario]] = {
    c.type_id: c
    for c in (ControlLoss, LeadingVehicleBrakes, OccludedPedestrian, TurnObstacle, RedLightRunner,
              UnprotectedLeftTurn, RightTurnCrossingTraffic, UnsignalizedCrossing)
}


def make_scenario(entry: Mapping[str, Any] | Any) -> Scenario:
    """A scenario from one entry dict (or any object with ``as_json()``, e.g. routes_io's ScenarioDef)."""
    if not isinstance(entry, Mapping) and hasattr(entry, "as_json"):
        entry = entry.as_json()
    if not isinstance(entry, Mapping):
        raise ValueError(f"scenario entry must be a dict, got {type(entry).__name__}")
    t = entry.get("type")
    if isinstance(t, bool) or not isinstance(t, (int, np.integer)) or int(t) not in SCENARIO_CLASSES:
        raise ValueError(f"scenario type must be one of {sorted(SCENARIO_CLASSES)}, got {t!r}")
    return SCENARIO_CLASSES[int(t)](entry)


def scenario_feasible(cmap, route, entry: Mapping[str, Any] | Any) -> tuple[bool, str]:
    """Whether ``entry`` can create its conflict on ``route`` (junction scenarios 7–10 need a junction
    with a conflicting movement on a suitable approach: an oncoming one for 8, a crossing one for
    7, 9, 10 — T junctions often lack it), and why not. Other types: always True here."""
    sc = make_scenario(entry)
    if isinstance(sc, JunctionScenario):
        idx = sc.resolve_trigger(route)
        return type(sc).feasible_on(cmap, route, idx, sc.params)
    return True, ""
