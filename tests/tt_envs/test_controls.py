"""tt_envs.controls: Roach's acc ↔ (throttle, steer, brake) mapping, one control and a column alike."""

from __future__ import annotations

import numpy as np

from tt_envs.controls import acc_to_control, control_to_acc, executed_acc


def test_acc_to_control_splits_the_acc_into_throttle_or_brake_and_clips():
    assert acc_to_control(0.7, -0.2) == (0.7, -0.2, 0.0)
    assert acc_to_control(-0.4, 0.3) == (0.0, 0.3, 0.4)
    assert acc_to_control(2.0, -3.0) == (1.0, -1.0, 0.0)
    assert acc_to_control(-5.0, 0.0) == (0.0, 0.0, 1.0)


def test_a_control_reads_back_as_brake_when_braking_else_throttle():
    assert control_to_acc(0.0, 0.1, 1.0) == (-1.0, 0.1)
    assert control_to_acc(0.5, 0.1, 0.0) == (0.5, 0.1)
    assert control_to_acc(0.6, 2.0, 0.3) == (-0.3, 1.0)  # brake wins over throttle; steer clipped
    rng = np.random.default_rng(0)
    acc, steer = rng.uniform(-1.2, 1.2, 200), rng.uniform(-1, 1, 200)
    controls = np.array([acc_to_control(a, s) for a, s in zip(acc, steer)])
    np.testing.assert_array_equal(executed_acc(controls), np.clip(acc, -1, 1))  # the inverse on its outputs
    np.testing.assert_array_equal(executed_acc(controls), [control_to_acc(*c)[0] for c in controls])  # column = rows
    assert executed_acc(controls.reshape(20, 10, 3)).shape == (20, 10)
