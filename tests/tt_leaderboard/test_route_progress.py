"""A route reports its completion through a heartbeat file while it drives (``thinktwice eval``'s
per-route bars), and the file is gone when the record is."""

from __future__ import annotations

from tt_agents.registry import agent_factory
from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_envs import progress
from tt_envs.progress import read_heartbeats
from tt_leaderboard import evaluate_route, suite_jobs


def test_a_driven_route_reports_its_completion_as_it_drives(tmp_path, monkeypatch):
    # a beat every tick, so what the file shows does not depend on how fast this machine drives the route
    # (with the 0.5 s throttle a fast machine wrote its last beat before half the route)
    monkeypatch.setattr(progress, "HEARTBEAT_EVERY_S", 0.0)
    suite = load_benchmarks().suite("smoke")
    job = suite_jobs(suite)[0]
    seen: list[float] = []

    def look(_world) -> None:
        beats = read_heartbeats(tmp_path)
        if beats:
            (doc,) = beats.values()
            seen.append(doc["done"])

    rec = evaluate_route(agent_factory("autopilot"), suite, job, on_tick=look, heartbeats=str(tmp_path))
    assert len(seen) > 10 and seen == sorted(seen) and seen[-1] > 50.0
    assert read_heartbeats(tmp_path) == {}  # removed when the route ends
    assert rec["scores"]["score_route"] >= seen[-1]
