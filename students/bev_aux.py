"""An auxiliary BEV head: the image map predicts where the hazards ahead are (``model.bev_aux``).

The action KL teaches the image encoder about a hazard only through a scalar that says "go" at ~99 % of
the moving frames; a student trained so brakes at a quarter of the teacher's hard brakes and tells them
from its go frames with an AUC of 0.6–0.75 (``thinktwice student decisions``). TransFuser (BEV semantics
and vehicle boxes), LAV (BEV maps) and InterFuser (an object density map) give the encoder a dense
signal instead: where each vehicle and pedestrian is. Ours comes from the teacher's BEV that every frame
stores (SPEC §7's raster, :mod:`tt_envs.sensors.bev`), so it is exact and costs no labelling.

Target (:func:`bev_targets`): for the "now" slot of three hazard groups, the share of each 8 × 8-pixel
cell (``CELL_FRACTION`` of the raster's side) that is occupied, over the raster's front three quarters
and middle two thirds of its width. At the teacher's 96 px at 2.5 px/m with the ego 20 px above the
bottom that is 9 × 8 cells of 3.2 m covering 1.2–30.4 m ahead and ±12.8 m to the side:

* ``vehicle``: the vehicle boxes;
* ``pedestrian``: the pedestrian boxes (the raster draws them ×2, 1.6 m wide at least);
* ``stop``: red lights and un-completed stop signs (value 255 of the light channel; green 80 and
  yellow 170 are not stops).

Head (:class:`BevAuxHead`): a 1 × 1 conv to 32 channels and a linear map from the whole image map to
every cell's logit, because a cell of the BEV is not a fixed patch of a perspective image. The cells are
sparse (on ``AGG10`` 0.23 % of the vehicle cells are occupied, 0.10 % pedestrian, 0.75 % stop; a
vehicle is in the grid in 15 % of the frames), so the logits start at the log-odds of ``PRIOR`` (the
prior initialisation of RetinaNet's focal loss, Lin et al. 2017) rather than at an even 0.5, and the
loss (:func:`bev_aux_loss`, × ``loss.bev_aux``) is the binary cross-entropy with the shares as soft
targets **summed over a map's cells** (a mean over the 72 cells would scale a missed car down to
1/72 of a frame's loss) and averaged over frames and groups. The head is dropped at drive time: only
what it taught the shared backbone reaches the controls.
"""

from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

__all__ = ["BEV_AUX_GROUPS", "CELL_FRACTION", "PRIOR", "bev_grid", "bev_targets", "BevAuxHead", "bev_aux_loss"]

BEV_AUX_GROUPS = ("vehicle", "pedestrian", "stop")
#: a cell's side as a share of the raster's side: 8 px of the teacher's 96
CELL_FRACTION = 1.0 / 12.0
#: the light channel's value of a red light or an un-completed stop sign (green 80, yellow 170)
STOP_VALUE = 255
#: the occupied share the head's logits start at (the training collections: 0.1-0.75 % of the cells)
PRIOR = 0.005


def bev_grid(size_px: int) -> tuple[int, int, int, int, int]:
    """(cell px, rows, cols, first column, last row) of the target grid on a square raster of ``size_px``."""
    cell = max(1, int(round(size_px * CELL_FRACTION)))
    rows = (size_px * 3 // 4) // cell
    c0 = size_px // 6
    cols = (size_px - 2 * c0) // cell
    return cell, rows, cols, c0, rows * cell


def bev_targets(bev: np.ndarray) -> np.ndarray:
    """(3, rows, cols) float32 occupied shares for a teacher raster ``bev`` (C, S, S) uint8 with
    C = 3 + 3 × slots (road, route, lanes, then vehicles, pedestrians and lights per history slot,
    the last slot "now")."""
    bev = np.asarray(bev)
    if bev.ndim != 3 or bev.shape[1] != bev.shape[2] or (bev.shape[0] - 3) % 3 or bev.shape[0] < 6:
        raise ValueError(f"bev: expected a square teacher raster (3 + 3 x slots, S, S), got shape {bev.shape}")
    slots = (bev.shape[0] - 3) // 3
    cell, rows, cols, c0, r1 = bev_grid(bev.shape[1])
    now = (3 + slots - 1, 3 + 2 * slots - 1, 3 + 3 * slots - 1)
    occ = np.stack([bev[now[0]] > 0, bev[now[1]] > 0, bev[now[2]] == STOP_VALUE])[:, :r1, c0 : c0 + cols * cell]
    return occ.reshape(3, rows, cell, cols, cell).mean(axis=(2, 4), dtype=np.float32)


class BevAuxHead(nn.Module):
    """Image map (N, C, h, w) → (N, 3, rows, cols) logits of :func:`bev_targets`' cells."""

    def __init__(self, channels: int, map_cells: int, bev_size_px: int, width: int = 32) -> None:
        super().__init__()
        _, self.rows, self.cols, _, _ = bev_grid(bev_size_px)
        self.reduce = nn.Sequential(nn.Conv2d(channels, width, 1), nn.ReLU(inplace=True))
        self.cells = nn.Linear(width * map_cells, len(BEV_AUX_GROUPS) * self.rows * self.cols)
        nn.init.constant_(self.cells.bias, math.log(PRIOR / (1.0 - PRIOR)))

    def forward(self, fmap: torch.Tensor) -> torch.Tensor:
        x = self.cells(self.reduce(fmap).flatten(1))
        return x.view(fmap.shape[0], len(BEV_AUX_GROUPS), self.rows, self.cols)


def bev_aux_loss(logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """Binary cross-entropy of the cells (N, groups, rows, cols), the occupied shares as soft targets,
    summed over each map's cells and averaged over frames and groups."""
    bce = F.binary_cross_entropy_with_logits(logits.float(), target.float(), reduction="none")
    return bce.sum(dim=(2, 3)).mean()
