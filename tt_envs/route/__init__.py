"""Routes: lane-graph planning, the 1 m dense route with RoadOptions, the ≤ 50 m global plan and the
TCP/ThinkTwice route planner that turns it into a target point and a command (SPEC §2)."""

from __future__ import annotations

from tt_envs.route.planning import (
    LANE_CHANGE_COST_M,
    LANE_CHANGE_LENGTH_M,
    LANE_CHANGE_MIN_M,
    LANE_CHANGE_LEAD_IN_M,
    DenseRoute,
    RoutePlanner,
    carla_gps_plan,
    ego_frame_target,
    global_plan,
    global_plan_gnss,
    plan_route,
    random_route,
    route_keypoint_indices,
    route_keypoints,
)

__all__ = [
    "LANE_CHANGE_COST_M",
    "LANE_CHANGE_LENGTH_M",
    "LANE_CHANGE_MIN_M",
    "LANE_CHANGE_LEAD_IN_M",
    "DenseRoute",
    "RoutePlanner",
    "carla_gps_plan",
    "ego_frame_target",
    "global_plan",
    "global_plan_gnss",
    "plan_route",
    "random_route",
    "route_keypoint_indices",
    "route_keypoints",
]
