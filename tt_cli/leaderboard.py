"""``thinktwice eval | drive | merge | compare``: score agents under CARLA Leaderboard 1.0 rules, and compare two runs."""

from __future__ import annotations

import json
import time
from pathlib import Path

import cv2
import typer
from rich.console import Console
from rich.table import Table

from tt_agents.registry import agent_factory
from tt_envs.envs.dashboard import dashboard
from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_envs.progress import LiveProgress, on_stop
from tt_envs.sensors.suite import SensorSuite, SuiteConfig
from tt_envs.sensors.weather import WeatherSpec
from tt_leaderboard import compare_results, evaluate_route, merge_results, preflight_agent, run_suite, suite_jobs
from tt_leaderboard.records import RECORDS_DIR

console = Console()


def eval_(
    agent: str = typer.Option(..., help="agent short name (autopilot, roach, ...), package.module:Class or path/to/agent.py:Class"),
    suite: str = typer.Option(..., help="suite name from benchmarks.yaml"),
    config: str | None = typer.Option(None, help="agent config: a JSON object, or a path the agent reads (e.g. a checkpoint)"),
    repetitions: int | None = typer.Option(None, help="override the suite's repetitions"),
    workers: int = typer.Option(1, help="parallel worker processes"),
    out: Path | None = typer.Option(None, help="folder for results.json, summary.md and records/"),
    resume: bool = typer.Option(False, help="skip the records already in --out"),
    shard: str | None = typer.Option(None, help="run shard i/n of the records, e.g. 0/4"),
    benchmarks: Path | None = typer.Option(None, help="benchmarks.yaml to use (default: the project's)"),
    backend: str = typer.Option("process", help="process (a local pool of --workers) or ray"),
    ray_address: str | None = typer.Option(None, help="Ray cluster address (default: ray.init() locally)"),
) -> None:
    """Score an agent on a suite under CARLA Leaderboard 1.0 rules."""
    sh = None
    if shard is not None:
        try:
            i, n = (int(v) for v in shard.split("/"))
        except ValueError as e:
            raise typer.BadParameter(f"--shard: expected i/n, got {shard!r}") from e
        sh = (i, n)
    factory = agent_factory(agent, agent_config_option(config))
    load_benchmarks(benchmarks).suite(suite)  # a bad file or suite name fails before the progress bar
    t0 = time.perf_counter()
    live = LiveProgress(f"{agent} on {suite}", None, "routes", watch=True, count_running="fraction")
    with on_stop(lambda: eval_stop_report(live.done, live.total, out)), live:

        def progress(k: int, n: int) -> None:
            if live.total is None:  # the first call: the records a --resume kept
                live.start_at(k)
            live.update(k, n)

        results = run_suite(
            factory, suite, repetitions=repetitions, workers=workers, out=out, resume=resume, shard=sh,
            benchmarks_path=benchmarks, progress=progress, heartbeats=live.folder,
            log=live.log, backend=backend, ray_address=ray_address,
        )
    _print_results(results, time.perf_counter() - t0)


def eval_stop_report(done: float, total: float | None, out: Path | None) -> str:
    """What a stopped ``eval`` keeps: with ``out`` the finished routes' records (``--resume`` runs
    the rest); without it nothing, as the scores were only to be printed at the end."""
    routes = f"{done:,.0f} of {total:,.0f} routes" if total is not None else f"{done:,.0f} routes"
    if out is None:
        return (f"{routes} finished but nothing was kept: eval writes records only with --out DIR "
                "(a run with it goes on after a stop with --resume)")
    return f"{routes} finished, their records kept in {out / RECORDS_DIR} (the running routes are redone)"


def agent_config_option(config: str | None):
    """``--config``: a JSON object (``{"checkpoint": "runs/x.zip"}``) or a plain string the agent reads."""
    if config is None or not config.lstrip().startswith("{"):
        return config
    try:
        return json.loads(config)
    except json.JSONDecodeError as e:
        raise typer.BadParameter(f"--config: not valid JSON ({e.msg} at column {e.colno}): {config!r}") from e


def drive(
    agent: str = typer.Option(..., help="agent short name, package.module:Class or path/to/agent.py:Class"),
    suite: str = typer.Option(..., help="suite name from benchmarks.yaml"),
    route: str = typer.Option(..., help="route id within the suite"),
    config: str | None = typer.Option(None, help="agent config: a JSON object, or a path the agent reads"),
    benchmarks: Path | None = typer.Option(None, help="benchmarks.yaml to use (default: the project's)"),
    repetition: int = typer.Option(0, help="repetition (selects the seed)"),
    video: Path | None = typer.Option(None, help="write the dashboard video here (.mp4)"),
    fps: int = typer.Option(10, help="video frames per second"),
) -> None:
    """Drive one route of a suite, optionally recording the dashboard to a video; print its score."""
    s = load_benchmarks(benchmarks).suite(suite)
    jobs = [j for j in suite_jobs(s) if j.route_id == str(route) and j.repetition == repetition]
    if not jobs:
        raise typer.BadParameter(f"--route/--repetition: suite {suite!r} has no route {route!r} repetition {repetition}")
    rdef = s.route(route)
    writer = None
    state: dict = {}

    def record(world) -> None:
        nonlocal writer
        if "suite" not in state:
            state["suite"] = SensorSuite(world, SuiteConfig(weather=WeatherSpec.from_names(*s.weather_for(rdef, repetition))))
        agent = state.get("agent")
        frame = dashboard(world, state["suite"], draw=agent.draw if agent is not None else None)
        if writer is None:
            video.parent.mkdir(parents=True, exist_ok=True)  # OpenCV does not make it (and then writes nothing)
            writer = cv2.VideoWriter(str(video), cv2.VideoWriter_fourcc(*"mp4v"), fps, (frame.shape[1], frame.shape[0]))
            if not writer.isOpened():
                raise RuntimeError(f"video: OpenCV cannot write {video}")
        writer.write(frame[..., ::-1])

    t0 = time.perf_counter()
    made = agent_factory(agent, agent_config_option(config))
    preflight_agent(made)

    class Kept:  # the same factory, keeping the instance so the video can draw what it saw (Agent.draw)
        name, config = made.name, made.config

        def __call__(self):
            state["agent"] = made()
            return state["agent"]

    factory = Kept()
    rec = evaluate_route(factory, s, jobs[0], on_tick=record if video is not None else None)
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


