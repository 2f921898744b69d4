"""Benchmark of SB3 PPO on the teacher's training env: env steps/s, split into rollout collection and update.

Builds the recipe's PPO (:func:`teacher.ppo.build_model`, fresh weights: the cost does not depend on
them) on :func:`teacher.ppo.make_vec_env` (``SubprocVecEnv`` or ``DummyVecEnv``), learns ``--rollouts``
rollouts of ``--n-steps`` steps per env, and prints the seconds spent in ``collect_rollouts`` (env ticks,
BEV rasters, the policy's forward per step) and in ``train`` (the ``n_epochs`` minibatch passes), and the
env steps/s of each and overall. Issue 43 asks ≥ 300 steps/s overall on 2 cores; this says which half to
work on. The first rollout includes the workers' town loading; ``--rollouts 2`` or more shows the steady
state in the per-rollout lines.

Run: ``python perf/bench_ppo.py [--envs 2] [--n-steps 512] [--rollouts 3] [--vec subproc|dummy] [--threads 1]``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run from a checkout without installing


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--envs", type=int, default=2)
    ap.add_argument("--n-steps", type=int, default=512, help="steps per env per rollout (the recipe: 1024)")
    ap.add_argument("--rollouts", type=int, default=3)
    ap.add_argument("--vec", choices=("subproc", "dummy"), default="subproc")
    ap.add_argument("--threads", type=int, default=1, help="torch threads of the learner process")
    a = ap.parse_args()

    import torch as th

    from teacher.config import TeacherConfig
    from teacher.ppo import build_model, make_vec_env

    th.set_num_threads(a.threads)
    cfg = TeacherConfig()
    cfg = cfg.replace(ppo=cfg.ppo.replace(n_envs=a.envs, n_steps=a.n_steps), train=cfg.train.replace(vec_env=a.vec, verbose=0))
    env = make_vec_env(cfg, seed=0)
    model = build_model(cfg, env, seed=0, verbose=0)
    spent = {"collect_rollouts": [], "train": []}
    for name in spent:
        inner = getattr(model, name)

        def timed(*args, _inner=inner, _name=name, **kw):
            t = time.perf_counter()
            out = _inner(*args, **kw)
            spent[_name].append(time.perf_counter() - t)
            return out

        setattr(model, name, timed)
    per_rollout = a.n_steps * a.envs
    t0 = time.perf_counter()
    model.learn(total_timesteps=per_rollout * a.rollouts)
    wall = time.perf_counter() - t0
    env.close()
    print(f"PPO: {a.envs} envs ({a.vec}), {a.n_steps} steps each per rollout, {a.rollouts} rollouts, "
          f"batch {cfg.ppo.batch_size}, {cfg.ppo.n_epochs} epochs, {a.threads} learner thread(s)")
    for i, (c, u) in enumerate(zip(spent["collect_rollouts"], spent["train"] + [0.0] * a.rollouts)):
        print(f"  rollout {i}: collect {c:6.2f} s ({per_rollout / c:6.1f} steps/s)  update {u:6.2f} s")
    c, u = sum(spent["collect_rollouts"]), sum(spent["train"])
    print(f"total: collect {c:.2f} s, update {u:.2f} s, wall {wall:.2f} s: {per_rollout * a.rollouts / wall:.1f} env steps/s "
          f"(collection alone {per_rollout * a.rollouts / c:.1f})")


if __name__ == "__main__":
    main()
