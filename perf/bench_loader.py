"""Loader throughput: random frames/s decoded by ``DemoDataset`` on one core (all fields, futures,
optionally the t − 0.5 s history).

    python perf/bench_loader.py DATA [--n 600] [--history] [--fields rgb,lidar,...] [--core 0]
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np
import torch

from tt_data.dataset import BIG_FIELDS, DemoDataset


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("data")
    p.add_argument("--n", type=int, default=600)
    p.add_argument("--history", action="store_true")
    p.add_argument("--fields", default=None)
    p.add_argument("--core", type=int, default=None, help="pin to this CPU core")
    p.add_argument("--dataloader", action="store_true", help="through a DataLoader (batch 32, no workers)")
    a = p.parse_args()
    if a.core is not None:
        os.sched_setaffinity(0, {a.core})
    torch.set_num_threads(1)
    ds = DemoDataset(a.data, "all", history=a.history, fields=a.fields.split(",") if a.fields else None)
    rng = np.random.default_rng(0)
    idx = rng.integers(0, len(ds), a.n)
    for i in idx[:20]:  # open the files, warm the caches of the metadata
        ds[int(i)]
    t0 = time.perf_counter()
    if a.dataloader:
        dl = torch.utils.data.DataLoader(torch.utils.data.Subset(ds, idx.tolist()), batch_size=32, num_workers=0)
        for _ in dl:
            pass
    else:
        for i in idx:
            ds[int(i)]
    dt = time.perf_counter() - t0
    print(json.dumps({"frames": int(a.n), "seconds": round(dt, 3), "frames_per_s": round(a.n / dt, 1), "history": a.history,
                      "fields": list(ds.fields), "dataset_frames": len(ds), "dataloader": a.dataloader,
                      "fields_all": list(BIG_FIELDS) == list(ds.fields)}, indent=1))


if __name__ == "__main__":
    main()
