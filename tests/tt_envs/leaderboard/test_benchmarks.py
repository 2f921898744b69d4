"""benchmarks.yaml schema, routes XML / scenario JSON, suite generation and the packaged data files."""

from __future__ import annotations

import math
import shutil
from collections import Counter
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from tt_envs.constants import RoadOption
from tt_envs.leaderboard.benchmarks import (
    BenchmarkError,
    Benchmarks,
    default_benchmarks_path,
    load_benchmarks,
    suite_digest,
)
from tt_cli.routes import routes_app
from tt_envs.leaderboard.generate import (DEFAULT_SEED, LONGEST6_TOWNS, MIN_TRIGGER_SPACING_M, SUITE_NAMES,
                                          TOWN05_LONG_LENGTHS, generate_suite)
from tt_envs.leaderboard.routes_io import (DATA_DIR, DAYLIGHTS, WEATHERS, RouteDef, ScenarioDef, load_routes,
                                           load_scenarios, plan_route_def, routes_xml_bytes, save_routes,
                                           save_scenarios, scenarios_json_bytes, suite_filenames)
from tt_envs.leaderboard.rules import Rules
from tt_envs.towns import get_town
from tt_leaderboard.route import world_for

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def bm() -> Benchmarks:
    return load_benchmarks()


@pytest.fixture(scope="module")
def planned(bm):
    """suite -> [(RouteDef, DenseRoute, [ScenarioDef])] for the evaluation suites and smoke."""
    out = {}
    for name in ("town05_long", "longest6", "smoke"):
        s = bm.suite(name)
        out[name] = [(r, plan_route_def(r), s.scenario_defs.get(r.id, [])) for r in s.route_defs]
    return out


# --- the packaged file --------------------------------------------------------------------------
def test_packaged_benchmarks_load(bm):
    assert default_benchmarks_path() == REPO / "benchmarks.yaml"
    assert set(SUITE_NAMES) <= set(bm.names())
    assert bm.suite("longest6").rules_for().penalties.stop_sign == 1.0
    assert bm.suite("town05_long").rules_for().penalties.stop_sign == 0.8
    base = bm.base_rules()
    assert base == Rules() and base.blocked_time_s == 180.0 and base.tick_hz == 10.0
    t5 = bm.suite("town05_long")
    assert t5.repetitions == 3 and t5.seed_list() == [0, 1, 2] and t5.traffic_for("town05") == (120, 60)
    assert bm.suite("longest6").repetitions == 3 and bm.suite("smoke").repetitions == 1
    dv, _ = bm.suite("train_town01").traffic_for("town01")
    assert bm.suite("longest6").traffic_for("town01")[0] == round(1.5 * dv)
    for name in bm.names():
        s = bm.suite(name)
        assert s.routes_path.is_file() and s.scenarios_path.is_file()
        if s.training:
            assert "town05" not in s.towns and all(r.town != "town05" for r in s.route_defs)


def test_one_benchmarks_file_the_checkout_links_to_the_packaged_one(bm):
    """There is one benchmarks.yaml: the packaged one; a checkout's top-level file is a link to it, so
    both load the same suites (same digests) and a result names the path the user ran with."""
    from tt_envs.leaderboard.benchmarks import default_benchmarks_path

    top, packaged = REPO / "benchmarks.yaml", DATA_DIR / "benchmarks.yaml"
    assert top.is_symlink() and top.resolve() == packaged.resolve()
    assert default_benchmarks_path() == top
    pk = load_benchmarks(packaged)
    assert pk.names() == bm.names()
    for name in bm.names():
        assert suite_digest(pk.suite(name)) == suite_digest(bm.suite(name))
        assert bm.suite(name).routes_path.parent == DATA_DIR.resolve()


