"""``thinktwice student train``: the training loop every student shares (CleanRL-style, top to bottom).

A run folder ``RUN`` holds::

    config.json        model, resolved config, data folder and the sha256 of its index.json
    state.pt           the resumable state: weights, AdamW, step, position in the data, RNG, time spent
    last.pt, best.pt   model files (:mod:`students.checkpoint`): the newest epoch, the lowest val loss
    metrics.csv        one row per epoch: train / val loss and terms, lr, samples/s, walls, closed-loop DS
    train_log.csv      one row per ``log_every_steps``
    tb/                TensorBoard events (SB3's convention: ``tensorboard --logdir RUN/tb``)
    sessions.json      command, commit, start and wall time of every session

Determinism: the order of epoch ``e`` is a ``randperm`` of the epoch's pool (every frame, plus extra
copies of the teacher's restarts from standstill with ``restart_repeat``) under a generator seeded ``(seed, e)``; a
global batch is the next ``batch_size`` indices (the last incomplete one dropped); process ``r`` of
``N`` takes its contiguous share. Dropout draws from torch's global RNG, saved in ``state.pt``. So
``--resume`` from any step reproduces the uninterrupted run exactly (a test checks the weights).

Throughput, one definition (:func:`samples_per_s`) for ``metrics.csv``, ``train_log.csv``, the
step lines, the progress bar and ``perf/bench_student.py --data``: training samples over the wall
time of the training loop (data loading, optimizer steps, periodic state saves) in the current epoch
of this session. Validation and the closed loop are timed apart (``wall_val_s``,
``wall_closed_loop_s`` in ``metrics.csv``).

The learning rate is a pure function of the step (``step``: ×gamma every ``step_epochs``; ``cosine``:
to 0 over the run), set before each update, so nothing else needs saving.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import resource
import shlex
import signal
import sys
import threading
import time
from contextlib import nullcontext
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping

import numpy as np
import torch
from torch.utils.data import DataLoader, Sampler

from students.checkpoint import build_model, load_backbone, load_model, save_model
from students.config import ConfigModel
from students.data import restart_mask
from students.registry import student
from students.distributed import DistInfo, barrier, init_distributed, rank_slice, shutdown
from students.teacher_init import frozen_now, load_teacher_layers, teacher_checkpoint_for, teacher_parameters
from teacher.val_suites import benchmarks_for
from tt_agents.registry import agent_factory
from tt_data import integrity
from tt_data.episode import ShardError
from tt_envs.config import deep_update
from tt_envs.fileio import append_csv_row, atomic_write_bytes, atomic_write_json, sha256_file
from tt_leaderboard.runner import run_suite
from tt_envs.provenance import git_commit, machine

__all__ = ["train", "RunFolder", "EpochSampler", "frames_for", "loss_for", "lr_at", "ResumeError", "resume_config"]


class ResumeError(ValueError):
    pass


#: train keys a ``--resume`` may change: how the run is executed and checked, never what it computes
RESUMABLE_KEYS = ("closed_loop_every", "closed_loop_suite", "wall_budget_s", "num_workers", "torch_threads",
                  "log_every_steps", "checkpoint_every_steps")


def _leaves(d: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"a": {"b": 1}}`` → ``{"a.b": 1}``."""
    out: dict[str, Any] = {}
    for k, v in d.items():
        out.update(_leaves(v, f"{prefix}{k}.") if isinstance(v, Mapping) else {f"{prefix}{k}": v})
    return out


def resume_config(stored: ConfigModel, overrides: Mapping[str, Any] | None) -> ConfigModel:
    """The config a ``--resume`` trains with: the run's ``stored`` config with ``overrides`` (the
    nested ``--set`` form of :func:`tt_envs.config.parse_set_options`, any section) on top.

    The overrides are validated by the config class on top of the stored config, then compared with
    it value by value as the config holds them (``1`` = ``1.0`` for a float, a list = a tuple): one
    equal to the stored value changes nothing, so the run's original ``--set`` options may be
    repeated; a differing one is applied for ``train.`` :data:`RESUMABLE_KEYS` and otherwise refused
    with a :class:`ResumeError` naming the key, the stored value and the given one."""
    if not overrides:
        return stored
    given = type(stored).from_dict(deep_update(stored.model_dump(), overrides))  # a ConfigError names a bad key or value
    was, now = _leaves(stored.as_dict()), _leaves(given.as_dict())
    allowed = {f"train.{k}" for k in RESUMABLE_KEYS}
    bad = sorted(k for k in set(was) | set(now) if was.get(k) != now.get(k) and k not in allowed)
    if bad:
        k = bad[0]
        more = f"; {', '.join(bad[1:])} differ too" if len(bad) > 1 else ""
        raise ResumeError(f"--resume: {k} cannot change on resume (the run has {was.get(k)!r}, --set gave {now.get(k)!r}{more}; "
                          f"only train.{', train.'.join(RESUMABLE_KEYS)} may)")
    return given


