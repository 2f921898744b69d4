"""teacher.finetune: the critic warm-up (value head only, its end), the annealed KL toward the clone,
plain PPO when both are off, and a saved / resumed model that keeps the clone and the schedule."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import torch as th
from conftest import TINY_BEV, TINY_ENV, tiny_config
from stable_baselines3 import PPO
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.vec_env import DummyVecEnv

import teacher.finetune as finetune
from teacher.checkpoint import load_model, saved_by_finetune
from teacher.config import PPOConfig, TeacherConfig
from teacher.env import MultiTownEnv
from teacher.finetune import FinetunePPO, actor_parameters, clone_kl, critic_parameters
from teacher.ppo import build_model
from tt_envs.config import ConfigError

R = 32  # env steps per rollout: n_steps 32 x 1 env


def _venv() -> DummyVecEnv:
    return DummyVecEnv([lambda: MultiTownEnv(TINY_ENV, None, TINY_BEV, vehicles=2, pedestrians=0)])


def _quiet(model):
    model.set_logger(Logger(folder=None, output_formats=[]))
    return model


def _model(venv, **ppo):
    cfg = tiny_config(ppo={"n_envs": 1, "n_steps": R, "batch_size": R, "n_epochs": 1, **ppo})
    return _quiet(build_model(cfg, venv, verbose=0))


def _copies(params) -> list[th.Tensor]:
    return [p.detach().clone() for p in params]


def _same(a, b) -> list[bool]:
    return [th.equal(x, y) for x, y in zip(a, b, strict=True)]


@pytest.fixture
def trains(monkeypatch) -> list[dict]:
    """What every FinetunePPO.train() logged (+ ``steps``: num_timesteps at the call)."""
    rec: list[dict] = []
    orig = FinetunePPO.train

    def train(self):
        orig(self)
        rec.append({**self.logger.name_to_value, "steps": self.num_timesteps})

    monkeypatch.setattr(FinetunePPO, "train", train)
    return rec


def test_critic_warmup_trains_the_value_head_only_and_ends_once_ev_reaches_the_threshold(trains, monkeypatch):
    venv = _venv()
    m = _model(venv, critic_warmup_max_steps=10 * R, critic_warmup_ev=0.5)
    assert type(m) is FinetunePPO and m.clone_policy is None  # no KL term: no clone
    ev = {R: 0.1, 2 * R: 0.3, 3 * R: 0.6}  # the rollout's explained variance, by num_timesteps
    monkeypatch.setattr(finetune, "explained_variance", lambda *_a: ev.get(m.num_timesteps, 0.0))
    actor0, critic0 = _copies(actor_parameters(m.policy)), _copies(critic_parameters(m.policy))
    m.learn(2 * R)
    assert [r["train/critic_warmup"] for r in trains] == [1, 1] and m.num_timesteps == 2 * R
    assert "train/policy_gradient_loss" not in trains[0] and trains[0]["train/explained_variance"] == 0.1
    # the actor (and the shared feature extractor) bit-identical, with no optimizer state; every
    # tensor of the value head moved
    assert all(_same(actor0, actor_parameters(m.policy)))
    assert not any(_same(critic0, critic_parameters(m.policy)))
    opt = m.policy.optimizer.state
    assert all(p not in opt for p in actor_parameters(m.policy)) and all(p in opt for p in critic_parameters(m.policy))
    assert m.in_critic_warmup and m.critic_warmup_end is None
    # rollout 3 reaches EV 0.6 >= 0.5: a PPO update, the warm-up ended where that rollout began
    m.learn(R, reset_num_timesteps=False)
    assert trains[-1]["train/critic_warmup"] == 0 and "train/policy_gradient_loss" in trains[-1]
    assert m.critic_warmup_end == 2 * R and not m.in_critic_warmup
    assert not all(_same(actor0, actor_parameters(m.policy)))  # now the actor moves
    venv.close()


def test_critic_warmup_ends_at_its_max_steps_and_is_validated(trains, monkeypatch):
    venv = _venv()
    m = _model(venv, critic_warmup_max_steps=2 * R, critic_warmup_ev=0.5)
    monkeypatch.setattr(finetune, "explained_variance", lambda *_a: 0.0)  # never reached
    m.learn(4 * R)
    assert [r["train/critic_warmup"] for r in trains] == [1, 1, 0, 0]  # 2 rollouts = max_steps, never more
    assert m.critic_warmup_end == 2 * R and m.num_timesteps == 4 * R  # warm-up steps count as env steps
    venv.close()
    rollout = r"critic_warmup_max_steps: 1000 is less than one rollout \(n_steps x n_envs = 2048\)"
    with pytest.raises(ConfigError, match=rollout):
        PPOConfig.from_dict({"critic_warmup_max_steps": 1000, "n_steps": 1024, "n_envs": 2})
    for name, bad in (("critic_warmup_ev", 0.0), ("critic_warmup_ev", 1.5), ("critic_warmup_max_steps", -1),
                      ("clone_kl_coef", -0.1), ("clone_kl_coef", float("nan")), ("clone_kl_anneal_steps", 0)):
        with pytest.raises(ConfigError, match=f"PPOConfig.{name}"):
            PPOConfig.from_dict({name: bad})


def test_clone_kl_is_zero_for_the_clone_positive_off_it_and_its_coefficient_anneals(trains):
    venv = _venv()
    m = _model(venv, clone_kl_coef=0.5, clone_kl_anneal_steps=2 * R)
    assert type(m) is FinetunePPO and m.clone_policy is not None
    m.learn(4 * R)
    # no warm-up: it ends at step 0; the coefficient of the update of a rollout begun at t is 0.5 (1 - t / 2R)
    assert m.critic_warmup_end == 0
    assert [r["train/clone_kl_coef"] for r in trains] == [0.5, 0.25, 0.0, 0.0]
    steps = (0, R // 2, R, 3 * R // 2, 2 * R, 5 * R)
    assert [m.clone_kl_coef_at(t) for t in steps] == [0.5, 0.375, 0.25, 0.125, 0.0, 0.0]
    assert trains[0]["train/clone_kl"] == pytest.approx(0.0, abs=1e-6)  # one minibatch, before the step: the clone
    assert "train/clone_kl" not in trains[2]  # after the anneal: SB3's own PPO.train
    # the term itself: 0 for the policy it was cloned from, > 0 once the actor is perturbed
    obs = next(m.rollout_buffer.get(R)).observations
    m.start_finetuning()
    clone0 = _copies(m.clone_policy.parameters())
    assert clone_kl(m.policy, m.clone_policy, obs).abs().max().item() < 1e-5
    g = th.Generator().manual_seed(0)
    with th.no_grad():
        w = m.policy.action_net.linear.weight
        w.add_(0.05 * th.randn(w.shape, generator=g))
    kl_off = clone_kl(m.policy, m.clone_policy, obs).mean().item()
    assert kl_off > 1e-3 and all(_same(clone0, m.clone_policy.parameters()))  # the clone stays frozen
    # and its gradient pulls the policy back toward the clone
    m.critic_warmup_end, m.clone_kl_coef, m.target_kl = m.num_timesteps - R, 50.0, None
    m.lr_schedule = lambda _p: 1e-3
    m.train()
    assert trains[-1]["train/clone_kl_coef"] == 50.0
    assert clone_kl(m.policy, m.clone_policy, obs).mean().item() < kl_off
    venv.close()


def test_both_off_is_plain_ppo_and_the_kl_update_at_coef_0_is_sb3s_bit_for_bit():
    venv = _venv()
    assert not TeacherConfig().ppo.finetunes  # the recipe's default
    plain = _model(venv)
    assert type(plain) is PPO and not hasattr(plain, "clone_policy")
    # the copied loop with the KL term at 0 updates exactly as SB3's PPO.train (two epochs of 2 minibatches)
    m = _model(venv, clone_kl_coef=0.5, n_epochs=2, batch_size=R // 2)
    m.learn(R)
    pol, opt = m.policy, m.policy.optimizer
    start = (copy.deepcopy(pol.state_dict()), copy.deepcopy(opt.state_dict()), np.random.get_state())
    p_start = _copies(pol.parameters())
    runs = []
    for update in (lambda: PPO.train(m), lambda: m._train_with_clone_kl(0.0)):
        pol.load_state_dict(start[0])
        opt.load_state_dict(copy.deepcopy(start[1]))
        np.random.set_state(start[2])  # the minibatch shuffle
        m.logger.dump()
        update()
        runs.append((_copies(pol.parameters()), dict(m.logger.name_to_value)))
    (p_sb3, log_sb3), (p_ours, log_ours) = runs
    assert all(_same(p_sb3, p_ours))
    assert not all(_same(p_sb3, p_start))  # the update did change the policy
    for k in ("policy_gradient_loss", "value_loss", "entropy_loss", "approx_kl", "clip_fraction", "loss"):
        assert log_ours[f"train/{k}"] == log_sb3[f"train/{k}"], k
    venv.close()


def test_save_and_load_keep_the_clone_and_the_schedule(trains, tmp_path):
    # warm-up for 1 rollout (an EV of 1.0 is never reached), then 0.4 falling to 0 over 4 rollouts
    ppo = {"critic_warmup_max_steps": R, "critic_warmup_ev": 1.0, "clone_kl_coef": 0.4, "clone_kl_anneal_steps": 4 * R}
    va, vb = _venv(), _venv()
    a = _model(va, **ppo)
    a.learn(5 * R)
    whole = [r.get("train/clone_kl_coef") for r in trains]
    assert whole == [None, 0.4, pytest.approx(0.3), pytest.approx(0.2), pytest.approx(0.1)]
    trains.clear()
    b = _model(vb, **ppo)
    b.learn(3 * R)
    b.save(tmp_path / "b.zip")
    assert saved_by_finetune(tmp_path / "b.zip")
    c = _quiet(load_model(tmp_path / "b.zip", env=vb))
    assert type(c) is FinetunePPO and (c.finetune_start, c.critic_warmup_end, c.num_timesteps) == (0, R, 3 * R)
    assert all(_same(_copies(b.clone_policy.parameters()), c.clone_policy.parameters()))
    assert all(_same(_copies(a.clone_policy.parameters()), c.clone_policy.parameters()))  # the same seed's clone
    assert not all(_same(_copies(c.policy.parameters()), c.clone_policy.parameters()))  # the policy moved off it
    assert not any(p.requires_grad for p in c.clone_policy.parameters())
    c.learn(2 * R, reset_num_timesteps=False)
    assert [r.get("train/clone_kl_coef") for r in trains] == whole  # b's 3 updates, then c's 2: one schedule
    assert all(_same(_copies(b.clone_policy.parameters()), c.clone_policy.parameters()))  # still the same clone
    plain = _model(va)
    plain.save(tmp_path / "plain.zip")
    assert not saved_by_finetune(tmp_path / "plain.zip") and type(load_model(tmp_path / "plain.zip")) is PPO
    va.close()
    vb.close()


def test_the_pipeline_builds_it_and_resumes_it_with_its_clone(tmp_path):
    from teacher.pipeline import train
    from teacher.run_dir import RunDir

    over = {"bev": TINY_BEV, "env": TINY_ENV, "bc": {"enabled": False},
            "ppo": {"n_envs": 1, "n_steps": R, "batch_size": R, "n_epochs": 1, "n_timesteps": 2 * R,
                    "critic_warmup_max_steps": R, "critic_warmup_ev": 1.0, "clone_kl_coef": 0.2,
                    "clone_kl_anneal_steps": 8 * R},
            "train": {"vec_env": "dummy", "eval_freq": 0, "checkpoint_freq": R, "verbose": 0}}
    train(overrides=over, out=tmp_path / "run", log=lambda _m: None)
    run = RunDir(tmp_path / "run")
    first = load_model(run.final)
    assert type(first) is FinetunePPO and first.critic_warmup_end == R and first.num_timesteps == 2 * R
    train(out=tmp_path / "run", resume=True, total_timesteps=4 * R, log=lambda _m: None)
    last = load_model(run.final)
    assert type(last) is FinetunePPO and last.num_timesteps == 4 * R
    assert (last.finetune_start, last.critic_warmup_end) == (0, R)
    assert all(_same(_copies(first.clone_policy.parameters()), last.clone_policy.parameters()))
    assert last.clone_kl_coef_at(3 * R) == pytest.approx(0.2 * (1 - 2 / 8))
