"""``thinktwice simulate``: background traffic alone, its collisions, gridlock and ticks/s."""

from __future__ import annotations

import time

import numpy as np
import typer
from rich.console import Console
from rich.progress import track
from rich.table import Table

from tt_envs.geometry import pairwise_overlap_matrix
from tt_envs.towns import get_town
from tt_envs.world import World, WorldConfig

console = Console()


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