def merge(out: Path = typer.Argument(..., help="merged output folder"), inputs: list[Path] = typer.Argument(..., help="shard folders"), total: int | None = typer.Option(None, help="records in the full suite")) -> None:
    """Merge the record folders of sharded runs into one result."""
    _print_results(merge_results(out, list(inputs), total), None)


def compare(
    a: Path = typer.Argument(..., metavar="A", help="run A: a folder of thinktwice eval --out, its results.json, or a teacher diagnose --out JSON"),
    b: Path = typer.Argument(..., metavar="B", help="run B, of the same suite"),
    common: bool = typer.Option(False, "--common", help="compare the records both runs hold (default: refuse runs whose records differ)"),
    per_route: bool = typer.Option(False, "--per-route", help="add one line per pair: route, rep, DS A, DS B, B - A"),
    as_json: bool = typer.Option(False, "--json", help="print the comparison as one JSON document"),
) -> None:
    """Compare two runs of one suite route by route: the paired B - A differences of DS, RC and IS
    (mean, standard error, 95 % t interval, records better / worse / equal) and the infraction totals."""
    res = compare_results(a, b, common=common)
    for w in res["warnings"]:
        typer.echo(f"warning: {w}", err=True)
    if not per_route:
        res.pop("pairs")
    typer.echo(json.dumps(res, indent=1) if as_json else "\n".join(compare_lines(res)))


def compare_lines(res: dict) -> list[str]:
    """The text of :func:`compare` (``res`` from :func:`~tt_leaderboard.records.compare_results`)."""

    def who(side: str) -> str:
        r = res[side]
        fmt = {"eval": "eval folder", "results": "results.json", "diagnose": "diagnose report"}[r["format"]]
        cfg = f" (config {r['agent_config_digest']})" if r.get("agent_config_digest") else ""
        return f"{side.upper()}: {r['path']}  {fmt}, agent {r['agent']}{cfg}, suite {r['suite']}, {r['records']} records"

    n, iv = res["paired"], res["interval"]
    ci_head = f"95% CI (t, {iv['df']} df)" if iv["df"] is not None else "95% CI"
    lines = [who("a"), who("b"), f"paired records: {n} (by route, repetition)", "",
             f"{'':4}{'mean A':>9}{'mean B':>9}{'B - A':>9}{'SE':>8}   {ci_head:<22}better / worse / equal (B vs A)"]
    for name, m in res["metrics"].items():
        f = "{:+.3f}" if name == "IS" else "{:+.2f}"
        g = "{:.3f}" if name == "IS" else "{:.2f}"
        ci = "[" + ", ".join(f.format(v) for v in m["ci95"]) + "]" if m["ci95"] is not None else "- (one pair)"
        se = g.format(m["se"]) if m["se"] is not None else "-"
        lines.append(f"{name:<4}{g.format(m['mean_a']):>9}{g.format(m['mean_b']):>9}{f.format(m['mean_diff']):>9}{se:>8}   "
                     f"{ci:<22}{m['b_better']} / {m['b_worse']} / {m['equal']}")
    inf = res["infractions"]
    lines.append("")
    if inf is None:
        lines.append(f"infractions: {res['infractions_note']}")
    else:
        width = max([len(k) for k in inf["kinds"]] + [len("infractions (totals)")])
        per_km = inf["driven_km_a"] is not None and inf["driven_km_b"] is not None
        lines.append(f"{'infractions (totals)':<{width}}{'A':>7}{'B':>7}{'B - A':>7}" + (f"{'A /km':>9}{'B /km':>9}" if per_km else ""))
        for k, v in inf["kinds"].items():
            diff = f"{v['diff']:+d}" if v["diff"] else "0"
            lines.append(f"{k:<{width}}{v['a']:>7}{v['b']:>7}{diff:>7}" + (f"{v['a_per_km']:>9.3f}{v['b_per_km']:>9.3f}" if per_km else ""))
        if per_km:
            lines.append(f"driven km: A {inf['driven_km_a']:.3f}, B {inf['driven_km_b']:.3f} (sum of RC/100 x route length)")
    if "pairs" in res:
        lines += ["", f"{'route':<12}{'rep':>4}{'DS A':>9}{'DS B':>9}{'B - A':>9}"]
        lines += [f"{p['route']:<12}{p['repetition']:>4}{p['ds_a']:>9.2f}{p['ds_b']:>9.2f}{p['diff']:>+9.2f}" for p in res["pairs"]]
    return lines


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
