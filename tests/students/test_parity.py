"""Drive-time inputs equal training inputs: a recorded frame's raw sensor data, run through the TCP
agent's own preprocessing while the collection records it, gives the network what the dataset loader
gives it for that frame (image, speed, target point, command). A mismatch here looks exactly like a
student that cannot drive. The collection's cameras have released TCP's 100° field of view, not the
default 150°, so the agent must declare its camera from the checkpoint's ``model.image``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from tt_data.driver import RoachEBAgent

HERE = Path(__file__).resolve()


class ParityDriver(RoachEBAgent):
    """``roach_eb`` that also hands every tick's sensor readings to a TCP agent's ``observe`` and saves
    its result on the collection's saved ticks (``OUT/<world episode>_<tick>.npz``)."""

    name = "parity_driver"

    def setup(self, config) -> None:
        from students.tcp.agent import TCPAgent

        config = dict(config)
        self.out = Path(config.pop("out"))
        self.every = int(config.pop("frame_every"))
        self.student = TCPAgent({"checkpoint": config.pop("student_checkpoint")})
        super().setup(config)

    def sensors(self) -> list[dict]:
        return self.student.sensors()  # roach_eb's speedometer is among them

    def run_step(self, input_data, timestamp):
        obs = self.student.observe(input_data)  # every tick, as the agent's route planners advance at drive time
        if self.world.frame % self.every == 0:
            np.savez(self.out / f"{self.world.episode}_{self.world.frame}.npz", **obs)
        input_data = {**input_data, "SPEED": input_data["speed"]}
        return super().run_step(input_data, timestamp)

    def set_global_plan(self, gps_plan: list, world_plan: list) -> None:
        super().set_global_plan(gps_plan, world_plan)
        self.student.set_global_plan(gps_plan, world_plan)


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    from students.checkpoint import save_model
    from students.registry import config_for
    from students.tcp.model import TCP
    from tt_data.collect import collect
    from tt_data.schema import CollectConfig

    root = tmp_path_factory.mktemp("parity")
    cfg = config_for("tcp", "cpu", {"model": {"backbone_width": 8, "image_embed": 32, "measurement_hidden": 16,
                                              "image": {"source_hw": [64, 128], "crop": [0, 0, 64, 128], "fov": 100.0}}})
    ckpt = save_model(root / "tcp.pt", "tcp", cfg, TCP(cfg.model))
    obs_dir = root / "obs"
    obs_dir.mkdir()
    data = root / "data"
    collect(CollectConfig.from_dict(dict(
        towns=["town01"], camera_width=128, camera_height=64, camera_fov=100.0, lidar_channels=8, lidar_horizontal_resolution=64,
        traffic_scale=(0.1, 0.4), episode_frames=16, route_length=(150.0, 300.0), seed=5, frames=20,
        weathers=["Clear"], daylights=["Noon"], driver=f"{HERE}:ParityDriver",
        driver_config={"out": str(obs_dir), "frame_every": 5, "student_checkpoint": str(ckpt)})), data)
    return data, obs_dir, cfg


def test_tcp_agent_inputs_equal_the_loaders_for_every_recorded_frame(recorded):
    from students.data import TCPFrames

    data, obs_dir, cfg = recorded
    ds = TCPFrames(data, "all", cfg.model.image)
    assert len(ds) >= 20
    first = min(int(p.name.split("_")[0]) for p in obs_dir.glob("*.npz"))  # the world's count of the plan's episode 0
    checked = 0
    for i in range(len(ds)):
        ep, row = ds.base.locate(i)
        e = next(x for x in ds.base.episodes if x.path == ep)
        tick = int(e.meas[row]["tick"])
        if e.meta["episode"] != 0:
            continue  # the driver's files are keyed by tick: one episode is enough
        drive = np.load(obs_dir / f"{first}_{tick}.npz")
        item = ds[i]
        d = np.abs(drive["image"].astype(int) - item["image"].numpy().astype(int))
        assert np.array_equal(drive["image"], item["image"].numpy()), f"image of tick {tick}: {(d > 0).mean():.2%} of values differ"
        assert float(drive["speed"]) == pytest.approx(float(item["speed"]), abs=1e-5)
        np.testing.assert_allclose(drive["target_point"], item["target_point"].numpy(), atol=1e-3, err_msg=f"target point, tick {tick}")
        assert int(drive["command"]) == int(item["command"]), f"command of tick {tick}"
        checked += 1
    assert checked >= 10
    with pytest.raises(ValueError, match="model.image.fov: 150 but .* 100 deg field of view"):
        TCPFrames(data, "all", cfg.model.image.replace(fov=150.0))  # the default camera: refused, named
