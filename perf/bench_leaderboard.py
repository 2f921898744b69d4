"""Wall time of a full suite evaluation (default: town05_long, 1 repetition, autopilot, 2 workers).

Prints the wall time, the simulated seconds driven and simulated-seconds per wall-second, next to
the suite's DS/RC/IS so the figure is tied to a real run.

    python perf/bench_leaderboard.py [--agent autopilot] [--suite town05_long] [--workers 2]
"""

from __future__ import annotations

import argparse
import tempfile
import time

from tt_agents.registry import agent_factory
from tt_leaderboard.runner import run_suite


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--agent", default="autopilot")
    p.add_argument("--suite", default="town05_long")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--repetitions", type=int, default=1)
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        res = run_suite(agent_factory(a.agent), a.suite, repetitions=a.repetitions, workers=a.workers, out=out)
        wall = time.perf_counter() - t0
    recs = res["_checkpoint"]["records"]
    sim = sum(r["meta"]["duration_game"] for r in recs)
    g = res["global_record"]["scores"]
    print(f"{a.agent} on {a.suite} ({len(recs)} records, {a.workers} workers): wall {wall:.1f} s")
    print(f"simulated {sim:.0f} s -> {sim / wall:.0f} simulated s per wall s")
    print(f"DS {g['score_composed']:.2f}  RC {g['score_route']:.2f}  IS {g['score_penalty']:.3f}")


if __name__ == "__main__":
    main()
