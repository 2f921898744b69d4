"""ResNet image backbones (He et al. 2016) with torchvision's layer layout, trained from scratch.

Why our own copy: torchvision's wheels on this project's package index are built against a CUDA
torch and fail to import beside the pinned CPU ``torch==2.13.0`` (``RuntimeError: operator
torchvision::nms does not exist``), and the CPU-compatible pairing (torch 2.14.1 + torchvision
0.29.1) is a 5.5 GB CUDA install. The modules and parameter names here follow
``torchvision.models.resnet`` exactly (``conv1``, ``bn1``, ``layer1`` … ``layer4``, ``downsample.0/1``),
so a torchvision ResNet state dict of the same depth and width loads into :class:`ResNet` with
``norm="batch"``.

Two departures, both options: ``width`` scales every stage (torchvision: 64), so the ``cpu`` preset can
run a ResNet-18 at a quarter of the FLOPs; ``norm="group"`` swaps BatchNorm for GroupNorm, whose
result does not depend on how a batch is split over processes (CPU DDP has no SyncBatchNorm), so a
run on N processes computes the gradients of the same global batch on one.

The network runs channels-last (NHWC; weights converted at construction, input on entry, outputs in
that layout): on one core PyTorch's NCHW max-pool alone took 2 ms of the ThinkTwice encoder's 9, and
oneDNN's convolutions run faster on NHWC; the values are those of NCHW to float rounding (~1e-5).
:class:`~students.common.Conv2d` makes a batch of one take oneDNN too.
"""

from __future__ import annotations

from typing import Literal

import torch
from torch import nn

from students.common import Conv2d

__all__ = ["ResNet", "resnet", "DEPTHS"]

#: blocks per stage of the BasicBlock ResNets
DEPTHS = {18: (2, 2, 2, 2), 34: (3, 4, 6, 3)}
Norm = Literal["batch", "group"]


def norm_layer(kind: Norm, c: int) -> nn.Module:
    if kind == "batch":
        return nn.BatchNorm2d(c)
    if kind == "group":
        return nn.GroupNorm(min(32, max(1, c // 8)), c)
    raise ValueError(f"norm: expected 'batch' or 'group', got {kind!r}")


class BasicBlock(nn.Module):
    expansion = 1

    def __init__(self, cin: int, cout: int, stride: int, norm: Norm) -> None:
        super().__init__()
        self.conv1 = Conv2d(cin, cout, 3, stride, 1, bias=False)
        self.bn1 = norm_layer(norm, cout)
        self.relu = nn.ReLU(inplace=True)
        self.conv2 = Conv2d(cout, cout, 3, 1, 1, bias=False)
        self.bn2 = norm_layer(norm, cout)
        self.downsample = None
        if stride != 1 or cin != cout:
            self.downsample = nn.Sequential(Conv2d(cin, cout, 1, stride, bias=False), norm_layer(norm, cout))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        idt = x if self.downsample is None else self.downsample(x)
        out = self.relu(self.bn1(self.conv1(x)))
        out = self.bn2(self.conv2(out))
        return self.relu(out + idt)


class ResNet(nn.Module):
    """``forward(x)`` → the stride-32 feature map ``(N, 8·width, H/32, W/32)``; ``channels`` is its depth."""

    def __init__(self, depth: int = 34, width: int = 64, norm: Norm = "batch", in_channels: int = 3) -> None:
        super().__init__()
        if depth not in DEPTHS:
            raise ValueError(f"depth: expected one of {sorted(DEPTHS)}, got {depth}")
        if width < 8:
            raise ValueError(f"width: need >= 8, got {width}")
        self.conv1 = Conv2d(in_channels, width, 7, 2, 3, bias=False)
        self.bn1 = norm_layer(norm, width)
        self.relu = nn.ReLU(inplace=True)
        self.maxpool = nn.MaxPool2d(3, 2, 1)
        c = width
        for i, n in enumerate(DEPTHS[depth]):
            cout = width * 2**i
            blocks = [BasicBlock(c, cout, 1 if i == 0 else 2, norm)] + [BasicBlock(cout, cout, 1, norm) for _ in range(n - 1)]
            setattr(self, f"layer{i + 1}", nn.Sequential(*blocks))
            c = cout
        self.channels = c
        for m in self.modules():  # torchvision's initialisation
            if isinstance(m, nn.Conv2d):
                nn.init.kaiming_normal_(m.weight, mode="fan_out", nonlinearity="relu")
            elif isinstance(m, (nn.BatchNorm2d, nn.GroupNorm)):
                nn.init.ones_(m.weight)
                nn.init.zeros_(m.bias)
        self.to(memory_format=torch.channels_last)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.stages(x)[-1]

    def stages(self, x: torch.Tensor) -> list[torch.Tensor]:
        """The outputs of the 4 stages, strides 4, 8, 16, 32 (channels width · 1, 2, 4, 8): an FPN's inputs,
        in the channels-last memory format (see the module doc)."""
        x = x.contiguous(memory_format=torch.channels_last)
        x = self.maxpool(self.relu(self.bn1(self.conv1(x))))
        out = []
        for layer in (self.layer1, self.layer2, self.layer3, self.layer4):
            x = layer(x)
            out.append(x)
        return out


def resnet(depth: int, width: int = 64, norm: Norm = "batch") -> ResNet:
    return ResNet(depth, width, norm)
