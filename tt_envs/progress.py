"""Progress of long work (collection, evaluation, training) as it happens: done / total, rate, ETA,
and one line per running job.

* :class:`Heartbeat` is the worker side. A job (one route, one episode) calls it after every tick or
  frame; at most every :data:`HEARTBEAT_EVERY_S` it rewrites one small JSON file, ``KEY.json``, in the
  parent's heartbeat folder, and :meth:`Heartbeat.close` removes it. Files and not a multiprocessing
  queue: the same channel then serves the serial loop, our spawned process pools and local Ray
  workers, which share no memory and are started by different code. A Ray task on another machine of
  a cluster writes to that machine's disk, so there its job shows up only when it ends.
* :class:`LiveProgress` is the parent side. In a terminal it draws rich bars (the main one, and one
  per heartbeat); otherwise (a log file, a pipe) it prints one plain line at the start and then every
  :data:`PLAIN_EVERY_S`, so a log shows progress too. Both go to stderr, leaving stdout to results.
  :class:`ProgressCallback` wraps one for work that reports ``progress(done, total)`` itself.
* :func:`on_stop` lets a long command say what it reached when Ctrl-C or SIGTERM ends it (frames
  kept, routes recorded, the checkpoint a resume starts from); :func:`tt_cli.main.main` prints it in
  its stop line (:func:`take_stop_report`), before the ``--resume`` command.

Reporting progress never changes what the work computes: a heartbeat only reads the job's counters.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Literal

from rich.console import Console
from rich.progress import BarColumn, Progress, ProgressColumn, Task, TextColumn, TimeElapsedColumn
from rich.text import Text

__all__ = ["HEARTBEAT_EVERY_S", "PLAIN_EVERY_S", "Heartbeat", "LiveProgress", "ProgressCallback", "on_stop",
           "take_stop_report", "read_heartbeats", "count_text", "format_duration", "rate_text"]

#: Seconds between two writes of one job's heartbeat file.
HEARTBEAT_EVERY_S = 0.5
#: Seconds between two plain progress lines when stderr is not a terminal.
PLAIN_EVERY_S = 30.0
#: Seconds between two looks at the heartbeat folder (and redraws).
POLL_S = 0.5


class Heartbeat:
    """One running job's progress for the parent: ``beat(done)`` rewrites ``FOLDER/KEY.json`` with
    ``{"label", "done", "total", "unit"}`` at most every ``every_s`` seconds (the first call always);
    :meth:`close` removes it. ``folder=None`` makes every call a no-op, so jobs take one unconditionally.
    Write errors are ignored: progress must never fail the job it reports on."""

    def __init__(self, folder: str | os.PathLike | None, key: str, label: str, total: float, unit: str,
                 every_s: float | None = None) -> None:
        self.path = Path(folder) / f"{key}.json" if folder is not None else None
        every_s = HEARTBEAT_EVERY_S if every_s is None else every_s  # read at construction: tests may patch it
        self.label, self.total, self.unit, self.every_s = label, float(total), unit, float(every_s)
        self._next = 0.0

    def beat(self, done: float) -> None:
        if self.path is None:
            return
        now = time.monotonic()
        if now < self._next:
            return
        self._next = now + self.every_s
        doc = {"label": self.label, "done": float(done), "total": self.total, "unit": self.unit}
        tmp = self.path.with_name(f".{self.path.name}.{os.getpid()}.tmp")
        try:  # not fileio.atomic_write_text: its fsync per beat buys nothing for a file the next beat replaces
            tmp.write_text(json.dumps(doc))
            os.replace(tmp, self.path)  # the reader sees the old file or the new one, never half of one
        except OSError:
            pass

    def close(self) -> None:
        if self.path is not None:
            try:
                self.path.unlink()
            except OSError:
                pass


def read_heartbeats(folder: str | os.PathLike | None) -> dict[str, dict[str, Any]]:
    """The heartbeats in ``folder`` now (key -> document); a file that vanishes or is unreadable while
    being read is skipped."""
    out: dict[str, dict[str, Any]] = {}
    if folder is None:
        return out
    try:
        names = sorted(os.listdir(folder))
    except OSError:
        return out
    for name in names:
        if name.endswith(".json") and not name.startswith("."):
            try:
                out[name[:-5]] = json.loads((Path(folder) / name).read_text())
            except (OSError, ValueError):
                continue
    return out


def count_text(done: float, total: float | None, unit: str, percent: bool = True) -> str:
    """``120/300 frames (40.0 %)``; ``480 frames (300 asked: done)`` once past the total (work done in
    whole units, like episodes, overshoots); ``37.5 %`` for a percentage."""
    if unit == "%":
        return f"{done:5.1f} %"
    fmt = "{:,.0f}" if float(done).is_integer() and (total is None or float(total).is_integer()) else "{:,.1f}"
    d = fmt.format(done)
    if total is None:
        return f"{d}/? {unit}"
    t = fmt.format(total)
    if done > total:
        return f"{d} {unit} ({t} asked: done)"
    return f"{d}/{t} {unit}" + (f" ({100.0 * done / total:.1f} %)" if percent and total else "")


def rate_text(rate: float | None, unit: str) -> str:
    """``12.3 frames/s`` with three significant digits or so (``- frames/s`` when unknown)."""
    if not rate:
        return f"- {unit}/s"
    return f"{rate:,.0f} {unit}/s" if rate >= 100 else f"{rate:.1f} {unit}/s" if rate >= 10 else f"{rate:.2f} {unit}/s"


def format_duration(seconds: float | None) -> str:
    """``h:mm:ss`` (or ``-:--:--`` when unknown)."""
    if seconds is None or not seconds >= 0 or seconds == float("inf"):
        return "-:--:--"
    s = int(round(seconds))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}"


class _RateColumn(ProgressColumn):
    """The work's own rate (``task.fields['rate']``, see :meth:`LiveProgress.update`) or rich's estimate."""

    def render(self, task: Task) -> Text:
        rate = task.fields.get("rate")
        rate = task.speed if rate is None else rate
        unit = task.fields.get("unit", "")
        return Text(rate_text(rate, unit), style="progress.data.speed")


class _EtaColumn(ProgressColumn):
    """Time left at the rate of :class:`_RateColumn`."""

    def render(self, task: Task) -> Text:
        rate = task.fields.get("rate")
        rate = task.speed if rate is None else rate
        left = None if not rate or task.total is None else max(0.0, task.total - task.completed) / rate
        return Text(f"ETA {format_duration(left)}", style="progress.remaining")


class _CountColumn(ProgressColumn):
    """``done/total unit`` (``done %`` for a percentage)."""

    def render(self, task: Task) -> Text:
        return Text(count_text(task.completed, task.total, task.fields.get("unit", ""), percent=False), style="progress.download")


class LiveProgress:
    """Progress of one long command: ``with LiveProgress("collect", total, "frames") as live:`` then
    ``live.update(done)`` as work finishes and ``live.log(line)`` for lines that stay (they print
    above the bars). With ``watch=True`` it makes a heartbeat folder (:attr:`folder`, give it to the
    workers) and shows one line per running job; the folder is removed on exit. With
    ``count_running`` the main count includes the running jobs, so it moves between finished ones:
    ``"fraction"`` counts a job's done / total (a route 40 % driven counts 0.4 of a route),
    ``"units"`` its done in the main count's units (an episode's 57 recorded frames count 57 frames).
    While the block runs the count stops at ``total`` (work done in whole jobs overshoots, and a job's
    units may be more than the work keeps); once it ends the count is ``done`` alone, the exact figure.

    ``rate`` in :meth:`update` is the work's own throughput figure (e.g. training samples/s); without
    it the rate is done per second of this session. The ETA is the work left at that rate."""

    def __init__(self, what: str, total: float | None, unit: str, *, done: float = 0.0, watch: bool = False,
                 count_running: Literal["fraction", "units"] | None = None, console: Console | None = None,
                 plain_every_s: float = PLAIN_EVERY_S) -> None:
        self.console = console or Console(stderr=True)
        self.what, self.unit = what, unit
        self.total, self.done, self.note = total, float(done), ""
        self.rate: float | None = None
        self.plain_every_s = float(plain_every_s)
        self.terminal = self.console.is_terminal
        self.folder: str | None = tempfile.mkdtemp(prefix="tt-progress-") if watch else None
        self.count_running = count_running
        self._partial = 0.0
        self._ended = False
        self._t_enter = self._t0 = time.monotonic()
        self._done0 = float(done)
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._bars: Progress | None = None
        self._main: Any = None
        self._jobs: dict[str, Any] = {}

    # -- the work's side ------------------------------------------------------------------------

    def update(self, done: float, total: float | None = None, note: str | None = None, rate: float | None = None) -> None:
        """The work has ``done`` of ``total`` (unchanged if None) units; ``note`` is a short status
        (e.g. the loss); ``rate`` the work's own units per second."""
        self.done = float(done)
        if total is not None:
            self.total = total
        if note is not None:
            self.note = note
        if rate is not None:
            self.rate = float(rate)
        if self._bars is not None:
            self._bars.update(self._main, completed=self.shown(), total=self.total, note=self.note, rate=self.rate)

    def shown(self) -> float:
        """The main count: ``done``, plus the running jobs with ``count_running`` (up to ``total``,
        and only while the block runs)."""
        if not self.count_running or self._ended:
            return self.done
        return self.done + self._partial if self.total is None else min(self.done + self._partial, self.total)

    def start_at(self, done: float) -> None:
        """Set ``done`` as where this session started (work a resumed run already had), so that the
        session rate counts only what this session does."""
        self._t0, self._done0 = time.monotonic(), float(done)
        self.update(done)

    def log(self, line: str) -> None:
        """A line that stays in the output (above the bars in a terminal)."""
        self.console.print(line, markup=False, highlight=False, soft_wrap=True)

    # -- the display ----------------------------------------------------------------------------

    def session_rate(self) -> float | None:
        """Units done per second since this session started (None before any)."""
        dt, done = time.monotonic() - self._t0, self.shown()
        return (done - self._done0) / dt if dt > 0 and done > self._done0 else None

    def plain_line(self) -> str:
        """The one-line form: what, done/total, percent, rate, ETA, elapsed, note, running jobs."""
        jobs = read_heartbeats(self.folder)
        self._partial = self._running(jobs)
        done = self.shown()
        rate = self.rate if self.rate is not None else self.session_rate()
        left = max(0.0, self.total - done) / rate if rate and self.total is not None else None
        parts = [f"{self.what}: {count_text(done, self.total, self.unit)}", rate_text(rate, self.unit),
                 f"ETA {format_duration(left)}", f"elapsed {format_duration(time.monotonic() - self._t_enter)}"]
        if self.note:
            parts.append(self.note)
        if jobs:
            parts.append("running: " + ", ".join(_job_text(j) for j in jobs.values()))
        return "  ".join(parts)

    def _poll_jobs(self) -> None:
        assert self._bars is not None
        jobs = read_heartbeats(self.folder)
        self._partial = self._running(jobs)
        self._bars.update(self._main, completed=self.shown())
        for key in [k for k in self._jobs if k not in jobs]:
            self._bars.remove_task(self._jobs.pop(key))
        for key, j in jobs.items():
            if key not in self._jobs:
                self._jobs[key] = self._bars.add_task(f"  {j['label']}", total=j["total"], unit=j["unit"], note="", rate=None)
            self._bars.update(self._jobs[key], completed=j["done"], total=j["total"])

    def _running(self, jobs: dict[str, dict[str, Any]]) -> float:
        """What the running ``jobs`` add to the main count (see ``count_running``)."""
        return _units(jobs) if self.count_running == "units" else _fractions(jobs)

    def _loop(self) -> None:
        next_plain = time.monotonic() + self.plain_every_s
        while not self._stop.wait(POLL_S):
            if self._bars is not None:
                self._poll_jobs()
            elif time.monotonic() >= next_plain:
                next_plain += self.plain_every_s
                self.log(self.plain_line())

    def __enter__(self) -> "LiveProgress":
        if self.terminal:
            self._bars = Progress(TextColumn("{task.description}"), BarColumn(), _CountColumn(), _RateColumn(), _EtaColumn(),
                                  TimeElapsedColumn(), TextColumn("{task.fields[note]}"), console=self.console)
            self._main = self._bars.add_task(self.what, total=self.total, completed=self.done, unit=self.unit,
                                             note=self.note, rate=self.rate)
            self._bars.start()
        else:
            self.log(self.plain_line())
        self._thread = threading.Thread(target=self._loop, name="live-progress", daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc: Any) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        self._ended = True  # the work is over: what ran and did not finish counts no more
        if self._bars is not None:
            for task in self._jobs.values():
                self._bars.remove_task(task)
            self._bars.update(self._main, completed=self.done)
            self._bars.stop()
        elif not exc or exc[0] is None:  # after an error the error is the last word, not a progress line
            self.log(self.plain_line())
        if self.folder is not None:
            shutil.rmtree(self.folder, ignore_errors=True)


