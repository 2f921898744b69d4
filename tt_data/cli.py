"""``thinktwice collect`` and ``thinktwice data stats | verify | show | combine | export-minari``.

Errors are raised, not printed: :func:`tt_cli.main.main` turns each into one ``error: ...`` line and
exit 2, as for every other command."""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import typer
import yaml

from tt_data.collect import collect
from tt_data.combine import combine
from tt_data.index import read_index
from tt_data.minari_export import export_minari
from tt_data.schema import CollectConfig
from tt_data.show import draw_frame
from tt_data.stats import beta_concentration, collection_stats, verify_collection
from tt_envs.config import deep_update, parse_set_options
from tt_envs.fileio import atomic_write_json
from tt_envs.progress import LiveProgress, on_stop

__all__ = ["collect_cmd", "data_app"]

#: Average bytes per kept frame the default config must stay under (issue 31).
BUDGET_BYTES_PER_FRAME = 150_000

data_app = typer.Typer(help="Inspect, verify, draw and export a demonstration collection.", no_args_is_help=True)


def collect_cmd(
    out: Path = typer.Option(..., "--out", help="collection folder (episode files + index.json)"),
    frames: int = typer.Option(..., "--frames", help="kept frames to collect (at least; whole episodes)"),
    workers: int = typer.Option(1, "--workers", help="parallel workers"),
    driver: str | None = typer.Option(None, "--driver", help="privileged agent that drives (roach_eb, autopilot, module:Class); "
                                      "default: the config's, else roach_eb"),
    seed: int | None = typer.Option(None, "--seed", help="seed of the episode plan; default: the config's, else 0"),
    resume: bool = typer.Option(False, "--resume", help="keep the finished episodes in --out and collect the rest"),
    backend: str = typer.Option("process", "--backend", help="process (a local pool) or ray"),
    ray_address: str | None = typer.Option(None, "--ray-address", help="Ray cluster address (default: ray.init() locally)"),
    towns: str | None = typer.Option(None, "--towns", help="comma-separated towns or ranges (gen:0-199); default: the training towns"),
    allow_heldout: bool = typer.Option(False, "--allow-heldout", help="allow the held-out evaluation town (town05)"),
    config: Path | None = typer.Option(None, "--config", help="JSON or YAML file of CollectConfig fields"),
    set_: list[str] = typer.Option([], "--set", help="override a CollectConfig field: dotted key, YAML value, e.g. "
                                   "--set driver_config.student=tcp (repeatable)"),
) -> None:
    """Collect demonstration frames (teacher + emergency brake by default) into compact HDF5 episodes.

    Precedence: an option given on the command line, then ``--set``, then ``--config``, then the
    CollectConfig defaults; an option not given never overrides a config value."""

    base: dict = {}
    if config is not None:
        try:
            text = config.read_text()
        except OSError as e:
            raise ValueError(f"--config: cannot read {config}: {e.strerror or e}") from e
        if config.suffix in (".yaml", ".yml"):
            base = yaml.safe_load(text) or {}
        else:
            base = json.loads(text)
    base = deep_update(base, parse_set_options(set_))
    given = {"frames": frames, "driver": driver, "seed": seed, "allow_heldout": allow_heldout or None}
    base.update({k: v for k, v in given.items() if v is not None})
    if towns:
        base["towns"] = [t.strip() for t in towns.split(",") if t.strip()]
    cfg = CollectConfig.from_dict(base)
    t0 = time.perf_counter()
    # the bar counts every finished episode's kept frames and the running ones' recorded frames, so it
    # moves per frame; the lines say what the collection holds (episodes 0, 1, ... in order)
    finished = 0
    with on_stop(lambda: collect_stop_report(out, cfg.frames)), \
            LiveProgress("collect", cfg.frames, "frames", watch=True, count_running="units") as live:

        def progress(done: int, total: int, e: dict | None) -> None:
            nonlocal finished
            if e is None:  # before the first new episode: what --resume kept
                finished = done
                live.start_at(done)
                return
            finished += int(e["frames"])
            live.update(finished)
            live.log(f"episode {e['episode']:5d} {e['town']} {e['route']:<22} {e['end']:<10} {e['frames']:4d} frames kept "
                     f"({e['wall_s']:.1f} s); the collection (episodes 0, 1, ... in order) now holds {done:,} of {total:,} frames")

        doc = collect(cfg, out, workers=workers, resume=resume, backend=backend, ray_address=ray_address, progress=progress,
                      heartbeats=live.folder)
        live.update(doc["frames"])  # exact: episodes finished past the in-order --frames are not part of it
    dt = time.perf_counter() - t0
    typer.echo(f"{doc['frames']} frames in {len(doc['episodes'])} episodes, {doc['bytes_per_frame'] / 1024:.1f} KiB/frame, "
               f"{dt:.1f} s ({doc['frames'] / max(dt, 1e-9):.1f} frames/s) -> {out}")


def collect_stop_report(out: Path, asked: int) -> str:
    """What a stopped collection keeps, from its index (rewritten after every finished episode): the
    finished episodes and their frames; the running episodes are lost and redone by ``--resume``."""
    episodes = (read_index(out) or {}).get("episodes", [])
    if not episodes:
        return f"no episode had finished, so {out} holds none yet"
    frames = sum(int(e["frames"]) for e in episodes)
    n = len(episodes)
    return f"{n} finished episode{'' if n == 1 else 's'} ({frames:,} of {asked:,} frames) kept in {out} (the running ones are redone)"


