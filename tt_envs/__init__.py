"""thinktwice-gym: CARLA-free towns, traffic, sensors and Leaderboard-1.0 scoring for ThinkTwice.

Importing this package registers the Gymnasium environments::

    import gymnasium as gym
    import tt_envs  # noqa: F401
    env = gym.make("ThinkTwice-Privileged-v0", town="town05")
"""

from __future__ import annotations

from gymnasium.envs.registration import register, registry

__version__ = "0.1.0"

for _id, _entry in (
    ("ThinkTwice-Route-v0", "tt_envs.envs.route_env:RouteEnv"),
    ("ThinkTwice-Privileged-v0", "tt_envs.envs.route_env:PrivilegedEnv"),
):
    if _id not in registry:
        register(id=_id, entry_point=_entry, disable_env_checker=False)