def frames_for(name: str, cfg: ConfigModel, data: str | Path):
    """(train split, val split, data facts for config.json) of student ``name`` (its registry entry)."""
    return student(name).frames_for(cfg, data)


def target_scales(facts: dict) -> dict[str, float]:
    """What each teacher target was divided by, from a student's frames facts (``feature_scale``: TCP's
    feature; ``target_scales``: ThinkTwice's feature and maps)."""
    out = dict(facts.get("target_scales") or {})
    if "feature_scale" in facts:
        out["teacher_feature"] = float(facts["feature_scale"])
    return out


def epoch_pool(train_set, t) -> np.ndarray:
    """The indices an epoch permutes: every frame once, the teacher's restarts from standstill
    (:func:`students.data.restart_mask`) ``restart_repeat`` times."""
    pool = np.arange(len(train_set))
    if t.restart_repeat > 1:
        extra = np.flatnonzero(restart_mask(train_set.base, t.restart_speed))
        pool = np.concatenate([pool, np.tile(extra, t.restart_repeat - 1)])
    return pool


#: ``model`` keys an ``init_from`` checkpoint may differ in: they change what a layer is fed, not its
#: shape (``speed_input: false`` zeroes the speed slot of the measurement vector), so the weights load
#: one to one and training adapts them (a copycat fine-tune of a student trained with its speed)
INIT_FROM_MAY_DIFFER = ("speed_input",)


def init_state(name: str, cfg: ConfigModel, path: Path) -> dict[str, torch.Tensor]:
    """The weights of student checkpoint ``path`` (``train.init_from``), checked before the run folder
    is written: it must hold the same model with the same ``model`` config, but for
    :data:`INIT_FROM_MAY_DIFFER` (the differing keys are named)."""
    if not path.is_file():
        raise FileNotFoundError(f"train.init_from: {path} does not exist")
    _, theirs, net, _ = load_model(path, expect=name)  # its format and model name checked there
    mine, theirs = cfg.as_dict()["model"], theirs.as_dict()["model"]
    diff = sorted(k for k in set(mine) | set(theirs) if mine.get(k) != theirs.get(k) and k not in INIT_FROM_MAY_DIFFER)
    if diff:
        raise ValueError(f"train.init_from: {path} was trained with another model config; differing keys: model.{', model.'.join(diff)}")
    return net.state_dict()


def loss_for(name: str) -> Callable:
    return student(name).loss_fn()


class RunFolder:
    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.config = self.root / "config.json"
        self.state = self.root / "state.pt"
        self.last = self.root / "last.pt"
        self.best = self.root / "best.pt"
        self.metrics = self.root / "metrics.csv"
        self.log = self.root / "train_log.csv"
        self.tb = self.root / "tb"
        self.sessions = self.root / "sessions.json"


class EpochSampler(Sampler[int]):
    """This process's indices of epoch ``epoch`` from global batch ``start_batch`` on: a permutation of
    ``pool`` (item indices, repeats allowed; see module doc)."""

    def __init__(self, pool: np.ndarray, batch_size: int, seed: int, epoch: int, start_batch: int, info: DistInfo,
                 max_batches: int | None = None) -> None:
        self.pool, self.B, self.seed, self.epoch, self.start = np.asarray(pool), batch_size, seed, epoch, start_batch
        self.part = rank_slice(batch_size, info)
        self.batches = batches_per_epoch(len(self.pool), batch_size, max_batches)

    def __iter__(self) -> Iterator[int]:
        g = torch.Generator().manual_seed(int(self.seed) * 100_003 + int(self.epoch))
        perm = self.pool[torch.randperm(len(self.pool), generator=g).numpy()].tolist()
        for b in range(self.start, self.batches):
            yield from perm[b * self.B : (b + 1) * self.B][self.part]

    def __len__(self) -> int:
        return (self.batches - self.start) * (self.part.stop - self.part.start)


def samples_per_s(samples: int, wall_s: float) -> float:
    """The run's one throughput figure: training samples over the training loop's wall seconds
    (see the module docstring for what that wall time holds)."""
    return samples / max(wall_s, 1e-9)


def batches_per_epoch(n: int, batch_size: int, cap: int | None) -> int:
    k = n // batch_size
    return min(k, cap) if cap else k


