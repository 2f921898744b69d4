"""LB 1.0 scenarios (tt_envs.scenarios) on real worlds: each type fires at its trigger and produces
its conflict; the world / fleet / crowd hooks; safety next to background traffic; determinism.

The ego is driven by :class:`Teleport`: it is put on the route every tick (a speed profile with a
2.5 m/s² acceleration, lane speed limits, stops at red lights, and optionally at a vehicle ahead),
so the tests do not depend on any agent.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.constants import RoadOption
from tt_envs.geometry import boxes_overlap, pairwise_overlap_matrix, points_in_boxes
from tt_envs.route.planning import plan_route, random_route, route_keypoints
from tt_envs.scenarios import DONE, IDLE, RUNNING, ScenarioManager, make_scenario, scenario_feasible
from tt_envs.scenarios.base import ego_route_s
from tt_envs.scenarios.tools import eta
from tt_envs.scenarios.walker import avoid_distance
from tt_envs.traffic.signals import GREEN, RED, YELLOW
from tt_envs.world import World, WorldConfig

STRAIGHT, LEFT, RIGHT = int(RoadOption.STRAIGHT), int(RoadOption.LEFT), int(RoadOption.RIGHT)
SIGNAL, STOP = 1, 2


# --- helpers ------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def empty(empty_town05):
    return empty_town05


@pytest.fixture(scope="module")
def busy():
    """town05 with its default traffic (120 vehicles, 60 pedestrians)."""
    return World(WorldConfig(town="town05"))


def entry(typ: int, route, idx: int, **params) -> dict:
    """A scenario entry in routes_io's JSON format, triggered at dense index ``idx``."""
    return {
        "type": typ,
        "trigger": {"x": float(route.xy[idx, 0]), "y": float(route.xy[idx, 1]), "yaw": float(route.yaw[idx])},
        "route_index": int(idx),
        "params": params,
    }


def junction_route(cmap, control: int, movement: int, pick: int = 0, before: float = 70.0, after: float = 60.0):
    """Keypoints of a route 70 m up to a 4-arm junction, through one connector, 60 m on.

    Returns (keypoints, route, connector, first dense index on it, first index after it)."""
    found = []
    for c in np.flatnonzero(cmap.lane_junction >= 0):
        j = cmap.lane_junction[c]
        if (cmap.approach_junction == j).sum() < 4 or cmap.junction_control[j] != control:
            continue
        if cmap.lane_movement[c] != movement or len(cmap.predecessors(c)) != 1 or len(cmap.successors(c)) != 1:
            continue
        a, e = int(cmap.predecessors(c)[0]), int(cmap.successors(c)[0])
        if cmap.lane_length[a] >= before + 5 and cmap.lane_length[e] >= after + 5:
            found.append((int(c), a, e))
    c, a, e = found[pick % len(found)]
    p0, _ = cmap.position(np.array([a]), np.array([cmap.lane_length[a] - before]))
    p1, _ = cmap.position(np.array([e]), np.array([after]))
    kp = np.stack([p0[0], p1[0]])
    r = plan_route(cmap, kp)
    on = np.flatnonzero(r.lane == c)
    assert len(on)
    return kp, r, c, int(on[0]), int(on[-1]) + 1


def straight_route(cmap, length: float = 200.0, pick: int = 0):
    """Keypoints of a route starting 2 m into a long (≥ 80 m) rightmost road lane."""
    lanes = [int(k) for k in np.flatnonzero(~cmap.lane_is_connector) if cmap.lane_length[k] >= 80.0 and cmap.right_neighbor[k] < 0]
    lane = lanes[pick % len(lanes)]
    p0, _ = cmap.position(np.array([lane]), np.array([2.0]))
    acc = cmap.lane_length[lane] - 2.0
    while acc < length:
        lane = int(sorted(cmap.successors(lane), key=lambda q: (cmap.lane_movement[q] not in (STRAIGHT, 4), q))[0])
        acc += cmap.lane_length[lane]
    p1, _ = cmap.position(np.array([lane]), np.array([cmap.lane_length[lane] - (acc - length)]))
    kp = np.stack([p0[0], p1[0]])
    return kp, plan_route(cmap, kp)


