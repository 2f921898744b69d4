"""Collision forensics (teacher.tools.diagnose): brake leads, a blind driver's collisions, the CLI's errors."""

from __future__ import annotations

import numpy as np
import pytest

from tt_leaderboard.route import AgentSetupError
from teacher.tools.diagnose import BRAKE_ACC, MIN_GO_SPEED_MS, _Tick, brake_lead_s, diagnose_suite, stall_reports

#: an autopilot whose perception box holds no other actor's centre: it drives into whatever is there,
#: while still keeping its lane, lights and speed limits
BLIND = {"vehicle_radius_m": 0.1, "pedestrian_radius_m": 0.1}  # sees no actor: drives into them


def test_brake_lead_counts_the_last_unbroken_braking_run():
    t = np.round(np.arange(12) * 0.1, 1)
    acc = np.array([0.5, 0.5, -1.0, -1.0, 0.2, 0.3, 0.3, -0.6, -1.0, -1.0, -1.0, -1.0])
    # the run that reaches the contact starts at t = 0.7; contact after the tick at 1.1
    assert brake_lead_s(t, acc, 1.2) == pytest.approx(0.5)
    # a release at the last tick: no brake at contact
    assert brake_lead_s(t, np.r_[acc[:-1], 0.0], 1.2) is None
    # ticks after the contact do not count
    assert brake_lead_s(t, acc, 0.35) == pytest.approx(0.35 - 0.2)
    # a light brake is not a brake
    assert brake_lead_s(t, np.full(12, BRAKE_ACC + 0.01), 1.2) is None


def _ticks(spec: list[tuple[int, float, float, float, str, float]]) -> list:
    """Ticks at 10 Hz from runs of (n, speed, agent_acc, expert_acc, expert_reason, expert_v_des)."""
    out = []
    for n, v, a, e, why, vdes in spec:
        for _ in range(n):
            out.append(_Tick(round(len(out) * 0.1, 1), v, a, e, why, (1.0, 2.0), vdes, 0.25))
    return out


def test_stalls_are_the_long_standstills_split_by_whether_the_expert_asked_to_go():
    ticks = _ticks([
        (5, 3.0, 0.5, 0.5, "speed_limit", 6.0),
        (50, 0.0, -1.0, -1.0, "red_light", 0.0),  # 5 s: too short
        (5, 2.0, 0.5, 0.5, "speed_limit", 6.0),
        (80, 0.0, -1.0, -1.0, "red_light", 0.0),  # 12 s: 8 held at red, 1 creeping to the line, 3 asked to go
        (10, 0.0, -1.0, 0.3, "red_light", MIN_GO_SPEED_MS - 0.8),
        (30, 0.0, -0.2, 0.6, "speed_limit", 6.0),
        (5, 2.0, 0.5, 0.5, "speed_limit", 6.0),
        (110, 0.0, -1.0, -1.0, "obstacle_vehicle", 0.0),  # 11 s up to the route's end, the expert held
    ])
    st = stall_reports(ticks, 0.1, 10.0, 0.1)
    assert len(st) == 2
    a, b = st
    assert a["t"] == pytest.approx(6.0) and a["duration_s"] == pytest.approx(12.0) and a["ended"] == "moved"
    assert a["expert_go_s"] == pytest.approx(3.0) and a["expert_first_go_s"] == pytest.approx(9.0)
    assert a["class"] == "agent_stuck" and a["agent_go_s"] == 0.0 and a["route_lat_m"] == pytest.approx(0.25)
    assert a["expert_hold_s"] == pytest.approx({"red_light": 9.0})  # the creep is a hold
    assert b["ended"] == "route_end" and b["class"] == "both_waited" and b["expert_first_go_s"] is None
    assert b["expert_hold_s"] == pytest.approx({"obstacle_vehicle": 11.0})
    assert stall_reports(ticks, 0.1, 4.0, 0.1)[0]["duration_s"] == pytest.approx(5.0)
    assert stall_reports(ticks[:5], 0.1, 1.0, 0.1) == []


@pytest.fixture(scope="module")
def blind_report():
    return diagnose_suite("autopilot", "smoke", agent_config=BLIND, repetitions=1, workers=1)


