"""Any :class:`~tt_leaderboard.agent.Agent` as a policy in a plain Gymnasium loop::

    import gymnasium as gym
    import tt_envs  # registers the envs
    from tt_agents import load_agent
    from tt_agents.gym_adapter import AgentPolicy, run_episode

    env = gym.make("ThinkTwice-Route-v0", town="town01")
    policy = AgentPolicy(load_agent("autopilot"))
    obs, info = env.reset(seed=0)
    policy.reset(env)                    # after every env.reset: world, global plan
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        if terminated or truncated:
            break

    result = run_episode(env, load_agent("autopilot"), seed=0)   # the same, scored

The observation's sensor keys (``gnss``, ``imu``, ``speed``, ``bev``) become the agent's
``input_data`` in CARLA's layouts; sensors the observation lacks are read from the env's world
(``env.unwrapped.world``) by :class:`~tt_leaderboard.sensor_interface.SensorInterface`. Privileged agents
get that world through ``set_world``.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from tt_envs.leaderboard.rules import Rules
from tt_envs.leaderboard.scoring import RouteScorer
from tt_leaderboard.agent import Agent
from tt_leaderboard.sensor_interface import SensorInterface, global_plans

__all__ = ["AgentPolicy", "run_episode"]


class AgentPolicy:
    """Maps env observations to the env's action array ``[throttle, steer, brake]`` through an agent."""

    def __init__(self, agent: Agent, *, noise: bool = False) -> None:
        self.agent = agent
        self.sensors = SensorInterface(agent.sensors(), privileged=agent.privileged, noise=noise)
        self.world = None
        self.last_control = None

    def reset(self, env) -> None:
        """Call after every ``env.reset``: hands the new route (and world) to the agent."""
        world = env.unwrapped.world
        self.world = world
        if self.agent.privileged:
            self.agent.set_world(world)
        gps, plan = global_plans(world)
        self.agent.set_global_plan(gps, plan)

    def input_data(self, obs: dict | None) -> dict[str, tuple[int, Any]]:
        over: dict[str, Any] = {}
        if isinstance(obs, dict):
            if "gnss" in obs:
                over["sensor.other.gnss"] = np.asarray(obs["gnss"], np.float64)
            if "imu" in obs:
                over["sensor.other.imu"] = np.asarray(obs["imu"], np.float64)
            if "speed" in obs:
                over["sensor.speedometer"] = {"speed": float(np.asarray(obs["speed"]).reshape(-1)[0])}
            if "bev" in obs:
                over["sensor.privileged.bev"] = np.asarray(obs["bev"])
        return self.sensors.read(self.world, over)

    def __call__(self, obs: dict | None) -> np.ndarray:
        if self.world is None:
            raise RuntimeError("AgentPolicy: call reset(env) after env.reset() before stepping")
        control = self.agent(self.input_data(obs), float(self.world.time))
        self.last_control = control
        return control.as_array()


def run_episode(env, agent: Agent, seed: int | None = None, *, route=None, rules=None, route_id: str = "0",
                max_steps: int | None = None) -> dict:
    """Drive one episode of ``env`` with ``agent``; return the LB 1.0 record of the route.

    ``route``: (K, 2) world keypoints (``reset(options={"route": ...})``); ``rules``: the
    :class:`~tt_envs.leaderboard.rules.Rules` to score under (defaults). The episode ends when the
    env terminates / truncates or the scorer says the route has ended (blocked, deviation, timeout).
    The record gains ``meta.steps`` and ``meta.return``.
    """
    t0 = time.perf_counter()
    opts = {"route": np.asarray(route, float)} if route is not None else None
    obs, info = env.reset(seed=seed, options=opts)
    policy = AgentPolicy(agent)
    policy.reset(env)
    world = env.unwrapped.world
    scorer = RouteScorer(rules if rules is not None else Rules(), world.route, route_id)
    total, steps = 0.0, 0
    limit = max_steps if max_steps is not None else int(math.ceil(scorer.timeout_s / world.dt)) + 10
    crashed = None
    while steps < limit:
        try:
            action = policy(obs)
        except Exception as e:  # noqa: BLE001  (the leaderboard scores a crashing agent)
            crashed = e
            break
        obs, reward, terminated, truncated, info = env.step(action)
        steps += 1
        total += float(reward)
        scorer.update(info["events"])
        if scorer.done or terminated or truncated:
            break
    rec = scorer.finish(status_override="Failed - Agent crashed" if crashed is not None else None,
                        duration_system=time.perf_counter() - t0)
    rec.setdefault("meta", {})
    rec["meta"]["steps"] = steps
    rec["meta"]["return"] = total
    if crashed is not None:
        rec["meta"]["error"] = f"{type(crashed).__name__}: {crashed}"
    return rec