# --- schema errors ------------------------------------------------------------------------------
@pytest.fixture
def mini(tmp_path):
    """A small valid benchmarks file next to copies of the smoke data; returns (write(doc), doc)."""
    for f in suite_filenames("smoke"):
        shutil.copy(DATA_DIR / f, tmp_path / f)
    xml, js = suite_filenames("smoke")
    doc = {
        "version": 1,
        "rules": {"tick_hz": 10.0, "penalties": {"stop_sign": 0.8}},
        "suites": {
            "smoke": {
                "towns": ["town01"],
                "routes": xml,
                "scenarios": js,
                "traffic": {"vehicles": 20, "pedestrians": "default"},
                "repetitions": 2,
                "seeds": [0, 1],
            }
        },
    }
    path = tmp_path / "bench.yaml"

    def write(d=None) -> Path:
        path.write_text(yaml.safe_dump(d if d is not None else doc, sort_keys=False))
        return path

    return write, doc


def _error(path: Path) -> str:
    with pytest.raises(BenchmarkError) as e:
        load_benchmarks(path)
    assert isinstance(e.value, ValueError)
    msg = str(e.value)
    assert "bench.yaml" in msg
    return msg


def test_mini_file_is_valid(mini):
    write, _doc = mini
    b = load_benchmarks(write())
    s = b.suite("smoke")
    assert s.seed_list() == [0, 1] and s.traffic_for("town01")[0] == 20 and s.rules_for() == Rules()


def test_bad_value_names_field_and_file(mini):
    write, doc = mini
    doc["suites"]["smoke"]["repetitions"] = 0
    doc["suites"]["smoke"]["seeds"] = 0
    assert _error(write()).endswith("bench.yaml: suites.smoke.repetitions: must be >= 1 (got 0)")


@pytest.mark.parametrize(
    "where, value, expect",
    [
        (("suites", "smoke", "repetitions"), "3", "suites.smoke.repetitions: must be an integer (got '3')"),
        (("suites", "smoke", "repetitions"), True, "suites.smoke.repetitions: must be an integer"),
        (("suites", "smoke", "seeds"), [0], "suites.smoke.seeds: needs one seed per repetition (2), got 1"),
        (("suites", "smoke", "seeds"), "x", "suites.smoke.seeds: must be a seed"),
        (("suites", "smoke", "towns"), ["town99"], "suites.smoke.towns: unknown town(s) 'town99'"),
        (("suites", "smoke", "traffic", "vehicles"), -3, "suites.smoke.traffic.vehicles: must be a non-negative integer or 'default' (got -3)"),
        (("suites", "smoke", "traffic", "density"), 0.0, "suites.smoke.traffic.density: must be > 0.0"),
        (("suites", "smoke", "weathers"), ["Sunny"], "suites.smoke.weathers: unknown weather(s) 'Sunny'"),
        (("rules", "penalties", "red_light"), 1.5, "rules.penalties.red_light: must be <= 1.0 (got 1.5)"),
        (("rules", "tick_hz"), "fast", "rules.tick_hz: must be a number (got 'fast')"),
        (("suites", "smoke", "rules", "blocked_time_s"), -1.0, "suites.smoke.rules.blocked_time_s: must be > 0.0 (got -1.0)"),
        (("version",), 2, "version: must be 1 (got 2)"),
        (("rules", "route_window"), 2.5, "rules.route_window: must be an integer (got 2.5)"),
        (("rules", "wrong_way_heading_deg"), 200.0, "rules.wrong_way_heading_deg: must be <= 180.0 (got 200.0)"),
        (("rules", "stop_lookahead_m"), -1.0, "rules.stop_lookahead_m: must be >= 0.0 (got -1.0)"),
        (("rules", "timeout_s_per_m"), float("inf"), "rules.timeout_s_per_m: Input should be a finite number (got inf)"),
        (("rules", "penalties", "stop_sign"), float("nan"), "rules.penalties.stop_sign: "),
        (("rules", "agent_step_limit_s"), -1.0, "rules.agent_step_limit_s: must be >= 0.0 (got -1.0)"),
    ],
)
def test_bad_values(mini, where, value, expect):
    write, doc = mini
    d = doc
    for k in where[:-1]:
        d = d.setdefault(k, {})
    d[where[-1]] = value
    assert expect in _error(write())


