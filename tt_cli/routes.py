"""``thinktwice routes``: generate the benchmark route/scenario files and draw a route to PNG.

``generate --suite NAME|all [--seed S] [--out DIR]`` writes ``routes_<suite>.xml`` and
``scenarios_<suite>.json`` (default: the packaged ``tt_envs/leaderboard/data/``; same seed, same
bytes); ``generate --town gen:17 --n 50 --seed S --out DIR`` does the same for routes on any town, with
the LB 1.0 scenarios wherever its layout allows them. ``show --suite NAME --route ID --out route.png`` draws the route over its town with its
scenario triggers labelled. :mod:`tt_cli.main` mounts :data:`routes_app` as ``routes``.
"""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from tt_envs.leaderboard.benchmarks import BenchmarkError, load_benchmarks
from tt_envs.leaderboard.generate import (DEFAULT_SEED, SUITE_NAMES, TRAINING_RANGE_M, TRAINING_ROUTES, generate_routes,
                                          generate_suite)
from tt_envs.leaderboard.routes_io import (DATA_DIR, SCENARIO_TYPES, plan_route_def, save_routes, save_scenarios,
                                           suite_filenames)
from tt_envs.progress import ProgressCallback
from tt_envs.towns import check_town_name, get_town

routes_app = typer.Typer(help="Benchmark routes and scenarios: generate the files, draw a route.", no_args_is_help=True)
console = Console()

#: BGR colours
_ROUTE_BGR = (255, 0, 255)
_START_BGR = (60, 220, 60)
_END_BGR = (40, 40, 240)
_SCENARIO_BGR = {
    1: (255, 200, 0),
    2: (0, 165, 255),
    3: (180, 105, 255),
    4: (0, 255, 255),
    7: (0, 0, 255),
    8: (255, 255, 0),
    9: (0, 255, 128),
    10: (255, 128, 128),
}
_CONTROL_BGR = {1: (0, 200, 230), 2: (40, 40, 200)}


@routes_app.command()
def generate(
    suite: str = typer.Option("all", "--suite", help=f"suite name or 'all' ({', '.join(SUITE_NAMES)})"),
    seed: int = typer.Option(DEFAULT_SEED, "--seed", help="generation seed"),
    out: Path | None = typer.Option(None, "--out", help="output folder (default: the packaged data folder)"),
    town: str | None = typer.Option(None, "--town", help="instead of --suite: routes on this town (town01, gen:17, ...)"),
    n: int = typer.Option(TRAINING_ROUTES, "--n", min=1, help="with --town: number of routes"),
    length: str = typer.Option(f"{TRAINING_RANGE_M[0]:.0f}-{TRAINING_RANGE_M[1]:.0f}", "--length",
                               help="with --town: route length range MIN-MAX in metres"),
    name: str | None = typer.Option(None, "--name", help="with --town: suite name of the files (default: the town, ':' as '_')"),
) -> None:
    """Generate the routes XML and scenario JSON of one suite (or all), or of ``--n`` routes on any
    ``--town``, deterministically (same seed, same bytes)."""
    table = Table("suite", "routes", "min m", "mean m", "max m", "scenarios", "files")
    folder = out if out is not None else DATA_DIR
    if town is not None:
        try:
            town = check_town_name(town)
            lo, hi = _length_range(length)
        except ValueError as e:
            console.print(f"[red]{e}[/red]")
            raise typer.Exit(2) from None
        if out is None:
            console.print("[red]--town: give --out (the packaged folder holds the benchmark suites only)[/red]")
            raise typer.Exit(2)
        label = name or town.replace(":", "_")
        with ProgressCallback(f"routes of {label}", "routes") as bar:
            routes, scen = generate_routes(label, [(town, lo, hi)] * n, seed, bar)
        _write(table, folder, label, routes, scen, seed)
    else:
        names = list(SUITE_NAMES) if suite == "all" else [suite]
        unknown = [x for x in names if x not in SUITE_NAMES]
        if unknown:
            console.print(f"[red]unknown suite {unknown[0]!r}; known suites: {', '.join(SUITE_NAMES)}, all[/red]")
            raise typer.Exit(2)
        for label in names:
            with ProgressCallback(f"routes of {label}", "routes") as bar:
                routes, scen = generate_suite(label, seed, bar)
            _write(table, folder, label, routes, scen, seed)
    console.print(table)
    console.print(f"written to {folder}")


def _length_range(text: str) -> tuple[float, float]:
    lo, sep, hi = text.partition("-")
    try:
        a, b = float(lo), float(hi)
    except ValueError:
        a = b = float("nan")
    if not sep or not (0.0 < a < b):
        raise ValueError(f"--length: expected MIN-MAX metres with 0 < MIN < MAX, got {text!r}")
    return a, b


def _write(table: Table, folder: Path, label: str, routes, scen, seed: int) -> None:
    xml_name, json_name = suite_filenames(label)
    save_routes(folder / xml_name, routes, suite=label, seed=seed)
    save_scenarios(folder / json_name, scen, suite=label, seed=seed)
    lengths = np.array([r.length for r in routes])
    table.add_row(label, str(len(routes)), f"{lengths.min():.0f}", f"{lengths.mean():.0f}", f"{lengths.max():.0f}",
                  str(sum(len(v) for v in scen.values())), f"{xml_name}, {json_name}")


