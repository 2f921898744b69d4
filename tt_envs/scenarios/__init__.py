"""CARLA Leaderboard 1.0 scenarios (SPEC §4) on our simulator: types 1, 2, 3, 4, 7, 8, 9 and 10.

``World.reset(seed, route_keypoints, scenarios=entries)`` attaches a :class:`ScenarioManager` built
from the route's scenario entries (routes_io's format, see :mod:`tt_envs.scenarios.base`); the world
then calls it twice per tick. Scenario actors are ordinary members of the world's vehicle fleet and
pedestrian crowd; props are exposed by ``World.scenario_props()``.
"""

from __future__ import annotations

from tt_envs.scenarios.base import DONE, IDLE, RUNNING, TRIGGER_RADIUS_M, Scenario
from tt_envs.scenarios.catalog import (SCENARIO_CLASSES, ControlLoss, JunctionScenario, LeadingVehicleBrakes,
                                       OccludedPedestrian, RedLightRunner, RightTurnCrossingTraffic, TurnObstacle,
                                       UnprotectedLeftTurn, UnsignalizedCrossing, make_scenario, scenario_feasible)
from tt_envs.scenarios.manager import ScenarioManager

__all__ = [
    "DONE", "IDLE", "RUNNING", "TRIGGER_RADIUS_M", "SCENARIO_CLASSES", "Scenario", "ScenarioManager",
    "make_scenario", "scenario_feasible", "JunctionScenario", "ControlLoss", "LeadingVehicleBrakes", "OccludedPedestrian", "TurnObstacle",
    "RedLightRunner", "UnprotectedLeftTurn", "RightTurnCrossingTraffic", "UnsignalizedCrossing",
]