def test_unknown_keys(mini):
    write, doc = mini
    doc["suites"]["smoke"]["repetition"] = 3
    doc["rules"]["penalties"]["stopsign"] = 1.0
    doc["colour"] = "red"
    msg = _error(write())
    assert "bench.yaml: suites.smoke.repetition: unknown key; allowed keys: description, towns, routes" in msg
    assert "rules.penalties.stopsign: unknown key; allowed keys: collision_pedestrian" in msg
    assert "bench.yaml: colour: unknown key" in msg
    assert len(msg.splitlines()) == 3


def test_missing_keys_and_files(mini, tmp_path):
    write, doc = mini
    del doc["suites"]["smoke"]["towns"]
    doc["suites"]["smoke"]["routes"] = "nope/routes.xml"
    assert "suites.smoke.towns: required key is missing" in _error(write())
    doc["suites"]["smoke"]["towns"] = ["town01"]
    msg = _error(write())
    assert "bench.yaml: suites.smoke.routes: file not found:" in msg and "nope/routes.xml" in msg
    doc["suites"]["smoke"]["routes"] = suite_filenames("smoke")[0]
    (tmp_path / "broken.json").write_text("{not json")
    doc["suites"]["smoke"]["scenarios"] = "broken.json"
    assert "suites.smoke.scenarios:" in _error(write()) and "not valid JSON" in _error(write())


def test_route_file_towns_must_match(mini, tmp_path):
    write, doc = mini
    doc["suites"]["smoke"]["towns"] = ["town02"]
    assert "suites.smoke.routes: routes_smoke.xml has routes in town01" in _error(write())


def test_bad_yaml_syntax(mini, tmp_path):
    write, _doc = mini
    p = write()
    p.write_text("version: 1\nsuites:\n  smoke: {towns: [town01\n")
    msg = _error(p)
    assert "invalid YAML at line" in msg
    p.write_text("version: 1\nversion: 1\n")
    assert "duplicate key 'version'" in _error(p)
    p.write_text("- 1\n- 2\n")
    assert "must be a mapping" in _error(p)


def test_town05_rejected_in_training_suite(mini):
    write, doc = mini
    doc["suites"]["smoke"]["training"] = True
    load_benchmarks(write())  # town01: fine
    doc["suites"]["smoke"]["towns"] = ["town01", "town05"]
    msg = _error(write())
    assert "bench.yaml: suites.smoke.towns: a training suite must not use the held-out town(s) town05" in msg


def test_rules_merge_and_digest(mini, tmp_path):
    write, doc = mini
    s0 = load_benchmarks(write()).suite("smoke")
    d0 = suite_digest(s0)
    assert d0 == suite_digest(load_benchmarks(write()).suite("smoke"))
    doc["suites"]["smoke"]["rules"] = {"blocked_time_s": 90.0, "penalties": {"stop_sign": 1.0}}
    s1 = load_benchmarks(write()).suite("smoke")
    r = s1.rules_for()
    assert r.blocked_time_s == 90.0 and r.penalties.stop_sign == 1.0 and r.penalties.red_light == 0.7
    assert suite_digest(s1) != d0
    # a changed route file changes the digest
    del doc["suites"]["smoke"]["rules"]
    xml = tmp_path / suite_filenames("smoke")[0]
    routes = load_routes(xml)
    routes[0].keypoints[-1, 0] += 0.5
    save_routes(xml, routes)
    assert suite_digest(load_benchmarks(write()).suite("smoke")) != d0
    # so does a changed scenario file
    shutil.copy(DATA_DIR / xml.name, xml)
    assert suite_digest(load_benchmarks(write()).suite("smoke")) == d0
    js = tmp_path / suite_filenames("smoke")[1]
    sc = load_scenarios(js)
    sc["0"][0].params["extra"] = 1
    save_scenarios(js, sc)
    assert suite_digest(load_benchmarks(write()).suite("smoke")) != d0


