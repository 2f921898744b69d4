"""The DDP equivalence check: the first-step gradients of N processes equal one process's on the same
global batch (``norm="group"``, no dropout). ``worker`` runs in each spawned process; the test in
``tests/students`` drives it with ``torch.multiprocessing.spawn`` over gloo."""

from __future__ import annotations

import os

import torch
import torch.distributed as dist

from students.checkpoint import build_model
from students.distributed import DistInfo, rank_slice
from students.registry import student

__all__ = ["first_step_gradients", "worker"]


def first_step_gradients(name: str, cfg_dict: dict, batch: dict[str, torch.Tensor], info: DistInfo) -> dict[str, torch.Tensor]:
    """Gradients after one forward/backward of this process's share of ``batch`` (DDP-averaged when N > 1)."""
    spec = student(name)
    cfg = spec.config.from_dict(cfg_dict)
    torch.manual_seed(cfg.train.seed)  # type: ignore[attr-defined]
    net = build_model(name, cfg)
    net.train()
    model = torch.nn.parallel.DistributedDataParallel(net) if info.world > 1 else net
    part = rank_slice(len(batch["speed"]), info)
    mine = {k: v[part] for k, v in batch.items()}
    total, _ = spec.loss_fn()(spec.forward_fn()(model, mine), mine, cfg.loss)  # type: ignore[attr-defined]
    total.backward()
    return {n: p.grad.detach().clone() for n, p in net.named_parameters() if p.grad is not None}


def worker(rank: int, world: int, port: int, name: str, cfg_dict: dict, batch_path: str, out_path: str) -> None:
    os.environ.update(MASTER_ADDR="127.0.0.1", MASTER_PORT=str(port))
    torch.set_num_threads(1)
    dist.init_process_group("gloo", rank=rank, world_size=world)
    try:
        grads = first_step_gradients(name, cfg_dict, torch.load(batch_path), DistInfo(rank, world, rank, "cpu"))
        if rank == 0:
            torch.save(grads, out_path)
    finally:
        dist.destroy_process_group()
