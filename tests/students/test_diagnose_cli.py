"""``thinktwice student diagnose``: the teacher's collision / stall forensics for a student checkpoint."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from students.cli import student_app
from tt_leaderboard.records import compare_results

SHIPPED_TCP = Path(__file__).resolve().parents[2] / "students" / "checkpoints" / "tcp.pt"
SHIPPED_PERCEPTION = SHIPPED_TCP.with_name("perception.pt")


def test_the_shipped_tcp_is_diagnosed_on_one_route_and_compares_with_itself(tmp_path):
    out = tmp_path / "diag.json"
    res = CliRunner().invoke(student_app, ["diagnose", str(SHIPPED_TCP), "--suite", "smoke", "--route", "0",
                                           "--out", str(out), "--config", '{"torch_threads": 1}'])
    assert res.exit_code == 0, res.output
    doc = json.loads(out.read_text())
    # the agent is the checkpoint's student, its options the --config plus the checkpoint
    assert doc["agent"] == "tcp" and doc["agent_config"] == {"torch_threads": 1, "checkpoint": str(SHIPPED_TCP)}
    assert [r["route"] for r in doc["routes"]] == ["0"] and doc["expert_config"]["max_speed"] == 4.5
    (rec,) = doc["routes"]
    # the record's infraction counts agree with its collision reports the leaderboard counted
    counted = sum(1 for c in rec["collisions"] if c["counted"])
    assert sum(rec["infractions"].get(k, 0) for k in ("collisions_vehicle", "collisions_pedestrian", "collisions_layout")) == counted
    lines = [ln for ln in res.output.splitlines() if ln.startswith("route 0 rep 0")]
    assert len(lines) == len(rec["collisions"]) + len(rec["stalls"])
    same = compare_results(out, out)
    assert same["metrics"]["DS"]["mean_diff"] == 0.0 and same["infractions_note"] is None


def test_bad_inputs_name_the_option(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a short path: the usage error box wraps long ones
    runner = CliRunner()
    res = runner.invoke(student_app, ["diagnose", "no.pt", "--suite", "smoke"])
    assert res.exit_code == 2 and "no.pt does not exist" in res.output
    res = runner.invoke(student_app, ["diagnose", str(SHIPPED_PERCEPTION), "--suite", "smoke"])
    assert res.exit_code == 2 and "which does not drive" in res.output
    res = runner.invoke(student_app, ["diagnose", str(SHIPPED_TCP), "--suite", "smoke", "--config", "[1]"])
    assert res.exit_code == 2 and "--config: expected a JSON object" in res.output
    res = runner.invoke(student_app, ["diagnose", str(SHIPPED_TCP), "--suite", "smoke", "--expert", "{bad"])
    assert res.exit_code == 2 and "--expert: not JSON" in res.output
