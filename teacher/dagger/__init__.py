"""DAgger warm start of the teacher from the ``autopilot`` expert (Roach's ~10M PPO steps are out of
reach on a 2-core CPU, so the policy is first cloned from the rule-based expert).

* :mod:`teacher.dagger.store` — :class:`FrameStore`, the aggregate of compressed frames (generic: a
  student declares its own per-frame fields);
* :mod:`teacher.dagger.labels` — label smoothing, returns and minibatch weights of an episode;
* :mod:`teacher.dagger.collect` — one collection (expert / policy driving, expert labelling);
* :mod:`teacher.dagger.update` — the Beta-NLL + value updates;
* :mod:`teacher.dagger.loop` — the iterations, the anneal, the time budget and resume.
"""
