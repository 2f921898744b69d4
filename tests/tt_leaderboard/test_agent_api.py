"""The agent API (:mod:`tt_leaderboard.agent`, :mod:`tt_leaderboard.sensor_interface`): the
leaderboard's sensor rules and Control."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_leaderboard import Control, SensorConfigError, SensorInterface, validate_sensors


def _cam(i: int, typ: str = "sensor.camera.rgb", **kw) -> dict:
    d = {"type": typ, "id": f"cam{i}", "x": 1.5, "y": 0.0, "z": 2.5, "roll": 0.0, "pitch": 0.0, "yaw": 0.0,
         "width": 1600, "height": 900, "fov": 150}
    d.update(kw)
    return d


LIDAR = {"type": "sensor.lidar.ray_cast", "id": "lidar", "x": 0.0, "y": 0.0, "z": 2.5, "roll": 0.0, "pitch": 0.0, "yaw": -90.0}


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


# --- Control --------------------------------------------------------------------------------------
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
