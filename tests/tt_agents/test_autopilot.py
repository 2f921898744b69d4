"""The autopilot: route following, signals, stop signs, obstacles, deadlocks."""

from __future__ import annotations

import math

import numpy as np
import pytest

import tt_envs  # noqa: F401  (registers the envs)
from tt_agents import load_agent
from tt_agents.autopilot import Autopilot
from tt_envs.geometry import world_to_ego
from tt_envs.route.planning import random_route, route_keypoints
from tt_envs.towns import get_town
from tt_envs.traffic.signals import GREEN, RED, YELLOW
from tt_envs.world import World, WorldConfig
from tt_leaderboard.sensor_interface import global_plans


# --- the autopilot --------------------------------------------------------------------------------
def _drive(world, agent, seconds, stop_when_done=True):
    events = []
    for _ in range(int(seconds / world.dt)):
        c = agent({}, world.time)
        ev = world.step(c.throttle, c.steer, c.brake)
        events.append(ev)
        if stop_when_done and ev.route_completed:
            break
    return events


def test_autopilot_drives_a_short_route_in_town01():
    cmap = get_town("town01")
    route = random_route(cmap, np.random.default_rng(3), 280.0, 320.0)
    w = World(WorldConfig(town="town01", vehicles=8, pedestrians=8))
    w.reset(0, route_keypoints(route))
    agent = load_agent("autopilot")
    agent.set_world(w)
    agent.set_global_plan(*global_plans(w))
    events = _drive(w, agent, w.timeout_s)
    assert events[-1].route_completed, f"RC {events[-1].route_progress_m / events[-1].route_length_m:.1%}"
    assert not any(ev.collisions for ev in events)
    assert not any(ev.red_lights for ev in events)
    assert max(ev.lane_distance for ev in events) < 1.75 + 1.3  # never outside its lanes


def _signal_world():
    """A world without traffic on a route through a signalized approach (stop line 40+ m ahead)."""
    w = World(WorldConfig(town="town05", vehicles=0, pedestrians=0, route_length=(150.0, 300.0)))
    for seed in range(40):
        w.reset(seed)
        probe = Autopilot(None)
        probe.set_world(w)
        probe.run_step({}, 0.0)
        sig = [(s, a) for s, a, ctrl in probe._stops if ctrl == 1 and 40.0 < s < w.route.length - 40.0]
        if sig:
            return w, seed, sig[0]
    raise AssertionError("no route through a signalized junction found")


def _forced_light_run(state: int, agent_config: dict | None = None):
    """The autopilot on :func:`_signal_world` with that route's light held at ``forced["state"]``.

    Returns ``(world, agent, s_line, forced, front_past_line)``: set ``forced["state"]`` to switch the
    light; ``front_past_line()`` is the ego's front bumper ahead of the stop line (m, negative before it).
    """
    w, seed, (s_line, a) = _signal_world()
    orig = w.signals.approach_states
    forced = {"state": state}

    def states(t):
        st = orig(t).copy()
        st[a] = forced["state"]
        return st

    w.signals.approach_states = states  # both the world's red-light check and the agent see it
    w.reset(seed)
    agent = load_agent("autopilot", agent_config)
    agent.set_world(w)
    agent.set_global_plan(*global_plans(w))
    line0, direction = w.cmap.approach_stop_line[a, 0], w.cmap.approach_direction[a]

    def front_past_line() -> float:
        e = w.ego
        front = np.array([e.x, e.y]) + np.array([math.cos(e.yaw), math.sin(e.yaw)]) * e.params.length / 2.0
        return float((front - line0) @ direction)

    return w, agent, s_line, forced, front_past_line


def test_autopilot_stops_at_red_and_goes_on_green():
    w, agent, s_line, forced, front_past_line = _forced_light_run(RED)
    events = _drive(w, agent, 40.0)
    assert not any(ev.red_lights for ev in events)
    assert w.ego.speed < 0.1, "waits at the red light"
    assert -4.0 < front_past_line() < 0.0, f"front bumper {front_past_line():.2f} m from the stop line"
    assert agent.debug["reason"] == "red_light"
    forced["state"] = GREEN
    events = _drive(w, agent, 20.0)
    assert not any(ev.red_lights for ev in events)
    assert w.route.s_along[w.route_index] > s_line + 10.0, "drives on at green"


