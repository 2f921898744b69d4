"""The Roach-like privileged teacher (SPEC §7), trained with stable-baselines3 PPO.

Modules (nothing here imports torch until used):

* :mod:`teacher.distributions` — :class:`~teacher.distributions.BetaDistribution`, an SB3
  ``Distribution`` of (acc, steer) with SPEC §7's mode rules;
* :mod:`teacher.policy` — :class:`~teacher.policy.RoachPolicy` (Roach's CNN + state MLP, Beta head,
  value head) and :func:`~teacher.policy.export_features` (action, value, α, β, 256-d feature, 6 conv
  maps for a batch);
* :mod:`teacher.bev` — the teacher raster (Roach's geometry at 96 px / 2.5 px/m by default);
* :mod:`teacher.env` — Roach's reward / terminals as a wrapper over ``ThinkTwice-Privileged-v0``
  and the multi-town training env (never town05);
* :mod:`teacher.bc` — DAgger warm start from the ``autopilot``;
* :mod:`teacher.train` / :mod:`teacher.cli` — ``thinktwice teacher train|eval|export|curves``;
* :mod:`teacher.checkpoint` — loading a checkpoint for inference (the ``roach`` agent,
  :mod:`tt_agents.roach`).
"""
