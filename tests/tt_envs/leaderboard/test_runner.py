"""The leaderboard runner: resume after a kill, crash isolation, serial = parallel, shards + merge."""

from __future__ import annotations

import json

import pytest

from tt_agents.base import Agent, Control
from tt_agents.registry import agent_factory
from tt_envs.leaderboard.runner import merge_results, run_suite


class CrashOnRoute1(Agent):
    """Brakes forever on most routes; raises on route 1 (a stand-in for a buggy agent)."""

    def sensors(self):
        return [{"type": "sensor.speedometer", "id": "speed"}]

    def set_global_plan(self, gps_plan, world_plan):
        self.first = world_plan[0][0]

    def run_step(self, input_data, timestamp):
        if timestamp > 1.0 and abs(self.first[0] - ROUTE1_START[0]) < 1e-6 and abs(self.first[1] - ROUTE1_START[1]) < 1e-6:
            raise RuntimeError("boom")
        return Control(0.0, 0.0, 1.0)


class FailsSetup(Agent):
    def sensors(self):
        raise RuntimeError("no sensors for you")

    def run_step(self, input_data, timestamp):
        return Control(0.0, 0.0, 1.0)


ROUTE1_START = (0.0, 0.0)


def _strip(results: dict) -> list[dict]:
    """Records without wall-clock fields."""
    out = []
    for r in results["_checkpoint"]["records"]:
        r = json.loads(json.dumps(r))
        r["meta"].pop("duration_system", None)
        out.append(r)
    return out


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    return out, run_suite(agent_factory("autopilot"), "smoke", out=out)


def test_smoke_suite_end_to_end(serial):
    out, res = serial
    recs = res["_checkpoint"]["records"]
    assert len(recs) == 3 and res["_checkpoint"]["progress"] == [3, 3]
    assert all(r["status"] == "Completed" for r in recs)
    assert res["global_record"]["scores"]["score_route"] == pytest.approx(100.0)
    assert (out / "results.json").exists() and (out / "summary.md").exists()
    assert json.loads((out / "results.json").read_text())["entry_status"] == "Finished"


def test_parallel_equals_serial(serial, tmp_path):
    _, res = serial
    par = run_suite(agent_factory("autopilot"), "smoke", workers=2, out=tmp_path)
    assert _strip(par) == _strip(res)


def test_resume_after_kill_gives_same_result(serial, tmp_path):
    out, res = serial
    # simulate a run killed after its first record: copy one record only, then resume
    (tmp_path / "records").mkdir()
    first = sorted((out / "records").glob("*.json"))[0]
    (tmp_path / "records" / first.name).write_bytes(first.read_bytes())
    resumed = run_suite(agent_factory("autopilot"), "smoke", out=tmp_path, resume=True)
    assert _strip(resumed) == _strip(res)
    with pytest.raises(FileExistsError):
        run_suite(agent_factory("autopilot"), "smoke", out=tmp_path)


def test_agent_crash_is_isolated(tmp_path):
    from tt_envs.leaderboard.benchmarks import load_benchmarks
    from tt_envs.route.planning import plan_route
    from tt_envs.towns import get_town

    suite = load_benchmarks().suite("smoke")
    r1 = suite.route_defs[1]
    global ROUTE1_START
    ROUTE1_START = tuple(plan_route(get_town(r1.town), r1.keypoints).xy[0])
    res = run_suite(agent_factory(f"{__name__}:CrashOnRoute1"), "smoke", out=tmp_path)
    status = [r["status"] for r in res["_checkpoint"]["records"]]
    assert status[1] == "Failed - Agent crashed"
    assert "boom" in res["_checkpoint"]["records"][1]["meta"]["error"]
    assert len(status) == 3 and status[0] != "Failed - Agent crashed" and status[2] != "Failed - Agent crashed"
    assert res["entry_status"] == "Finished with agent errors"


def test_setup_failure(tmp_path):
    res = run_suite(agent_factory(f"{__name__}:FailsSetup"), "smoke", repetitions=1, out=tmp_path)
    assert {r["status"] for r in res["_checkpoint"]["records"]} == {"Failed - Agent couldn't be set up"}
    assert res["global_record"]["scores"]["score_composed"] == 0.0


def test_shards_merge_to_the_full_result(serial, tmp_path):
    _, res = serial
    a = run_suite(agent_factory("autopilot"), "smoke", shard=(0, 2), out=tmp_path / "a")
    b = run_suite(agent_factory("autopilot"), "smoke", shard=(1, 2), out=tmp_path / "b")
    assert len(a["_checkpoint"]["records"]) + len(b["_checkpoint"]["records"]) == 3
    merged = merge_results(tmp_path / "m", [tmp_path / "a", tmp_path / "b"], total=3)
    assert _strip(merged) == _strip(res)
    assert merged["global_record"]["scores"] == res["global_record"]["scores"]
