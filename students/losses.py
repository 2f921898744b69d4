"""Losses every student shares: the Beta KL to the teacher (written out, checked against
``torch.distributions``) and masked reductions for labels past an episode's end."""

from __future__ import annotations

import torch

__all__ = ["beta_kl", "masked_mean"]


def beta_kl(a1: torch.Tensor, b1: torch.Tensor, a2: torch.Tensor, b2: torch.Tensor) -> torch.Tensor:
    """KL(Beta(a1, b1) ‖ Beta(a2, b2)) elementwise: the label (teacher) first, the prediction second,
    as TCP's ``kl_divergence(dist_sup, dist_pred)``."""
    lg = torch.lgamma
    dg = torch.digamma
    s1 = a1 + b1
    return (lg(s1) - lg(a1) - lg(b1) - lg(a2 + b2) + lg(a2) + lg(b2)
            + (a1 - a2) * dg(a1) + (b1 - b2) * dg(b1) + (a2 - a1 + b2 - b1) * dg(s1))


def masked_mean(x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """Mean of ``x`` over the entries where ``mask`` (broadcast over x's trailing dims) is True; 0 if
    none. Masked-out entries are selected away, not multiplied by 0, so an inf / NaN there (e.g. a KL
    to the all-zero labels past an episode's end) cannot leak into the mean or its gradient."""
    m = mask.bool()
    while m.dim() < x.dim():
        m = m.unsqueeze(-1)
    m = m.expand_as(x)
    return torch.where(m, x, torch.zeros_like(x)).sum() / m.sum().clamp_min(1).to(x.dtype)
