"""Scenario 8, unprotected left turn (SPEC §4; LB 1.0 SignalizedJunctionLeftTurn).

The route turns LEFT at a signalized junction. Oncoming traffic (``vehicles``, default 1, on the
opposite approach going straight through a connector that crosses the ego's turn) is timed to reach
the conflict point ``lead_s`` (default 1.5 s) before the ego, so the ego has to yield. The oncoming
cars obey their signal (the same phase as the ego's, so they are spawned once the ego's light is not
red) and the usual junction rules.
"""

from __future__ import annotations

from tt_envs.scenarios.junction import JunctionScenario, ego_not_red


class UnprotectedLeftTurn(JunctionScenario):
    type_id = 8
    name = "unprotected_left_turn"
    default_lead_s = 1.5
    relation = "opposite"

    def gate(self, world, cx, plan, states) -> bool:
        return ego_not_red(cx, states)
