"""The worker pools of ``run_suite(workers > 1)``. A record is a pure function of its job, so records
run in parallel equal a serial run bit for bit.

* :class:`Workers`: ``n`` spawned worker processes, one record at a time each. A worker that dies
  (segfault, OOM kill) leaves its route "Failed - Simulation crashed" with the reason in
  ``meta.error``; it is replaced and the suite goes on. Workers exit as soon as the parent process is
  gone (kill -9, SIGTERM);
* :class:`RayWorkers`: the records as Ray tasks (a local ``ray.init()`` or a running cluster), at most
  ``n`` in flight; a task whose worker dies is a crashed route, as with the process pool.

Both call ``done(job, record)`` for every finished record and ``died(job, reason)`` for every route
lost with its worker; the caller writes the records. With a ``heartbeats`` folder
(:class:`tt_envs.progress.LiveProgress`) every running route reports its completion there.
"""

from __future__ import annotations

import multiprocessing as mp
import os
from multiprocessing.connection import Connection, wait
from typing import Any, Callable

from tt_envs.leaderboard.benchmarks import load_benchmarks
from tt_envs.parallel import exit_with_parent, init_ray
from tt_leaderboard.agent import AgentFactory
from tt_leaderboard.route import Job, evaluate_route


def _worker_main(conn: Connection, parent_pid: int, agent: AgentFactory, bench_path: str | None, suite_name: str,
                 heartbeats: str | None) -> None:
    """A worker process: evaluate the jobs it is sent, one at a time, until it gets ``None``."""
    exit_with_parent(parent_pid)
    suite = load_benchmarks(bench_path).suite(suite_name)
    while True:
        job = conn.recv()
        if job is None:
            return
        conn.send((job.index, evaluate_route(agent, suite, job, heartbeats=heartbeats)))


class Workers:
    """``n`` worker processes fed one job at a time; a worker that dies is reported and replaced."""

    def __init__(self, n: int, agent: AgentFactory, bench_path: str | None, suite_name: str,
                 heartbeats: str | None = None) -> None:
        self._ctx = mp.get_context("spawn")
        self._args = (os.getpid(), agent, bench_path, suite_name, heartbeats)
        self._slots: list[list[Any]] = [self._start() for _ in range(n)]  # [process, connection, job or None]

    def _start(self) -> list[Any]:
        ours, theirs = self._ctx.Pipe()
        proc = self._ctx.Process(target=_worker_main, args=(theirs, *self._args), daemon=True)
        proc.start()
        theirs.close()
        return [proc, ours, None]

    def run(self, jobs: list[Job], done: Callable[[Job, dict], None], died: Callable[[Job, str], None]) -> None:
        queue = list(jobs)
        try:
            while queue or any(slot[2] is not None for slot in self._slots):
                for slot in self._slots:
                    if slot[2] is None and queue:
                        slot[2] = queue.pop(0)
                        slot[1].send(slot[2])
                busy = [slot for slot in self._slots if slot[2] is not None]
                ready = set(wait([x for slot in busy for x in (slot[1], slot[0].sentinel)]))
                for slot in busy:
                    proc, conn, job = slot
                    if conn in ready or conn.poll():
                        try:
                            _index, rec = conn.recv()
                        except (EOFError, OSError):
                            pass
                        else:
                            slot[2] = None
                            done(job, rec)
                            continue
                    if proc.sentinel in ready or not proc.is_alive():
                        proc.join()
                        died(job, f"the worker process running this route exited with code {proc.exitcode}")
                        conn.close()
                        slot[:] = self._start()
        finally:
            self.close()

    def close(self) -> None:
        for proc, conn, _job in self._slots:
            try:
                conn.send(None)
            except (OSError, ValueError):
                pass
        for proc, conn, _job in self._slots:
            proc.join(timeout=5)
            if proc.is_alive():
                proc.kill()
                proc.join()
            conn.close()


def _ray_job(agent: AgentFactory, bench_path: str | None, suite_name: str, heartbeats: str | None, job: Job) -> dict:
    """One record in a Ray worker (the same pure function of the job as a process-pool worker)."""
    return evaluate_route(agent, load_benchmarks(bench_path).suite(suite_name), job, heartbeats=heartbeats)


class RayWorkers:
    """Records as Ray tasks (``ray.init()`` locally, or ``address`` of a running cluster); at most
    ``n`` in flight. A task whose worker dies is a crashed route, as with the process pool."""

    def __init__(self, n: int, agent: AgentFactory, bench_path: str | None, suite_name: str, address: str | None,
                 heartbeats: str | None = None) -> None:
        self.ray = ray = init_ray(address)
        self.n = n
        self.args = (agent, bench_path, suite_name, heartbeats)
        self.task = ray.remote(num_cpus=1, max_retries=0)(_ray_job)

    def run(self, jobs: list[Job], done: Callable[[Job, dict], None], died: Callable[[Job, str], None]) -> None:
        queue, refs = list(jobs), {}
        while queue or refs:
            while queue and len(refs) < self.n:
                job = queue.pop(0)
                refs[self.task.remote(*self.args, job)] = job
            ready, _ = self.ray.wait(list(refs), num_returns=1)
            job = refs.pop(ready[0])
            try:
                rec = self.ray.get(ready[0])
            except (self.ray.exceptions.WorkerCrashedError, self.ray.exceptions.NodeDiedError,
                    self.ray.exceptions.RayActorError) as e:
                died(job, f"the Ray worker running this route died: {type(e).__name__}")
                continue
            done(job, rec)
