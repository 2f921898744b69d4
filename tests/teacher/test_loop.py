"""teacher.dagger.loop: iterations, seeding and resume, the time budget, the anneal; unchanged numerics."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch as th
from conftest import TINY_BEV, TINY_ENV, plain_bc, tiny_config

import teacher.dagger.update as upd
from teacher.checkpoint import policy_state
from teacher.dagger.loop import ANNEAL_TIME_MARGIN, anneal_estimate_s, anneal_lr, iteration_lr, run_dagger
from teacher.dagger.store import FrameStore
from teacher.env import MultiTownEnv
from teacher.ppo import build_model, spaces_env
from teacher.run_dir import RunDir


def _env_and_model(pedestrians: int = 0):
    env = MultiTownEnv(TINY_ENV, {"blocked_s": 5.0}, TINY_BEV, vehicles=4, pedestrians=pedestrians)
    return env, build_model(tiny_config(), spaces_env(env), verbose=0)


def test_dagger_numerics_are_unchanged(tmp_path):
    """A tiny collect + update with the recipe's labels and weights, from a fixed seed: the numbers the
    code before the package split produced on this machine (frames, label / weight / return sums, the
    loss of the updates, the policy weights after them)."""
    env, model = _env_and_model(pedestrians=2)
    env.close()
    env = MultiTownEnv(TINY_ENV, {"blocked_s": 5.0}, TINY_BEV, vehicles=4, pedestrians=2)
    bc = tiny_config().bc.replace(iterations=1, steps_per_iter=80, updates_per_iter=3, first_updates=3, batch_size=16,
                                  beta0=0.5, torch_threads=1, autocast_bf16=False, anneal_updates=0)
    state = run_dagger(model, env, bc, tmp_path, log=lambda _m: None)
    env.close()
    fs = FrameStore.load(RunDir(tmp_path).bc_data(0))
    assert len(fs) == 392 and sum(len(b) for b in fs.images) == 154713
    assert fs.column("labels").astype(np.float64).sum(0) == pytest.approx([65.54055662453175, 0.0], abs=1e-9)
    assert np.sum(fs.weights) == 442.0 and float(np.sum(fs.column("returns"), dtype=np.float64)) == pytest.approx(21268.82, abs=0.01)
    h = state["history"][0]
    assert h["nll"] == pytest.approx(1.8933, abs=1e-4) and h["vf_mse"] == pytest.approx(3253.1401, abs=1e-3)
    with th.no_grad():
        total = float(sum(p.double().sum() for p in model.policy.parameters()))
        total_abs = float(sum(p.double().abs().sum() for p in model.policy.parameters()))
    assert total == pytest.approx(-6.7381342513905125, abs=1e-6) and total_abs == pytest.approx(65913.20719702671, rel=1e-9)


def test_dagger_iteration_with_weights_and_bf16(tmp_path):
    env, model = _env_and_model()
    before = [p.detach().clone() for p in model.policy.parameters()]
    bc = plain_bc(iterations=1, steps_per_iter=80, updates_per_iter=2, batch_size=16, brake_weight=3.0,
                  failure_weight=2.0, autocast_bf16=True, label_median_ticks=5)
    state = run_dagger(model, env, bc, tmp_path, log=lambda _m: None)
    env.close()
    assert state["done_iterations"] == 1 and (tmp_path / "bc" / "iter_0.zip").is_file()
    assert state["history"][0]["bf16"] is True
    assert any(not th.equal(a, b) for a, b in zip(model.policy.parameters(), before))
    assert all(th.isfinite(p).all() for p in model.policy.parameters())
    fs = FrameStore.load(tmp_path / "bc" / "data_0.npz")
    w, lab = np.asarray(fs.weights), fs.column("labels")
    assert set(np.unique(w)) <= {1.0, 2.0, 3.0, 6.0}
    assert (w[lab[:, 0] >= -0.2] != 3.0).all()  # weight 3 only where the expert brakes
    assert json.loads((tmp_path / "bc" / "state.json").read_text()) == state


def test_dagger_is_seeded_and_a_resumed_run_collects_what_an_uninterrupted_one_does(tmp_path):
    def run(out, iterations: int, seed: int = 0):
        env, model = _env_and_model(pedestrians=2)
        bc = plain_bc(iterations=iterations, steps_per_iter=60, updates_per_iter=2, batch_size=8, beta0=0.5, seed=seed)
        run_dagger(model, env, bc, out, log=lambda _m: None)
        env.close()
        return FrameStore.load(out / "bc" / f"data_{iterations - 1}.npz"), model

    def same(a, b) -> bool:
        return (a.images == b.images and np.array_equal(a.column("states"), b.column("states"))
                and np.array_equal(a.column("labels"), b.column("labels")) and a.weights == b.weights)

    a, ma = run(tmp_path / "a", 2)
    b0, _ = run(tmp_path / "b", 1)
    assert not same(a, b0) and len(b0) < len(a)
    b, _ = run(tmp_path / "b", 2)  # resumed after iteration 0
    assert same(a, b)  # iteration 1 collected the same frames (resumed Adam starts fresh, the policy it drives does not)
    assert not (tmp_path / "b" / "bc" / "data_0.npz").exists()  # the previous aggregate is gone once state.json points past it
    c, mc = run(tmp_path / "c", 2)
    assert same(a, c)
    assert all(th.equal(p, q) for p, q in zip(ma.policy.parameters(), mc.policy.parameters()))
    d, _ = run(tmp_path / "d", 1, seed=1)
    assert d.images != b0.images  # another seed, other episodes


def test_bc_learning_rate_decays_geometrically_to_lr_final():
    c = plain_bc(iterations=5, lr=3e-4, lr_final=3e-6)
    lrs = [iteration_lr(c, k) for k in range(5)]
    assert lrs[0] == pytest.approx(3e-4) and lrs[-1] == pytest.approx(3e-6)
    assert lrs[2] == pytest.approx(3e-5)  # geometric: the middle iteration is the geometric mean
    assert iteration_lr(plain_bc(iterations=5, lr=1e-4), 3) == 1e-4  # lr_final None: constant


def test_dagger_stops_when_the_next_iteration_would_overrun_the_budget(tmp_path):
    env, model = _env_and_model()
    asked: list[float] = []
    bc = plain_bc(iterations=10, steps_per_iter=30, updates_per_iter=1, batch_size=8, lr=1e-3, lr_final=1e-5)
    state = run_dagger(model, env, bc, tmp_path, log=lambda _m: None,
                       out_of_time=lambda est: asked.append(est) or len(asked) > 2)
    env.close()
    assert state["done_iterations"] == 2 and state["stopped"] == "time_budget"
    h = state["history"]
    # each question carries the previous iteration's wall time (0 before the first)
    assert asked == [0.0, h[0]["wall_s"], h[1]["wall_s"]] and h[1]["wall_s"] > 0
    assert h[0]["lr"] == pytest.approx(1e-3) and h[1]["lr"] == pytest.approx(1e-3 * (1e-2) ** (1 / 9))
    assert not (tmp_path / "bc" / "iter_2.zip").exists()


def test_anneal_lr_is_a_half_cosine_between_the_rates():
    lrs = [anneal_lr(1e-3, 1e-5, 5, u) for u in range(5)]
    assert lrs[0] == pytest.approx(1e-3) and lrs[-1] == pytest.approx(1e-5)
    assert lrs[2] == pytest.approx(0.5 * (1e-3 + 1e-5))  # the midpoint of a half cosine is the mean
    assert all(a > b for a, b in zip(lrs, lrs[1:]))
    assert anneal_lr(1e-3, 1e-5, 1, 0) == pytest.approx(1e-5)


def test_dagger_anneal_reserves_its_time_runs_once_and_feeds_final(tmp_path, monkeypatch):
    rec = {"train_s": 10.0, "updates": 5, "collect_s": 4.0, "wall_s": 17.0}
    assert anneal_estimate_s(plain_bc(anneal_updates=20), [rec]) == pytest.approx(ANNEAL_TIME_MARGIN * (20 * 2.0 + 3.0))
    assert anneal_estimate_s(plain_bc(), [rec]) == 0.0 and anneal_estimate_s(plain_bc(anneal_updates=20), []) == 0.0

    lrs: list[float] = []
    update = upd.bc_update

    def recording_update(policy, optimizer, *a, **kw):
        lrs.append(optimizer.param_groups[0]["lr"])
        return update(policy, optimizer, *a, **kw)

    monkeypatch.setattr(upd, "bc_update", recording_update)
    env, model = _env_and_model()
    bc = plain_bc(iterations=3, steps_per_iter=30, updates_per_iter=2, batch_size=8, lr=1e-3, lr_final=1e-4,
                  anneal_updates=3, anneal_lr_final=1e-6)
    asked: list[float] = []
    seen: list = []
    state = run_dagger(model, env, bc, tmp_path, log=lambda _m: None,
                       out_of_time=lambda est: asked.append(est) or len(asked) == 3,
                       after_anneal=lambda p, m: seen.append(p) or {"ds": 1.0})
    h = state["history"]
    assert state["done_iterations"] == 2 and state["stopped"] == "time_budget"
    # the question before iteration 1 carried iteration 0's wall time plus the anneal's estimate
    assert asked[1] == pytest.approx(h[0]["wall_s"] + anneal_estimate_s(bc, h[:1]))
    assert asked[3] == pytest.approx(anneal_estimate_s(bc, h))  # then the anneal's own question
    a = state["anneal"]
    assert a["from_iteration"] == 1 and a["updates"] == 3 and a["ds"] == 1.0
    assert lrs[-3:] == pytest.approx([h[1]["lr"], 0.5 * (h[1]["lr"] + 1e-6), 1e-6])
    assert seen == [tmp_path / "bc" / "anneal.zip"] and seen[0].is_file()
    n_updates = len(lrs)
    # a resume with the budget spent neither iterates nor anneals again, and leaves the policy holding
    # the anneal's weights (what PPO warm-starts from), not iteration 1's that the resume loads first
    th.manual_seed(1)
    for p in model.policy.parameters():
        p.data.normal_()
    state2 = run_dagger(model, env, bc, tmp_path, log=lambda _m: None, out_of_time=lambda est: True)
    assert state2["anneal"] == a and len(lrs) == n_updates
    annealed = policy_state(seen[0])
    last_iter = policy_state(tmp_path / "bc" / "iter_1.zip")
    now = model.policy.state_dict()
    assert all(th.equal(now[k], annealed[k]) for k in annealed)
    assert not all(th.equal(now[k], last_iter[k]) for k in last_iter)
    # with budget left, too: the warm start ended with its anneal
    state3 = run_dagger(model, env, bc, tmp_path, log=lambda _m: None, out_of_time=lambda est: False)
    assert state3["done_iterations"] == 2 and state3["anneal"] == a and len(lrs) == n_updates
    # a resume whose state records an anneal but lacks anneal.zip says so
    seen[0].unlink()
    with pytest.raises(FileNotFoundError, match="anneal.zip"):
        run_dagger(model, env, bc, tmp_path, log=lambda _m: None)
    env.close()
