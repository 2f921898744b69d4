"""Traffic-light controller: the state of every approach and every crosswalk at time ``t``, vectorized.

Every signalized junction runs the same fixed two-phase cycle, shifted by its own offset
(``layout.signal_offsets``, seconds)::

    local time τ = (t + offset_j) mod C,      C = 2 (G + Y + AR)

    τ ∈ [0, G)                  group 0 GREEN    group 1 RED
    τ ∈ [G, G+Y)                group 0 YELLOW   group 1 RED
    τ ∈ [G+Y, H)                all red                           (H = G + Y + AR, the half cycle)
    τ ∈ [H, H+G)                group 0 RED      group 1 GREEN
    τ ∈ [H+G, H+G+Y)            group 0 RED      group 1 YELLOW
    τ ∈ [H+G+Y, C)              all red

``(G, Y, AR)`` is ``layout.signal_timing``. Both groups are never green (or yellow) together, every
green is followed by a yellow, and every yellow by an all-red gap. Approaches of stop-sign and
uncontrolled junctions, and approaches without a phase group, are :data:`UNCONTROLLED`.

Pedestrians (:meth:`SignalController.walk_allowed`). A crosswalk across junction arm X conflicts with
the straight traffic of X's own phase group, so pedestrians may *start* crossing it only while that
group is RED and the other group (whose traffic runs parallel to the crosswalk) is GREEN, and only in
the first part of that green, leaving them time to finish: start allowed while
``elapsed_other_green < W_c`` with the walk window ::

    W_c = clip(G + clearance_s − crossing_time_c, min_walk_s, G),   crossing_time_c = length_c / walk_speed

i.e. the remaining green (plus ``clearance_s``, the part of the following yellow + all-red one counts
as safe, 0 by default) is at least the crossing-time estimate. ``min_walk_s`` keeps a short window
open on crosswalks so long that no start would satisfy the rule (they are finished in the yellow and
all-red, and vehicles yield to pedestrians on the road anyway). Crosswalks at stop-sign and
uncontrolled junctions are always allowed: gap acceptance against vehicles is the pedestrian's job
(:mod:`tt_envs.traffic.pedestrians`).

Everything is deterministic and a pure function of ``t``: no state, so the controller never needs a
reset and can be queried for any time (history frames for the BEV, look-ahead for planners).
"""

from __future__ import annotations

import math

import numpy as np

#: Approach / group state codes (int8).
GREEN = 0
YELLOW = 1
RED = 2
#: Approaches of stop-sign / uncontrolled junctions (no lights).
UNCONTROLLED = 3
STATE_NAMES = ("green", "yellow", "red", "uncontrolled")

#: Defaults of the pedestrian walk rule (see the module docstring).
WALK_SPEED_MS = 1.1
MIN_WALK_S = 4.0


