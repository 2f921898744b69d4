"""Route data is checked at load: bad data is one error naming the file / suite, route and field,
and a suite never starts on it (before: cryptic scipy errors mid-run, agents blamed for timeouts,
records written outside ``records/``)."""

from __future__ import annotations

import numpy as np
import pytest
import yaml

from tt_agents.registry import agent_factory
from tt_envs.leaderboard.routes_io import (DATA_DIR, RouteDef, ScenarioDef, check_planned_route, load_routes,
                                           load_scenarios, plan_route_def, save_routes, save_scenarios, suite_filenames)
from tt_leaderboard.runner import run_suite


@pytest.fixture(scope="module")
def smoke_route():
    route = load_routes(DATA_DIR / suite_filenames("smoke")[0])[0]
    return route, plan_route_def(route)


def _with(route: RouteDef, keypoints) -> RouteDef:
    return RouteDef(route.id, route.town, np.asarray(keypoints, float))


def test_a_good_route_passes(smoke_route):
    route, dense = smoke_route
    assert check_planned_route(route, [], "x").length == pytest.approx(dense.length)


@pytest.mark.parametrize(
    "change, message",
    [(lambda kp: kp.__setitem__((1, 0), np.nan), r"where: waypoint 1: x and y must be finite"),
     (lambda kp: kp.__setitem__((1, 0), np.inf), r"waypoint 1: x and y must be finite"),
     (lambda kp: kp.__setitem__(1, kp[1] + 400.0), r"where: .*"),
     (lambda kp: kp.__setitem__(slice(None), kp[0]), r"the planned route is \d+\.\d m long; a route needs at least 10 m")],
)
def test_bad_waypoints_are_refused(smoke_route, change, message):
    route, _ = smoke_route
    kp = route.keypoints.copy()
    change(kp)
    with pytest.raises(ValueError, match=message):
        check_planned_route(_with(route, kp), [], "where")


def test_a_trigger_off_the_route_is_refused(smoke_route):
    route, dense = smoke_route
    i = len(dense.xy) // 2
    normal = np.array([-np.sin(dense.yaw[i]), np.cos(dense.yaw[i])])
    x, y = dense.xy[i] + 18.8 * normal
    sc = ScenarioDef(type=3, x=float(x), y=float(y), yaw=0.0, route_index=i)
    with pytest.raises(ValueError, match=r"where: scenario 0 \(type 3\): trigger .* is \d+\.\d m from the route; it must lie within 5 m"):
        check_planned_route(route, [sc], "where")
    on = ScenarioDef(type=3, x=float(dense.xy[i][0]), y=float(dense.xy[i][1]), yaw=0.0, route_index=len(dense.xy) + 5)
    with pytest.raises(ValueError, match="route_index .* is past the route"):
        check_planned_route(route, [on], "where")


@pytest.mark.parametrize("rid", ["../../../escaped", "a/b", ".hidden", "-x", "a..b", "x" * 65, ""])
def test_route_ids_must_be_safe_file_name_parts(tmp_path, smoke_route, rid):
    route, _ = smoke_route
    path = save_routes(tmp_path / "r.xml", [RouteDef("0", route.town, route.keypoints)])
    path.write_text(path.read_text().replace('id="0"', f'id="{rid}"'))
    with pytest.raises(ValueError, match="id .* must be 1-64 letters|missing attribute 'id'"):
        load_routes(path)


def test_a_suite_with_bad_data_never_starts(tmp_path):
    xml, js = suite_filenames("smoke")
    routes = load_routes(DATA_DIR / xml)
    scen = load_scenarios(DATA_DIR / js)
    bad = routes[2].keypoints.copy()
    bad[0] += 500.0  # far off the network
    routes[2] = RouteDef(routes[2].id, routes[2].town, bad)
    save_routes(tmp_path / xml, routes)
    save_scenarios(tmp_path / js, scen)
    doc = {"version": 1, "suites": {"smoke": {"towns": ["town01"], "routes": xml, "scenarios": js, "repetitions": 1}}}
    bench = tmp_path / "bench.yaml"
    bench.write_text(yaml.safe_dump(doc))
    with pytest.raises(ValueError, match=rf"suite smoke: route {routes[2].id}: "):
        run_suite(agent_factory("autopilot"), "smoke", benchmarks_path=bench, out=tmp_path / "out")
    assert not (tmp_path / "out").exists()
