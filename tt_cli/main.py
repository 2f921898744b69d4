"""``thinktwice``: every subcommand, in one place.

==========================  ===================================================================
``towns``                   the towns with their size and junction counts
``town-png``                draw a town to a PNG
``simulate``                background traffic only: collisions, gridlock, ticks/s
``eval``                    score an agent on a suite under CARLA Leaderboard 1.0 rules
``drive``                   drive one route of a suite (optionally to a dashboard video)
``merge``                   join the record folders of sharded ``eval`` runs
``routes generate|show|…``  the benchmark route / scenario files
``teacher train|select|…``  the Roach-like privileged teacher
``collect``                 the demonstration dataset (teacher + emergency brake)
``data stats|verify|…``     inspect, verify, draw and export a collection
==========================  ===================================================================
"""

from __future__ import annotations

import typer

from teacher.cli import teacher_app
from tt_cli.leaderboard import drive, eval_, merge
from tt_cli.routes import routes_app
from tt_cli.sim import simulate, town_png, towns
from tt_data.cli import collect_cmd, data_app

__all__ = ["app"]

app = typer.Typer(help="thinktwice-gym: ThinkTwice / Roach / CARLA-LB-1.0 without CARLA.", no_args_is_help=True)

app.command()(towns)
app.command("town-png")(town_png)
app.command()(simulate)
app.command("eval")(eval_)
app.command()(drive)
app.command()(merge)
app.add_typer(routes_app, name="routes", help="Generate and draw the benchmark route files.")
app.add_typer(teacher_app, name="teacher", help="Train, select, evaluate, ship and diagnose the Roach-like teacher.")
app.command("collect")(collect_cmd)
app.add_typer(data_app, name="data", help="Inspect, verify, draw and export a demonstration collection.")

if __name__ == "__main__":
    app()
