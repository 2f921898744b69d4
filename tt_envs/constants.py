"""Named constants taken from ``shared/SPEC.md``; every rule or reference number lives here once.

Frames (SPEC §1). The **world frame** is CARLA's: x east, y south (so y is to the *right* of x), z up,
metres, yaw in radians positive clockwise seen from above, i.e. ``yaw = atan2(dy, dx)``. highway-env's
road coordinates use the very same convention (x right, y down on screen, heading ``atan2(dy, dx)``),
so highway-env lanes are used in world coordinates without conversion. The **ego frame** is x forward,
y right, z up; ``tt_envs.geometry.world_to_ego`` is the one conversion boundary.
"""

from __future__ import annotations

from enum import IntEnum


class RoadOption(IntEnum):
    """CARLA's ``RoadOption`` values (SPEC §1)."""

    VOID = -1
    LEFT = 1
    RIGHT = 2
    STRAIGHT = 3
    LANEFOLLOW = 4
    CHANGELANELEFT = 5
    CHANGELANERIGHT = 6


#: Students one-hot the 6 real options; VOID is mapped to LANEFOLLOW (SPEC §1).
NUM_COMMANDS = 6


def command_index(option: int) -> int:
    """Index 0..5 of a RoadOption for one-hot encoding (VOID -> LANEFOLLOW)."""
    option = int(option)
    if option == RoadOption.VOID:
        option = RoadOption.LANEFOLLOW
    if not 1 <= option <= 6:
        raise ValueError(f"command: unknown RoadOption value {option!r}")
    return option - 1


# --- Tick (SPEC §1) -------------------------------------------------------------------------------
#: Default simulation tick: 10 Hz like Roach's training (CARLA's leaderboard runs 20 Hz).
DEFAULT_TICK_HZ = 10.0

# --- GNSS / IMU (SPEC §1) ---------------------------------------------------------------------------
EARTH_RADIUS_EQUA = 6378137.0
GNSS_REF_LAT = 42.0
GNSS_REF_LON = 2.0
#: metres per degree used by agents to convert GNSS back to local metres (lat, lon).
GNSS_SCALE = (111324.60662786, 111319.490945)

# --- Route given to the agent (SPEC §2) -----------------------------------------------------------
DENSE_ROUTE_SPACING_M = 1.0
GLOBAL_PLAN_MAX_SPACING_M = 50.0
TARGET_POINT_PLANNER = (4.0, 50.0)  # (min_distance, max_distance)
COMMAND_PLANNER = (7.5, 25.0)

# --- Privileged BEV (SPEC §7) ---------------------------------------------------------------------
BEV_SIZE_PX = 192
BEV_PIXELS_PER_METER = 5.0
BEV_EGO_FROM_BOTTOM_PX = 40
BEV_HISTORY_TICKS = (-16, -11, -6, -1)
BEV_NUM_CHANNELS = 15
BEV_ROUTE_POINTS = 80
BEV_ROUTE_THICKNESS_PX = 16
BEV_MARKING_SOLID = 255
BEV_MARKING_BROKEN = 120
BEV_LIGHT_GREEN = 80
BEV_LIGHT_YELLOW = 170
BEV_LIGHT_RED = 255
BEV_STOP_SIGN = 255
BEV_PEDESTRIAN_SCALE = 2.0
BEV_PEDESTRIAN_MIN_SIZE_M = 0.8

# --- Leaderboard limits used by the simulation core (SPEC §3) -------------------------------------
RED_LIGHT_CHECK_DISTANCE_M = 15.0
STOP_SIGN_LOOKAHEAD_M = 20.0
STOPPED_SPEED_MS = 0.1
OUTSIDE_LANE_MARGIN_M = 1.3
WRONG_WAY_HEADING_DEG = 120.0