def test_the_blind_drivers_collisions_are_reported_with_their_geometry(blind_report):
    from tt_envs.ego_dynamics import EgoParams
    from tt_envs.traffic.vehicles import VEHICLE_TYPES

    cols = [c for r in blind_report["routes"] for c in r["collisions"]]
    assert any(c["kind"] == "vehicle" for c in cols), "the blind autopilot drove three smoke routes without hitting a car"
    ego = EgoParams()
    ego_half_diag = 0.5 * float(np.hypot(ego.length, ego.width))
    longest = max(float(np.hypot(v[1], v[2])) for v in VEHICLE_TYPES)
    for c in cols:
        assert c["kind"] in ("vehicle", "pedestrian", "layout")
        if c["kind"] == "vehicle":
            # boxes that overlap have centres no farther apart than their half-diagonals
            assert float(np.hypot(*c["rel_xy"])) <= ego_half_diag + 0.5 * longest + 1e-6
            assert -180.0 <= c["rel_heading_deg"] <= 180.0 and c["other_speed"] >= 0.0
        h = c["history"]
        assert len(h["t"]) == len(h["agent_acc"]) == len(h["expert_acc"]) == len(h["speed"])
        assert h["t"][-1] < c["t"] and c["t"] - h["t"][0] <= blind_report["window_s"] + 1e-6
    # the expert sees what the blind driver does not: at least one collision it braked for in time
    s = blind_report["summary"]
    assert s["vehicle"]["collisions"] + s["pedestrian"]["collisions"] + s["layout"]["collisions"] == len(cols)
    assert s["vehicle"]["missed"] + s["pedestrian"]["missed"] >= 1
    for kind in ("vehicle", "pedestrian"):
        assert s[kind]["missed"] + s[kind]["expert_late"] + s[kind]["both_braked"] == s[kind]["collisions"]
    for c in cols:
        assert 0.0 <= c["missed_brake_s"] <= c["expert_brake_s"] <= blind_report["window_s"] + 1e-6
        # the blind driver brakes for no actor: where the expert brakes up to contact, it does not
        if c["expert_brake_lead_s"] is not None:
            assert c["agent_brake_lead_s"] is None and c["missed_brake_s"] > 0.0


def test_the_shadow_expert_does_not_change_the_drive(blind_report):
    from tt_agents.registry import agent_factory
    from tt_leaderboard.runner import run_suite

    plain = run_suite(agent_factory("autopilot", BLIND), "smoke", repetitions=1)
    by_route = {r["route_id"]: r for r in plain["_checkpoint"]["records"]}
    for r in blind_report["routes"]:
        assert r["scores"] == by_route[r["route"]]["scores"]
        # the leaderboard's infraction counts ride along (a blind driver commits some)
        assert r["infractions"] == {k: len(v) for k, v in by_route[r["route"]]["infractions"].items()}
    assert sum(sum(r["infractions"].values()) for r in blind_report["routes"]) > 0


def test_bad_inputs_name_the_field():
    from typer.testing import CliRunner

    from teacher.cli import teacher_app

    with pytest.raises(ValueError, match="route_ids"):
        diagnose_suite("autopilot", "smoke", route_ids=["no-such-route"])
    with pytest.raises(ValueError, match="window_s"):
        diagnose_suite("autopilot", "smoke", window_s=0.0)
    with pytest.raises(ValueError, match="stall_s"):
        diagnose_suite("autopilot", "smoke", stall_s=float("nan"))
    with pytest.raises(AgentSetupError, match="no-such.pt"):  # before any route: not a KeyError in a worker
        diagnose_suite("tcp", "smoke", agent_config={"checkpoint": "no-such.pt"}, workers=2)
    res = CliRunner().invoke(teacher_app, ["diagnose", "x.zip", "--suite", "smoke", "--expert", "{max_speed: 4"])
    assert res.exit_code != 0 and "--expert" in res.output
    for cmd in (["diagnose", "no-such.zip", "--suite", "smoke"], ["eval", "no-such.zip", "--suite", "smoke"]):
        res = CliRunner().invoke(teacher_app, cmd)  # not a DS 0 run with exit status 0
        assert res.exit_code == 2 and "no-such.zip is not a file" in res.output


def test_cli_diagnoses_the_shipped_teacher_on_one_route(tmp_path):
    import json

    from typer.testing import CliRunner

    from teacher.cli import teacher_app
    from teacher.checkpoint import PACKAGED_CHECKPOINT

    out = tmp_path / "diag.json"
    res = CliRunner().invoke(teacher_app, ["diagnose", str(PACKAGED_CHECKPOINT), "--suite", "smoke", "--route", "0",
                                           "--out", str(out), "--window-s", "2"])
    assert res.exit_code == 0, res.output
    doc = json.loads(out.read_text())
    assert [r["route"] for r in doc["routes"]] == ["0"] and doc["window_s"] == 2.0
    assert doc["agent"] == "roach" and doc["expert_config"]["max_speed"] == 4.5
    n = sum(len(r["collisions"]) for r in doc["routes"])
    assert sum(doc["summary"][k]["collisions"] for k in ("vehicle", "pedestrian", "layout")) == n
    stalls = [st for r in doc["routes"] for st in r["stalls"]]
    assert doc["summary"]["stalls"]["stalls"] == len(stalls) and doc["stall_s"] == 10.0
    for st in stalls:
        assert st["duration_s"] >= 10.0 and 0.0 <= st["expert_go_s"] <= st["duration_s"]
    assert res.output.count("route 0 rep 0") == n + len(stalls)
