"""Behavioural tests of the background traffic (tt_envs.traffic.vehicles) against traffic rules.

Every test checks numbers measured on a simulation: stop-line crossings against the signal
controller's red phases, speeds before stop signs, gaps to pedestrians and to the ego, box overlaps
between vehicles over ten simulated minutes, and bit-for-bit determinism of whole worlds.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest

from tt_envs.constants import RoadOption
from tt_envs.ego_dynamics import EgoParams
from tt_envs.geometry import boxes_overlap, pairwise_overlap_matrix
from tt_envs.towns import get_town, town_names
from tt_envs.traffic.signals import GREEN, RED, SignalController
import tt_envs.traffic.vehicles as vehicles
from tt_envs.traffic.vehicles import STARVATION_S, VehicleFleet
from tt_envs.world import World, WorldConfig

DT = 0.1
STOPPED = 0.1  # m/s, the simulator's "stopped" speed
NO_BOXES = np.zeros((0, 5))
NO_LANES = np.zeros(0, np.int64)
NO_FLOATS = np.zeros(0)

#: Successor links whose lane starts more than this far from the end of its predecessor (m).
JUMP_M = 0.5

# --- helpers ------------------------------------------------------------------------------------
def _front_gap_to_line(cmap, fleet) -> np.ndarray:
    """Distance from each vehicle's front bumper to the end (stop line) of its current lane."""
    return cmap.lane_length[fleet.lane] - fleet.s - fleet.length / 2.0


def _offset_links(cmap) -> set[tuple[int, int]]:
    end = cmap.pts[cmap.lane_start + cmap.lane_count - 1]
    start = cmap.pts[cmap.lane_start]
    out = set()
    for k in range(cmap.num_lanes):
        for j in cmap.successors(k):
            if np.linalg.norm(start[j] - end[k]) > JUMP_M:
                out.add((k, int(j)))
    return out


def _step_fleet(fleet, t, states, obstacles=NO_BOXES, ob_lane=NO_LANES, ob_s=NO_FLOATS, ob_v=NO_FLOATS, peds=NO_BOXES):
    fleet.step(DT, t, states, obstacles, ob_lane, ob_s, ob_v, peds)


def _place(fleet, lanes, s, v) -> None:
    """Reset ``fleet`` to cars at the given (lane, s, v), re-planning their lane paths from there."""
    n = len(lanes)
    fleet.reset(n, np.random.default_rng(0))
    fleet.lane = np.asarray(lanes, np.int64).copy()
    fleet.s = np.asarray(s, float).copy()
    fleet.v = np.asarray(v, float).copy()
    fleet.length = np.full(n, 4.6)
    fleet.width = np.full(n, 1.9)
    fleet.speed_factor = np.ones(n)
    fleet.prev_lane[:] = -1
    fleet.grant[:] = -1
    for i in range(n):
        fleet.routes[i] = [int(lanes[i])]
        fleet._refill(i)
    fleet._update_pose()


