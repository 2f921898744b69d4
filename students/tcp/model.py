"""TCP's network (SPEC §8), layer for layer as the released ``TCP/model.py``, on our ResNet.

Inputs: the front camera ``image`` (N, 3, H, W) uint8 (RGB, cropped as :class:`~students.config.ImageConfig`
says), ``speed`` (N,) m/s, ``target_point`` (N, 2) in the ego frame (x forward, y right, m) and
``command`` (N,) int in 0..5. Outputs (:meth:`TCP.forward`, a dict):

* trajectory branch: ``waypoints`` (N, 4, 2) — a GRUCell unrolled over the 4 waypoints (0.5 s apart),
  each step fed the previous waypoint and the target point —, ``value_traj`` and ``feature_traj``;
* control branch: a spatial attention over the image map guided by the measurements gives
  ``alpha`` / ``beta`` (N, 2) of the Beta over (acc, steer) now (an exp head, see :class:`~students.common.BetaHead`), ``value_ctrl``, ``feature_ctrl``;
  then a GRU over ``future_steps`` steps, each attending to the image map with the trajectory branch's
  hidden state of that step, predicts ``future_alpha`` / ``future_beta`` (N, F, 2) and
  ``future_feature`` (N, F, 256);
* ``speed`` (N,) from the pooled image feature (TCP's auxiliary speed head).

The 256-d features are distilled from the teacher's feature (``hidden`` must equal its size).
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

from students.backbone import ResNet
from students.common import BetaHead, image_stats, mlp, normalise_image
from students.config import TCPModelConfig
from students.teacher_init import Counterpart

__all__ = ["TCP", "measurement_vector", "forward_batch", "N_COMMANDS", "SPEED_SCALE"]

N_COMMANDS = 6
SPEED_SCALE = 12.0  # SPEC §8: speed / 12


def measurement_vector(speed: torch.Tensor, target_point: torch.Tensor, command: torch.Tensor) -> torch.Tensor:
    """SPEC §8's [speed / 12, target point (2), command one-hot (6)] (ThinkTwice's too)."""
    onehot = F.one_hot(command.long().clamp(0, N_COMMANDS - 1), N_COMMANDS).to(target_point.dtype)
    return torch.cat([speed.view(-1, 1).to(target_point.dtype) / SPEED_SCALE, target_point, onehot], dim=1)


class TCP(nn.Module):
    def __init__(self, cfg: TCPModelConfig) -> None:
        super().__init__()
        self.cfg = cfg
        h, m = cfg.hidden, cfg.measurement_hidden
        self.backbone = ResNet(cfg.backbone_depth, cfg.backbone_width, cfg.norm)
        C = self.backbone.channels
        H, W = cfg.image.out_hw
        self.map_hw = (H // 32, W // 32)
        S = self.map_hw[0] * self.map_hw[1]
        mean, std = image_stats()
        self.register_buffer("mean", mean, persistent=False)
        self.register_buffer("std", std, persistent=False)
        self.image_fc = nn.Linear(C, cfg.image_embed)
        self.measurements = mlp(1 + 2 + N_COMMANDS, m, m)
        # trajectory branch
        self.join_traj = mlp(cfg.image_embed + m, 512, 512, h)
        self.speed_branch = mlp(cfg.image_embed, 256, 256, 1, last_relu=False, dropout_at=1, p=cfg.dropout)
        self.value_branch_traj = mlp(h, 256, 256, 1, last_relu=False)
        self.decoder_traj = nn.GRUCell(input_size=4, hidden_size=h)
        self.output_traj = mlp(h, 256, 2, last_relu=False)
        # control branch
        self.init_att = mlp(m, 256, S, last_relu=False)
        self.join_ctrl = mlp(C + m, 512, 512, h)
        self.value_branch_ctrl = mlp(h, 256, 256, 1, last_relu=False)
        self.policy_head = mlp(h, 256, 256, dropout_at=1, p=cfg.dropout)
        self.dist = BetaHead(256, cfg.min_concentration, cfg.beta_head)
        self.decoder_ctrl = nn.GRUCell(input_size=h + 4, hidden_size=h)
        self.wp_att = mlp(h + h, 256, S, last_relu=False)
        self.merge = mlp(C + h, 512, h)
        self.output_ctrl = mlp(h, 256, h)

    def measurement_vector(self, speed: torch.Tensor, target_point: torch.Tensor, command: torch.Tensor) -> torch.Tensor:
        """SPEC §8's measurements; with ``speed_input`` off the speed slot is 0 (the layer keeps its
        shape), so the planner cannot copy "standing → stay standing" from its own speed (the copycat
        problem; LAV / InterFuser / PlanT give their planners no speed). The speed head still predicts it."""
        if not self.cfg.speed_input:
            speed = torch.zeros_like(speed, dtype=target_point.dtype)
        return measurement_vector(speed, target_point, command)

    def teacher_counterparts(self) -> list[Counterpart]:
        """Every layer with a counterpart in the teacher (:mod:`students.teacher_init`): both value
        branches are the teacher's value MLP + value layer, ``policy_head`` its policy MLP,
        ``dist.alpha`` / ``dist.beta`` the α / β rows of its Beta layer (released TCP loads ``value_head``,
        ``dist_mu``, ``dist_sigma``; the policy MLP, which TCP's student also has, is loaded as well). The
        first layer of each reads the 256-d feature, trained toward the teacher's / ``teacher_feature``."""
        f = "teacher_feature"
        value = [("0", "mlp_extractor.value_net.0", f), ("2", "mlp_extractor.value_net.2", None), ("4", "value_net", None)]
        return [*(Counterpart(f"{branch}.{i}", t, scale_in=s) for branch in ("value_branch_traj", "value_branch_ctrl") for i, t, s in value),
                Counterpart("policy_head.0", "mlp_extractor.policy_net.0", scale_in=f),
                Counterpart("policy_head.2", "mlp_extractor.policy_net.2"),
                Counterpart("dist.alpha", "action_net.linear", rows=(0, 2)), Counterpart("dist.beta", "action_net.linear", rows=(2, 4))]

    def forward(self, image: torch.Tensor, speed: torch.Tensor, target_point: torch.Tensor,
                command: torch.Tensor) -> dict[str, torch.Tensor]:
        x = normalise_image(image, self.mean, self.std)
        fmap = self.backbone(x)  # (N, C, h, w)
        N = fmap.shape[0]
        if tuple(fmap.shape[2:]) != self.map_hw:
            raise ValueError(f"TCP: image {tuple(image.shape[2:])} gives a {tuple(fmap.shape[2:])} map, the config expects {self.map_hw}")
        flat = fmap.flatten(2)  # (N, C, S)
        emb = self.image_fc(flat.mean(2))
        tp = target_point.float()
        meas = self.measurements(self.measurement_vector(speed, tp, command))
        out: dict[str, torch.Tensor] = {"speed": self.speed_branch(emb).squeeze(1)}

        # --- trajectory branch
        j_traj = self.join_traj(torch.cat([emb, meas], 1))
        out["value_traj"], out["feature_traj"] = self.value_branch_traj(j_traj).squeeze(1), j_traj
        z, wp = j_traj, torch.zeros(N, 2, dtype=j_traj.dtype, device=j_traj.device)
        wps, hid = [], []
        for _ in range(self.cfg.waypoints):
            z = self.decoder_traj(torch.cat([wp, tp], 1), z)
            wp = wp + self.output_traj(z)
            wps.append(wp)
            hid.append(z)
        out["waypoints"] = torch.stack(wps, 1)

        # --- control branch
        att = torch.softmax(self.init_att(meas), dim=1)  # (N, S)
        feat = torch.einsum("ncs,ns->nc", flat, att)
        j_ctrl = self.join_ctrl(torch.cat([feat, meas], 1))
        out["value_ctrl"], out["feature_ctrl"] = self.value_branch_ctrl(j_ctrl).squeeze(1), j_ctrl
        a, b = self.dist(self.policy_head(j_ctrl))
        out["alpha"], out["beta"] = a, b
        x_c, h_c = j_ctrl, torch.zeros_like(j_ctrl)
        fa, fb, ff = [], [], []
        for i in range(self.cfg.future_steps):
            h_c = self.decoder_ctrl(torch.cat([x_c, a, b], 1), h_c)
            att = torch.softmax(self.wp_att(torch.cat([h_c, hid[min(i, len(hid) - 1)]], 1)), dim=1)
            feat = torch.einsum("ncs,ns->nc", flat, att)
            x_c = x_c + self.output_ctrl(self.merge(torch.cat([h_c, feat], 1)))
            a, b = self.dist(self.policy_head(x_c))
            fa.append(a)
            fb.append(b)
            ff.append(x_c)
        if fa:
            out["future_alpha"], out["future_beta"], out["future_feature"] = torch.stack(fa, 1), torch.stack(fb, 1), torch.stack(ff, 1)
        return out


def forward_batch(net: nn.Module, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """TCP's forward on a training batch (the student interface's ``forward``; ``net`` may be a DDP wrapper)."""
    return net(batch["image"], batch["speed"], batch["target_point"], batch["command"])
