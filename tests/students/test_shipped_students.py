"""The students shipped in the package (``students/checkpoints/``): each file matches its provenance,
was scored on town05_long, loads with today's code through the agent's default checkpoint (what
``thinktwice eval --agent NAME`` on a fresh install uses) and drives one step to a valid control."""

from __future__ import annotations

import json

import numpy as np
import pytest

from students.config import PACKAGED_DIR
from students.tools import MAX_SHIPPED_BYTES
from tt_envs.fileio import sha256_file

SHIPPED = ("tcp", "thinktwice")


def _sensor_data(agent, step: int) -> dict:
    """Readings for every declared sensor: noise images and LiDAR, a pose on a straight road."""
    from tt_envs.sensors.measurements import location_to_gnss

    rng = np.random.default_rng(step)
    out = {}
    for s in agent.sensors():
        t = s["type"]
        if t == "sensor.camera.rgb":
            out[s["id"]] = (step, rng.integers(0, 255, (int(s["height"]), int(s["width"]), 4), dtype=np.uint8))
        elif t == "sensor.lidar.ray_cast":
            out[s["id"]] = (step, np.c_[rng.uniform(-30, 30, (4000, 2)), rng.uniform(-2.5, 1.0, (4000, 1)),
                                        rng.uniform(0, 1, (4000, 1))].astype(np.float32))
        elif t == "sensor.other.gnss":
            g = location_to_gnss(0.1 * step, 0.0)
            out[s["id"]] = (step, np.array([float(g[0]), float(g[1]), 0.0]))
        elif t == "sensor.other.imu":
            out[s["id"]] = (step, np.array([0, 0, 0, 0, 0, 0, np.pi / 2]))
        elif t == "sensor.speedometer":
            out[s["id"]] = (step, {"speed": 1.0})
    return out


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_student_matches_its_provenance_and_drives_a_step(name):
    from tt_agents.registry import load_agent
    from tt_envs.constants import RoadOption
    from tt_envs.sensors.measurements import location_to_gnss

    ck, prov_file = PACKAGED_DIR / f"{name}.pt", PACKAGED_DIR / f"{name}.provenance.json"
    assert ck.is_file() and prov_file.is_file()
    assert ck.stat().st_size <= MAX_SHIPPED_BYTES
    prov = json.loads(prov_file.read_text())
    assert prov["model"] == name and prov["sha256"] == sha256_file(ck) and prov["bytes"] == ck.stat().st_size
    assert prov["training"]["commands"] and prov["training"]["commits"] and prov["training"]["wall_time_s"] > 0
    assert prov["training"]["seed"] is not None and prov["training"]["metrics"]
    assert any(r["suite"] == "town05_long" and r["records"] for r in prov["evaluation"])
    agent = load_agent(name, None)  # the default: the packaged checkpoint
    assert sha256_file(agent.checkpoint) == prov["sha256"]
    xs = np.arange(0.0, 400.0, 2.0)
    lat, lon, _ = location_to_gnss(xs, np.zeros_like(xs))
    agent.set_global_plan([({"lat": float(a), "lon": float(b), "z": 0.0}, RoadOption.LANEFOLLOW) for a, b in zip(lat, lon)], [])
    for i in range(3):
        c = agent.run_step(_sensor_data(agent, i), 0.1 * i)
        assert 0.0 <= c.throttle <= 1.0 and -1.0 <= c.steer <= 1.0 and 0.0 <= c.brake <= 1.0


def test_shipped_perception_backbone_matches_its_provenance_and_loads_into_tcp():
    """``perception.pt`` (the stand-in for ImageNet weights) matches its provenance, which holds its val
    semantic accuracy, and ``train.backbone_from`` loads every backbone tensor of the cpu-preset TCP."""
    import torch

    from students.checkpoint import load_backbone
    from students.registry import config_for, student

    ck, prov_file = PACKAGED_DIR / "perception.pt", PACKAGED_DIR / "perception.provenance.json"
    prov = json.loads(prov_file.read_text())
    assert prov["model"] == "perception" and prov["sha256"] == sha256_file(ck) and prov["bytes"] == ck.stat().st_size
    assert prov["training"]["commands"] and float(prov["training"]["metrics"][-1]["val_semantic_acc"]) > 0.9
    net = student("tcp").build(config_for("tcp", "cpu"))
    before = {k: v.clone() for k, v in net.backbone.state_dict().items()}
    n = load_backbone(net, ck)
    assert n == len(before) and any(not torch.equal(before[k], v) for k, v in net.backbone.state_dict().items())