@pytest.mark.parametrize("past_m, waits", [(1.0, True), (5.0, False)])
def test_autopilot_past_the_line_at_red_stops_until_its_rear_is_past(past_m, waits):
    """CARLA's red-light rule tracks the rear point: with the front past the line and the rear before it
    (a DAgger clone's late stop, a queue across the line) the expert stops; with the rear past, it goes."""
    w, agent, s_line, forced, front_past_line = _forced_light_run(GREEN, {"max_speed": 3.0})
    length = w.ego.params.length
    for _ in range(int(60.0 / w.dt)):
        if front_past_line() >= past_m:
            break
        c = agent({}, w.time)
        w.step(c.throttle, c.steer, c.brake)
    assert past_m <= front_past_line() < past_m + 0.5
    forced["state"] = RED
    events = _drive(w, agent, 8.0)
    assert not any(ev.red_lights for ev in events)
    if waits:
        assert w.ego.speed < 0.1 and agent.debug["reason"] == "red_light"
        assert front_past_line() < length - 0.5, "the rear stays before the line"
        forced["state"] = GREEN
        events = _drive(w, agent, 10.0)
        assert not any(ev.red_lights for ev in events)
    assert w.route.s_along[w.route_index] > s_line + 10.0, "drives on (at green, or at once when committed)"


def test_autopilot_drops_a_yellow_go_it_did_not_drive():
    """The expert decided "go" on a yellow with its front just past the line, but the DAgger student at
    the wheel braked to a stop with the rear still before the line: at red its label is a stop, not
    "drive through the red" on a stale decision."""
    w, agent, s_line, forced, front_past_line = _forced_light_run(GREEN, {"max_speed": 3.0})
    w.signals.time_to_change = lambda t: np.full(len(w.cmap.approach_control), 10.0)  # a long yellow: go
    for _ in range(int(60.0 / w.dt)):
        if front_past_line() >= 0.1:
            break
        c = agent({}, w.time)
        w.step(c.throttle, c.steer, c.brake)
    forced["state"] = YELLOW
    c = agent({}, w.time)
    assert c.brake == 0.0 and agent.debug["reason"] != "yellow_light", "goes on at a yellow it cannot stop for"
    for _ in range(int(3.0 / w.dt)):  # the student brakes; the expert only labels
        agent({}, w.time)
        w.step(0.0, 0.0, 1.0)
    assert w.ego.speed < 0.1 and 0.3 < front_past_line() < w.ego.params.length - 1.0
    forced["state"] = RED
    c = agent({}, w.time)
    assert agent.debug["reason"] == "red_light" and c.throttle == 0.0 and c.brake > 0.0


def _next_lane_lead(w) -> tuple[int, float] | None:
    """A vehicle 5-10 m ahead in a lane beside the ego's, going its way: (fleet index, its ego-frame
    lateral offset), else None."""
    rel = world_to_ego(w.fleet.xy, (w.ego.x, w.ego.y), w.ego.yaw)
    same = np.cos(w.fleet.yaw - w.ego.yaw) > 0.99
    lane = float(w.cmap.lane_width[0])
    k = np.nonzero(same & (rel[:, 0] > 5.0) & (rel[:, 0] < 10.0) & (np.abs(np.abs(rel[:, 1]) - lane) < 0.3))[0]
    return (int(k[0]), float(rel[k[0], 1])) if len(k) else None


@pytest.mark.parametrize("off_route_m", [1.0, 1000.0])
def test_autopilot_off_its_route_brakes_for_the_car_ahead_in_its_own_lane(off_route_m):
    """A DAgger student may leave the expert's route (stay in the wrong lane of a multi-lane road): the
    expert's actor corridor then starts at the ego, so a car standing 5 m ahead in the ego's own lane is
    its obstacle. With the shift off (off_route_m 1000) the corridor is the route's and that car is ignored."""
    w = World(WorldConfig(town="town04", vehicles=150, pedestrians=0, route_length=(600.0, 800.0)))
    w.reset(0)  # a car in the next lane 5 m ahead after ~45 s
    agent = load_agent("autopilot", {"off_route_m": off_route_m})
    agent.set_world(w)
    agent.set_global_plan(*global_plans(w))
    for _ in range(1000):
        c = agent({}, w.time)
        found = _next_lane_lead(w) if w.ego.speed > 2.0 else None
        if found is not None:
            break
        w.step(c.throttle, c.steer, c.brake)
    assert found is not None, "no vehicle met in the next lane"
    k, lat = found
    e = w.ego
    right = np.array([-math.sin(e.yaw), math.cos(e.yaw)])  # the ego frame's +y
    e.x, e.y = (np.array([e.x, e.y]) + right * lat).tolist()  # now straight behind it, a lane off the route
    w.fleet.v[k] = 0.0  # and it stands (as a queue does)
    c = agent({}, w.time)
    for bad in (0.0, -1.0, float("nan"), "far"):
        with pytest.raises(ValueError, match="off_route_m"):
            load_agent("autopilot", {"off_route_m": bad})
    if off_route_m < 10.0:
        assert agent.debug["reason"] == "obstacle_vehicle" and agent.debug["actor"] == k and c.brake > 0.0
    else:
        assert agent.debug["actor"] != k


