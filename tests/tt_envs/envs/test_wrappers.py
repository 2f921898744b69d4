"""``FlattenSensors`` lets SB3's MultiInputPolicy train on Route-v0, as the README says: a flat Dict
whose leaves are the nested ones (same arrays), and PPO runs 64 steps without the nested-space warning."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
from gymnasium import spaces

import tt_envs  # noqa: F401  (registers the envs)
from tt_envs.wrappers import FlattenSensors

SMALL = dict(town="town01", vehicles=4, pedestrians=0, cameras=("front",), camera_outputs=("rgb", "depth"),
             camera_width=64, camera_height=48, lidar_channels=4, lidar_horizontal_resolution=32, bev_size=64)


def test_flat_keys_hold_the_nested_arrays():
    raw = gym.make("ThinkTwice-Route-v0", **SMALL)
    env = FlattenSensors(gym.make("ThinkTwice-Route-v0", **SMALL))
    nested, _ = raw.reset(seed=3)
    flat, _ = env.reset(seed=3)
    assert not any(isinstance(s, spaces.Dict) for s in env.observation_space.spaces.values())
    assert {"cameras_front_rgb", "cameras_front_depth", "lidar_points", "lidar_count", "bev", "speed"} <= set(flat)
    np.testing.assert_array_equal(flat["cameras_front_rgb"], nested["cameras"]["front"]["rgb"].transpose(2, 0, 1))  # SB3's layout
    np.testing.assert_array_equal(flat["cameras_front_depth"], nested["cameras"]["front"]["depth"])
    np.testing.assert_array_equal(flat["lidar_points"], nested["lidar"]["points"])
    assert env.observation_space.contains(flat)


def test_sb3_ppo_multi_input_policy_runs_on_route_v0():
    from stable_baselines3 import PPO

    env = FlattenSensors(gym.make("ThinkTwice-Route-v0", **SMALL))
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)  # SB3's "Nested observation spaces are not supported"
        model = PPO("MultiInputPolicy", env, n_steps=64, batch_size=32, n_epochs=1, seed=0, device="cpu")
    model.learn(64)
    assert model.num_timesteps == 64
