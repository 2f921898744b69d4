"""teacher.dagger.labels: the label median, returns, the minibatch weights."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import plain_bc

from teacher.dagger.labels import discounted, frame_weights, median_labels


def test_median_labels_removes_short_runs_and_keeps_a_brake_onset():
    # cruising with a one-tick full brake (a flickering forecast), then a sustained stop with a two-tick
    # "go" inside it, then the start
    acc = np.array([0.3, 0.3, -1.0, 0.3, 0.3, 0.3, -1.0, -1.0, -1.0, 0.6, 0.6, -1.0, -1.0, -1.0, 0.5, 0.5, 0.5], np.float32)
    out = median_labels(acc, 5)
    assert out[2] == pytest.approx(0.3)  # the spike is gone
    assert out[:6].tolist() == pytest.approx([0.3] * 6)
    assert out[6:14].tolist() == pytest.approx([-1.0] * 8)  # the onset stays at tick 6, the short go is filled
    assert out[14:].tolist() == pytest.approx([0.5] * 3)  # the start is not delayed
    assert median_labels(acc, 3)[9:11].tolist() == pytest.approx([0.6, 0.6])  # a window of 3 keeps 2-tick runs
    assert median_labels(acc, 1).tolist() == pytest.approx(acc.tolist())
    assert median_labels(np.zeros(0), 5).shape == (0,)
    # the episode's ends are padded with its first / last label: a brake in the last two ticks survives
    assert median_labels(np.array([0.4, 0.4, 0.4, -1.0, -1.0]), 5)[-2:].tolist() == pytest.approx([-1.0, -1.0])


def test_discounted_returns():
    assert discounted([1.0, 1.0, 1.0], 0.5).tolist() == pytest.approx([1.75, 1.5, 1.0])
    assert discounted([], 0.9).shape == (0,)


def test_frame_weights_take_the_largest_weight_times_the_failure_weight():
    # brake while moving, start while standing, a turn, a braking turn, cruising; 0.1 s ticks
    labels = np.array([[-1.0, 0.0], [0.5, 0.0], [0.3, 0.5], [-1.0, -0.4], [0.3, 0.1]], np.float32)
    speed = np.array([3.0, 0.2, 3.0, 3.0, 3.0])
    cfg = plain_bc(brake_weight=3.0, start_weight=5.0, turn_weight=4.0, failure_weight=2.0, failure_window_s=0.2)
    assert frame_weights(labels, speed, cfg, failed_policy_episode=False, dt=0.1).tolist() == [3, 5, 4, 4, 1]
    assert frame_weights(labels, speed, cfg, failed_policy_episode=True, dt=0.1).tolist() == [3, 5, 4, 8, 2]
    assert set(frame_weights(labels, speed, plain_bc(), failed_policy_episode=True, dt=0.1)) == {1.0}
