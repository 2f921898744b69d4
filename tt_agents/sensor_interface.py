"""Deprecated: the sensor interface moved to :mod:`tt_leaderboard.sensor_interface` (its main names are
re-exported by :mod:`tt_leaderboard`).

This module only re-exports those names, so that old imports keep working; it warns once on import.
"""

import warnings

from tt_leaderboard.sensor_interface import (
    Provider,
    SensorInterface,
    global_plans,
    register_sensor_provider,
    sensor_providers,
)

warnings.warn("tt_agents.sensor_interface is deprecated; import from tt_leaderboard.sensor_interface (or tt_leaderboard)",
              DeprecationWarning, stacklevel=2)

__all__ = ["Provider", "SensorInterface", "global_plans", "register_sensor_provider", "sensor_providers"]
