"""Scenario 9, right turn with crossing traffic (SPEC §4; LB 1.0 SignalizedJunctionRightTurn).

The route turns RIGHT at a signalized junction. A car on the crossing road, coming from the ego's
left and going straight into the road the ego turns onto (its connector merges with the ego's), has
priority: it does not stop for its signal (``ignore_signals``, as LB 1.0 gives it the green) and is
timed to reach the merge point with the ego, so the ego has to let it pass. It is spawned once the
ego's light is not red, only where nobody queues before its stop line.
"""

from __future__ import annotations

from tt_envs.scenarios.junction import JunctionScenario, ego_not_red


class RightTurnCrossingTraffic(JunctionScenario):
    type_id = 9
    name = "right_turn_crossing_traffic"
    ignore_signals = True
    default_lead_s = 0.5

    def gate(self, world, cx, plan, states) -> bool:
        return ego_not_red(cx, states)
