"""Deprecated: the agent API moved to :mod:`tt_leaderboard.agent` (re-exported by :mod:`tt_leaderboard`).

This module only re-exports those names, so that old imports keep working; it warns once on import.
"""

import warnings

from tt_leaderboard.agent import (
    BEV_TYPE,
    CAMERA_TYPES,
    LIDAR_TYPE,
    MAX_SENSOR_RADIUS_M,
    SENSOR_LIMITS,
    SENSOR_TYPES,
    SUPERVISION_TYPES,
    Agent,
    AgentFactory,
    Control,
    SensorConfigError,
    validate_sensors,
)

warnings.warn("tt_agents.base is deprecated; import from tt_leaderboard.agent (or tt_leaderboard)", DeprecationWarning, stacklevel=2)

__all__ = [
    "BEV_TYPE",
    "CAMERA_TYPES",
    "LIDAR_TYPE",
    "MAX_SENSOR_RADIUS_M",
    "SENSOR_LIMITS",
    "SENSOR_TYPES",
    "SUPERVISION_TYPES",
    "Agent",
    "AgentFactory",
    "Control",
    "SensorConfigError",
    "validate_sensors",
]