# --- 1. red lights ------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _signal_run(town: str, n: int, seconds: float, seed: int):
    """Free-running fleet with the real signal controller; every stop-line crossing and queue."""
    cmap = get_town(town)
    sig = SignalController(cmap)
    fleet = VehicleFleet(cmap)
    fleet.reset(n, np.random.default_rng(seed))
    signal_app = cmap.approach_control == 1
    steps = int(round(seconds / DT))
    # red onset of every approach from the controller's own state sequence on the tick grid,
    # starting one full cycle before t = 0 so that approaches red at t = 0 have an onset too
    pre = int(math.ceil(sig.cycle / DT)) + 1
    onset = np.full(len(signal_app), -np.inf)
    prev = sig.approach_states(-pre * DT)
    for k in range(-pre + 1, 1):
        st = sig.approach_states(k * DT)
        onset[(st == RED) & (prev != RED)] = k * DT
        prev = st
    crossings = []  # (t, vehicle, approach, state, seconds since red onset or nan)
    queued = 0
    for k in range(1, steps + 1):
        t = k * DT
        st = sig.approach_states(t)
        onset[(st == RED) & (prev != RED)] = t
        prev = st
        lane0 = fleet.lane.copy()
        _step_fleet(fleet, t, st)
        for i in np.flatnonzero(fleet.lane != lane0):
            a = int(cmap.lane_end_approach[lane0[i]])
            if a < 0 or not signal_app[a]:
                continue
            if cmap.lane_is_connector[lane0[i]] or not cmap.lane_is_connector[fleet.lane[i]]:
                continue
            red_for = t - onset[a] if st[a] == RED else math.nan
            crossings.append((t, int(i), a, int(st[a]), red_for))
        # queueing: a stopped vehicle within 5 m of a red stop line
        a = cmap.lane_end_approach[fleet.lane]
        ac = np.maximum(a, 0)
        at_red = (a >= 0) & signal_app[ac] & (st[ac] == RED) & ~cmap.lane_is_connector[fleet.lane]
        front = _front_gap_to_line(cmap, fleet)
        queued += int((at_red & (front < 5.0) & (front > -0.5) & (fleet.v < STOPPED)).sum())
    return crossings, queued


def test_red_lights_are_obeyed_town05():
    crossings, queued = _signal_run("town05", 120, 120.0, 0)
    assert len(crossings) > 200, "too few stop-line crossings for the check to mean anything"
    late = [c for c in crossings if c[3] == RED and c[4] > 2.0 + 1e-9]
    assert not late, f"vehicles crossed stop lines red for > 2 s: {late[:10]}"
    # most crossings happen on green (the rest on yellow, or on red right after its onset)
    states = np.array([c[3] for c in crossings])
    assert (states == GREEN).mean() > 0.8


def test_vehicles_queue_at_red_town05():
    _, queued = _signal_run("town05", 120, 120.0, 0)
    # vehicle-ticks stopped within 5 m of a red stop line
    assert queued > 100


# --- 2. stop signs ------------------------------------------------------------------------------
@pytest.mark.parametrize("town, n", [("town05", 120), ("town01", 60)])
def test_full_stop_before_stop_sign(town, n):
    cmap = get_town(town)
    sig = SignalController(cmap)
    fleet = VehicleFleet(cmap)
    fleet.reset(n, np.random.default_rng(1))
    stop_app = cmap.approach_control == 2
    assert stop_app.any()
    min_v: dict[tuple[int, int], float] = {}  # (vehicle, lane) -> min speed with front <= 6 m from line
    entries = []  # (t, vehicle, approach, min speed)
    for k in range(1, 1201):
        t = k * DT
        lane0 = fleet.lane.copy()
        _step_fleet(fleet, t, sig.approach_states(t))
        for i in np.flatnonzero(fleet.lane != lane0):
            key = (int(i), int(lane0[i]))
            a = int(cmap.lane_end_approach[lane0[i]])
            if a >= 0 and stop_app[a] and cmap.lane_is_connector[fleet.lane[i]]:
                entries.append((t, int(i), a, min_v.get(key, math.inf)))
            min_v.pop(key, None)
        a = cmap.lane_end_approach[fleet.lane]
        near = (a >= 0) & stop_app[np.maximum(a, 0)] & ~cmap.lane_is_connector[fleet.lane]
        near &= _front_gap_to_line(cmap, fleet) <= 6.0
        for i in np.flatnonzero(near):
            key = (int(i), int(fleet.lane[i]))
            min_v[key] = min(min_v.get(key, math.inf), float(fleet.v[i]))
    assert len(entries) >= 30, "too few stop-sign entries for the check to mean anything"
    rolled = [e for e in entries if not e[3] < STOPPED]
    assert not rolled, f"entered a stop junction without stopping within 6 m of the line: {rolled[:10]}"


