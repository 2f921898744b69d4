"""Student cost on this machine: agent inference ms per step on one core (camera crop, route planners,
network, PID), and training samples/s of one optimizer step on a synthetic batch (model only).

    python perf/bench_student.py [--model tcp] [--preset cpu] [--checkpoint PATH] [--steps 200] [--core 0]
    python perf/bench_student.py --data DATA [--train-steps 50]   # + the real training loop's samples/s

Without ``--checkpoint`` a freshly initialised network of the preset is timed (same cost). With
``--data`` it also trains ``--train-steps`` steps of the preset on that collection in a temporary run
folder and prints the run's own figure (``students.train.samples_per_s``: data loading included,
validation excluded), the one ``metrics.csv`` and the step lines report.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

import numpy as np
import torch

from students.checkpoint import build_model, save_model
from students.registry import config_for


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--model", default="tcp")
    p.add_argument("--preset", default="cpu")
    p.add_argument("--checkpoint", default=None)
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--train-steps", type=int, default=10)
    p.add_argument("--core", type=int, default=None, help="pin to this CPU core")
    p.add_argument("--data", default=None, help="a collection: also time the real training loop on it")
    a = p.parse_args()
    if a.core is not None:
        os.sched_setaffinity(0, {a.core})
    torch.set_num_threads(1)
    cfg = config_for(a.model, a.preset)
    ck = a.checkpoint
    if ck is None:
        torch.manual_seed(0)
        ck = save_model(os.path.join(tempfile.mkdtemp(), "m.pt"), a.model, cfg, build_model(a.model, cfg))
    from tt_agents.registry import load_agent
    from tt_envs.sensors.measurements import location_to_gnss
    from tt_envs.constants import RoadOption

    agent = load_agent(a.model, {"checkpoint": str(ck), "torch_threads": 1})
    H, W = agent.cfg.model.image.source_hw
    xs = np.arange(0.0, 400.0, 2.0)
    lat, lon, alt = location_to_gnss(xs, np.zeros_like(xs))
    agent.set_global_plan([({"lat": float(la), "lon": float(lo), "z": 0.0}, RoadOption.LANEFOLLOW) for la, lo in zip(lat, lon)], [])
    rng = np.random.default_rng(0)
    img = rng.integers(0, 255, (H, W, 4), dtype=np.uint8)
    times = []
    for i in range(a.steps):
        g = location_to_gnss(0.1 * i, 0.0)
        data = {"rgb_front": (i, img), "gps": (i, np.array([float(g[0]), float(g[1]), 0.0])),
                "imu": (i, np.array([0, 0, 0, 0, 0, 0, np.pi / 2])), "speed": (i, {"speed": 1.0})}
        t = time.perf_counter()
        agent.run_step(data, 0.1 * i)
        times.append(time.perf_counter() - t)
    ms = np.array(times[10:]) * 1000
    # training step (forward + backward + AdamW) at the preset's batch on all threads and cores
    if a.core is not None:  # the inference pin would put every training thread on one core
        os.sched_setaffinity(0, set(range(os.cpu_count() or 1)))
    torch.set_num_threads(cfg.train.torch_threads or max(1, os.cpu_count() or 1))
    net = build_model(a.model, cfg).train()
    opt = torch.optim.AdamW(net.parameters(), lr=1e-4)
    from students.train import loss_for

    B = cfg.train.batch_size
    h, w = cfg.model.image.out_hw
    batch = {"image": torch.randint(0, 255, (B, 3, h, w), dtype=torch.uint8), "speed": torch.rand(B) * 8,
             "target_point": torch.randn(B, 2) * 10, "command": torch.randint(0, 6, (B,)),
             "label_alpha": torch.rand(B, 2) * 50 + 1, "label_beta": torch.rand(B, 2) * 50 + 1, "teacher_value": torch.randn(B),
             "teacher_feature": torch.rand(B, 256) * 10, "waypoints": torch.randn(B, 4, 2), "future_valid": torch.ones(B, 4, dtype=torch.bool),
             "future_label_valid": torch.ones(B, 4, dtype=torch.bool),
             "future_label_alpha": torch.rand(B, 4, 2) * 50 + 1, "future_label_beta": torch.rand(B, 4, 2) * 50 + 1,
             "future_teacher_feature": torch.rand(B, 4, 256) * 10}
    loss = loss_for(a.model)
    tt = []
    for i in range(a.train_steps + 2):
        t = time.perf_counter()
        total, _ = loss(net(batch["image"], batch["speed"], batch["target_point"], batch["command"]), batch, cfg.loss)
        opt.zero_grad()
        total.backward()
        opt.step()
        tt.append(time.perf_counter() - t)
    doc = {"model": a.model, "preset": a.preset, "params_M": round(sum(p.numel() for p in net.parameters()) / 1e6, 2),
           "input_hw": [h, w], "inference_ms_mean": round(float(ms.mean()), 2),
           "inference_ms_p95": round(float(np.percentile(ms, 95)), 2),
           "train_threads": torch.get_num_threads(), "train_batch": B,
           "train_samples_per_s_model_only": round(B / float(np.mean(tt[2:])), 1)}
    if a.data:
        doc["train_samples_per_s"] = training_loop_rate(a.model, cfg, a.data, a.train_steps)
    print(json.dumps(doc, indent=1))


def training_loop_rate(model: str, cfg, data: str, steps: int) -> float:
    """The run's samples/s after ``steps`` optimizer steps of the real loop on ``data`` (the last
    ``train_log.csv`` row; one epoch, so the figure spans every step)."""
    import csv

    from students.train import train

    run = os.path.join(tempfile.mkdtemp(), "run")
    t = cfg.train
    cfg = cfg.replace(train=t.replace(epochs=1, max_train_batches=steps, log_every_steps=1, closed_loop_every=0, val_fraction=0.0))
    train(model, cfg, data, run, log=lambda _m: None, trust_data=True)
    rows = list(csv.DictReader(open(os.path.join(run, "train_log.csv"))))
    return float(rows[-1]["samples_per_s"])


if __name__ == "__main__":
    main()
