"""``thinktwice towns [list|show|check]``: the preset and generated towns, drawn and checked."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from tt_envs.geometry import box_corners
from tt_envs.towns import CompiledMap, expand_towns, get_town, heldout_of, town_names, town_spec
from tt_envs.towns.checks import map_problems
from tt_envs.world import static_layers

__all__ = ["towns_app", "draw_town"]

console = Console()
towns_app = typer.Typer(help="List, draw and check the towns (presets and gen:SEED[:FAMILY]).", invoke_without_command=True)

#: BGR colours of the map drawing.
ROAD, MARKING, SIDEWALK, CROSSWALK, BUILDING = (80, 80, 80), (230, 230, 230), (150, 170, 170), (250, 250, 250), (60, 110, 160)
CONTROL_COLOUR = {"signal": (40, 200, 40), "stop": (30, 30, 220), "none": (200, 200, 200)}


@towns_app.callback()
def _default(ctx: typer.Context) -> None:
    """List the preset towns (``thinktwice towns list --towns gen:0-9`` lists generated ones)."""
    if ctx.invoked_subcommand is None:
        list_towns(towns="")  # called as a function: its option defaults are typer OptionInfo objects


@towns_app.command("list")
def list_towns(towns: str = typer.Option("", "--towns", help="comma-separated towns, gen:A-B ranges allowed (default: the presets)")) -> None:
    """The towns with their size, junction counts and controls."""
    names = expand_towns(towns) if towns else town_names()
    table = Table("town", "lanes", "lane km", "junctions", "signals", "stop", "held out", "description")
    for name in names:
        m = get_town(name)
        table.add_row(
            name,
            str(m.num_lanes),
            f"{m.lane_length[~m.lane_is_connector].sum() / 1000:.1f}",
            str(len(m.layout.junctions)),
            str(int((m.junction_control == 1).sum())),
            str(int((m.junction_control == 2).sum())),
            heldout_of(name) or "",
            m.layout.description,
        )
    console.print(table)


def draw_town(m: CompiledMap, ppm: float = 1.0, title: str | None = None) -> np.ndarray:
    """A BGR picture of a town: roads and markings, sidewalks, crosswalks, buildings and poles, and a
    disc per junction coloured by its control (green lights, red stop signs, grey uncontrolled)."""
    layers = static_layers(m, ppm)
    ox, oy = layers.origin_xy
    img = np.full((*layers.road.shape, 3), 25, np.uint8)

    def px(xy: np.ndarray) -> np.ndarray:
        return ((np.asarray(xy, float) - (ox, oy)) * ppm).astype(np.int32)

    for poly in m.layout.sidewalk_polygons:
        cv2.fillPoly(img, [px(poly)], SIDEWALK)
    img[layers.road > 0] = ROAD
    img[layers.markings > 0] = MARKING
    for cw in m.layout.crosswalks:
        cv2.fillPoly(img, [px(cw.polygon)], CROSSWALK)
    for b in m.static_boxes:
        cv2.fillPoly(img, [px(box_corners(*[np.array([v]) for v in b])[0])], BUILDING)
    for j in m.layout.junctions:
        c = tuple(int(v) for v in px(j.center))
        cv2.circle(img, c, max(int(0.35 * j.radius * ppm), 3), CONTROL_COLOUR[j.control], -1, cv2.LINE_AA)
    if title:
        cv2.putText(img, title, (10, 30), cv2.FONT_HERSHEY_SIMPLEX, 0.9, (255, 255, 255), 2, cv2.LINE_AA)
    return img


def _montage(images: list[np.ndarray], size: int = 900) -> np.ndarray:
    """Images scaled to fit ``size`` px squares, laid out in a near-square grid."""
    cols = math.ceil(math.sqrt(len(images)))
    rows = math.ceil(len(images) / cols)
    out = np.full((rows * size, cols * size, 3), 25, np.uint8)
    for k, im in enumerate(images):
        s = size / max(im.shape[:2])
        im = cv2.resize(im, (max(int(im.shape[1] * s), 1), max(int(im.shape[0] * s), 1)), interpolation=cv2.INTER_AREA)
        r, c = divmod(k, cols)
        out[r * size : r * size + im.shape[0], c * size : c * size + im.shape[1]] = im
    return out


@towns_app.command("show")
def show(
    towns: list[str] = typer.Argument(..., help="town names, e.g. town05 gen:5 gen:9:roundabout"),
    out: Path = typer.Option(Path("town.png"), "--out", "-o"),
    ppm: float = typer.Option(1.0, help="pixels per metre"),
) -> None:
    """Draw towns to a PNG (several towns: a grid of pictures, each titled)."""
    names = expand_towns(towns)
    images = [draw_town(get_town(n), ppm, title=n if len(names) > 1 else None) for n in names]
    img = images[0] if len(images) == 1 else _montage(images)
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), img):
        raise OSError(f"--out: could not write {out}")
    console.print(f"wrote {out} ({img.shape[1]}x{img.shape[0]} px)")


@towns_app.command("check")
def check(towns: str = typer.Argument(..., help="comma-separated towns, gen:A-B ranges allowed")) -> None:
    """Run the map checks (connectivity, overlaps, widths, curve radius, crosswalks) on towns."""
    bad = 0
    for name in expand_towns(towns):
        problems = map_problems(town_spec(name), get_town(name))
        bad += bool(problems)
        console.print(f"{name}: " + ("ok" if not problems else f"{len(problems)} problems: " + "; ".join(problems[:3])))
    if bad:
        raise RuntimeError(f"towns check: {bad} town(s) failed the map checks")
