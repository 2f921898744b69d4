"""``thinktwice towns | town-png | simulate``: the towns and their background traffic."""

from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np
import typer
from rich.console import Console
from rich.progress import track
from rich.table import Table

from tt_envs.geometry import box_corners, pairwise_overlap_matrix
from tt_envs.towns import PRESETS, get_town
from tt_envs.world import World, WorldConfig, static_layers

console = Console()


def towns() -> None:
    """List the towns with their size and junction counts."""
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


def town_png(town: str = typer.Argument(..., help="town name, e.g. town05"), out: Path = typer.Option(Path("town.png")), ppm: float = 1.5) -> None:
    """Draw a town (roads, markings) to a PNG."""
    m = get_town(town)
    layers = static_layers(m, ppm)
    img = np.zeros((*layers.road.shape, 3), np.uint8)
    img[layers.road > 0] = (80, 80, 80)
    img[layers.markings > 0] = (230, 230, 230)
    for b in m.static_boxes:
        pts = ((box_corners(*[np.array([v]) for v in b])[0] - layers.origin_xy) * ppm).astype(np.int32)
        cv2.fillPoly(img, [pts], (60, 110, 160))
    cv2.imwrite(str(out), img)
    console.print(f"wrote {out} ({img.shape[1]}x{img.shape[0]} px)")


def simulate(
    town: str = typer.Option("town05", help="town name"),
    seconds: float = typer.Option(120.0, help="simulated seconds"),
    seed: int = typer.Option(0),
    vehicles: int | None = typer.Option(None, help="background vehicles (default: town density)"),
    pedestrians: int | None = typer.Option(None),
) -> None:
    """Run background traffic with a parked ego; report collisions, gridlock and throughput."""
    if not seconds > 0:
        raise typer.BadParameter(f"--seconds: must be > 0, got {seconds}")
    get_town(town)  # an unknown town is an error before the world is built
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
