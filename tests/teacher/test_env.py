"""teacher.env: Roach's reward terms on hand-made states, the wrapper, the multi-town env."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import TINY_BEV, TINY_ENV

from teacher.config import RewardConfig
from teacher.env import (
    LateralDeviation,
    MultiTownEnv,
    desired_speed,
    hazard_speed,
    pedestrian_hazard_distance,
    step_reward_terms,
    terminal_reward,
    vehicle_hazard_distance,
)


def test_desired_speed_with_hazards():
    c = RewardConfig()
    assert desired_speed(c) == 6.0
    assert desired_speed(c, vehicle=20.0) == 6.0
    assert desired_speed(c, vehicle=13.0) == pytest.approx(6.0)
    assert desired_speed(c, vehicle=10.5) == pytest.approx(6.0 * 2.5 / 5)  # 8 m stop + 5 m ramp
    assert desired_speed(c, vehicle=7.0) == 0.0
    assert desired_speed(c, pedestrian=8.0) == pytest.approx(6.0 * 2 / 5)  # 6 m stop
    assert desired_speed(c, light=7.5) == pytest.approx(3.0)  # 5 m stop
    assert desired_speed(c, stop_sign=4.0) == 0.0
    # the minimum over hazards
    assert desired_speed(c, vehicle=12.0, light=6.0) == pytest.approx(min(6 * 4 / 5, 6 * 1 / 5))
    assert hazard_speed(None, 5, 5, 6) == 6.0


def test_step_terms_speed_position_rotation_action():
    c = RewardConfig()
    t = step_reward_terms(c, speed=6.0, v_des=6.0, lateral_m=0.0, heading_error=0.0, steer=0.1, last_steer=0.1)
    assert t == {"r_speed": 1.0, "r_position": 0.0, "r_rotation": 0.0, "r_action": 0.0}
    # speed term with a hazard: v_des 0 and driving 3 m/s
    v_des = desired_speed(c, vehicle=8.0)
    t = step_reward_terms(c, speed=3.0, v_des=v_des, lateral_m=1.0, heading_error=-0.3, steer=0.0, last_steer=0.05)
    assert t["r_speed"] == pytest.approx(1 - 3 / 6)
    assert t["r_position"] == pytest.approx(-0.5)
    assert t["r_rotation"] == pytest.approx(-0.3)
    assert t["r_action"] == pytest.approx(-0.1)
    # heading error wraps; a steer change below 0.01 is not penalised
    t = step_reward_terms(c, speed=0.0, v_des=6.0, lateral_m=-2.0, heading_error=2 * math.pi - 0.2, steer=0.505, last_steer=0.5)
    assert t["r_speed"] == pytest.approx(0.0)
    assert t["r_position"] == pytest.approx(-1.0)
    assert t["r_rotation"] == pytest.approx(-0.2)
    assert t["r_action"] == 0.0


def test_terminal_penalties():
    assert terminal_reward("collision", 4.0) == pytest.approx(-5.0)
    assert terminal_reward("red_light", 2.0) == pytest.approx(-3.0)
    assert terminal_reward("stop_sign", 1.5) == pytest.approx(-2.5)
    assert terminal_reward("blocked", 0.0) == -1.0
    assert terminal_reward("lateral_deviation", 5.0) == -1.0
    assert terminal_reward("route_completed", 5.0) == 0.0
    assert terminal_reward(None, 5.0) == 0.0


def test_lateral_deviation_threshold():
    lat = LateralDeviation(3.5, 0.8, 0.5)
    assert not any(lat.update(x) for x in (0.0, 1.0, 1.7, 2.4, 3.1, 3.5))
    assert lat.update(3.6)  # creeping past 3.5 m
    lat.reset(0.2)
    assert not lat.update(4.0)  # a jump of > 0.8 m in a tick (the route switched lanes) is allowed
    assert not lat.update(3.9)  # getting back: the threshold is the last distance (4.0)
    assert not lat.update(3.9)
    assert lat.update(4.0)  # drifting away again past max(3.5, last)
    lat.reset(0.0)
    assert not lat.update(0.7) and not lat.update(1.4)  # < 0.8 m per tick below 3.5 m: fine


def test_hazard_geometry():
    ego, yaw = (0.0, 0.0), 0.0  # facing +x; +y is the ego's right
    boxes = np.array([[10.0, 0.5, 0.0, 4.5, 2.0], [5.0, 3.5, 0.0, 4.5, 2.0], [-5.0, 0.0, 0.0, 4.5, 2.0]])
    assert vehicle_hazard_distance(ego, yaw, boxes, 13.0, 2.0) == pytest.approx(math.hypot(10, 0.5))
    assert vehicle_hazard_distance(ego, yaw, boxes[1:], 13.0, 2.0) is None  # next lane / behind
    assert vehicle_hazard_distance(ego, yaw, boxes[:1], 9.0, 2.0) is None  # beyond reach
    # rotated ego facing +y: a car 6 m ahead in its frame
    assert vehicle_hazard_distance(ego, math.pi / 2, np.array([[0.0, 6.0, 0.0, 4.5, 2.0]]), 13.0, 2.0) == pytest.approx(6.0)
    # pedestrian 8 m ahead, 4 m to the side, walking across at 1.5 m/s -> hazard via look-ahead
    ped = np.array([[8.0, 4.0, 0.0, 0.8, 0.8]])
    assert pedestrian_hazard_distance(ego, yaw, ped, np.array([[0.0, -1.5]]), 11.0, 2.5) == pytest.approx(math.hypot(8, 4))
    assert pedestrian_hazard_distance(ego, yaw, ped, np.array([[0.0, 1.5]]), 11.0, 2.5) is None  # walking away


def test_wrapper_reward_is_the_sum_of_its_terms():
    env = MultiTownEnv(TINY_ENV, None, TINY_BEV, vehicles=5, pedestrians=2)
    obs, info = env.reset(seed=3)
    assert obs["bev"].shape == (15, 48, 48) and obs["bev"].dtype == np.uint8 and obs["state"].shape == (6,)
    assert env.observation_space.contains(obs)
    steer = 0.0
    for k in range(30):
        steer = 0.2 if k % 2 else 0.0
        obs, r, te, tr, info = env.step(np.array([0.6, steer], np.float32))
        terms = info["r_speed"] + info["r_position"] + info["r_rotation"] + info["r_action"] + info["r_terminal"]
        assert r == pytest.approx(terms)
        assert info["r_action"] == pytest.approx(-0.1 if k else 0.0)  # steer alternates from the 2nd tick
        assert info["r_speed"] == pytest.approx(1 - abs(env.world.ego.forward_speed - info["v_des"]) / 6.0)
        if te or tr:
            break
    assert env.world.control[0] == pytest.approx(0.6) and env.world.control[2] == 0.0
    env.step(np.array([-0.5, 0.0], np.float32))
    assert env.world.control[0] == 0.0 and env.world.control[2] == pytest.approx(0.5)
    env.close()


def test_town05_is_never_a_training_town():
    with pytest.raises(ValueError, match="held-out"):
        MultiTownEnv({"towns": ["town01", "town05"]})
    env = MultiTownEnv(TINY_ENV, None, TINY_BEV, vehicles=0, pedestrians=0)
    with pytest.raises(ValueError, match="held-out"):
        env.reset(seed=0, options={"town": "town05"})


def test_suite_episodes_reset_the_world_once_with_their_scenarios(monkeypatch):
    from tt_envs.world import World

    calls = []
    orig = World.reset
    monkeypatch.setattr(World, "reset", lambda self, *a, **k: (calls.append(k.get("scenarios")), orig(self, *a, **k))[1])
    env = MultiTownEnv({**TINY_ENV, "suite_share": 1.0}, None, TINY_BEV)
    calls.clear()  # building the env may reset its world once
    obs, _info = env.reset(seed=3)
    assert len(calls) == 1 and calls[0]  # one reset, and it placed the route's scenarios
    assert env.world.scenario_manager is not None and obs["bev"].shape == (15, 48, 48)
