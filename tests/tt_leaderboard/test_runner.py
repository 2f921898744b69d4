"""The leaderboard runner: resume after a kill, crash isolation, serial = parallel, shards + merge,
and the integrity checks: agent preflight, record provenance on resume / merge, dead workers, the
per-step time limit, unreadable records, unwritable output."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from tt_agents.registry import agent_factory
from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_envs.leaderboard.rules import Rules
from tt_envs.route.planning import plan_route
from tt_envs.towns import get_town
from tt_envs.world import World, WorldConfig
from tt_leaderboard import (UNREADABLE_DIR, AgentSetupError, RecordMismatchError, drive_record, merge_results,
                            run_suite)
from tt_leaderboard.agent import Agent, Control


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


class FailsOnThePlan(Agent):
    """Builds fine (the preflight passes) but fails when a route's plan arrives."""

    def set_global_plan(self, gps_plan, world_plan):
        raise RuntimeError("no plan for you")

    def run_step(self, input_data, timestamp):
        return Control(0.0, 0.0, 1.0)


class DiesOnRoute1(Agent):
    """On the route starting at ``config["start"]``: kills its own process (a segfault / OOM-kill
    stand-in), or raises SystemExit with ``config["how"] == "exit"``. The start comes in the config
    because worker processes import this module afresh."""

    def set_global_plan(self, gps_plan, world_plan):
        self.first = world_plan[0][0]

    def run_step(self, input_data, timestamp):
        if timestamp > 1.0 and max(abs(a - b) for a, b in zip(self.first, self.config["start"])) < 1e-6:
            if self.config.get("how") == "exit":
                sys.exit(3)
            os._exit(1)
        return Control(0.0, 0.0, 1.0)


class Sleeper(Agent):
    """Sleeps in every step; with ``config["marker"]`` (a folder) it first leaves a file named by its pid."""

    def run_step(self, input_data, timestamp):
        if isinstance(self.config, dict) and "marker" in self.config:
            open(os.path.join(self.config["marker"], str(os.getpid())), "w").close()
        time.sleep(30.0)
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


