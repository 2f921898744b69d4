"""``compare_results`` / ``thinktwice compare``: two runs of one suite, paired by (route, repetition).

The run folders are written the way ``eval --out`` writes them: each record starts as a real
:meth:`RouteScorer.finish` record with the runner's provenance (:func:`tt_leaderboard.route._provenance`),
its scores and infractions set by hand, written by :func:`write_record` under its :attr:`Job.filename`,
with ``results.json`` / ``summary.md`` from :func:`write_results`."""

from __future__ import annotations

import copy
import json
from types import SimpleNamespace

import numpy as np
import pytest

from teacher.tools.diagnose import summarize
from tt_cli.main import main
from tt_envs.leaderboard.rules import Rules
from tt_envs.leaderboard.scoring import INFRACTION_KEYS, RouteScorer, aggregate
from tt_envs.route.planning import DenseRoute
from tt_leaderboard import Job, RecordMismatchError, compare_results, load_run, write_record, write_results
from tt_leaderboard.route import _provenance

ROUTES = ("0", "1", "2")
T_975_2DF = 4.302652729911275  # Student t, 2 degrees of freedom, 97.5 % quantile (tables)


def _skeleton() -> dict:
    n = 1001  # a straight 1000 m route
    route = DenseRoute(xy=np.c_[np.arange(n, dtype=float), np.zeros(n)], yaw=np.zeros(n), option=np.zeros(n, np.int64),
                       lane=np.zeros(n, np.int64), s_along=np.arange(n, dtype=float), keypoint_index=np.array([0, n - 1]))
    return RouteScorer(Rules(), route, "0").finish()


SKELETON = _skeleton()


def _record(k: int, rep: int, ds: float, rc: float = 100.0, infractions: dict[str, int] | None = None,
            suite: str = "val", agent: str = "roach") -> dict:
    rec = copy.deepcopy(SKELETON)
    job = Job(rep * len(ROUTES) + k, ROUTES[k], rep, 1000 + rep)
    rec.update(route_id=job.route_id, index=job.index, status="Completed" if rc == 100.0 else "Failed - Agent got blocked")
    rec["scores"] = {"score_route": rc, "score_penalty": ds / rc, "score_composed": ds}
    for kind, count in (infractions or {}).items():
        rec["infractions"][kind] = [f"{kind} {i}" for i in range(count)]
    rec["meta"].update(_provenance(SimpleNamespace(name=suite, digest=lambda: "suite-digest"), job,
                                   SimpleNamespace(name=agent, config={"checkpoint": "x.zip"})))
    return rec


def _write_run(folder, records: list[dict]):
    for rec in records:
        write_record(folder, Job(rec["index"], rec["route_id"], rec["meta"]["repetition"], rec["meta"]["seed"]).filename, rec)
    write_results(folder, aggregate(records, len(records)))
    return folder


#: A: DS 50 / 40 / 70 (RC 100 / 80 / 100); B: DS 60 / 60 / 100 (RC 100): DS differences 10, 20, 30
A_RECORDS = [_record(0, 0, 50.0, infractions={"collisions_vehicle": 1, "red_light": 1}),
             _record(1, 0, 40.0, rc=80.0, infractions={"collisions_vehicle": 2}),
             _record(2, 0, 70.0, infractions={"stop_infraction": 1})]
B_RECORDS = [_record(0, 0, 60.0), _record(1, 0, 60.0, infractions={"collisions_layout": 1}), _record(2, 0, 100.0)]


@pytest.fixture
def runs(tmp_path):
    return _write_run(tmp_path / "a", A_RECORDS), _write_run(tmp_path / "b", B_RECORDS)


def test_the_folders_are_what_eval_writes(runs):
    a, _ = runs
    assert sorted(p.name for p in (a / "records").iterdir()) == ["0000_route0_rep0.json", "0001_route1_rep0.json", "0002_route2_rep0.json"]
    run = load_run(a)
    assert (run["format"], run["agent"], run["suite"], len(run["records"])) == ("eval", "roach", "val", 3)
    assert run["records"][1]["infractions"] == {k: 2 if k == "collisions_vehicle" else 0 for k in INFRACTION_KEYS}