class Teleport:
    """Drives the ego along ``world.route`` by putting it there every tick."""

    def __init__(self, world, cruise: float = 8.0, accel: float = 2.5, lights: bool = True, follow: bool = False, v0: float = 0.0):
        self.w, self.cruise, self.accel, self.lights, self.follow = world, cruise, accel, lights, follow
        self.s, self.v = 0.0, v0
        r, cm = world.route, world.cmap
        jl = cm.lane_junction[r.lane] >= 0
        self.entries = [i for i in range(1, len(r.lane)) if jl[i] and not jl[i - 1]]

    def _limit(self) -> float:
        w, r, cm = self.w, self.w.route, self.w.cmap
        v = min(self.v + self.accel * w.dt, self.cruise)
        k0 = int(np.searchsorted(r.s_along, self.s))
        for k in range(k0, min(k0 + 25, len(r.lane)), 2):  # lane limits ahead (turns)
            vl = cm.lane_speed[r.lane[k]]
            v = min(v, math.sqrt(vl * vl + 6.0 * max(r.s_along[k] - self.s - 2.5, 0.0)))
        stops = []
        if self.lights:
            st = w.signals.approach_states(w.time)
            for i in self.entries:
                line = r.s_along[i] - w.ego.params.length / 2.0 - 1.0
                if line < self.s - 0.5:
                    continue
                a = cm.lane_approach[r.lane[i]]
                if a >= 0 and cm.approach_control[a] == SIGNAL and st[a] in (RED, YELLOW):
                    stops.append(line)
                break
        if self.follow and w.fleet.n:  # stop 7 m behind a vehicle on the route ahead
            e = np.array([w.ego.x, w.ego.y])
            fwd = np.array([math.cos(w.ego.yaw), math.sin(w.ego.yaw)])
            rel = w.fleet.xy - e
            ahead = rel @ fwd
            side = np.abs(rel @ np.array([-fwd[1], fwd[0]]))
            near = (ahead > 0) & (side < 1.8)
            if near.any():
                stops.append(self.s + float(ahead[near].min()) - 7.0)
        for line in stops:
            d = line - self.s
            v = 0.0 if d <= 0.05 else min(v, math.sqrt(8.0 * d))
        return v

    def step(self, control=(0.0, 0.0, 0.0)):
        w, r = self.w, self.w.route
        self.v = self._limit()
        self.s = min(self.s + self.v * w.dt, float(r.s_along[-1]))
        k = min(int(np.searchsorted(r.s_along, self.s)), len(r.yaw) - 1)
        w.ego.reset(np.interp(self.s, r.s_along, r.xy[:, 0]), np.interp(self.s, r.s_along, r.xy[:, 1]), float(r.yaw[k]), self.v)
        return w.step(*control)


def ego_xy(w) -> np.ndarray:
    return np.array([w.ego.x, w.ego.y])


def ahead_of_ego(w, p) -> float:
    return float(np.dot(np.asarray(p) - ego_xy(w), [math.cos(w.ego.yaw), math.sin(w.ego.yaw)]))


def in_lane(w, p, lane: int) -> bool:
    pr = w.cmap.project(np.asarray(p, float)[None])
    return int(pr.lane[0]) == lane and float(pr.distance[0]) < w.cmap.lane_width[lane] / 2.0


# --- 1: control loss ----------------------------------------------------------------------------
def test_control_loss_perturbs_ten_ticks_at_three_points(empty):
    w = empty
    kp, r = straight_route(w.cmap, 220.0)
    w.reset(0, route_keypoints=kp, scenarios=[entry(1, r, 20, noise_at_m=[14.0, 48.0, 74.0], steer_std=0.01, steps=10)])
    sc = w.scenario_manager.scenarios[0]
    assert sc.state == IDLE
    d = Teleport(w, cruise=7.0, v0=7.0)
    agent = (0.5, 0.1, 0.0)
    changed = []  # (tick, route distance past the trigger)
    for k in range(200):
        d.step(agent)
        if k == 0:
            assert sc.state == IDLE
        if not np.allclose(w.control, agent, atol=0.0):
            changed.append((k, d.s - r.s_along[20]))
            assert w.scenario_manager.agent_control == agent
            assert w.control[2] == 0.0  # brake untouched
            assert w.control[0] > agent[0]  # throttle bump
        assert not np.allclose(w.control, agent) or w.control[1] == agent[1]
    assert sc.state == DONE
    ticks = [k for k, _ in changed]
    assert len(ticks) == 30
    runs = np.split(np.array(ticks), np.flatnonzero(np.diff(ticks) > 1) + 1)
    assert [len(x) for x in runs] == [10, 10, 10]
    starts = [changed[ticks.index(int(x[0]))][1] for x in runs]
    assert np.allclose(starts, [14.0, 48.0, 74.0], atol=1.5), starts


