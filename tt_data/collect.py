"""``thinktwice collect``: the episode plan, run serially, on a process pool or on Ray, resumably.

What gets collected is decided by the config alone: episode ``k`` is :func:`~tt_data.record.plan_episode`
``(cfg, k)``, and the collection is the shortest *prefix* ``0 … K`` of the plan whose kept frames
reach ``--frames``. Workers may finish episodes past ``K`` while the prefix completes; those files are
removed, so a serial run, a run on 2 workers, a Ray run and a resumed run all hold the same episode
files (byte for byte: :func:`tt_data.episode.EpisodeWriter` writes no timestamps).

Crash safety: an episode file appears only complete (temp + rename); ``index.json`` is rewritten
atomically after each one. A killed worker loses its current episode, nothing else; ``--resume``
removes stray temporary files, keeps every finished episode of the same plan (the index entry, or the
file's own metadata when the index missed it) and runs the rest; a kept episode whose bytes no longer
match the index's sha256 stops the resume (:mod:`tt_data.integrity`; delete the file and resume again
to re-collect it, bit for bit). A resume with a different config is
refused, naming the differing keys.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import resource
import tempfile
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any, Callable, Literal

import cv2

from tt_agents.registry import AgentLoadError, agent_class, known_agents
from tt_data import teacher_io
from tt_data.episode import EpisodeFile, ShardError, sha256_file
from tt_data.index import episode_filename, read_index, write_index
from tt_data.integrity import check_episodes
from tt_data.record import plan_episode, record_episode
from tt_data.schema import CollectConfig, frame_fields
from tt_envs.parallel import exit_with_parent, init_ray
from tt_envs.towns import GENERATOR_VERSION

__all__ = ["collect", "CollectError", "check_driver", "run_episode"]

#: Never plan more than this many episodes (a plan whose episodes keep no frame would loop forever).
MAX_EPISODES = 100_000


class CollectError(ValueError):
    """A collection that cannot start (bad driver, output folder, resume mismatch)."""


def check_driver(name: str) -> None:
    """A registered (or ``module:Class``) privileged agent, else a :class:`CollectError` listing them."""

    try:
        cls = agent_class(name)
    except AgentLoadError as e:
        raise CollectError(f"driver: {e}") from None
    if not getattr(cls, "privileged", False):
        priv = [n for n in known_agents() if getattr(_safe_class(n), "privileged", False)]
        raise CollectError(f"driver: {name!r} is not a privileged agent; privileged agents: {', '.join(priv)}")


def _safe_class(n: str):
    try:
        return agent_class(n)
    except Exception:  # noqa: BLE001
        return None


def run_episode(cfg_dict: dict, k: int, out_dir: str, heartbeats: str | None = None) -> dict:
    """Worker entry point (picklable): record episode ``k`` into ``out_dir`` (its frames reported in
    ``heartbeats`` as it drives); its index entry."""
    import torch

    torch.set_num_threads(1)  # one core per worker: the teacher's convs, OpenCV's resizes
    cv2.setNumThreads(1)

    cfg = CollectConfig.from_dict(cfg_dict)
    e = record_episode(cfg, plan_episode(cfg, k), Path(out_dir) / episode_filename(k), heartbeats)
    e["worker_pid"] = os.getpid()
    e["worker_peak_rss_mb"] = round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0, 1)  # Linux: KiB
    return e


def _entry_from_file(path: Path) -> dict:
    ep = EpisodeFile(path)
    try:
        m = ep.meta
        e = {"episode": int(m["episode"]), "file": path.name, "town": m["town"], "town_generator": m.get("town_generator", ""),
             "route": m["route"], "driver": m["driver"],
             "weather": f"{m['weather']}{m['daylight']}", "vehicles": m["vehicles"], "pedestrians": m["pedestrians"],
             "rows": int(m["rows"]), "frames": int(m["frames"]), "critical_frames": int(m.get("critical_frames", 0)),
             "dropped": m["dropped"], "end": m["end"],
             "emergency_brake_frames": m["emergency_brake_frames"], "sha256": sha256_file(path), "bytes": path.stat().st_size}
        _ = ep.rows
        return e
    finally:
        ep.close()


def _check_out(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".write-test.", dir=out)
        os.close(fd)
        os.unlink(tmp)
    except OSError as e:
        raise CollectError(f"--out: cannot write to {out}: {e.strerror or e}") from None


class _Serial:
    def __init__(self, cfg: dict, out: str, heartbeats: str | None) -> None:
        self.cfg, self.out, self.todo, self.heartbeats = cfg, out, [], heartbeats

    def slots(self) -> int:
        return 1

    def submit(self, k: int) -> None:
        self.todo.append(k)

    def next_done(self) -> tuple[int, dict]:
        k = self.todo.pop(0)
        return k, run_episode(self.cfg, k, self.out, self.heartbeats)

    def pending(self) -> int:
        return len(self.todo)

    def close(self, abort: bool = False) -> None:
        self.todo.clear()


class _Pool:
    def __init__(self, cfg: dict, out: str, workers: int, heartbeats: str | None) -> None:
        self.cfg, self.out, self.workers, self.heartbeats = cfg, out, workers, heartbeats
        self.ex = ProcessPoolExecutor(workers, mp_context=mp.get_context("spawn"), initializer=exit_with_parent,
                                      initargs=(os.getpid(),))
        self.fut: dict[Future, int] = {}

    def slots(self) -> int:
        return self.workers

    def submit(self, k: int) -> None:
        self.fut[self.ex.submit(run_episode, self.cfg, k, self.out, self.heartbeats)] = k

    def next_done(self) -> tuple[int, dict]:
        done, _ = wait(list(self.fut), return_when=FIRST_COMPLETED)
        f = min(done, key=lambda x: self.fut[x])
        k = self.fut.pop(f)
        return k, f.result()

    def pending(self) -> int:
        return len(self.fut)

    def close(self, abort: bool = False) -> None:
        """Shut the pool down; with ``abort`` (a stop signal, an error) end the running episodes
        first instead of waiting for them: a resume collects them again, bit for bit."""
        for f in self.fut:
            f.cancel()
        if abort:  # the executor has no public way to end running tasks; its processes are ours to end
            for proc in list((getattr(self.ex, "_processes", None) or {}).values()):
                proc.terminate()
        self.ex.shutdown(wait=True, cancel_futures=True)


class _Ray:
    def __init__(self, cfg: dict, out: str, workers: int, address: str | None, heartbeats: str | None) -> None:
        try:
            self.ray = ray = init_ray(address)
        except RuntimeError as e:
            raise CollectError(str(e)) from None
        self.remote = ray.remote(num_cpus=1)(run_episode)
        self.cfg, self.out, self.heartbeats = cfg, out, heartbeats
        self.workers = max(1, int(workers))
        self.refs: dict[Any, int] = {}

    def slots(self) -> int:
        return self.workers

    def submit(self, k: int) -> None:
        self.refs[self.remote.remote(self.cfg, k, self.out, self.heartbeats)] = k

    def next_done(self) -> tuple[int, dict]:
        ready, _ = self.ray.wait(list(self.refs), num_returns=1)
        r = ready[0]
        k = self.refs.pop(r)
        return k, self.ray.get(r)

    def pending(self) -> int:
        return len(self.refs)

    def close(self, abort: bool = False) -> None:
        for r in list(self.refs):
            try:
                if abort:
                    self.ray.cancel(r, force=True)
                else:
                    self.ray.get(r)  # let in-flight episodes finish (their files are removed below)
            except Exception:  # noqa: BLE001
                pass
        self.refs.clear()


def collect(cfg: CollectConfig, out: str | Path, *, workers: int = 1, resume: bool = False,
            backend: Literal["process", "ray"] = "process", ray_address: str | None = None,
            progress: Callable[[int, int, dict | None], None] | None = None, heartbeats: str | None = None) -> dict:
    """Collect ``cfg.frames`` kept frames into ``out``; return the index document.

    ``progress(kept_frames, cfg.frames, entry)`` runs once with ``entry=None`` before the first new
    episode (the frames a ``resume`` kept), then after every finished episode with its index entry.
    With ``heartbeats`` (a :class:`~tt_envs.progress.LiveProgress` folder) each running episode reports
    its recorded frames there."""
    out = Path(out)
    check_driver(cfg.driver)
    if backend not in ("process", "ray"):
        raise CollectError(f"--backend: expected 'process' or 'ray', got {backend!r}")
    if workers < 1:
        raise CollectError(f"--workers: must be >= 1, got {workers}")
    _check_out(out)
    plan_cfg = cfg.plan_dict()
    old = read_index(out)
    existing = sorted(out.glob("ep_*.h5"))
    if (old is not None or existing) and not resume:
        raise CollectError(f"--out: {out} already holds a collection; pass --resume to continue it, or use a new folder")
    if old is not None:
        prev = dict(old.get("config") or {})
        prev.pop("frames", None)
        diff = sorted(k for k in set(prev) | set(plan_cfg) if prev.get(k) != plan_cfg.get(k))
        if diff:
            raise CollectError(f"--resume: {out} was collected with another config; differing keys: {', '.join(diff)}")
        if int(old.get("frames", 0)) > cfg.frames and int((old.get("config") or {}).get("frames", 0)) > cfg.frames:
            raise CollectError(f"--resume: {out} already holds {old['frames']} frames, more than --frames {cfg.frames}; "
                               "a resume never drops finished episodes (ask for at least as many frames)")
    for t in out.glob(".ep_*.tmp"):
        t.unlink()
    known = {e["file"]: e for e in (old or {}).get("episodes", [])}
    done: dict[int, dict] = {}
    for f in existing:
        e = known.get(f.name)
        if e is None or e.get("bytes") != f.stat().st_size:
            try:
                e = _entry_from_file(f)
            except (ShardError, KeyError, OSError, ValueError):
                e = None
            if e is None or f.name != episode_filename(e["episode"]) or e["driver"] != cfg.driver:
                f.unlink()  # not a finished episode of this plan: redo it
                continue
        done[int(e["episode"])] = e
    # a kept episode is part of the result: it must still be the file the index recorded
    check_episodes(out, [e for e in done.values() if known.get(e["file"]) is e])
    stale = sorted(k for k, e in done.items() if e.get("town_generator") and e["town_generator"] != GENERATOR_VERSION)
    if stale:
        e = done[stale[0]]
        raise CollectError(f"--resume: episode {stale[0]} ({e['town']}) was collected on town generator "
                           f"{e['town_generator']!r}, this code has {GENERATOR_VERSION!r}; the same seeds now give other "
                           f"towns, so collect into a new folder ({len(stale)} episode(s) affected)")
    fields = _fields_doc(cfg)

    def prefix() -> tuple[int | None, int]:
        total, k = 0, 0
        while k in done:
            total += int(done[k]["frames"])
            if total >= cfg.frames:
                return k, total
            k += 1
        return None, total

    def write(eps: list[dict]) -> dict:
        return write_index(out, {**cfg.plan_dict(), "frames": cfg.frames}, eps, fields, {"backend": backend, "workers": workers})

    cfg_dict = cfg.as_dict()
    K, _ = prefix()
    be: Any = None
    if K is None:
        be = _Serial(cfg_dict, str(out), heartbeats) if workers == 1 and backend == "process" else (
            _Pool(cfg_dict, str(out), workers, heartbeats) if backend == "process"
            else _Ray(cfg_dict, str(out), workers, ray_address, heartbeats))
        if progress:
            progress(prefix()[1], cfg.frames, None)
        nxt = 0
        try:
            while K is None:
                while be.pending() < be.slots():
                    while nxt in done:
                        nxt += 1
                    if nxt >= MAX_EPISODES:
                        break
                    be.submit(nxt)
                    nxt += 1
                if be.pending() == 0:
                    raise CollectError(f"collect: {MAX_EPISODES} episodes planned without reaching {cfg.frames} frames")
                k, e = be.next_done()
                done[k] = e
                K, total = prefix()
                write([done[j] for j in sorted(done) if K is None or j <= K])
                if progress:
                    progress(total, cfg.frames, e)
        except BaseException:  # a stop signal or an error: what finished is in the index already
            be.close(abort=True)
            raise
        be.close()
    # episodes past the prefix (finished by other workers meanwhile, or while the pool shut down) are not part of it
    for j in [j for j in done if j > K]:
        done.pop(j)
    for f in out.glob("ep_*.h5"):
        if f.stem[3:].isdigit() and int(f.stem[3:]) > K:
            f.unlink()
    for t in out.glob(".ep_*.tmp"):
        t.unlink()
    return write([done[j] for j in sorted(done)])


def _fields_doc(cfg: CollectConfig) -> list[dict]:
    tio = teacher_io.load(cfg.checkpoint)
    return [{"name": f.name, "dtype": f.dtype, "shape": list(f.shape), "codec": f.codec, "doc": f.doc}
            for f in frame_fields(cfg, tio.bev_shape, tio.map_shapes())]

