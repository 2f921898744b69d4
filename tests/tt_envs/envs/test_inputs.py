"""Bad input to the envs is refused with an error naming the field and the value."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import tt_envs  # noqa: F401  (registers the envs)
from tt_envs.envs.route_env import checked_action


@pytest.mark.parametrize(
    "action, match",
    [(np.array([0.5, 0.0, 0.0]) + 0j, "real numbers"), (np.zeros((3, 1)), r"shape \(3,\), got shape \(3, 1\)"),
     (np.zeros(2), r"got shape \(2,\)"), ([True, False, False], "real numbers"), (["a", "b", "c"], "real numbers"),
     ([0.0, np.nan, 0.0], "finite")],
)
def test_malformed_actions_are_refused(action, match):
    with pytest.raises(ValueError, match=match):
        checked_action(action, 3, "3 values (throttle, steer, brake)")


def test_a_good_action_passes_as_float64():
    a = checked_action([1, 0.5, 0], 3, "3 values")
    assert a.dtype == np.float64 and a.tolist() == [1.0, 0.5, 0.0]


@pytest.mark.parametrize("key, value", [("lidar_channels", -1), ("lidar_channels", 2.5), ("camera_width", 0), ("lidar_horizontal_resolution", True)])
def test_bad_sensor_keywords_are_refused(key, value):
    with pytest.raises(ValueError, match=rf"{key}: must be an integer"):
        gym.make("ThinkTwice-Route-v0", town="town01", vehicles=0, pedestrians=0, **{key: value})