# --- 2: leading vehicle brakes ------------------------------------------------------------------
def test_leading_vehicle_brakes_to_a_stop_ahead_of_the_ego(empty):
    w = empty
    kp, r = straight_route(w.cmap, 200.0, pick=3)
    w.reset(1, route_keypoints=kp, scenarios=[entry(2, r, 15, vehicle_distance_m=25.0)])
    sc = w.scenario_manager.scenarios[0]
    d = Teleport(w, cruise=7.0, v0=7.0, follow=True)
    speeds, gaps = [], []
    for _ in range(300):
        ev = d.step()
        assert not ev.collisions
        if sc.vehicles:
            i = sc.vehicles[0]
            if not speeds:  # spawn: ~25 m ahead on the ego's lane
                assert sc.state == RUNNING
                assert 22.0 < np.linalg.norm(w.fleet.xy[i] - ego_xy(w)) < 30.0
                assert w.fleet.lane[i] == r.lane[np.argmin(np.linalg.norm(r.xy - w.fleet.xy[i], axis=1))]
            speeds.append(float(w.fleet.v[i]))
            gaps.append(ahead_of_ego(w, w.fleet.xy[i]))
        if sc.state == DONE:
            break
    assert sc.state == DONE and sc.reason == "done"
    v = np.array(speeds)
    assert v[: int(1.0 / w.dt)].min() > 4.0  # it drives first
    stop = int(np.argmax(v < 0.1))
    assert v[stop] < 0.1 and stop > 10  # then brakes to a stop
    assert np.diff(v[:stop + 1]).min() >= -5.0 * w.dt - 1e-9  # at the scenario's 5 m/s²
    assert min(gaps[: stop + 1]) > 5.0  # in front of the ego all along
    assert w.fleet.speed_override[sc.vehicles[0]] != w.fleet.speed_override[sc.vehicles[0]]  # released (NaN)


# --- 3: pedestrian crossing from occlusion ------------------------------------------------------
def test_occluded_pedestrian_hidden_then_enters_the_ego_lane(empty):
    w = empty
    kp, r = straight_route(w.cmap, 200.0, pick=7)
    w.reset(2, route_keypoints=kp, scenarios=[entry(3, r, 20, pedestrian_distance_m=12.0, trigger_distance_m=12.0, speed_ms=3.0)])
    sc = w.scenario_manager.scenarios[0]
    props = w.scenario_props()
    assert props.shape == (1, 5) and np.allclose(props[0, 3:], (4.0, 2.0))
    i = sc.pedestrians[0]
    ego_lane = int(r.lane[sc.cross_index])
    d = Teleport(w, cruise=7.0, v0=7.0)
    hidden, entered = [], None
    for k in range(200):
        d.step()
        p = w.crowd.xy[i].copy()
        if sc.state == IDLE or sc.phase == "wait":
            assert w.crowd.speed[i] == 0.0
            seg = ego_xy(w) + np.linspace(0.0, 1.0, 60)[:, None] * (p - ego_xy(w))
            hidden.append(bool(points_in_boxes(seg, props).any()))  # the prop is between them
        elif entered is None and in_lane(w, p, ego_lane):
            entered = ahead_of_ego(w, p)
        if sc.state == DONE:
            break
    assert len(hidden) > 5 and all(hidden)
    assert sc.info["start_ego_distance"] <= 12.0 + 1e-6
    assert entered is not None and entered > 4.0  # steps into the ego's lane ahead of the ego
    assert sc.state == DONE and sc.reason == "crossed"
    assert np.isclose(np.linalg.norm(w.crowd.velocity[i]), w.crowd.base_speed[i])  # walks on


