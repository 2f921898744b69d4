"""ThinkTwice's training loss (SPEC §9; the released decoder's ``loss`` and the LSS depth / semantic
terms), on a batch of :mod:`students.thinktwice.data` and the model's outputs.

    action          Beta KL (label ‖ prediction) of the current step, mean over the coarse head and
                    every layer                                                               × 15
    future_action   the same for the next 3 steps (future labels where valid)                 × 3.75
    waypoint        smooth-L1 of the 4 waypoints at the coarse head and every layer          × 15
    speed           smooth-L1 of the predicted speed                                          × 1
    value           smooth-L1 of both branches' values                                        × 0.001
    feature         smooth-L1 of both branches' 256-d features to the teacher's               × 0.05
    refine_feature  clamped smooth-L1 of every layer's updated feature                        × 0.005
    map2..map5      clamped smooth-L1 of the pyramid to the teacher's maps 2–5   × 1/4, 1/3, 1/4, 1/11
    refine_map      every layer's updated BEV to the teacher's map 2                           × 0.25
    forced_*        teacher forcing: offsets on the ground truth → 0 (× 1), the predicted future
                    maps → the teacher's next 4 maps 2 (× 0.25), its updated maps / features (as above)
    semantic        sigmoid focal loss of the semantic logits (one-vs-rest)                   × 10
    depth           BCE of the (softmaxed) depth distribution to the stored depth's one-hot bin × 1

The parts also report ``wp_l1_layer{i}``, the open-loop waypoint error (m, L1 over x and y) of the
coarse head (0) and each decoder layer, outside the total: what each layer does to the trajectory.
"Clamped" is the released ``clamp(smooth_l1, max=5)`` per element. Past an episode's end labels are
left out (``future_valid``); the future teacher labels (actions, maps) also where a recovery view is
involved (``future_label_valid``, :class:`tt_data.dataset.DemoDataset`).
"""

from __future__ import annotations

import torch
from torch.nn import functional as F

from students.config import ThinkTwiceLossConfig
from students.losses import beta_kl, masked_mean
from students.thinktwice import geometry as G

__all__ = ["thinktwice_loss", "sigmoid_focal_loss"]


def sigmoid_focal_loss(logits: torch.Tensor, target: torch.Tensor, gamma: float = 2.0, alpha: float = 0.25) -> torch.Tensor:
    """Mean focal loss (Lin et al. 2017) of ``(N, K, ...)`` logits against class ids ``(N, ...)``."""
    onehot = F.one_hot(target.long(), logits.shape[1]).movedim(-1, 1).to(logits.dtype)
    p = torch.sigmoid(logits)
    ce = F.binary_cross_entropy_with_logits(logits, onehot, reduction="none")
    pt = p * onehot + (1 - p) * (1 - onehot)
    w = alpha * onehot + (1 - alpha) * (1 - onehot)
    return (w * ce * (1 - pt) ** gamma).mean()


def _clamped(pred: torch.Tensor, target: torch.Tensor, clamp: float) -> torch.Tensor:
    return F.smooth_l1_loss(pred, target, reduction="none").clamp(max=clamp)


