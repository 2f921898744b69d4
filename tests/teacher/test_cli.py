"""teacher.cli: the commands parse and validate their options; curves and export on small inputs."""

from __future__ import annotations

import numpy as np
from typer.testing import CliRunner

from teacher.cli import teacher_app
from tt_envs.config import parse_set_options


def test_help_lists_the_commands():
    res = CliRunner().invoke(teacher_app, ["--help"])
    assert res.exit_code == 0
    for cmd in ("train", "eval", "diagnose", "export", "ship", "select", "curves"):
        assert cmd in res.output


def test_set_overrides_are_parsed_as_yaml_and_validated_before_training(tmp_path):
    assert parse_set_options(["bc.iterations=3", "env.towns=[town01]", "ppo.target_kl=null"]) == {
        "bc": {"iterations": 3}, "env": {"towns": ["town01"]}, "ppo": {"target_kl": None}}
    res = CliRunner().invoke(teacher_app, ["train", "--out", str(tmp_path / "run"), "--set", "bc.iterations=zero"])
    assert res.exit_code != 0 and "bc.iterations" in str(res.exception) and not (tmp_path / "run").exists()
    res = CliRunner().invoke(teacher_app, ["train", "--out", str(tmp_path / "run"), "--set", "bc.iterations"])
    assert res.exit_code != 0 and "key=value" in str(res.exception)


def test_curves_prints_the_evaluations_and_the_ppo_log(tmp_path):
    (tmp_path / "evals.csv").write_text("tag,checkpoint,time,ds,rc,is\nbc_0,x.zip,12:00,50.5,80.0,0.6\n")
    (tmp_path / "logs").mkdir()
    (tmp_path / "logs" / "progress.csv").write_text("time/total_timesteps,time/fps\n1024,30\n2048,31\n")
    res = CliRunner().invoke(teacher_app, ["curves", str(tmp_path), "--every", "1"])
    assert res.exit_code == 0, res.output
    assert "bc_0  DS  50.5  RC  80.0  IS 0.600" in res.output and "2048" in res.output


def test_export_writes_the_distillation_targets(tiny_model, tmp_path):
    _model, venv, path, _ = tiny_model
    obs = venv.reset()
    np.savez(tmp_path / "frames.npz", bev=np.repeat(obs["bev"], 3, 0), state=np.repeat(obs["state"], 3, 0))
    res = CliRunner().invoke(teacher_app, ["export", str(path), str(tmp_path / "frames.npz"), "--out", str(tmp_path / "t.npz")])
    assert res.exit_code == 0, res.output
    z = np.load(tmp_path / "t.npz")
    assert z["feature"].shape == (3, 256) and z["map5"].shape == (3, 256, 2, 2) and z["alpha"].shape == (3, 2)