def lr_at(step: int, steps_per_epoch: int, t) -> float:
    """Learning rate before optimizer step ``step`` (0-based)."""
    if t.schedule == "cosine":
        total = max(1, t.epochs * steps_per_epoch)
        return t.lr * 0.5 * (1.0 + math.cos(math.pi * min(step, total) / total))
    return t.lr * t.step_gamma ** ((step // max(1, steps_per_epoch)) // t.step_epochs)


def _autocast(amp: str, device: str):
    if amp == "off" or (amp == "auto" and not device.startswith("cuda")):
        return nullcontext(), None
    dtype = torch.bfloat16 if amp == "bf16" else torch.float16
    kind = "cuda" if device.startswith("cuda") else "cpu"
    scaler = torch.amp.GradScaler(kind) if dtype == torch.float16 and kind == "cuda" else None
    return torch.autocast(kind, dtype=dtype), scaler


def _to(batch: dict[str, torch.Tensor], device: str) -> dict[str, torch.Tensor]:
    return {k: v.to(device, non_blocking=True) for k, v in batch.items()}


def _truncate_csv(path: Path, key: str, upto: float) -> None:
    """Drop rows logged after the state being resumed (a session killed after its last checkpoint)."""
    if not path.is_file():
        return
    rows = list(csv.DictReader(path.open()))
    keep = [r for r in rows if float(r[key]) <= upto]
    if len(keep) != len(rows) and rows:
        with path.open("w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(keep)


@torch.no_grad()
def evaluate(net, loader, loss_fn, forward, cfg, device: str, max_batches: int | None) -> dict[str, float]:
    net.eval()
    sums: dict[str, float] = {}
    n = 0
    for i, batch in enumerate(loader):
        if max_batches and i >= max_batches:
            break
        batch = _to(batch, device)
        total, parts = loss_fn(forward(net, batch), batch, cfg.loss)
        k = len(batch["speed"])
        for name, v in {"loss": float(total), **parts}.items():
            sums[name] = sums.get(name, 0.0) + v * k
        n += k
    net.train()
    return {k: v / max(n, 1) for k, v in sums.items()}


def closed_loop(name: str, model_file: Path, suite: str, log: Callable[[str], None]) -> dict[str, float]:
    """DS / RC / IS of ``model_file`` on a validation suite of the training towns."""
    bench = benchmarks_for(suite)
    threads = torch.get_num_threads()
    # the agent runs in this process: it sets its own (one) torch thread, and building its network
    # draws initial weights from torch's RNG, which the training's dropout continues from afterwards
    with torch.random.fork_rng(devices=[]):
        try:
            agent = student(name).agent
            if agent is None:
                raise ValueError(f"train.closed_loop_every: the {name!r} student has no agent to drive")
            res = run_suite(agent_factory(agent, {"checkpoint": str(model_file)}), suite, workers=1, benchmarks_path=bench, log=log)
        finally:
            torch.set_num_threads(threads)
    sc = res["global_record"]["scores"]
    return {"ds": float(sc["score_composed"]), "rc": float(sc["score_route"]), "is": float(sc["score_penalty"])}


class _StopSignals:
    """SIGINT (Ctrl-C) and SIGTERM during training set :attr:`name`; the loop then finishes its step,
    saves the state and says how to resume, and :func:`train` re-raises (KeyboardInterrupt; exit
    143). A second signal acts at once (the previous handler is back). Single-process runs only: under
    torchrun the ranks would stop at different steps."""

    def __init__(self, enabled: bool) -> None:
        self.name: str | None = None
        self._old: dict[int, Any] = {}
        if enabled and threading.current_thread() is threading.main_thread():
            for s in (signal.SIGINT, signal.SIGTERM):
                self._old[s] = signal.signal(s, self._handle)

    def _handle(self, signum: int, _frame: Any) -> None:
        self.name = signal.Signals(signum).name
        signal.signal(signum, self._old[signum])

    def restore(self) -> None:
        for s, h in self._old.items():
            signal.signal(s, h)
        self._old = {}


def split_line(train_set: Any, val_set: Any, val_fraction: float) -> str:
    """The split a run trains on, in one line; it says so when ``val_fraction`` by episode is out of reach
    (a collection of a few episodes puts far more, or no, frames into val)."""
    ne_t, ne_v = (len(getattr(getattr(d, "base", None), "episodes", ())) for d in (train_set, val_set))
    n = len(train_set) + len(val_set)
    share = len(val_set) / max(n, 1)
    line = (f"split: {ne_v} of {ne_t + ne_v} episodes are val ({len(val_set)} of {n} frames, {100 * share:.0f} %; "
            f"train.val_fraction {val_fraction:g} by episode)")
    if ne_t + ne_v and abs(ne_v / (ne_t + ne_v) - val_fraction) > max(0.05, val_fraction / 2):
        line += f"; {100 * val_fraction:.0f} % is out of reach with {ne_t + ne_v} episodes"
    return line


def _exit_quietly(_signum: int, _frame: Any) -> None:
    os._exit(0)


def worker_stop_handlers(_worker_id: int) -> None:
    """A DataLoader worker's ``worker_init_fn``: the worker ignores SIGINT and exits with status 0 on
    SIGTERM, whoever sends it. A stop sent to the whole process group (Ctrl-C in a terminal, ``pkill -f``, a
    scheduler's kill) reaches the workers too. torch's own handler exits cleanly only for its parent's
    SIGTERM; a worker killed by anyone else's made the main process's SIGCHLD check raise "worker killed
    by signal" in the middle of a step, before it saved. A clean exit reads as a normal one, so the main
    process (:class:`_StopSignals`) finishes the step in hand and saves; a worker that ignored SIGTERM
    instead would hang the interpreter's exit, whose multiprocessing clean-up terminates and then joins
    every worker still alive."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _exit_quietly)


def _batches(loader: DataLoader, save_state: Callable[[], None], st: dict[str, Any], rf: "RunFolder",
             data: Path, signals: _StopSignals) -> Iterator[Any]:
    """The loader's batches; a row that fails to decode saves the state (at the last finished step,
    so ``--resume`` redoes this batch) and stops with one line naming the file and frame. A DataLoader
    worker's error arrives with its traceback in the message: its last line is the reader's own. A
    worker gone while a stop is pending (:func:`worker_stop_handlers`) ends the batches there."""
    it = iter(loader)
    while True:
        try:
            batch = next(it)
        except StopIteration:
            return
        except ShardError as e:
            save_state()
            msg = str(e).strip().splitlines()[-1].removeprefix("tt_data.episode.ShardError: ")
            raise ShardError(f"{msg}; training stopped at step {st['step']} (state saved in {rf.state}): re-collect "
                             f"that episode (delete it, then thinktwice collect ... --resume into {data}) and "
                             "train again with --resume") from None
        except RuntimeError:
            if signals.name:
                return
            raise
        yield batch


def open_run(name: str, cfg: ConfigModel, rf: RunFolder, data: Path, index_sha: str | None, resume: bool,
             resume_overrides: dict[str, Any] | None) -> ConfigModel:
    """The config this session trains with: ``cfg`` for a new run (refused where ``rf`` already holds
    one); on ``resume`` the run's stored config with ``resume_overrides`` (every ``--set``, nested as
    :func:`~tt_envs.config.parse_set_options` gives them) checked and applied by :func:`resume_config`:
    a value equal to the stored one is a no-op, a differing one is applied for ``train.``
    :data:`RESUMABLE_KEYS` only. Refused for another model, another data index, or a differing key
    outside that list."""
    if not resume:
        if rf.state.is_file() or rf.config.is_file():
            raise ResumeError(f"--out: {rf.root} already holds a run; pass --resume to continue it or choose another folder")
        return cfg
    if not rf.state.is_file():
        raise ResumeError(f"--resume: {rf.state} does not exist (nothing to resume in {rf.root})")
    doc = json.loads(rf.config.read_text())
    if doc["model"] != name:
        raise ResumeError(f"--resume: {rf.root} trains {doc['model']!r}, not {name!r}")
    stored = resume_config(student(name).config.from_dict(doc["config"]), resume_overrides)
    if index_sha != doc.get("data_index_sha256"):
        raise ResumeError(f"--resume: the index of {data} differs from the run's ({doc.get('data')})")
    return stored


def write_run_config(rf: RunFolder, name: str, cfg: ConfigModel, data: Path, index_sha: str | None, train_set: Any,
                     val_set: Any, pool: np.ndarray, facts: dict, teacher_ckpt: Path | None) -> None:
    """``config.json``: the model, the resolved config, the data and the sha256 of every file the run
    starts from (the data index, ``init_from``, the teacher, ``backbone_from``)."""
    t = cfg.train  # type: ignore[attr-defined]
    rf.root.mkdir(parents=True, exist_ok=True)
    atomic_write_json(rf.config, {"model": name, "config": cfg.as_dict(), "data": str(data.resolve()),
                                  "data_index_sha256": index_sha,
                                  "train_frames": len(train_set), "val_frames": len(val_set),
                                  "epoch_items": len(pool), **facts,
                                  **({"init_from_sha256": sha256_file(Path(t.init_from))} if t.init_from else {}),
                                  **({"teacher_checkpoint": str(teacher_ckpt), "teacher_sha256": sha256_file(teacher_ckpt)}
                                     if teacher_ckpt is not None else {}),
                                  **({"backbone_from_sha256": sha256_file(Path(t.backbone_from))} if t.backbone_from else {})})


def build_student(name: str, cfg: ConfigModel, device: str, init: dict[str, torch.Tensor] | None, fresh: bool,
                  teacher_ckpt: Path | None, facts: dict, say: Callable[[str], None]) -> torch.nn.Module:
    """The student network, seeded with ``train.seed``: ``init_from``'s weights, or on a ``fresh`` run
    the perception backbone (``backbone_from``) and the teacher's layers (``teacher_init``) loaded in."""
    t = cfg.train  # type: ignore[attr-defined]
    torch.manual_seed(t.seed)
    net = build_model(name, cfg).to(device)
    if init is not None:
        net.load_state_dict(init)
    elif fresh:
        if t.backbone_from:
            say(f"backbone_from: {load_backbone(net, t.backbone_from)} tensors from {t.backbone_from}")
        if teacher_ckpt is not None:
            loaded = load_teacher_layers(net, teacher_ckpt, target_scales(facts))
            say(f"teacher_init ({t.teacher_init}): {len(loaded)} tensors from {teacher_ckpt}")
    return net


class _Session:
    """One session of a run: the network, optimizer and progress ``st`` of :func:`train`'s loop, and
    what each optimizer step, epoch end and state save does with them.

    ``st`` holds the epoch, the batch within it, the step, the time spent, the best val loss and the
    current epoch's running loss sums, so a resumed epoch reports the same means."""

    def __init__(self, name: str, cfg: ConfigModel, rf: RunFolder, info: DistInfo, net: torch.nn.Module,
                 resume: bool, command: str | None, threads: int, say: Callable[[str], None]) -> None:
        self.name, self.cfg, self.rf, self.info, self.net, self.say = name, cfg, rf, info, net, say
        t = self.t = cfg.train  # type: ignore[attr-defined]
        self.opt = torch.optim.AdamW(net.parameters(), lr=t.lr, weight_decay=t.weight_decay)
        self.st: dict[str, Any] = {"epoch": 0, "batch": 0, "step": 0, "elapsed_s": 0.0, "best_val": None, "sums": {}}
        if resume:
            s = torch.load(rf.state, map_location=info.device, weights_only=False)
            net.load_state_dict(s["model"])
            self.opt.load_state_dict(s["optimizer"])
            torch.set_rng_state(s["rng"])
            self.st = {"sums": {}, **s["progress"]}
            _truncate_csv(rf.log, "step", self.st["step"])
            _truncate_csv(rf.metrics, "step", self.st["step"])
        self.ddp = torch.nn.parallel.DistributedDataParallel(net) if info.world > 1 else net
        self.loss_fn = loss_for(name)
        self.forward = student(name).forward_fn()
        self.autocast, self.scaler = _autocast(t.amp, info.device)
        self.held = teacher_parameters(net) if t.teacher_init in ("frozen", "warmup") else []
        self.writer = None
        if info.main:
            from torch.utils.tensorboard import SummaryWriter

            self.writer = SummaryWriter(str(rf.tb), purge_step=self.st["step"] + 1 if resume else None)
        self.sessions = json.loads(rf.sessions.read_text()) if rf.sessions.is_file() else {"sessions": []}
        self.session = {"command": command or " ".join(sys.argv), "commit": git_commit(), "machine": machine(),
                        "started": time.strftime("%Y-%m-%d %H:%M:%S"), "from_step": self.st["step"],
                        "world_size": info.world, "device": info.device, "threads": threads}
        self.t0 = time.perf_counter()
        self.elapsed0 = float(self.st["elapsed_s"])

    def elapsed(self) -> float:
        """Training time of the run so far, all sessions."""
        return self.elapsed0 + time.perf_counter() - self.t0

    def save_state(self) -> None:
        """``state.pt`` (weights, optimizer, RNG, progress) and this session's line in ``sessions.json``."""
        st = self.st
        st["elapsed_s"] = self.elapsed()
        if self.info.main:
            buf = io.BytesIO()
            torch.save({"model": self.net.state_dict(), "optimizer": self.opt.state_dict(), "rng": torch.get_rng_state(),
                        "progress": dict(st)}, buf)
            atomic_write_bytes(self.rf.state, buf.getvalue())
            self.session["wall_s"] = round(time.perf_counter() - self.t0, 1)
            self.session["to_step"] = st["step"]
            atomic_write_json(self.rf.sessions, {"sessions": self.sessions["sessions"] + [self.session]})
        barrier(self.info)

    def budget_spent(self) -> bool:
        return self.t.wall_budget_s is not None and self.elapsed() >= self.t.wall_budget_s

    def step(self, batch: dict[str, torch.Tensor], lr: float) -> tuple[float, dict[str, float]]:
        """One optimizer step on ``batch`` at learning rate ``lr``: (loss, its terms). The teacher's layers
        get no gradient while ``teacher_init`` holds them."""
        t, opt, scaler = self.t, self.opt, self.scaler
        for g in opt.param_groups:
            g["lr"] = lr
        batch = _to(batch, self.info.device)
        with self.autocast:
            total, parts = self.loss_fn(self.forward(self.ddp, batch), batch, self.cfg.loss)  # type: ignore[attr-defined]
        opt.zero_grad(set_to_none=True)
        if scaler is not None:
            scaler.scale(total).backward()
            scaler.unscale_(opt)
        else:
            total.backward()
        if self.held and frozen_now(t.teacher_init, self.st["step"], t.teacher_init_warmup_steps):
            for p in self.held:
                p.grad = None  # AdamW skips them: no moment, no weight decay
        if t.grad_clip:
            torch.nn.utils.clip_grad_norm_(self.net.parameters(), t.grad_clip)
        if scaler is not None:
            scaler.step(opt)
            scaler.update()
        else:
            opt.step()
        self.st["step"] += 1
        self.st["batch"] += 1
        return float(total.detach()), parts

    def log_step(self, lr: float, loss_v: float, parts: dict[str, float], sps: float) -> None:
        """A ``train_log.csv`` row, the TensorBoard scalars and the console line of one logged step."""
        st, writer = self.st, self.writer
        rec = {"step": st["step"], "epoch": st["epoch"], "lr": lr, "loss": loss_v, **parts,
               "samples_per_s": round(sps, 2), "elapsed_s": round(self.elapsed(), 1)}
        append_csv_row(self.rf.log, rec)
        for k in ("loss", *parts):
            writer.add_scalar(f"train/{k}", rec[k], st["step"])  # type: ignore[union-attr]
        writer.add_scalar("train/lr", lr, st["step"])  # type: ignore[union-attr]
        writer.add_scalar("train/samples_per_s", sps, st["step"])  # type: ignore[union-attr]
        self.say(f"epoch {st['epoch']:3d} step {st['step']:6d}  loss {loss_v:.4f}  lr {lr:.2e}  {sps:6.1f} samples/s")

    def end_epoch(self, val_set: Any, spe: int, seen: int, ep_wall: float) -> dict[str, Any]:
        """Close the epoch: val loss, ``last.pt`` (and ``best.pt`` on a new lowest val loss), the state,
        the optional closed loop, and the ``metrics.csv`` row (returned). ``seen`` samples were trained
        in ``ep_wall`` seconds of this epoch's training loop (this session)."""
        st, t, info, rf, name = self.st, self.t, self.info, self.rf, self.name
        train_means = {k: v / max(1, st["batch"]) for k, v in st["sums"].items()}
        st["epoch"] += 1
        st["batch"] = 0
        st["sums"] = {}
        row: dict[str, Any] = {}
        val: dict[str, float] = {}
        if info.main:
            vl = DataLoader(val_set, batch_size=t.batch_size // info.world, num_workers=t.num_workers,
                            generator=torch.Generator().manual_seed(t.seed), worker_init_fn=worker_stop_handlers)
            tv = time.perf_counter()
            val = evaluate(self.net, vl, self.loss_fn, self.forward, self.cfg, info.device, t.max_val_batches) if len(val_set) else {}
            meta = {"epoch": st["epoch"], "step": st["step"], "val_loss": val.get("loss")}
            save_model(rf.last, name, self.cfg, self.net, meta)
            if val and (st["best_val"] is None or val["loss"] < st["best_val"]):
                st["best_val"] = val["loss"]
                save_model(rf.best, name, self.cfg, self.net, meta)
            elif not val and not rf.best.exists():
                save_model(rf.best, name, self.cfg, self.net, meta)
            row = {"epoch": st["epoch"], "step": st["step"], "lr": lr_at(st["step"], spe, t),
                   **{f"train_{k}": round(v, 6) for k, v in train_means.items()},
                   **{f"val_{k}": round(v, 6) for k, v in val.items()},
                   "samples_per_s": round(samples_per_s(seen, ep_wall), 2), "epoch_wall_s": round(ep_wall, 1),
                   "wall_val_s": round(time.perf_counter() - tv, 1), "wall_closed_loop_s": "",
                   "elapsed_s": round(self.elapsed(), 1),
                   "peak_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1),
                   "closed_loop_ds": "", "closed_loop_rc": "", "closed_loop_is": ""}  # every row, one CSV header
        self.save_state()  # before the closed loop: an error there costs no training
        if info.main:
            if t.closed_loop_every and st["epoch"] % t.closed_loop_every == 0:
                tc = time.perf_counter()
                row.update({f"closed_loop_{k}": v for k, v in closed_loop(name, rf.last, t.closed_loop_suite, self.say).items()})
                row["wall_closed_loop_s"] = round(time.perf_counter() - tc, 1)
            append_csv_row(rf.metrics, row)
            for k, v in row.items():
                if k.startswith(("val_", "closed_loop_")) and v != "":
                    self.writer.add_scalar(k.replace("_", "/", 1), v, st["step"])  # type: ignore[union-attr]
            self.say(f"epoch {st['epoch']:3d} done: train {train_means.get('loss', float('nan')):.4f}  "
                     f"val {val.get('loss', float('nan')):.4f}  {row['samples_per_s']:.1f} samples/s (training), "
                     f"val {row['wall_val_s']:.0f} s")
        barrier(info)
        return row


def train(name: str, cfg: ConfigModel, data: str | Path, out: str | Path, *, resume: bool = False,
          resume_overrides: dict[str, Any] | None = None, session_steps: int | None = None, command: str | None = None,
          log: Callable[[str], None] = print, trust_data: bool = False,
          data_progress: Callable[[int, int], None] | None = None,
          progress: Callable[[int, int, float, str], None] | None = None) -> dict[str, Any]:
    """Train (or with ``resume`` continue) student ``name`` on the collection ``data`` into ``out``;
    ``resume`` uses the run's stored config (``cfg`` is ignored) with ``resume_overrides`` (the nested
    ``--set`` form, e.g. ``{"train": {"wall_budget_s": 600}}``) checked by :func:`resume_config`: equal
    values are no-ops, differing ones allowed for :data:`RESUMABLE_KEYS` only; ``session_steps`` stops
    this session after that many optimizer steps (state saved). Returns the last metrics row.

    Every episode file of ``data`` is checked against its index's sha256 before the first step
    (:mod:`tt_data.integrity`; ``data_progress(bytes_done, bytes_total)`` follows it) unless
    ``trust_data``. A row that fails to decode during training (the disk went bad after the check)
    saves the state at the last finished step and raises :class:`~tt_data.episode.ShardError` naming
    the file and frame: the run resumes once the episode is re-collected.

    ``progress(samples_done, samples_total, samples_per_s, note)`` runs before the first step and after every one
    (samples = steps × ``train.batch_size``; ``note`` names the step, epoch and loss)."""
    info = init_distributed()
    say = log if info.main else (lambda _m: None)
    rf = RunFolder(out)
    data = Path(data)
    index = data / "index.json"
    index_sha = sha256_file(index) if index.is_file() else None  # the run's identity of its data
    cfg = open_run(name, cfg, rf, data, index_sha, resume, resume_overrides)
    if trust_data:
        integrity.trust(data)
    else:
        nbytes = integrity.check_collection(data, progress=data_progress)
        say(f"data: every episode file of {data} matches its index's sha256 ({nbytes / 2**30:.2f} GiB hashed)")
    t = cfg.train  # type: ignore[attr-defined]
    threads = t.torch_threads or max(1, (torch.get_num_threads() if info.world == 1 else 1) - t.num_workers)
    torch.set_num_threads(threads)
    init = init_state(name, cfg, Path(t.init_from)) if t.init_from and not resume else None
    train_set, val_set, facts = frames_for(name, cfg, data)
    say(split_line(train_set, val_set, t.val_fraction))
    teacher_ckpt = teacher_checkpoint_for(data, t.teacher_checkpoint) if t.teacher_init != "off" else None
    if teacher_ckpt is not None and not teacher_ckpt.is_file():
        raise FileNotFoundError(f"train.teacher_checkpoint: {teacher_ckpt} does not exist")
    if t.backbone_from and not Path(t.backbone_from).is_file():
        raise FileNotFoundError(f"train.backbone_from: {t.backbone_from} does not exist")
    pool = epoch_pool(train_set, t)
    if len(train_set) < t.batch_size:
        raise ValueError(f"train.batch_size: {t.batch_size} exceeds the {len(train_set)} training frames of {data}")
    if info.main and not resume:
        write_run_config(rf, name, cfg, data, index_sha, train_set, val_set, pool, facts, teacher_ckpt)
    barrier(info)

    net = build_student(name, cfg, info.device, init, not resume, teacher_ckpt, facts, say)
    run = _Session(name, cfg, rf, info, net, resume, command, threads, say)
    st = run.st
    spe = batches_per_epoch(len(pool), t.batch_size, t.max_train_batches)
    total_steps = spe * t.epochs
    session_start_step = st["step"]
    row: dict[str, Any] = {}
    stopped = False
    why = ""
    signals = _StopSignals(enabled=info.world == 1)
    if info.main and progress is not None:  # before the first batch, whose loader start takes a while
        progress(st["step"] * t.batch_size, total_steps * t.batch_size, 0.0, f"step {st['step']:,}/{total_steps:,}  starting")
    net.train()
    try:
        while st["epoch"] < t.epochs and not stopped:
            sampler = EpochSampler(pool, t.batch_size, t.seed, st["epoch"], st["batch"], info, t.max_train_batches)
            set_epoch = getattr(train_set, "set_epoch", None)  # torch's convention (DistributedSampler.set_epoch)
            if set_epoch is not None:
                set_epoch(st["epoch"])  # before the loader's workers fork
            # the loaders get their own generator: creating one must not draw from torch's global RNG
            # (dropout's), or a resumed session would diverge from the uninterrupted run
            loader = DataLoader(train_set, batch_size=t.batch_size // info.world, sampler=sampler, num_workers=t.num_workers,
                                drop_last=True, pin_memory=info.device.startswith("cuda"),
                                generator=torch.Generator().manual_seed(t.seed), worker_init_fn=worker_stop_handlers)
            seen, te = 0, time.perf_counter()
            for batch in _batches(loader, run.save_state, st, rf, data, signals):
                lr = lr_at(st["step"], spe, t)
                loss_v, parts = run.step(batch, lr)
                seen += t.batch_size
                for k, v in {"loss": loss_v, **parts}.items():
                    st["sums"][k] = st["sums"].get(k, 0.0) + v
                sps = samples_per_s(seen, time.perf_counter() - te)
                if info.main and st["step"] % t.log_every_steps == 0:
                    run.log_step(lr, loss_v, parts, sps)
                if info.main and progress is not None:
                    progress(st["step"] * t.batch_size, total_steps * t.batch_size, sps,
                             f"step {st['step']:,}/{total_steps:,}  epoch {st['epoch'] + 1}/{t.epochs}  loss {loss_v:.3f}")
                if st["step"] % t.checkpoint_every_steps == 0:
                    run.save_state()
                if session_steps is not None and st["step"] - session_start_step >= session_steps:
                    stopped, why = True, f"after --steps {session_steps}"
                elif run.budget_spent():
                    stopped, why = True, f"at the wall budget (train.wall_budget_s = {t.wall_budget_s:g})"
                elif signals.name:
                    stopped, why = True, f"on {signals.name}"
                if stopped:
                    break
            if signals.name and not stopped:  # the batches ended on the stop (its loader workers exit on it too)
                stopped, why = True, f"on {signals.name}"
            if stopped and st["batch"] < spe:
                break  # mid-epoch: the state is saved below; the epoch finishes on --resume
            row = run.end_epoch(val_set, spe, seen, time.perf_counter() - te)
            if run.budget_spent() and st["epoch"] < t.epochs:
                stopped, why = True, f"at the wall budget (train.wall_budget_s = {t.wall_budget_s:g})"
            elif signals.name and st["epoch"] < t.epochs:
                stopped, why = True, f"on {signals.name}"
    finally:
        signals.restore()
    if stopped:
        run.save_state()
        say(f"stopped {why} at step {st['step']} (epoch {st['epoch'] + 1} of {t.epochs}, batch {st['batch']} of {spe}); "
            f"state saved in {rf.state}; continue with: "
            + shlex.join(["thinktwice", "student", "train", "--model", name, "--data", str(data), "--out", str(rf.root), "--resume"]))
    else:
        say(f"done: {t.epochs} epochs, {st['step']} steps; {rf.best} (lowest val loss) and {rf.last}")
    if run.writer is not None:
        run.writer.close()
    shutdown(info)
    if stopped and signals.name == "SIGINT":
        raise KeyboardInterrupt
    if stopped and signals.name == "SIGTERM":
        raise SystemExit(128 + signal.SIGTERM)
    return row
