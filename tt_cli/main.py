"""``thinktwice``: every subcommand, in one place.

==========================  ===================================================================
``towns [list|show|check]`` the towns (presets and ``gen:SEED``): list, draw to a PNG, map checks
``simulate``                background traffic only: collisions, gridlock, ticks/s
``eval``                    score an agent on a suite under CARLA Leaderboard 1.0 rules
``drive``                   drive one route of a suite (optionally to a dashboard video)
``merge``                   join the record folders of sharded ``eval`` runs
``routes generate|show|…``  the benchmark route / scenario files
``teacher train|select|…``  the Roach-like privileged teacher
``collect``                 the demonstration dataset (teacher + emergency brake)
``data stats|verify|…``     inspect, verify, draw and export a collection
``student train|curves|…``  the students (TCP): train, plot, ship
==========================  ===================================================================
"""

from __future__ import annotations

import sys

import typer
from typer.exceptions import TyperException
from rich.console import Console

from teacher.cli import teacher_app
from tt_cli.leaderboard import drive, eval_, merge
from tt_cli.routes import routes_app
from tt_cli.sim import simulate
from tt_cli.towns import towns_app
from students.cli import student_app
from tt_data.cli import collect_cmd, data_app

__all__ = ["app", "main"]

app = typer.Typer(help="thinktwice-gym: ThinkTwice / Roach / CARLA-LB-1.0 without CARLA.", no_args_is_help=True)
_err = Console(stderr=True)


@app.callback()
def _root(debug: bool = typer.Option(False, "--debug", help="show the full traceback of an error")) -> None:
    """thinktwice-gym: ThinkTwice / Roach / CARLA-LB-1.0 without CARLA."""

app.add_typer(towns_app, name="towns")
app.command()(simulate)
app.command("eval")(eval_)
app.command()(drive)
app.command()(merge)
app.add_typer(routes_app, name="routes", help="Generate and draw the benchmark route files.")
app.add_typer(teacher_app, name="teacher", help="Train, select, evaluate, ship and diagnose the Roach-like teacher.")
app.command("collect")(collect_cmd)
app.add_typer(data_app, name="data", help="Inspect, verify, draw and export a demonstration collection.")
app.add_typer(student_app, name="student", help="Train, plot and ship the students (TCP).")



def main(argv: list[str] | None = None) -> int:
    """The ``thinktwice`` entry point: a failing command prints one ``error: ...`` message and exits 2
    (``--debug``, anywhere on the line, shows the traceback instead)."""
    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args
    args = [a for a in args if a != "--debug"]
    try:
        code = app(args=args, prog_name="thinktwice", standalone_mode=False)
    except typer.Exit as e:
        code = e.exit_code
    except TyperException as e:  # usage errors: click's own message and exit code
        e.show()
        code = e.exit_code
    except (typer.Abort, KeyboardInterrupt):
        _err.print("aborted")
        code = 130
    except Exception as e:  # noqa: BLE001 - every other error is the user's one line
        if debug:
            raise
        _err.print(f"[red]error:[/red] {type(e).__name__}: {e}" if not isinstance(e, (ValueError, OSError, RuntimeError))
                   else f"[red]error:[/red] {e}", highlight=False, soft_wrap=True)
        code = 2
    return int(code or 0)


if __name__ == "__main__":
    sys.exit(main())
