"""Collection end to end on a tiny config (64×32 cameras, 8×64 LiDAR, 10-40 % of town01 traffic, 12-frame episodes):
labels, futures, the emergency brake, determinism across workers / Ray / resume, bad input."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from tt_data.collect import CollectError, collect
from tt_data.dataset import DemoDataset
from tt_data.episode import EpisodeFile, ShardError
from tt_data import integrity
from tt_data.index import read_index
from tt_data.integrity import IntegrityError
from tt_data.schema import CollectConfig
from tt_data.stats import collection_stats, verify_collection
from tt_envs.progress import read_heartbeats

ROOT = Path(__file__).resolve().parents[2]
TINY = dict(towns=["town01"], camera_width=64, camera_height=32, lidar_channels=8, lidar_horizontal_resolution=64,
            traffic_scale=(0.1, 0.4), episode_frames=12, route_length=(100.0, 200.0), seed=7)  # traffic varies per episode


def tiny(**kw) -> CollectConfig:
    return CollectConfig.from_dict({**TINY, **kw})


def shas(root: Path) -> dict[str, str]:
    return {e["file"]: e["sha256"] for e in read_index(root)["episodes"]}


@pytest.fixture(scope="module")
def serial(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("serial")
    collect(tiny(frames=30), out)
    return out


def test_collection_index_and_stats(serial):
    doc = read_index(serial)
    assert [e["file"] for e in doc["episodes"]] == ["ep_000000.h5", "ep_000001.h5", "ep_000002.h5"]
    assert doc["frames"] >= 30 and doc["config"]["seed"] == 7 and doc["git_commit"]
    assert all(len(e["sha256"]) == 64 for e in doc["episodes"])
    s = collection_stats(serial)
    assert s["episodes"] == 3 and s["frames"] == doc["frames"] and s["bytes_per_frame"] > 0
    assert {"rgb", "lidar", "bev", "teacher_map2", "meas"} <= set(s["bytes_per_frame_by_field"])
    assert verify_collection(serial, deep=True) == []
    # the teacher's Beta concentration: the median of alpha + beta over the kept frames, per action
    from tt_data.stats import beta_concentration

    ms = [EpisodeFile(serial / e["file"]).meas for e in doc["episodes"]]
    conc = np.concatenate([(m["teacher_alpha"] + m["teacher_beta"])[m["keep"]] for m in ms])
    c = beta_concentration(serial)
    assert c["frames"] == doc["frames"] == len(conc)
    assert c["acc"] == pytest.approx(float(np.median(conc[:, 0]))) and c["steer"] == pytest.approx(float(np.median(conc[:, 1])))
    assert c["acc"] > 2.0 and c["steer"] > 2.0  # Betas with an interior mode


def test_futures_equal_recorded_poses_in_the_ego_frame(serial):
    from tt_envs.geometry import world_to_ego

    for f in sorted(serial.glob("ep_*.h5")):
        m = EpisodeFile(f).meas
        n = len(m)
        for t in range(n):
            for k in range(4):
                j = t + k + 1
                if j < n:
                    assert m["future_index"][t, k] == j
                    exp = world_to_ego(m["pose"][j, :2][None], m["pose"][t, :2], m["pose"][t, 2])[0]
                    np.testing.assert_allclose(m["waypoints"][t, k], exp, atol=1e-4)
                    assert m["tick"][j] - m["tick"][t] == 5 * (k + 1)  # +0.5 s per step at 10 Hz
                else:
                    assert m["future_index"][t, k] == -1


def test_teacher_outputs_equal_a_recomputation_from_the_stored_bev(serial):
    from tt_data import teacher_io

    tio = teacher_io.load(None)
    ep = EpisodeFile(serial / "ep_000001.h5")
    m = ep.meas
    for r in (0, 5, len(m) - 1):
        out = tio.outputs_reference(ep.read("bev", r), m["teacher_state"][r])  # teacher.policy.export_features
        np.testing.assert_allclose(m["teacher_alpha"][r], out["alpha"], rtol=1e-5)
        np.testing.assert_allclose(m["teacher_beta"][r], out["beta"], rtol=1e-5)
        np.testing.assert_allclose(m["teacher_value"][r], out["value"], rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(m["teacher_action"][r], out["action"], rtol=1e-5, atol=1e-6)
        np.testing.assert_allclose(ep.read("teacher_feature", r), out["feature"], rtol=1e-5, atol=1e-6)
        for k in (2, 3, 4, 5):
            np.testing.assert_array_equal(ep.read(f"teacher_map{k}", r), out[f"map{k}"].astype(np.float16))
        if not m["emergency_brake"][r]:
            np.testing.assert_array_equal(m["label_alpha"][r], m["teacher_alpha"][r])
    # the executed control is the teacher's mapped action (steer up to the seeded noise)
    acc, steer = m["teacher_action"][:, 0], m["teacher_action"][:, 1]
    free = ~m["emergency_brake"]
    np.testing.assert_allclose(m["control"][free, 0], np.clip(acc[free], 0, 1), atol=1e-6)
    assert np.abs(m["control"][:, 1] - np.clip(steer, -1, 1)).max() < 0.06


def test_emergency_brake_frames_carry_the_fixed_beta(tmp_path, monkeypatch):
    from tt_agents.autopilot import Autopilot
    from tt_data.record import plan_episode, record_episode

    orig = Autopilot.control

    def forced(self):  # the autopilot's hazard check fires on every other saved frame
        c = orig(self)
        if self.world.frame % 10 == 0:
            self.debug["hazard"] = True
        return c

    monkeypatch.setattr(Autopilot, "control", forced)
    cfg = tiny(frames=5)
    e = record_episode(cfg, plan_episode(cfg, 0), tmp_path / "ep_000000.h5")
    m = EpisodeFile(tmp_path / "ep_000000.h5").meas
    eb = m["emergency_brake"]
    np.testing.assert_array_equal(eb, m["tick"] % 10 == 0)
    assert e["emergency_brake_frames"] == int(eb.sum()) > 0
    np.testing.assert_array_equal(m["label_alpha"][eb, 0], np.float32(0.8))
    np.testing.assert_array_equal(m["label_beta"][eb, 0], np.float32(5.5))
    np.testing.assert_array_equal(m["label_alpha"][:, 1], m["teacher_alpha"][:, 1])  # steer labels stay the teacher's
    np.testing.assert_array_equal(m["label_alpha"][~eb], m["teacher_alpha"][~eb])
    np.testing.assert_array_equal(m["control"][eb][:, [0, 2]], np.tile([0.0, 1.0], (int(eb.sum()), 1)))
    assert not np.allclose(m["teacher_alpha"][eb, 0], 0.8)  # the teacher's own output is kept beside the label


def test_roach_eb_is_a_leaderboard_agent():
    from tt_agents.registry import agent_class

    cls = agent_class("roach_eb")
    assert cls.privileged and cls.__name__ == "RoachEBAgent"


def test_two_workers_give_the_same_files(serial, tmp_path):
    beats, seen, stop = tmp_path / "beats", {}, threading.Event()
    beats.mkdir()

    def watch() -> None:  # what `thinktwice collect` shows of the running episodes
        while not stop.wait(0.05):
            for doc in read_heartbeats(beats).values():
                seen[doc["label"]] = max(seen.get(doc["label"], 0.0), doc["done"])

    t = threading.Thread(target=watch)
    t.start()
    try:
        collect(tiny(frames=30), tmp_path / "pool", workers=2, heartbeats=str(beats))
    finally:
        stop.set()
        t.join()
    assert shas(tmp_path / "pool") == shas(serial)  # reporting progress changes no byte
    assert not list((tmp_path / "pool").glob(".*tmp"))
    # a beat is written at an episode's first row and then at most every 0.5 s, so a fast machine may
    # finish these 30-frame episodes on their first beat: seen, with at least that row counted
    assert any(label.startswith("episode 0 (") for label in seen) and min(seen.values()) >= 1
    assert read_heartbeats(beats) == {}  # every episode removed its file


def test_resume_gives_the_uninterrupted_files(serial, tmp_path):
    out = tmp_path / "res"
    collect(tiny(frames=12), out)  # a run stopped after its first episode
    assert list(shas(out)) == ["ep_000000.h5"]
    (out / ".ep_000001.h5.999.tmp").write_bytes(b"half an episode")  # a worker killed mid-episode
    (out / "ep_000002.h5").write_bytes(b"not hdf5")  # garbage where an episode should be
    shutil.copy(out / "ep_000000.h5", out / "ep_000001.h5")  # another episode's file under this name
    from tt_data.record import plan_episode, record_episode

    cfg = tiny(frames=30)
    record_episode(cfg, plan_episode(cfg, 5), out / "ep_000005.h5")  # finished by a worker after the prefix was full
    reports: list = []
    collect(cfg, out, resume=True, progress=lambda *r: reports.append(r))
    assert reports[0] == (int(read_index(serial)["episodes"][0]["frames"]), 30, None)  # what the resume kept, first
    assert all(r[2] is not None and r[1] == 30 for r in reports[1:]) and reports[-1][0] >= 30
    assert shas(out) == shas(serial)
    assert sorted(p.name for p in out.glob("ep_*")) == sorted(shas(serial))
    assert not list(out.glob(".*tmp"))
    with pytest.raises(CollectError, match="already holds a collection"):
        collect(tiny(frames=30), out)
    with pytest.raises(CollectError, match="differing keys: camera_width"):
        collect(tiny(frames=30, camera_width=128), out, resume=True)


def test_ray_backend_gives_the_same_files(serial, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        collect(tiny(frames=30), tmp_path / "ray", workers=2, backend="ray")
    finally:
        ray.shutdown()
    assert shas(tmp_path / "ray") == shas(serial)


def test_bad_input_is_a_clear_error_and_leaves_episodes_intact(serial, tmp_path):
    data = tmp_path / "copy"
    shutil.copytree(serial, data)
    before = shas(data)
    with pytest.raises(CollectError, match="unknown agent 'nope'.*roach_eb"):
        collect(tiny(frames=40, driver="nope"), data, resume=True)
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    with pytest.raises(CollectError, match="cannot write"):
        collect(tiny(frames=5), blocker / "sub")
    assert shas(data) == before and verify_collection(data) == []
    # a corrupt shard: verify names it, the loader names file and frame, other episodes still read
    import h5py

    p = data / "ep_000001.h5"
    with h5py.File(p, "r") as h:
        off = h["rgb"].id.get_chunk_info(3).byte_offset
    raw = bytearray(p.read_bytes())
    raw[off : off + 32] = bytes(32)
    p.write_bytes(bytes(raw))
    problems = verify_collection(data)
    assert len(problems) == 1 and "ep_000001.h5" in problems[0] and "sha256" in problems[0]
    with pytest.raises(IntegrityError, match=r"ep_000001\.h5: sha256 [0-9a-f]{64} but the index says " + before["ep_000001.h5"]):
        DemoDataset(data, "all")
    integrity.trust(data)  # as after the check, when the disk goes bad: the row names file and frame
    ds = DemoDataset(data, "all")
    i = next(i for i in range(len(ds)) if ds.locate(i) == (p, 3))
    with pytest.raises(ShardError, match=r"ep_000001\.h5: frame 3: field 'rgb'"):
        ds[i]
    ds[0]
    ds[len(ds) - 1]


def test_cli_errors_and_stats(serial, tmp_path, capsys):
    from tt_cli.main import main

    def run(argv):
        code = main(argv)
        out = capsys.readouterr()
        return code, out.out + out.err

    code, output = run(["collect", "--out", str(tmp_path / "x"), "--frames", "5", "--towns", "town01,town05"])
    assert code == 2 and "allow-heldout" in output
    code, output = run(["collect", "--out", str(tmp_path / "x"), "--frames", "5", "--driver", "nope"])
    assert code == 2 and "unknown agent 'nope'" in output
    code, output = run(["data", "stats", str(serial), "--json"])
    assert code == 0, output
    s = json.loads(output)
    assert {"frames", "episodes", "bytes_per_frame"} <= set(s) and s["episodes"] == 3
    code, output = run(["data", "stats", str(serial), "--betas"])
    assert code == 0 and f"teacher Beta concentration (median alpha + beta over {s['frames']:,} kept frames): acc " in output
    code, output = run(["data", "verify", str(serial)])
    assert code == 0 and "intact" in output


def test_dataset_split_futures_and_history(serial):
    from tt_data.dataset import split_episodes

    all_ = DemoDataset(serial, "all", history=True)
    assert len(all_) == read_index(serial)["frames"]
    tr, va = DemoDataset(serial, "train"), DemoDataset(serial, "val")
    assert len(tr) + len(va) == len(all_) and len(va) > 0
    assert {e.path.name for e in tr.episodes}.isdisjoint({e.path.name for e in va.episodes})
    files = [f"ep_{k:06d}.h5" for k in range(50)]
    t, v = split_episodes(files, 0.1)
    assert len(v) == 5 and sorted(t + v) == files
    path, row = all_.locate(4)
    x = all_[4]
    ep = EpisodeFile(path)
    m = ep.meas
    np.testing.assert_array_equal(x["future_valid"].numpy(), m["future_index"][row] >= 0)
    np.testing.assert_array_equal(x["future_teacher_alpha"].numpy()[0], m["teacher_alpha"][row + 1])
    np.testing.assert_array_equal(x["future_teacher_map2"].numpy()[1], ep.read("teacher_map2", row + 2))
    np.testing.assert_array_equal(x["hist_rgb"].numpy(), ep.read("rgb", row - 1))
    assert bool(x["history_valid"]) and x["speed"].shape == ()
    pts, n = ep.lidar(row)
    assert int(x["lidar_count"]) == n and x["lidar_points"].shape == (8 * 64, 4)
    assert x["rgb"].shape == (4, 32, 64, 3) and x["depth"].shape == (4, 4, 8)
    last = all_[len(all_) - 1]
    assert not bool(last["future_valid"][-1])


def test_dataset_imports_no_agent_code():
    code = ("import sys, tt_data.dataset; bad = [m for m in sys.modules if m.split('.')[0] in ('tt_agents', 'teacher')]; "
            "assert not bad, bad")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


def test_show_draws_a_png(serial, tmp_path):
    import cv2

    from tt_data.show import draw_frame, project_waypoints

    out = draw_frame(serial, 1, 3, tmp_path / "f.png")
    img = cv2.imread(str(out))
    assert img is not None and img.shape[0] > 300 and img.shape[1] > 1000
    with pytest.raises(ValueError, match="no episode 9"):
        draw_frame(serial, 9, 0, tmp_path / "g.png")
    with pytest.raises(IndexError, match="rows 0..11"):
        draw_frame(serial, 1, 99, tmp_path / "g.png")
    # a point straight ahead on the ground lands on the front camera's centre column, below the horizon
    cal = EpisodeFile(serial / "ep_000001.h5").calibration["front"]
    (u, v), = project_waypoints(np.array([[10.0, 0.0]]), cal["ego2img"])
    assert abs(u - 32.0) < 0.5 and v > 16.0


def test_export_minari_loads_offline(serial, tmp_path, monkeypatch):
    minari = pytest.importorskip("minari")
    from tt_data.minari_export import export_minari

    export_minari(serial, "thinktwice/test-v0", root=tmp_path)
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path))
    ds = minari.load_dataset("thinktwice/test-v0")
    doc = read_index(serial)
    assert ds.total_episodes == 3 and ds.total_steps == doc["frames"]
    ep = next(ds.iterate_episodes())
    m = EpisodeFile(serial / "ep_000000.h5").meas
    np.testing.assert_array_equal(ep.actions, m["control"][: len(ep.actions)])
    k = len(ep.actions)
    np.testing.assert_array_equal(ep.observations["speed"][:k, 0], m["speed"][:k])
    # the final observation: the first dropped frame, or the last kept one repeated (this episode drops none)
    assert len(ep.observations["speed"]) == k + 1 and ep.observations["speed"][k, 0] == m["speed"][min(k, len(m) - 1)]


def test_autopilot_driver_frames_carry_the_teacher_labels(tmp_path):
    from tt_data import teacher_io
    from tt_data.record import plan_episode, record_episode

    cfg = tiny(frames=5, driver="autopilot", episode_frames=8)
    record_episode(cfg, plan_episode(cfg, 0), tmp_path / "ep_000000.h5")
    ep = EpisodeFile(tmp_path / "ep_000000.h5")
    m = ep.meas
    assert ep.meta["driver"] == "autopilot" and not m["emergency_brake"].any()
    tio = teacher_io.load(None)
    out = tio.outputs(ep.read("bev", 4), m["teacher_state"][4])
    np.testing.assert_allclose(m["teacher_alpha"][4], out["alpha"], rtol=1e-5)
    np.testing.assert_array_equal(m["label_alpha"], m["teacher_alpha"])
    # the autopilot drove: its control, not the teacher's mapped action
    assert not np.allclose(m["control"][:, 0], np.clip(m["teacher_action"][:, 0], 0, 1), atol=1e-3)


def test_a_collision_drops_the_last_10_frames_and_stores_only_the_needed_futures(tmp_path, monkeypatch):
    from tt_data.record import plan_episode, record_episode
    from tt_envs.events import Collision
    from tt_envs.world import World

    orig = World.step

    def step(self, *a):  # a collision on the tick after the frame at tick 100 (row 20)
        ev = orig(self, *a)
        if self.frame == 101:
            ev.collisions.append(Collision("vehicle", 0, ev.x, ev.y))
        return ev

    monkeypatch.setattr(World, "step", step)
    cfg = tiny(frames=5, episode_frames=30)
    e = record_episode(cfg, plan_episode(cfg, 0), tmp_path / "ep_000000.h5")
    ep = EpisodeFile(tmp_path / "ep_000000.h5")
    m = ep.meas
    assert e["end"] == "collision" and ep.meta["recorded"] == 21 and e["dropped"]["before_collision"] == 10
    assert e["rows"] == len(m) == 15 and e["frames"] == 11  # rows 11..14 stored only as futures of row 10
    np.testing.assert_array_equal(m["keep"], np.arange(15) < 11)
    np.testing.assert_array_equal(m["future_index"][10], [11, 12, 13, 14])
    assert ep.read("rgb", slice(None)).shape[0] == 15


def test_dataset_in_dataloader_workers(serial):
    import torch

    ds = DemoDataset(serial, "all", fields=("rgb", "lidar"), future_fields=("teacher_alpha",))
    ds[0]  # files opened in the parent: the workers must reopen their own handles
    dl = torch.utils.data.DataLoader(ds, batch_size=8, num_workers=2, shuffle=True)
    n = sum(len(b["rgb"]) for b in dl)
    assert n == len(ds)


def _children(pid: int) -> list[int]:
    out = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        out += [int(c) for c in (task / "children").read_text().split()]
    return out


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="reads the process tree from /proc (Linux)")
def test_killing_the_collector_ends_its_workers(tmp_path):
    import os
    import signal
    import time

    cfg = tmp_path / "tiny.json"
    cfg.write_text(json.dumps({**TINY, "episode_frames": 200}))
    proc = subprocess.Popen([sys.executable, "-m", "tt_cli.main", "collect", "--out", str(tmp_path / "c"), "--frames", "100000",
                             "--workers", "2", "--config", str(cfg)], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        workers: list[int] = []
        while len(workers) < 2 and time.monotonic() < deadline:  # the pool's 2 spawned workers (and its resource tracker)
            time.sleep(0.5)
            workers = [c for c in _children(proc.pid) if "spawn_main" in Path(f"/proc/{c}/cmdline").read_text()]
        assert len(workers) >= 2, "the pool's workers never started"
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        deadline = time.monotonic() + 20
        while any(_alive(w) for w in workers) and time.monotonic() < deadline:
            time.sleep(0.25)
        assert not any(_alive(w) for w in workers), "orphaned collection workers kept running"
    finally:
        if proc.poll() is None:
            proc.kill()


def test_sigterm_stops_the_collection_with_the_resume_command_and_the_resume_loses_nothing(serial, tmp_path):
    import os
    import signal
    import time

    cfg = tmp_path / "tiny.json"
    cfg.write_text(json.dumps(TINY))
    out = tmp_path / "c"
    argv = ["collect", "--out", str(out), "--frames", "30", "--workers", "2", "--config", str(cfg)]
    proc = subprocess.Popen([sys.executable, "-m", "tt_cli.main", *argv], cwd=ROOT, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 180
        while not ((out / "index.json").is_file() and read_index(out)["episodes"]):  # an episode is finished
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.2)
        t0 = time.monotonic()
        os.kill(proc.pid, signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 143, err
    assert time.monotonic() - t0 < 30  # the running episodes are ended, not waited for
    line = next(x for x in err.splitlines() if x.startswith("stopped on SIGTERM"))
    kept = read_index(out)["episodes"]  # what the line says it keeps
    n, frames = len(kept), sum(e["frames"] for e in kept)
    assert f": {n} finished episode{'' if n == 1 else 's'} ({frames:,} of 30 frames) kept in {out} (the running ones are redone)" in line
    assert line.endswith("continue with: thinktwice " + " ".join(argv) + " --resume")
    collect(tiny(frames=30), out, resume=True)
    assert shas(out) == shas(serial)


def test_the_plan_never_drives_a_validation_route_and_moves_no_other_episode():
    """teacher_val's routes (the last ``suite_holdout`` of each training suite) are never collected;
    a draw that lands on one becomes a random route, so every other episode is the one planned
    without the holdout."""
    import numpy as np

    from teacher.config import EnvConfig
    from teacher.val_suites import TEACHER_BENCHMARKS
    from tt_data.record import plan_episode
    from tt_envs.leaderboard.benchmarks import load_benchmarks

    cfg = CollectConfig.from_dict({"seed": 7})
    assert cfg.suite_holdout == EnvConfig().suite_holdout  # one notion of the held-out routes
    val = load_benchmarks(TEACHER_BENCHMARKS).suite("teacher_val")
    val_keys = {np.asarray(r.keypoints, float).round(2).tobytes() for r in val.route_defs}
    bench = load_benchmarks()
    open_cfg = cfg.replace(suite_holdout=0)
    moved = 0
    for k in range(300):
        p, q = plan_episode(cfg, k), plan_episode(open_cfg, k)
        if p.route != "random":
            sname, rid = p.route.split("/")
            assert np.asarray(bench.suite(sname).route(rid).keypoints, float).round(2).tobytes() not in val_keys, p.route
        if p != q:
            moved += 1
            assert p.route == "random" and q.route.split("/")[1] in {"48", "49"} and p == type(p)(**{**q.__dict__, "route": "random"})
    assert 0 < moved < 30


def test_collect_options_not_given_never_override_the_config(tmp_path, monkeypatch, capsys):
    """``--config`` values survive options left out; ``--set`` takes dotted keys and YAML values;
    an option given wins over both."""
    import tt_data.cli as data_cli
    from tt_cli.main import main

    seen: list[CollectConfig] = []

    def fake_collect(cfg, out, **kw):
        seen.append(cfg)
        return {"frames": 0, "episodes": [], "bytes_per_frame": 0}

    monkeypatch.setattr(data_cli, "collect", fake_collect)
    conf = tmp_path / "collect.yaml"
    conf.write_text("driver: autopilot\nseed: 5\ncamera_width: 128\ndriver_config: {steer_noise_std: 0.0}\n")
    argv = ["collect", "--out", str(tmp_path / "c"), "--frames", "10", "--config", str(conf)]
    assert main(argv) == 0, capsys.readouterr().err
    assert (seen[-1].driver, seen[-1].seed, seen[-1].camera_width) == ("autopilot", 5, 128)
    assert main(argv + ["--set", "driver_config.seed=3", "--set", "traffic_scale=[0.2, 0.3]"]) == 0
    assert seen[-1].driver_config == {"steer_noise_std": 0.0, "seed": 3} and seen[-1].traffic_scale == (0.2, 0.3)
    assert main(argv + ["--seed", "9", "--driver", "roach_eb"]) == 0
    assert (seen[-1].driver, seen[-1].seed) == ("roach_eb", 9)
