"""The ``thinktwice`` command line.

``towns`` lists the towns, ``town-png`` draws one, ``simulate`` runs a town's background traffic (and
a parked ego) and reports collisions, gridlock and speed, ``routes`` generates / draws the benchmark
routes, ``eval`` scores an agent on a suite (CARLA LB 1.0 rules), ``merge`` joins sharded runs.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import typer
from rich.console import Console
from rich.progress import track
from rich.table import Table

app = typer.Typer(help="thinktwice-gym: ThinkTwice / Roach / CARLA-LB-1.0 without CARLA.", no_args_is_help=True)
console = Console()


def _add_subapps() -> None:
    from tt_envs.leaderboard.cli_routes import routes_app

    app.add_typer(routes_app, name="routes", help="Generate and draw the benchmark route files.")
    from teacher.cli import teacher_app

    app.add_typer(teacher_app, name="teacher", help="Train, evaluate and export the Roach-like PPO teacher.")


_add_subapps()


@app.command()
def towns() -> None:
    """List the towns with their size and junction counts."""
    from tt_envs.towns import PRESETS, get_town

    table = Table("town", "lanes", "lane km", "junctions", "signals", "stop", "description")
    for name in sorted(PRESETS):
        m = get_town(name)
        table.add_row(
            name,
            str(m.num_lanes),
            f"{m.lane_length[~m.lane_is_connector].sum() / 1000:.1f}",
            str(len(m.layout.junctions)),
            str(int((m.junction_control == 1).sum())),
            str(int((m.junction_control == 2).sum())),
            m.layout.description,
        )
    console.print(table)


@app.command("town-png")
def town_png(town: str = typer.Argument(..., help="town name, e.g. town05"), out: Path = typer.Option(Path("town.png")), ppm: float = 1.5) -> None:
    """Draw a town (roads, markings) to a PNG."""
    import cv2

    from tt_envs.towns import get_town
    from tt_envs.world import static_layers

    m = _town_or_exit(town, get_town)
    layers = static_layers(m, ppm)
    img = np.zeros((*layers.road.shape, 3), np.uint8)
    img[layers.road > 0] = (80, 80, 80)
    img[layers.markings > 0] = (230, 230, 230)
    for b in m.static_boxes:
        from tt_envs.geometry import box_corners

        pts = ((box_corners(*[np.array([v]) for v in b])[0] - layers.origin_xy) * ppm).astype(np.int32)
        cv2.fillPoly(img, [pts], (60, 110, 160))
    cv2.imwrite(str(out), img)
    console.print(f"wrote {out} ({img.shape[1]}x{img.shape[0]} px)")


@app.command()
def simulate(
    town: str = typer.Option("town05", help="town name"),
    seconds: float = typer.Option(120.0, help="simulated seconds"),
    seed: int = typer.Option(0),
    vehicles: int | None = typer.Option(None, help="background vehicles (default: town density)"),
    pedestrians: int | None = typer.Option(None),
) -> None:
    """Run background traffic with a parked ego; report collisions, gridlock and throughput."""
    from tt_envs.geometry import pairwise_overlap_matrix
    from tt_envs.towns import get_town
    from tt_envs.world import World, WorldConfig

    _town_or_exit(town, get_town)
    world = World(WorldConfig(town=town, vehicles=vehicles, pedestrians=pedestrians))
    world.reset(seed)
    ticks = int(seconds * world.config.tick_hz)
    collisions, max_stopped = 0, 0.0
    t0 = time.perf_counter()
    for _ in track(range(ticks), description=f"simulating {town}"):
        world.step(0.0, 0.0, 1.0)
        ov = pairwise_overlap_matrix(world.fleet.boxes())
        collisions += int(np.triu(ov).sum())
        max_stopped = max(max_stopped, float(world.fleet.stopped_for.max(initial=0.0)))
    wall = time.perf_counter() - t0
    table = Table("metric", "value")
    table.add_row("vehicles / pedestrians", f"{world.fleet.n} / {world.crowd.n}")
    table.add_row("simulated s", f"{seconds:.0f}")
    table.add_row("vehicle-vehicle collisions (pair-ticks)", str(collisions))
    table.add_row("longest standstill (s)", f"{max_stopped:.1f}")
    table.add_row("mean speed now (m/s)", f"{world.fleet.v.mean():.2f}")
    table.add_row("ticks/s (incl. collision check)", f"{ticks / wall:.0f}")
    console.print(table)


@app.command("eval")
def eval_(
    agent: str = typer.Option(..., help="agent short name (autopilot, ...) or module:Class"),
    suite: str = typer.Option(..., help="suite name from benchmarks.yaml"),
    repetitions: int | None = typer.Option(None, help="override the suite's repetitions"),
    workers: int = typer.Option(1, help="parallel worker processes"),
    out: Path | None = typer.Option(None, help="folder for results.json, summary.md and records/"),
    resume: bool = typer.Option(False, help="skip the records already in --out"),
    shard: str | None = typer.Option(None, help="run shard i/n of the records, e.g. 0/4"),
    benchmarks: Path | None = typer.Option(None, help="benchmarks.yaml to use (default: the project's)"),
) -> None:
    """Score an agent on a suite under CARLA Leaderboard 1.0 rules."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    from tt_agents.registry import agent_factory
    from tt_envs.leaderboard.runner import run_suite

    sh = None
    if shard is not None:
        try:
            i, n = (int(v) for v in shard.split("/"))
        except ValueError as e:
            raise typer.BadParameter(f"--shard: expected i/n, got {shard!r}") from e
        sh = (i, n)
    t0 = time.perf_counter()
    with Progress("[progress.description]{task.description}", BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(), console=console) as bar:
        task = bar.add_task(f"{agent} on {suite}", total=None)
        results = run_suite(
            agent_factory(agent), suite, repetitions=repetitions, workers=workers, out=out, resume=resume, shard=sh,
            benchmarks_path=benchmarks, progress=lambda k, n: bar.update(task, completed=k, total=n),
        )
    _print_results(results, time.perf_counter() - t0)


