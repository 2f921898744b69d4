"""The ``thinktwice`` command line: one clear error line and exit 2 on bad input, an agent from a
file path (CARLA-style), and the eval / merge round trip."""

from __future__ import annotations

import json
import textwrap

import pytest

from tt_cli.main import main, resume_hint

AGENT_FILE = textwrap.dedent('''
    from tt_leaderboard.agent import Agent, Control

    class Braker(Agent):
        """Stands on the brake; crashes after 1 s so a smoke route ends at once."""

        def run_step(self, input_data, timestamp):
            if timestamp > 1.0:
                raise RuntimeError("done braking")
            return Control(0.0, 0.0, 1.0)
''')


@pytest.mark.parametrize(
    "argv, message",
    [(["eval", "--agent", "nope", "--suite", "smoke"], "error: agent: unknown agent 'nope'"),
     (["eval", "--agent", "autopilot", "--suite", "nope"], "no suite 'nope'"),
     (["eval", "--agent", "no/such/file.py:Agent", "--suite", "smoke"], "error: agent: no agent file 'no/such/file.py'"),
     (["eval", "--agent", "autopilot", "--suite", "smoke", "--config", "{bad json"], "--config: not valid JSON"),
     (["simulate", "--town", "nope"], "unknown town 'nope'"),
     (["simulate", "--seconds", "-5"], "--seconds: must be > 0, got -5.0"),
     (["drive", "--agent", "autopilot", "--suite", "smoke", "--route", "0", "--benchmarks", "no_such.yaml"], "no_such.yaml")],
)
def test_bad_input_is_one_clear_line_and_exit_2(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in " ".join(err.split()) and "Traceback" not in err


def test_debug_shows_the_traceback():
    with pytest.raises(ValueError, match="unknown agent 'nope'"):
        main(["eval", "--agent", "nope", "--suite", "smoke", "--debug"])


def test_an_agent_from_a_file_runs_and_a_resume_under_another_agent_is_refused(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "my_agent.py").write_text(AGENT_FILE)
    assert main(["eval", "--agent", "my_agent.py:Braker", "--suite", "smoke", "--out", "run", "--workers", "2"]) == 0
    res = json.loads((tmp_path / "run" / "results.json").read_text())
    assert res["meta"]["agent"] == "my_agent.py:Braker" and len(res["_checkpoint"]["records"]) == 3
    assert {r["status"] for r in res["_checkpoint"]["records"]} == {"Failed - Agent crashed"}
    capsys.readouterr()
    assert main(["eval", "--agent", "autopilot", "--suite", "smoke", "--out", "run", "--resume"]) == 2
    assert "agent is 'my_agent.py:Braker', this run's is 'autopilot'" in " ".join(capsys.readouterr().err.split())


def test_help_shows_types_but_not_for_flags(capsys):
    assert main(["eval", "--help"]) == 0
    out = capsys.readouterr().out
    assert "<int>" in out and "--no-resume" in out  # typed options keep their type
    assert "<bool>" not in out  # a flag takes no value, so it shows none
    assert main(["--help"]) == 0
    top = " ".join(capsys.readouterr().out.split())
    assert "students (TCP, ThinkTwice)" in top and "students (TCP)." not in top


def test_the_resume_command_of_a_stop_pastes_back_into_a_shell():
    """A --set value with spaces and quotes (a JSON driver config) comes back as one word."""
    import shlex

    args = ["collect", "--out", "DATA", "--set", 'driver_config={"student": "tcp", "x": 1}']
    assert shlex.split(resume_hint(args)) == ["thinktwice", *args, "--resume"]
    assert resume_hint(["routes", "check", "R"]) is None
