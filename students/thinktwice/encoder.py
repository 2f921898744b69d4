"""ThinkTwice's encoder (SPEC §9): 4 cameras and the LiDAR of two frames → a BEV pyramid distilled
from the teacher's conv maps.

* :class:`ImageEncoder` — per camera a ResNet, a small FPN (the Look's multi-scale values) and, on
  the FPN level at ``depth_stride``, the LSS head: a depth distribution over ``depth_bins`` (supervised
  by the stored depth), context features and semantic logits (supervised by the stored semantics).
* :class:`CameraBEV` — lift-splat: context and the softmaxed semantics, weighted by the depth
  distribution, summed into the 21 × 21 cells of Roach's extent (:mod:`students.thinktwice.geometry`).
* LiDAR BEV — :class:`~students.thinktwice.geometry.PillarEncoder` on a finer grid (``lidar_cells``,
  kept for the Look's neighbourhood sampling), average-pooled onto 21 × 21 for the fusion.
* The t − 0.5 s frame goes through the same weights (without gradient unless ``history_gradient``:
  the agent reuses the BEVs it computed 0.5 s earlier, and training matches it); its BEVs are warped into the current ego frame
  (:func:`~students.thinktwice.geometry.align_previous`) before the fusion convs give the 32 × 21 × 21
  map that stands for the teacher's map 2.
* :class:`Pyramid` — Roach's convs from map 2 on (32→64 k3 s2, 64→128 k3 s2, 128→256 k3 s1, no
  padding: 21² → 10² → 4² → 2²) and 1024 → 512 → 256: every level has the teacher's shape, so every
  level is distilled; the same module turns the decoder's predicted future maps into 256-d features.
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

from students.backbone import ResNet, norm_layer
from students.config import ThinkTwiceModelConfig
from students.thinktwice import geometry as G
from students.common import Conv2d, image_stats, normalise_image
from tt_envs.sensors.scene import SEMANTIC_CLASSES

__all__ = ["ImageEncoder", "CameraBEV", "Encoder", "Pyramid", "N_SEMANTIC", "BEV_GRID", "TEACHER_MAP_SHAPES"]

N_SEMANTIC = len(SEMANTIC_CLASSES)
#: Roach's BEV extent on the teacher's 21 × 21 map-2 grid
BEV_GRID = G.BEVGrid()
#: SPEC §7: the teacher's conv maps 2–5 (checked against the shipped teacher at start-up)
TEACHER_MAP_SHAPES = {2: (32, 21, 21), 3: (64, 10, 10), 4: (128, 4, 4), 5: (256, 2, 2)}


class ImageEncoder(nn.Module):
    """``(N·C, 3, H, W)`` uint8 → (the Look's FPN levels: the coarsest ``look_levels`` of strides 4, 8,
    16, 32 with ``look_embed`` channels, none without a Look; the depth logits, context and semantic
    logits at ``depth_stride``). Levels nothing uses are not computed."""

    def __init__(self, c: ThinkTwiceModelConfig) -> None:
        super().__init__()
        self.backbone = ResNet(c.backbone_depth, c.backbone_width, c.norm)
        w = c.backbone_width
        E = c.look_embed
        self.depth_level = {8: 1, 16: 2}[c.depth_stride]
        # stage indices (0..3 = strides 4..32) whose FPN output is used: the Look's coarsest
        # look_levels (when there is a Look) and the depth head's; top-down needs the laterals above
        look = list(range(4 - c.look_levels, 4)) if (c.look and c.decoder_layers) else []
        self.look_levels = look
        self.outputs = sorted(set(look) | {self.depth_level})
        self.first = self.outputs[0]
        self.lateral = nn.ModuleList(Conv2d(w * 2**i, E, 1) for i in range(self.first, 4))
        self.smooth = nn.ModuleDict({str(i): Conv2d(E, E, 3, padding=1) for i in self.outputs})
        self.head = nn.Sequential(Conv2d(E, E, 3, padding=1), norm_layer(c.norm, E), nn.ReLU(inplace=True),
                                  Conv2d(E, c.depth_bins + c.context_channels + N_SEMANTIC, 1))
        self.D, self.Fc = c.depth_bins, c.context_channels
        mean, std = image_stats()
        self.register_buffer("mean", mean, persistent=False)
        self.register_buffer("std", std, persistent=False)

    def forward(self, images: torch.Tensor) -> tuple[list[torch.Tensor], torch.Tensor, torch.Tensor, torch.Tensor]:
        x = normalise_image(images, self.mean, self.std)
        stages = self.backbone.stages(x)[self.first :]
        lat = [l(s) for l, s in zip(self.lateral, stages)]
        for i in range(len(lat) - 2, -1, -1):  # top-down
            lat[i] = lat[i] + F.interpolate(lat[i + 1], size=lat[i].shape[-2:], mode="nearest")
        out = {i: self.smooth[str(i)](lat[i - self.first]) for i in self.outputs}
        h = self.head(out[self.depth_level])
        return [out[i] for i in self.look_levels], h[:, : self.D], h[:, self.D : self.D + self.Fc], h[:, self.D + self.Fc :]


class CameraBEV(nn.Module):
    """Lift-splat of one frame's cameras onto :data:`BEV_GRID`: ``(N, C, D, h, w)`` depth logits and
    ``(N, C, F, h, w)`` features → ``(N, F, 21, 21)``."""

    def __init__(self, c: ThinkTwiceModelConfig) -> None:
        super().__init__()
        self.register_buffer("depths", G.depth_bins(c.depth_min, c.depth_max, c.depth_bins), persistent=False)
        self.image_hw = c.image_hw
        self._index: tuple[torch.Tensor, tuple[int, int], G.SplatIndex] | None = None

    def index(self, ego2img: torch.Tensor, feature_hw: tuple[int, int]) -> G.SplatIndex:
        """The rig's :class:`~students.thinktwice.geometry.SplatIndex`, recomputed only when the
        calibration (by value), the feature size or the device changes: the agent and a training run
        see one rig, whose frustum would otherwise be rebuilt every step."""
        k = self._index
        if k is None or k[1] != feature_hw or k[0].device != ego2img.device or not torch.equal(k[0], ego2img):
            # built outside inference mode, so a cache filled by the agent can serve a training step
            with torch.inference_mode(False), torch.no_grad():
                e = ego2img.clone()
                idx = G.splat_index(G.frustum(e, self.image_hw, feature_hw, self.depths), BEV_GRID)
            self._index = k = (e, feature_hw, idx)
        return k[2]

    def forward(self, depth_logits: torch.Tensor, feats: torch.Tensor, ego2img: torch.Tensor) -> torch.Tensor:
        hw = (int(depth_logits.shape[-2]), int(depth_logits.shape[-1]))
        return G.lift_splat(feats, depth_logits, self.index(ego2img[0], hw), BEV_GRID)  # one rig per batch


class Pyramid(nn.Module):
    """Map 2 ``(N, 32, 21, 21)`` → ``[map2, map3, map4, map5]`` and the 256-d feature (Roach's layers)."""

    def __init__(self, hidden: int = 256) -> None:
        super().__init__()
        self.conv3 = Conv2d(32, 64, 3, 2)
        self.conv4 = Conv2d(64, 128, 3, 2)
        self.conv5 = Conv2d(128, 256, 3, 1)
        self.fc = nn.Sequential(nn.Linear(1024, 512), nn.ReLU(inplace=True), nn.Linear(512, hidden), nn.ReLU(inplace=True))

    def forward(self, m2: torch.Tensor) -> tuple[list[torch.Tensor], torch.Tensor]:
        m3 = F.relu(self.conv3(m2))
        m4 = F.relu(self.conv4(m3))
        m5 = F.relu(self.conv5(m4))
        return [m2, m3, m4, m5], self.fc(m5.flatten(1))


class Encoder(nn.Module):
    """Both frames' sensors → ``bev`` (N, 32, 21, 21), the pyramid and 256-d feature, the LiDAR BEV at
    ``lidar_cells`` (current frame), the current frame's FPN levels per camera and its LSS logits."""

    def __init__(self, c: ThinkTwiceModelConfig) -> None:
        super().__init__()
        self.cfg = c
        self.image = ImageEncoder(c)
        self.camera_bev = CameraBEV(c)
        self.lidar_grid = G.BEVGrid(rows=c.lidar_cells, cols=c.lidar_cells)
        self.lidar = G.PillarEncoder(self.lidar_grid, c.lidar_channels)
        cin = 2 * (c.context_channels + N_SEMANTIC) + 2 * c.lidar_channels
        self.fuse = nn.Sequential(Conv2d(cin, 64, 3, padding=1), nn.ReLU(inplace=True),
                                  Conv2d(64, c.bev_channels, 3, padding=1), nn.ReLU(inplace=True))
        self.pyramid = Pyramid(c.hidden)

    def frame(self, images: torch.Tensor, points: torch.Tensor, counts: torch.Tensor, ego2img: torch.Tensor) -> dict[str, torch.Tensor]:
        """One frame's sensors → its FPN levels, LSS logits and ``frame_bev`` (camera ‖ LiDAR on 21 × 21)
        and the fine LiDAR BEV."""
        N, C = images.shape[:2]
        levels, depth, ctx, sem = self.image(images.flatten(0, 1))
        dl = depth.view(N, C, *depth.shape[1:])
        feats = torch.cat([ctx, sem.softmax(1)], 1)  # predicted semantics are splatted with the features
        cam = self.camera_bev(dl, feats.view(N, C, *feats.shape[1:]), ego2img)
        lid_hi = self.lidar(points, counts)
        lid = F.adaptive_avg_pool2d(lid_hi, (BEV_GRID.rows, BEV_GRID.cols))
        return {"levels": levels, "depth_logits": dl, "semantic_logits": sem.view(N, C, *sem.shape[1:]),
                "frame_bev": torch.cat([cam, lid], 1), "lidar_bev": lid_hi}

    def forward(self, b: dict[str, torch.Tensor]) -> dict[str, torch.Tensor | list[torch.Tensor]]:
        """``b`` holds both frames' sensors, or the current one's and ``hist_frame_bev`` (what the agent
        kept from 0.5 s ago)."""
        cur = self.frame(b["images"], b["lidar"], b["lidar_count"], b["ego2img"])
        if "hist_frame_bev" in b:
            hist = b["hist_frame_bev"]
        else:
            with torch.set_grad_enabled(torch.is_grad_enabled() and self.cfg.history_gradient):
                hist = self.frame(b["hist_images"], b["hist_lidar"], b["hist_lidar_count"], b["ego2img"])["frame_bev"]
        prev = G.align_previous(hist, b["hist_pose"], b["pose"], BEV_GRID)
        bev = self.fuse(torch.cat([cur["frame_bev"], prev], 1))
        maps, feature = self.pyramid(bev)
        return {**cur, "bev": bev, "maps": maps, "feature": feature}
