"""Collection throughput with every sensor (default config: 4 cameras 384×192, 32×1024 LiDAR, BEV,
teacher outputs), saved frames/s over W workers, peak RSS per worker, bytes per frame by field.

    python perf/bench_collect.py --frames 480 --workers 2 [--out /tmp/bench_collect] [--towns town03]

Prints two rates: end to end (including the workers' start: imports, town compilation, checkpoint
load) and steady (kept frames / episode wall time less the one-off town set-up, times the workers).
"""

from __future__ import annotations

import argparse
import json
import shutil
import tempfile
import time
from pathlib import Path

from tt_data.collect import collect
from tt_data.schema import CollectConfig
from tt_data.stats import collection_stats


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--frames", type=int, default=480)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--towns", default=None, help="comma-separated (default: the four training towns)")
    p.add_argument("--episode-frames", type=int, default=None)
    p.add_argument("--out", default=None, help="collection folder (default: a temporary one, removed)")
    p.add_argument("--backend", default="process")
    a = p.parse_args()
    kw = {"frames": a.frames, "seed": a.seed}
    if a.towns:
        kw["towns"] = a.towns.split(",")
    if a.episode_frames:
        kw["episode_frames"] = a.episode_frames
    cfg = CollectConfig.from_dict(kw)
    out = Path(a.out) if a.out else Path(tempfile.mkdtemp(prefix="bench_collect."))
    eps: list[dict] = []
    t0 = time.perf_counter()
    doc = collect(cfg, out, workers=a.workers, backend=a.backend, progress=lambda d, n, e: e is not None and eps.append(e))  # e None: the start
    wall = time.perf_counter() - t0
    kept = {e["file"] for e in doc["episodes"]}
    ep_wall = sum(e["wall_s"] - e.get("setup_s", 0.0) for e in eps)  # steady: without compiling the towns
    ep_frames = sum(e["frames"] for e in eps)
    rss: dict[int, float] = {}
    for e in eps:
        rss[e["worker_pid"]] = max(rss.get(e["worker_pid"], 0.0), e["worker_peak_rss_mb"])
    st = collection_stats(out)
    res = {
        "workers": a.workers, "frames": doc["frames"], "episodes": len(doc["episodes"]), "episodes_run": len(eps),
        "wall_s": round(wall, 1), "setup_s": round(sum(e.get("setup_s", 0.0) for e in eps), 1), "frames_per_s_end_to_end": round(doc["frames"] / wall, 2),
        "frames_per_s_steady": round(ep_frames / ep_wall * min(a.workers, len(eps)), 2),
        "frames_per_s_per_worker": round(ep_frames / ep_wall, 2),
        "peak_rss_mb_per_worker": sorted(rss.values()),
        "bytes_per_frame": round(st["bytes_per_frame"], 1), "bytes_per_frame_by_field": st["bytes_per_frame_by_field"],
        "episode_ends": st["episode_ends"], "dropped_frames": st["dropped_frames"],
        "emergency_brake_frames": st["emergency_brake_frames"], "discarded_past_prefix": len(eps) - len(kept & {e["file"] for e in eps}),
    }
    print(json.dumps(res, indent=1))
    if not a.out:
        shutil.rmtree(out)


if __name__ == "__main__":
    main()