# --- files --------------------------------------------------------------------------------------
def test_routes_xml_round_trip(tmp_path):
    routes = [
        RouteDef("0", "town05", np.array([[1.0, -2.0], [3.25, 4.5], [-0.0004, 7.0]]), "Cloudy", "Night", 123.4),
        RouteDef("7", "town01", np.array([[10.0, 20.0], [30.0, 40.0]])),
    ]
    p = save_routes(tmp_path / "r.xml", routes, suite="x", seed=3)
    assert [f.name for f in tmp_path.iterdir()] == ["r.xml"]  # no temporary file left behind
    back = load_routes(p)
    assert [r.id for r in back] == ["0", "7"]
    assert back[0].town == "town05" and back[0].weather == "Cloudy" and back[0].daylight == "Night" and back[0].length == 123.4
    assert back[1].weather == "Clear" and back[1].daylight == "Noon" and back[1].length is None
    for a, b in zip(routes, back):
        np.testing.assert_allclose(a.keypoints, b.keypoints, atol=1e-3)
    assert routes_xml_bytes(back, suite="x", seed=3) == p.read_bytes()
    assert b'z="0.0"' in p.read_bytes() and b"-0.000" not in p.read_bytes()
    # CARLA's own layout loads (town lower-cased, extra attributes ignored)
    carla = tmp_path / "carla.xml"
    carla.write_text(
        '<?xml version="1.0"?><routes><route id="3" town="Town05">'
        '<waypoint pitch="0.0" roll="0.0" x="1.5" y="2.5" yaw="90" z="0.0"/>'
        '<waypoint pitch="0.0" roll="0.0" x="5" y="6" yaw="90" z="0.0"/></route></routes>'
    )
    (r,) = load_routes(carla)
    assert r.id == "3" and r.town == "town05" and r.keypoints.tolist() == [[1.5, 2.5], [5.0, 6.0]]
    bad = tmp_path / "bad.xml"
    bad.write_text('<routes><route id="1" town="town01"><waypoint x="1" y="2"/></route></routes>')
    with pytest.raises(ValueError, match=r"bad.xml: route 1: needs at least 2 waypoints"):
        load_routes(bad)
    bad.write_text("<routes><route")
    with pytest.raises(ValueError, match=r"bad.xml: not a valid routes XML"):
        load_routes(bad)


def test_scenarios_json_round_trip(tmp_path):
    sc = {"0": [ScenarioDef(3, 1.0, 2.0, -1.5, 12, {"side": "right"}), ScenarioDef(8, 5.0, 6.0, 0.25, 80)], "1": []}
    p = save_scenarios(tmp_path / "s.json", sc, suite="x", seed=1)
    back = load_scenarios(p)
    assert list(back) == ["0", "1"] and back["1"] == []
    assert back["0"][0] == sc["0"][0] and back["0"][1].type == 8 and back["0"][1].route_index == 80
    assert scenarios_json_bytes(back, suite="x", seed=1) == p.read_bytes()
    with pytest.raises(ValueError, match="scenario type must be one of"):
        ScenarioDef(5, 0, 0, 0, 0)
    p.write_text('{"routes": {"0": [{"type": 1, "trigger": {"x": 0, "y": 0}, "route_index": 0}]}}')
    with pytest.raises(ValueError, match=r"s.json: routes.0\[0\]: missing key 'yaw'"):
        load_scenarios(p)


# --- generation ---------------------------------------------------------------------------------
def test_generation_is_deterministic(tmp_path):
    a = generate_suite("smoke", 11)
    b = generate_suite("smoke", 11)
    c = generate_suite("smoke", 12)
    assert routes_xml_bytes(a[0]) == routes_xml_bytes(b[0]) and scenarios_json_bytes(a[1]) == scenarios_json_bytes(b[1])
    assert routes_xml_bytes(a[0]) != routes_xml_bytes(c[0])
    # the packaged files are what the default seed generates (regenerate with `thinktwice routes generate`)
    for name in ("smoke", "town05_long", "longest6", "train_town04"):
        routes, scen = generate_suite(name, DEFAULT_SEED)
        xml, js = suite_filenames(name)
        assert routes_xml_bytes(routes, suite=name, seed=DEFAULT_SEED) == (DATA_DIR / xml).read_bytes(), name
        assert scenarios_json_bytes(scen, suite=name, seed=DEFAULT_SEED) == (DATA_DIR / js).read_bytes(), name


