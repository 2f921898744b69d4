"""The frame schema, the episode file format, the LiDAR codec and the pure helpers of the recorder
(no simulation: these run in well under a second)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_data.episode import EpisodeFile, ShardError, decode_lidar, encode_lidar, lidar_tables, sha256_file, write_episode
from tt_data.record import downsample_labels, drop_rules, futures_from_poses
from tt_data.schema import CollectConfig, FieldSpec, frame_fields, meas_dtype, pedestrian_height_px
from tt_envs.config import ConfigError


def test_default_camera_sees_a_pedestrian_20m_ahead_at_4px():
    cfg = CollectConfig()
    assert pedestrian_height_px(cfg.camera_width, cfg.camera_fov) >= 4.0
    # the bound is tight: 332 px is the smallest width that still gives 4 px
    assert pedestrian_height_px(332) >= 4.0 > pedestrian_height_px(330)
    assert cfg.label_hw == (24, 48)


def test_config_refuses_heldout_town_and_bad_values():
    with pytest.raises(ConfigError, match="town05.*allow_heldout"):
        CollectConfig.from_dict({"towns": ["town01", "town05"]})
    assert CollectConfig.from_dict({"towns": ["town05"], "allow_heldout": True}).towns == ["town05"]
    with pytest.raises(ConfigError, match="unknown town 'town99'"):
        CollectConfig.from_dict({"towns": ["town99"]})
    with pytest.raises(ConfigError, match="need at least one town"):
        CollectConfig.from_dict({"towns": []})
    with pytest.raises(ConfigError, match="'nosuch'"):
        CollectConfig.from_dict({"towns": ["gen:3:nosuch"]})
    # generated towns: ranges expand, names become canonical
    assert CollectConfig.from_dict({"towns": "town02,gen:07-9"}).towns == ["town02", "gen:7", "gen:8", "gen:9"]
    with pytest.raises(ConfigError, match="label_stride"):
        CollectConfig.from_dict({"camera_width": 100, "label_stride": 8})
    with pytest.raises(ConfigError, match="unknown key"):
        CollectConfig.from_dict({"framez": 3})


def _tiny_fields() -> list[FieldSpec]:
    cfg = CollectConfig(camera_width=16, camera_height=8, label_stride=4, lidar_channels=2, lidar_horizontal_resolution=8)
    return frame_fields(cfg, (15, 8, 8), {2: (2, 3, 3), 3: (2, 2, 2), 4: (2, 1, 1), 5: (1, 1, 1)})


def _random_episode(rows: int, seed: int = 0):
    fields = _tiny_fields()
    rng = np.random.default_rng(seed)
    meas = np.zeros(rows, meas_dtype(fields))
    for name in meas.dtype.names:
        meas[name] = rng.normal(size=meas[name].shape).astype(meas.dtype[name].base) if meas.dtype[name].base.kind == "f" else 1
    arrays = {}
    for f in fields:
        if f.codec == "blosc":
            dt = np.dtype(f.dtype)
            arrays[f.name] = (rng.integers(0, 255, (rows, *f.shape)).astype(dt) if dt.kind in "ui"
                              else rng.normal(size=(rows, *f.shape)).astype(dt))
    calib = {"front": {"K": np.eye(3)}, "lidar": {"cos_az": np.ones(8)}}
    return fields, meas, arrays, calib


def test_episode_roundtrip_is_bit_identical_and_deterministic(tmp_path):
    fields, meas, arrays, calib = _random_episode(7)
    d1, n1 = write_episode(tmp_path / "a.h5", fields, meas, arrays, calib, {"episode": 3})
    d2, _ = write_episode(tmp_path / "b.h5", fields, meas, arrays, calib, {"episode": 3})
    assert d1 == d2 == sha256_file(tmp_path / "a.h5")  # no timestamps: same frames, same bytes
    assert n1 == (tmp_path / "a.h5").stat().st_size
    ep = EpisodeFile(tmp_path / "a.h5")
    assert ep.rows == 7 and ep.meta == {"episode": 3}
    np.testing.assert_array_equal(ep.meas, meas)
    for name, a in arrays.items():
        for i in (0, 6, 3):
            np.testing.assert_array_equal(ep.read(name, i), a[i])
    np.testing.assert_array_equal(ep.calibration["front"]["K"], np.eye(3))
    assert not list(tmp_path.glob(".*.tmp"))


def test_write_checks_shapes_and_leaves_nothing_on_error(tmp_path):
    fields, meas, arrays, calib = _random_episode(3)
    arrays["rgb"] = arrays["rgb"][:, :, :4]
    with pytest.raises(ValueError, match="'rgb'"):
        write_episode(tmp_path / "a.h5", fields, meas, arrays, calib, {})
    assert list(tmp_path.iterdir()) == []


def test_corrupt_and_truncated_files_name_the_file_frame_and_field(tmp_path):
    fields, meas, arrays, calib = _random_episode(6)
    p = tmp_path / "ep.h5"
    write_episode(p, fields, meas, arrays, calib, {})
    # overwrite the compressed bytes of frame 4 of 'rgb' in place
    import h5py

    with h5py.File(p, "r") as h:
        off = h["rgb"].id.get_chunk_info(4).byte_offset
    raw = bytearray(p.read_bytes())
    raw[off : off + 64] = b"\xff" * 64
    p.write_bytes(bytes(raw))
    ep = EpisodeFile(p)
    ep.read("rgb", 3)
    with pytest.raises(ShardError, match=r"ep\.h5: frame 4: field 'rgb'"):
        ep.read("rgb", 4)
    t = tmp_path / "trunc.h5"
    write_episode(t, fields, meas, arrays, calib, {})
    t.write_bytes(t.read_bytes()[: t.stat().st_size // 2])
    with pytest.raises(ShardError, match="trunc.h5"):
        EpisodeFile(t).read("rgb", 5)


def test_lidar_codec_rebuilds_the_scan():
    from tt_envs.sensors.lidar import Lidar, LidarSpec

    lid = Lidar(LidarSpec(channels=16, horizontal_resolution=256))
    boxes = np.array([[10.0, 0.0, 0.3, 4.5, 2.0, 0.0, 1.5], [-6.0, 5.0, 0.0, 1.0, 1.0, 0.0, 1.8],
                      [0.0, -20.0, 0.0, 30.0, 8.0, 0.0, 15.0]])
    pts, n = lid.scan((0.0, 0.0, 0.0), boxes)
    tab = lidar_tables(lid)
    code = encode_lidar(pts, n, tab)
    assert code.dtype == np.uint16 and code.shape == (16 * 256,)
    back, m = decode_lidar(code, tab)
    assert m == n
    np.testing.assert_allclose(back[:n, :3], pts[:n, :3], rtol=2e-3, atol=2e-3)
    np.testing.assert_allclose(back[:n, 3], pts[:n, 3], rtol=1e-3)
    assert not back[n:].any()
    # ground returns (the most common ray) cost nothing: they code to 0
    assert (code == 0).sum() > 0.3 * len(code)


def test_futures_are_the_later_poses_in_the_frame_ego_frame():
    from tt_envs.geometry import world_to_ego

    rng = np.random.default_rng(1)
    pose = np.column_stack([rng.normal(size=(9, 2)) * 20, rng.uniform(-math.pi, math.pi, 9)])
    wp, fi = futures_from_poses(pose)
    for t in range(9):
        for k in range(4):
            j = t + k + 1
            if j < 9:
                assert fi[t, k] == j
                np.testing.assert_allclose(wp[t, k], world_to_ego(pose[j, :2][None], pose[t, :2], pose[t, 2])[0], atol=1e-4)
            else:
                assert fi[t, k] == -1 and not wp[t, k].any()
    # straight ahead along yaw: waypoints on +x
    line = np.array([[i * 2.0 * math.cos(0.7), i * 2.0 * math.sin(0.7), 0.7] for i in range(6)])
    wp, _ = futures_from_poses(line)
    np.testing.assert_allclose(wp[0], [[2, 0], [4, 0], [6, 0], [8, 0]], atol=1e-5)


def test_drop_rules_on_hand_made_episodes():
    cfg = CollectConfig(drop_before_infraction=10, stuck_keep_s=3.0)  # frames at 0.5 s: keep 6 of the standstill
    keep, c = drop_rules(25, "collision", None, cfg)
    assert keep[:15].all() and not keep[15:].any() and c == {"before_collision": 10, "before_red_light": 0, "stuck": 0}
    keep, c = drop_rules(4, "red_light", None, cfg)
    assert not keep.any() and c["before_red_light"] == 4
    keep, c = drop_rules(40, "stuck", 20, cfg)
    assert keep[:26].all() and not keep[26:].any() and c["stuck"] == 14
    for end in ("completed", "timeout", "max_frames", "deviation"):
        keep, c = drop_rules(30, end, 5, cfg)
        assert keep.all() and sum(c.values()) == 0


def test_label_downsampling_keeps_the_nearest_surface():
    depth = np.full((1, 8, 8), 50.0, np.float32)
    sem = np.zeros((1, 8, 8), np.uint8)
    depth[0, 1, 2], sem[0, 1, 2] = 7.0, 2  # one pedestrian pixel in block (0, 0)
    d, s = downsample_labels(depth, sem, 4)
    assert d.shape == (1, 2, 2) and d.dtype == np.float16
    assert d[0, 0, 0] == 7.0 and s[0, 0, 0] == 2 and (d[0].ravel()[1:] == 50.0).all() and not s[0].ravel()[1:].any()
