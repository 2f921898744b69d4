"""Benchmark of one behaviour-cloning update of the teacher network (teacher.dagger.update.bc_update).

A fresh :class:`teacher.policy.RoachPolicy` on the default 96 px raster, random uint8 BEVs and labels,
minibatch 256 (the config's); prints seconds per update and samples/s for fp32 and bf16 autocast at
the given thread count. The BC stage of ``thinktwice teacher train`` spends most of its time here.
The batch reaches the convs in channels-last memory (``teacher.policy.CHANNELS_LAST_MIN_BATCH``).

Run: ``python perf/bench_teacher_update.py [--threads 2] [--updates 8] [--batch 256]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--updates", type=int, default=8)
    ap.add_argument("--batch", type=int, default=256)
    a = ap.parse_args()

    import torch as th

    from teacher.config import TeacherConfig
    from teacher.dagger.update import bc_update, cpu_has_native_bf16
    from teacher.ppo import build_model, make_single_env, spaces_env

    th.set_num_threads(a.threads)
    cfg = TeacherConfig()
    env = make_single_env(cfg, vehicles=0, pedestrians=0)
    model = build_model(cfg, spaces_env(env), verbose=0)
    env.close()
    shape = model.observation_space["bev"].shape
    rng = np.random.default_rng(0)
    bev = rng.integers(0, 256, (a.batch, *shape), dtype=np.uint8)
    state = rng.normal(size=(a.batch, 6)).astype(np.float32)
    label = rng.uniform(-0.9, 0.9, (a.batch, 2)).astype(np.float32)
    ret = rng.normal(size=a.batch).astype(np.float32)
    opt = th.optim.Adam(model.policy.parameters(), lr=1e-5)
    native = cpu_has_native_bf16()
    print(f"raster {shape}, batch {a.batch}, {a.threads} thread(s), torch {th.__version__}, "
          f"native bf16: {native} (bc.autocast_bf16 'auto' picks {'bf16' if native else 'fp32'})")
    for bf16 in (False, True):
        for _ in range(2):  # warm-up
            bc_update(model.policy, opt, bev, state, label, ret, cfg.bc, bf16)
        t0 = time.perf_counter()
        for _ in range(a.updates):
            bc_update(model.policy, opt, bev, state, label, ret, cfg.bc, bf16)
        dt = (time.perf_counter() - t0) / a.updates
        print(f"  {'bf16 autocast' if bf16 else 'fp32':>13}: {dt:.3f} s/update, {a.batch / dt:6.0f} samples/s")


if __name__ == "__main__":
    main()
