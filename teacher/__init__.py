"""The Roach-like privileged teacher (SPEC §7): a Beta-distribution PPO policy on the teacher BEV,
warm-started by DAgger from the ``autopilot``.

Modules (importing the package imports nothing; torch only where a network runs):

* :mod:`teacher.config` — the config models; their defaults are the recipe;
* :mod:`teacher.bev` — the teacher raster (:class:`~teacher.bev.TeacherBevSpec`) and the 6-d state;
* :mod:`teacher.env` — Roach's reward / terminals over ``ThinkTwice-Privileged-v0`` and the multi-town
  training env (never town05);
* :mod:`teacher.distributions` — the Beta action distribution for SB3;
* :mod:`teacher.policy` — :class:`~teacher.policy.RoachPolicy` and :func:`~teacher.policy.export_features`;
* :mod:`teacher.dagger` — the DAgger warm start (store, labels, collect, update, loop);
* :mod:`teacher.ppo` — SB3 PPO: model, env workers, callbacks;
* :mod:`teacher.finetune` — :class:`~teacher.finetune.FinetunePPO`: PPO from the clone with a critic warm-up
  and an annealed KL toward the clone;
* :mod:`teacher.pipeline` — the whole recipe within a time budget, resumable;
* :mod:`teacher.run_dir` — :class:`~teacher.run_dir.RunDir`, the paths of a run folder;
* :mod:`teacher.checkpoint` — the one checkpoint loader;
* :mod:`teacher.agent` — the ``roach`` leaderboard agent;
* :mod:`teacher.tools` — select, ship, diagnose, curves;
* :mod:`teacher.val_suites` — the long validation suite's files;
* :mod:`teacher.cli` — ``thinktwice teacher train|eval|diagnose|export|ship|select|curves``.
"""
