"""teacher.dagger.update: bf16 autocast choice, one update's effect."""

from __future__ import annotations

import numpy as np
import pytest
import torch as th
from conftest import plain_bc, tiny_config

import teacher.dagger.update as upd
from teacher.env import MultiTownEnv
from teacher.ppo import build_model, spaces_env


def test_autocast_bf16_auto_follows_the_cpu(monkeypatch):
    for native in (True, False):
        monkeypatch.setattr(upd, "cpu_has_native_bf16", lambda native=native: native)
        assert upd.use_bf16(plain_bc(autocast_bf16="auto")) is native
        assert upd.use_bf16(plain_bc(autocast_bf16=True)) is True  # explicit values are kept
        assert upd.use_bf16(plain_bc(autocast_bf16=False)) is False
    monkeypatch.undo()
    probes = [getattr(th.cpu, n, lambda: False)() for n in upd.NATIVE_BF16_PROBES]
    assert upd.cpu_has_native_bf16() is any(probes)


def test_updates_lower_the_nll_of_the_labels():
    from conftest import TINY_BEV, TINY_ENV

    env = MultiTownEnv(TINY_ENV, None, TINY_BEV, vehicles=0, pedestrians=0)
    model = build_model(tiny_config(), spaces_env(env), verbose=0)
    env.close()
    rng = np.random.default_rng(0)
    bev = rng.integers(0, 256, (16, 15, 48, 48), dtype=np.uint8)
    state = rng.normal(size=(16, 6)).astype(np.float32)
    label = np.tile(np.array([[0.5, -0.2]], np.float32), (16, 1))
    ret = np.ones(16, np.float32)
    cfg = plain_bc(lr=1e-3)
    opt = upd.optimizer_of(model.policy, cfg)
    first = upd.bc_update(model.policy, opt, bev, state, label, ret, cfg)
    for _ in range(20):
        last = upd.bc_update(model.policy, opt, bev, state, label, ret, cfg)
    assert last["nll"] < first["nll"] and last["l1_acc"] < first["l1_acc"]
    assert opt.param_groups[0]["lr"] == pytest.approx(1e-3)