def test_town05_long_lengths(planned):
    rows = planned["town05_long"]
    assert len(rows) == 10 and all(r.town == "town05" for r, _d, _s in rows)
    for (r, dense, _s), target in zip(rows, TOWN05_LONG_LENGTHS):
        assert abs(dense.length - target) <= 0.15 * target, (r.id, dense.length, target)


def test_longest6_shape(planned):
    rows = planned["longest6"]
    assert len(rows) == 36
    assert Counter(r.town for r, _d, _s in rows) == {t: 6 for t in LONGEST6_TOWNS}
    lengths = np.array([d.length for _r, d, _s in rows])
    assert lengths.min() >= 700.0 and lengths.max() <= 2800.0
    assert 1300.0 <= lengths.mean() <= 1700.0
    pairs = {(r.weather, r.daylight) for r, _d, _s in rows}
    assert len(pairs) == 36 and pairs == {(w, d) for w in WEATHERS for d in DAYLIGHTS}


def test_routes_replan_to_their_length(bm, planned):
    for name, rows in planned.items():
        for r, dense, _s in rows:
            assert abs(dense.length - r.length) <= 0.01 * r.length, (name, r.id)
    for name in ("train_town01", "train_town03", "train_town04", "train_town06"):
        routes = bm.suite(name).route_defs
        assert len(routes) == 50
        for r in routes:
            d = plan_route_def(r)
            assert 200.0 <= d.length <= 600.0 and abs(d.length - r.length) <= 0.01 * r.length, (name, r.id)
    assert len(planned["smoke"]) == 3 and all(150.0 <= d.length <= 300.0 for _r, d, _s in planned["smoke"])


def _next_junction_entry(cmap, dense, i: int) -> float:
    jn = cmap.lane_is_connector[dense.lane] & (cmap.lane_junction[dense.lane] >= 0)
    ahead = np.flatnonzero(jn[i:])
    return float(dense.s_along[i + ahead[0]] - dense.s_along[i]) if len(ahead) else math.inf


def test_scenario_triggers(planned):
    counts: Counter = Counter()
    for name, rows in planned.items():
        n = 0
        for r, dense, scen in rows:
            cmap = get_town(r.town)
            xy = np.array([[s.x, s.y] for s in scen]).reshape(-1, 2)
            for s in scen:
                counts[s.type] += 1
                # on the dense route, at route_index, with its heading
                assert s.route_index < len(dense)
                assert np.hypot(*(dense.xy[s.route_index] - [s.x, s.y])) < 0.01, (name, r.id, s)
                assert abs(math.remainder(dense.yaw[s.route_index] - s.yaw, math.tau)) < 1e-3
                assert dense.s_along[s.route_index] >= 10.0
                if s.type in (7, 8, 9):
                    assert s.params["control"] == "signal"
                    assert s.params["movement"] == {7: "straight", 8: "left", 9: "right"}[s.type]
                    assert cmap.junction_control[s.params["junction"]] == 1
                if s.type == 10:
                    assert s.params["control"] in ("stop", "none")
                if s.type in (7, 8, 9, 10):
                    entry = s.params["junction_entry_index"]
                    assert 0 < entry - s.route_index <= 12
                    assert int(dense.option[entry]) == {"left": RoadOption.LEFT, "right": RoadOption.RIGHT}.get(
                        s.params["movement"], RoadOption.STRAIGHT
                    )
                if s.type == 4:
                    assert s.params["movement"] in ("left", "right")
                    assert s.route_index >= s.params["junction_exit_index"]
                if s.type in (1, 2, 3):
                    assert int(dense.option[s.route_index]) == RoadOption.LANEFOLLOW
                    assert _next_junction_entry(cmap, dense, s.route_index) >= 40.0
            if len(xy) > 1:
                d = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
                d[np.diag_indices(len(xy))] = np.inf
                assert d.min() >= MIN_TRIGGER_SPACING_M, (name, r.id, d.min())
            n += len(scen)
        assert n >= (3 if name == "smoke" else 5 * len(rows)), (name, n)
    assert set(counts) == {1, 2, 3, 4, 7, 8, 9, 10}


