"""Roach's Beta action distribution as a stable-baselines3 :class:`Distribution` (SB3 has none).

Each action dimension ``a ∈ [low, high]`` is an independent Beta(α, β) on ``u = (a − low)/(high − low)
∈ [0, 1]``, rescaled (SPEC §7: (acc, steer) ∈ [−1, 1]²). Densities are those of the rescaled
variable, so ``log_prob(a) = Σ_d [log Beta(u_d; α_d, β_d) − log(high − low)]`` and the entropy is
``Σ_d [H(Beta(α_d, β_d)) + log(high − low)]``.

Deterministic action (:meth:`BetaDistribution.mode`, SPEC §7 rules per dimension):

* α > 1 and β > 1: the mode ``(α − 1)/(α + β − 2)``;
* α ≤ 1 < β: 0 (the density peaks at the lower edge); α > 1 ≥ β: 1 (upper edge);
* α ≤ 1 and β ≤ 1 (U-shaped or flat): the mean ``α/(α + β)``.

The head (:meth:`BetaDistribution.proba_distribution_net`) is one ``Linear(latent, 2·D)`` whose
outputs go through ``softplus`` (+ ``min_concentration``, a small floor that keeps log-probs finite)
to α (first D) and β (last D). ``dist_init`` sets the initial α, β through the bias (the weights are
left to SB3's orthogonal init with gain 0.01, so at init every state gets ≈ that Beta).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import torch as th
import torch.nn.functional as F
from stable_baselines3.common.distributions import Distribution
from torch import nn
from torch.distributions import Beta

__all__ = ["BetaDistribution", "BetaHead", "beta_mode", "inverse_softplus"]

#: Sample clamp on the unit interval, so log-probs of sampled/stored actions stay finite.
UNIT_EPS = 1e-4


def inverse_softplus(y: float) -> float:
    """x with softplus(x) = y (y > 0)."""
    if y <= 0:
        raise ValueError(f"inverse_softplus: need y > 0, got {y}")
    return y + math.log(-math.expm1(-y)) if y < 20 else y


def beta_mode(alpha: th.Tensor, beta: th.Tensor) -> th.Tensor:
    """SPEC §7 mode rules on the unit interval (elementwise)."""
    a, b = alpha, beta
    interior = (a - 1.0) / (a + b - 2.0).clamp_min(1e-12)
    mean = a / (a + b)
    out = th.where((a > 1) & (b > 1), interior, mean)
    out = th.where((a <= 1) & (b > 1), th.zeros_like(a), out)
    out = th.where((a > 1) & (b <= 1), th.ones_like(a), out)
    return out


class BetaHead(nn.Module):
    """``Linear(latent, 2·D)`` → softplus → (α, β), each (N, D)."""

    def __init__(self, latent_dim: int, action_dim: int, min_concentration: float = 1e-3,
                 dist_init: Sequence[Sequence[float]] | None = None) -> None:
        super().__init__()
        self.action_dim = int(action_dim)
        self.min_concentration = float(min_concentration)
        self.linear = nn.Linear(latent_dim, 2 * self.action_dim)
        self.dist_init = [list(map(float, p)) for p in dist_init] if dist_init is not None else None
        self.reset_bias()

    def reset_bias(self) -> None:
        """Bias so that a zero-weight head gives Beta(dist_init[d]) per dimension."""
        if self.dist_init is None:
            return
        if len(self.dist_init) != self.action_dim or any(len(p) != 2 for p in self.dist_init):
            raise ValueError(f"dist_init: need {self.action_dim} (alpha, beta) pairs, got {self.dist_init!r}")
        with th.no_grad():
            for d, (a, b) in enumerate(self.dist_init):
                self.linear.bias[d] = inverse_softplus(max(a - self.min_concentration, 1e-6))
                self.linear.bias[self.action_dim + d] = inverse_softplus(max(b - self.min_concentration, 1e-6))

    def forward(self, latent: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        x = F.softplus(self.linear(latent)) + self.min_concentration
        return x[..., : self.action_dim], x[..., self.action_dim :]


class BetaDistribution(Distribution):
    """Independent Betas per action dimension, rescaled to ``[low, high]`` (see the module docstring)."""

    def __init__(self, action_dim: int, low: float = -1.0, high: float = 1.0, min_concentration: float = 1e-3,
                 dist_init: Sequence[Sequence[float]] | None = None) -> None:
        super().__init__()
        if not high > low:
            raise ValueError(f"BetaDistribution: need high > low, got [{low}, {high}]")
        self.action_dim = int(action_dim)
        self.low, self.high = float(low), float(high)
        self.min_concentration = float(min_concentration)
        self.dist_init = dist_init
        self._log_scale = math.log(self.high - self.low)
        self.distribution: Beta | None = None

    # --- SB3 Distribution API -----------------------------------------------------------------
    def proba_distribution_net(self, latent_dim: int) -> BetaHead:  # type: ignore[override]
        return BetaHead(latent_dim, self.action_dim, self.min_concentration, self.dist_init)

    def proba_distribution(self, alpha: th.Tensor, beta: th.Tensor) -> "BetaDistribution":  # type: ignore[override]
        self.distribution = Beta(alpha, beta, validate_args=False)
        return self

    @property
    def alpha(self) -> th.Tensor:
        return self.distribution.concentration1

    @property
    def beta(self) -> th.Tensor:
        return self.distribution.concentration0

    def to_unit(self, actions: th.Tensor) -> th.Tensor:
        return ((actions - self.low) / (self.high - self.low)).clamp(UNIT_EPS, 1.0 - UNIT_EPS)

    def from_unit(self, u: th.Tensor) -> th.Tensor:
        return self.low + (self.high - self.low) * u

    def log_prob(self, actions: th.Tensor) -> th.Tensor:
        u = self.to_unit(actions)
        return (self.distribution.log_prob(u) - self._log_scale).sum(dim=-1)

    def entropy(self) -> th.Tensor:
        return (self.distribution.entropy() + self._log_scale).sum(dim=-1)

    def sample(self) -> th.Tensor:
        u = self.distribution.sample().clamp(UNIT_EPS, 1.0 - UNIT_EPS)
        return self.from_unit(u)

    def mode(self) -> th.Tensor:
        return self.from_unit(beta_mode(self.alpha, self.beta))

    def mean(self) -> th.Tensor:
        return self.from_unit(self.distribution.mean)

    def actions_from_params(self, alpha: th.Tensor, beta: th.Tensor, deterministic: bool = False) -> th.Tensor:  # type: ignore[override]
        self.proba_distribution(alpha, beta)
        return self.get_actions(deterministic=deterministic)

    def log_prob_from_params(self, alpha: th.Tensor, beta: th.Tensor) -> tuple[th.Tensor, th.Tensor]:  # type: ignore[override]
        actions = self.actions_from_params(alpha, beta)
        return actions, self.log_prob(actions)
