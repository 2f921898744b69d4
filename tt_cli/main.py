"""``thinktwice``: every subcommand, in one place.

==========================  ===================================================================
``towns [list|show|check]`` the towns (presets and ``gen:SEED``): list, draw to a PNG, map checks
``simulate``                background traffic only: collisions, gridlock, ticks/s
``eval``                    score an agent on a suite under CARLA Leaderboard 1.0 rules
``drive``                   drive one route of a suite (optionally to a dashboard video)
``merge``                   join the record folders of sharded ``eval`` runs
``compare A B``             two runs of a suite, route by route: paired B − A of DS / RC / IS
``routes generate|show|…``  the benchmark route / scenario files
``teacher train|select|…``  the Roach-like privileged teacher
``collect``                 the demonstration dataset (teacher + emergency brake)
``data stats|verify|…``     inspect, verify, draw and export a collection
``student train|curves|…``  the students (TCP, ThinkTwice): train, plot, diagnose, ship
==========================  ===================================================================
"""

from __future__ import annotations

import shlex
import signal
import sys
import threading

import typer
from typer.core import TyperOption
from typer.exceptions import TyperException
from rich.console import Console

from teacher.cli import teacher_app
from tt_cli.leaderboard import compare, drive, eval_, merge
from tt_cli.routes import routes_app
from tt_cli.sim import simulate
from tt_cli.towns import towns_app
from students.cli import student_app
from tt_data.cli import collect_cmd, data_app
from tt_envs.progress import take_stop_report

__all__ = ["app", "main"]

app = typer.Typer(help="thinktwice-gym: ThinkTwice / Roach / CARLA-LB-1.0 without CARLA.", no_args_is_help=True)
_err = Console(stderr=True)


def _flags_show_no_type() -> None:
    """typer (0.29) prints every option's type in ``--help``, ``<bool>`` for an on/off flag too, which
    reads as if ``--resume`` took a value: leave a flag's type column empty (its own ``--help``
    included), keep every other type. A typer without this hook is left as it is."""
    shown = getattr(TyperOption, "display_type_rich", None)
    if shown is None or getattr(shown, "flags_show_no_type", False):
        return

    def display_type_rich(self, ctx):  # type: ignore[no-untyped-def]
        if getattr(self, "is_flag", False) and not getattr(self, "count", False):
            return None
        return shown(self, ctx)

    display_type_rich.flags_show_no_type = True  # type: ignore[attr-defined]
    TyperOption.display_type_rich = display_type_rich  # type: ignore[method-assign]


_flags_show_no_type()


@app.callback()
def _root(debug: bool = typer.Option(False, "--debug", help="show the full traceback of an error")) -> None:
    """thinktwice-gym: ThinkTwice / Roach / CARLA-LB-1.0 without CARLA."""

app.add_typer(towns_app, name="towns")
app.command()(simulate)
app.command("eval")(eval_)
app.command()(drive)
app.command()(merge)
app.command()(compare)
app.add_typer(routes_app, name="routes")
app.add_typer(teacher_app, name="teacher")
app.command("collect")(collect_cmd)
app.add_typer(data_app, name="data")
app.add_typer(student_app, name="student")


#: Commands whose finished work survives a stop and that go on with ``--resume`` (``student train``
#: says so itself, with the step it saved). Each says what it reached (:func:`tt_envs.progress.on_stop`).
RESUMABLE = (("collect",), ("eval",), ("teacher", "train"))
#: Of those, the ones that keep their work only with an option: ``eval`` writes no records without ``--out``.
KEPT_ONLY_WITH = {("eval",): "--out"}


#: The stop signal that arrived ("SIGINT", "SIGTERM"), if any: typer turns a KeyboardInterrupt into
#: exit code 130 without a trace, so the handler leaves its name here for :func:`main`.
_stop: dict[str, str] = {}


def _raise_stopped(signum: int, _frame) -> None:  # type: ignore[no-untyped-def]
    """Ctrl-C or SIGTERM as a KeyboardInterrupt in the main thread, so that pools, progress displays
    and partial files are closed on the way out."""
    _stop["signal"] = signal.Signals(signum).name
    raise KeyboardInterrupt(_stop["signal"])


def resume_hint(args: list[str]) -> str | None:
    """The command line that continues ``args`` after a stop, for the :data:`RESUMABLE` commands."""
    words = [a for a in args if not a.startswith("-")]
    if not any(tuple(words[: len(c)]) == c for c in RESUMABLE):
        return None
    for c, option in KEPT_ONLY_WITH.items():
        if tuple(words[: len(c)]) == c and not any(a == option or a.startswith(option + "=") for a in args):
            return None  # nothing was kept, so there is nothing to resume
    return shlex.join(["thinktwice", *args] + ([] if "--resume" in args else ["--resume"]))  # quoted: pasteable


def main(argv: list[str] | None = None) -> int:
    """The ``thinktwice`` entry point: a failing command prints one ``error: ...`` message and exits 2
    (``--debug``, anywhere on the line, shows the traceback instead). Ctrl-C and SIGTERM stop it with
    one line that says what was reached and names the ``--resume`` command (exit 130 and 143)."""
    args = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in args
    args = [a for a in args if a != "--debug"]
    previous = _catch_stops()
    _stop.clear()
    take_stop_report()  # one a command left without a stop signal of ours (a KeyboardInterrupt raised by hand)
    try:
        code = app(args=args, prog_name="thinktwice", standalone_mode=False)
    except typer.Exit as e:
        code = e.exit_code
    except TyperException as e:  # usage errors: click's own message and exit code
        e.show()
        code = e.exit_code
    except (typer.Abort, KeyboardInterrupt):
        code = 130
    except Exception as e:  # noqa: BLE001 - every other error is the user's one line
        if debug:
            raise
        _err.print(f"[red]error:[/red] {type(e).__name__}: {e}" if not isinstance(e, (ValueError, OSError, RuntimeError))
                   else f"[red]error:[/red] {e}", highlight=False, soft_wrap=True)
        code = 2
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
    if "signal" in _stop:
        code = _stopped(_stop["signal"], args)
    return int(code or 0)


def _catch_stops() -> dict[int, object]:
    """Route SIGTERM, and SIGINT where it has Python's default handler (a job started with ``&``
    ignores it, and must go on ignoring it), to :func:`_raise_stopped`; the handlers it replaced."""
    if threading.current_thread() is not threading.main_thread():
        return {}
    previous = {signal.SIGTERM: signal.signal(signal.SIGTERM, _raise_stopped)}
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        previous[signal.SIGINT] = signal.signal(signal.SIGINT, _raise_stopped)
    return previous


def _stopped(name: str, args: list[str]) -> int:
    """The one line of a stop (Ctrl-C or SIGTERM) and its exit code, 130 or 143: what the command
    reached (the report :func:`~tt_envs.progress.on_stop` left), then the command that continues it, unless
    nothing was kept."""
    sigterm = name == "SIGTERM"
    report = take_stop_report()
    hint = resume_hint(args)  # None where nothing was kept (KEPT_ONLY_WITH)
    line = f"stopped on {'SIGTERM' if sigterm else 'Ctrl-C'}"
    if report is not None:
        line += f": {report}" + (f"; continue with: {hint}" if hint else "")
    elif hint:
        line += f"; the finished work is kept; continue with: {hint}"
    _err.print(line, markup=False, highlight=False, soft_wrap=True)
    return 143 if sigterm else 130


if __name__ == "__main__":
    sys.exit(main())
