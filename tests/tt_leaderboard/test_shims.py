"""The deprecated old paths of the leaderboard's modules (``tt_agents.base``,
``tt_agents.sensor_interface``, ``tt_envs.leaderboard.runner``) keep user code working: each warns
on import and re-exports the very objects of its new home. Our own packages never import them."""

from __future__ import annotations

import importlib
import subprocess
import sys

import pytest

import tt_leaderboard
import tt_leaderboard.agent
import tt_leaderboard.sensor_interface

#: the public names of the old runner module (all still importable from its old path)
OLD_RUNNER_NAMES = ("FAIL_SIMULATION", "FAIL_STEP_LIMIT", "RECORD_KEYS", "RECORDS_DIR", "UNREADABLE_DIR", "AgentSetupError", "Job",
                    "RecordMismatchError", "agent_config_digest", "check_suite", "crashed_record", "drive_record",
                    "evaluate_route", "merge_results", "preflight_agent", "run_suite", "suite_jobs", "world_for",
                    "write_results")

SHIMS = [
    ("tt_agents.base", tt_leaderboard.agent, tt_leaderboard.agent.__all__),
    ("tt_agents.sensor_interface", tt_leaderboard.sensor_interface, tt_leaderboard.sensor_interface.__all__),
    ("tt_envs.leaderboard.runner", tt_leaderboard, OLD_RUNNER_NAMES),
]


@pytest.mark.parametrize("old, new, names", SHIMS, ids=[s[0] for s in SHIMS])
def test_an_old_path_warns_and_reexports_the_same_objects(monkeypatch, old, new, names):
    monkeypatch.delitem(sys.modules, old, raising=False)  # import it afresh (and put the old entry back after)
    with pytest.warns(DeprecationWarning, match=rf"{old} is deprecated; import from {new.__name__}"):
        shim = importlib.import_module(old)
    assert set(names) <= set(shim.__all__)
    for name in shim.__all__:
        assert getattr(shim, name) is getattr(new, name), name


def test_the_packages_reexport_the_same_objects_without_the_shims():
    import tt_agents

    assert tt_agents.Agent is tt_leaderboard.Agent is tt_leaderboard.agent.Agent
    assert tt_agents.Control is tt_leaderboard.Control and tt_agents.validate_sensors is tt_leaderboard.validate_sensors


#: every package of ours, imported in a fresh interpreter (module caching cannot hide a warning there)
IMPORT_ALL = "import tt_envs, tt_leaderboard, tt_agents, teacher, tt_data, students, tt_cli.main"


def test_our_packages_import_no_deprecated_path():
    """Importing our packages raises no DeprecationWarning: none of them imports a shim."""
    code = ("import warnings\n"
            "with warnings.catch_warnings(record=True) as caught:\n"
            "    warnings.simplefilter('always', DeprecationWarning)\n"
            f"    {IMPORT_ALL}\n"
            "print([str(w.message) for w in caught if issubclass(w.category, DeprecationWarning)])\n")
    res = subprocess.run([sys.executable, "-W", "error::DeprecationWarning", "-c", code], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.strip() == "[]", res.stdout


def test_importing_the_leaderboard_stays_light():
    code = "import sys, tt_leaderboard; print(sorted(m for m in ('torch', 'tt_agents', 'teacher', 'students', 'tt_data') if m in sys.modules))"
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "[]", res.stdout