# --- 3. pedestrians and the ego -----------------------------------------------------------------
@pytest.fixture(scope="module")
def town06_lane():
    """The longest road lane of town06 that has a right-hand neighbour (a straight avenue)."""
    cmap = get_town("town06")
    road = np.flatnonzero(~cmap.lane_is_connector & (cmap.right_neighbor >= 0))
    lane = int(road[np.argmax(cmap.lane_length[road])])
    assert cmap.lane_length[lane] > 200.0
    return cmap, lane


def _drive_towards(cmap, lane, box_s, box_lane, obstacle_kind, seconds=20.0):
    """One car at s=20 at the lane's speed limit; a body on ``box_lane`` at ``box_s``.

    Returns (overlapped at some tick, final along-lane gap front bumper -> body, final speed,
    min speed)."""
    fleet = VehicleFleet(cmap)
    v0 = float(cmap.lane_speed[lane])
    _place(fleet, [lane], [20.0], [v0])
    xy, yaw = cmap.position(np.array([box_lane]), np.array([box_s]))
    states = np.full(len(cmap.approach_junction), GREEN, np.int8)
    if obstacle_kind == "pedestrian":
        body = np.array([[xy[0, 0], xy[0, 1], yaw[0] + math.pi / 2, 0.5, 0.5]])
        kw = dict(peds=body)
    else:
        p = EgoParams()
        body = np.array([[xy[0, 0], xy[0, 1], yaw[0], p.length, p.width]])
        proj = cmap.project(body[:, :2], body[:, 2])
        assert int(proj.lane[0]) == box_lane
        kw = dict(obstacles=body, ob_lane=proj.lane, ob_s=proj.s, ob_v=np.zeros(1))
    hit = False
    vmin = v0
    for k in range(1, int(round(seconds / DT)) + 1):
        _step_fleet(fleet, k * DT, states, **kw)
        assert fleet.lane[0] == lane, "left the test lane"
        hit |= bool(boxes_overlap(fleet.boxes()[0], body)[0])
        vmin = min(vmin, float(fleet.v[0]))
    gap = (box_s - body[0, 3] / 2.0) - (fleet.s[0] + fleet.length[0] / 2.0)
    return hit, float(gap), float(fleet.v[0]), vmin


def test_stops_for_pedestrian_in_lane(town06_lane):
    cmap, lane = town06_lane
    ped_s = 20.0 + 2.3 + 30.0  # 30 m ahead of the front bumper
    hit, gap, v, _ = _drive_towards(cmap, lane, ped_s, lane, "pedestrian")
    assert not hit
    assert 0.0 < gap < 10.0
    assert v < STOPPED


def test_stops_behind_ego_in_lane(town06_lane):
    cmap, lane = town06_lane
    ego_s = 20.0 + 2.3 + 30.0 + EgoParams().length / 2.0  # ego's rear 30 m ahead of the front bumper
    hit, gap, v, _ = _drive_towards(cmap, lane, ego_s, lane, "ego")
    assert not hit
    assert 0.0 < gap < 10.0
    assert v < STOPPED


def test_pedestrian_on_neighbour_lane_does_not_stop_the_car(town06_lane):
    """Control for the two tests above: the same body one lane over is no reason to stop."""
    cmap, lane = town06_lane
    nb = int(cmap.right_neighbor[lane])
    hit, gap, v, vmin = _drive_towards(cmap, lane, 20.0 + 2.3 + 30.0, nb, "pedestrian", seconds=6.0)
    assert not hit
    assert gap < -10.0  # drove past it
    assert vmin > 0.5 * cmap.lane_speed[lane]


