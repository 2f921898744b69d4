"""The leaderboard's rules and data: pinned rules, benchmark suites, routes and scenarios, scoring.

Module map (CARLA Leaderboard 1.0 semantics, SPEC §2–§5):

- ``rules``: :class:`~tt_envs.leaderboard.rules.Rules`, the pinned rule numbers and their digest.
- ``scoring``: turns the per-tick :class:`~tt_envs.events.TickEvents` of one route into a record
  (RC, IS, DS, infractions, status) and aggregates records into the LB 1.0 results JSON.
- ``benchmarks``: the validated schema of ``benchmarks.yaml`` (suites, routes, scenarios, traffic).
- ``routes_io``: CARLA-style routes XML and scenario JSON (read, write, check).
- ``generate``: the deterministic generation of a suite's routes and scenarios.

The runner (``drive_record``, ``evaluate_route``, ``run_suite``) and the agent API are the package
:mod:`tt_leaderboard` (as CARLA keeps its leaderboard apart from scenario_runner's criteria);
``runner`` here is only a deprecated alias of it.
"""
