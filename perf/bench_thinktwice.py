"""ThinkTwice student cost on this machine: agent inference ms per step on one core (4 cameras, LiDAR
thinning, route planners, the network with the cached t − 0.5 s frame, the control), and, with
``--data``, training samples/s of forward + backward + AdamW on real batches of the preset (two batches
reused, data loading excluded; with ``--loader-workers`` fresh batches from a DataLoader, loading included).

    python perf/bench_thinktwice.py [--preset cpu] [--checkpoint PATH] [--steps 100] [--core 0] [--profile]
                                    [--data DATA --train-steps 10 [--loader-workers 1]] [--set model.decoder_layers=1 ...]

Without ``--checkpoint`` a freshly initialised network of the preset is timed (same cost). ``--profile``
adds each network module's inclusive ms per step (forward hooks: a module's time includes its
children's; the pyramid is also called by every Predict) and the rest of the agent's step.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from collections import defaultdict

import numpy as np
import torch

from students.checkpoint import build_model, save_model
from students.registry import config_for
from tt_envs.config import parse_set_options


def module_timer(net: torch.nn.Module, depth: int) -> dict[str, float]:
    """Install hooks adding each module's (named down to ``depth`` dots) inclusive forward seconds to the returned dict."""
    spent: dict[str, float] = defaultdict(float)
    for name, m in net.named_modules():
        if not name or name.count(".") < depth:
            name = name or "(network)"
            starts: list[float] = []
            m.register_forward_pre_hook(lambda mod, inp, s=starts: s.append(time.perf_counter()))
            m.register_forward_hook(lambda mod, inp, out, s=starts, n=name: spent.__setitem__(n, spent[n] + time.perf_counter() - s.pop()))
    return spent


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--preset", default="cpu")
    p.add_argument("--checkpoint", default=None)
    p.add_argument("--steps", type=int, default=100)
    p.add_argument("--data", default=None, help="a collection: also time training steps on its frames")
    p.add_argument("--train-steps", type=int, default=10)
    p.add_argument("--loader-workers", type=int, default=None,
                   help="with --data: batches from a DataLoader with this many workers over random training frames "
                        "(data loading included, as `student train` runs; the first third of the steps is warm-up)")
    p.add_argument("--core", type=int, default=None, help="pin to this CPU core (inference)")
    p.add_argument("--set", action="append", default=[], help="config override key=value")
    p.add_argument("--profile", action="store_true", help="also print each module's inclusive ms per step")
    a = p.parse_args()
    cfg = config_for("thinktwice", a.preset, parse_set_options(a.set))
    if a.core is not None:
        os.sched_setaffinity(0, {a.core})
    torch.set_num_threads(1)
    ck = a.checkpoint
    if ck is None:
        torch.manual_seed(0)
        ck = save_model(os.path.join(tempfile.mkdtemp(), "m.pt"), "thinktwice", cfg, build_model("thinktwice", cfg))
    from tt_agents.registry import load_agent
    from tt_envs.constants import RoadOption
    from tt_envs.sensors.measurements import location_to_gnss

    agent = load_agent("thinktwice", {"checkpoint": str(ck), "torch_threads": 1})
    H, W = agent.cfg.model.source_hw
    xs = np.arange(0.0, 400.0, 2.0)
    lat, lon, _ = location_to_gnss(xs, np.zeros_like(xs))
    agent.set_global_plan([({"lat": float(la), "lon": float(lo), "z": 0.0}, RoadOption.LANEFOLLOW) for la, lo in zip(lat, lon)], [])
    rng = np.random.default_rng(0)
    imgs = {c: rng.integers(0, 255, (H, W, 4), dtype=np.uint8) for c in ("rgb_front", "rgb_left", "rgb_right", "rgb_back")}
    pts = np.c_[rng.uniform(-40, 40, (20000, 2)), rng.uniform(-2.5, 1.0, (20000, 1)), rng.uniform(0, 1, (20000, 1))].astype(np.float32)
    spent = module_timer(agent.net, 4) if a.profile else {}
    times = []
    for i in range(a.steps):
        if i == 10:
            spent.clear()
        g = location_to_gnss(0.1 * i, 0.0)
        data = {**{k: (i, v) for k, v in imgs.items()}, "lidar": (i, pts), "gps": (i, np.array([float(g[0]), float(g[1]), 0.0])),
                "imu": (i, np.array([0, 0, 0, 0, 0, 0, np.pi / 2])), "speed": (i, {"speed": 1.0})}
        t = time.perf_counter()
        agent.run_step(data, 0.1 * i)
        times.append(time.perf_counter() - t)
    ms = np.array(times[10:]) * 1000
    print(f"inference ({a.preset}, decoder_layers {cfg.model.decoder_layers}, 1 thread"
          f"{', core %d' % a.core if a.core is not None else ''}): mean {ms.mean():.2f} ms, p50 {np.percentile(ms, 50):.2f}, "
          f"p95 {np.percentile(ms, 95):.2f} over {len(ms)} steps")
    if a.profile:
        n = len(ms)
        net_ms = 1000 * spent["(network)"] / n
        for name, v in sorted(spent.items(), key=lambda kv: -kv[1]):
            if 1000 * v / n >= 0.2:
                print(f"  {name:<40s} {1000 * v / n:7.2f} ms")
        print(f"  {'(the agent outside the network)':<40s} {ms.mean() - net_ms:7.2f} ms")
    if a.data:
        if a.core is not None:
            os.sched_setaffinity(0, set(range(os.cpu_count() or 1)))
        from students.thinktwice.data import ThinkTwiceFrames
        from students.train import loss_for

        torch.set_num_threads(cfg.train.torch_threads or max(1, os.cpu_count() or 1))
        ds = ThinkTwiceFrames(a.data, "train", cfg.model)
        B = cfg.train.batch_size
        if a.loader_workers is None:
            batches = [torch.utils.data.default_collate([ds[(k * B + j) % len(ds)] for j in range(B)]) for k in range(2)]
            source = (batches[i % 2] for i in range(a.train_steps + 1))
        else:
            sampler = torch.utils.data.RandomSampler(ds, generator=torch.Generator().manual_seed(0))
            source = iter(torch.utils.data.DataLoader(ds, batch_size=B, sampler=sampler, num_workers=a.loader_workers, drop_last=True))
        net = build_model("thinktwice", cfg).train()
        opt = torch.optim.AdamW(net.parameters(), lr=1e-4)
        loss = loss_for("thinktwice")
        tt, tc = [], []
        for _ in range(a.train_steps + 1):
            t = time.perf_counter()
            b = next(source)
            tb = time.perf_counter()
            total, _ = loss(net(b), b, cfg.loss)
            opt.zero_grad()
            total.backward()
            opt.step()
            tt.append(time.perf_counter() - t)
            tc.append(time.perf_counter() - tb)
        if a.loader_workers is None:
            s = float(np.mean(tt[1:]))
            print(f"training ({torch.get_num_threads()} threads, batch {B}): {s:.2f} s per step, {B / s:.1f} samples/s (data loading excluded)")
        else:
            k = max(1, len(tt) // 3)
            s = float(np.mean(tt[k:]))
            print(f"training ({torch.get_num_threads()} threads, batch {B}, {a.loader_workers} loader workers): {s:.2f} s per step, "
                  f"{B / s:.1f} samples/s (data loading included; steps {k}..{len(tt) - 1}; waiting for data "
                  f"{100 * (1 - sum(tc[k:]) / sum(tt[k:])):.0f} % of the time)")


if __name__ == "__main__":
    main()
