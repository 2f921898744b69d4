"""DAgger's driver (``student_dagger``): the segment schedule, which frames are kept, the teacher's labels
on the student's frames, the safety driver's brake, determinism; ``expert_mask`` on hand-made ticks."""

from __future__ import annotations

import numpy as np
import pytest

from test_data_collect import tiny  # tests/data is on sys.path (pytest's rootdir-less prepend import)
from tt_agents.registry import register_agent
from tt_data.episode import EpisodeFile
from tt_data.record import critical_mask, expert_mask, plan_episode, record_episode
from tt_leaderboard.agent import Agent, Control

#: the scripted student's control: no teacher gives exactly this
SWERVE = (0.5, 0.3, 0.0)


class Swerve(Agent):
    """A sensor-only 'student' that always steers right (scripted, so the test needs no network)."""

    name = "swerve"

    def sensors(self) -> list[dict]:
        return [{"type": "sensor.other.gnss", "id": "gps"}, {"type": "sensor.speedometer", "id": "speed"}]

    def run_step(self, input_data, timestamp) -> Control:
        assert set(input_data) == {"gps", "speed"}
        return Control(*SWERVE)


register_agent("test_swerve", f"{__name__}:Swerve", overwrite=True)

#: teacher 2 s (the last 0.5 s the student looks), student 1 s: ticks 20-29 and 50-59 are the student's
SCHEDULE = {"student": "test_swerve", "teacher_s": 2.0, "student_s": [1.0, 1.0], "warmup_s": 0.5}


def test_expert_mask_counts_ticks_in_the_half_open_window():
    rows = np.array([0, 5, 10, 15, 20, 25, 30])
    learner = np.array([20, 21, 22])
    # a row is kept iff no learner tick lies in [t, t + 10)
    np.testing.assert_array_equal(expert_mask(rows, learner, 10), [True, True, True, False, False, True, True])
    np.testing.assert_array_equal(expert_mask(rows, np.zeros(0, np.int64), 20), np.ones(7, bool))


def _swerve_rows(m) -> np.ndarray:
    return np.all(np.isclose(m["control"], SWERVE), axis=1)


def test_student_segments_are_driven_by_the_student_and_not_kept(tmp_path):
    cfg = tiny(frames=5, driver="student_dagger", driver_config=SCHEDULE)
    e = record_episode(cfg, plan_episode(cfg, 0), tmp_path / "ep_000000.h5")
    ep = EpisodeFile(tmp_path / "ep_000000.h5")
    m = ep.meas
    # 12 frames recorded; stored up to the last kept one's 4 futures (tick 30 + 4 frames)
    assert e["end"] == "max_frames" and ep.meta["recorded"] == 12 and len(m) == 11
    # rows at ticks 20, 25 and 50 executed the student's control, every other row the teacher's
    np.testing.assert_array_equal(_swerve_rows(m), np.isin(m["tick"], [20, 25, 50]))
    # kept: rows whose next 2 s (20 ticks) the teacher drove entirely: ticks 0 and 30
    np.testing.assert_array_equal(m["keep"], np.isin(m["tick"], [0, 30]))
    assert e["frames"] == 2 and e["dropped"]["learner_control"] == 10
    # the labels are the teacher's on every frame, the student's included
    np.testing.assert_array_equal(m["label_alpha"], m["teacher_alpha"])
    assert np.isfinite(m["teacher_alpha"]).all() and (m["teacher_alpha"] > 0).all()


def test_the_same_seed_gives_the_same_file(tmp_path):
    cfg = tiny(frames=5, driver="student_dagger", driver_config=SCHEDULE)
    a = record_episode(cfg, plan_episode(cfg, 1), tmp_path / "a.h5")
    b = record_episode(cfg, plan_episode(cfg, 1), tmp_path / "b.h5")
    assert a["sha256"] == b["sha256"]


def test_a_hazard_hands_control_back_to_the_teacher(tmp_path, monkeypatch):
    from tt_agents.autopilot import Autopilot

    orig = Autopilot.control

    def forced(self):  # the privileged hazard fires at tick 25, inside the first student segment
        c = orig(self)
        if self.world.frame == 25:
            self.debug["hazard"] = True
        return c

    monkeypatch.setattr(Autopilot, "control", forced)
    cfg = tiny(frames=5, driver="student_dagger", driver_config=SCHEDULE)
    record_episode(cfg, plan_episode(cfg, 0), tmp_path / "ep_000000.h5")
    m = EpisodeFile(tmp_path / "ep_000000.h5").meas
    # the student drove ticks 20-24; from the brake at 25 the teacher has 2 s, so the next segment is 45-54
    np.testing.assert_array_equal(_swerve_rows(m), np.isin(m["tick"], [20, 45, 50]))
    row25 = m["tick"] == 25
    np.testing.assert_array_equal(m["control"][row25][0, [0, 2]], [0.0, 1.0])


