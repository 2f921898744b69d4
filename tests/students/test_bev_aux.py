"""The auxiliary BEV head (students.bev_aux): its targets, its loss term, and init_from across the switch."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch
from torch.nn import functional as F

from students.bev_aux import PRIOR, bev_grid, bev_targets
from students.registry import config_for

TINY = {"model": {"backbone_depth": 18, "backbone_width": 8, "norm": "group", "image_embed": 32, "measurement_hidden": 16,
                  "dropout": 0.0, "image": {"source_hw": [64, 128], "crop": [0, 0, 64, 128]}},
        "train": {"batch_size": 8, "epochs": 1, "num_workers": 0, "torch_threads": 1, "log_every_steps": 1,
                  "checkpoint_every_steps": 2, "lr": 1e-3, "max_train_batches": 2, "val_fraction": 0.2, "max_val_batches": 1}}


def tiny_cfg(bev_aux: bool, **train):
    return config_for("tcp", "cpu", {"model": {**TINY["model"], "bev_aux": bev_aux}, "train": {**TINY["train"], **train}})


def test_targets_are_the_occupied_share_of_each_cell_of_the_now_slot():
    """On the teacher's 96 px raster (4 history slots): 8 px cells, 9 rows (the front 72 px), 8 columns
    from column 16; only the last slot of each group counts, and of the lights only 255 (red / stop)."""
    assert bev_grid(96) == (8, 9, 8, 16, 72)
    bev = np.zeros((15, 96, 96), np.uint8)
    bev[6, 8:16, 40:48] = 255          # a vehicle now: cell (1, 3) full
    bev[6, 0:4, 16:24] = 255           # half of cell (0, 0)
    bev[3, 40:48, 40:48] = 255         # the oldest vehicle slot: ignored
    bev[10, 64:72, 72:80] = 255        # a pedestrian now: cell (8, 7)
    bev[10, 80:88, 40:48] = 255        # behind the grid (row 80 > 72): ignored
    bev[14, 16:24, 48:56] = 255        # a red stop line: cell (2, 4)
    bev[14, 24:32, 48:56] = 80         # a green one: not a stop
    t = bev_targets(bev)
    want = np.zeros((3, 9, 8), np.float32)
    want[0, 1, 3], want[0, 0, 0], want[1, 8, 7], want[2, 2, 4] = 1.0, 0.5, 1.0, 1.0
    assert t.dtype == np.float32 and np.array_equal(t, want)
    with pytest.raises(ValueError, match="bev: expected a square teacher raster"):
        bev_targets(np.zeros((14, 96, 96), np.uint8))


def test_the_loss_term_is_the_cells_bce_on_the_stored_bev(demo):
    from students.data import tcp_frames
    from students.tcp.loss import tcp_loss
    from students.tcp.model import TCP

    cfg = tiny_cfg(True)
    tr, _, _ = tcp_frames(cfg, demo)
    x = tr[0]
    assert torch.equal(x["bev_target"], torch.from_numpy(bev_targets(tr.base[0]["bev"].numpy())))
    batch = torch.utils.data.default_collate([tr[i] for i in range(4)])
    assert batch["bev_target"].sum() > 0  # the tiny collection has vehicles, pedestrians or stops ahead
    torch.manual_seed(0)
    net = TCP(cfg.model)
    pred = net(batch["image"], batch["speed"], batch["target_point"], batch["command"])
    assert pred["bev"].shape == (4, 3, 9, 8)
    total, terms = tcp_loss(pred, batch, cfg.loss)
    # summed over each map's 72 cells, averaged over the 4 frames and 3 groups
    want = F.binary_cross_entropy_with_logits(pred["bev"], batch["bev_target"], reduction="sum").item() / 12
    # the head starts at the prior: an empty map costs 72 x -log(1 - PRIOR) nats
    empty = F.binary_cross_entropy_with_logits(net.bev_head.cells.bias.view(1, 3, 9, 8), torch.zeros(1, 3, 9, 8), reduction="sum")
    assert empty.item() / 3 == pytest.approx(-72 * np.log(1 - PRIOR), rel=1e-5)
    assert terms["bev_aux"] == pytest.approx(want, rel=1e-6)
    _, off = tcp_loss(pred, batch, cfg.loss.replace(bev_aux=0.0))
    assert off["bev_aux"] == 0.0 and float(total) == pytest.approx(sum(terms.values()), rel=1e-5)
    plain = TCP(tiny_cfg(False).model)
    assert "bev" not in plain(batch["image"], batch["speed"], batch["target_point"], batch["command"])


def test_init_from_crosses_the_switch_with_every_shared_layer_loaded(demo, tmp_path):
    from students.train import train

    train("tcp", tiny_cfg(False), demo, tmp_path / "a", log=lambda m: None)
    start = tmp_path / "a" / "last.pt"
    said: list[str] = []
    # a learning rate too small to move a float32 weight: the shared layers end where they started
    train("tcp", tiny_cfg(True, lr=1e-30, weight_decay=0.0, init_from=str(start)), demo, tmp_path / "b", log=said.append)
    a, b = (torch.load(tmp_path / r / "last.pt", weights_only=True)["state_dict"] for r in "ab")
    shared = [k for k in a if "running_" not in k and "num_batches" not in k]
    same = lambda x, y: torch.allclose(x.float(), y.float(), rtol=0.0, atol=1e-20)  # noqa: E731 (a zero moves by 1e-30)
    assert all(same(a[k], b[k]) for k in shared)
    assert {k for k in b if k not in a} == {k for k in b if k.startswith("bev_head.")} != set()
    assert any("bev_head" in m and "start fresh" in m for m in said)
    rows = (tmp_path / "b" / "train_log.csv").read_text().splitlines()
    assert "bev_aux" in rows[0].split(",")
    # and back: an aux checkpoint into a plain model drops the head
    train("tcp", tiny_cfg(False, lr=1e-30, weight_decay=0.0, init_from=str(tmp_path / "b" / "last.pt")), demo, tmp_path / "c",
          log=lambda m: None)
    c = torch.load(tmp_path / "c" / "last.pt", weights_only=True)["state_dict"]
    assert set(c) == set(a) and all(same(a[k], c[k]) for k in shared)
    assert json.loads((tmp_path / "b" / "config.json").read_text())["config"]["model"]["bev_aux"] is True