def render_route(cmap, dense, scenarios=(), title: str = "", pixels_per_meter: float | None = None) -> np.ndarray:
    """BGR image of ``cmap``'s lanes with ``dense`` (a DenseRoute) and its scenario triggers."""
    xmin, ymin, xmax, ymax = cmap.bounds
    ppm = pixels_per_meter or min(2.0, 2400.0 / max(xmax - xmin, ymax - ymin))
    w, h = int(np.ceil((xmax - xmin) * ppm)), int(np.ceil((ymax - ymin) * ppm))
    img = np.full((h, w, 3), 30, np.uint8)
    origin = np.array([xmin, ymin])

    def px(xy: np.ndarray) -> np.ndarray:
        return np.round((np.asarray(xy, float) - origin) * ppm).astype(np.int32)

    for poly in cmap.lane_polygons():
        cv2.fillPoly(img, [px(poly)], (85, 85, 85), lineType=cv2.LINE_AA)
    for k in range(cmap.num_lanes):
        if not cmap.lane_is_connector[k]:
            cv2.polylines(img, [px(cmap.lane_polyline(k))], False, (120, 120, 120), 1, cv2.LINE_AA)
    for c, r, ctl in zip(cmap.junction_center, cmap.junction_radius, cmap.junction_control):
        if int(ctl) in _CONTROL_BGR:
            cv2.circle(img, tuple(int(v) for v in px(c)), int(r * ppm), _CONTROL_BGR[int(ctl)], 1, cv2.LINE_AA)
    thick = max(2, int(round(1.5 * ppm)))
    cv2.polylines(img, [px(dense.xy)], False, _ROUTE_BGR, thick, cv2.LINE_AA)
    rad = max(5, int(round(4 * ppm)))
    font, fs, ft = cv2.FONT_HERSHEY_SIMPLEX, max(0.45, 0.3 * ppm), 1
    start, end = px(dense.xy[0]), px(dense.xy[-1])
    cv2.circle(img, tuple(int(v) for v in start), rad, _START_BGR, -1, cv2.LINE_AA)
    cv2.circle(img, tuple(int(v) for v in end), rad, _END_BGR, -1, cv2.LINE_AA)
    cv2.putText(img, "start", (int(start[0]) + rad + 2, int(start[1]) - rad), font, fs, _START_BGR, ft + 1, cv2.LINE_AA)
    cv2.putText(img, "end", (int(end[0]) + rad + 2, int(end[1]) - rad), font, fs, _END_BGR, ft + 1, cv2.LINE_AA)
    for k, s in enumerate(scenarios):
        p = px([s.x, s.y])
        col = _SCENARIO_BGR.get(s.type, (255, 255, 255))
        cv2.circle(img, (int(p[0]), int(p[1])), rad, (0, 0, 0), -1, cv2.LINE_AA)
        cv2.circle(img, (int(p[0]), int(p[1])), rad, col, 2, cv2.LINE_AA)
        cv2.putText(img, f"{k}:S{s.type}", (int(p[0]) + rad + 2, int(p[1]) + rad), font, fs, (0, 0, 0), ft + 2, cv2.LINE_AA)
        cv2.putText(img, f"{k}:S{s.type}", (int(p[0]) + rad + 2, int(p[1]) + rad), font, fs, col, ft, cv2.LINE_AA)
    # header and legend
    lines = [title] if title else []
    lines += [f"S{t} {name}" for t, name in SCENARIO_TYPES.items()]
    y = 22
    for i, text in enumerate(lines):
        col = (255, 255, 255) if i == 0 and title else _SCENARIO_BGR.get(int(text[1:].split()[0]), (255, 255, 255))
        cv2.putText(img, text, (10, y), font, 0.55, (0, 0, 0), 3, cv2.LINE_AA)
        cv2.putText(img, text, (10, y), font, 0.55, col, 1, cv2.LINE_AA)
        y += 20
    return img


@routes_app.command()
def show(
    suite: str = typer.Option(..., "--suite", help="suite name in the benchmarks file"),
    route: str = typer.Option(..., "--route", help="route id"),
    out: Path = typer.Option(Path("route.png"), "--out", help="PNG to write"),
    benchmarks: Path | None = typer.Option(None, "--benchmarks", help="benchmarks.yaml (default: the project's)"),
    ppm: float | None = typer.Option(None, "--ppm", help="pixels per metre (default: fit ~2400 px)"),
) -> None:
    """Draw one route of a suite over its town, scenario triggers labelled, to a PNG."""
    try:
        s = load_benchmarks(benchmarks).suite(suite)
        rdef = s.route(route)
    except (BenchmarkError, KeyError) as e:
        console.print(f"[red]{e.args[0] if isinstance(e, KeyError) else e}[/red]")
        raise typer.Exit(2) from e
    cmap = get_town(rdef.town)
    dense = plan_route_def(rdef, cmap)
    scen = s.scenario_defs.get(rdef.id, [])
    title = (
        f"{suite} route {rdef.id} | {rdef.town} | {dense.length:.0f} m | {rdef.weather} {rdef.daylight} | "
        f"{len(scen)} scenarios"
    )
    img = render_route(cmap, dense, scen, title, ppm)
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), img):
        console.print(f"[red]could not write {out} (use a .png name in a writable folder)[/red]")
        raise typer.Exit(1)
    console.print(f"wrote {out} ({img.shape[1]}x{img.shape[0]} px): {title}")


if __name__ == "__main__":
    routes_app()
