"""Fixed-time signal cycle of tt_envs.traffic.signals against hand-computed states."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest

from tt_envs.towns import from_highway_env, get_town
from tt_envs.traffic.signals import GREEN, RED, UNCONTROLLED, YELLOW, SignalController

G, Y, AR = 15.0, 3.0, 2.0  # the towns' timing; cycle 40 s


@pytest.fixture(scope="module")
def cmap():
    return get_town("town05")


@pytest.fixture(scope="module")
def sig(cmap):
    return SignalController(cmap, timing=(G, Y, AR), offsets=np.zeros(len(cmap.layout.junctions)))


def _signal_approaches(cmap, group):
    return np.flatnonzero((cmap.approach_group == group) & (cmap.junction_control[cmap.approach_junction] == 1))


def test_layout_timing_is_used(cmap):
    s = SignalController(cmap)
    assert (s.green, s.yellow, s.all_red) == tuple(cmap.layout.signal_timing)
    assert s.cycle == pytest.approx(2 * sum(cmap.layout.signal_timing))
    np.testing.assert_array_equal(s.offsets, cmap.layout.signal_offsets)


@pytest.mark.parametrize(
    "t, s0, s1",
    [
        (0.0, GREEN, RED),
        (7.3, GREEN, RED),
        (14.9, GREEN, RED),
        (15.1, YELLOW, RED),
        (17.9, YELLOW, RED),
        (18.1, RED, RED),  # all-red
        (19.9, RED, RED),
        (20.1, RED, GREEN),
        (34.9, RED, GREEN),
        (35.1, RED, YELLOW),
        (37.9, RED, YELLOW),
        (38.1, RED, RED),  # all-red
        (39.9, RED, RED),
        (40.1, GREEN, RED),  # next cycle
        (415.5, YELLOW, RED),  # 415.5 mod 40 = 15.5
        (-4.0, RED, YELLOW),  # -4 ≡ 36: group 1 yellow
        (-21.0, RED, RED),  # -21 ≡ 19: all-red
    ],
)
def test_hand_picked_times(cmap, sig, t, s0, s1):
    st = sig.approach_states(t)
    a0, a1 = _signal_approaches(cmap, 0), _signal_approaches(cmap, 1)
    assert len(a0) and len(a1)
    assert (st[a0] == s0).all(), (t, np.unique(st[a0]))
    assert (st[a1] == s1).all(), (t, np.unique(st[a1]))
    gs = sig.group_states(t)
    sj = sig.junction_signal
    assert (gs[sj, 0] == s0).all() and (gs[sj, 1] == s1).all()


def test_offsets_shift_the_cycle(cmap):
    J = len(cmap.layout.junctions)
    off = np.zeros(J)
    j = int(np.flatnonzero(cmap.junction_control == 1)[0])
    off[j] = 16.0  # junction j is 16 s ahead: group 0 yellow at t = 0
    s = SignalController(cmap, timing=(G, Y, AR), offsets=off)
    st = s.approach_states(0.0)
    mine = (cmap.approach_junction == j) & (cmap.approach_group == 0)
    others = (cmap.approach_junction != j) & (cmap.approach_group == 0) & (cmap.junction_control[cmap.approach_junction] == 1)
    assert (st[mine] == YELLOW).all() and (st[others] == GREEN).all()
    assert (s.approach_states(-16.0)[mine] == GREEN).all()


def test_unsignalized_approaches_are_uncontrolled(cmap, sig):
    stop = cmap.junction_control[cmap.approach_junction] != 1
    assert stop.any()  # town05 has stop-sign junctions
    for t in (0.0, 16.0, 19.0, 25.0):
        st = sig.approach_states(t)
        assert (st[stop] == UNCONTROLLED).all()
        assert st.dtype == np.int8
        assert np.isinf(sig.time_to_change(t)[stop]).all()


def test_sweep_sequence_never_both_green_and_all_red_gap(cmap, sig):
    dt = 0.05
    ts = np.arange(0.0, 200.0, dt) + 0.013  # off the exact boundaries
    a0 = _signal_approaches(cmap, 0)[0]
    j = cmap.approach_junction[a0]
    a1 = np.flatnonzero((cmap.approach_junction == j) & (cmap.approach_group == 1))[0]
    seq = np.array([sig.approach_states(t)[[a0, a1]] for t in ts])
    # never both groups green or yellow at one junction
    assert not ((seq[:, 0] != RED) & (seq[:, 1] != RED)).any()
    # all-red gap of AR seconds after each yellow
    both_red = (seq[:, 0] == RED) & (seq[:, 1] == RED)
    assert both_red.sum() * dt == pytest.approx(200.0 / 40.0 * 2 * AR, abs=0.2)
    # the only transitions: green → yellow → red → green
    for k in range(2):
        x = seq[:, k]
        ch = np.flatnonzero(x[1:] != x[:-1])
        pairs = {(int(x[i]), int(x[i + 1])) for i in ch}
        assert pairs == {(GREEN, YELLOW), (YELLOW, RED), (RED, GREEN)}
        # durations: yellow Y seconds
        dy = np.diff((x == YELLOW).astype(int))
        on, off = np.flatnonzero(dy == 1), np.flatnonzero(dy == -1)
        off = off[off > on[0]][: len(on)]
        on = on[: len(off)]
        assert len(on) >= 4
        assert np.allclose((off - on) * dt, Y, atol=dt + 1e-9)
    # after a yellow of group 0, group 1 turns green exactly AR later
    i_red = np.flatnonzero((seq[:-1, 0] == YELLOW) & (seq[1:, 0] == RED))[0]
    i_g1 = np.flatnonzero((seq[:-1, 1] == RED) & (seq[1:, 1] == GREEN))
    i_g1 = i_g1[i_g1 > i_red][0]
    assert (i_g1 - i_red) * dt == pytest.approx(AR, abs=dt + 1e-9)


def test_time_to_change(cmap, sig):
    a0 = _signal_approaches(cmap, 0)
    assert sig.time_to_change(5.0)[a0] == pytest.approx(10.0)  # green until 15
    assert sig.time_to_change(16.0)[a0] == pytest.approx(2.0)  # yellow until 18
    assert sig.time_to_change(30.0)[a0] == pytest.approx(10.0)  # red until 40
    assert sig.remaining_green(5.0)[a0] == pytest.approx(10.0)
    assert sig.remaining_green(16.0)[a0] == pytest.approx(0.0)
    sel = np.flatnonzero(np.isfinite(sig.time_to_change(0.0)))[:12]
    for t in np.linspace(0.37, 80.0, 57):
        ttc = sig.time_to_change(t)
        now = sig.approach_states(t)
        for a in sel:
            assert sig.approach_states(t + ttc[a] - 1e-6)[a] == now[a]
            assert sig.approach_states(t + ttc[a] + 1e-6)[a] != now[a]


def test_walk_allowed(cmap):
    # walk speed 2 m/s: a 17 m crosswalk takes 8.5 s → start within the first 6.5 s of the other green
    s = SignalController(cmap, timing=(G, Y, AR), offsets=np.zeros(len(cmap.layout.junctions)), walk_speed=2.0, min_walk_s=1.0)
    sigc = np.flatnonzero(s.crosswalk_signal)
    L17 = sigc[np.isclose(s.crosswalk_length[sigc], 17.0)]
    assert len(L17)
    assert np.allclose(s.walk_window[L17], G - 17.0 / 2.0)
    g0 = L17[s.crosswalk_group[L17] == 0]  # own group 0 → walk while group 1 is early green (20 … 26.5)
    g1 = L17[s.crosswalk_group[L17] == 1]  # own group 1 → walk while group 0 is early green (0 … 6.5)
    assert len(g0) and len(g1)
    expect = {0.5: (False, True), 6.0: (False, True), 7.0: (False, False), 16.0: (False, False),
              19.0: (False, False), 20.5: (True, False), 26.0: (True, False), 27.0: (False, False), 36.0: (False, False)}
    for t, (w0, w1) in expect.items():
        wa = s.walk_allowed(t)
        assert (wa[g0] == w0).all(), t
        assert (wa[g1] == w1).all(), t
    # never while the crosswalk's own group is green or yellow
    for t in np.arange(0.0, 80.0, 0.1):
        wa = s.walk_allowed(t)
        st = s.approach_states(t)
        for c in sigc:
            ap = cmap.layout.crosswalks[c].approach
            if ap >= 0 and wa[c]:
                assert st[ap] == RED
    # unsignalized crosswalks: always allowed
    uns = np.flatnonzero(~s.crosswalk_signal)
    assert len(uns)
    assert all(s.walk_allowed(t)[uns].all() for t in np.arange(0.0, 40.0, 0.7))


def test_walk_window_floor_for_long_crosswalks(cmap):
    s = SignalController(cmap)  # default walk speed 1.1 m/s: 17 m and 24 m take longer than the green
    sigc = s.crosswalk_signal
    assert (s.walk_window[sigc] >= min(s.min_walk_s, s.green) - 1e-9).all()
    assert (s.walk_window[sigc] <= s.green + 1e-9).all()
    frac = np.mean([s.walk_allowed(t)[sigc].mean() for t in np.arange(0.0, 40.0, 0.1)])
    assert 0.0 < frac < 0.5


def test_foreign_network_without_signals():
    from highway_env.envs.intersection_env import IntersectionEnv  # heavy (pygame): only here

    env = IntersectionEnv()
    env.reset(seed=0)
    cm = from_highway_env(env.unwrapped.road.network)
    s = SignalController(cm)
    assert (s.approach_states(3.0) == UNCONTROLLED).all()
    assert s.walk_allowed(3.0).shape == (0,)


def test_crosswalk_group_from_geometry_when_arm_has_no_approach(cmap):
    """An arm with outgoing lanes only has no approach: its crosswalk's group comes from the geometry."""
    ref = SignalController(cmap)
    m2 = copy.copy(cmap)
    m2.layout = copy.copy(cmap.layout)
    m2.layout.crosswalks = [dataclasses.replace(c, approach=-1) for c in cmap.layout.crosswalks]
    np.testing.assert_array_equal(SignalController(m2).crosswalk_group, ref.crosswalk_group)
