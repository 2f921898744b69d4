"""``thinktwice student brake-ceiling``: a brake-only classifier on the front image, trained and scored on a collection."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pytest
import torch
from typer.testing import CliRunner

from students.brake_ceiling import BrakeCeilingConfig, brake_ceiling, recall_at
from students.cli import student_app
from tt_data.dataset import DemoDataset, brake_mask

# the tiny demo's 128 x 64 cameras, whole; every moving frame counts (80 frames hold few hard brakes)
TINY = {"image": {"source_hw": [64, 128], "crop": [0, 0, 64, 128]}, "backbone_width": 8, "batch_size": 4,
        "steps": 4, "eval_every": 2, "go_pool": 16, "min_speed": 0.5, "brake_acc": 0.0, "val_fraction": 0.5,
        "torch_threads": 1}


def test_recall_counts_the_brakes_above_the_false_brake_threshold():
    goes = np.arange(1000) / 1000.0  # the 1.3 % false-brake threshold: the 98.7 % quantile, 0.986
    assert recall_at(np.array([0.995, 0.5, 0.999]), goes, 0.013) == pytest.approx(2 / 3)
    assert recall_at(np.array([0.995, 0.5, 0.999]), goes, 0.6) == 1.0


def test_trains_scores_and_resumes_to_the_uninterrupted_weights(demo, tmp_path):
    cfg = BrakeCeilingConfig.from_dict(TINY)
    rep = brake_ceiling(demo, tmp_path / "a", cfg, log=lambda s: None)
    # the frame counts are the masks' over each split
    for split in ("train", "val"):
        base = DemoDataset(demo, split, val_fraction=0.5)
        a, b = base.column("label_alpha")[:, 0], base.column("label_beta")[:, 0]
        go = ((base.column("speed") >= 0.5) & (a > b)).sum()
        assert rep["frames"][f"{split}_hard"] == brake_mask(base, 0.5, 0.0).sum() > 0
        assert rep["frames"][f"{split}_go"] == (min(go, 16) if split == "train" else go)
    assert [e["step"] for e in rep["evaluations"]] == [2, 4]
    assert all(0.0 <= e["val_auc"] <= 1.0 and 0.0 <= e["recall_at_0.013"] <= e["recall_at_0.1"] <= 1.0 for e in rep["evaluations"])
    assert json.loads((tmp_path / "a" / "report.json").read_text())["evaluations"] == rep["evaluations"]
    # two sessions of 2 steps end where one of 4 did, bit for bit
    half = brake_ceiling(demo, tmp_path / "b", cfg, session_steps=2, log=lambda s: None)
    assert len(half["evaluations"]) == 1
    done = brake_ceiling(demo, tmp_path / "b", cfg, resume=True, tests=[demo], log=lambda s: None)
    assert done["evaluations"] == rep["evaluations"]
    # the finished network scored on all of a collection: its frames are both splits'
    (t,) = done["tests"].values()
    assert t["hard"] == rep["frames"]["train_hard"] + rep["frames"]["val_hard"] and 0.0 <= t["auc"] <= 1.0
    assert "learner_critical" not in t  # the teacher drove every frame: nothing to split out
    wa = torch.load(tmp_path / "a" / "state.pt", weights_only=False)["model"]
    wb = torch.load(tmp_path / "b" / "state.pt", weights_only=False)["model"]
    assert all(torch.equal(wa[k], wb[k]) for k in wa)
    with pytest.raises(FileExistsError, match="--resume continues it"):
        brake_ceiling(demo, tmp_path / "a", cfg, log=lambda s: None)
    # the threads may change on resume (a finished run returns its report), nothing else may
    assert brake_ceiling(demo, tmp_path / "a", cfg.replace(torch_threads=2), resume=True, log=lambda s: None) == rep
    with pytest.raises(ValueError, match="differs from the run's in .* at lr"):
        brake_ceiling(demo, tmp_path / "a", cfg.replace(lr=1e-3), resume=True, log=lambda s: None)


def test_cli_names_the_bad_input(demo, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # short paths: the usage error box wraps long ones
    data = tmp_path / "d"
    shutil.copytree(demo, data)
    runner = CliRunner()
    res = runner.invoke(student_app, ["brake-ceiling", "--data", "d", "--out", "o", "--set", "steps=0"])
    assert res.exit_code == 2 and "steps" in res.output
    # the default crop (the tcp cpu preset's, for 384 x 192 cameras) does not fit the tiny collection's cameras
    res = runner.invoke(student_app, ["brake-ceiling", "--data", "d", "--out", "o"])
    assert res.exit_code == 2 and "model.image.source_hw" in res.output
    # no hard brake at all: the split and the thresholds are named
    sets = [f"--set={k}={json.dumps(v)}" for k, v in {**TINY, "brake_acc": 1.0}.items()]
    res = runner.invoke(student_app, ["brake-ceiling", "--data", "d", "--out", "o", *sets])
    assert res.exit_code == 2 and "0 hard-brake" in res.output and "brake_acc=1.0" in res.output


def test_the_lidar_histogram_counts_ground_and_obstacle_points_per_cell():
    from students.brake_ceiling import LIDAR_MAX_COUNT, lidar_histogram
    from students.thinktwice.geometry import LIDAR_XYZ, BEVGrid

    grid = BEVGrid(rows=4, cols=4)  # Roach's extent: x (-8, 30.4], y [-19.2, 19.2): cells 9.6 m
    z0 = -LIDAR_XYZ[2]  # sensor-frame z of the ground
    pts = np.array([[25.0, -15.0, z0 + 0.1, 0], [25.0, -15.0, z0 + 1.0, 0]] + [[0.0, 5.0, z0 + 1.0, 0]] * 7
                   + [[0.0, 5.0, z0 + 3.5, 0], [50.0, 0.0, z0 + 1.0, 0], [0.0, 0.0, z0, 0]], np.float32)
    h = lidar_histogram(pts, len(pts) - 1, grid)  # the last point is past the count
    assert h.shape == (2, 4, 4)
    assert h[0, 0, 0] == h[1, 0, 0] == 1 / LIDAR_MAX_COUNT  # x 25 -> row 0, y -15 -> col 0
    assert h[1, 3, 2] == 1.0 and h[0, 3, 2] == 0.0  # 7 obstacle points saturate at 5; the one above 3 m is dropped
    assert h.sum() == pytest.approx(2 / LIDAR_MAX_COUNT + 1.0)  # the point 50 m ahead is outside


def test_front_and_lidar_train_on_the_tiny_collection(demo, tmp_path):
    cfg = BrakeCeilingConfig.from_dict({**TINY, "inputs": "front+lidar", "lidar_cells": 16, "steps": 2})
    rep = brake_ceiling(demo, tmp_path / "fl", cfg, log=lambda s: None)
    assert len(rep["evaluations"]) == 1 and 0.0 <= rep["evaluations"][0]["val_auc"] <= 1.0
    with pytest.raises(ValueError, match="inputs='lidar' has none"):
        BrakeCeilingConfig.from_dict({"inputs": "lidar", "backbone_from": "x.pt"})

