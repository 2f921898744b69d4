"""teacher.agent: the ``roach`` leaderboard agent (registered as teacher.agent:RoachAgent)."""

from __future__ import annotations

import pytest
from conftest import drive

from tt_agents.registry import agent_class, load_agent
from tt_envs.config import ConfigError
from tt_leaderboard.agent import Control


def test_roach_agent_drives_a_world(tiny_model, tmp_path):
    _model, _venv, path, _ = tiny_model
    agent = load_agent("roach", {"checkpoint": str(path)})
    assert agent.privileged and agent_class("roach").__module__ == "teacher.agent"
    _world, controls = drive(agent, vehicles=3, ticks=5)
    assert len(controls) == 5 and all(isinstance(c, Control) for c in controls)
    assert agent.last_output["feature"].shape == (256,)
    with pytest.raises(FileNotFoundError, match="does not exist"):
        load_agent("roach", str(tmp_path / "missing.zip"))
    with pytest.raises(ConfigError, match="RoachAgentConfig.bogus"):
        load_agent("roach", {"checkpoint": str(path), "bogus": 1})


def test_roach_agent_without_shipped_checkpoint_is_a_clear_error(monkeypatch, tmp_path):
    import teacher.agent as roach

    monkeypatch.setattr(roach, "DEFAULT_CHECKPOINT", tmp_path / "roach.zip")
    with pytest.raises(FileNotFoundError, match="no teacher checkpoint is shipped"):
        roach.RoachAgent(None)


def test_importing_the_agent_and_the_cli_does_not_import_torch():
    import subprocess
    import sys

    code = "import sys, teacher.agent, teacher.cli; print('torch' in sys.modules, 'stable_baselines3' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False"]
