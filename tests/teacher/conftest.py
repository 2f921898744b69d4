"""Shared small worlds of the teacher tests: a 48 px raster on short town01 routes, a tiny PPO model,
scripted envs / experts for the DAgger collection, and a DAgger config with the recipe's weights off."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import torch as th

from teacher.config import BCConfig, TeacherConfig

th.set_num_threads(1)

TINY_BEV = {"size_px": 48, "pixels_per_meter": 1.25}  # Roach's 38.4 m view at 48 px
TINY_ENV = {"towns": ["town01"], "suite_share": 0.0, "route_length": [100.0, 200.0], "density_range": None}

#: DAgger with every recipe mechanism off (no weights, no label median, no anneal, float32, one thread)
#: and the autopilot's own speed: unit tests switch on the one they check
PLAIN_BC = {"iterations": 6, "steps_per_iter": 12000, "updates_per_iter": 600, "first_updates": None, "lr_final": None,
            "stationary_keep": 0.2, "blocked_s": 60.0, "expert_config": {"max_speed": 6.0}, "brake_weight": 1.0,
            "failure_weight": 1.0, "start_weight": 1.0, "turn_weight": 1.0, "label_median_ticks": 1,
            "anneal_updates": 0, "torch_threads": 1, "autocast_bf16": False}


def plain_bc(**kw) -> BCConfig:
    return BCConfig.from_dict({**PLAIN_BC, **kw})


def tiny_config(**sections) -> TeacherConfig:
    """The recipe on the tiny raster / env with small PPO rollouts, ``sections`` merged on top."""
    base = {"bev": TINY_BEV, "env": TINY_ENV, "ppo": {"n_steps": 64, "batch_size": 32}}
    for k, v in sections.items():
        base[k] = {**base.get(k, {}), **v}
    return TeacherConfig.from_dict(base)


class ScriptedEnv:
    """A route of ``n`` ticks whose Roach wrapper reports a ``terminal`` at tick ``hit`` (and every tick
    after it); the base env ends the route at tick ``n``. The BEV's pixel (0, 0, 0) is the tick."""

    def __init__(self, hit: int, n: int, terminal: str = "collision") -> None:
        self.hit, self.n, self.t, self.terminal = hit, n, 0, terminal
        self.world = SimpleNamespace(dt=0.1, time=0.0, ego=SimpleNamespace(speed=2.0))

    def _obs(self):
        return {"bev": np.full((1, 2, 2), self.t, np.uint8), "state": np.zeros(6, np.float32)}

    def reset(self, seed=None):
        self.t = 0
        return self._obs(), {}

    def step(self, action):
        self.t += 1
        done = self.t >= self.n
        ev = SimpleNamespace(route_completed=done)
        reason = self.terminal if self.t >= self.hit else ("route_completed" if done else None)
        info = {"events": ev, "reason": reason, "route_completion": self.t / self.n}
        return self._obs(), 1.0, reason is not None, False, info


class ThrottlePolicy:
    def predict(self, obs, deterministic=True):
        return np.array([0.5, 0.0], np.float32), None


@pytest.fixture
def scripted(monkeypatch):
    """The scripted env / policy, with the collection's global plan stubbed (the scripted world has no route)."""
    import teacher.dagger.collect as collect_mod

    monkeypatch.setattr(collect_mod, "global_plans", lambda _w: ((), ()))
    return SimpleNamespace(Env=ScriptedEnv, policy=ThrottlePolicy())


@pytest.fixture(scope="session")
def tiny_model(tmp_path_factory):
    """A RoachPolicy PPO on the tiny env after 256 steps, saved; (model, venv, path, weights before)."""
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    from teacher.env import MultiTownEnv
    from teacher.policy import RoachPolicy

    venv = DummyVecEnv([lambda: MultiTownEnv(TINY_ENV, None, TINY_BEV, vehicles=5, pedestrians=2)])
    model = PPO(RoachPolicy, venv, n_steps=128, batch_size=64, n_epochs=2, learning_rate=1e-4, gamma=0.99,
                gae_lambda=0.9, target_kl=None, normalize_advantage=False, seed=0, device="cpu", verbose=0)
    model.teacher_meta = {"bev": TINY_BEV}
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(total_timesteps=256)
    path = tmp_path_factory.mktemp("teacher") / "tiny.zip"
    model.save(path)
    yield model, venv, path, before
    venv.close()


def drive(agent, vehicles: int, ticks: int):
    """Drive ``agent`` for ``ticks`` on town01 (seed 0, no pedestrians); the world and the controls."""
    from tt_envs.world import World, WorldConfig
    from tt_leaderboard.sensor_interface import SensorInterface, global_plans

    world = World(WorldConfig(town="town01", vehicles=vehicles, pedestrians=0))
    world.reset(0)
    sensors = SensorInterface(agent.sensors(), privileged=True)
    agent.set_world(world)
    agent.set_global_plan(*global_plans(world))
    controls = []
    for _ in range(ticks):
        c = agent(sensors.read(world), world.time)
        controls.append(c)
        world.step(c.throttle, c.steer, c.brake)
    return world, controls