def test_paired_differences_by_hand(runs):
    res = compare_results(*runs)
    assert res["paired"] == 3 and res["warnings"] == [] and res["only_a"] == res["only_b"] == []
    ds = res["metrics"]["DS"]
    assert ds["mean_a"] == pytest.approx(160 / 3) and ds["mean_b"] == pytest.approx(220 / 3)
    assert ds["mean_diff"] == pytest.approx(20.0) and ds["se"] == pytest.approx(10 / np.sqrt(3))  # 5.774
    assert ds["se"] == pytest.approx(5.774, abs=1e-3)
    assert ds["ci95"] == pytest.approx([20 - T_975_2DF * 10 / np.sqrt(3), 20 + T_975_2DF * 10 / np.sqrt(3)])  # [-4.84, 44.84]
    assert (ds["b_better"], ds["b_worse"], ds["equal"]) == (3, 0, 0)
    rc = res["metrics"]["RC"]  # differences 0, 20, 0
    assert rc["mean_diff"] == pytest.approx(20 / 3) and rc["se"] == pytest.approx(20 / 3)
    assert (rc["b_better"], rc["b_worse"], rc["equal"]) == (1, 0, 2)
    is_ = res["metrics"]["IS"]  # 0.5 / 0.5 / 0.7 against 0.6 / 0.6 / 1.0
    assert is_["mean_diff"] == pytest.approx(1 / 6) and is_["se"] == pytest.approx(0.2 / np.sqrt(3) / np.sqrt(3))
    assert res["interval"] == {"level": 0.95, "method": "Student t", "df": 2}
    assert [(p["route"], p["repetition"], p["diff"]) for p in res["pairs"]] == [("0", 0, 10.0), ("1", 0, 20.0), ("2", 0, 30.0)]


def test_infraction_totals_and_per_km(runs):
    inf = compare_results(*runs)["infractions"]
    assert list(inf["kinds"]) == list(INFRACTION_KEYS)  # every kind the records carry, as they spell them
    assert inf["driven_km_a"] == pytest.approx(2.8) and inf["driven_km_b"] == pytest.approx(3.0)  # RC/100 x 1 km each
    k = inf["kinds"]
    assert (k["collisions_vehicle"]["a"], k["collisions_vehicle"]["b"], k["collisions_vehicle"]["diff"]) == (3, 0, -3)
    assert k["collisions_vehicle"]["a_per_km"] == pytest.approx(3 / 2.8)
    assert (k["red_light"]["a"], k["stop_infraction"]["a"], k["collisions_layout"]["b"]) == (1, 1, 1)
    assert k["collisions_layout"]["b_per_km"] == pytest.approx(1 / 3.0)
    assert k["collisions_pedestrian"] == {"a": 0, "b": 0, "diff": 0, "a_per_km": 0.0, "b_per_km": 0.0}


