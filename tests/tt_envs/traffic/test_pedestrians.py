"""Behaviour of the pedestrian crowd (tt_envs.traffic.pedestrians) on town05."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.towns.spec import SIDEWALK_WIDTH_M
from tt_envs.traffic.pedestrians import (
    CROSSING_SPEED_FACTOR,
    JAYWALK_SPEED_FACTOR,
    LATERAL_MAX_M,
    PedestrianCrowd,
    gap_clear,
)
from tt_envs.traffic.signals import SignalController

DT = 0.1
SPEEDS = (0.9, 1.7)


@pytest.fixture(scope="module")
def cmap(town05):
    return town05


@pytest.fixture(scope="module")
def sig(cmap):
    return SignalController(cmap)


class Traffic:
    """Vehicles driving blindly along random road lanes (enough to exercise gap acceptance)."""

    def __init__(self, cmap, m: int, seed: int = 0) -> None:
        rng = np.random.default_rng(seed)
        road = np.flatnonzero(~cmap.lane_is_connector)
        self.cmap = cmap
        self.lane = road[rng.integers(0, len(road), m)]
        self.speed = rng.uniform(3.0, 12.0, m)
        self.s0 = rng.random(m) * cmap.lane_length[self.lane]

    def boxes(self, k: int) -> np.ndarray:
        s = np.mod(self.s0 + self.speed * DT * k, self.cmap.lane_length[self.lane])
        xy, h = self.cmap.position(self.lane, s)
        n = len(s)
        return np.column_stack([xy, h, np.full(n, 4.6), np.full(n, 2.0)])


def dist_to_edge(crowd: PedestrianCrowd) -> np.ndarray:
    a = crowd.nodes[crowd.edges[crowd.edge, 0]]
    b = crowd.nodes[crowd.edges[crowd.edge, 1]]
    ab = b - a
    t = np.clip(((crowd.xy - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-12), 0.0, 1.0)
    return np.linalg.norm(crowd.xy - (a + ab * t[:, None]), axis=1)


def test_spawn(cmap):
    c = PedestrianCrowd(cmap, 200, np.random.default_rng(3))
    assert c.xy.shape == (200, 2) and c.yaw.shape == (200,) and c.velocity.shape == (200, 2)
    assert not c.edge_is_crosswalk[c.edge].any()
    assert (np.abs(c.lateral) <= LATERAL_MAX_M).all()
    assert (dist_to_edge(c) <= LATERAL_MAX_M + 1e-9).all()
    assert ((c.length > 0.4) & (c.length < 0.65) & (c.width > 0.4) & (c.width < 0.65)).all()
    assert (c.base_speed >= SPEEDS[0]).all() and (c.base_speed <= SPEEDS[1]).all()
    assert c.base_speed.std() > 0.1
    bx = c.boxes()
    assert bx.shape == (200, 5)
    np.testing.assert_array_equal(bx[:, :2], c.xy)
    np.testing.assert_array_equal(bx[:, 2], c.yaw)
    np.testing.assert_array_equal(bx[:, 3:], np.column_stack([c.length, c.width]))
    assert not c.on_road_mask().any() and not c.crossing_mask().any()


def test_opposite_edges_pair_up(cmap):
    c = PedestrianCrowd(cmap, 1, np.random.default_rng(0))
    opp = c.opposite_edge
    has = np.flatnonzero(opp >= 0)
    assert len(has) > 50
    np.testing.assert_array_equal(opp[opp[has]], has)  # symmetric
    assert not c.edge_is_crosswalk[has].any()
    assert (np.abs((c.edge_dir[has] * c.edge_dir[opp[has]]).sum(1)) > 0.98).all()  # parallel


def test_stays_on_sidewalks_and_respects_walk_signal(cmap, sig):
    crowd = PedestrianCrowd(cmap, 60, np.random.default_rng(7), jaywalk_share=0.05)
    traffic = Traffic(cmap, 120)
    vmax = SPEEDS[1] * max(CROSSING_SPEED_FACTOR, JAYWALK_SPEED_FACTOR)
    entries = blocked_entries = 0
    was_crossing = crowd.crossing_mask()
    prev_edge = crowd.edge.copy()
    prev_xy = crowd.xy.copy()
    for k in range(2000):
        t = k * DT
        wa = sig.walk_allowed(t)
        crowd.step(DT, t, wa, traffic.boxes(k), traffic.speed)
        # on the sidewalk graph: within half a sidewalk (+ 0.7 m) of the current edge's line
        ok = ~crowd.jaywalking
        assert (dist_to_edge(crowd)[ok] <= SIDEWALK_WIDTH_M / 2 + 0.7).all(), k
        # no jumps; speeds within range
        assert (np.linalg.norm(crowd.xy - prev_xy, axis=1) <= vmax * DT + 1e-9).all(), k
        sp = np.linalg.norm(crowd.velocity, axis=1)
        assert (sp <= vmax + 1e-9).all()
        walking = ~crowd.waiting & ~crowd.on_road_mask()
        np.testing.assert_allclose(sp[walking], crowd.base_speed[walking])
        assert (sp[crowd.waiting] == 0.0).all()
        # every start onto a crosswalk happened with walk allowed at that tick
        now = crowd.crossing_mask()
        new = now & ~(was_crossing & (prev_edge == crowd.edge))
        if new.any():
            cw = crowd.edge_crosswalk[crowd.edge[new]]
            entries += int(new.sum())
            blocked_entries += int((~wa[cw]).sum())
        was_crossing, prev_edge, prev_xy = now, crowd.edge.copy(), crowd.xy.copy()
    assert entries > 20  # the crowd does cross streets
    assert blocked_entries == 0
    assert (crowd.base_speed >= SPEEDS[0]).all() and (crowd.base_speed <= SPEEDS[1]).all()


def test_never_crosses_when_walk_is_never_allowed(cmap):
    crowd = PedestrianCrowd(cmap, 60, np.random.default_rng(1), jaywalk_share=0.0)
    closed = np.zeros(len(cmap.layout.crosswalks), bool)
    for k in range(1500):
        crowd.step(DT, k * DT, closed, None)
        assert not crowd.on_road_mask().any()
    assert crowd.waiting.sum() > 10  # they pile up at the kerbs


def _kerb_setup(cmap):
    """A pedestrian standing at the kerb of a crosswalk whose arm has incoming traffic."""
    lay = cmap.layout
    crowd = PedestrianCrowd(cmap, 1, np.random.default_rng(0), jaywalk_share=0.0)
    ci = next(i for i, c in enumerate(lay.crosswalks) if c.approach >= 0)
    cw = lay.crosswalks[ci]
    e = int(np.flatnonzero(crowd.edge_crosswalk == ci)[0])
    crowd.place(0, e, 1, 0.0, wait=True)
    assert crowd.waiting[0] and crowd.speed[0] == 0.0
    ap = lay.approaches[cw.approach]
    return crowd, ci, ap


def _vehicle_on_approach(ap, back_m: float, reverse: bool = False) -> np.ndarray:
    mid = ap.stop_line.mean(0)
    xy = mid - ap.direction * back_m
    yaw = math.atan2(ap.direction[1], ap.direction[0]) + (math.pi if reverse else 0.0)
    return np.array([[xy[0], xy[1], yaw, 4.6, 2.0]])


def test_arriving_at_a_crosswalk_waits_at_the_kerb(cmap):
    """Walking into a node whose next edge is a crosswalk: stop there first, go on the next tick."""
    lay = cmap.layout
    seen = 0
    for seed in range(12):
        crowd = PedestrianCrowd(cmap, 1, np.random.default_rng(seed), jaywalk_share=0.0)
        cw = lay.crosswalks[0]
        e = next(int(x) for x in crowd.node_edges[cw.a] if x >= 0 and not crowd.edge_is_crosswalk[x])
        d = 1 if crowd.edges[e, 1] == cw.a else -1
        crowd.place(0, e, d, crowd.edge_length[e] - 0.05 if d > 0 else 0.05)
        crowd.step(DT, 0.0, None, None)
        if crowd.edge_is_crosswalk[crowd.edge[0]]:
            seen += 1
            assert crowd.waiting[0] and np.linalg.norm(crowd.xy[0] - crowd.nodes[cw.a]) < LATERAL_MAX_M + 1e-9
            crowd.step(DT, 0.1, None, None)
            assert not crowd.waiting[0] and crowd.crossing_mask()[0]
        else:
            assert not crowd.waiting[0]
    assert 0 < seen < 12


def test_waits_at_kerb_for_approaching_vehicle(cmap):
    crowd, ci, ap = _kerb_setup(cmap)
    start = crowd.xy.copy()
    car = _vehicle_on_approach(ap, 12.0)
    for k in range(30):  # a car 12 m before the stop line at 8 m/s: ~1.3 s away → wait
        crowd.step(DT, k * DT, None, car, np.array([8.0]))
        assert crowd.waiting[0] and not crowd.on_road_mask()[0]
        np.testing.assert_array_equal(crowd.xy, start)
    crowd.step(DT, 3.0, None, car, None)  # no speeds given: assumed moving → still wait
    assert crowd.waiting[0]
    crowd.step(DT, 3.1, None, car, np.array([0.0]))  # the same car stopped at a distance → go
    assert not crowd.waiting[0] and crowd.on_road_mask()[0] and crowd.crossing_mask()[0]
    # keeps walking across whatever comes, a bit faster than on the sidewalk
    for k in range(5):
        crowd.step(DT, 3.2 + k * DT, None, _vehicle_on_approach(ap, 3.0), np.array([8.0]))
        assert crowd.crossing_mask()[0]
    assert np.linalg.norm(crowd.velocity[0]) == pytest.approx(crowd.base_speed[0] * CROSSING_SPEED_FACTOR)


@pytest.mark.parametrize("back_m, reverse, speed, expect_go", [
    (60.0, False, 8.0, True),  # far: 7 s away
    (12.0, True, 8.0, True),  # driving away
    (2.0, False, 0.0, True),  # stopped at the stop line, clear of the walking line
    (-1.5, False, 0.0, False),  # stopped on the crosswalk
])
def test_gap_acceptance_cases(cmap, back_m, reverse, speed, expect_go):
    crowd, ci, ap = _kerb_setup(cmap)
    crowd.step(DT, 0.1, None, _vehicle_on_approach(ap, back_m, reverse), np.array([speed]))
    assert crowd.waiting[0] != expect_go


def test_gap_clear_geometry():
    p0, p1 = np.array([[0.0, 0.0]]), np.array([[10.0, 0.0]])  # crossing along +x; traffic along y
    car = lambda x, y, yaw: np.array([[x, y, yaw, 4.0, 2.0]])  # noqa: E731
    assert not gap_clear(p0, p1, car(5.0, -20.0, math.pi / 2), [10.0], 3.0)[0]  # 1.7 s away
    assert gap_clear(p0, p1, car(5.0, -50.0, math.pi / 2), [10.0], 3.0)[0]  # 4.7 s away
    assert gap_clear(p0, p1, car(5.0, -20.0, -math.pi / 2), [10.0], 3.0)[0]  # driving away
    assert gap_clear(p0, p1, car(30.0, -20.0, math.pi / 2), [10.0], 3.0)[0]  # passes beyond the end
    assert not gap_clear(p0, p1, car(5.0, 0.5, 0.0), [0.0], 3.0)[0]  # standing on the crossing
    assert gap_clear(p0, p1, car(5.0, 5.0, 0.0), [10.0], 3.0)[0]  # parallel, 5 m aside
    assert not gap_clear(p0, p1, car(-15.0, 15.0, -math.pi / 4), [10.0], 3.0)[0]  # diagonal, hits x≈0
    assert gap_clear(p0, p1, np.zeros((0, 5)), None, 3.0).all()


def _midblock(cmap, crowd):
    e = int(np.flatnonzero(crowd.jaywalk_edge & (crowd.edge_length > 40.0))[0])
    return e, crowd.edge_length[e] / 2.0


def test_jaywalk_gap_acceptance(cmap):
    crowd = PedestrianCrowd(cmap, 1, np.random.default_rng(0), jaywalk_share=1.0, jaywalk_rate=1e6)
    e, mid = _midblock(cmap, crowd)
    crowd.place(0, e, 1, mid)
    f = crowd.opposite_edge[e]
    target = crowd.nodes[crowd.edges[f, 0]] + crowd.edge_dir[f] * (((crowd.xy[0] - crowd.nodes[crowd.edges[f, 0]]) @ crowd.edge_dir[f]))
    pr = cmap.project(((crowd.xy[0] + target) / 2.0)[None])
    lane, s = pr.lane[0], pr.s[0]
    xy, h = cmap.position(np.array([lane]), np.array([s - 25.0]))
    car = np.array([[xy[0, 0], xy[0, 1], h[0], 4.6, 2.0]])
    for k in range(10):  # car ~2.5 s away at 10 m/s → no jaywalk
        crowd.step(DT, k * DT, None, car, np.array([10.0]))
        assert not crowd.jaywalking[0]
    crowd.step(DT, 1.0, None, None)  # clear road → crosses at once
    assert crowd.jaywalking[0] and crowd.on_road_mask()[0] and not crowd.crossing_mask()[0]
    assert crowd.edge[0] == f
    # perpendicular to the sidewalk, ends on the opposite one and walks on there
    assert abs(float(crowd.seg_dir[0] @ crowd.edge_dir[e])) < 0.02
    for k in range(200):
        crowd.step(DT, 1.1 + k * DT, None, None)
        if not crowd.jaywalking[0]:
            break
    assert not crowd.jaywalking[0] and crowd.edge[0] == f
    assert dist_to_edge(crowd)[0] < LATERAL_MAX_M + 0.2


@pytest.mark.parametrize("share", [0.0, 1.0])
def test_jaywalkers_by_share(cmap, sig, share):
    crowd = PedestrianCrowd(cmap, 60, np.random.default_rng(11), jaywalk_share=share, jaywalk_rate=0.5)
    starts = 0
    prev = crowd.jaywalking.copy()
    for k in range(600):
        crowd.step(DT, k * DT, sig.walk_allowed(k * DT), None)
        starts += int((crowd.jaywalking & ~prev).sum())
        prev = crowd.jaywalking.copy()
    if share == 0.0:
        assert starts == 0 and not crowd.jaywalker.any()
    else:
        assert crowd.jaywalker.all() and starts > 30


def test_determinism_and_reset(cmap, sig):
    traffic = Traffic(cmap, 120, seed=5)

    def run(crowd, ticks=500):
        for k in range(ticks):
            crowd.step(DT, k * DT, sig.walk_allowed(k * DT), traffic.boxes(k), traffic.speed)
        return crowd.xy.copy()

    a = PedestrianCrowd(cmap, 60, np.random.default_rng(42), jaywalk_share=0.3, jaywalk_rate=0.2)
    b = PedestrianCrowd(cmap, 60, np.random.default_rng(42), jaywalk_share=0.3, jaywalk_rate=0.2)
    xa, xb = run(a), run(b)
    np.testing.assert_array_equal(xa, xb)
    np.testing.assert_array_equal(a.yaw, b.yaw)
    c = PedestrianCrowd(cmap, 60, np.random.default_rng(43), jaywalk_share=0.3, jaywalk_rate=0.2)
    assert not np.array_equal(run(c), xa)
    # reset with the same seed replays the same trajectories in the same arrays
    buf = a.xy
    a.reset(np.random.default_rng(42), 60)
    assert np.shares_memory(a.xy, buf)
    np.testing.assert_array_equal(run(a), xa)
    a.reset(np.random.default_rng(1), 20)  # fewer: views of the same buffers
    assert a.xy.shape == (20, 2) and np.shares_memory(a.xy, buf)
    a.step(DT, 0.0, None, None)
    a.reset(np.random.default_rng(1), 0)
    a.step(DT, 0.0, None, None)
    assert a.boxes().shape == (0, 5)


def test_no_sidewalks_town():
    from highway_env.envs.intersection_env import IntersectionEnv

    from tt_envs.towns import from_highway_env

    env = IntersectionEnv()
    env.reset(seed=0)
    cm = from_highway_env(env.unwrapped.road.network)
    crowd = PedestrianCrowd(cm, 0, np.random.default_rng(0))
    crowd.step(DT, 0.0, None, None)
    with pytest.raises(ValueError):
        PedestrianCrowd(cm, 5, np.random.default_rng(0))
