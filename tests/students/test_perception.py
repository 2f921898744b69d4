"""``perception``: backbone pretraining on the exact semantic / depth labels, and TCP starting from it."""

from __future__ import annotations

import pytest
import torch

from students.registry import config_for

IMG = {"source_hw": [64, 128], "crop": [0, 0, 64, 128]}
TINY = {"model": {"backbone_depth": 18, "backbone_width": 8, "norm": "group", "decoder_channels": 16, "image": IMG},
        "train": {"batch_size": 8, "epochs": 1, "num_workers": 0, "torch_threads": 1, "max_train_batches": 2, "val_fraction": 0.2,
                  "log_every_steps": 1}}


def test_labels_are_the_front_cameras_on_the_crops_grid_and_the_loss_learns_them(demo):
    """Labels are the stored front-camera blocks under the crop; 120 steps on 16 frames cut the loss 3x."""
    from students.perception import Perception, PerceptionFrames, perception_loss
    from tt_data.dataset import DemoDataset

    cfg = config_for("perception", "cpu", TINY)
    ds = PerceptionFrames(demo, "all", cfg.model.image)
    raw = DemoDataset(demo, "all", fields=("semantic", "depth"))
    item = ds[3]
    assert item["image"].shape == (3, 64, 128) and item["semantic"].shape == (8, 16)
    assert torch.equal(item["semantic"], raw[3]["semantic"][0].long())
    batch = torch.utils.data.default_collate([ds[i] for i in range(16)])
    torch.manual_seed(0)
    net = Perception(cfg.model)
    opt = torch.optim.Adam(net.parameters(), lr=3e-3)
    first = None
    for _ in range(120):
        total, parts = perception_loss(net(batch["image"]), batch, cfg.loss)
        first = first or (float(total.detach()), parts["semantic_acc"])
        opt.zero_grad()
        total.backward()
        opt.step()
    assert float(total.detach()) < first[0] / 3 and parts["semantic_acc"] > max(first[1], 0.8)


def test_tcp_starts_from_a_pretrained_backbone(demo, tmp_path):
    from students.train import train

    train("perception", config_for("perception", "cpu", TINY), demo, tmp_path / "p", log=lambda m: None)
    pre = torch.load(tmp_path / "p" / "last.pt", weights_only=True)["state_dict"]
    tcp = {"model": {"backbone_depth": 18, "backbone_width": 8, "norm": "group", "image_embed": 32, "measurement_hidden": 16,
                     "dropout": 0.0, "image": IMG},
           "train": {**TINY["train"], "epochs": 1, "lr": 1e-30, "weight_decay": 0.0, "restart_repeat": 1,
                     "backbone_from": str(tmp_path / "p" / "last.pt")}}
    train("tcp", config_for("tcp", "cpu", tcp), demo, tmp_path / "t", log=lambda m: None)
    sd = torch.load(tmp_path / "t" / "last.pt", weights_only=True)["state_dict"]
    keys = [k for k in pre if k.startswith("backbone.")]
    assert keys and all(torch.allclose(sd[k], pre[k], rtol=0.0, atol=1e-20) for k in keys)  # an lr of 1e-30 moves only zeros
    wider = {**tcp, "model": {**tcp["model"], "backbone_width": 16}}
    with pytest.raises(ValueError, match="backbone differs from this model's at 'conv1.weight'"):
        train("tcp", config_for("tcp", "cpu", wider), demo, tmp_path / "w", log=lambda m: None)
