"""Scenario 10, unsignalized junction crossing (SPEC §4; LB 1.0 NoSignalJunctionCrossing).

The route crosses a stop-sign or uncontrolled junction. Cars on the crossing approaches (``vehicles``,
default 2, one per approach, straight movements conflicting with the ego's first) are timed to reach
their stop lines when the ego reaches its own, so the crossing has to be negotiated. They follow the
ordinary rules (full stop at stop signs, first stopped first to go, yielding to vehicles inside).
"""

from __future__ import annotations

from tt_envs.scenarios.junction import JunctionScenario


class UnsignalizedCrossing(JunctionScenario):
    type_id = 10
    name = "unsignalized_junction_crossing"
    default_vehicles = 2
    appointment = "entry"