def test_ray_backend_equals_serial(serial, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        par = run_suite(agent_factory("autopilot"), "smoke", workers=2, out=tmp_path, backend="ray", shard=(0, 2))
    finally:
        ray.shutdown()
    assert _strip(par) == _strip(serial[1])[0::2]  # records 0 and 2, one per Ray worker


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


def _route1_start() -> None:
    global ROUTE1_START
    r1 = load_benchmarks().suite("smoke").route_defs[1]
    ROUTE1_START = tuple(plan_route(get_town(r1.town), r1.keypoints).xy[0])


def test_agent_crash_is_isolated(tmp_path):
    _route1_start()
    res = run_suite(agent_factory(f"{__name__}:CrashOnRoute1"), "smoke", out=tmp_path)
    status = [r["status"] for r in res["_checkpoint"]["records"]]
    assert status[1] == "Failed - Agent crashed"
    assert "boom" in res["_checkpoint"]["records"][1]["meta"]["error"]
    assert len(status) == 3 and status[0] != "Failed - Agent crashed" and status[2] != "Failed - Agent crashed"
    assert res["entry_status"] == "Finished with agent errors"


def test_an_agent_that_cannot_be_set_up_is_one_error_and_nothing_is_written(tmp_path):
    with pytest.raises(AgentSetupError, match=r"could not be set up: RuntimeError: no sensors for you"):
        run_suite(agent_factory(f"{__name__}:FailsSetup"), "smoke", repetitions=1, out=tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_a_setup_failure_on_a_route_still_scores_the_route(tmp_path):
    res = run_suite(agent_factory(f"{__name__}:FailsOnThePlan"), "smoke", repetitions=1)
    assert {r["status"] for r in res["_checkpoint"]["records"]} == {"Failed - Agent couldn't be set up"}
    assert res["global_record"]["scores"]["score_composed"] == 0.0


def _copy_records(src, dst):
    shutil.copytree(src / "records", dst / "records")
    return sorted((dst / "records").glob("*.json"))


@pytest.mark.parametrize("field, value", [("agent", "nope"), ("suite_digest", "0" * 16), ("agent_config_digest", "f" * 16)])
def test_resume_refuses_a_record_of_another_run(serial, tmp_path, field, value):
    out, _ = serial
    files = _copy_records(out, tmp_path)
    rec = json.loads(files[1].read_text())
    rec["meta"][field] = value
    files[1].write_text(json.dumps(rec))
    with pytest.raises(RecordMismatchError, match=rf"{files[1].name}: {field} is '{value}'"):
        run_suite(agent_factory("autopilot"), "smoke", out=tmp_path, resume=True)


def test_resume_refuses_a_record_under_another_records_name(serial, tmp_path):
    out, _ = serial
    files = _copy_records(out, tmp_path)
    files[0].unlink()
    shutil.copy(files[1], files[0])  # route 1's record under route 0's name
    with pytest.raises(RecordMismatchError, match=rf"{files[0].name}: its content .* belongs in {files[1].name}"):
        run_suite(agent_factory("autopilot"), "smoke", out=tmp_path, resume=True)


def test_resume_moves_unreadable_records_aside_and_runs_them_again(serial, tmp_path):
    out, res = serial
    files = _copy_records(out, tmp_path)
    files[0].write_text("{}")
    files[1].write_bytes(os.urandom(64))
    files[2].unlink()
    files[2].mkdir()  # a folder where a record should be
    lines = []
    resumed = run_suite(agent_factory("autopilot"), "smoke", out=tmp_path, resume=True, log=lines.append)
    assert _strip(resumed) == _strip(res)
    assert len(list((tmp_path / UNREADABLE_DIR).iterdir())) == 3
    assert len(lines) == 1 and "3 unreadable record(s) moved" in lines[0]


def test_merge_refuses_shards_of_different_agents(serial, tmp_path):
    out, _ = serial
    files = _copy_records(out, tmp_path / "b")
    for f in files:
        rec = json.loads(f.read_text())
        rec["meta"]["agent"] = "roach"
        f.write_text(json.dumps(rec))
    with pytest.raises(RecordMismatchError, match="agent is 'roach', this run's is 'autopilot'"):
        merge_results(tmp_path / "m", [out, tmp_path / "b"])


def test_a_leftover_temp_file_does_not_block_a_fresh_run(tmp_path):
    (tmp_path / "records").mkdir()
    (tmp_path / "records" / ".0000_route0_rep0.json.abc.tmp").write_text("partial")
    res = run_suite(agent_factory(f"{__name__}:FailsOnThePlan"), "smoke", repetitions=1, out=tmp_path)
    assert len(res["_checkpoint"]["records"]) == 3


def test_an_unwritable_out_fails_before_the_first_route(tmp_path):
    (tmp_path / "a_file").write_text("")
    t0 = time.perf_counter()
    with pytest.raises(PermissionError, match="cannot write records"):
        run_suite(agent_factory("autopilot"), "smoke", out=tmp_path / "a_file" / "out")
    assert time.perf_counter() - t0 < 5.0


def test_a_dead_worker_is_a_crashed_route_and_the_suite_goes_on(tmp_path):
    _route1_start()
    lines = []
    res = run_suite(agent_factory(f"{__name__}:DiesOnRoute1", {"start": list(ROUTE1_START)}), "smoke", workers=2, out=tmp_path, log=lines.append)
    recs = res["_checkpoint"]["records"]
    assert [r["status"] == "Failed - Simulation crashed" for r in recs] == [False, True, False]
    assert "exited with code 1" in recs[1]["meta"]["error"] and recs[1]["scores"]["score_composed"] == 0.0
    assert res["entry_status"] == "Crashed" and any("Simulation crashed" in m for m in lines)
    assert len(list((tmp_path / "records").glob("*.json"))) == 3


def test_system_exit_in_agent_code_is_an_agent_crash():
    _route1_start()
    res = run_suite(agent_factory(f"{__name__}:DiesOnRoute1", {"start": list(ROUTE1_START), "how": "exit"}), "smoke",
                    repetitions=1)
    assert [r["status"] for r in res["_checkpoint"]["records"]][1] == "Failed - Agent crashed"
    assert "SystemExit: 3" in res["_checkpoint"]["records"][1]["meta"]["error"]


def test_a_run_step_over_the_step_limit_ends_the_route():
    world = World(WorldConfig(town="town01", vehicles=0, pedestrians=0))
    t0 = time.perf_counter()
    rec = drive_record(world, lambda: Sleeper(None), Rules(agent_step_limit_s=0.3), "0", None, 0, 0)
    assert rec["status"] == "Failed - Agent took too long" and "0.3 s" in rec["meta"]["error"]
    assert time.perf_counter() - t0 < 10.0


def test_workers_stop_when_the_parent_is_killed(tmp_path):
    marker = tmp_path / "running"
    marker.mkdir()
    script = tmp_path / "parent.py"
    script.write_text(textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(os.path.dirname(__file__))!r})
        from tt_agents.registry import agent_factory
        from tt_leaderboard.runner import run_suite
        if __name__ == "__main__":
            run_suite(agent_factory("test_runner:Sleeper", {{"marker": {str(marker)!r}}}), "smoke", workers=2)
    """))
    parent = subprocess.Popen([sys.executable, str(script)])
    try:
        deadline = time.time() + 120
        while time.time() < deadline and len(list(marker.iterdir())) < 2:
            time.sleep(0.5)
        workers = [int(p.name) for p in marker.iterdir()]
        assert len(workers) == 2, "the workers did not reach run_step"
        os.kill(parent.pid, signal.SIGKILL)
        parent.wait()
        deadline = time.time() + 5
        while time.time() < deadline and any(_alive(k) for k in workers):
            time.sleep(0.2)
        assert not any(_alive(k) for k in workers)
    finally:
        if parent.poll() is None:
            parent.kill()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:  # a zombie is dead
        return fh.read().split()[2] != "Z"


def test_shards_merge_to_the_full_result(serial, tmp_path):
    _, res = serial
    a = run_suite(agent_factory("autopilot"), "smoke", shard=(0, 2), out=tmp_path / "a")
    b = run_suite(agent_factory("autopilot"), "smoke", shard=(1, 2), out=tmp_path / "b")
    assert len(a["_checkpoint"]["records"]) + len(b["_checkpoint"]["records"]) == 3
    merged = merge_results(tmp_path / "m", [tmp_path / "a", tmp_path / "b"], total=3)
    assert _strip(merged) == _strip(res)
    assert merged["global_record"]["scores"] == res["global_record"]["scores"]


class FirstFrame(Agent):
    """Saves the mean colour of its first front-camera frame, then stops the route (crash)."""

    def setup(self, config):
        self.out = config

    def sensors(self):
        return [{"type": "sensor.camera.rgb", "id": "rgb", "x": 1.5, "y": 0.0, "z": 2.5, "roll": 0.0, "pitch": 0.0, "yaw": 0.0,
                 "width": 64, "height": 32, "fov": 150.0}]

    def run_step(self, input_data, timestamp):
        import numpy as np

        np.save(self.out, input_data["rgb"][1][..., :3].astype(float).mean(axis=(0, 1)))
        raise RuntimeError("done")


def test_an_agents_cameras_see_the_routes_weather_and_daylight(tmp_path):
    """Each route's (weather, daylight) reaches the agent API's cameras (longest6 gives every route its
    own); without one they see ClearNoon. The record names the weather."""
    import numpy as np

    world = World(WorldConfig(town="town01", vehicles=0, pedestrians=0))
    seen = {}
    for w in (None, ("Clear", "Noon"), ("HardRain", "Night")):
        p = tmp_path / f"{w}.npy"
        drive_record(world, lambda p=p: FirstFrame(str(p)), Rules(), "0", None, 0, 0, weather=w)
        seen[w] = np.load(p)
    assert np.array_equal(seen[None], seen[("Clear", "Noon")])
    assert seen[("HardRain", "Night")].mean() < 0.5 * seen[None].mean()  # night is dark
    bench = load_benchmarks()
    route = bench.suite("longest6").route_defs[0]
    assert (route.weather, route.daylight) != ("Clear", "Noon")
    res = run_suite(agent_factory(f"{__name__}:FirstFrame", str(tmp_path / "l6.npy")), "longest6", repetitions=1, shard=(0, 36))
    rec = res["_checkpoint"]["records"][0]
    assert rec["meta"]["weather"] == route.weather + route.daylight
