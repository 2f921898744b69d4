"""Deprecated: the leaderboard runner moved to its own package, :mod:`tt_leaderboard` (``runner``:
``run_suite``; ``route``: ``evaluate_route``, ``drive_record``, ...; ``records``: ``merge_results``, ...).

This module only re-exports the runner's public names from :mod:`tt_leaderboard`, so that old imports
keep working; it warns once on import. It is the one module of :mod:`tt_envs` that imports upward.
"""

import warnings

from tt_leaderboard import (
    FAIL_SIMULATION,
    FAIL_STEP_LIMIT,
    RECORD_KEYS,
    RECORDS_DIR,
    UNREADABLE_DIR,
    AgentSetupError,
    Job,
    RecordMismatchError,
    agent_config_digest,
    check_suite,
    crashed_record,
    drive_record,
    evaluate_route,
    merge_results,
    preflight_agent,
    run_suite,
    suite_jobs,
    world_for,
    write_results,
)

warnings.warn("tt_envs.leaderboard.runner is deprecated; import from tt_leaderboard (its runner, route and records modules)",
              DeprecationWarning, stacklevel=2)

__all__ = [
    "FAIL_SIMULATION",
    "FAIL_STEP_LIMIT",
    "RECORD_KEYS",
    "RECORDS_DIR",
    "UNREADABLE_DIR",
    "AgentSetupError",
    "Job",
    "RecordMismatchError",
    "agent_config_digest",
    "check_suite",
    "crashed_record",
    "drive_record",
    "evaluate_route",
    "merge_results",
    "preflight_agent",
    "run_suite",
    "suite_jobs",
    "world_for",
    "write_results",
]
