"""CARLA Leaderboard 1.0 scoring (tt_envs.leaderboard.scoring) on hand-made TickEvents."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from tt_envs.events import Collision, RedLight, StopSignPass, TickEvents
from tt_envs.leaderboard.rules import Penalties, Rules
from tt_envs.leaderboard.scoring import INFRACTION_KEYS, RouteScorer, aggregate, comfort_score, summary_markdown
from tt_envs.route.planning import DenseRoute


# --------------------------------------------------------------------------------------------------
# factory: a straight route along +x and the core's events along it
# --------------------------------------------------------------------------------------------------
def straight_route(length: float = 100.0) -> DenseRoute:
    s = np.arange(0.0, length, 1.0)
    if s[-1] < length:
        s = np.append(s, length)
    n = len(s)
    return DenseRoute(
        xy=np.column_stack([s, np.zeros(n)]),
        yaw=np.zeros(n),
        option=np.full(n, 4, np.int64),
        lane=np.zeros(n, np.int64),
        s_along=s.copy(),
        keypoint_index=np.array([0, n - 1], np.int64),
    )


class Drive:
    """Makes TickEvents like the simulation core: the RC index advances over the next 3 route points
    once passed (dot product with their forward vector), the deviation distance is to the nearest of
    the next 5 points, and the time is frame / tick_hz."""

    def __init__(self, route: DenseRoute, rules: Rules) -> None:
        self.route, self.rules = route, rules
        self.frame = 0
        self.index = 0

    def tick(self, x: float, y: float = 0.0, speed: float = 5.0, yaw: float = 0.0, **kw) -> TickEvents:
        self.frame += 1
        r = self.route
        for i in range(self.index, min(self.index + 3, len(r))):
            if (x - r.xy[i, 0]) * math.cos(r.yaw[i]) + (y - r.xy[i, 1]) * math.sin(r.yaw[i]) > 0:
                self.index = max(self.index, i)
        nxt = r.xy[self.index : self.index + 5]
        return TickEvents(
            frame=self.frame,
            time=self.frame / self.rules.tick_hz,
            x=x,
            y=y,
            yaw=yaw,
            speed=speed,
            route_index=self.index,
            route_progress_m=float(r.s_along[self.index]),
            route_length_m=r.length,
            route_distance_m=float(np.linalg.norm(nxt - np.array([x, y]), axis=1).min()),
            **kw,
        )


def setup(rules: Rules | None = None, length: float = 100.0) -> tuple[RouteScorer, Drive]:
    rules = rules or Rules()
    route = straight_route(length)
    return RouteScorer(rules, route, "RouteScenario_0_rep0", 0), Drive(route, rules)


def drive(sc: RouteScorer, d: Drive, x0: float, x1: float, step: float = 0.5, events=None, **kw) -> float:
    """Ticks from x0 to x1 (inclusive) by ``step``; ``events(x) -> dict`` adds per-tick fields.
    Stops at the end of the route; returns the last x."""
    n = int(round((x1 - x0) / step))
    x = x0
    for k in range(n + 1):
        x = x0 + k * step
        extra = dict(kw)
        if events is not None:
            extra.update(events(x))
        sc.update(d.tick(x, **extra))
        if sc.done:
            break
    return x


def veh(i: int, x: float = 0.0) -> Collision:
    return Collision("vehicle", i, x, 0.0)


# --------------------------------------------------------------------------------------------------
# completion, RC, DS
# --------------------------------------------------------------------------------------------------
def test_clean_route_completes():
    sc, d = setup()
    last = drive(sc, d, 0.5, 120.0)
    assert sc.done and last == 100.5  # first tick past the last point
    rec = sc.finish(duration_system=1.5)
    assert rec["status"] == "Completed"
    assert rec["scores"] == {"score_route": 100.0, "score_penalty": 1.0, "score_composed": 100.0}
    assert all(rec["infractions"][k] == [] for k in INFRACTION_KEYS)
    assert set(rec["infractions"]) == set(INFRACTION_KEYS)
    assert rec["meta"] == {"route_length": 100.0, "duration_game": pytest.approx(20.1), "duration_system": 1.5}
    assert rec["extras"]["bench2drive"]["success"] is True
    assert rec["extras"]["rules_digest"] == Rules().digest()
    json.dumps(rec)


def test_completion_needs_rc_above_99_and_within_10m():
    sc, d = setup()
    drive(sc, d, 0.5, 99.5)
    assert sc.rc == pytest.approx(99.0) and not sc.done  # 99 % is not > 99 %
    sc.update(d.tick(100.5, 12.0))  # RC 100 % but 12 m from the last point
    assert sc.rc == pytest.approx(100.0) and not sc.done
    rec = sc.finish()
    assert rec["status"] == "Failed" and rec["scores"]["score_route"] == pytest.approx(100.0)
    assert rec["extras"]["bench2drive"]["success"] is False
    sc.update(d.tick(100.5, 5.0))
    assert sc.done and sc.status == "Completed"


def test_rc_only_grows():
    sc, d = setup()
    drive(sc, d, 0.5, 40.5)
    assert sc.rc == pytest.approx(40.0)
    ev = d.tick(20.0)
    ev.route_progress_m = 20.0  # a (bogus) smaller index must not lower RC
    sc.update(ev)
    assert sc.rc == pytest.approx(40.0)


def test_ds_is_rc_times_is_per_record():
    sc, d = setup()
    drive(sc, d, 0.5, 50.5, events=lambda x: {"collisions": [veh(3)]} if x == 20.0 else {})
    rec = sc.finish()
    assert rec["status"] == "Failed"
    assert rec["scores"]["score_route"] == pytest.approx(50.0)
    assert rec["scores"]["score_penalty"] == pytest.approx(0.6)
    assert rec["scores"]["score_composed"] == pytest.approx(30.0)
    assert rec["infractions"]["collisions_vehicle"] == [
        "Agent collided against object with type=vehicle and id=3 at (x=20.000, y=0.000, z=0.000)"
    ]


@pytest.mark.parametrize(
    "override, status",
    [("Agent crashed", "Failed - Agent crashed"), ("Failed - Agent couldn't be set up", "Failed - Agent couldn't be set up")],
)
def test_status_override(override, status):
    sc, d = setup()
    drive(sc, d, 0.5, 30.5)
    rec = sc.finish(status_override=override)
    assert rec["status"] == status
    assert rec["scores"]["score_route"] == pytest.approx(30.0)


# --------------------------------------------------------------------------------------------------
# penalty factors
# --------------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "fields, key, factor",
    [
        ({"collisions": [Collision("vehicle", 1, 50.0, 0.0)]}, "collisions_vehicle", 0.60),
        ({"collisions": [Collision("pedestrian", 1, 50.0, 0.0)]}, "collisions_pedestrian", 0.50),
        ({"collisions": [Collision("layout", 1, 50.0, 0.0)]}, "collisions_layout", 0.65),
        ({"red_lights": [RedLight(4, 50.0, 0.0)]}, "red_light", 0.70),
        ({"stop_signs": [StopSignPass(2, False, 50.0, 0.0)]}, "stop_infraction", 0.80),
    ],
)
def test_penalty_factors(fields, key, factor):
    sc, d = setup()
    drive(sc, d, 0.5, 120.0, events=lambda x: fields if x == 50.0 else {})
    rec = sc.finish()
    assert rec["status"] == "Completed"
    assert rec["scores"]["score_penalty"] == pytest.approx(factor)
    assert rec["scores"]["score_composed"] == pytest.approx(100.0 * factor)
    assert len(rec["infractions"][key]) == 1 and "(x=50.000, y=0.000, z=0.000)" in rec["infractions"][key][0]
    assert rec["extras"]["counts"][key] == 1
    assert rec["extras"]["bench2drive"]["success"] is False


def test_factors_multiply_per_event():
    sc, d = setup()
    evs = {
        10.0: {"red_lights": [RedLight(1, 10.0, 0.0)]},
        30.0: {"red_lights": [RedLight(2, 30.0, 0.0)]},
        60.0: {"collisions": [Collision("pedestrian", 0, 60.0, 1.0)]},
    }
    drive(sc, d, 0.5, 120.0, events=lambda x: evs.get(x, {}))
    assert sc.finish()["scores"]["score_penalty"] == pytest.approx(0.7 * 0.7 * 0.5)


def test_stop_sign_stopped_is_no_infraction():
    sc, d = setup()
    drive(sc, d, 0.5, 120.0, events=lambda x: {"stop_signs": [StopSignPass(2, True, x, 0.0)]} if x == 50.0 else {})
    rec = sc.finish()
    assert rec["scores"]["score_penalty"] == 1.0 and rec["infractions"]["stop_infraction"] == []


def test_stop_sign_not_passed_by_the_post_is_no_infraction():
    """RunningStopTest logs a missed stop only when the ego was inside the area around the sign post."""
    sc, d = setup()
    drive(sc, d, 0.5, 120.0, events=lambda x: {"stop_signs": [StopSignPass(2, False, 50.0, 3.5, post_area=False)]} if x == 50.0 else {})
    rec = sc.finish()
    assert rec["scores"]["score_penalty"] == 1.0 and rec["infractions"]["stop_infraction"] == []
    sc, d = setup()
    drive(sc, d, 0.5, 120.0, events=lambda x: {"stop_signs": [StopSignPass(2, False, 50.0, 3.5, post_area=True)]} if x == 50.0 else {})
    rec = sc.finish()
    assert rec["scores"]["score_penalty"] == pytest.approx(0.8)
    assert rec["infractions"]["stop_infraction"] == ["Agent ran a stop with id=2 at (x=50.000, y=3.500, z=0.000)"]


def test_stop_sign_longest6_factor_one_still_logged():
    rules = Rules(penalties=Penalties(stop_sign=1.0))
    sc, d = setup(rules)
    drive(sc, d, 0.5, 120.0, events=lambda x: {"stop_signs": [StopSignPass(7, False, x, 0.0)]} if x == 50.0 else {})
    rec = sc.finish()
    assert rec["scores"]["score_penalty"] == 1.0 and rec["scores"]["score_composed"] == 100.0
    assert rec["infractions"]["stop_infraction"] == ["Agent ran a stop with id=7 at (x=50.000, y=0.000, z=0.000)"]
    assert rec["extras"]["bench2drive"]["success"] is False
    assert rec["extras"]["rules_digest"] == rules.digest() != Rules().digest()


# --------------------------------------------------------------------------------------------------
# collision repeat suppression (CARLA CollisionTest)
# --------------------------------------------------------------------------------------------------
def _collide(plan: dict[float, list[Collision]], step: float = 0.5, x1: float = 60.0) -> RouteScorer:
    sc, d = setup()
    drive(sc, d, step, x1, step=step, events=lambda x: {"collisions": plan.get(round(x, 6), [])})
    return sc


def test_same_actor_within_5s_counts_once():
    # 0.5 m per 0.1 s tick: x=10 -> x=20 is 2 s later and 10 m away (no location rule)
    sc = _collide({10.0: [veh(7)], 20.0: [veh(7)]})
    assert len(sc.infractions["collisions_vehicle"]) == 1 and sc.penalty == pytest.approx(0.6)


def test_different_actors_count_twice():
    sc = _collide({10.0: [veh(7)], 20.0: [veh(8)]})
    assert len(sc.infractions["collisions_vehicle"]) == 2 and sc.penalty == pytest.approx(0.36)


def test_same_kind_id_different_kind_is_another_actor():
    sc = _collide({10.0: [veh(7)], 20.0: [Collision("pedestrian", 7, 20.0, 0.0)]})
    assert len(sc.infractions["collisions_vehicle"]) == 1 and len(sc.infractions["collisions_pedestrian"]) == 1


def test_same_actor_after_5s_counts_twice():
    # 0.1 m per tick = 1 m/s: x=10 at t=10 s; x=16 at t=16 s (6 s, 6 m later); x=14 would be 4 s later
    sc = _collide({10.0: [veh(7)], 16.0: [veh(7)]}, step=0.1, x1=20.0)
    assert len(sc.infractions["collisions_vehicle"]) == 2
    sc = _collide({10.0: [veh(7)], 14.0: [veh(7)]}, step=0.1, x1=20.0)
    assert len(sc.infractions["collisions_vehicle"]) == 1


def test_continuous_contact_counts_once():
    # pinned against the same car for 12 s: the id expires after 5 s, but the ego never leaves the
    # 3 m circle of the registered location, so CARLA counts one collision
    sc, d = setup()
    for _ in range(120):
        sc.update(d.tick(10.0, speed=0.5, collisions=[veh(7)]))
    assert len(sc.infractions["collisions_vehicle"]) == 1
    assert sc.finish()["extras"]["collision_contacts"] == 120


def test_two_actors_on_one_tick_count_once():
    sc = _collide({10.0: [veh(1), Collision("pedestrian", 2, 10.0, 1.0)]})
    assert len(sc.infractions["collisions_vehicle"]) == 1 and sc.infractions["collisions_pedestrian"] == []


def test_location_rule_ignores_then_forgets():
    sc = _collide({10.0: [Collision("layout", 1, 10.0, 2.0)], 12.5: [Collision("layout", 2, 12.5, 2.0)]})
    assert len(sc.infractions["collisions_layout"]) == 1  # 2.5 m from the first: ignored
    sc = _collide({10.0: [Collision("layout", 1, 10.0, 2.0)], 13.5: [Collision("layout", 2, 13.5, 2.0)]})
    assert len(sc.infractions["collisions_layout"]) == 2  # 3.5 m: a new collision
    # come back within 3 m of the first location: ignored while remembered, counted once forgotten
    sc, d = setup()
    sc.update(d.tick(10.0, collisions=[veh(1)]))
    sc.update(d.tick(14.0))  # 4 m away: still remembered
    sc.update(d.tick(11.0, collisions=[veh(2)]))
    assert len(sc.infractions["collisions_vehicle"]) == 1
    sc.update(d.tick(15.5))  # 5.5 m away: forgotten
    sc.update(d.tick(11.0, collisions=[veh(3)]))
    assert len(sc.infractions["collisions_vehicle"]) == 2


def test_layout_has_no_id_memory():
    # CARLA keeps no id for map geometry: the same wall 4 m further on (0.4 s later) counts again
    sc = _collide({10.0: [Collision("layout", 5, 10.0, 2.0)], 14.0: [Collision("layout", 5, 14.0, 2.0)]})
    assert len(sc.infractions["collisions_layout"]) == 2


# --------------------------------------------------------------------------------------------------
# outside route lanes / wrong way
# --------------------------------------------------------------------------------------------------
def test_outside_lane_20_of_100_m():
    sc, d = setup()
    drive(sc, d, 0.5, 120.0, events=lambda x: {"outside_lane": 40.0 < x <= 60.0})
    rec = sc.finish()
    assert rec["status"] == "Completed"
    assert rec["scores"]["score_penalty"] == pytest.approx(0.8)
    assert rec["scores"]["score_composed"] == pytest.approx(80.0)
    assert rec["infractions"]["outside_route_lanes"] == [
        "Agent went outside its route lanes for about 20.0 meters (20.0% of the completed route)"
    ]
    o = rec["extras"]["outside_route_lanes"]
    assert o["wrong_m"] == pytest.approx(20.0) and o["advanced_m"] == pytest.approx(100.0)


def test_outside_share_of_advanced_not_of_route():
    sc, d = setup()
    drive(sc, d, 0.5, 50.5, events=lambda x: {"outside_lane": 40.0 < x <= 50.0})
    rec = sc.finish()
    assert rec["extras"]["outside_route_lanes"]["percentage"] == pytest.approx(20.0)  # 10 of 50 m
    assert rec["scores"]["score_penalty"] == pytest.approx(0.8)


def test_wrong_way_and_junction():
    sc, d = setup()
    drive(sc, d, 0.5, 120.0, events=lambda x: {"wrong_way": 70.0 < x <= 80.0})
    assert sc.finish()["scores"]["score_penalty"] == pytest.approx(0.9)
    sc, d = setup()
    drive(sc, d, 0.5, 120.0, events=lambda x: {"wrong_way": 70.0 < x <= 80.0, "in_junction": True})
    rec = sc.finish()
    assert rec["scores"]["score_penalty"] == 1.0 and rec["infractions"]["outside_route_lanes"] == []


def test_outside_without_progress_is_not_logged():
    """CARLA logs the outside-lanes event only when wrong_distance > 0 (OutsideRouteLanesTest.terminate)."""
    sc, d = setup()
    drive(sc, d, 0.5, 10.5)
    sc.update(d.tick(10.5, 3.0, speed=0.0, outside_lane=True))
    drive(sc, d, 11.0, 120.0)
    rec = sc.finish()
    assert rec["scores"]["score_penalty"] == 1.0
    assert rec["infractions"]["outside_route_lanes"] == []
    assert rec["extras"]["outside_route_lanes"]["wrong_m"] == 0.0
    assert rec["extras"]["bench2drive"]["success"] is True
    # the same stand, then 1 m advanced while outside: logged, factor 1 - 1/100
    sc, d = setup()
    drive(sc, d, 0.5, 10.5)
    sc.update(d.tick(10.5, 3.0, speed=0.0, outside_lane=True))
    sc.update(d.tick(11.5, 3.0, outside_lane=True))
    drive(sc, d, 12.0, 120.0)
    rec = sc.finish()
    assert rec["scores"]["score_penalty"] == pytest.approx(0.99)
    assert rec["infractions"]["outside_route_lanes"] == [
        "Agent went outside its route lanes for about 1.0 meters (1.0% of the completed route)"
    ]


# --------------------------------------------------------------------------------------------------
# blocked / timeout
# --------------------------------------------------------------------------------------------------
def test_blocked_after_blocked_time():
    sc, d = setup(Rules(blocked_time_s=2.0))
    drive(sc, d, 0.5, 5.0)  # frames 1..10, moving
    for _ in range(20):  # frames 11..30 at 0 m/s: last moving tick t=1.0, 2.0 s later is t=3.0
        sc.update(d.tick(5.0, speed=0.0))
    assert not sc.done
    sc.update(d.tick(5.0, speed=0.0))  # t = 3.1: 2.1 s > 2.0 s
    assert sc.done and sc.status == "Failed - Agent got blocked"
    rec = sc.finish()
    assert rec["infractions"]["vehicle_blocked"] == ["Agent got blocked at (x=5.000, y=0.000, z=0.000)"]
    assert rec["meta"]["duration_game"] == pytest.approx(3.1)


def test_blocked_clock_restarts_when_moving():
    sc, d = setup(Rules(blocked_time_s=2.0))
    for k in range(60):
        sc.update(d.tick(5.0, speed=0.0 if k % 15 else 1.0))  # moves every 1.5 s
    assert not sc.done


def test_not_blocked_before_default_time():
    sc, d = setup()
    for _ in range(800):  # 80 s standing still (< 180 s, < the 85 s timeout)
        sc.update(d.tick(0.0, speed=0.0))
    assert not sc.done


def test_timeout_formula():
    assert Rules().timeout_s(1071.0) == 861.0  # int(0.8 · 1071 + 5)
    assert RouteScorer(Rules(), straight_route(101.9), "r").timeout_s == 86.0  # int(86.52)
    sc, d = setup()  # 100 m: int(85.0) = 85 s
    # CARLA's TimeOut is strict (elapsed > 85 s, counted from the spawn state): the state at
    # t = 85.0 s is still driven, the one at 85.1 s ends the route
    for k in range(850):
        sc.update(d.tick(0.5 + 0.02 * k, speed=0.2))
    assert not sc.done and sc.time == pytest.approx(85.0)
    sc.update(d.tick(0.5 + 0.02 * 850, speed=0.2))  # t = 85.1, x = 17.5
    assert sc.done and sc.status == "Failed - Agent timed out"
    rec = sc.finish()
    assert rec["infractions"]["route_timeout"] == ["Route timeout."]
    assert rec["meta"]["duration_game"] == pytest.approx(85.1) and rec["extras"]["ticks"] == 851
    assert rec["scores"]["score_route"] == pytest.approx(17.0)


# --------------------------------------------------------------------------------------------------
# Bench2Drive extras
# --------------------------------------------------------------------------------------------------
def test_comfort_and_efficiency():
    sc, d = setup()
    drive(sc, d, 0.5, 120.0)
    assert sc.finish()["extras"]["bench2drive"]["comfort"] == 1.0
    assert sc.finish()["extras"]["bench2drive"]["efficiency"] is None
    # traffic at 10 m/s, ego at 5 m/s
    sc, d = setup()
    for k in range(1, 202):
        sc.update(d.tick(0.5 * k), traffic_speed=10.0)
    eb = sc.finish()["extras"]["bench2drive"]
    assert eb["efficiency"] == pytest.approx(50.0)
    # one hard stop (5 m/s -> 0 in a tick) spoils the windows around it, not the others
    v = [5.0] * 100 + [0.0] * 100
    share, n = comfort_score(v, [0.0] * 200, 0.1)
    assert n == 10 and 0.7 <= share < 1.0
    # a fast yaw rate (1.2 rad/s) is uncomfortable everywhere
    share, _ = comfort_score([1.0] * 60, list(np.arange(60) * 0.12), 0.1)
    assert share == 0.0


# --------------------------------------------------------------------------------------------------
# aggregate
# --------------------------------------------------------------------------------------------------
def rec(index: int, rc: float, is_: float, length: float = 1000.0, status: str = "Completed", **counts) -> dict:
    inf = {k: ["m"] * counts.get(k, 0) for k in INFRACTION_KEYS}
    return {
        "route_id": f"RouteScenario_{index}_rep0",
        "index": index,
        "status": status,
        "infractions": inf,
        "scores": {"score_route": rc, "score_penalty": is_, "score_composed": max(rc * is_, 0.0)},
        "meta": {"route_length": length, "duration_game": 10.0, "duration_system": 1.0},
        "extras": {"bench2drive": {"success": status == "Completed" and not counts, "comfort": 0.5, "efficiency": 80.0}, "rules_digest": "abc"},
    }


def test_global_means_missing_count_zero_and_sample_std():
    recs = [rec(0, 100.0, 1.0), rec(1, 100.0, 0.5, status="Completed", collisions_pedestrian=1), rec(2, 50.0, 0.6, status="Failed")]
    res = aggregate(recs, total=4)
    g = res["global_record"]
    ds = [100.0, 50.0, 30.0, 0.0]
    assert g["scores"]["score_composed"] == pytest.approx(45.0)
    assert g["scores"]["score_route"] == pytest.approx(62.5)
    assert g["scores"]["score_penalty"] == pytest.approx(0.525)
    assert g["scores"]["score_composed"] != pytest.approx(g["scores"]["score_route"] * g["scores"]["score_penalty"])
    assert g["scores_std_dev"]["score_composed"] == pytest.approx(float(np.std(ds, ddof=1)))
    assert res["_checkpoint"]["progress"] == [3, 4]
    assert res["_checkpoint"]["global_record"] == g
    assert res["entry_status"] == "Finished with missing data" and res["eligible"] is False
    assert res["values"][:3] == ["45.000", "62.500", "0.525"]
    assert len(res["values"]) == len(res["labels"]) == 12 and res["labels"][0] == "Avg. driving score"
    assert g["status"] == "Failed" and g["meta"]["exceptions"] == [["RouteScenario_2_rep0", 2, "Failed"]]
    ex = res["extras"]
    assert ex["success_rate"] == pytest.approx(25.0)  # 1 of 4
    assert ex["mean_comfort"] == pytest.approx(50.0) and ex["mean_efficiency"] == pytest.approx(80.0)
    assert ex["rules_digest"] == "abc"
    json.dumps(res)
    md = summary_markdown(res)
    assert "45.00 ±" in md and md.count("RouteScenario_") == 3


def test_infractions_per_km_from_sums():
    recs = [rec(0, 100.0, 0.36, length=1000.0, collisions_vehicle=2), rec(1, 50.0, 0.5, length=500.0, collisions_pedestrian=1)]
    g = aggregate(recs, total=2)["global_record"]
    # driven: 1.0 km + 0.25 km; LB 1.0's per-route ratio sum would give 2/1 + 1/0.25 = 6 in all
    assert g["meta"]["driven_km"] == pytest.approx(1.25)
    assert g["infractions"]["collisions_vehicle"] == pytest.approx(1.6)
    assert g["infractions"]["collisions_pedestrian"] == pytest.approx(0.8)
    assert g["infractions"]["red_light"] == 0.0


def test_single_record_std_zero_and_duplicates_replace():
    res = aggregate([rec(0, 10.0, 1.0), rec(0, 100.0, 1.0)], total=1)
    assert res["global_record"]["scores"]["score_composed"] == 100.0
    assert res["global_record"]["scores_std_dev"]["score_composed"] == 0.0
    assert res["_checkpoint"]["progress"] == [1, 1] and res["entry_status"] == "Finished"


@pytest.mark.parametrize(
    "statuses, total, hint, expected",
    [
        (["Completed", "Failed"], 2, None, "Finished"),
        (["Completed"], 2, None, "Finished with missing data"),
        (["Completed", "Failed - Agent crashed"], 2, None, "Finished with agent errors"),
        (["Completed", "Failed - Agent couldn't be set up"], 2, None, "Finished with agent errors"),
        # LB 1.0 tests `"Agent" in status`: route-ending failures match too
        (["Completed", "Failed - Agent got blocked"], 2, None, "Finished with agent errors"),
        (["Completed", "Failed - Agent crashed"], 3, None, "Finished with missing data"),
        (["Completed", "Completed"], 2, "Crashed", "Crashed"),
        (["Completed", "Failed - Agent crashed"], 2, "Finished", "Finished with agent errors"),
    ],
)
def test_entry_status(statuses, total, hint, expected):
    recs = [rec(i, 100.0, 1.0, status=s) for i, s in enumerate(statuses)]
    assert aggregate(recs, total=total, entry_status_hint=hint)["entry_status"] == expected


def test_records_from_scorer_aggregate_and_serialise():
    out = []
    for i, x1 in enumerate((120.0, 60.5)):
        sc, d = setup()
        sc.index = i
        drive(sc, d, 0.5, x1, events=lambda x: {"collisions": [veh(1)]} if x == 30.0 else {})
        out.append(sc.finish())
    res = aggregate(out, total=2)
    assert res["global_record"]["scores"]["score_composed"] == pytest.approx((60.0 + 36.0) / 2)
    assert res["extras"]["rules_digest"] == Rules().digest()
    assert res["global_record"]["infractions"]["collisions_vehicle"] == pytest.approx(2 / 0.16)
    s = json.dumps(res)
    assert json.loads(s)["_checkpoint"]["records"][1]["status"] == "Failed"
    assert "| 1 | RouteScenario_0_rep0 | Failed |" in summary_markdown(res)