@pytest.mark.parametrize("cruise,sets_off", [(7.0, False), (3.0, True)])
def test_a_walker_held_by_background_traffic_sets_off_only_at_a_stopping_distance(empty, monkeypatch, cruise, sets_off):
    """Background traffic holds the walker until the ego is 8 m from the crossing. At 7 m/s that is
    inside the ego's stopping distance (11.9 m): it no longer sets off (its late start was a
    collision no driver could avoid) and gives up once the ego passes; at 3 m/s (5.9 m) it goes."""
    from tt_envs.scenarios.walker import CrossingWalkerScenario

    w = empty
    kp, r = straight_route(w.cmap, 200.0, pick=7)
    w.reset(2, route_keypoints=kp, scenarios=[entry(3, r, 20, pedestrian_distance_m=20.0, trigger_distance_m=20.0, speed_ms=3.0)])
    sc = w.scenario_manager.scenarios[0]
    i = sc.pedestrians[0]
    monkeypatch.setattr(CrossingWalkerScenario, "_background_clear", lambda self, world, p0, p1: self.cross_s - ego_route_s(world) < 8.0)
    d = Teleport(w, cruise=cruise, v0=cruise)
    started = None
    for _ in range(400):
        d.step()
        if started is None and w.crowd.jaywalking[i]:
            started = (float(sc.cross_s - ego_route_s(w)), float(w.ego.speed))
        if sc.state == DONE:
            break
    assert sc.info.get("blocked_ticks", 0) > 0  # it was held
    if sets_off:
        assert started is not None and started[0] >= avoid_distance(started[1], w.ego.params.length / 2.0) - 1.0, started
        assert sc.reason == "crossed"
    else:
        assert started is None and sc.state == DONE and sc.reason == "background traffic on the crossing"


def test_props_are_layout_obstacles(empty):
    w = empty
    kp, r = straight_route(w.cmap, 200.0, pick=7)
    w.reset(2, route_keypoints=kp, scenarios=[entry(3, r, 20)])
    box = w.scenario_props()[0]
    w.ego.reset(box[0], box[1], box[2], 0.0)
    ev = w.step(0.0, 0.0, 1.0)
    hits = [c for c in ev.collisions if c.kind == "layout"]
    assert [c.actor_id for c in hits] == [len(w.cmap.static_boxes)]


# --- 4: obstacle after a turn -------------------------------------------------------------------
@pytest.mark.parametrize("movement,actor", [(RIGHT, "pedestrian"), (LEFT, "cyclist")])
def test_turn_obstacle_crosses_past_the_exit_after_the_turn(empty, movement, actor):
    w = empty
    kp, r, conn, i0, i1 = junction_route(w.cmap, SIGNAL, movement, pick=1)
    w.reset(3, route_keypoints=kp, scenarios=[entry(4, r, i1 + 2, junction_exit_index=i1, obstacle_distance_m=9.0, actor=actor)])
    sc = w.scenario_manager.scenarios[0]
    i = sc.pedestrians[0]
    assert r.s_along[sc.cross_index] - r.s_along[i1] >= 8.0  # ≥ 8 m past the exit
    ego_lane = int(r.lane[sc.cross_index])
    d = Teleport(w)
    start_index, entered = None, None
    for _ in range(400):
        d.step()
        if start_index is None and w.crowd.jaywalking[i]:
            start_index = w.route_index
            assert sc.state == RUNNING
            # set off while an attentive driver could still stop (1 m: one tick of travel and of
            # acceleration since the check); the ETA rule alone set the cyclist off ~5 m ahead
            v = w.ego.speed
            gap = float(r.s_along[sc.cross_index]) - ego_route_s(w)
            assert gap >= avoid_distance(v, w.ego.params.length / 2.0) - 1.0, (gap, v)
        if start_index is not None and entered is None and in_lane(w, w.crowd.xy[i], ego_lane):
            entered = ahead_of_ego(w, w.crowd.xy[i])
        if sc.state == DONE:
            break
    assert start_index is not None and start_index >= i1  # only once the ego has turned
    assert entered is not None and entered > 0.0  # in the ego's lane ahead of the ego
    if actor == "cyclist":
        assert np.allclose(sorted(w.crowd.boxes()[i, 3:]), (0.7, 1.8))