def test_critical_mask_keeps_learner_rows_whose_acc_differs_from_the_teachers():
    ticks = np.array([0, 5, 10, 15, 20])
    learner = np.array([5, 6, 10, 20])
    control = np.array([[0.9, 0.0, 0.0],  # the teacher's row: never critical
                        [0.5, 0.0, 0.0],  # acc 0.5 vs 0.1: critical
                        [0.0, 0.0, 1.0],  # acc -1.0 vs -0.9: not
                        [0.0, 0.0, 0.0],  # not the learner's
                        [0.3, 0.1, 0.5]])  # braking wins: acc -0.5 vs 0.0: critical
    teacher = np.array([[-1.0, 0.0], [0.1, 0.0], [-0.9, 0.0], [1.0, 0.0], [0.0, 0.0]])
    np.testing.assert_array_equal(critical_mask(ticks, learner, control, teacher, 0.2), [False, True, False, False, True])
    np.testing.assert_array_equal(critical_mask(ticks, learner, control, teacher, 0.45), [False, False, False, False, True])


def test_critical_frames_are_kept_with_their_futures_masked(tmp_path):
    base = tiny(frames=5, driver="student_dagger", driver_config=SCHEDULE)
    record_episode(base, plan_episode(base, 0), tmp_path / "base.h5")
    m0 = EpisodeFile(tmp_path / "base.h5").meas
    cfg = tiny(frames=5, driver="student_dagger", driver_config=SCHEDULE, critical_acc=1e-3)
    e = record_episode(cfg, plan_episode(cfg, 0), tmp_path / "crit.h5")
    ep = EpisodeFile(tmp_path / "crit.h5")
    m = ep.meas
    # the rule changes what is kept, not the drive: the common rows are the same frames
    k = min(len(m0), len(m))
    np.testing.assert_array_equal(m["control"][:k], m0["control"][:k])
    np.testing.assert_array_equal(m["teacher_action"][:k], m0["teacher_action"][:k])
    student = _swerve_rows(m)  # ticks 20, 25, 50: acc 0.5 against the teacher's
    crit = student & (np.abs(SWERVE[0] - m["teacher_action"][:, 0]) > 1e-3)
    assert crit.sum() >= 2
    np.testing.assert_array_equal(m["keep"], np.isin(m["tick"], [0, 30]) | crit)
    assert e["frames"] == 2 + crit.sum() and ep.meta["critical_frames"] == crit.sum()
    assert e["dropped"]["learner_control"] == 10 - crit.sum()
    # a critical frame has no waypoint or future label; the teacher's frames keep theirs
    assert (m["future_index"][crit] == -1).all() and (m["waypoints"][crit] == 0).all()
    np.testing.assert_array_equal(m["future_index"][:1], m0["future_index"][:1])
    np.testing.assert_array_equal(m["label_alpha"], m["teacher_alpha"])
    # the threshold 2.0 cannot be exceeded (both accs lie in [-1, 1]): the base collection's keep
    top = tiny(frames=5, driver="student_dagger", driver_config=SCHEDULE, critical_acc=2.0)
    record_episode(top, plan_episode(top, 0), tmp_path / "top.h5")
    np.testing.assert_array_equal(EpisodeFile(tmp_path / "top.h5").meas["keep"], m0["keep"])


def test_critical_frames_reach_the_reader_without_futures(tmp_path):
    from tt_data.collect import collect
    from tt_data.dataset import DemoDataset

    collect(tiny(frames=5, driver="student_dagger", driver_config=SCHEDULE, critical_acc=1e-3, episode_frames=24), tmp_path)
    ds = DemoDataset(tmp_path, split="all", fields=(), future_fields=("label_alpha",))
    items = [ds[i] for i in range(len(ds))]
    blind = [it for it in items if not it["future_valid"].any()]
    assert blind and all(not it["future_label_valid"].any() and (it["waypoints"] == 0).all() for it in blind)
    assert any(it["future_valid"].all() for it in items)  # the teacher's frames keep theirs
    from tt_data.stats import collection_stats

    assert collection_stats(tmp_path)["critical_frames"] == len(blind)
    # the reader finds them again from the executed and the teacher's acc (the collection's own threshold)
    from tt_data.dataset import critical_items

    crit = critical_items(ds)
    assert crit.sum() == len(blind) and all(not items[i]["future_valid"].any() for i in np.flatnonzero(crit))
    assert not critical_items(ds, threshold=2.0).any()