def _left_turn_against_a_stream(seconds: float):
    """Town05: a car waits at the line of lane 6 to turn left (connector 298) on green while a steady
    oncoming stream goes straight on lanes 0 and 1 (connectors 303 / 304, both conflicting with 298):
    a new car enters each of them every 1.5 s at 8 m/s. Returns the time the turner was cleared
    (None if never), the oncoming cars that stood at their line meanwhile, and any box overlaps."""
    cmap = get_town("town05")
    assert cmap.lane_movement[298] == int(RoadOption.LEFT) and list(cmap.predecessors(298)) == [6]
    fleet = VehicleFleet(cmap)
    assert fleet.conf.conflict[298, 303] or fleet.conf.conflict[303, 298]
    assert fleet.conf.conflict[298, 304] or fleet.conf.conflict[304, 298]
    _place(fleet, [6], [cmap.lane_length[6] - 4.0], [0.0])
    fleet.routes[0] = [6, 298]
    fleet._refill(0)
    for lane, conn in ((0, 303), (1, 304)):  # the stream is already there (straight goes before left)
        for s0 in np.arange(cmap.lane_length[lane] - 8.0, 3.0, -12.0):
            fleet.spawn(lane, float(s0), 8.0, path_lanes=[conn])
    green = np.zeros(len(cmap.approach_control), np.int64)
    granted, stood, overlaps = None, set(), 0
    for k in range(int(round(seconds / DT))):
        t = k * DT
        if k % 15 == 14:
            for lane, conn in ((0, 303), (1, 304)):
                on = fleet.lane == lane
                if not on.any() or (fleet.s[on] - fleet.length[on] / 2.0).min() > 8.0:  # its entry is free
                    fleet.spawn(lane, 3.0, 8.0, path_lanes=[conn])
        _step_fleet(fleet, t, green)
        if granted is None and fleet.grant[0] == 298:
            granted = t
        front = _front_gap_to_line(cmap, fleet)
        on_app = np.isin(fleet.lane, [0, 1])
        stood |= set(np.flatnonzero(on_app & (fleet.v < STOPPED) & (front < 3.0)).tolist())
        overlaps += int(np.triu(pairwise_overlap_matrix(fleet.boxes())).sum())
    return granted, stood, overlaps


def test_a_left_turner_facing_a_steady_oncoming_stream_is_not_starved():
    """After STARVATION_S at its line held only by cleared oncoming cars, the left turner reserves the
    junction: the oncoming cars arriving next stop at their line until it is cleared."""
    granted, stood, overlaps = _left_turn_against_a_stream(40.0)
    assert granted is not None and STARVATION_S <= granted < STARVATION_S + 10.0, granted
    assert stood, "no oncoming car stopped for the reservation"
    assert overlaps == 0


def test_without_the_reservation_the_left_turner_waits_for_ever(monkeypatch):
    """The same junction with the reservation off: the stream never leaves a gap (the test above is
    not passing for want of traffic)."""
    monkeypatch.setattr(vehicles, "STARVATION_S", math.inf)
    granted, _stood, _ = _left_turn_against_a_stream(40.0)
    assert granted is None


def _oncoming_grant_with_the_ego_on(ego_s: float | None, seconds: float = 3.0):
    """Town05: the ego stands on the left-turn connector 298 at ``ego_s`` (None: the ego is not
    there), a car waits at the line of lane 0 to go straight across it (connector 303) on green.
    Returns when the car was cleared (None if never) and its closest approach to the ego's body."""
    cmap = get_town("town05")
    fleet = VehicleFleet(cmap)
    assert fleet.conf.conflict[303, 298]
    _place(fleet, [0], [cmap.lane_length[0] - 4.0], [0.0])
    fleet.routes[0] = [0, 303]
    fleet._refill(0)
    green = np.zeros(len(cmap.approach_control), np.int64)
    kw = {}
    if ego_s is not None:
        p = EgoParams()
        xy, yaw = cmap.position(np.array([298]), np.array([ego_s]))
        body = np.array([[xy[0, 0], xy[0, 1], yaw[0], p.length, p.width]])
        kw = dict(obstacles=body, ob_lane=np.array([298]), ob_s=np.array([ego_s]), ob_v=np.zeros(1))
    granted = None
    for k in range(int(round(seconds / DT))):
        _step_fleet(fleet, k * DT, green, **kw)
        if granted is None and fleet.grant[0] == 303:
            granted = k * DT
    return granted