# --- 7, 8, 9, 10: junction scenarios ------------------------------------------------------------
def _run_junction(w, typ, control, movement, pick, seed, ticks=500, **params):
    kp, r, conn, i0, i1 = junction_route(w.cmap, control, movement, pick=pick)
    w.reset(seed, route_keypoints=kp, scenarios=[entry(typ, r, i0 - 10, **params)])
    sc = w.scenario_manager.scenarios[0]
    d = Teleport(w, lights=control == SIGNAL)
    log = []  # per tick: (time, ego at/after its connector, approach states, [(lane, s, v) per actor])
    for _ in range(ticks):
        d.step()
        st = w.signals.approach_states(w.time)
        log.append((w.time, w.route_index >= i0, st.copy(), [(int(w.fleet.lane[a]), float(w.fleet.s[a]), float(w.fleet.v[a])) for a in sc.vehicles]))
        if sc.state == DONE and w.route_index > i1:
            break
    return r, conn, i0, sc, log


@pytest.mark.parametrize("pick", [0, 3])
def test_red_light_runner_enters_on_red_and_meets_the_ego(empty, pick):
    w = empty
    r, conn, i0, sc, log = _run_junction(w, 7, SIGNAL, STRAIGHT, pick, seed=pick)
    assert sc.state == DONE and len(sc.actors) == 1, sc.reason
    a, plan = sc.actors[0]
    assert w.fleet.conf.conflict[conn, plan.connector]
    ego_app = w.cmap.lane_approach[conn]
    enter = next(k for k, (_t, _e, _st, act) in enumerate(log) if act and act[0][0] == plan.connector)
    t, _, st, _ = log[enter]
    assert st[plan.approach] == RED  # enters its connector on red
    assert st[ego_app] in (GREEN, YELLOW)
    ego_in = next(tt for tt, e, _s, _a in log if e)
    assert abs(t - ego_in) < 2.0  # together with the ego
    assert not w.fleet.ignore_signals[a]  # ordinary traffic again afterwards


def test_unprotected_left_turn_oncoming_on_a_conflicting_connector(empty):
    w = empty
    for pick in (0, 3):
        r, conn, i0, sc, log = _run_junction(w, 8, SIGNAL, LEFT, pick, seed=pick)
        assert sc.state == DONE and sc.actors, sc.reason
        _a, plan = sc.actors[0]
        assert w.cmap.approach_direction[plan.approach] @ w.cmap.approach_direction[w.cmap.lane_approach[conn]] < -0.7
        k = next(k for k, (_t, e, _s, _a) in enumerate(log) if e)  # the ego reaches the junction
        lane = log[k][3][0][0]
        assert lane == plan.connector and w.fleet.conf.conflict[conn, lane], (pick, lane, plan.connector)
        assert log[k][2][plan.approach] != RED  # the oncoming car has right of way, not a red light


def test_right_turn_crossing_traffic_with_priority(empty):
    w = empty
    r, conn, i0, sc, log = _run_junction(w, 9, SIGNAL, RIGHT, 0, seed=5)
    assert sc.state == DONE and sc.actors, sc.reason
    a, plan = sc.actors[0]
    cm = w.cmap
    assert abs(cm.approach_direction[plan.approach] @ cm.approach_direction[cm.lane_approach[conn]]) < 0.5
    assert plan.lanes[2] == int(cm.successors(conn)[0])  # goes into the lane the ego turns into
    k = next(k for k, (_t, e, _s, _a) in enumerate(log) if e)
    lane, s, v = log[k][3][0]
    on_or_near = lane == plan.connector or (lane == plan.lanes[0] and cm.lane_length[lane] - s < 15.0)
    assert on_or_near and v > 3.0  # coming through as the ego turns: the ego must give way


