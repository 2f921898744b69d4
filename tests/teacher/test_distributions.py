"""teacher.distributions: the Beta distribution as an SB3 Distribution (SPEC §7 mode rules)."""

from __future__ import annotations

import math

import pytest
import torch as th
from torch.distributions import Beta

from teacher.distributions import BetaDistribution, beta_mode


def test_beta_log_prob_and_entropy_match_torch():
    g = th.Generator().manual_seed(0)
    alpha = th.rand(64, 2, generator=g) * 5 + 0.2
    beta = th.rand(64, 2, generator=g) * 5 + 0.2
    d = BetaDistribution(2, -1.0, 1.0).proba_distribution(alpha, beta)
    a = th.rand(64, 2, generator=g) * 1.8 - 0.9
    ref = Beta(alpha, beta)
    u = (a + 1) / 2
    expect = (ref.log_prob(u) - math.log(2.0)).sum(-1)  # density of the rescaled variable
    assert th.allclose(d.log_prob(a), expect, atol=1e-5)
    assert th.allclose(d.entropy(), (ref.entropy() + math.log(2.0)).sum(-1), atol=1e-5)
    # unit interval: no Jacobian term
    d01 = BetaDistribution(2, 0.0, 1.0).proba_distribution(alpha, beta)
    assert th.allclose(d01.log_prob(u), ref.log_prob(u).sum(-1), atol=1e-5)


def test_beta_mode_rules():
    a = th.tensor([3.0, 0.8, 4.0, 0.5, 1.0, 2.0])
    b = th.tensor([2.0, 5.5, 0.9, 0.7, 1.0, 1.0])
    m = beta_mode(a, b)
    assert m[0].item() == pytest.approx((3 - 1) / (3 + 2 - 2))  # both > 1: interior mode
    assert m[1].item() == 0.0  # alpha <= 1 < beta: lower edge (e.g. the emergency-brake label 0.8/5.5)
    assert m[2].item() == 1.0  # alpha > 1 >= beta: upper edge
    assert m[3].item() == pytest.approx(0.5 / 1.2)  # both <= 1: the mean
    assert m[4].item() == pytest.approx(0.5)  # uniform: the mean
    assert m[5].item() == 1.0  # beta == 1 < alpha: upper edge
    d = BetaDistribution(6, -1.0, 1.0).proba_distribution(a[None], b[None])
    assert th.allclose(d.mode()[0], 2 * m - 1)
    assert th.allclose(d.get_actions(deterministic=True), d.mode())


def test_beta_sampling_range_and_sb3_api():
    th.manual_seed(0)
    alpha = th.tensor([[0.05, 50.0], [300.0, 0.05]]).repeat(500, 1)
    beta = th.tensor([[50.0, 0.05], [0.05, 300.0]]).repeat(500, 1)
    dist = BetaDistribution(2, -1.0, 1.0)
    a = dist.actions_from_params(alpha, beta)
    assert a.shape == (1000, 2)
    assert th.all(a >= -1.0) and th.all(a <= 1.0)
    # extreme samples stay strictly inside so that stored actions have finite log-probs
    a2, lp = dist.log_prob_from_params(alpha, beta)
    assert th.isfinite(lp).all() and th.isfinite(dist.log_prob(th.tensor([[-1.0, 1.0]]).repeat(1000, 1))).all()
    # sample mean of a moderate Beta matches the rescaled mean
    d = BetaDistribution(1, -1.0, 1.0).proba_distribution(th.full((20000, 1), 2.0), th.full((20000, 1), 5.0))
    assert d.sample().mean().item() == pytest.approx(2 * 2 / 7 - 1, abs=0.02)


def test_beta_head_init_and_floor():
    dist = BetaDistribution(2, -1.0, 1.0, min_concentration=1e-3, dist_init=[[1.0, 2.5], [1.0, 1.0]])
    head = dist.proba_distribution_net(16)
    with th.no_grad():
        head.linear.weight.zero_()
    al, be = head(th.randn(3, 16))
    assert th.allclose(al, th.tensor([1.0, 1.0]).expand(3, 2), atol=1e-4)
    assert th.allclose(be, th.tensor([2.5, 1.0]).expand(3, 2), atol=1e-4)
    with th.no_grad():
        head.linear.bias.fill_(-50.0)
    al, be = head(th.randn(3, 16))
    assert th.all(al >= 1e-3) and th.all(be >= 1e-3)
