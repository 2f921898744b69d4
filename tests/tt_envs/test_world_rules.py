"""Every rule the simulation core's events read (``WorldConfig.rules``) changes the outcome, and the
stop-sign events follow CARLA LB 1.0's RunningStopTest branch by branch.

All on hand-made drives in town01 without traffic: the ego is placed tick by tick along the lane of a
stop (or signalised) approach, so positions, speeds and headings are exact; each test asserts the
numbers one rule value gives and the different numbers another gives.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.events import StopSignPass
from tt_envs.leaderboard.rules import Rules
from tt_envs.leaderboard.scoring import RouteScorer
from tt_envs.traffic.signals import RED
from tt_envs.world import STOP_SIGN_PROXIMITY_M, World, WorldConfig

TOWN = "town01"
#: stop approach 3 of town01: one lane heading -x, stop line x = 230.5 from y = 0 (road centre) to
#: y = -3.5 (right edge, where the post stands), trigger box x in [230.5, 236.5]
STOP_APPROACH = 3
#: signalised approach 0 of town01: one lane heading -x, stop line x = 120.5
LIGHT_APPROACH = 0


def make_world(**rules) -> World:
    return World(WorldConfig(town=TOWN, vehicles=0, pedestrians=0, rules=Rules(**rules)))


class Approach:
    """Positions along the lane centre of an approach: ``at(s)`` is ``s`` metres past its stop line."""

    def __init__(self, w: World, a: int) -> None:
        m = w.cmap
        self.a = a
        line = m.approach_stop_line[a]
        self.d = m.approach_direction[a]
        n_lanes = max(1, len(m.layout.approaches[a].lanes))
        self.mid = line[0] + (line[1] - line[0]) / (2 * n_lanes)
        self.right = (line[1] - line[0]) / np.linalg.norm(line[1] - line[0])  # towards the post
        self.yaw = math.atan2(self.d[1], self.d[0])

    def at(self, s: float, lateral: float = 0.0) -> np.ndarray:
        return self.mid + self.d * s + self.right * lateral


def start(w: World, ap: Approach, s0: float = -100.0, s1: float = 30.0) -> None:
    w.reset(0, route_keypoints=np.stack([ap.at(s0), ap.at(s1)]))


def drive(w: World, ap: Approach, path, yaw_offset: float = 0.0):
    """``path``: (s, lateral, speed) per tick; the ego is placed there and stepped without throttle
    (full brake when the speed is 0, so it stays). Returns the tick events."""
    out = []
    for s, lat, v in path:
        x, y = ap.at(s, lat)
        w.ego.reset(float(x), float(y), ap.yaw + yaw_offset, float(v))
        out.append(w.step(0.0, 0.0, 1.0 if v == 0.0 else 0.0))
    return out


def through(s0: float, s1: float, v: float = 5.0, lateral: float = 0.0, hold: dict | None = None):
    """1 m steps from ``s0`` to ``s1`` at speed ``v``; ``hold[s] = n`` stands still n ticks at s."""
    path = []
    for s in np.arange(s0, s1 + 1e-9, 1.0):
        n = (hold or {}).get(float(s), 0)
        path += [(float(s), lateral, 0.0)] * n if n else [(float(s), lateral, v)]
    return path


def passes(events) -> list[StopSignPass]:
    return [p for ev in events for p in ev.stop_signs]


@pytest.fixture(scope="module")
def stop_geometry():
    w = make_world()
    ap = Approach(w, STOP_APPROACH)
    m = w.cmap
    # the hand-made geometry the tests below rely on
    assert m.approach_control[STOP_APPROACH] == 2 and len(m.layout.approaches[STOP_APPROACH].lanes) == 1
    np.testing.assert_allclose(m.approach_trigger_box[STOP_APPROACH], [233.5, -1.75, 0.0, 6.0, 3.5])
    np.testing.assert_allclose(ap.at(0.0), [230.5, -1.75])
    return ap


# --------------------------------------------------------------------------------------------------
# RunningStopTest, branch by branch
# --------------------------------------------------------------------------------------------------
def test_stopped_inside_the_trigger_box_is_no_infraction(stop_geometry):
    w = make_world()
    start(w, stop_geometry)
    ps = passes(drive(w, stop_geometry, through(-60, 20, hold={-3.0: 5})))
    assert [(p.approach, p.stopped, p.post_area, p.infraction) for p in ps] == [(STOP_APPROACH, True, True, False)]
    assert (ps[0].x, ps[0].y) == (230.5, -3.5)  # reported at the post, as CARLA reports the sign


def test_never_stopped_while_the_sign_applied_is_an_infraction(stop_geometry):
    w = make_world()
    start(w, stop_geometry, s0=-61.0)
    evs = drive(w, stop_geometry, through(-60, 20))
    ps = passes(evs)
    assert [(p.stopped, p.post_area, p.infraction) for p in ps] == [(False, True, True)]
    # reported on the first tick the sign no longer applies: the ego and its look-ahead (route points
    # from the last passed one) beyond the box's edge x = 230.5, i.e. placed at s = +2 (x = 228.5)
    # and coasted 0.5 m; at s = +1 the last passed route point still lay on the box's edge
    k = next(i for i, ev in enumerate(evs) if ev.stop_signs)
    assert evs[k].x == pytest.approx(228.0, abs=0.01)
    sc = RouteScorer(Rules(), w.route, "r")
    for ev in evs:
        sc.update(ev)
    rec = sc.finish()
    assert rec["infractions"]["stop_infraction"] == ["Agent ran a stop with id=3 at (x=230.500, y=-3.500, z=0.000)"]
    assert rec["scores"]["score_penalty"] == pytest.approx(0.8)


def test_a_stop_while_only_the_lookahead_is_in_the_box_counts(stop_geometry):
    """CARLA counts a stop at any tick while the sign applies, also when only the look-ahead is in
    the trigger box (the ego 15 m before it)."""
    w = make_world()
    start(w, stop_geometry)
    ps = passes(drive(w, stop_geometry, through(-60, 20, hold={-21.0: 3})))
    assert [(p.stopped, p.post_area, p.infraction) for p in ps] == [(True, True, False)]


def test_never_near_the_post_is_no_infraction(stop_geometry):
    """The area around the post (the trigger box's size, centred on the post at the right road edge)
    reaches from the lane centre to 3.5 m right of it. Driving 1.2 m left of the lane centre (towards
    the road centre) the ego's centre crosses the trigger box but its box (2.1 m wide) ends 0.15 m
    short of the area: no infraction without stopping. At 0.9 m left its box overlaps it by 0.15 m."""
    w = make_world()
    start(w, stop_geometry)
    ps = passes(drive(w, stop_geometry, through(-60, 20, lateral=-1.2)))
    assert [(p.stopped, p.post_area, p.infraction) for p in ps] == [(False, False, False)]
    w = make_world()
    start(w, stop_geometry)
    ps = passes(drive(w, stop_geometry, through(-60, 20, lateral=-0.9)))
    assert [(p.stopped, p.post_area, p.infraction) for p in ps] == [(False, True, True)]


def test_driving_against_the_lane_never_targets_a_sign(stop_geometry):
    w = make_world()
    start(w, stop_geometry)
    evs = drive(w, stop_geometry, through(-60, 20), yaw_offset=math.pi)
    assert passes(evs) == [] and w._stop_target == -1


def test_the_tick_that_finds_the_sign_judges_nothing(stop_geometry):
    """CARLA scans for a sign on one tick and judges the stop from the next: standing still only on
    the tick the sign is found is no stop; standing one tick more is."""
    for n, stopped in ((1, False), (2, True)):
        w = make_world()
        start(w, stop_geometry)
        # far away, then placed standing in the box: the first tick the sign applies
        path = [(-60.0, 0.0, 5.0)] + [(-3.0, 0.0, 0.0)] * n + [(float(s), 0.0, 5.0) for s in range(-2, 21)]
        ps = passes(drive(w, stop_geometry, path))
        assert [p.stopped for p in ps] == [stopped], n


def test_signs_farther_than_the_proximity_do_not_apply(stop_geometry):
    """With an 80 m look-ahead the box is in reach from 85 m out, but the sign applies only within
    STOP_SIGN_PROXIMITY_M (50 m) of its post: standing at 60 m is no stop, at 45 m it is."""
    assert STOP_SIGN_PROXIMITY_M == 50.0
    for hold_s, stopped in ((-60.0, False), (-45.0, True)):
        w = make_world(stop_lookahead_m=80.0)
        start(w, stop_geometry, s0=-120.0)
        ps = passes(drive(w, stop_geometry, through(-100, 20, hold={hold_s: 3})))
        assert [p.stopped for p in ps] == [stopped], hold_s


# --------------------------------------------------------------------------------------------------
# one test per rule the core reads
# --------------------------------------------------------------------------------------------------
def test_stop_lookahead_m(stop_geometry):
    """Standing 21 m before the stop line (15 m before the box): within a 20 m look-ahead the sign
    applies and the stand is a stop; with a 10 m look-ahead it is found only later, and the pass is an
    infraction."""
    got = {}
    for look in (20.0, 10.0):
        w = make_world(stop_lookahead_m=look)
        start(w, stop_geometry)
        ps = passes(drive(w, stop_geometry, through(-60, 20, hold={-21.0: 3})))
        got[look] = [(p.stopped, p.infraction) for p in ps]
    assert got == {20.0: [(True, False)], 10.0: [(False, True)]}


def test_stopped_speed_ms(stop_geometry):
    """Creeping through the box at 0.5 m/s: not a stop below 0.1 m/s, a stop below 1.0 m/s."""
    got = {}
    for thr in (0.1, 1.0):
        w = make_world(stopped_speed_ms=thr)
        start(w, stop_geometry)
        ps = passes(drive(w, stop_geometry, through(-60, 20, v=0.5)))
        got[thr] = [(p.stopped, p.infraction) for p in ps]
    assert got == {0.1: [(False, True)], 1.0: [(True, False)]}


def test_red_light_distance_m():
    """The rear crosses a red stop line with the ego's centre ~2.3 m from the line's middle: checked
    within 15 m, not within 2 m."""
    got = {}
    for dist in (15.0, 2.0):
        w = make_world(red_light_distance_m=dist)
        ap = Approach(w, LIGHT_APPROACH)
        assert w.cmap.approach_control[LIGHT_APPROACH] == 1
        n = len(w.cmap.approach_control)
        w.signals.approach_states = lambda t, n=n: np.full(n, RED)  # every light red
        start(w, ap)
        evs = drive(w, ap, through(-20, 20))
        got[dist] = [rl.approach for ev in evs for rl in ev.red_lights]
        hit = [ev for ev in evs if ev.red_lights]
        if hit:  # the crossing tick: ego centre past the line by about half its length
            d = float(np.linalg.norm(np.array([hit[0].x, hit[0].y]) - w.cmap.approach_stop_line[LIGHT_APPROACH].mean(axis=0)))
            assert 2.0 < d < 4.0, d
    assert got == {15.0: [LIGHT_APPROACH], 2.0: []}


def test_outside_lane_margin_m(stop_geometry):
    """2.5 m right of the lane centre (towards the curb, 40 m before the junction): inside with the
    1.3 m margin (2.5 <= 1.75 + 1.3), outside with 0.5 m."""
    got = {}
    for margin in (1.3, 0.5):
        w = make_world(outside_lane_margin_m=margin)
        start(w, stop_geometry)
        ev = drive(w, stop_geometry, [(-40.0, 2.5, 0.0)])[0]
        got[margin] = (round(ev.lane_distance, 3), ev.lane_width, ev.in_junction, ev.outside_lane)
    assert got == {1.3: (2.5, 3.5, False, False), 0.5: (2.5, 3.5, False, True)}


def test_wrong_way_heading_deg(stop_geometry):
    """Heading 130° off the lane: wrong way beyond 120°, not beyond 140°."""
    got = {}
    for deg in (120.0, 140.0):
        w = make_world(wrong_way_heading_deg=deg)
        start(w, stop_geometry)
        ev = drive(w, stop_geometry, [(-40.0, 0.0, 0.0)], yaw_offset=math.radians(130.0))[0]
        got[deg] = (ev.in_junction, ev.wrong_way)
    assert got == {120.0: (False, True), 140.0: (False, False)}


def test_route_window(stop_geometry):
    """A 4.5 m jump past the current route point: the index advances over the window only (3 points
    → +2, 5 points → +4), and so does the route progress."""
    got = {}
    for win in (3, 5):
        w = make_world(route_window=win)
        start(w, stop_geometry)
        evs = drive(w, stop_geometry, [(-90.0, 0.0, 0.0), (-90.0, 0.0, 0.0), (-85.5, 0.0, 0.0)])
        got[win] = (evs[2].route_index - evs[1].route_index, round(evs[2].route_progress_m - evs[1].route_progress_m, 6))
    assert got == {3: (2, 2.0), 5: (4, 4.0)}


def test_completion_rules_and_timeout(stop_geometry):
    """The core's ``route_completed`` flag and ``timeout_s`` follow the completion / timeout rules."""
    got = {}
    for pct in (99.0, 90.0):
        w = make_world(completion_percent=pct)
        start(w, stop_geometry)
        evs = drive(w, stop_geometry, through(-100, 20))  # the route ends 30 m past the line
        got[pct] = (round(100.0 * evs[-1].route_progress_m / evs[-1].route_length_m, 1), evs[-1].route_completed)
    assert got[99.0][1] is False and got[90.0][1] is True and 90.0 < got[90.0][0] < 99.0
    w = make_world(timeout_s_per_m=1.0, timeout_offset_s=0.0)
    start(w, stop_geometry)
    assert w.timeout_s == float(int(w.route.length)) and make_world().config.rules.timeout_s(w.route.length) == float(
        int(0.8 * w.route.length + 5.0)
    )


def test_a_town_that_cannot_hold_the_vehicles_asked_for_says_so_and_records_it():
    w = World(WorldConfig(town="town01", vehicles=100000, pedestrians=0))
    with pytest.warns(UserWarning, match=r"vehicles: 100000 requested but town01 has room for \d+"):
        w.reset(0)
    assert w.spawned["vehicles_requested"] == 100000 and 0 < w.spawned["vehicles"] == w.fleet.n < 100000
