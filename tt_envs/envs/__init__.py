"""Gymnasium environments of thinktwice-gym."""

from tt_envs.envs.route_env import PrivilegedEnv, RouteEnv, ThinkTwiceEnv

__all__ = ["PrivilegedEnv", "RouteEnv", "ThinkTwiceEnv"]
