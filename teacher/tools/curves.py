"""A run's learning curves as text: its evaluations (``evals.csv``) and PPO's log (``logs/progress.csv``)."""

from __future__ import annotations

import csv

from teacher.run_dir import RunDir

__all__ = ["PPO_KEYS", "curve_lines"]

#: the columns of SB3's progress.csv shown per row
PPO_KEYS = ("time/total_timesteps", "rollout/ep_rew_mean", "rollout/ep_len_mean", "roach/completion",
            "train/approx_kl", "time/fps")


def curve_lines(run: RunDir, every: int = 5) -> list[str]:
    """Lines of text: every evaluation, then every ``every``-th PPO log row (and the last)."""
    out: list[str] = []
    if run.evals_csv.exists():
        out.append("evaluations (DS / RC / IS on the eval suite):")
        with run.evals_csv.open() as fh:
            for r in csv.DictReader(fh):
                out.append(f"  {r['tag']:>14}  DS {float(r['ds']):5.1f}  RC {float(r['rc']):5.1f}  IS {float(r['is']):.3f}  {r['time']}")
    if run.progress_csv.exists():
        with run.progress_csv.open() as fh:
            rows = list(csv.DictReader(fh))
        out.append("PPO: " + "  ".join(k.split("/")[-1] for k in PPO_KEYS))
        for r in rows[::max(every, 1)] + ([rows[-1]] if rows else []):
            out.append("     " + "  ".join(f"{(r.get(k) or '-')[:8]:>10}" for k in PPO_KEYS))
    return out
