"""teacher.dagger.store: weighted sampling, the file round trip, generic fields."""

from __future__ import annotations

import numpy as np
import pytest

from teacher.dagger.store import Field, FrameStore


def _frames(n: int):
    bev = np.zeros((n, 15, 4, 4), np.uint8)
    bev[:, 0, 0, 0] = np.arange(n)
    return bev, np.zeros((n, 6), np.float32), np.zeros((n, 2), np.float32)


def test_frame_store_weights_sampling_and_round_trip(tmp_path):
    fs = FrameStore((15, 4, 4))
    bev, st, lab = _frames(10)
    fs.add(bev, [1.0] * 9 + [9.0], states=st, labels=lab, returns=np.arange(10.0), by_expert=[True] * 10)
    draws = fs.sampler(np.random.default_rng(0))(20000)
    share = np.mean(draws == 9)
    assert share == pytest.approx(9 / 18, abs=0.02)  # weight 9 among nine of weight 1
    assert draws.min() >= 0 and draws.max() <= 9
    with pytest.raises(ValueError, match="weights"):
        fs.add(bev[:2], [1.0], states=st[:2], labels=lab[:2], returns=[0.0, 0.0], by_expert=[False] * 2)
    with pytest.raises(ValueError, match="fields"):
        fs.add(bev[:2], states=st[:2], labels=lab[:2], returns=[0.0, 0.0])
    fs.save(tmp_path / "d.npz")
    back = FrameStore.load(tmp_path / "d.npz")
    assert back.weights == fs.weights and len(back) == 10
    b, f = back.batch(np.array([9, 3]))
    assert b[:, 0, 0, 0].tolist() == [9, 3] and f["returns"].tolist() == [9.0, 3.0] and f["returns"].dtype == np.float32
    assert f["by_expert"].tolist() == [True, True] and f["states"].shape == (2, 6)
    # the file keeps the names of the teacher's aggregates (data_k.npz of existing runs load)
    assert set(np.load(tmp_path / "d.npz").files) == {"blob", "lens", "bev_shape", "weights", "states", "labels",
                                                       "returns", "by_expert"}
    # files written before the weights existed load with weight 1
    z = dict(np.load(tmp_path / "d.npz"))
    z.pop("weights")
    np.savez(tmp_path / "old.npz", **z)
    assert FrameStore.load(tmp_path / "old.npz").weights == [1.0] * 10
    fs.trim(4)
    assert len(fs) == 4 and fs.batch(np.arange(4))[0][:, 0, 0, 0].tolist() == [6, 7, 8, 9] and fs.weights[-1] == 9.0


def test_a_student_declares_its_own_fields(tmp_path):
    fields = {"waypoints": Field((4, 2)), "map3": Field((8, 3, 3), "float16")}
    fs = FrameStore((3, 2, 2), fields)
    fs.add(np.ones((2, 3, 2, 2), np.uint8), waypoints=np.arange(16).reshape(2, 4, 2), map3=np.ones((2, 8, 3, 3)))
    fs.save(tmp_path / "s.npz")
    back = FrameStore.load(tmp_path / "s.npz", fields)
    img, f = back.batch(np.array([1]))
    assert img.shape == (1, 3, 2, 2) and f["waypoints"][0, 3].tolist() == [14.0, 15.0] and f["map3"].dtype == np.float16
    with pytest.raises(ValueError, match="no field 'states'"):
        FrameStore.load(tmp_path / "s.npz")  # the teacher's fields are not there
