"""teacher.dagger.collect on scripted envs and experts: what is kept, how it is weighted, what is counted."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from conftest import plain_bc

from teacher.dagger.collect import collect
from teacher.dagger.store import FrameStore


class BrakingExpert:
    def set_world(self, w): ...
    def set_global_plan(self, *a): ...
    def run_step(self, _data, _t):
        return SimpleNamespace(throttle=0.0, steer=0.0, brake=1.0)


class RedThenGoExpert:
    """Brakes for a red light on its first 4 labels, then asks to go."""

    def set_world(self, w): ...
    def set_global_plan(self, *a): ...
    def run_step(self, _data, _t):
        self.n = getattr(self, "n", 0) + 1
        self.debug = {"reason": "red_light" if self.n <= 4 else "speed_limit"}
        return SimpleNamespace(throttle=0.0 if self.n <= 4 else 0.6, steer=0.0, brake=1.0 if self.n <= 4 else 0.0)


class TurningExpert:
    """Cruises with the steer labels 0, 0.1, 0.29, 0.3, -0.3, -0.8, 1.0, 0.2, then 0."""

    STEERS = (0.0, 0.1, 0.29, 0.3, -0.3, -0.8, 1.0, 0.2)

    def set_world(self, w): ...
    def set_global_plan(self, *a): ...
    def run_step(self, _data, _t):
        self.n = getattr(self, "n", 0) + 1
        self.debug = {"reason": "speed_limit"}
        return SimpleNamespace(throttle=0.3, steer=self.STEERS[self.n - 1] if self.n <= 8 else 0.0, brake=0.0)


def _ticks(store: FrameStore) -> list[int]:
    return store.batch(np.arange(len(store)))[0][:, 0, 0, 0].tolist()


def test_a_policy_episode_stops_at_its_failure_and_its_run_up_weighs_failure_weight(scripted):
    cfg = plain_bc(failure_weight=4.0, failure_window_s=0.2, stationary_keep=1.0)
    store = FrameStore((1, 2, 2))
    stats = collect(scripted.Env(hit=5, n=10), scripted.policy, BrakingExpert, 1, 0.0, cfg, np.random.default_rng(0), store)
    assert stats["reasons"] == {"collision": 1} and stats["episodes"] == 1 and stats["expert_episodes"] == 0
    assert _ticks(store) == [0, 1, 2, 3, 4]
    assert (store.column("returns") > 0).all() and store.column("returns")[-1] == 1.0
    assert store.weights == [1.0, 1.0, 1.0, 4.0, 4.0]  # the last 0.2 s before the collision
    assert store.column("labels")[:, 0].tolist() == [-1.0] * 5  # expert-labelled
    store2 = FrameStore((1, 2, 2))  # an expert-driven episode's failure is not up-weighted
    collect(scripted.Env(hit=5, n=10), scripted.policy, BrakingExpert, 1, 1.0, cfg, np.random.default_rng(0), store2)
    assert store2.weights == [1.0] * 5 and store2.column("by_expert").all()


def test_standstill_braking_frames_are_thinned_to_stationary_keep(scripted):
    env = scripted.Env(hit=250, n=250, terminal="route_completed")
    env.world.ego.speed = 0.0
    store = FrameStore((1, 2, 2))
    collect(env, scripted.policy, BrakingExpert, 1, 1.0, plain_bc(stationary_keep=0.25), np.random.default_rng(0), store)
    assert 0.15 < len(store) / 250 < 0.35


def test_collection_reports_what_the_expert_did_while_a_policy_episode_stood_blocked(scripted):
    cfg = plain_bc(blocked_s=0.6)  # the last 6 ticks of a blocked episode
    stats = collect(scripted.Env(hit=9, n=20, terminal="blocked"), scripted.policy, RedThenGoExpert, 1, 0.0, cfg,
                    np.random.default_rng(0), FrameStore((1, 2, 2)))
    # ticks 4-9 of the 9: one red-light hold, then five "go"
    assert stats["reasons"] == {"blocked": 1} and stats["blocked_hold"] == {"red_light": 1, "go": 5}
    # expert-driven and non-blocked episodes add nothing
    for beta, terminal in ((1.0, "blocked"), (0.0, "collision")):
        stats = collect(scripted.Env(hit=9, n=20, terminal=terminal), scripted.policy, RedThenGoExpert, 1, beta,
                        cfg, np.random.default_rng(0), FrameStore((1, 2, 2)))
        assert stats["blocked_hold"] == {}


def test_standing_frames_labelled_go_weigh_start_weight(scripted):
    for speed, n_start in ((0.0, 5), (0.4, 5), (2.0, 0)):
        env = scripted.Env(hit=9, n=20, terminal="route_completed")
        env.world.ego.speed = speed
        store = FrameStore((1, 2, 2))
        collect(env, scripted.policy, RedThenGoExpert, 1, 1.0, plain_bc(start_weight=5.0, stationary_keep=1.0),
                np.random.default_rng(0), store)
        # 4 red-light brakes, then 5 "go" labels: starts while the ego stands (< 0.5 m/s), cruising above
        assert store.weights == [1.0] * 4 + [5.0] * n_start + [1.0] * (5 - n_start), speed


def test_frames_steering_at_least_turn_steer_weigh_turn_weight(scripted):
    env = scripted.Env(hit=9, n=10, terminal="route_completed")
    env.world.ego.speed = 3.0
    store = FrameStore((1, 2, 2))
    collect(env, scripted.policy, TurningExpert, 1, 1.0, plain_bc(turn_weight=4.0, turn_steer=0.3),
            np.random.default_rng(0), store)
    assert store.column("labels")[:8, 1].tolist() == [np.float32(s) for s in TurningExpert.STEERS]
    # |steer| >= 0.3 (either side) weighs 4; 0.29 and below stay 1
    assert store.weights[:8] == [1.0, 1.0, 1.0, 4.0, 4.0, 4.0, 4.0, 1.0]
    store = FrameStore((1, 2, 2))
    collect(scripted.Env(hit=9, n=10, terminal="route_completed"), scripted.policy, TurningExpert, 1, 1.0,
            plain_bc(), np.random.default_rng(0), store)
    assert set(store.weights) == {1.0}  # turn_weight 1: off
