"""The agents' side of the agent API: the registry and agent factories, the gym adapter."""

from __future__ import annotations

import pickle

import gymnasium as gym
import numpy as np
import pytest

import tt_envs  # noqa: F401  (registers the envs)
from tt_agents import Agent, Control, load_agent
from tt_agents.autopilot import Autopilot
from tt_agents.gym_adapter import AgentPolicy, run_episode
from tt_agents.registry import AgentLoadError, agent_factory, known_agents
from tt_leaderboard import AgentFactory


class EchoAgent(Agent):
    """A user's own agent: records its input and drives slowly."""

    def setup(self, config):
        self.seen = []
        self.throttle = float((config or {}).get("throttle", 0.3)) if isinstance(config, dict) else 0.3

    def sensors(self):
        return [
            {"type": "sensor.other.gnss", "id": "GPS"},
            {"type": "sensor.other.imu", "id": "IMU"},
            {"type": "sensor.speedometer", "id": "SPEED"},
        ]

    def run_step(self, input_data, timestamp):
        self.seen.append(input_data)
        return Control(self.throttle, 0.0, 0.0)


# --- registry -------------------------------------------------------------------------------------
def test_load_agent_by_name_and_path():
    a = load_agent("autopilot")
    assert isinstance(a, Autopilot) and a.privileged
    assert "autopilot" in known_agents()
    b = load_agent(f"{__name__}:EchoAgent", {"throttle": 0.5})
    assert isinstance(b, EchoAgent) and b.throttle == 0.5 and not b.privileged
    with pytest.raises(AgentLoadError, match=r"unknown agent 'nope'; known agents: .*autopilot"):
        load_agent("nope")
    with pytest.raises(AgentLoadError, match="cannot import module"):
        load_agent("no_such_module_xyz:Agent")
    with pytest.raises(AgentLoadError, match="no attribute"):
        load_agent(f"{__name__}:Missing")
    with pytest.raises(AgentLoadError, match="not a subclass"):
        load_agent("numpy:ndarray")
    with pytest.raises(ValueError, match=r"AutopilotConfig.speedfactor: unknown key \(got 1.0\)"):
        load_agent("autopilot", {"speedfactor": 1.0})
    with pytest.raises(ValueError, match=r"AutopilotConfig.max_speed: .*\(got 'fast'\)"):
        load_agent("autopilot", {"max_speed": "fast"})


# --- gym adapter --------------------------------------------------------------------------------
def test_gym_adapter_user_agent_gets_carla_layouts():
    env = gym.make("ThinkTwice-Route-v0", town="town01", vehicles=0, pedestrians=0, route_length=(100.0, 150.0))
    agent = load_agent(f"{__name__}:EchoAgent")
    obs, _ = env.reset(seed=1)
    pol = AgentPolicy(agent)
    with pytest.raises(RuntimeError, match="reset"):
        AgentPolicy(agent)(obs)
    pol.reset(env)
    assert len(agent._global_plan) == len(agent._global_plan_world_coord) >= 2
    assert set(agent._global_plan[0][0]) == {"lat", "lon", "z"}
    for _ in range(5):
        action = pol(obs)
        assert action.shape == (3,) and action.dtype == np.float32
        obs, *_ = env.step(action)
    frame, gnss = agent.seen[-1]["GPS"]
    assert gnss.shape == (3,) and abs(gnss[0] - 42.0) < 0.1 and isinstance(frame, int)
    assert agent.seen[-1]["IMU"][1].shape == (7,)
    assert agent.seen[-1]["SPEED"][1]["speed"] > 0.0
    env.close()


def test_gym_adapter_runs_an_episode_with_the_autopilot():
    env = gym.make("ThinkTwice-Route-v0", town="town01", vehicles=5, pedestrians=5, route_length=(120.0, 200.0))
    rec = run_episode(env, load_agent("autopilot"), seed=0)
    assert rec["status"] == "Completed", rec["status"]
    assert rec["scores"]["score_route"] == 100.0
    assert not rec["infractions"]["collisions_vehicle"] and not rec["infractions"]["red_light"]
    assert rec["meta"]["steps"] > 10
    env.close()


def test_agent_factory_is_picklable_and_fails_early_on_a_bad_name():
    """The runner is given a factory (it never imports agents): it pickles to worker processes, builds
    a fresh agent per call, and a bad name fails when the factory is made, before any route."""
    f = agent_factory(f"{__name__}:EchoAgent", {"throttle": 0.5})
    g = pickle.loads(pickle.dumps(f))
    assert isinstance(f, AgentFactory) and g == f and (g.name, g.config) == (f"{__name__}:EchoAgent", {"throttle": 0.5})
    a, b = g(), g()
    assert a is not b and isinstance(a, EchoAgent) and a.throttle == 0.5
    with pytest.raises(AgentLoadError, match="unknown agent 'nope'"):
        agent_factory("nope")

