"""Progress of long work: heartbeat files, the plain lines a log gets, counts and rates."""

from __future__ import annotations

import io
import time

from rich.console import Console

from tt_envs.progress import Heartbeat, LiveProgress, ProgressCallback, count_text, format_duration, rate_text, read_heartbeats


def _plain_console() -> tuple[Console, io.StringIO]:
    buf = io.StringIO()
    return Console(file=buf, force_terminal=False, width=200), buf


def test_heartbeat_writes_at_most_every_interval_and_close_removes_it(tmp_path):
    hb = Heartbeat(tmp_path, "00003", "route 3", 100.0, "%", every_s=60.0)
    hb.beat(10.0)
    assert read_heartbeats(tmp_path) == {"00003": {"label": "route 3", "done": 10.0, "total": 100.0, "unit": "%"}}
    hb.beat(20.0)  # within the interval: not written
    assert read_heartbeats(tmp_path)["00003"]["done"] == 10.0
    hb._next = 0.0
    hb.beat(30.0)
    assert read_heartbeats(tmp_path)["00003"]["done"] == 30.0
    hb.close()
    assert read_heartbeats(tmp_path) == {}
    Heartbeat(None, "k", "x", 1.0, "frames").beat(1.0)  # no folder: a no-op
    assert read_heartbeats(tmp_path / "missing") == {}


def test_plain_lines_at_start_every_interval_and_at_the_end(tmp_path):
    console, buf = _plain_console()
    with LiveProgress("collect", 300, "frames", console=console, plain_every_s=0.6, watch=True) as live:
        Heartbeat(live.folder, "000007", "episode 7 (town01)", 240, "frames").beat(57)
        live.update(120)
        time.sleep(1.6)
        folder = live.folder
    lines = buf.getvalue().splitlines()
    assert lines[0].startswith("collect: 0/300 frames (0.0 %)")
    assert len(lines) >= 3  # start, at least one interval line, the end
    assert any("running: episode 7 (town01) 57 frames" in x for x in lines[1:-1])
    assert lines[-1].startswith("collect: 120/300 frames (40.0 %)")
    assert not (tmp_path / folder).exists()  # the heartbeat folder goes with the display


def test_count_running_adds_the_running_jobs_fractions():
    console, buf = _plain_console()
    with LiveProgress("eval", 10, "routes", console=console, watch=True, count_running="fraction", plain_every_s=1e9) as live:
        live.update(3)
        Heartbeat(live.folder, "00004", "route 4", 100.0, "%").beat(50.0)
        Heartbeat(live.folder, "00005", "route 5", 100.0, "%").beat(25.0)
        assert "eval: 3.8/10.0 routes (37.5 %)" in live.plain_line()
        assert live.shown() == 3.75


def test_count_running_units_moves_per_frame_stops_at_the_total_and_ends_exact():
    """collect's bar: running episodes' recorded frames count while they drive; the count never
    passes the frames asked before the work ends, and the last line is the exact figure."""
    console, buf = _plain_console()
    with LiveProgress("collect", 300, "frames", console=console, watch=True, count_running="units", plain_every_s=1e9) as live:
        live.update(100)  # finished episodes' kept frames
        a = Heartbeat(live.folder, "000002", "episode 2 (town01)", 240, "frames", every_s=0.0)
        a.beat(57)
        assert "collect: 157/300 frames (52.3 %)" in live.plain_line()
        a.beat(58)
        assert live.plain_line().startswith("collect: 158/300 frames")  # one more frame, one more in the count
        Heartbeat(live.folder, "000003", "episode 3 (town02)", 240, "frames").beat(230)
        assert live.plain_line().startswith("collect: 300/300 frames (100.0 %)")  # not past what was asked
        live.update(480)  # the episodes overshoot --frames; still running, the count holds at the total
        assert live.shown() == 300
    assert buf.getvalue().splitlines()[-1].startswith("collect: 480 frames (300 asked: done)")  # heartbeats left count no more
    term = Console(file=io.StringIO(), force_terminal=True, width=200)
    with LiveProgress("collect", 300, "frames", console=term, watch=True, count_running="units") as bars:
        Heartbeat(bars.folder, "000004", "episode 4 (town03)", 240, "frames").beat(120)
        bars.update(480)
    assert bars._bars.tasks[0].completed == 480  # the bar's last state too


def test_rate_given_by_the_work_sets_the_eta():
    console, _ = _plain_console()
    live = LiveProgress("train", 1000, "samples", console=console)
    live.update(400, rate=20.0, note="step 50/125")
    line = live.plain_line()
    assert "20.0 samples/s" in line and "ETA 0:00:30" in line and line.endswith("step 50/125")


def test_session_rate_counts_only_this_session():
    console, _ = _plain_console()
    live = LiveProgress("collect", 1000, "frames", console=console)
    live.start_at(500)  # a resume kept 500 frames
    live._t0 -= 10.0
    live.update(600)
    assert abs(live.session_rate() - 10.0) < 0.5


def test_texts():
    assert count_text(480, 300, "frames") == "480 frames (300 asked: done)"
    assert count_text(12.8, 12.8, "MiB") == "12.8/12.8 MiB (100.0 %)"
    assert count_text(5, None, "routes") == "5/? routes"
    assert count_text(37.5, 100, "%") == " 37.5 %"
    assert rate_text(None, "frames") == "- frames/s" and rate_text(2.345, "frames") == "2.35 frames/s"
    assert rate_text(1234.0, "MiB") == "1,234 MiB/s"
    assert format_duration(3725) == "1:02:05" and format_duration(None) == "-:--:--"


def test_progress_callback_opens_at_the_first_call_and_closes_when_done():
    console, buf = _plain_console()
    cb = ProgressCallback("checking", "MiB", scale=1 / 2**20, console=console)
    assert cb.live is None
    cb(2**20, 4 * 2**20)
    assert cb.live is not None
    cb(4 * 2**20, 4 * 2**20)
    assert cb.live is None
    assert buf.getvalue().splitlines()[-1].startswith("checking: 4/4 MiB (100.0 %)")
