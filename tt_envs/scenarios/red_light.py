"""Scenario 7, crossing traffic runs a red light (SPEC §4; LB 1.0 OppositeVehicleRunningRedLight).

The route goes through a signalized junction. A car on a crossing approach (perpendicular to the
ego's; a straight movement whose connector conflicts with the ego's first) ignores its signal
(``VehicleFleet.ignore_signals``) and is timed to reach the conflict point with the ego
(:mod:`tt_envs.scenarios.junction`). It is spawned only while the ego's approach is green or yellow
and its own approach red, so it always enters on red; it is only placed where nobody queues before
its stop line. At an unsignalized junction it ignores the stop sign instead.
"""

from __future__ import annotations

from tt_envs.scenarios.junction import JunctionScenario, ego_not_red, signalized
from tt_envs.traffic.signals import RED


class RedLightRunner(JunctionScenario):
    type_id = 7
    name = "crossing_traffic_runs_red_light"
    ignore_signals = True

    def gate(self, world, cx, plan, states) -> bool:
        if not signalized(cx):
            return True
        return ego_not_red(cx, states) and states[plan.approach] == RED