def test_unsignalized_crossing_vehicles_arrive_with_the_ego(empty):
    w = empty
    kp, r, conn, i0, i1 = junction_route(w.cmap, STOP, STRAIGHT)
    r, conn, i0, sc, log = _run_junction(w, 10, STOP, STRAIGHT, 0, seed=6)
    assert sc.state == DONE and len(sc.actors) == 2, sc.reason
    cm = w.cmap
    assert len({p.approach for _a, p in sc.actors}) == 2
    ego_t = next(t for t, e, _s, _a in log if e)
    for n, (_a, plan) in enumerate(sc.actors):
        assert abs(cm.approach_direction[plan.approach] @ cm.approach_direction[cm.lane_approach[conn]]) < 0.5
        # near its stop line (≤ 8 m) within 3 s of the ego reaching its own
        at_line = [t for t, _e, _s, act in log if len(act) > n and act[n][0] == plan.lanes[0] and cm.lane_length[act[n][0]] - act[n][1] < 8.0]
        assert at_line and min(abs(t - ego_t) for t in at_line) < 3.0


def test_junction_scenarios_need_a_suitable_approach(empty):
    cm = empty.cmap
    kp, r, conn, i0, i1 = junction_route(cm, SIGNAL, LEFT)
    assert scenario_feasible(cm, r, entry(8, r, i0 - 10)) == (True, "")
    # a T junction seen from its stem has no oncoming approach
    for c in np.flatnonzero(cm.lane_junction >= 0):
        j = cm.lane_junction[c]
        if (cm.approach_junction == j).sum() == 3 and cm.lane_movement[c] == LEFT:
            a = cm.lane_approach[c]
            opp = [b for b in np.flatnonzero(cm.approach_junction == j) if cm.approach_direction[b] @ cm.approach_direction[a] < -0.7]
            if not opp and cm.lane_length[cm.predecessors(c)[0]] > 40:
                p0, _ = cm.position(np.array([cm.predecessors(c)[0]]), np.array([5.0]))
                p1, _ = cm.position(np.array([cm.successors(c)[0]]), np.array([20.0]))
                rt = plan_route(cm, np.stack([p0[0], p1[0]]))
                k = int(np.flatnonzero(rt.lane == c)[0])
                ok, why = scenario_feasible(cm, rt, entry(8, rt, k - 10))
                assert not ok and "approach" in why
                return
    pytest.skip("no T junction")


# --- hooks --------------------------------------------------------------------------------------
def test_fleet_spawn_validates_and_overrides(empty):
    w = empty
    kp, r, conn, i0, i1 = junction_route(w.cmap, SIGNAL, STRAIGHT)
    w.reset(0, route_keypoints=kp)
    f, cm = w.fleet, w.cmap
    app = int(cm.predecessors(conn)[0])
    with pytest.raises(ValueError):
        f.spawn(app, 10.0, 5.0, [int(cm.successors(conn)[0])])  # not a successor of app
    with pytest.raises(ValueError):
        f.spawn(cm.num_lanes, 0.0, 0.0)
    i = f.spawn(app, 10.0, 8.0, [conn, int(cm.successors(conn)[0])], speed_override=8.0)
    assert i == f.n - 1 == 0 and list(f.path[i, :3]) == [app, conn, cm.successors(conn)[0]]
    assert all(len(getattr(f, k)) == f.n for k in ("lane", "s", "v", "length", "grant", "ignore_signals", "speed_override"))
    f.set_speed_override(i, 0.0, 4.0)
    v = [f.v[i]]
    for k in range(40):
        f.step(0.1, k * 0.1, np.zeros(len(cm.approach_control), np.int8), np.zeros((0, 5)), np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros((0, 5)))
        v.append(f.v[i])
    assert v[-1] == 0.0 and np.diff(v).min() >= -0.4 - 1e-9  # forced stop at ≤ 4 m/s²
    f.clear_overrides(i)
    assert np.isnan(f.speed_override[i])


