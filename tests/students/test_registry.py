"""The student interface: a third student is one ``register`` call, and trains, checkpoints and loads
through the same loop as TCP and ThinkTwice with no edit to ``students.train``."""

from __future__ import annotations

import pytest
import torch
from pydantic import Field
from torch import nn

from students.checkpoint import load_model
from students.config import ConfigModel, TCPLossConfig, TrainConfig
from students.registry import STUDENTS, StudentSpec, config_for, register, student
from tt_agents.registry import agent_class


class SpeedOnlyModel(ConfigModel):
    hidden: int = Field(8, ge=1)


class SpeedOnlyConfig(ConfigModel):
    model: SpeedOnlyModel = Field(default_factory=SpeedOnlyModel)
    loss: TCPLossConfig = Field(default_factory=TCPLossConfig)
    train: TrainConfig = Field(default_factory=lambda: TrainConfig(epochs=1, batch_size=4, num_workers=0, torch_threads=1,
                                                                  max_train_batches=2, val_fraction=0.2))


class SpeedOnly(nn.Module):
    """Waypoints from the speed alone: the smallest student there is."""

    def __init__(self, cfg: SpeedOnlyModel) -> None:
        super().__init__()
        self.net = nn.Sequential(nn.Linear(1, cfg.hidden), nn.ReLU(), nn.Linear(cfg.hidden, 8))

    def forward(self, speed: torch.Tensor) -> dict[str, torch.Tensor]:
        return {"waypoints": self.net(speed.float()[:, None]).view(-1, 4, 2)}


def forward(net, batch):
    return net(batch["speed"])


def loss(pred, batch, w):
    total = (pred["waypoints"] - batch["waypoints"].float()).abs().mean() * w.waypoint
    return total, {"waypoint": float(total.detach())}


def frames(cfg, data):
    from students.config import ImageConfig
    from students.data import TCPFrames

    img = ImageConfig(source_hw=(64, 128), crop=(0, 0, 64, 128))
    kw = {"val_fraction": cfg.train.val_fraction, "split_seed": cfg.train.split_seed}
    return TCPFrames(data, "train", img, **kw), TCPFrames(data, "val", img, **kw), {}


@pytest.fixture
def third():
    spec = register(StudentSpec("speed_only", SpeedOnlyConfig, {"cpu": {}}, model=f"{__name__}:SpeedOnly",
                                frames=f"{__name__}:frames", loss=f"{__name__}:loss", forward=f"{__name__}:forward"))
    yield spec
    STUDENTS.pop("speed_only")


def test_a_third_student_trains_and_loads_through_the_shared_loop(demo, tmp_path, third):
    from students.train import train

    row = train("speed_only", config_for("speed_only"), demo, tmp_path / "run", log=lambda m: None)
    assert row["epoch"] == 1 and row["val_waypoint"] > 0
    name, cfg, net, meta = load_model(tmp_path / "run" / "last.pt", expect="speed_only")
    assert name == "speed_only" and isinstance(net, SpeedOnly) and meta["step"] == 2
    with pytest.raises(ValueError, match="exists already"):
        register(third)


def test_the_registry_names_every_students_agent_and_refuses_unknown_names():
    drivers = {name: spec for name, spec in STUDENTS.items() if spec.agent is not None}
    assert set(drivers) == {"tcp", "thinktwice"} and STUDENTS["perception"].agent is None  # pretraining does not drive
    for name, spec in drivers.items():
        assert agent_class(spec.agent).name == name
    with pytest.raises(ValueError, match="unknown 'nope'; known: tcp, thinktwice, perception"):
        student("nope")
    with pytest.raises(ValueError, match="preset: 'huge'"):
        config_for("tcp", "huge")