def test_the_command_prints_the_comparison(runs, capsys):
    assert main(["compare", str(runs[0]), str(runs[1]), "--per-route"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert "paired records: 3 (by route, repetition)" in lines
    ds = next(x for x in lines if x.startswith("DS "))
    assert ds.split() == ["DS", "53.33", "73.33", "+20.00", "5.77", "[-4.84,", "+44.84]", "3", "/", "0", "/", "0"]
    assert "95% CI (t, 2 df)" in out
    assert next(x for x in lines if x.startswith("collisions_vehicle")).split() == ["collisions_vehicle", "3", "0", "-3", "1.071", "0.000"]
    assert "driven km: A 2.800, B 3.000 (sum of RC/100 x route length)" in lines
    assert lines[-3:] == [f"{r:<12}{0:>4}{a:>9.2f}{b:>9.2f}{b - a:>+9.2f}" for r, a, b in (("0", 50, 60), ("1", 40, 60), ("2", 70, 100))]


def test_json_parses_and_holds_the_same_numbers(runs, capsys):
    assert main(["compare", str(runs[0]), str(runs[1]), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    want = compare_results(*runs)
    want.pop("pairs")  # only with --per-route
    assert doc == json.loads(json.dumps(want))
    assert main(["compare", str(runs[0]), str(runs[1]), "--json", "--per-route"]) == 0
    assert [p["diff"] for p in json.loads(capsys.readouterr().out)["pairs"]] == [10.0, 20.0, 30.0]


def test_differing_records_are_refused_naming_them_or_compared_in_common(tmp_path, runs, capsys):
    a = _write_run(tmp_path / "a2", A_RECORDS[:2])  # route 2 never finished
    b = _write_run(tmp_path / "b2", B_RECORDS + [_record(k, 1, 10.0) for k in range(3)])  # a second repetition
    with pytest.raises(RecordMismatchError, match="different records"):
        compare_results(a, b)
    assert main(["compare", str(a), str(b)]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert (f"error: compare: A and B hold different records (route, repetition): A ({a}) holds 2 records and B ({b}) 6; "
            "only in A: none; only in B: route 2 rep 0, route 0 rep 1, route 1 rep 1, route 2 rep 1. "
            "--common compares the 2 records both hold") in err
    assert main(["compare", str(a), str(b), "--common", "--json"]) == 0
    cap = capsys.readouterr()
    doc = json.loads(cap.out)
    assert doc["paired"] == 2 and doc["metrics"]["DS"]["mean_diff"] == pytest.approx(15.0)
    assert doc["only_b"] == [{"route": "2", "repetition": 0}] + [{"route": r, "repetition": 1} for r in ROUTES]
    assert " ".join(cap.err.split()).startswith("warning: comparing only the 2 records both hold: A (")
    assert doc["warnings"] and doc["warnings"][0].startswith("comparing only the 2 records both hold")


def test_another_suite_is_refused(tmp_path, runs, capsys):
    other = _write_run(tmp_path / "other", [_record(k, 0, 50.0, suite="val_long") for k in range(3)])
    assert main(["compare", str(runs[0]), str(other)]) == 2
    err = " ".join(capsys.readouterr().err.split())
    assert f"A ({runs[0]}) is a run of suite 'val' and B ({other}) of suite 'val_long'" in err


def test_bad_paths_are_one_clear_error(tmp_path, runs, capsys):
    missing = tmp_path / "nope"
    assert main(["compare", str(runs[0]), str(missing)]) == 2
    assert f"error: compare: {missing}: no such file or folder" in " ".join(capsys.readouterr().err.split())
    (tmp_path / "empty").mkdir()
    assert main(["compare", str(tmp_path / "empty"), str(runs[1])]) == 2
    assert f"error: compare: {tmp_path / 'empty'}: no records/ folder" in " ".join(capsys.readouterr().err.split())
    (tmp_path / "x.json").write_text("[1, 2]")
    assert main(["compare", str(runs[0]), str(tmp_path / "x.json")]) == 2
    assert f"{tmp_path / 'x.json'}: neither a folder written by thinktwice eval --out" in " ".join(capsys.readouterr().err.split())


def test_a_results_json_and_a_diagnose_report_compare_like_the_folder(tmp_path, runs):
    a, b = runs
    folder = compare_results(a, b)
    assert compare_results(a / "results.json", b)["metrics"] == folder["metrics"]
    # teacher diagnose --out: diagnose_suite's document, its routes as diagnose_route returns them
    routes = [{"route": r["route_id"], "repetition": r["meta"]["repetition"], "scores": r["scores"], "length_m": 1000.0,
               "status": r["status"], "collisions": [], "stalls": []} for r in B_RECORDS]
    doc = {"suite": "val", "agent": "roach", "agent_config": {"checkpoint": "b.zip"}, "expert_config": {}, "window_s": 3.0,
           "stall_s": 10.0, "summary": summarize(routes), "routes": routes}
    (tmp_path / "diag.json").write_text(json.dumps(doc, indent=1))
    res = compare_results(a, tmp_path / "diag.json")
    assert res["b"]["format"] == "diagnose" and res["metrics"] == folder["metrics"]
    assert res["infractions"] is None and "before its records kept infraction counts" in res["infractions_note"]
    # a report whose records keep the leaderboard record's counts (diagnose_route since it keeps them)
    for route, rec in zip(routes, B_RECORDS):
        route["infractions"] = {k: len(v) for k, v in rec["infractions"].items()}
    (tmp_path / "diag.json").write_text(json.dumps(doc, indent=1))
    res = compare_results(a, tmp_path / "diag.json")
    assert res["infractions_note"] is None and res["infractions"] == folder["infractions"]
    routes[0]["infractions"] = {"red_light": -1}
    (tmp_path / "diag.json").write_text(json.dumps(doc, indent=1))
    with pytest.raises(ValueError, match=r"routes\[0\]: its infractions are not counts per kind"):
        compare_results(a, tmp_path / "diag.json")


def test_one_pair_has_no_standard_error(tmp_path, capsys):
    a, b = _write_run(tmp_path / "a1", A_RECORDS[:1]), _write_run(tmp_path / "b1", B_RECORDS[:1])
    ds = compare_results(a, b)["metrics"]["DS"]
    assert (ds["mean_diff"], ds["se"], ds["ci95"]) == (10.0, None, None)
    assert main(["compare", str(a), str(b)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert next(x for x in lines if x.startswith("DS ")).split() == ["DS", "50.00", "60.00", "+10.00", "-", "-", "(one", "pair)",
                                                                    "1", "/", "0", "/", "0"]
    assert next(x for x in lines if x.startswith("collisions_pedestrian")).split()[:4] == ["collisions_pedestrian", "0", "0", "0"]
