"""Fuzz: 1000 short episodes with random ``gym.make`` keywords (within their documented ranges),
random routes and random / extreme actions, with no crash. A crash here is a bug a user would hit."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

import tt_envs  # noqa: F401  (registers the envs)
from tt_envs.route.planning import random_route, route_keypoints
from tt_envs.towns import PRESETS, get_town

EPISODES = 1000
CONFIGS = 25
MAX_TICKS = 20


def _keywords(rng: np.random.Generator) -> dict:
    lo = float(rng.uniform(50.0, 400.0))
    return {
        "town": str(rng.choice(sorted(PRESETS))),
        "vehicles": int(rng.integers(0, 40)),
        "pedestrians": int(rng.integers(0, 30)),
        "tick_hz": float(rng.choice([5.0, 10.0, 20.0])),
        "bev_size": int(rng.choice([32, 48, 64])),
        "bev_pixels_per_meter": float(rng.uniform(1.0, 6.0)),
        "route_length": (lo, lo + float(rng.uniform(0.0, 800.0))),
        "jaywalk_share": float(rng.uniform(0.0, 1.0)),
    }


def _action(rng: np.random.Generator, env) -> object:
    kind = rng.integers(0, 5)
    if kind == 0:
        return env.action_space.sample()
    if kind == 1:  # a corner of the box
        return rng.choice([0.0, 1.0], 3) * np.array([1.0, 2.0, 1.0]) - np.array([0.0, 1.0, 0.0])
    if kind == 2:  # far outside the box: clipped
        return rng.uniform(-1e6, 1e6, 3)
    if kind == 3:  # plain Python ints / floats
        return [int(rng.integers(0, 2)), float(rng.uniform(-1, 1)), 0]
    return np.array([1.0, float(rng.uniform(-1, 1)), 1.0], np.float32)  # throttle and brake at once


def test_a_thousand_random_short_episodes_do_not_crash():
    rng = np.random.default_rng(20261218)
    episodes = ticks = 0
    for c in range(CONFIGS):
        kw = _keywords(rng)
        env_id = "ThinkTwice-Route-v0" if c % 12 == 11 else "ThinkTwice-Privileged-v0"
        extra = {"cameras": ("front",), "camera_width": 32, "camera_height": 16, "lidar_channels": 4,
                 "lidar_horizontal_resolution": 64} if env_id == "ThinkTwice-Route-v0" else {}
        env = gym.make(env_id, **kw, **extra)
        cmap = get_town(kw["town"])
        for _ in range(EPISODES // CONFIGS):
            options = None
            if rng.random() < 0.3:
                r = random_route(cmap, np.random.default_rng(int(rng.integers(1 << 31))), 30.0, 600.0)
                options = {"route": route_keypoints(r)}
            obs, info = env.reset(seed=int(rng.integers(1 << 31)), options=options)
            assert env.observation_space.contains(obs), (kw, env_id)
            for _ in range(int(rng.integers(1, MAX_TICKS + 1))):
                obs, reward, terminated, truncated, info = env.step(_action(rng, env))
                ticks += 1
                assert np.isfinite(reward)
                if terminated or truncated:
                    break
            episodes += 1
        env.close()
    assert episodes >= EPISODES and ticks > EPISODES
