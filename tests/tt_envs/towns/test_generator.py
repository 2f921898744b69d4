"""Generated towns (``gen:SEED[:FAMILY]``): determinism, families, map checks, the held-out check, errors."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from tt_envs.leaderboard.benchmarks import load_benchmarks, suite_digest
from tt_envs.leaderboard.generate import generate_routes
from tt_envs.leaderboard.routes_io import check_planned_route
from tt_envs.towns import (FAMILIES, GENERATOR_VERSION, PRESETS, CompiledMap, build_town, check_town_name, expand_towns,
                           generate, get_town, heldout_of, town_spec)
from tt_envs.towns.checks import map_problems
from tt_envs.towns.heldout import MATCH_SHARE, descriptor, layout_match
from tt_envs.towns.spec import NodeSpec, RoadSpec, TownSpec

#: Seeds whose towns are built and checked (the issue's 200).
CHECKED_SEEDS = range(200)


def test_same_seed_same_town_bit_for_bit():
    for seed in (0, 7, 123456):
        a, b = generate(seed), generate(seed)
        assert a == b
        (na, la), (nb, lb) = build_town(a), build_town(b)
        pa = np.concatenate([np.asarray(na.get_lane(i).position(1.0, 0.0)) for i in sorted(la.lane_kind)])
        pb = np.concatenate([np.asarray(nb.get_lane(i).position(1.0, 0.0)) for i in sorted(lb.lane_kind)])
        assert pa.tobytes() == pb.tobytes()
        assert np.array_equal(la.buildings, lb.buildings) and np.array_equal(la.signal_offsets, lb.signal_offsets)


def test_different_seeds_give_different_towns():
    descs = [descriptor(generate(s)) for s in range(60)]
    for i in range(len(descs)):
        for j in range(i + 1, len(descs)):
            assert layout_match(descs[i], descs[j]) < MATCH_SHARE, (i, j)


def test_every_family_in_100_seeds_and_naming_a_family_forces_it():
    fams = Counter(generate(s).extra["family"] for s in range(100))
    assert set(fams) == set(FAMILIES), fams
    assert set(fams.values()) == {20}, fams  # every block of five seeds holds each family once
    for fam in FAMILIES:
        spec = generate(3, fam)
        assert spec.extra["family"] == fam and spec.name == f"gen:3:{fam}"


def test_generator_version_is_recorded_in_the_town():
    m = get_town("gen:4")
    assert m.layout.generator == GENERATOR_VERSION == town_spec("gen:4").extra["generator"]
    assert get_town("town05").layout.generator == ""


def test_every_kind_of_junction_control_occurs():
    """Lights, all-way stops on 1-, 2- and 3-lane roads, uncontrolled T-junctions, roundabouts."""
    seen: set[tuple] = set()
    for s in range(60):
        spec = generate(s)
        lanes = {n.name: [] for n in spec.nodes}
        for r in spec.roads:
            lanes[r.a].append(max(r.lanes_ab, r.lanes_ba))
            lanes[r.b].append(max(r.lanes_ab, r.lanes_ba))
        for n in spec.nodes:
            if len(lanes[n.name]) >= 3:
                seen.add((n.control, max(lanes[n.name]) if n.control == "stop" else len(lanes[n.name]) if n.control == "none" else 0))
    assert {("signal", 0), ("stop", 1), ("stop", 2), ("stop", 3), ("none", 3)} <= seen, seen


def test_presets_pass_the_map_checks():
    for name in PRESETS:
        assert map_problems(town_spec(name), get_town(name)) == [], name


def test_generated_towns_pass_the_map_checks():
    bad = {}
    for s in CHECKED_SEEDS:
        spec = generate(s)
        net, layout = build_town(spec)
        from_spec = get_town(f"gen:{s}") if s < 5 else None  # the cached path too, on a few
        problems = map_problems(spec, from_spec if from_spec is not None else _compile(net, layout))
        if problems:
            bad[s] = (spec.extra["family"], problems[:2])
    assert not bad, bad


def _compile(net, layout) -> CompiledMap:
    return CompiledMap(net, layout)


def test_map_checks_catch_a_broken_town():
    """The checks fail on towns built wrong: a one-way loop that cannot be left, overlapping junctions."""
    nodes = [NodeSpec("a", 0, 0), NodeSpec("b", 200, 0), NodeSpec("c", 200, 200), NodeSpec("d", 0, 200, "none"),
             NodeSpec("e", 400, 0, "none"), NodeSpec("f", 400, 200, "none")]
    roads = [RoadSpec("a", "b", 1, 1), RoadSpec("b", "c", 1, 1), RoadSpec("c", "d", 1, 1), RoadSpec("d", "a", 1, 1),
             RoadSpec("b", "e", 1, 0), RoadSpec("e", "f", 1, 0), RoadSpec("f", "c", 0, 1)]  # f->c points the wrong way
    spec = TownSpec("broken", "", nodes, roads)
    net, layout = build_town(spec)
    problems = map_problems(spec, _compile(net, layout))
    assert any("strongly connected" in p for p in problems), problems
    close = TownSpec("close", "", [NodeSpec("a", 0, 0), NodeSpec("b", 30, 0), NodeSpec("c", 30, 200), NodeSpec("d", 0, 200)],
                     [RoadSpec("a", "b", 2, 2), RoadSpec("b", "c", 2, 2), RoadSpec("c", "d", 2, 2), RoadSpec("d", "a", 2, 2),
                      RoadSpec("a", "c", 1, 1)])
    net, layout = build_town(close)
    assert any("apart" in p for p in map_problems(close, _compile(net, layout)))


def test_one_way_lanes_stay_on_their_paved_width():
    spec = generate(1, "oneway")
    m = get_town("gen:1:oneway")
    pos = {n.name: np.array([n.x, n.y]) for n in spec.nodes}
    for r in spec.roads:
        if r.lanes_ab and r.lanes_ba:
            continue
        a, b, n = (r.a, r.b, r.lanes_ab) if r.lanes_ab else (r.b, r.a, r.lanes_ba)
        d = (pos[b] - pos[a]) / np.linalg.norm(pos[b] - pos[a])
        right = np.array([-d[1], d[0]])
        for k in range(n):
            lane = m.network.get_lane((f"{a}>{b}:s", f"{a}>{b}:e", k))
            lateral = float(np.dot(np.asarray(lane.position(0.0, 0.0)) - pos[a], right))
            assert abs(lateral) <= n * spec.lane_width / 2.0, (r, k, lateral)


def test_town05_stays_unseen():
    ref = descriptor(PRESETS["town05"]())
    # the descriptor recognises town05 moved, rotated and jittered ...
    rng = np.random.default_rng(0)
    t5 = PRESETS["town05"]()
    moved = TownSpec("copy", "", [NodeSpec(n.name, -n.y + 900 + rng.uniform(-6, 6), n.x - 50 + rng.uniform(-6, 6), n.control)
                                  for n in t5.nodes], t5.roads)
    assert layout_match(descriptor(moved), ref) >= MATCH_SHARE
    assert heldout_of("town05") == "town05"
    # ... and no other preset, nor any of 1000 generated towns
    for name in ("town01", "town02", "town03", "town04", "town06"):
        assert heldout_of(name) is None, name
    attempts = Counter()
    for s in range(1000):
        spec = generate(s)
        attempts[spec.extra["attempt"]] += 1
        assert layout_match(descriptor(spec), ref) < MATCH_SHARE, s


def test_routes_generate_and_check_on_generated_towns():
    """Routes with their LB-1.0 scenarios on 20 generated towns pass the suite checks."""
    specs = [(f"gen:{s}", 300.0, 700.0) for s in range(20)]
    routes, scenarios = generate_routes("gen_test", specs, seed=5)
    assert [r.town for r in routes] == [t for t, _, _ in specs]
    kinds = Counter()
    for r in routes:
        assert 300.0 <= r.length <= 700.0
        check_planned_route(r, scenarios[r.id], f"gen_test route {r.id}")
        kinds.update(sc.type for sc in scenarios[r.id])
    assert len(kinds) >= 4, kinds


@pytest.mark.parametrize("bad, needle", [("gen:abc", "'abc'"), ("gen:-1", "'-1'"), ("gen:3:nosuchfamily", "'nosuchfamily'"),
                                         ("gen:", "''"), ("gen:1:grid:x", "gen:1:grid:x"), ("town9", "'town9'")])
def test_bad_town_names_are_one_line_errors_naming_the_value(bad, needle):
    with pytest.raises(ValueError) as e:
        get_town(bad)
    assert needle in str(e.value) and "\n" not in str(e.value)


def test_names_canonical_and_ranges():
    assert check_town_name("gen:007") == "gen:7"
    assert get_town("gen:007") is get_town("gen:7")
    assert expand_towns("town01,gen:3-5,gen:9:ring") == ["town01", "gen:3", "gen:4", "gen:5", "gen:9:ring"]
    with pytest.raises(ValueError, match="gen:5-3"):
        expand_towns("gen:5-3")


def test_public_suites_keep_their_digests():
    bm = load_benchmarks()
    pinned = {"town05_long": "5da436f834d1bac2", "longest6": "f66bd18a3585a83c", "smoke": "48cc286cda0f2c85"}
    assert {n: suite_digest(bm.suite(n)) for n in pinned} == pinned


def test_routes_cli_on_a_generated_town_loads_as_a_suite_that_passes_check_suite(tmp_path):
    """``routes generate --town gen:17 --n 4 --seed 3 --out DIR`` writes a suite a benchmarks YAML can use,
    the same bytes twice; bad lengths and a missing --out are one-line errors."""
    import textwrap

    from typer.testing import CliRunner

    from tt_cli.routes import routes_app
    from tt_envs.leaderboard.benchmarks import load_benchmarks
    from tt_leaderboard.runner import check_suite

    runner = CliRunner()
    args = ["generate", "--town", "gen:17", "--n", "4", "--seed", "3", "--length", "300-700", "--out", str(tmp_path)]
    assert runner.invoke(routes_app, args).exit_code == 0
    first = (tmp_path / "routes_gen_17.xml").read_bytes()
    assert runner.invoke(routes_app, args).exit_code == 0
    assert (tmp_path / "routes_gen_17.xml").read_bytes() == first
    (tmp_path / "bench.yaml").write_text(textwrap.dedent("""
        version: 1
        suites:
          mine:
            towns: [gen:17]
            routes: routes_gen_17.xml
            scenarios: scenarios_gen_17.json
            traffic: {vehicles: default, pedestrians: default}
            repetitions: 1
            seeds: 0
            training: true
    """))
    suite = load_benchmarks(tmp_path / "bench.yaml").suite("mine")
    assert len(suite.route_defs) == 4 and all(300.0 <= r.length <= 700.0 for r in suite.route_defs)
    assert sum(len(v) for v in suite.scenario_defs.values()) > 0
    check_suite(suite)
    bad = runner.invoke(routes_app, ["generate", "--town", "gen:17", "--length", "700-300", "--out", str(tmp_path)])
    assert bad.exit_code == 2 and "--length" in bad.output and "'700-300'" in bad.output
    bad = runner.invoke(routes_app, ["generate", "--town", "gen:x", "--out", str(tmp_path)])
    assert bad.exit_code == 2 and "'x'" in bad.output
