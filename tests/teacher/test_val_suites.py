"""teacher.val_suites: the validation suites are training towns only; the long one regenerates byte for byte."""

from __future__ import annotations

from pathlib import Path


def test_teacher_validation_suites_are_training_towns_and_the_long_one_regenerates(tmp_path):
    from teacher.val_suites import DATA_DIR, LENGTH_M, LONG_SUITE, write_long
    from tt_envs.leaderboard.benchmarks import load_benchmarks
    from tt_envs.towns import TRAINING_TOWNS

    bench = load_benchmarks(Path(__file__).resolve().parents[2] / "teacher" / "configs" / "benchmarks_teacher.yaml")
    for name in ("teacher_val", LONG_SUITE):
        towns = {rd.town for rd in bench.suite(name).route_defs}
        assert towns == set(TRAINING_TOWNS), (name, towns)
    long_routes = bench.suite(LONG_SUITE).route_defs
    assert len(long_routes) == 12 and all(LENGTH_M[0] <= rd.length <= LENGTH_M[1] for rd in long_routes)
    # the packaged files are exactly what the generator writes (deterministic, not hand-edited)
    for f in write_long(tmp_path):
        assert f.read_bytes() == (DATA_DIR / f.name).read_bytes(), f.name
