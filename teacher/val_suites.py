"""Files of the teacher's validation suites ``teacher_val`` and ``teacher_val_long`` (training towns only,
never town05).

``teacher_val`` (the held-out routes 48-49 of each ``train_<town>`` suite, 200-600 m) scores a
checkpoint in ~45 s, which makes it the per-iteration evaluation of a run, but its routes are short:
the driving score multiplies one penalty per infraction, so what decides a 1-2 km route (the
``town05_long`` lengths) is the infraction rate per km, which 8 short routes estimate poorly (a
checkpoint's teacher_val DS swung by +-30 between DAgger iterations). ``teacher_val_long`` has
:data:`ROUTES_PER_TOWN` routes of :data:`LENGTH_M` in each training town, with scenarios, for
re-scoring a run's best few checkpoints before one is shipped.

Both are built town by town in :data:`TRAINING_TOWNS` order, so a town that joins the training towns
(town02 did) appends its routes and leaves the earlier routes, ids and scores comparable.

    python -m teacher.val_suites      # (re)writes teacher/configs/data/*_teacher_val*.*
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from tt_envs.towns import TRAINING_TOWNS
from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_envs.leaderboard.generate import DEFAULT_SEED, generate_routes, generate_suite
from tt_envs.leaderboard.routes_io import RouteDef, ScenarioDef, save_routes, save_scenarios

__all__ = ["TEACHER_BENCHMARKS", "benchmarks_for", "SHORT_SUITE", "HOLDOUT", "LONG_SUITE", "LENGTH_M", "ROUTES_PER_TOWN", "DATA_DIR",
           "generate_short", "generate_long", "write_short", "write_long"]

#: The benchmarks file of the teacher's validation suites (teacher_val, teacher_val_long).
TEACHER_BENCHMARKS = Path(__file__).resolve().parent / "configs" / "benchmarks_teacher.yaml"



def benchmarks_for(suite: str, benchmarks: str | Path | None = None) -> Path | None:
    """The benchmarks file to score ``suite`` with: ``benchmarks`` when given, else
    :data:`TEACHER_BENCHMARKS` for the suites it holds (``teacher_val``, ``teacher_val_long``), else None
    (the package's ``benchmarks.yaml``)."""
    if benchmarks is not None:
        return Path(benchmarks)
    return TEACHER_BENCHMARKS if suite in load_benchmarks(TEACHER_BENCHMARKS).suites else None


SHORT_SUITE = "teacher_val"
#: the last routes of each ``train_<town>`` suite that form ``teacher_val``; the teacher's env and the
#: collection never drive them (``EnvConfig.suite_holdout``, ``CollectConfig.suite_holdout``)
HOLDOUT = 2
LONG_SUITE = "teacher_val_long"
LENGTH_M = (1000.0, 2000.0)
ROUTES_PER_TOWN = 3
DATA_DIR = Path(__file__).resolve().parent / "configs" / "data"


def generate_short(seed: int = DEFAULT_SEED) -> tuple[list[RouteDef], dict[str, list[ScenarioDef]]]:
    """The last :data:`HOLDOUT` routes of each training suite, with their scenarios, as ``<town>_<id>``."""
    routes: list[RouteDef] = []
    scenarios: dict[str, list[ScenarioDef]] = {}
    for town in TRAINING_TOWNS:
        defs, scen = generate_suite(f"train_{town}", seed)
        for rd in defs[-HOLDOUT:]:
            rid = f"{town}_{rd.id}"
            routes.append(dataclasses.replace(rd, id=rid))
            scenarios[rid] = scen.get(rd.id, [])
    return routes, scenarios


def write_short(out_dir: str | Path = DATA_DIR, seed: int = DEFAULT_SEED) -> tuple[Path, Path]:
    routes, scenarios = generate_short(seed)
    out = Path(out_dir)
    return (save_routes(out / f"routes_{SHORT_SUITE}.xml", routes, suite=SHORT_SUITE, seed=seed),
            save_scenarios(out / f"scenarios_{SHORT_SUITE}.json", scenarios, suite=SHORT_SUITE, seed=seed))


def generate_long(seed: int = DEFAULT_SEED) -> tuple[list[RouteDef], dict[str, list[ScenarioDef]]]:
    specs = [(town, *LENGTH_M) for town in TRAINING_TOWNS for _ in range(ROUTES_PER_TOWN)]
    return generate_routes(LONG_SUITE, specs, seed)


def write_long(out_dir: str | Path = DATA_DIR, seed: int = DEFAULT_SEED) -> tuple[Path, Path]:
    routes, scenarios = generate_long(seed)
    out = Path(out_dir)
    return (save_routes(out / f"routes_{LONG_SUITE}.xml", routes, suite=LONG_SUITE, seed=seed),
            save_scenarios(out / f"scenarios_{LONG_SUITE}.json", scenarios, suite=LONG_SUITE, seed=seed))


if __name__ == "__main__":
    for p in (*write_short(), *write_long()):
        print(p)
