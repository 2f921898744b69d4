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


def _stop_now() -> None:
    """What SIGTERM does while ``main`` runs, without sending one to the test process: call the
    handler ``main`` installed (a KeyboardInterrupt in the main thread)."""
    import signal

    from tt_cli import main as cli

    handler = signal.getsignal(signal.SIGTERM)
    assert handler is cli._raise_stopped, "main() did not catch SIGTERM"
    handler(signal.SIGTERM, None)


@pytest.mark.parametrize("keep", [False, True])
def test_a_stopped_eval_says_what_it_kept_and_offers_a_resume_only_with_out(keep, tmp_path, monkeypatch, capsys):
    import tt_cli.leaderboard as lb

    def run_suite(*_a, progress, **_kw):  # one of the smoke suite's 3 routes finished, then SIGTERM
        progress(0, 3)
        progress(1, 3)
        _stop_now()

    monkeypatch.setattr(lb, "run_suite", run_suite)
    argv = ["eval", "--agent", "autopilot", "--suite", "smoke", *(["--out", str(tmp_path / "ev")] if keep else [])]
    assert main(argv) == 143
    line = next(x for x in capsys.readouterr().err.splitlines() if x.startswith("stopped on SIGTERM"))
    if keep:
        assert f"1 of 3 routes finished, their records kept in {tmp_path / 'ev' / 'records'}" in line
        assert line.endswith("continue with: thinktwice " + " ".join(argv) + " --resume")
    else:
        assert "1 of 3 routes finished but nothing was kept" in line and "only with --out DIR" in line
        assert "continue with" not in line and "thinktwice eval" not in line


@pytest.mark.parametrize("phase", ["bc", "ppo"])
def test_a_stopped_teacher_train_names_the_checkpoint_it_resumes_from(phase, tmp_path, monkeypatch, capsys):
    """Stopped in DAgger iteration 3 (iterations 0-2 saved), or in PPO after its 4096-step checkpoint."""
    import sys
    import types

    from teacher.run_dir import RunDir

    run = RunDir(tmp_path / "run")

    def train(_config, out, *, progress, **_kw):
        run.write_config({"bc": {"iterations": 14}})
        run.write_json(run.bc_state, {"done_iterations": 3, "history": []})
        if phase == "ppo":
            run.checkpoints.mkdir(parents=True)
            for steps in (2048, 4096):
                run.checkpoint(steps).write_bytes(b"zip")
        progress(phase, 10, 100)
        _stop_now()

    monkeypatch.setitem(sys.modules, "teacher.pipeline", types.SimpleNamespace(train=train))  # no torch, no training
    argv = ["teacher", "train", "--out", str(run.root)]
    assert main(argv) == 143
    line = next(x for x in capsys.readouterr().err.splitlines() if x.startswith("stopped on SIGTERM"))
    if phase == "bc":
        assert f"DAgger iteration 2 is the last saved ({run.bc_iteration(2)}), --resume goes on with iteration 3" in line
    else:
        assert f"the newest checkpoint is {run.checkpoint(4096)} (4,096 PPO steps)" in line and "steps since are not saved" in line
    assert line.endswith(f"continue with: thinktwice teacher train --out {run.root} --resume")


def test_a_resume_command_only_where_work_is_kept():
    assert resume_hint(["eval", "--agent", "autopilot", "--suite", "smoke"]) is None  # no --out: no records
    assert resume_hint(["eval", "--agent", "autopilot", "--suite", "smoke", "--out=ev"]).endswith("--out=ev --resume")
    assert resume_hint(["teacher", "train"]) == "thinktwice teacher train --resume"


def test_collect_prints_its_first_progress_line_before_torch_is_imported(tmp_path):
    """The first output of a long command comes within seconds because what precedes it never
    imports torch (seconds on its own); checked on the import order, not on a clock, so a slow or
    busy machine passes too. The collection itself is replaced by a stub that reports what is loaded."""
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    code = textwrap.dedent('''
        import sys
        import tt_data.cli
        from tt_cli.main import main

        def collect(*_a, **_kw):
            print("torch at the start of the work:", "torch" in sys.modules, file=sys.stderr)
            return {"frames": 0, "episodes": [], "bytes_per_frame": 0.0}

        tt_data.cli.collect = collect
        sys.exit(main(["collect", "--out", sys.argv[1], "--frames", "50"]))
    ''')
    r = subprocess.run([sys.executable, "-c", code, str(tmp_path / "c")], cwd=root, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    lines = r.stderr.splitlines()
    assert lines[0].startswith("collect: 0/50 frames") and lines[1] == "torch at the start of the work: False", r.stderr