def test_fleet_ignore_signals_crosses_a_red_line(empty):
    w = empty
    kp, r, conn, i0, i1 = junction_route(w.cmap, SIGNAL, STRAIGHT)
    w.reset(0, route_keypoints=kp)
    f, cm = w.fleet, w.cmap
    app = int(cm.predecessors(conn)[0])
    red = np.full(len(cm.approach_control), RED, np.int8)
    L = float(cm.lane_length[app])
    i = f.spawn(app, L - 25.0, 8.0, [conn], ignore_signals=False)
    j = f.spawn(int(cm.right_neighbor[app]) if cm.right_neighbor[app] >= 0 else int(cm.left_neighbor[app]), L - 25.0, 8.0, [], ignore_signals=True)
    for k in range(150):
        f.step(0.1, k * 0.1, red, np.zeros((0, 5)), np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros((0, 5)))
    assert f.lane[i] == app and f.v[i] < 0.1  # waits at the red light
    assert cm.lane_junction[f.lane[j]] >= 0 or f.prev_lane[j] >= 0  # went through


def test_crowd_add_and_cross(empty):
    w = empty
    kp, r = straight_route(w.cmap, 200.0)
    w.reset(0, route_keypoints=kp)
    crowd = w.crowd
    e = int(np.flatnonzero(crowd.opposite_edge >= 0)[0])
    n0 = crowd.n
    i = crowd.add(e, 1, crowd.edge_length[e] / 2.0)
    assert crowd.n == n0 + 1 and crowd.speed[i] == 0.0 and not crowd.on_road_mask()[i]
    xy0 = crowd.xy[i].copy()
    crowd.step(0.1)
    assert np.array_equal(crowd.xy[i], xy0)  # stands
    crowd.cross(i, crowd.opposite_edge[e], 3.0)
    assert crowd.on_road_mask()[i] and np.isclose(np.linalg.norm(crowd.velocity[i]), 3.0)
    for _ in range(200):
        crowd.step(0.1)
    assert not crowd.jaywalking[i] and crowd.edge[i] == crowd.opposite_edge[e]


def test_entries_are_validated(empty):
    w = empty
    kp, r = straight_route(w.cmap, 200.0)
    for bad in (
        {"type": 5, "trigger": {"x": 0, "y": 0}, "route_index": 0},
        {"type": 1, "trigger": {"x": 0}, "route_index": 0},
        {"type": 1, "trigger": {"x": 0, "y": 0}, "route_index": -1},
        {"type": 1, "trigger": {"x": 0, "y": 0}, "route_index": 0, "extra": 1},
        {"type": 2, "trigger": {"x": 0, "y": 0}, "route_index": 0, "params": {"vehicle_distance_m": "far"}},
    ):
        with pytest.raises(ValueError):
            make_scenario(bad)
    far = entry(1, r, 20)
    far["trigger"]["x"] += 500.0
    far["trigger"]["y"] += 500.0
    far["route_index"] = 10_000
    with pytest.raises(ValueError, match="from the route"):
        w.reset(0, route_keypoints=kp, scenarios=[far])


def test_trigger_fires_by_distance_or_route_index(empty):
    w = empty
    kp, r = straight_route(w.cmap, 200.0)
    w.reset(0, route_keypoints=kp, scenarios=[entry(1, r, 30), entry(1, r, 60)])
    a, b = w.scenario_manager.scenarios
    x, y = r.xy[30]
    w.ego.reset(x - 1.0 * math.cos(r.yaw[30]), y - 1.0 * math.sin(r.yaw[30]), float(r.yaw[30]), 0.0)
    w.step(0.0, 0.0, 1.0)
    assert a.state == RUNNING and b.state == IDLE  # 1 m before the trigger point
    w.route_index = 61
    w.step(0.0, 0.0, 1.0)
    assert b.state == RUNNING
    assert eta(10.0, 10.0, 10.0) == pytest.approx(1.0) and eta(4.0, 0.0, 10.0, accel=2.0) == pytest.approx(2.0)


