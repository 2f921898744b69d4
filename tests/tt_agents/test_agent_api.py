"""The agent API: sensor rules, the registry and agent factories, Control, the gym adapter."""

from __future__ import annotations

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest

import tt_envs  # noqa: F401  (registers the envs)
from tt_agents import Agent, Control, SensorConfigError, load_agent, validate_sensors
from tt_agents.autopilot import Autopilot
from tt_agents.gym_adapter import AgentPolicy, run_episode
from tt_agents.base import AgentFactory
from tt_agents.registry import AgentLoadError, agent_factory, known_agents
from tt_agents.sensor_interface import SensorInterface


def _cam(i: int, typ: str = "sensor.camera.rgb", **kw) -> dict:
    d = {"type": typ, "id": f"cam{i}", "x": 1.5, "y": 0.0, "z": 2.5, "roll": 0.0, "pitch": 0.0, "yaw": 0.0,
         "width": 1600, "height": 900, "fov": 150}
    d.update(kw)
    return d


LIDAR = {"type": "sensor.lidar.ray_cast", "id": "lidar", "x": 0.0, "y": 0.0, "z": 2.5, "roll": 0.0, "pitch": 0.0, "yaw": -90.0}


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


# --- sensor rules ---------------------------------------------------------------------------------
def test_thinktwice_sensor_suite_is_valid():
    poses = [(1.5, 0.0, 2.5, 0.0), (0.0, -0.3, 2.5, -90.0), (0.0, 0.3, 2.5, 90.0), (-1.6, 0.0, 2.5, 180.0)]
    specs = [_cam(i, x=x, y=y, z=z, yaw=yaw) for i, (x, y, z, yaw) in enumerate(poses)]
    specs += [_cam(10 + i, "sensor.camera.depth", x=x, y=y, z=z, yaw=yaw) for i, (x, y, z, yaw) in enumerate(poses)]
    specs += [_cam(20 + i, "sensor.camera.semantic_segmentation", x=x, y=y, z=z, yaw=yaw) for i, (x, y, z, yaw) in enumerate(poses)]
    specs += [LIDAR, {"type": "sensor.other.gnss", "id": "gps"}, {"type": "sensor.other.imu", "id": "imu"},
              {"type": "sensor.speedometer", "id": "speed"}]
    out = validate_sensors(specs)
    assert len(out) == len(specs)
    assert out[-3]["x"] == 0.0  # GNSS pose defaulted
    with pytest.raises(SensorConfigError, match="supervision"):
        validate_sensors(specs, supervision=False)


@pytest.mark.parametrize(
    "specs, match",
    [
        ([_cam(i) for i in range(5)], r"'cam4'.*too many sensor\.camera\.rgb"),
        ([LIDAR, dict(LIDAR, id="lidar2")], r"'lidar2'.*too many sensor\.lidar\.ray_cast"),
        ([_cam(0, x=3.5, z=0.0)], r"'cam0'.*'x', 'y', 'z'.*3\.50 m"),
        ([_cam(0, x=1.5, z=2.6)], r"'cam0'.*3\.00 m"),  # 3.001 m: z counts, as in the leaderboard
        ([{"type": "sensor.other.radar", "id": "radar"}], r"'radar'.*'type'.*unknown sensor type"),
        ([_cam(0), _cam(0)], r"'cam0'.*duplicate id"),
        ([{k: v for k, v in _cam(0).items() if k != "fov"}], r"'cam0'.*missing field 'fov'"),
        ([{k: v for k, v in LIDAR.items() if k != "z"}], r"'lidar'.*missing field 'z'"),
        ([_cam(0, width=0)], r"'cam0'.*'width'"),
        ([_cam(0, yaw=float("nan"))], r"'cam0'.*'yaw'.*finite"),
        ([{"type": "sensor.privileged.bev", "id": "bev"}], r"'bev'.*privileged"),
        ([{"id": "x"}], r"'x'.*missing field 'type'"),
    ],
)
def test_sensor_validation_errors(specs, match):
    with pytest.raises(SensorConfigError, match=match):
        validate_sensors(specs)
    assert issubclass(SensorConfigError, ValueError)


def test_bev_allowed_for_privileged_and_camera_renderer_missing_is_clear():
    assert validate_sensors([{"type": "sensor.privileged.bev", "id": "bev"}], privileged=True)
    try:
        SensorInterface([_cam(0)])
    except NotImplementedError as e:  # until the sensor suite registers a renderer
        assert "'cam0'" in str(e) and "register_sensor_provider" in str(e)


# --- registry / Control ---------------------------------------------------------------------------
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


def test_control_validation():
    c = Control(1.5, -2.0, -0.1)
    assert (c.throttle, c.steer, c.brake) == (1.0, -1.0, 0.0)
    assert Control(0.2, math.inf, 0.0).steer == 1.0
    for field, args in (("throttle", (math.nan, 0, 0)), ("steer", (0, math.nan, 0)), ("brake", (0, 0, float("nan")))):
        with pytest.raises(ValueError, match=f"Control.{field}: NaN"):
            Control(*args)
    with pytest.raises(ValueError, match="Control.throttle: must be a number"):
        Control("fast", 0, 0)
    np.testing.assert_allclose(Control(0.5, 0.25, 0.0).as_array(), [0.5, 0.25, 0.0])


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

