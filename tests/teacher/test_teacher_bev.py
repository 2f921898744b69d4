"""teacher.bev: the raster spec (a config model) and its pedestrian size. (Named test_teacher_bev: tests/test_bev.py exists.)"""

from __future__ import annotations

import numpy as np
import pytest


def test_teacher_bev_pedestrian_min_side_is_configurable():
    """None keeps SPEC's 0.8 m (2 px at 2.5 px/m); 1.6 m (Roach's code) draws a 0.3 m pedestrian 4 px wide."""
    from teacher.bev import TeacherBevSpec
    from tt_envs.sensors.bev import BevRenderer, rasterize_static_layers

    ego, yaw = np.array([10.0, 20.0]), 0.0
    sizes = {}
    for side in (None, 1.6):
        spec = TeacherBevSpec.from_dict({"pedestrian_min_side_m": side})
        assert TeacherBevSpec.from_dict(spec.as_dict()) == spec
        cfg = spec.bev_config()
        assert cfg.pedestrian_min_side_m == (0.8 if side is None else 1.6)
        static = rasterize_static_layers([], [], [], (-50.0, -40.0, 70.0, 80.0), cfg.pixels_per_meter)
        ped = np.array([[ego[0] + 8.0, ego[1], yaw, 0.3, 0.3]])
        bev = BevRenderer(cfg, static).render(ego, yaw, None, [None] * 4, [None, None, None, ped], [None] * 4, [None] * 4)
        rows, cols = np.nonzero(bev[cfg.channel_pedestrians + 3])
        sizes[side] = (rows.max() - rows.min() + 1, cols.max() - cols.min() + 1)
    assert all(2 <= v <= 3 for v in sizes[None]) and all(4 <= v <= 5 for v in sizes[1.6]), sizes


def test_teacher_bev_spec_is_a_validated_config_model():
    from teacher.bev import TeacherBevSpec
    from tt_envs.config import ConfigError

    spec = TeacherBevSpec()
    assert spec.shape == (15, 96, 96) and spec.bev_config().ego_from_bottom_px == 20  # Roach's 8 m at 2.5 px/m
    assert spec.bev_config().route_thickness_px == 8 and spec.bev_config().light_thickness_px == 3
    for bad in ({"size_px": 96.5}, {"size_px": True}, {"pixels_per_meter": 0.0}, {"bogus": 1}):
        with pytest.raises(ConfigError, match=f"TeacherBevSpec.{next(iter(bad))}"):
            TeacherBevSpec.from_dict(bad)
