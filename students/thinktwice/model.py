"""The ThinkTwice student (SPEC §9): :mod:`~students.thinktwice.encoder` → coarse head → stacked
decoder layers (:mod:`~students.thinktwice.decoder`).

``forward(batch)`` takes the dict of :class:`students.thinktwice.data.ThinkTwiceFrames` (the agent
builds the same keys from its sensors) and returns:

* ``waypoints_layers`` (N, L + 1, 4, 2) and ``alpha_layers`` / ``beta_layers`` (N, L + 1, 4, 2): the
  coarse head's prediction (index 0) and every layer's refinement; ``waypoints``, ``alpha``,
  ``beta`` are the last layer's (now: step 0);
* ``speed``, ``value_traj`` / ``value_ctrl``, ``feature_traj`` / ``feature_ctrl`` (the coarse head),
  ``maps`` (the pyramid, distilled from the teacher's maps 2–5), ``refine_maps`` / ``refine_features``
  (each layer's updated BEV and 256-d feature), ``depth_logits`` / ``semantic_logits`` (the LSS head);
* training with ``teacher_forcing``: ``forced_*`` from a second decoder pass on the ground-truth
  waypoints and controls (``forced_future_maps`` is supervised by the teacher's next 4 maps);
* ``look_uv`` (N, L, 4, Q, 2): where each layer's Look projected the waypoints (videos).
"""

from __future__ import annotations

import torch
from torch import nn

from students.config import ThinkTwiceModelConfig
from students.common import mlp
from students.tcp.model import measurement_vector
from students.thinktwice.decoder import CoarseHead, Decoder, beta_from_raw, raw_from_beta
from students.teacher_init import Counterpart
from students.thinktwice.encoder import Encoder

__all__ = ["ThinkTwice", "forward_batch", "equal_parameter_config", "count_parameters"]


def count_parameters(cfg: ThinkTwiceModelConfig) -> int:
    """Parameters of the model ``cfg`` builds (on the meta device: nothing is allocated)."""
    with torch.device("meta"):
        return sum(p.numel() for p in ThinkTwice(cfg.replace(capacity_control="none")).parameters())


def equal_parameter_config(cfg: ThinkTwiceModelConfig) -> ThinkTwiceModelConfig:
    """The paper's equal-parameter controls (SPEC §9: 59.4 for a bigger MLP / GRU, 58.4 for a bigger
    backbone, against 65.0): no decoder layers, and the smallest ``head_hidden`` (``mlp``) or
    ``backbone_width`` (``backbone``, multiples of 8) whose model has at least the parameters of
    ``cfg`` with its decoder."""
    if cfg.capacity_control == "none":
        return cfg
    target = count_parameters(cfg)
    key, step = ("head_hidden", 1) if cfg.capacity_control == "mlp" else ("backbone_width", 8)
    lo = getattr(cfg, key) // step
    hi = lo * 2
    base = cfg.replace(decoder_layers=0, capacity_control="none")
    while count_parameters(base.replace(**{key: hi * step})) < target:
        hi *= 2
    while lo < hi:  # the smallest width reaching the target
        mid = (lo + hi) // 2
        if count_parameters(base.replace(**{key: mid * step})) >= target:
            hi = mid
        else:
            lo = mid + 1
    return base.replace(**{key: lo * step})