def _fractions(jobs: dict[str, dict[str, Any]]) -> float:
    """Sum of the running jobs' done / total."""
    return sum(min(1.0, j["done"] / j["total"]) for j in jobs.values() if j.get("total"))


def _units(jobs: dict[str, dict[str, Any]]) -> float:
    """Sum of the running jobs' done (in their own units)."""
    return sum(float(j["done"]) for j in jobs.values())


def _job_text(j: dict[str, Any]) -> str:
    if j.get("unit") == "%":
        return f"{j['label']} {j['done']:.0f} %"
    return f"{j['label']} {j['done']:,.0f} {j['unit']}"


class ProgressCallback:
    """A ``progress(done, total[, rate, note])`` callback for work that reports its own counts (a
    hash check, a training loop): it opens a :class:`LiveProgress` at its first call, so that another
    display shown before it (rich allows one at a time) has ended, and closes it once ``done`` reaches
    ``total`` (``close_when_done``) or at :meth:`close` (or the end of a ``with`` block). ``scale`` converts the work's units into the
    display's (bytes to MiB: ``1 / 2**20``)."""

    def __init__(self, what: str, unit: str, *, scale: float = 1.0, close_when_done: bool = True,
                 console: Console | None = None) -> None:
        self.what, self.unit, self.scale, self.close_when_done, self.console = what, unit, scale, close_when_done, console
        self.live: LiveProgress | None = None

    def __call__(self, done: float, total: float | None, rate: float | None = None, note: str | None = None) -> None:
        d, t = done * self.scale, None if total is None else total * self.scale
        if self.live is None:
            self.live = LiveProgress(self.what, t, self.unit, console=self.console).__enter__()
        self.live.update(d, t, note, None if rate is None else rate * self.scale)
        if self.close_when_done and total is not None and done >= total:
            self.close()

    def close(self, *exc: Any) -> None:
        """End the display; ``exc`` is ``__exit__``'s exception triple when the work failed."""
        if self.live is not None:
            self.live.__exit__(*(exc or (None, None, None)))
            self.live = None

    def __enter__(self) -> "ProgressCallback":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close(*exc)


#: The report of the stop under way (at most one): :func:`on_stop` leaves it, :func:`take_stop_report` takes it.
_reports: list[str] = []


@contextmanager
def on_stop(report: Callable[[], str]) -> Iterator[None]:
    """Run the block; when Ctrl-C or SIGTERM ends it (a KeyboardInterrupt), leave ``report()`` for
    the stop line and re-raise. ``report`` is called then, so it describes what is on disk at the
    stop; a report that fails is left out, since the stop line and exit code must come regardless."""
    try:
        yield
    except KeyboardInterrupt:
        try:
            r = report()
        except Exception:  # noqa: BLE001 - the stop itself must go on
            r = None
        if r is not None:
            _reports[:] = [r]
        raise


def take_stop_report() -> str | None:
    """The report :func:`on_stop` left (None if none), and forget it: one stop, one line."""
    return _reports.pop() if _reports else None
