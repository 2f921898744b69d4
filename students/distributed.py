"""Process-group set-up for ``torchrun``: the same training command on 1 or N processes.

``torchrun --nproc_per_node=N -m tt_cli.main student train ...`` sets ``RANK`` / ``WORLD_SIZE`` /
``LOCAL_RANK``; :func:`init_distributed` then joins the group (gloo on CPU, nccl on CUDA). Each process
takes its contiguous ``1/N`` of every global batch (:func:`rank_slice`), DDP averages the gradients,
so with a norm layer that does not mix samples (``norm="group"``) N processes compute exactly the
gradient of the global batch on one.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import torch
import torch.distributed as dist

__all__ = ["DistInfo", "init_distributed", "rank_slice", "barrier", "shutdown"]


@dataclass(frozen=True)
class DistInfo:
    rank: int = 0
    world: int = 1
    local_rank: int = 0
    device: str = "cpu"

    @property
    def main(self) -> bool:
        return self.rank == 0


def init_distributed(device: str | None = None) -> DistInfo:
    world = int(os.environ.get("WORLD_SIZE", "1"))
    rank = int(os.environ.get("RANK", "0"))
    local = int(os.environ.get("LOCAL_RANK", "0"))
    cuda = torch.cuda.is_available() if device is None else device.startswith("cuda")
    dev = f"cuda:{local}" if cuda else "cpu"
    if cuda:
        torch.cuda.set_device(local)
    if world > 1 and not dist.is_initialized():
        dist.init_process_group("nccl" if cuda else "gloo", rank=rank, world_size=world)
    return DistInfo(rank, world, local, dev)


def rank_slice(global_batch: int, info: DistInfo) -> slice:
    """This process's share of a global batch (an error if it does not split evenly)."""
    if global_batch % info.world:
        raise ValueError(f"train.batch_size: {global_batch} does not split over {info.world} processes")
    per = global_batch // info.world
    return slice(info.rank * per, (info.rank + 1) * per)


def barrier(info: DistInfo) -> None:
    if info.world > 1:
        dist.barrier()


def shutdown(info: DistInfo) -> None:
    if info.world > 1 and dist.is_initialized():
        dist.destroy_process_group()