# --- traffic, determinism -----------------------------------------------------------------------
def _placed_entries(cmap, route) -> list[dict]:
    """One junction scenario per crossing of the route, types 2/3/1 on the stretches between."""
    out, lane, s = [], route.lane, route.s_along
    jid = cmap.lane_junction[lane]
    last = 15.0
    i, straight_types, n_straight = 1, [2, 3, 1], 0
    while i < len(lane):
        if jid[i] >= 0 and jid[i - 1] < 0:
            j, mv = int(jid[i]), int(cmap.lane_movement[lane[i]])
            k = int(np.searchsorted(s, s[i] - 10.0))
            typ = 10 if cmap.junction_control[j] != SIGNAL else {LEFT: 8, RIGHT: 9}.get(mv, 7)
            if s[k] - last > 30.0:
                out.append(entry(typ, route, k))
            while i < len(lane) and jid[i] >= 0:
                i += 1
            if mv in (LEFT, RIGHT) and i + 3 < len(lane) and s[-1] - s[i] > 30.0:
                out.append(entry(4, route, i + 2, junction_exit_index=i))
            last = s[min(i, len(s) - 1)]
            continue
        if jid[i] < 0 and s[i] - last > 60.0 and not (jid[i : i + 45] >= 0).any() and i + 45 < len(lane):
            out.append(entry(straight_types[n_straight % 3], route, i))
            n_straight += 1
            last = s[i]
        i += 1
    return out


def test_scenario_actors_never_overlap_background_traffic(busy):
    w = busy
    kp = route_keypoints(random_route(w.cmap, np.random.default_rng(11), 800.0, 1000.0))
    r = plan_route(w.cmap, kp)
    ents = _placed_entries(w.cmap, r)
    assert {e["type"] for e in ents} >= {2, 3, 7}
    w.reset(11, route_keypoints=kp, scenarios=ents)
    sm = w.scenario_manager
    n0 = w.fleet.n
    d = Teleport(w, cruise=7.0)
    for _ in range(2200):
        d.step()
        f = w.fleet
        if f.n > n0:
            M = pairwise_overlap_matrix(f.boxes())
            assert not M[n0:].any(), "a scenario vehicle overlaps another vehicle"
        for sc in sm.scenarios:
            for i in sc.pedestrians:
                assert not boxes_overlap(w.crowd.boxes()[i], f.boxes()).any(), "a scenario walker overlaps a vehicle"
        if d.s >= r.s_along[-1] - 1.0:
            break
    states = [sc.state for sc in sm.scenarios]
    assert states.count(IDLE) == 0
    assert sum(len(sc.vehicles) for sc in sm.scenarios) >= 3


def test_same_seed_same_scenario_episode(busy):
    w = busy
    kp, r, conn, i0, i1 = junction_route(w.cmap, SIGNAL, STRAIGHT, pick=3)
    ents = [entry(2, r, 5, vehicle_distance_m=22.0), entry(1, r, 10), entry(7, r, i0 - 10), entry(4, r, i1 + 2)]

    def run(seed):
        w.reset(seed, route_keypoints=kp, scenarios=ents)
        d = Teleport(w, cruise=7.0)
        out = []
        for k in range(250):
            ev = d.step((0.4, 0.0, 0.0))
            out.append((w.fleet.boxes().copy(), w.crowd.boxes().copy(), w.control.copy(), ev.as_dict()))
        return out, w.scenario_manager.summary()

    a, sa = run(4)
    b, sb = run(4)
    assert sa == sb
    for (fa, pa, ca, ea), (fb, pb, cb, eb) in zip(a, b):
        assert np.array_equal(fa, fb) and np.array_equal(pa, pb) and np.array_equal(ca, cb) and ea == eb


def test_untriggered_scenarios_change_nothing(busy):
    """Hooks are transparent: a scenario whose trigger is never reached leaves the episode as is."""
    w = busy
    kp, r = straight_route(w.cmap, 300.0)

    def run(scenarios):
        w.reset(9, route_keypoints=kp, scenarios=scenarios)
        for k in range(150):
            w.step(0.3, 0.0, 0.0)
        return w.fleet.boxes().copy(), w.crowd.boxes().copy(), (w.ego.x, w.ego.y, w.ego.yaw)

    base = run(None)
    assert isinstance(w.scenario_manager, type(None))
    late = run([entry(1, r, len(r.xy) - 1)])
    assert isinstance(w.scenario_manager, ScenarioManager)
    for x, y in zip(base, late):
        assert np.array_equal(np.asarray(x), np.asarray(y))