def _standing_release(agent, lat_m: float, lon_m: float = 6.0, speed: float = 0.0, stopped_s: float = 10.0):
    """Call the autopilot's deadlock breaker on a straight 40 m path along +x from the ego with one
    vehicle (id 7, 4.5 x 1.8 m, facing the ego) ``lon_m`` ahead and ``lat_m`` beside the path."""
    P = np.column_stack([np.arange(-5.0, 40.0), np.zeros(45)])
    S = P[:, 0].copy()
    xy = np.array([[lon_m, lat_m]])
    agent._stopped_time = stopped_s
    out: list = []
    ob = agent._release_standing(np.array([True]), np.array([7]), xy, np.array([math.pi]), np.array([4.5]),
                                 np.array([1.8]), np.array([speed]), P, np.zeros(45), S, np.array([lon_m + 2.25]), out)
    return bool(ob[0]), out


def test_autopilot_deadlock_breaker_creeps_past_a_standing_vehicle_its_footprint_clears():
    """A left turn stuck in the box facing an oncoming car that waits for it (town05_long route 8):
    after deadlock_s standing, a standing vehicle that the corridor test holds but that the ego's box
    swept along its path clears by deadlock_clearance_m is released, with a creep cap; one that the
    swept box touches, a moving one, or any before deadlock_s stays an obstacle. The release holds
    once the ego rolls (no new deadlock_s wait) until the vehicle moves."""
    w = World(WorldConfig(town="town01", vehicles=0, pedestrians=0))
    w.reset(0)
    agent = load_agent("autopilot")
    agent.set_world(w)
    agent.run_step({}, 0.0)
    cfg = agent.cfg
    ego_half_w, other_half_w = w.ego.params.width / 2.0, 0.9
    clear_lat = ego_half_w + other_half_w + cfg.deadlock_clearance_m + 0.05  # 0.05 m more than the clearance
    touch_lat = ego_half_w + other_half_w + cfg.deadlock_clearance_m - 0.05
    assert _standing_release(agent, clear_lat, stopped_s=cfg.deadlock_s - 0.1) == (True, [])
    ob, out = _standing_release(agent, clear_lat)
    assert not ob and out == [(0.0, cfg.deadlock_creep_ms, cfg.deadlock_creep_ms, "creep_vehicle", 7)]
    assert _standing_release(agent, clear_lat, stopped_s=0.0)[0] is False  # rolling: still released
    assert _standing_release(agent, clear_lat, speed=1.0, stopped_s=0.0) == (True, [])  # it moves: obstacle
    assert _standing_release(agent, clear_lat, stopped_s=0.0) == (True, [])  # and the release is gone
    assert _standing_release(agent, touch_lat) == (True, [])
    assert _standing_release(agent, 0.0, lon_m=20.0) == (True, [])  # a queue ahead in our lane
    assert _standing_release(agent, clear_lat, speed=1.0) == (True, [])


