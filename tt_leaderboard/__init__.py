"""The leaderboard: the agent API and the runner that scores agents on benchmark suites (CARLA keeps
its leaderboard apart from the simulator and the agents; so do we).

Module map (CARLA Leaderboard 1.0 semantics, SPEC §2–§5):

- ``agent``: the agent API (CARLA's ``leaderboard.autoagents.autonomous_agent``): :class:`Agent`,
  :class:`Control`, :class:`AgentFactory`, :func:`validate_sensors` / :class:`SensorConfigError`.
- ``sensor_interface``: :class:`SensorInterface`, an agent's ``input_data`` in CARLA's layouts, and
  :func:`global_plans`.
- ``route``: one record: :class:`Job`, :func:`world_for`, :func:`drive_record` (the one driving loop),
  :func:`evaluate_route`, :func:`preflight_agent`.
- ``records``: the records folder: atomic writes, resume checks, :func:`merge_results`, and
  :func:`compare_results` (two runs of a suite, paired record by record).
- ``workers``: the process and Ray worker pools.
- ``runner``: :func:`run_suite`, the parallel, resumable, shardable suite runner.

The rules, scoring, benchmark suites and route files the runner reads stay in
:mod:`tt_envs.leaderboard` (as CARLA's criteria live in scenario_runner); the agents are in
:mod:`tt_agents`.
"""

from tt_leaderboard.agent import Agent, AgentFactory, Control, SensorConfigError, validate_sensors
from tt_leaderboard.records import (RECORD_KEYS, RECORDS_DIR, UNREADABLE_DIR, RecordMismatchError, compare_results, load_run,
                                    merge_results, write_record, write_results)
from tt_leaderboard.route import (FAIL_SIMULATION, FAIL_STEP_LIMIT, AgentSetupError, Job, agent_config_digest,
                                  crashed_record, drive_record, evaluate_route, preflight_agent, suite_jobs, world_for)
from tt_leaderboard.runner import check_suite, run_suite
from tt_leaderboard.sensor_interface import SensorInterface, global_plans, register_sensor_provider

__all__ = [
    "FAIL_SIMULATION",
    "FAIL_STEP_LIMIT",
    "RECORD_KEYS",
    "RECORDS_DIR",
    "UNREADABLE_DIR",
    "Agent",
    "AgentFactory",
    "AgentSetupError",
    "Control",
    "Job",
    "RecordMismatchError",
    "SensorConfigError",
    "SensorInterface",
    "agent_config_digest",
    "check_suite",
    "compare_results",
    "crashed_record",
    "drive_record",
    "evaluate_route",
    "global_plans",
    "load_run",
    "merge_results",
    "preflight_agent",
    "register_sensor_provider",
    "run_suite",
    "suite_jobs",
    "validate_sensors",
    "world_for",
    "write_record",
    "write_results",
]