@data_app.command("stats")
def stats_cmd(data: Path = typer.Argument(..., help="collection folder"),
              as_json: bool = typer.Option(False, "--json", help="print JSON"),
              betas: bool = typer.Option(False, "--betas", help="also the median alpha + beta of the teacher's acc and "
                                         "steer Betas over the kept frames (reads every episode's measurements)")) -> None:
    """Frames, episodes, bytes per frame (by field), towns, drivers, drop counts."""

    s = collection_stats(data)
    if betas:
        s["teacher_beta_concentration"] = beta_concentration(data)
    if as_json:
        typer.echo(json.dumps(s, indent=1))
        return
    typer.echo(f"{data}: {s['frames']} frames ({s['rows']} rows) in {s['episodes']} episodes, towns {', '.join(s['towns'])}, "
               f"drivers {', '.join(s['drivers'])}")
    budget = "within" if s["bytes_per_frame"] <= BUDGET_BYTES_PER_FRAME else "OVER"
    typer.echo(f"bytes per frame: {s['bytes_per_frame'] / 1024:.1f} KiB ({s['bytes'] / 2**20:.1f} MiB in all; {budget} the "
               f"{BUDGET_BYTES_PER_FRAME // 1000} KB budget of the default config)")
    for k, v in s["bytes_per_frame_by_field"].items():
        typer.echo(f"  {k:<18} {v / 1024:8.2f} KiB")
    typer.echo(f"episode ends: {s['episode_ends']}; dropped frames: {s['dropped_frames']}; "
               f"emergency-brake frames: {s['emergency_brake_frames']}"
               + (f"; critical (learner-driven) frames: {s['critical_frames']}" if s["critical_frames"] else ""))
    if betas:
        c = s["teacher_beta_concentration"]
        typer.echo(f"teacher Beta concentration (median alpha + beta over {c['frames']:,} kept frames): "
                   f"acc {c['acc']:.1f}, steer {c['steer']:.1f}")


@data_app.command("verify")
def verify_cmd(data: Path = typer.Argument(..., help="collection folder"),
               deep: bool = typer.Option(False, "--deep", help="also decode every chunk of every file")) -> None:
    """Check every file's sha256 against the index (and, with --deep, decode everything)."""

    problems = verify_collection(data, deep=deep)
    for p in problems:
        typer.echo(p, err=True)
    if problems:
        typer.echo(f"error: {len(problems)} problem(s) in {data}", err=True)
        raise typer.Exit(1)
    typer.echo(f"{data}: every file intact")


@data_app.command("show")
def show_cmd(data: Path = typer.Argument(..., help="collection folder"),
             episode: int = typer.Option(0, "--episode", help="episode number"),
             frame: int = typer.Option(0, "--frame", help="row in the episode"),
             out: Path = typer.Option(Path("frame.png"), "--out", help="PNG to write")) -> None:
    """Draw one frame: the 4 cameras with the future waypoints in the front one, the BEV, the LiDAR."""

    draw_frame(data, episode, frame, out)
    typer.echo(f"wrote {out}")


@data_app.command("combine")
def combine_cmd(sources: list[Path] = typer.Argument(..., help="two or more collection folders"),
                out: Path = typer.Option(..., "--out", help="the combined folder (new or empty)")) -> None:
    """One collection over the episodes of several (linked, not copied): DAgger's aggregate."""

    doc = combine(sources, out)
    typer.echo(f"{out}: {doc['frames']} frames in {len(doc['episodes'])} episodes from {len(sources)} collections")


@data_app.command("ablate")
def ablate_cmd(data: Path = typer.Argument(..., help="collection folder"),
               split: str = typer.Option("all", "--split", help="all, train or val (the students' split)"),
               go_frames: int = typer.Option(2000, "--go-frames", help="go frames drawn (0: all)"),
               checkpoint: Path = typer.Option(None, "--checkpoint", help="teacher checkpoint (default: the shipped one)"),
               out: Path = typer.Option(None, "--out", help="also write the shares as JSON")) -> None:
    """What the teacher's hard brakes answer: the share each zeroed BEV group (road, route, lanes, vehicles,
    pedestrians, lights) releases, and the share of go frames it turns into brakes."""
    from tt_data.ablate import ablate, format_ablation  # torch
    from tt_data.teacher_io import DEFAULT_CHECKPOINT

    try:
        doc = ablate(data, split=split, go_frames=go_frames, checkpoint=checkpoint or DEFAULT_CHECKPOINT)
    except (ValueError, FileNotFoundError) as e:
        raise typer.BadParameter(str(e)) from e
    if out is not None:
        atomic_write_json(out, doc)
    typer.echo(format_ablation(doc))


@data_app.command("export-minari")
def export_minari_cmd(data: Path = typer.Argument(..., help="collection folder"),
                      name: str = typer.Argument(..., help="Minari dataset id, e.g. thinktwice/roach-eb-v0"),
                      bev: bool = typer.Option(False, "--bev", help="also keep the BEV in the observations (large)"),
                      minari_root: Path | None = typer.Option(None, "--minari-root", help="datasets folder (default: Minari's)")) -> None:
    """Write a Minari dataset (measurements + executed control; see docs/dataset.md for what is kept)."""

    path = export_minari(data, name, with_bev=bev, root=minari_root)
    typer.echo(f"wrote Minari dataset {name} -> {path}")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(data_app())