# --- CLI ----------------------------------------------------------------------------------------
def test_cli_generate_and_show(tmp_path):
    runner = CliRunner()
    res = runner.invoke(routes_app, ["generate", "--suite", "smoke", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    for f in suite_filenames("smoke"):
        assert (tmp_path / f).read_bytes() == (DATA_DIR / f).read_bytes()
    res = runner.invoke(routes_app, ["generate", "--suite", "nope", "--out", str(tmp_path)])
    assert res.exit_code == 2 and "unknown suite" in res.output
    png = tmp_path / "r.png"
    res = runner.invoke(routes_app, ["show", "--suite", "smoke", "--route", "0", "--out", str(png), "--ppm", "1.0"])
    assert res.exit_code == 0, res.output
    img = cv2.imread(str(png))
    assert img is not None and img.shape[2] == 3 and (img == (255, 0, 255)).all(axis=2).sum() > 100
    res = runner.invoke(routes_app, ["show", "--suite", "smoke", "--route", "99", "--out", str(png)])
    assert res.exit_code == 2 and "no route '99'" in res.output


# --- one home for the rule numbers ----------------------------------------------------------------
def _rule_values(d: dict, prefix: str = "") -> dict[str, object]:
    out: dict[str, object] = {}
    for k, v in (d or {}).items():
        out.update(_rule_values(v, f"{prefix}{k}.") if isinstance(v, dict) else {f"{prefix}{k}": v})
    return out


@pytest.mark.parametrize("path", ["benchmarks.yaml", "tt_envs/leaderboard/data/benchmarks.yaml", "teacher/configs/benchmarks_teacher.yaml"])
def test_yaml_rules_hold_only_values_that_differ_from_the_defaults(path):
    """The typed defaults (Rules / Penalties) are the one home of every rule number: a benchmarks
    file names a rule only to change it."""
    doc = yaml.safe_load((REPO / path).read_text())
    defaults = _rule_values(Rules().as_dict())
    named = {"rules": _rule_values(doc.get("rules"))}
    named.update({f"suites.{k}.rules": _rule_values(v.get("rules")) for k, v in doc["suites"].items()})
    repeated = [f"{where}.{k}" for where, vals in named.items() for k, v in vals.items() if defaults.get(k) == v]
    assert not repeated, f"{path}: these repeat a default: {repeated}"
    assert all(k in defaults for vals in named.values() for k in vals)


def test_the_checkout_suites_differ_from_the_defaults_only_where_named(bm):
    assert bm.base_rules() == Rules()
    assert bm.suite("longest6").rules_for() == Rules(penalties=Rules().penalties.replace(stop_sign=1.0))
    for name in bm.names():
        if name != "longest6":
            assert bm.suite(name).rules_for() == Rules(), name


def test_runner_world_measures_under_the_suite_rules(mini):
    """The runner's world for a suite carries the suite's rules (its events read them) and its tick;
    suites with other rules get another world."""
    write, doc = mini
    s0 = load_benchmarks(write()).suite("smoke")
    doc["suites"]["smoke"]["rules"] = {"stop_lookahead_m": 12.0, "tick_hz": 20.0}
    s1 = load_benchmarks(write()).suite("smoke")
    w0, w1 = world_for(s0, "town01"), world_for(s1, "town01")
    assert w0.config.rules == Rules() and w0.dt == pytest.approx(0.1)
    assert w1 is not w0 and w1.config.rules == s1.rules_for() and w1.config.rules.stop_lookahead_m == 12.0
    assert w1.dt == pytest.approx(0.05)
    assert world_for(load_benchmarks(write()).suite("smoke"), "town01") is w1  # cached per rules
