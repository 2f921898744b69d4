"""The tiny demonstration collection every student test trains on (128 x 64 cameras, 8-channel LiDAR,
80 frames of town01), collected once per session. Tests copy it before changing it."""

from __future__ import annotations

from pathlib import Path

import pytest

from tt_data.collect import collect
from tt_data.schema import CollectConfig


@pytest.fixture(scope="session")
def demo(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("demo")
    collect(CollectConfig.from_dict(dict(towns=["town01"], camera_width=128, camera_height=64, lidar_channels=8,
                                         lidar_horizontal_resolution=64, traffic_scale=(0.1, 0.4), episode_frames=24,
                                         route_length=(150.0, 300.0), seed=3, frames=80)), out)
    return out