def test_critical_acc_needs_a_learner(tmp_path):
    cfg = tiny(frames=5, critical_acc=0.2)
    with pytest.raises(ValueError, match="critical_acc: 0.2 needs a DAgger driver"):
        record_episode(cfg, plan_episode(cfg, 0), tmp_path / "ep.h5")


def test_a_privileged_student_is_refused():
    from tt_data.dagger import StudentDAggerAgent

    with pytest.raises(ValueError, match="student: 'autopilot' is privileged"):
        StudentDAggerAgent({"student": "autopilot"})


def test_bad_schedule_names_the_field():
    from tt_data.dagger import StudentDAggerConfig
    from tt_envs.config import ConfigError

    with pytest.raises(ConfigError, match="student_s"):
        StudentDAggerConfig.from_dict({"student_s": [2.0, 1.0]})
    with pytest.raises(ConfigError, match="warmup_s"):
        StudentDAggerConfig.from_dict({"teacher_s": 1.0, "warmup_s": 2.0})


# --------------------------------------------------------------------------------------------------
# the aggregate: thinktwice data combine
# --------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def two_collections(tmp_path_factory) -> tuple:
    from tt_data.collect import collect

    root = tmp_path_factory.mktemp("combine")
    collect(tiny(frames=10), root / "experts")
    collect(tiny(frames=5, driver="student_dagger", driver_config=SCHEDULE, episode_frames=24), root / "dagger")
    return root / "experts", root / "dagger"


def test_combine_lists_every_episode_of_both_and_reads_them_back(two_collections, tmp_path, capsys):
    from tt_cli.main import main
    from tt_data.dataset import DemoDataset
    from tt_data.index import read_index
    from tt_data.stats import verify_collection

    a, b = two_collections
    out = tmp_path / "agg"
    assert main(["data", "combine", str(a), str(b), "--out", str(out)]) == 0, capsys.readouterr()
    doc, da, db = read_index(out), read_index(a), read_index(b)
    assert doc["frames"] == da["frames"] + db["frames"] and len(doc["episodes"]) == len(da["episodes"]) + len(db["episodes"])
    files = [e["file"] for e in doc["episodes"]]
    assert files == [e["file"] for e in da["episodes"]] + [f"dagger--{e['file']}" for e in db["episodes"]]
    assert doc["drivers"] == ["roach_eb", "student_dagger"] and [s["frames"] for s in doc["sources"]] == [da["frames"], db["frames"]]
    assert verify_collection(out) == []
    both = DemoDataset(out, "all", fields=("bev",), future_fields=())
    assert len(both) == doc["frames"] == len(DemoDataset(a, "all", fields=("bev",), future_fields=())) + len(
        DemoDataset(b, "all", fields=("bev",), future_fields=()))
    last = DemoDataset(b, "all", fields=("bev",), future_fields=())
    np.testing.assert_array_equal(both[len(both) - 1]["bev"], last[len(last) - 1]["bev"])
    assert main(["data", "combine", str(a), str(b), "--out", str(out)]) == 2  # not empty
    assert "is not empty" in capsys.readouterr().err


def test_combine_refuses_sources_whose_fields_differ(two_collections, tmp_path):
    import json
    import shutil

    from tt_data.combine import CombineError, combine

    a, _b = two_collections
    other = tmp_path / "other"
    shutil.copytree(a, other)
    doc = json.loads((other / "index.json").read_text())
    doc["fields"] = [{**f, "shape": [1, 2, 3]} if f["name"] == "rgb" else f for f in doc["fields"]]
    (other / "index.json").write_text(json.dumps(doc))
    with pytest.raises(CombineError, match="field 'rgb'"):
        combine([a, other], tmp_path / "x")
    with pytest.raises(CombineError, match="at least 2"):
        combine([a], tmp_path / "y")
