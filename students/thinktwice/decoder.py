"""ThinkTwice's decoder (SPEC §9, the released ``thinktwice_decoder.py``): a TCP-style coarse head,
then ``decoder_layers`` stacked Look / Predict / Refine layers, each refining the previous layer's
detached waypoints and controls by offsets.

Controls are 4 steps (now and the next 3 frames) × 4 raw values ``(a_acc, a_steer, b_acc, b_steer)``,
``α = exp(10·tanh(a/10)) + floor`` (:class:`students.tcp.model._BetaHead`'s map; the released code
refines softplus inputs, but our teacher's Betas are too sharp for a softplus, see there): refining in
this log space is what the offsets add to. :func:`raw_from_beta` inverts the map for teacher forcing.

* **Predict**: a convolutional GRU (hidden 32 = map 2's channels, state = the current BEV) unrolled
  over the 4 steps, input = that step's waypoint and control → 4 future maps, each turned into a
  256-d feature by the encoder's :class:`~students.thinktwice.encoder.Pyramid`. With the paper's
  residual, a layer's future maps are ``ffn(GRU output)`` plus the previous layer's.
* **Look**: each waypoint at ``look_heights`` heights is projected into the 4 cameras; a multi-scale
  deformable attention (:mod:`students.thinktwice.deform_attn`) around the projections aggregates
  the FPN features; the visible (camera, height) results are averaged per waypoint. For LiDAR, the
  3 × 3 neighbourhood (±3.84 m, a tenth of the extent) of the fine LiDAR BEV around each waypoint,
  gated per channel by the waypoint and control, goes through an MLP.
* **Refine**: an MLP per step on [predicted future feature, look, step embedding, measurement] →
  offsets of the waypoint and the control; the BEV map and the 256-d feature get residual updates.

A convolution over a spatially constant input is a per-sample bias (except where zero padding cuts the
kernel at the border): the GRU's input and the BEV update's broadcast vector enter as Linear biases,
which saves the (512·4 + 32)-channel convolutions of the released code (~1 GFLOP per layer and sample).
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

from students.config import ThinkTwiceModelConfig
from students.common import LOG_CONCENTRATION_MAX, Conv2d, mlp
from students.thinktwice import geometry as G
from students.thinktwice.deform_attn import MSDeformAttn
from students.thinktwice.encoder import BEV_GRID, Pyramid

__all__ = ["CoarseHead", "DecoderLayer", "Decoder", "beta_from_raw", "raw_from_beta", "STEPS"]

STEPS = 4  # waypoints and control steps, 0.5 s apart
#: the LiDAR Look's neighbourhood: ±0.1 of the extent (±3.84 m), 3 × 3 (released)
LIDAR_LOOK_OFFSETS = (-0.1, 0.0, 0.1)


def beta_from_raw(raw: torch.Tensor, floor: float) -> tuple[torch.Tensor, torch.Tensor]:
    """``(..., 4)`` raw controls → α, β ``(..., 2)`` over (acc, steer)."""
    m = LOG_CONCENTRATION_MAX
    c = torch.exp(m * torch.tanh(raw / m)) + floor
    return c[..., :2], c[..., 2:]


def raw_from_beta(alpha: torch.Tensor, beta: torch.Tensor, floor: float) -> torch.Tensor:
    """The inverse of :func:`beta_from_raw` (log-concentrations clipped inside the tanh's range)."""
    m = LOG_CONCENTRATION_MAX
    c = torch.cat([alpha, beta], -1).float()
    lc = torch.log((c - floor).clamp_min(1e-6)).clamp(-0.99 * m, 0.99 * m)
    return m * torch.atanh(lc / m)


class CoarseHead(nn.Module):
    """[256-d feature, measurement feature] → 4 waypoints, 4 control steps (raw), values, the speed and
    the two 256-d features that are distilled (released ``build_coarse_output_layer``)."""

    def __init__(self, c: ThinkTwiceModelConfig) -> None:
        super().__init__()
        H, f, m = c.head_hidden, c.hidden, c.measurement_hidden
        self.speed = mlp(f, 256, 256, 1, last_relu=False)
        self.join_traj = mlp(f + m, H, H, f)
        self.value_traj = mlp(f, 256, 256, 1, last_relu=False)
        self.output_traj = mlp(f, H, 2 * STEPS, last_relu=False)
        self.join_ctrl = mlp(f + m, H, H, f)
        self.value_ctrl = mlp(f, 256, 256, 1, last_relu=False)
        self.policy = mlp(f, H, H, dropout_at=0, p=c.dropout)
        self.dist_alpha = mlp(H, H, 2 * STEPS, last_relu=False)
        self.dist_beta = mlp(H, H, 2 * STEPS, last_relu=False)

    def forward(self, feature: torch.Tensor, meas: torch.Tensor) -> dict[str, torch.Tensor]:
        N = feature.shape[0]
        jt = self.join_traj(torch.cat([feature, meas], 1))
        jc = self.join_ctrl(torch.cat([feature, meas], 1))
        p = self.policy(jc)
        a, b = self.dist_alpha(p).view(N, STEPS, 2), self.dist_beta(p).view(N, STEPS, 2)
        return {"speed": self.speed(feature).squeeze(1), "feature_traj": jt, "value_traj": self.value_traj(jt).squeeze(1),
                "feature_ctrl": jc, "value_ctrl": self.value_ctrl(jc).squeeze(1),
                "waypoints": self.output_traj(jt).view(N, STEPS, 2), "ctrl": torch.cat([a, b], -1)}


class ConvGRU(nn.Module):
    """A convolutional GRU whose input is one vector per sample (enters the gates as a bias)."""

    def __init__(self, input_size: int, hidden: int) -> None:
        super().__init__()
        self.gates_h = Conv2d(hidden, 2 * hidden, 3, padding=1)
        self.gates_x = nn.Linear(input_size, 2 * hidden)
        self.cand_h = Conv2d(hidden, hidden, 3, padding=1)
        self.cand_x = nn.Linear(input_size, hidden)

    def forward(self, x: torch.Tensor, h: torch.Tensor) -> torch.Tensor:
        g = torch.sigmoid(self.gates_h(h) + self.gates_x(x)[..., None, None])
        z, r = g.chunk(2, 1)
        n = torch.tanh(self.cand_h(r * h) + self.cand_x(x)[..., None, None])
        return (1 - z) * n + z * h


class Predict(nn.Module):
    def __init__(self, c: ThinkTwiceModelConfig, first: bool) -> None:
        super().__init__()
        C = c.bev_channels
        self.gru = ConvGRU(2 + 4, C)
        # the residual on the previous layer's future maps (the first layer has none)
        self.residual = not first and not c.released_unused_prediction_residual
        self.ffn = nn.Sequential(Conv2d(C, 2 * C, 1), nn.ReLU(inplace=True), Conv2d(2 * C, C, 3, padding=1),
                                 nn.ReLU(inplace=True), Conv2d(C, C, 1)) if self.residual else None

    def forward(self, bev: torch.Tensor, wp: torch.Tensor, ctrl: torch.Tensor, prev: torch.Tensor | None) -> torch.Tensor:
        """→ future maps ``(N, 4, C, 21, 21)``."""
        h, out = bev, []
        for t in range(wp.shape[1]):
            h = self.gru(torch.cat([wp[:, t], ctrl[:, t]], 1), h)
            out.append(h)
        fut = torch.stack(out, 1)
        if prev is not None and self.ffn is not None:
            fut = self.ffn(fut.flatten(0, 1)).view_as(fut) + prev
        return fut


class Look(nn.Module):
    """Camera and LiDAR features around each waypoint → ``(N, 4, look_embed + 256)`` (see module doc)."""

    def __init__(self, c: ThinkTwiceModelConfig) -> None:
        super().__init__()
        E, f, m = c.look_embed, c.hidden, c.measurement_hidden
        z0, z1, nz = c.look_heights
        self.register_buffer("heights", torch.linspace(float(z0), float(z1), int(nz)), persistent=False)
        self.query = mlp(4 + 3 + m + f + 64, 256, E, last_relu=False)
        self.attn = MSDeformAttn(E, E, heads=c.look_heads, levels=c.look_levels, points=c.look_points)
        self.cam_embed = nn.Parameter(torch.zeros(4, E))
        self.level_embed = nn.Parameter(torch.zeros(c.look_levels, E))
        nn.init.trunc_normal_(self.cam_embed, std=0.02)
        nn.init.trunc_normal_(self.level_embed, std=0.02)
        L = c.lidar_channels
        self.lidar_gate = nn.Sequential(nn.Linear(2 + 4 + 64, 256), nn.ReLU(inplace=True), nn.Linear(256, L), nn.Sigmoid())
        self.lidar_mlp = nn.Sequential(nn.Linear(L, 64), nn.ReLU(inplace=True), nn.Flatten(2), nn.Linear(9 * 64, 256), nn.ReLU(inplace=True))
        self.image_hw = c.image_hw
        self.levels = c.look_levels
        self.single = c.released_single_camera_look
        self.lidar_zero = c.released_lidar_look_zero
        self.last_points: dict[str, torch.Tensor] = {}

    def camera(self, wp, ctrl, step_emb, meas, flat, levels, ego2img) -> torch.Tensor:
        N, T = wp.shape[:2]
        Z = self.heights.numel()
        C = ego2img.shape[1]
        pts = torch.cat([wp[:, :, None].expand(N, T, Z, 2), self.heights.view(1, 1, Z, 1).expand(N, T, Z, 1)], -1)  # (N, T, Z, 3)
        uv, valid = G.project(pts.reshape(N, T * Z, 3), ego2img, self.image_hw)  # (N, C, Q, 2), (N, C, Q)
        self.last_points = {"uv": uv.detach(), "valid": valid.detach()}
        q = torch.cat([ctrl[:, :, None].expand(N, T, Z, 4), pts, meas[:, None, None].expand(N, T, Z, meas.shape[1]),
                       flat[:, None, None].expand(N, T, Z, flat.shape[1]), step_emb[None, :, None].expand(N, T, Z, step_emb.shape[1])], -1)
        q = self.query(q.reshape(N, T * Z, -1))  # (N, Q, E)
        Q, E = q.shape[1:]
        qc = (q[:, None] + self.cam_embed[None, :C, None]).reshape(N * C, Q, E)
        maps = [(lv + self.level_embed[i].view(1, -1, 1, 1)) for i, lv in enumerate(levels)]  # (N*C, E, h, w)
        ref = uv.reshape(N * C, Q, 1, 2).expand(N * C, Q, self.levels, 2)
        v = valid.reshape(N * C, Q)
        out = self.attn(qc, ref, maps, valid=v).view(N, C, T, Z, E)
        vm = valid.view(N, C, T, Z, 1).to(out.dtype)
        if self.single:  # released: one vector for all waypoints, the sum over the visible divided by every query
            vec = (out * vm).sum((1, 2, 3)) / float(C * T * Z)
            return vec[:, None].expand(N, T, E)
        return (out * vm).sum((1, 3)) / vm.sum((1, 3)).clamp_min(1.0)

    def lidar(self, wp, ctrl, step_emb, lidar_bev) -> torch.Tensor:
        N, T = wp.shape[:2]
        gate = self.lidar_gate(torch.cat([wp, ctrl, step_emb[None].expand(N, T, step_emb.shape[1])], -1))  # (N, T, L)
        g = BEV_GRID
        o = torch.tensor(LIDAR_LOOK_OFFSETS, dtype=wp.dtype, device=wp.device)
        span = torch.tensor([g.x_max - g.x_min, g.y_max - g.y_min], dtype=wp.dtype, device=wp.device)
        d = torch.stack(torch.meshgrid(o, o, indexing="ij"), -1).view(9, 2) * span  # metres
        xy = wp[:, :, None] + d  # (N, T, 9, 2)
        grid = G.BEVGrid(rows=lidar_bev.shape[-2], cols=lidar_bev.shape[-1]).normalise(xy)
        s = F.grid_sample(lidar_bev, grid.view(N, T * 9, 1, 2), align_corners=False).view(N, -1, T, 9)  # (N, L, T, 9)
        s = s.permute(0, 2, 3, 1) * gate[:, :, None]  # (N, T, 9, L)
        return self.lidar_mlp(s)

    def forward(self, wp, ctrl, step_emb, meas, flat, levels, ego2img, lidar_bev) -> torch.Tensor:
        cam = self.camera(wp, ctrl, step_emb, meas, flat, levels, ego2img)
        lid = self.lidar(wp, ctrl, step_emb, lidar_bev)
        if self.lidar_zero:
            lid = torch.zeros_like(lid)
        return torch.cat([cam, lid], -1)


class DecoderLayer(nn.Module):
    def __init__(self, c: ThinkTwiceModelConfig, first: bool = False) -> None:
        super().__init__()
        f, m, R, C = c.hidden, c.measurement_hidden, c.refine_hidden, c.bev_channels
        self.look = Look(c) if c.look else None
        self.predict = Predict(c, first) if c.predict else None
        self.look_dim = c.look_embed + 256
        din = f + self.look_dim + 64 + m
        self.mlp = nn.Sequential(nn.LayerNorm(din), nn.Linear(din, R), nn.ReLU(inplace=True), nn.Dropout(c.dropout),
                                 nn.Linear(R, R), nn.ReLU(inplace=True))
        self.traj_offset = mlp(R + 2, 256, 64, 2, last_relu=False)
        self.ctrl_offset = mlp(R + 4, 256, 64, 4, last_relu=False)
        U = c.bev_update_hidden
        self.bev_conv = Conv2d(C, U, 3, padding=1)
        self.bev_vec = nn.Linear(STEPS * R, U)
        self.bev_out = Conv2d(U, C, 3, padding=1)
        self.flat_update = mlp(f + STEPS * R, 512, f, last_relu=False)

    def forward(self, s: dict, wp: torch.Tensor, ctrl: torch.Tensor, prev_future: torch.Tensor | None,
                pyramid: Pyramid, step_emb: torch.Tensor):
        """One layer on state ``s`` (bev, flat, meas, levels, ego2img, lidar_bev) → (Δwp, Δctrl,
        future maps or None, updated bev, updated flat)."""
        N = wp.shape[0]
        bev, flat, meas = s["bev"], s["flat"], s["meas"]
        if self.predict is not None:
            fut = self.predict(bev, wp, ctrl, prev_future)
            _, fut_flat = pyramid(fut.flatten(0, 1))
            fut_flat = fut_flat.view(N, STEPS, -1)
        else:
            fut, fut_flat = None, torch.zeros(N, STEPS, flat.shape[1], dtype=flat.dtype, device=flat.device)
        if self.look is not None:
            look = self.look(wp, ctrl, step_emb, meas, flat, s["levels"], s["ego2img"], s["lidar_bev"])
        else:
            look = torch.zeros(N, STEPS, self.look_dim, dtype=flat.dtype, device=flat.device)
        h = self.mlp(torch.cat([fut_flat, look, step_emb[None].expand(N, STEPS, -1), meas[:, None].expand(N, STEPS, -1)], -1))
        d_wp = self.traj_offset(torch.cat([wp, h], -1))
        d_ctrl = self.ctrl_offset(torch.cat([ctrl, h], -1))
        hv = h.reshape(N, -1)
        bev_new = self.bev_out(F.relu(self.bev_conv(bev) + self.bev_vec(hv)[..., None, None])) + bev
        flat_new = self.flat_update(torch.cat([flat, hv], -1)) + flat
        return d_wp, d_ctrl, fut, bev_new, flat_new


class Decoder(nn.Module):
    """The stacked layers; :meth:`run` refines from given initial waypoints / controls."""

    def __init__(self, c: ThinkTwiceModelConfig) -> None:
        super().__init__()
        self.layers = nn.ModuleList(DecoderLayer(c, first=i == 0) for i in range(c.decoder_layers))
        self.step_emb = nn.Parameter(torch.zeros(STEPS, 64))
        nn.init.trunc_normal_(self.step_emb, std=0.02)

    def run(self, s: dict, wp: torch.Tensor, ctrl: torch.Tensor, pyramid: Pyramid, *, forced: bool) -> dict[str, torch.Tensor]:
        """Refine ``wp`` / ``ctrl`` through every layer. Not ``forced``: each layer starts from the
        previous one's detached output. ``forced`` (teacher forcing): every layer sees the ground
        truth and its offsets are kept (supervised towards 0)."""
        wps, ctrls, d_wps, d_ctrls, futs, maps, flats, look_pts, look_ok = [], [], [], [], [], [], [], [], []
        bev, flat, fut = s["bev"], s["flat"], None
        for layer in self.layers:
            st = {**s, "bev": bev, "flat": flat}
            w_in, c_in = (wp, ctrl) if forced else (wp.detach(), ctrl.detach())
            d_wp, d_ctrl, fut, bev, flat = layer(st, w_in, c_in, fut, pyramid, self.step_emb)
            d_wps.append(d_wp)
            d_ctrls.append(d_ctrl)
            if not forced:
                wp, ctrl = w_in + d_wp, c_in + d_ctrl
                wps.append(wp)
                ctrls.append(ctrl)
            if fut is not None:
                futs.append(fut)
            maps.append(bev)
            flats.append(flat)
            if layer.look is not None and layer.look.last_points:
                look_pts.append(layer.look.last_points["uv"])
                look_ok.append(layer.look.last_points["valid"])
        out = {"refine_maps": torch.stack(maps, 1), "refine_features": torch.stack(flats, 1)}
        if futs:
            out["future_maps"] = torch.stack(futs, 1)  # (N, L, 4, C, 21, 21)
        if forced:
            out["wp_offsets"], out["ctrl_offsets"] = torch.stack(d_wps, 1), torch.stack(d_ctrls, 1)
        else:
            out["waypoints"], out["ctrl"] = torch.stack(wps, 1), torch.stack(ctrls, 1)
            if look_pts:
                out["look_uv"], out["look_valid"] = torch.stack(look_pts, 1), torch.stack(look_ok, 1)  # (N, L, C, Q, 2), (N, L, C, Q)
        return out
