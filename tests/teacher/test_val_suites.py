"""teacher.val_suites: the validation suites are training towns only, regenerate byte for byte, and keep
their routes when a training town joins (appended)."""

from __future__ import annotations

from pathlib import Path

#: digests of teacher_val's 8 and teacher_val_long's 12 routes in town01/03/04/06, taken before town02
#: joined the training towns (every score published before then is on these routes)
SHORT_PREFIX_DIGEST = "185008cc76b72d8b"
LONG_PREFIX_DIGEST = "4af427b15bdc087d"


def test_teacher_validation_suites_are_training_towns_and_the_long_one_regenerates(tmp_path):
    from teacher.val_suites import DATA_DIR, LENGTH_M, LONG_SUITE, write_long, write_short
    from tt_envs.leaderboard.benchmarks import load_benchmarks
    from tt_envs.towns import TRAINING_TOWNS

    bench = load_benchmarks(Path(__file__).resolve().parents[2] / "teacher" / "configs" / "benchmarks_teacher.yaml")
    for name in ("teacher_val", LONG_SUITE):
        towns = {rd.town for rd in bench.suite(name).route_defs}
        assert towns == set(TRAINING_TOWNS), (name, towns)
    long_routes = bench.suite(LONG_SUITE).route_defs
    assert len(long_routes) == 3 * len(TRAINING_TOWNS) and all(LENGTH_M[0] <= rd.length <= LENGTH_M[1] for rd in long_routes)
    # the packaged files are exactly what the generator writes (deterministic, not hand-edited)
    for f in (*write_short(tmp_path), *write_long(tmp_path)):
        assert f.read_bytes() == (DATA_DIR / f.name).read_bytes(), f.name


def test_teacher_val_keeps_its_first_routes_when_town02_joined():
    """town02 became a training town after teacher_val's scores were published: its routes come after the
    8 of town01/03/04/06, which stay the same routes (ids, towns, keypoints pinned by digest)."""
    import hashlib

    import numpy as np

    from teacher.val_suites import generate_long, generate_short

    def digest(routes):
        h = hashlib.sha256()
        for rd in routes:
            h.update(f"{rd.id}|{rd.town}|".encode())
            h.update(np.round(rd.keypoints, 3).tobytes())
        return h.hexdigest()[:16]

    short, _ = generate_short()
    long_, _ = generate_long()
    assert [rd.id for rd in short][:8] == [f"{t}_{i}" for t in ("town01", "town03", "town04", "town06") for i in (48, 49)]
    assert [rd.town for rd in short][8:] == ["town02", "town02"]
    assert [rd.town for rd in long_][12:] == ["town02"] * 3
    assert (digest(short[:8]), digest(long_[:12])) == (SHORT_PREFIX_DIGEST, LONG_PREFIX_DIGEST)