class SignalController:
    """Fixed-time two-phase signals for every junction of a :class:`~tt_envs.towns.compiled.CompiledMap`.

    ``timing`` (G, Y, AR) and ``offsets`` (J,) override the layout's (tests, scenarios).
    """

    def __init__(
        self,
        cmap,
        timing: tuple[float, float, float] | None = None,
        offsets: np.ndarray | None = None,
        walk_speed: float = WALK_SPEED_MS,
        clearance_s: float = 0.0,
        min_walk_s: float = MIN_WALK_S,
    ) -> None:
        lay = cmap.layout
        g, y, ar = (float(v) for v in (timing if timing is not None else lay.signal_timing))
        if not (g > 0.0 and y >= 0.0 and ar >= 0.0):
            raise ValueError(f"signals: timing must be green > 0, yellow >= 0, all-red >= 0; got {(g, y, ar)!r}")
        if walk_speed <= 0.0:
            raise ValueError(f"signals: walk_speed must be > 0, got {walk_speed!r}")
        self.green, self.yellow, self.all_red = g, y, ar
        self.half_cycle = g + y + ar
        self.cycle = 2.0 * self.half_cycle

        J = len(lay.junctions)
        self.num_junctions = J
        off = np.zeros(J)
        src = np.asarray(offsets if offsets is not None else lay.signal_offsets, dtype=float).reshape(-1)
        k = min(J, len(src))
        off[:k] = src[:k]
        self.offsets = off
        control = np.asarray(cmap.junction_control, dtype=np.int64).reshape(-1)
        self.junction_signal = control == 1 if J else np.zeros(0, bool)

        # approaches
        self.approach_junction = np.asarray(cmap.approach_junction, dtype=np.int64).reshape(-1)
        self.approach_group = np.asarray(cmap.approach_group, dtype=np.int64).reshape(-1)
        A = len(self.approach_junction)
        self.num_approaches = A
        if A:
            self.approach_signal = (self.approach_group >= 0) & self.junction_signal[self.approach_junction]
        else:
            self.approach_signal = np.zeros(0, bool)
        # per-approach shift so that its own group's local time is (t + shift) mod C
        self._approach_shift = np.where(
            self.approach_signal, off[self.approach_junction] - np.maximum(self.approach_group, 0) * self.half_cycle, 0.0
        ) if A else np.zeros(0)
        self._uncontrolled = ~self.approach_signal

        # crosswalks: own group from the approach on the same arm, else from the arm's geometry
        cws = lay.crosswalks
        C = len(cws)
        self.num_crosswalks = C
        nodes = np.asarray(lay.sidewalk_nodes, dtype=float).reshape(-1, 2)
        self.crosswalk_junction = np.array([c.junction for c in cws], dtype=np.int64)
        self.crosswalk_group = np.full(C, -1, np.int64)
        self.crosswalk_length = np.zeros(C)
        for i, c in enumerate(cws):
            self.crosswalk_length[i] = float(np.linalg.norm(nodes[c.b] - nodes[c.a])) if len(nodes) else 0.0
            if not (0 <= c.junction < J and self.junction_signal[c.junction]):
                continue
            if c.approach >= 0 and self.approach_signal[c.approach]:
                self.crosswalk_group[i] = self.approach_group[c.approach]
                continue
            # an arm with outgoing lanes only: the group of the approach most collinear with the arm
            poly = np.asarray(c.polygon, dtype=float)
            arm = poly[1] - poly[0]
            arm = arm / max(float(np.linalg.norm(arm)), 1e-9)
            best, best_cos = -1, math.cos(math.radians(45.0))
            for a in np.flatnonzero((self.approach_junction == c.junction) & self.approach_signal):
                cos = abs(float(np.dot(cmap.approach_direction[a], arm)))
                if cos > best_cos:
                    best, best_cos = int(self.approach_group[a]), cos
            if best < 0:  # perpendicular approaches only: the arm belongs to the other group
                grp = self.approach_group[(self.approach_junction == c.junction) & self.approach_signal]
                best = int(1 - grp[0]) if len(grp) else -1
            self.crosswalk_group[i] = best
        self.crosswalk_signal = self.crosswalk_group >= 0
        self.walk_speed = float(walk_speed)
        self.clearance_s = float(clearance_s)
        self.min_walk_s = float(min_walk_s)
        self.crossing_time = self.crosswalk_length / self.walk_speed
        self.walk_window = np.clip(g + self.clearance_s - self.crossing_time, min(self.min_walk_s, g), g)
        other = 1 - np.maximum(self.crosswalk_group, 0)
        own = np.maximum(self.crosswalk_group, 0)
        cj = np.clip(self.crosswalk_junction, 0, max(J - 1, 0))
        self._cw_other_shift = np.where(self.crosswalk_signal, off[cj] - other * self.half_cycle, 0.0) if C and J else np.zeros(C)
        self._cw_own_shift = np.where(self.crosswalk_signal, off[cj] - own * self.half_cycle, 0.0) if C and J else np.zeros(C)

    # --- cycle ----------------------------------------------------------------------------------
    def _state_of_local(self, local: np.ndarray) -> np.ndarray:
        g, gy = self.green, self.green + self.yellow
        return np.where(local < g, GREEN, np.where(local < gy, YELLOW, RED)).astype(np.int8)

    def junction_phase(self, t: float) -> np.ndarray:
        """(J,) local cycle time τ ∈ [0, C) of every junction (meaningful for signalized ones)."""
        return np.mod(t + self.offsets, self.cycle)

    def group_local_time(self, t: float) -> np.ndarray:
        """(J, 2) time since each group's green started, in [0, C)."""
        tau = self.junction_phase(t)
        return np.mod(tau[:, None] - np.array([0.0, self.half_cycle])[None], self.cycle)

    def group_states(self, t: float) -> np.ndarray:
        """(J, 2) int8 state of phase groups 0 and 1 at every junction (UNCONTROLLED where no signal)."""
        st = self._state_of_local(self.group_local_time(t))
        st[~self.junction_signal] = UNCONTROLLED
        return st

    def approach_local_time(self, t: float) -> np.ndarray:
        """(A,) time since the approach's own green started, in [0, C) (0 for uncontrolled)."""
        return np.mod(t + self._approach_shift, self.cycle)

    def approach_states(self, t: float) -> np.ndarray:
        """(A,) int8: GREEN / YELLOW / RED for signalized approaches, UNCONTROLLED for the others."""
        st = self._state_of_local(self.approach_local_time(t))
        st[self._uncontrolled] = UNCONTROLLED
        return st

    def time_to_change(self, t: float) -> np.ndarray:
        """(A,) seconds until each approach's state next changes (inf for uncontrolled approaches)."""
        local = self.approach_local_time(t)
        g, gy = self.green, self.green + self.yellow
        out = np.where(local < g, g - local, np.where(local < gy, gy - local, self.cycle - local))
        out[self._uncontrolled] = np.inf
        return out

    def remaining_green(self, t: float) -> np.ndarray:
        """(A,) seconds of green left (0 unless GREEN; inf for uncontrolled approaches)."""
        local = self.approach_local_time(t)
        out = np.where(local < self.green, self.green - local, 0.0)
        out[self._uncontrolled] = np.inf
        return out

    # --- pedestrians ----------------------------------------------------------------------------
    def walk_allowed(self, t: float) -> np.ndarray:
        """(C,) bool: may a pedestrian *start* crossing each crosswalk at time ``t``?

        Signalized crosswalks: own group RED and the other group within the first ``walk_window``
        seconds of its green. Crosswalks of stop-sign / uncontrolled junctions: always True.
        """
        if self.num_crosswalks == 0:
            return np.zeros(0, bool)
        other_local = np.mod(t + self._cw_other_shift, self.cycle)
        own_local = np.mod(t + self._cw_own_shift, self.cycle)
        ok = (other_local < self.walk_window) & (own_local >= self.green + self.yellow)
        return ok | ~self.crosswalk_signal