@app.command()
def drive(
    agent: str = typer.Option(..., help="agent short name or module:Class"),
    suite: str = typer.Option(..., help="suite name from benchmarks.yaml"),
    route: str = typer.Option(..., help="route id within the suite"),
    repetition: int = typer.Option(0, help="repetition (selects the seed)"),
    video: Path | None = typer.Option(None, help="write the dashboard video here (.mp4)"),
    fps: int = typer.Option(10, help="video frames per second"),
) -> None:
    """Drive one route of a suite, optionally recording the dashboard to a video; print its score."""
    import cv2

    from tt_agents.registry import agent_factory
    from tt_envs.leaderboard.benchmarks import load_benchmarks
    from tt_envs.leaderboard.runner import evaluate_route, suite_jobs
    from tt_envs.sensors.suite import SensorSuite, SuiteConfig
    from tt_envs.sensors.weather import WeatherSpec

    s = load_benchmarks().suite(suite)
    jobs = [j for j in suite_jobs(s) if j.route_id == str(route) and j.repetition == repetition]
    if not jobs:
        raise typer.BadParameter(f"--route/--repetition: suite {suite!r} has no route {route!r} repetition {repetition}")
    rdef = s.route(route)
    writer = None
    state: dict = {}

    def record(world) -> None:
        nonlocal writer
        from tt_envs.envs.dashboard import dashboard

        if "suite" not in state:
            state["suite"] = SensorSuite(world, SuiteConfig(weather=WeatherSpec.from_names(*s.weather_for(rdef, repetition))))
        frame = dashboard(world, state["suite"])
        if writer is None:
            writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), fps, (frame.shape[1], frame.shape[0]))
            if not writer.isOpened():
                raise RuntimeError(f"video: OpenCV cannot write {video}")
        writer.write(frame[..., ::-1])

    t0 = time.perf_counter()
    rec = evaluate_route(agent_factory(agent), s, jobs[0], on_tick=record if video is not None else None)
    if writer is not None:
        writer.release()
        console.print(f"wrote {video}")
    sc = rec["scores"]
    console.print(
        f"route {route} rep {repetition}: {rec['status']}  DS {sc['score_composed']:.2f}  RC {sc['score_route']:.2f}  "
        f"IS {sc['score_penalty']:.3f}  ({rec['meta']['duration_game']:.0f} s simulated, {time.perf_counter() - t0:.1f} s wall)"
    )
    for k, v in rec["infractions"].items():
        for msg in v:
            console.print(f"  {k}: {msg}")


@app.command()
def merge(out: Path = typer.Argument(..., help="merged output folder"), inputs: list[Path] = typer.Argument(..., help="shard folders"), total: int | None = typer.Option(None, help="records in the full suite")) -> None:
    """Merge the record folders of sharded runs into one result."""
    from tt_envs.leaderboard.runner import merge_results

    _print_results(merge_results(out, list(inputs), total), None)


def _print_results(results: dict, wall: float | None) -> None:
    g = results["global_record"]
    sc, sd = g["scores"], g.get("scores_std_dev", {})
    table = Table("route", "rep", "status", "DS", "RC", "IS")
    for r in results["_checkpoint"]["records"]:
        s = r["scores"]
        table.add_row(str(r["route_id"]), str(r["meta"].get("repetition", "")), r["status"], f"{s['score_composed']:.1f}", f"{s['score_route']:.1f}", f"{s['score_penalty']:.3f}")
    console.print(table)
    console.print(
        f"DS {sc['score_composed']:.2f} ± {sd.get('score_composed', 0):.2f}   RC {sc['score_route']:.2f} ± {sd.get('score_route', 0):.2f}   "
        f"IS {sc['score_penalty']:.3f} ± {sd.get('score_penalty', 0):.3f}   entry_status: {results['entry_status']}"
        + (f"   wall {wall:.1f} s" if wall is not None else "")
    )


def _town_or_exit(town, get_town):
    try:
        return get_town(town)
    except ValueError as e:
        console.print(f"[red]{e}[/red]")
        raise typer.Exit(2) from e


if __name__ == "__main__":
    app()