class ThinkTwice(nn.Module):

    def __init__(self, cfg: ThinkTwiceModelConfig) -> None:
        super().__init__()
        cfg = equal_parameter_config(cfg)
        self.cfg = cfg
        self.encoder = Encoder(cfg)
        self.measurements = mlp(1 + 2 + 6, cfg.measurement_hidden, cfg.measurement_hidden)
        self.coarse = CoarseHead(cfg)
        self.decoder = Decoder(cfg)

    def teacher_counterparts(self) -> list[Counterpart]:
        """Layers with a counterpart in the teacher (:mod:`students.teacher_init`): the pyramid's convs 3–5
        (maps 2 → 5) and its fc (the conv columns of the teacher's fc; the state columns have no input
        here), the coarse head's value MLPs, and its policy MLP when ``head_hidden`` is the teacher's 256.
        Its Beta layers predict 4 steps through an MLP of their own: no counterpart."""
        m = [f"teacher_map{k}" for k in (2, 3, 4, 5)]
        f = "teacher_feature"
        out = [Counterpart(f"encoder.pyramid.conv{k}", f"features_extractor.convs.{k}", scale_in=m[k - 3], scale_out=m[k - 2])
               for k in (3, 4, 5)]
        out += [Counterpart("encoder.pyramid.fc.0", "features_extractor.fc.0", cols=(0, 1024), scale_in=m[3], scale_out=f),
                Counterpart("encoder.pyramid.fc.2", "features_extractor.fc.2", scale_in=f, scale_out=f)]
        value = [("0", "mlp_extractor.value_net.0", f), ("2", "mlp_extractor.value_net.2", None), ("4", "value_net", None)]
        out += [Counterpart(f"coarse.{b}.{i}", t, scale_in=s) for b in ("value_traj", "value_ctrl") for i, t, s in value]
        if self.cfg.head_hidden == 256:
            lin = [i for i, layer in enumerate(self.coarse.policy) if isinstance(layer, nn.Linear)]
            out += [Counterpart(f"coarse.policy.{lin[0]}", "mlp_extractor.policy_net.0", scale_in=f),
                    Counterpart(f"coarse.policy.{lin[1]}", "mlp_extractor.policy_net.2")]
        return out

    def forward(self, b: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
        c = self.cfg
        e = self.encoder(b)
        meas = self.measurements(measurement_vector(b["speed"], b["target_point"].float(), b["command"]))
        out: dict[str, torch.Tensor] = {k: e[k] for k in ("depth_logits", "semantic_logits", "frame_bev")}
        out["maps"] = e["maps"]  # type: ignore[assignment]
        out["depth_bins"] = self.encoder.camera_bev.depths
        co = self.coarse(e["feature"], meas)
        out.update({k: co[k] for k in ("speed", "feature_traj", "value_traj", "feature_ctrl", "value_ctrl")})
        s = {"bev": e["bev"], "flat": e["feature"], "meas": meas, "levels": e["levels"], "ego2img": b["ego2img"].float(),
             "lidar_bev": e["lidar_bev"]}
        wps, ctrls = [co["waypoints"]], [co["ctrl"]]
        if c.decoder_layers:
            r = self.decoder.run(s, co["waypoints"], co["ctrl"], self.encoder.pyramid, forced=False)
            wps += list(r.pop("waypoints").unbind(1))
            ctrls += list(r.pop("ctrl").unbind(1))
            out.update(r)
            if self.training and c.teacher_forcing:
                gw, gc = self.ground_truth(b)
                f = self.decoder.run(s, gw, gc, self.encoder.pyramid, forced=True)
                out.update({f"forced_{k}": v for k, v in f.items()})
        out["waypoints_layers"] = torch.stack(wps, 1)
        ctrl = torch.stack(ctrls, 1)
        out["alpha_layers"], out["beta_layers"] = beta_from_raw(ctrl, c.min_concentration)
        out["waypoints"] = out["waypoints_layers"][:, -1]
        out["alpha"], out["beta"] = out["alpha_layers"][:, -1, 0], out["beta_layers"][:, -1, 0]
        return out

    def ground_truth(self, b: dict[str, torch.Tensor]) -> tuple[torch.Tensor, torch.Tensor]:
        """Teacher forcing's input: the recorded waypoints and the teacher's Betas now and at the next
        3 frames as raw controls (past an episode's end: the last valid step's)."""
        a = torch.cat([b["label_alpha"][:, None], b["future_label_alpha"][:, :3]], 1).float()
        bt = torch.cat([b["label_beta"][:, None], b["future_label_beta"][:, :3]], 1).float()
        valid = torch.cat([torch.ones_like(b["future_valid"][:, :1]), b["future_valid"][:, :3]], 1).bool()
        for t in range(1, 4):  # hold the last valid label
            a[:, t] = torch.where(valid[:, t, None], a[:, t], a[:, t - 1])
            bt[:, t] = torch.where(valid[:, t, None], bt[:, t], bt[:, t - 1])
        return b["waypoints"].float(), raw_from_beta(a, bt, self.cfg.min_concentration)


def forward_batch(net: nn.Module, batch: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """ThinkTwice's forward on a training batch (the student interface's ``forward``; ``net`` may be DDP)."""
    return net(batch)