@pytest.mark.parametrize("until_clear,fleet_hold,through", [(True, True, True), (False, False, False)])
def test_autopilot_yielding_until_clear_does_not_creep_into_a_turner_and_gridlock(until_clear, fleet_hold, through,
                                                                                  repo_root, monkeypatch):
    """teacher_val_long route 7 at ~340 s, driven by the DAgger expert (roach.yaml's expert_config): a
    car turns left across the ego's lane at a junction. Yielding by timing alone flickers stop / go as
    the ego's own braking makes its go plan later; the ego creeps into the turner's way, the turner
    stops for its nose and both stand for good (the route ended blocked before yield_until_clear).
    Two mechanisms act here: yielding until the turner's forecast has left the corridor, and the fleet's
    hold on clearances across the ego once it is inside the junction (``VehicleFleet.held_by_others``).
    With both off the gridlock comes back; with both on the ego is through the junction by 380 s. The
    fleet's hold alone is not asserted: without the yield this route's outcome changed between two CPUs
    on the same code (through on one; standing at 1322.6 m, before the junction, on the other), so it
    hangs on the last bits of floating point; the hold itself is tested on its own (tests/tt_envs/traffic/test_traffic_rules.py, and the next test here)."""
    from teacher.tools.diagnose import recipe_expert
    from tt_envs.leaderboard.benchmarks import load_benchmarks
    from tt_envs.traffic.vehicles import VehicleFleet
    from tt_leaderboard.route import scenario_kwargs, world_for, suite_jobs

    if not fleet_hold:
        monkeypatch.setattr(VehicleFleet, "held_by_others", lambda self, conn: np.zeros(len(np.atleast_1d(conn)), bool))
    bench = repo_root / "teacher" / "configs" / "benchmarks_teacher.yaml"
    suite = load_benchmarks(bench).suite("teacher_val_long")
    job = next(j for j in suite_jobs(suite, 1) if j.route_id == "7")
    route = suite.route("7")
    w = world_for(suite, route.town)
    w.reset(job.seed, route_keypoints=route.keypoints,
            **scenario_kwargs(w, [s.as_json() for s in suite.scenario_defs.get(route.id, [])]))
    agent = load_agent("autopilot", {**recipe_expert(), "yield_until_clear": until_clear})
    agent.set_world(w)
    agent.set_global_plan(*global_plans(w))
    while w.time < 380.0:
        c = agent({}, w.time)
        w.step(c.throttle, c.steer, c.brake)
    s = float(w.route.s_along[w.route_index])
    junction_s = 1345.0  # the route's arc just past the junction (the ego stood at 1323.6 before)
    assert (s > junction_s) == through, s


def test_the_forecast_keeps_a_vehicle_the_ego_holds_at_its_line():
    """The ego stands 4.8 m into town05's left turn 298; a car waits at its green line to go straight
    across (connector 303). The fleet will not clear it while the ego is inside, so the autopilot's
    forecast keeps it before its line: forecasting it across (it may start on green) had the ego
    yield inside the junction to a car that waited for the ego."""
    w = World(WorldConfig(town="town05", vehicles=1, pedestrians=0))
    w.reset(seed=0)
    cm, fl = w.cmap, w.fleet
    app = int(cm.lane_approach[303])
    assert cm.approach_control[app] == 1 and fl.conf.conflict[303, 298]
    t = next(k * 0.1 for k in range(3000) if w.signals.approach_states(k * 0.1)[app] == GREEN
             and w.signals.approach_states(k * 0.1 + 0.1)[app] == GREEN)
    w.time = t - w.dt  # the next tick is on green
    xy, yaw = cm.position(np.array([298]), np.array([4.8]))
    w.ego.reset(float(xy[0, 0]), float(xy[0, 1]), float(yaw[0]))
    fl.lane[0], fl.s[0], fl.v[0], fl.prev_lane[0], fl.grant[0] = 0, cm.lane_length[0] - 4.0 - fl.length[0] / 2.0, 0.0, -1, -1
    fl.routes[0] = [0, 303]
    fl._refill(0)
    fl._update_pose()
    w.step(0.0, 0.0, 1.0)
    assert fl.grant[0] != 303 and fl.held_by_others(np.array([303]))[0]
    agent = load_agent("autopilot")
    agent.set_world(w)
    agent._stopped_time = 0.0  # the per-route state _vehicle_forecast reads (no route is prepared here)
    taus = np.arange(0.0, 4.01, 0.5)
    f_xy, f_yaw, length, _w, _v = agent._vehicle_forecast(np.array([0]), taus)
    pr = cm.project(f_xy[0], f_yaw[0])
    front = pr.s + length[0] / 2.0
    assert set(pr.lane.tolist()) == {0} and front.max() <= cm.lane_length[0] + 0.01, (pr.lane, front)
