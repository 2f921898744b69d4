"""TCP's training loss (SPEC §8; the released ``TCP/train.py``), on a batch of :mod:`students.data`.

    action         KL(label Beta ‖ predicted Beta), mean of acc and steer          × action (1)
    speed          L1 of the predicted speed                                        × 0.05
    value          MSE of both branches' values to the teacher's value             × 0.001
    feature        MSE of both branches' 256-d features to the teacher's feature   × 0.05
    future_action  the action KL of each future step, averaged over the steps      × 1
    future_feature the feature MSE of each future step, averaged                   × 0.05
    waypoint       L1 of the 4 waypoints                                            × 1

Labels past an episode's end (``future_valid`` False) are left out of every term that uses them; the
future teacher labels also where a recovery view is involved (``future_label_valid``,
:class:`tt_data.dataset.DemoDataset`), the waypoints not.
"""

from __future__ import annotations

import torch
from torch.nn import functional as F

from students.config import TCPLossConfig
from students.losses import beta_kl, masked_mean

__all__ = ["tcp_loss"]


def tcp_loss(pred: dict[str, torch.Tensor], batch: dict[str, torch.Tensor], w: TCPLossConfig) -> tuple[torch.Tensor, dict[str, float]]:
    """(total, {term: weighted value}) for one batch."""
    la, lb = batch["label_alpha"].float(), batch["label_beta"].float()
    terms: dict[str, torch.Tensor] = {}
    terms["action"] = beta_kl(la, lb, pred["alpha"], pred["beta"]).mean() * w.action  # acc and steer
    terms["speed"] = F.l1_loss(pred["speed"], batch["speed"].float()) * w.speed
    v = batch["teacher_value"].float()
    terms["value"] = (F.mse_loss(pred["value_traj"], v) + F.mse_loss(pred["value_ctrl"], v)) * w.value
    f = batch["teacher_feature"].float()
    terms["feature"] = (F.mse_loss(pred["feature_traj"], f) + F.mse_loss(pred["feature_ctrl"], f)) * w.feature
    valid = batch["future_valid"].bool()
    if "future_alpha" in pred:
        n = pred["future_alpha"].shape[1]
        fm = batch["future_label_valid"].bool()[:, :n]
        one = torch.ones_like(pred["future_alpha"])  # past the episode end the labels are 0: any valid Beta
        fa = torch.where(fm[..., None], batch["future_label_alpha"][:, :n].float(), one)
        fb = torch.where(fm[..., None], batch["future_label_beta"][:, :n].float(), one)
        kl = beta_kl(fa, fb, pred["future_alpha"], pred["future_beta"]).mean(-1)  # (N, F)
        terms["future_action"] = torch.stack([masked_mean(kl[:, i], fm[:, i]) for i in range(n)]).mean() * w.future_action
        se = ((pred["future_feature"] - batch["future_teacher_feature"][:, :n].float()) ** 2).mean(-1)
        terms["future_feature"] = torch.stack([masked_mean(se[:, i], fm[:, i]) for i in range(n)]).mean() * w.future_feature
    k = pred["waypoints"].shape[1]
    terms["waypoint"] = masked_mean((pred["waypoints"] - batch["waypoints"][:, :k].float()).abs(), valid[:, :k]) * w.waypoint
    total = torch.stack(list(terms.values())).sum()
    return total, {name: float(t.detach()) for name, t in terms.items()}
