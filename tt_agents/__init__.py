"""Drop-in driving agents behind one CARLA-leaderboard-style agent API.

The agent API itself is the leaderboard's (:mod:`tt_leaderboard.agent`: :class:`Agent`, CARLA's
``AutonomousAgent``, :class:`Control`, :func:`validate_sensors` / :class:`SensorConfigError`, the
leaderboard's sensor rules; re-exported here), as is :mod:`tt_leaderboard.sensor_interface`
(``input_data`` in CARLA's layouts from a world). This package holds the agents:

* :mod:`tt_agents.registry`: :func:`load_agent` by short name (``autopilot``; ``roach``, ``tcp``,
  ``thinktwice`` register themselves with :func:`register_agent`) or ``"package.module:Class"``.
* :mod:`tt_agents.gym_adapter`: :class:`~tt_agents.gym_adapter.AgentPolicy` and
  :func:`~tt_agents.gym_adapter.run_episode` for plain Gymnasium loops.
* :mod:`tt_agents.autopilot`: the privileged rule-based expert.
"""

from tt_agents.registry import AgentLoadError, known_agents, load_agent, register_agent
from tt_leaderboard.agent import Agent, Control, SensorConfigError, validate_sensors

__all__ = [
    "Agent",
    "AgentLoadError",
    "Control",
    "SensorConfigError",
    "known_agents",
    "load_agent",
    "register_agent",
    "validate_sensors",
]