def test_the_ego_inside_a_junction_holds_off_conflicting_clearances():
    """The ego stands 4.8 m into its left turn: the oncoming car is not cleared across its path (it
    would drive up to the ego's body and both would wait for each other); once the ego's tail is past
    the conflict, it is; and with no ego there it goes at once (the car is not held for another reason)."""
    cmap = get_town("town05")
    clear = float(VehicleFleet(cmap).conf.clear_s[303, 298])
    tail = EgoParams().length / 2.0
    assert 4.8 - tail < clear < cmap.lane_length[298] - 1.0
    assert _oncoming_grant_with_the_ego_on(None) == 0.0
    assert _oncoming_grant_with_the_ego_on(4.8) is None
    assert _oncoming_grant_with_the_ego_on(clear + tail + 0.5) == 0.0


# --- 4. traffic safety over long runs -----------------------------------------------------------
@lru_cache(maxsize=None)
def _safety_run(town: str, seconds: float, seed: int, ego_off_road: bool):
    """A default World with the ego braking in place for ``seconds``; per-tick safety metrics.

    With ``ego_off_road`` the parked ego is first moved 55 m beyond the outermost lane: vehicles
    never change lanes, so a car parked on its route start blocks everyone queued behind it for
    good (``stopped_for`` then grows without bound), which would say nothing about gridlock of the
    traffic itself.
    """
    w = World(WorldConfig(town=town))
    w.reset(seed=seed)
    f = w.fleet
    if ego_off_road:
        x0, y0, _, _ = w.cmap.bounds  # 60 m beyond the outermost lane point
        w.ego.reset(x0 + 5.0, y0 + 5.0, 0.0, 0.0)
    overlaps = []  # (tick, i, j)
    max_stopped = 0.0
    max_jump = 0.0  # largest per-tick displacement beyond the distance driven (m)
    ego_hits = 0
    for k in range(int(round(seconds / DT))):
        xy0 = f.xy.copy()
        ev = w.step(0.0, 0.0, 1.0)
        ego_hits += sum(c.kind == "vehicle" for c in ev.collisions)
        max_stopped = max(max_stopped, float(f.stopped_for.max()))
        max_jump = max(max_jump, float((np.linalg.norm(f.xy - xy0, axis=1) - f.v * DT).max()))
        M = pairwise_overlap_matrix(f.boxes())
        overlaps.extend((k, int(i), int(j)) for i, j in np.argwhere(np.triu(M)))
    return dict(n=f.n, overlaps=overlaps, max_stopped=max_stopped, max_jump=max_jump, ego_hits=ego_hits)


TOWN05_10MIN = ("town05", 600.0, 0, True)


def test_town05_ten_minutes_no_vehicle_overlaps():
    r = _safety_run(*TOWN05_10MIN)
    assert r["n"] == 120
    assert not r["overlaps"], f"{len(r['overlaps'])} overlapping pair-ticks, first {r['overlaps'][:5]}"


def test_town05_ten_minutes_no_gridlock():
    r = _safety_run(*TOWN05_10MIN)
    assert r["max_stopped"] < 90.0


def test_town05_ten_minutes_no_sideways_jumps():
    """No vehicle moves further in a tick than it drives (a lane change onto a successor that starts
    beside the lane end would move it sideways onto its neighbour)."""
    r = _safety_run(*TOWN05_10MIN)
    assert r["max_jump"] < 0.5


@pytest.mark.parametrize("town", ["town01", "town04"])
def test_three_minutes_no_vehicle_overlaps(town):
    r = _safety_run(town, 180.0, 0, False)
    assert r["n"] > 20
    assert not r["overlaps"], f"{len(r['overlaps'])} overlapping pair-ticks, first {r['overlaps'][:5]}"
    assert r["ego_hits"] == 0  # nobody drives into the parked ego
    assert r["max_jump"] < 0.5


