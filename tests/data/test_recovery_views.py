"""Recovery views (``view_shift_share``): frames seen from the ego moved sideways and turned, labelled by
the teacher there, on the same drive as the collection without them; the reader's masks and defaults."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from tt_data.collect import collect
from tt_data.combine import combine
from tt_data.dataset import DemoDataset
from tt_data.episode import EpisodeFile
from tt_data.record import futures_from_poses, shift_pose, view_shifts
from tt_data.schema import CollectConfig, frame_fields
from tt_envs.geometry import world_to_ego

TINY = dict(towns=["town01"], camera_width=64, camera_height=32, lidar_channels=8, lidar_horizontal_resolution=64,
            traffic_scale=(0.1, 0.4), episode_frames=12, route_length=(100.0, 200.0), seed=11, frames=20)


@pytest.fixture(scope="module")
def pair(tmp_path_factory) -> tuple[Path, Path]:
    plain, shifted = tmp_path_factory.mktemp("plain"), tmp_path_factory.mktemp("shifted")
    collect(CollectConfig.from_dict(TINY), plain)
    collect(CollectConfig.from_dict({**TINY, "view_shift_share": 0.5}), shifted)
    return plain, shifted


def test_shift_pose_moves_to_the_egos_right_and_back():
    # world: x east, y south, yaw clockwise; the ego's right at yaw 0 (east) is south (+y), at yaw 90° west (-x)
    np.testing.assert_allclose(shift_pose(np.array([10.0, 5.0, 0.0]), np.array([1.0, 0.0])), [10.0, 6.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(shift_pose(np.array([10.0, 5.0, math.pi / 2]), np.array([1.0, 0.1])), [9.0, 5.0, math.pi / 2 + 0.1], atol=1e-12)
    rng = np.random.default_rng(0)
    p = np.column_stack([rng.normal(0, 50, 100), rng.normal(0, 50, 100), rng.uniform(-math.pi, math.pi, 100)])
    s = np.column_stack([rng.uniform(-1, 1, 100), rng.uniform(-0.1, 0.1, 100)])
    back = shift_pose(shift_pose(p, s), s, -1.0)
    np.testing.assert_allclose(back[:, :2], p[:, :2], atol=1e-9)
    np.testing.assert_allclose(np.cos(back[:, 2] - p[:, 2]), 1.0, atol=1e-12)


def test_view_shifts_share_bounds_and_prefix_stability():
    cfg = CollectConfig.from_dict({**TINY, "view_shift_share": 0.5, "view_shift_m": 1.0, "view_shift_deg": 5.0})
    s = view_shifts(cfg, 3, 4000)
    on = s.any(-1)
    assert 0.45 < on.mean() < 0.55
    assert np.abs(s[:, 0]).max() <= 1.0 and np.abs(s[:, 1]).max() <= math.radians(5.0) + 1e-7
    assert np.abs(s[on, 0]).mean() > 0.4  # uniform in ±1 m: mean |x| 0.5
    np.testing.assert_array_equal(view_shifts(cfg, 3, 10), s[:10])
    assert not np.array_equal(view_shifts(cfg, 4, 10), s[:10])


def test_no_shift_keeps_the_plan_and_fields_of_before():
    cfg = CollectConfig.from_dict(TINY)
    assert not {"view_shift_share", "view_shift_m", "view_shift_deg"} & set(cfg.plan_dict())
    assert "view_shift" not in {f.name for f in frame_fields(cfg)}
    on = CollectConfig.from_dict({**TINY, "view_shift_share": 0.5})
    assert on.plan_dict()["view_shift_share"] == 0.5 and "view_shift" in {f.name for f in frame_fields(on)}


def test_shifted_collection_drives_the_same_episodes_and_sees_them_from_the_shifted_pose(pair):
    plain, shifted = pair
    files = sorted(p.name for p in plain.glob("ep_*.h5"))
    assert files == sorted(p.name for p in shifted.glob("ep_*.h5"))
    n_shifted = 0
    for name in files:
        a, b = EpisodeFile(plain / name), EpisodeFile(shifted / name)
        ma, mb = a.meas, b.meas
        assert len(ma) == len(mb)
        np.testing.assert_array_equal(ma["tick"], mb["tick"])
        np.testing.assert_array_equal(ma["control"], mb["control"])  # the same drive
        sh = mb["view_shift"]
        on = sh.any(-1)
        n_shifted += int(on.sum())
        true = shift_pose(mb["pose"], sh, -1.0)
        np.testing.assert_allclose(true[:, :2], ma["pose"][:, :2], atol=1e-9)
        np.testing.assert_allclose(mb["pose"], shift_pose(ma["pose"], sh), atol=1e-9)
        # unshifted frames are the plain collection's, byte for byte; shifted ones are another view
        for f in ("rgb", "bev", "teacher_feature"):
            xa, xb = a.read(f, slice(None)), b.read(f, slice(None))
            np.testing.assert_array_equal(xa[~on], xb[~on])
            assert all(not np.array_equal(xa[i], xb[i]) for i in np.flatnonzero(on))
        for f in ("target_point", "label_alpha", "teacher_value"):
            np.testing.assert_array_equal(ma[f][~on], mb[f][~on])
        assert not np.allclose(ma["target_point"][on], mb["target_point"][on])
        # waypoints: the true path, seen from each frame's own (shifted) pose
        n = len(mb)
        for t in range(n):
            for k in range(4):
                j = t + k + 1
                if j < n:
                    exp = world_to_ego(true[j, :2][None], mb["pose"][t, :2], mb["pose"][t, 2])[0]
                    np.testing.assert_allclose(mb["waypoints"][t, k], exp, atol=1e-4)
        np.testing.assert_array_equal(mb["waypoints"][~on], ma["waypoints"][~on])
    assert n_shifted >= 5


def test_teacher_labels_a_shifted_frame_from_its_own_bev(pair):
    from tt_data import teacher_io

    _, shifted = pair
    tio = teacher_io.load(None)
    ep = EpisodeFile(shifted / "ep_000000.h5")
    m = ep.meas
    rows = np.flatnonzero(m["view_shift"].any(-1) & ~m["emergency_brake"])[:3]
    assert len(rows)
    for t in rows:
        out = tio.outputs(ep.read("bev", int(t)), m["teacher_state"][t])
        np.testing.assert_allclose(out["alpha"], m["label_alpha"][t], rtol=1e-5)
        np.testing.assert_allclose(out["value"], m["teacher_value"][t], rtol=1e-5, atol=1e-6)


def test_future_teacher_labels_are_masked_around_recovery_views(pair):
    plain, shifted = pair
    ds = DemoDataset(shifted, "all", fields=("teacher_feature",))
    on = ds.column("view_shift").any(-1)
    assert on.any() and not on.all()
    for i in range(len(ds)):
        x = ds[i]
        path, t = ds.locate(i)
        m = EpisodeFile(path).meas
        fi = m["future_index"][t]
        exp = (fi >= 0) & (not m["view_shift"][t].any())
        exp[fi >= 0] &= ~m["view_shift"][fi[fi >= 0]].any(-1)
        np.testing.assert_array_equal(x["future_label_valid"].numpy(), exp)
        np.testing.assert_array_equal(x["future_valid"].numpy(), fi >= 0)
    p = DemoDataset(plain, "all", fields=("teacher_feature",))[0]
    assert p["view_shift"].abs().sum() == 0 and bool((p["future_label_valid"] == p["future_valid"]).all())


def test_combine_takes_a_collection_without_recovery_views(pair, tmp_path):
    plain, shifted = pair
    out = tmp_path / "agg"
    doc = combine([shifted, plain], out)
    assert "view_shift" in {f["name"] for f in doc["fields"]}
    ds = DemoDataset(out, "all", fields=("teacher_feature",))
    keys = {frozenset(ds[i].keys()) for i in range(len(ds))}
    assert len(keys) == 1  # one batch layout: the plain source's frames get the default view_shift
    col = ds.column("view_shift")
    assert col.shape == (len(ds), 2) and col[-5:].sum() == 0  # the later source (plain) has none
    doc2 = combine([plain, shifted], tmp_path / "agg2")  # either order
    assert "view_shift" in {f["name"] for f in doc2["fields"]}


def test_futures_from_poses_with_an_origin():
    pose = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    origin = shift_pose(pose, np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 0.0]]))
    wp, fi = futures_from_poses(pose, steps=2, origin=origin)
    np.testing.assert_allclose(wp[0], [[1.0, -1.0], [2.0, -1.0]], atol=1e-6)  # back to the left, 1 m
    np.testing.assert_allclose(wp[1], futures_from_poses(pose, steps=2)[0][1])