def thinktwice_loss(pred: dict[str, torch.Tensor], batch: dict[str, torch.Tensor], w: ThinkTwiceLossConfig) -> tuple[torch.Tensor, dict[str, float]]:
    """(total, {term: weighted value}) for one batch."""
    t: dict[str, torch.Tensor] = {}
    valid = batch["future_valid"].bool()  # (N, 4)
    # --- actions, all layers
    la, lb = batch["label_alpha"].float(), batch["label_beta"].float()
    A, B = pred["alpha_layers"], pred["beta_layers"]  # (N, L+1, 4, 2)
    t["action"] = beta_kl(la[:, None].expand_as(A[:, :, 0]), lb[:, None].expand_as(B[:, :, 0]), A[:, :, 0], B[:, :, 0]).mean() * w.action
    label_valid = batch["future_label_valid"].bool()  # (N, 4): future teacher labels (no recovery view involved)
    fm = label_valid[:, :3]
    one = torch.ones_like(batch["future_label_alpha"][:, :3].float())
    fa = torch.where(fm[..., None], batch["future_label_alpha"][:, :3].float(), one)
    fb = torch.where(fm[..., None], batch["future_label_beta"][:, :3].float(), one)
    kl = beta_kl(fa[:, None].expand_as(A[:, :, 1:]), fb[:, None].expand_as(B[:, :, 1:]), A[:, :, 1:], B[:, :, 1:]).mean(-1)  # (N, L+1, 3)
    t["future_action"] = masked_mean(kl, fm[:, None].expand_as(kl)) * w.future_action
    # --- waypoints, all layers
    W = pred["waypoints_layers"]
    err = F.smooth_l1_loss(W, batch["waypoints"][:, None].float().expand_as(W), reduction="none")
    t["waypoint"] = masked_mean(err, valid[:, None].expand(W.shape[:3])) * w.waypoint
    t["speed"] = F.smooth_l1_loss(pred["speed"], batch["speed"].float()) * w.speed
    v = batch["teacher_value"].float()
    t["value"] = (F.smooth_l1_loss(pred["value_traj"], v) + F.smooth_l1_loss(pred["value_ctrl"], v)) * w.value
    f = batch["teacher_feature"].float()
    t["feature"] = (F.smooth_l1_loss(pred["feature_traj"], f) + F.smooth_l1_loss(pred["feature_ctrl"], f)) * w.feature
    # --- the pyramid
    for k, m in zip((2, 3, 4, 5), pred["maps"]):
        t[f"map{k}"] = _clamped(m, batch[f"teacher_map{k}"].float(), w.map_clamp).mean() * getattr(w, f"map{k}")
    m2 = batch["teacher_map2"].float()
    if "refine_maps" in pred:
        R = pred["refine_maps"]
        t["refine_map"] = _clamped(R, m2[:, None].expand_as(R), w.map_clamp).mean() * w.refine_map
        RF = pred["refine_features"]
        t["refine_feature"] = _clamped(RF, f[:, None].expand_as(RF), w.map_clamp).mean() * w.refine_feature
    # --- teacher forcing
    if "forced_wp_offsets" in pred:
        ow = pred["forced_wp_offsets"]  # (N, L, 4, 2)
        oc = pred["forced_ctrl_offsets"]  # (N, L, 4, 4)
        cv = torch.cat([torch.ones_like(valid[:, :1]), valid[:, :3]], 1)  # control steps 0..3
        t["forced_offset"] = (masked_mean(F.smooth_l1_loss(ow, torch.zeros_like(ow), reduction="none"), valid[:, None].expand(ow.shape[:3]))
                              + masked_mean(F.smooth_l1_loss(oc, torch.zeros_like(oc), reduction="none"), cv[:, None].expand(oc.shape[:3]))) * w.forced_offset
        if "forced_future_maps" in pred:
            fut = pred["forced_future_maps"]  # (N, L, 4, C, 21, 21)
            tgt = batch["future_teacher_map2"].float()[:, None].expand_as(fut)
            e = _clamped(fut, tgt, w.map_clamp).mean((-3, -2, -1))  # (N, L, 4)
            t["forced_future_map"] = masked_mean(e, label_valid[:, None].expand_as(e)) * w.forced_future_map
        R = pred["forced_refine_maps"]
        t["forced_refine_map"] = _clamped(R, m2[:, None].expand_as(R), w.map_clamp).mean() * w.refine_map
        RF = pred["forced_refine_features"]
        t["forced_refine_feature"] = _clamped(RF, f[:, None].expand_as(RF), w.map_clamp).mean() * w.feature
    # --- LSS supervision (current frame)
    t["semantic"] = sigmoid_focal_loss(pred["semantic_logits"].flatten(0, 1), batch["semantic"].flatten(0, 1), w.focal_gamma) * w.semantic
    dl = pred["depth_logits"]  # (N, C, D, h, w)
    onehot, dv = G.depth_target(batch["depth"].float(), pred["depth_bins"])
    prob = dl.float().softmax(2).clamp(1e-6, 1 - 1e-6)  # BEVDepth's BCE on the softmaxed distribution
    bce = F.binary_cross_entropy(prob, onehot, reduction="none").mean(2)  # (N, C, h, w)
    t["depth"] = masked_mean(bce, dv) * w.depth
    total = torch.stack(list(t.values())).sum()
    parts = {name: float(x.detach()) for name, x in t.items()}
    # diagnostics, not in the total: the open-loop waypoint L1 (m) of the coarse head (0) and each layer
    with torch.no_grad():
        l1 = (W - batch["waypoints"][:, None].float()).abs().sum(-1)  # (N, L+1, 4)
        for i in range(W.shape[1]):
            parts[f"wp_l1_layer{i}"] = float(masked_mean(l1[:, i], valid))
    return total, parts