def test_a_dense_one_lane_roundabout_keeps_flowing():
    """gen:1000 has a one-lane roundabout in the middle of a 3x3 grid, where most routes meet. With 48
    vehicles for 5 minutes the ring must not lock: its entries yield to the ring, leave room for one
    more vehicle behind them, and exit room counts the ring's short lanes beyond the exit lane.
    Locked, nearly every vehicle stands still (5 % moving); flowing, over half of them move."""
    w = World(WorldConfig(town="gen:1000", vehicles=48))
    w.reset(seed=0)
    cm, f = w.cmap, w.fleet
    assert cm.approach_priority.sum() >= 3 and cm.approach_yield.sum() >= 3  # the ring's and the entries'
    x0, y0, _, _ = cm.bounds
    w.ego.reset(x0 + 5.0, y0 + 5.0, 0.0, 0.0)  # out of the way (see _safety_run)
    moving = []
    for _ in range(3000):
        w.step(0.0, 0.0, 1.0)
        moving.append(float((f.v > 0.5).mean()))
    assert np.mean(moving[-1000:]) > 0.4, np.mean(moving[-1000:])


@pytest.mark.parametrize("town", town_names())
def test_every_successor_starts_where_its_lane_ends(town):
    """The lane graph only continues a lane onto lanes starting at its end (no sideways links)."""
    cmap = get_town(town)
    links = sorted(_offset_links(cmap))
    assert not links, f"{len(links)} successor links start > {JUMP_M} m from their lane's end: {links[:6]}"
    # and every road lane continues somewhere (no dead ends on the built towns)
    assert (np.diff(cmap.succ_ptr) > 0).all()


# --- 5. determinism -----------------------------------------------------------------------------
def _run_world(seed: int, ticks: int = 300):
    w = World(WorldConfig(town="town05"))
    w.reset(seed=seed)
    for k in range(ticks):
        w.step(0.45, 0.15 * math.sin(0.05 * k), 0.0 if k < 200 else 0.6)
    return w.fleet.s.copy(), w.fleet.lane.copy(), w.crowd.xy.copy(), w.render_bev()


@pytest.fixture(scope="module")
def three_worlds():
    return _run_world(7), _run_world(7), _run_world(8)


def test_same_seed_same_world(three_worlds):
    a, b, _ = three_worlds
    for x, y, name in zip(a, b, ("fleet.s", "fleet.lane", "crowd.xy", "bev")):
        assert np.array_equal(x, y), name
    assert a[3].any()  # the BEV shows something


def test_different_seed_different_world(three_worlds):
    a, _, c = three_worlds
    assert not np.array_equal(a[0], c[0]) or not np.array_equal(a[1], c[1])
    assert not np.array_equal(a[2], c[2])
    assert not np.array_equal(a[3], c[3])


def test_the_fleet_sees_the_ego_on_its_connector_where_a_crossing_one_is_nearer():
    """Inside a junction the nearest lane centre to the ego can be a connector that crosses it; the
    fleet is told the connector the ego drives along (a heading-aware projection), so that it holds
    off the clearances across it."""
    w = World(WorldConfig(town="town05", vehicles=4, pedestrians=0))
    w.reset(seed=0)
    cm = w.cmap
    found = None
    for c in np.flatnonzero(cm.lane_junction >= 0):
        for s in np.arange(2.0, cm.lane_length[c] - 2.0, 1.0):
            xy, yaw = cm.position(np.array([c]), np.array([s]))
            free, aware = cm.project(xy), cm.project(xy, yaw)
            crosses = abs(math.remainder(float(free.heading[0]) - float(yaw[0]), 2 * math.pi)) > math.pi / 2
            if int(free.lane[0]) != c and crosses and int(aware.lane[0]) == c:
                found = (int(c), float(s), xy[0], float(yaw[0]))
                break
        if found:
            break
    assert found is not None, "town05 has no connector point whose nearest lane crosses it"
    c, s, xy, yaw = found
    w.ego.reset(float(xy[0]), float(xy[1]), yaw)
    w.step(0.0, 0.0, 1.0)
    lane, tail = w.fleet.others_inside
    assert lane.tolist() == [c]
    assert abs(tail[0] - (s - w.ego.params.length / 2.0)) < 0.5
