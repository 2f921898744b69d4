"""The leaderboard: pinned rules, benchmark suites, routes and scenarios, scoring and the runner.

Module map (CARLA Leaderboard 1.0 semantics, SPEC §2–§5):

- ``rules``: :class:`~tt_envs.leaderboard.rules.Rules`, the pinned rule numbers and their digest.
- ``scoring``: turns the per-tick :class:`~tt_envs.events.TickEvents` of one route into a record
  (RC, IS, DS, infractions, status) and aggregates records into the LB 1.0 results JSON.
- ``benchmarks``: the validated schema of ``benchmarks.yaml`` (suites, routes, scenarios, traffic).
- ``routes_io``: CARLA-style routes XML and scenario JSON, and their deterministic generation.
- ``runner``: ``drive_record`` (the one driving loop), ``evaluate_route(agent, suite, job)`` and the parallel, resumable suite runner.
"""
