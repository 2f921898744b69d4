"""BEV geometry of the ThinkTwice student (students.thinktwice.geometry): numbers, not shapes.

The calibration checks run twice: on the calibration the collection code builds
(:func:`tt_data.record.calibration_of`) and on a real episode that the tests collect with the default
sensors (12 frames of town01).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
import torch

torch.set_num_threads(1)

from students.thinktwice.geometry import (
    BEVGrid,
    PillarEncoder,
    align_previous,
    depth_bin_edges,
    depth_bins,
    depth_target,
    ego_to_world,
    frustum,
    lift_splat,
    project,
    splat_index,
    world_to_ego,
)
from tt_data.schema import CAMERAS, CollectConfig
from tt_envs import geometry as G

IMAGE_HW = (192, 384)
LABEL_HW = (24, 48)


# --------------------------------------------------------------------------------------------------
# calibrations
# --------------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def code_calibration() -> dict:
    """The calibration the collection writes, built by its own function on the default rig (no world:
    :func:`calibration_of` reads only ``suite.config.cameras`` and ``suite.lidar``)."""
    from tt_data.record import calibration_of
    from tt_envs.sensors.camera import default_rig
    from tt_envs.sensors.lidar import Lidar, LidarSpec

    c = CollectConfig()
    rig = {s.id: s for s in default_rig(c.camera_width, c.camera_height, c.camera_fov)}  # as tt_data.record._Runtime
    lidar = Lidar(LidarSpec(channels=c.lidar_channels, horizontal_resolution=c.lidar_horizontal_resolution))
    suite = SimpleNamespace(config=SimpleNamespace(cameras=tuple(rig[k] for k in CAMERAS)), lidar=lidar)
    return calibration_of(suite)


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    """A real episode at the default sensors (cameras 384 x 192, 32-channel LiDAR), collected here."""
    from tt_data.collect import collect
    from tt_data.dataset import DemoDataset

    out = tmp_path_factory.mktemp("geometry_demo")
    collect(CollectConfig.from_dict(dict(towns=["town01"], traffic_scale=(0.1, 0.3), episode_frames=12, frames=12,
                                         route_length=(150.0, 300.0), seed=11)), out)
    return DemoDataset(out, "all", fields=("lidar",), history=True)


def _ego2img(cal: dict) -> torch.Tensor:
    return torch.stack([torch.from_numpy(np.asarray(cal[c]["ego2img"], np.float64)) for c in CAMERAS])


# --------------------------------------------------------------------------------------------------
# (g) the grid
# --------------------------------------------------------------------------------------------------
def test_grid_cell_00_is_far_front_left_and_centres_round_trip():
    g = BEVGrid()
    assert (g.rows, g.cols) == (21, 21) and g.cell_x == pytest.approx(38.4 / 21) and g.cell_y == pytest.approx(38.4 / 21)
    r, c, ins = g.cell_of(torch.tensor([[30.3, -19.1], [-7.9, 19.1], [31.0, 0.0], [-8.0, 0.0], [0.0, 19.2], [float("nan"), 0.0]]))
    assert r.tolist()[:2] == [0, 20] and c.tolist()[:2] == [0, 20]
    assert ins.tolist() == [True, True, False, False, False, False]
    cen = g.centres(torch.float64)
    assert cen[0, 0].tolist() == pytest.approx([30.4 - g.cell_x / 2, -19.2 + g.cell_y / 2])
    assert cen[20, 20].tolist() == pytest.approx([-8.0 + g.cell_x / 2, 19.2 - g.cell_y / 2])
    r, c, ins = g.cell_of(cen)
    assert ins.all() and torch.equal(r, torch.arange(21)[:, None].expand(21, 21)) and torch.equal(c, torch.arange(21)[None].expand(21, 21))
    # normalise: sampling a map at the normalised centres gives back the map (orientation and half-pixel)
    m = torch.arange(21 * 21, dtype=torch.float64).reshape(1, 1, 21, 21)
    s = torch.nn.functional.grid_sample(m, g.normalise(cen)[None], align_corners=False)
    assert torch.allclose(s, m)
    assert g.normalise(torch.tensor([[30.4, -19.2], [-8.0, 19.2]])).tolist() == [[-1.0, -1.0], [1.0, 1.0]]


def test_from_conv_stack_centres_are_the_teachers_receptive_fields():
    """The grid of the teacher's map 2: each cell centre is the centre of that cell's receptive field on the
    teacher's own BEV raster (gradient centroid of a ones-kernel copy of its conv stack)."""
    from teacher.bev import TeacherBevSpec
    from teacher.policy import default_convs
    from tt_envs.sensors.bev import BevRenderer, StaticLayers

    bc = TeacherBevSpec().bev_config()
    convs = default_convs(bc.size_px)[:3]
    g = BEVGrid.from_conv_stack(bc.size_px, bc.pixels_per_meter, bc.ego_from_bottom_px, convs)
    assert g.shape == (21, 21) and g.cell_x == pytest.approx(1.6)
    x = torch.zeros(1, 1, bc.size_px, bc.size_px, dtype=torch.float64, requires_grad=True)
    y = x
    for _, k, s in convs:
        y = torch.nn.functional.conv2d(y, torch.ones(1, 1, k, k, dtype=torch.float64), stride=s)
    cen = g.centres(torch.float64).numpy()
    blank = StaticLayers(np.zeros((1, 1), np.uint8), np.zeros((1, 1), np.uint8), bc.pixels_per_meter, (0.0, 0.0))
    uv = BevRenderer(bc, blank).world_to_bev(cen.reshape(-1, 2), (0.0, 0.0), 0.0).reshape(21, 21, 2)
    ii, jj = torch.meshgrid(torch.arange(bc.size_px, dtype=torch.float64), torch.arange(bc.size_px, dtype=torch.float64), indexing="ij")
    for m, n in [(0, 0), (0, 20), (20, 3), (10, 10)]:
        (gr,) = torch.autograd.grad(y[0, 0, m, n], x, retain_graph=True)
        w = gr[0, 0] / gr.sum()
        assert float((w * jj).sum()) == pytest.approx(uv[m, n, 0], abs=1e-9)  # u = column
        assert float((w * ii).sum()) == pytest.approx(uv[m, n, 1], abs=1e-9)  # v = row


# --------------------------------------------------------------------------------------------------
# frames
# --------------------------------------------------------------------------------------------------
def test_ego_world_helpers_match_tt_envs_geometry():
    gen = torch.Generator().manual_seed(0)
    xy = torch.randn(5, 7, 2, generator=gen, dtype=torch.float64) * 20
    pose = torch.cat([torch.randn(5, 1, 2, generator=gen, dtype=torch.float64) * 300,
                      torch.rand(5, 1, 1, generator=gen, dtype=torch.float64) * 7 - 3.5], -1)
    w = ego_to_world(xy, pose)
    np.testing.assert_allclose(w.numpy(), G.ego_to_world(xy.numpy(), pose[..., :2].numpy(), pose[..., 2].numpy()), atol=1e-9)
    np.testing.assert_allclose(world_to_ego(w, pose).numpy(), xy.numpy(), atol=1e-9)
    # 1 m forward at yaw 90° (clockwise from east) is 1 m south (+y); 1 m right is west (-x)
    p = torch.tensor([10.0, 20.0, math.pi / 2], dtype=torch.float64)
    assert ego_to_world(torch.tensor([[1.0, 0.0], [0.0, 1.0]], dtype=torch.float64), p).tolist() == [
        pytest.approx([10.0, 21.0]), pytest.approx([9.0, 20.0])]


# --------------------------------------------------------------------------------------------------
# (a) splat / lift
# --------------------------------------------------------------------------------------------------
def _splat_loop(feat: torch.Tensor, pts: torch.Tensor, g: BEVGrid, z_range) -> torch.Tensor:
    n, f = feat.shape[0], feat.shape[-1]
    out = torch.zeros(n, f, g.rows, g.cols, dtype=feat.dtype)
    fl = feat.reshape(n, -1, f)
    pl = pts.reshape(1, -1, 3).expand(n, -1, -1)  # one rig shared by the batch
    for b in range(n):
        for k in range(fl.shape[1]):
            x, y, z = (float(v) for v in pl[b, k])
            i = math.floor((g.x_max - x) / ((g.x_max - g.x_min) / g.rows))
            j = math.floor((y - g.y_min) / ((g.y_max - g.y_min) / g.cols))
            if 0 <= i < g.rows and 0 <= j < g.cols and z_range[0] <= z < z_range[1]:
                out[b, :, i, j] += fl[b, k]
    return out


def test_lift_splat_equals_a_python_loop_over_the_lifted_points():
    """Against the brute force: lift every (camera, depth bin, pixel) to ``softmax(depth) · context``
    and add it to its cell in a Python loop over all points (kept or not)."""
    gen = torch.Generator().manual_seed(1)
    g = BEVGrid(rows=4, cols=5)
    ctx = torch.randn(2, 2, 4, 2, 3, generator=gen, dtype=torch.float64)  # (N, C, F, h, w)
    logits = torch.randn(2, 2, 3, 2, 3, generator=gen, dtype=torch.float64)  # (N, C, D, h, w)
    lo, hi = torch.tensor([-12.0, -23.0, -3.0], dtype=torch.float64), torch.tensor([34.0, 23.0, 5.0], dtype=torch.float64)
    pts = lo + (hi - lo) * torch.rand(2, 3, 2, 3, 3, generator=gen, dtype=torch.float64)  # (C, D, h, w, 3)
    lifted = logits.softmax(2).unsqueeze(-1) * ctx.permute(0, 1, 3, 4, 2).unsqueeze(2)  # (N, C, D, h, w, F)
    ref = _splat_loop(lifted, pts, g, (-2.0, 4.0))
    idx = splat_index(pts, g, (-2.0, 4.0))
    out = lift_splat(ctx, logits, idx, g)
    assert out.shape == (2, 4, 4, 5)
    assert 0 < idx.point.numel() < pts[..., 0].numel()  # some points kept, some dropped
    assert ref.abs().sum() > 0 and torch.allclose(out, ref, atol=1e-12)
    # one depth bin (probability 1) and unit features: every kept pixel counted once per cell
    one = torch.zeros(2, 2, 1, 2, 3, dtype=torch.float64)
    cnt = lift_splat(torch.ones(2, 2, 1, 2, 3, dtype=torch.float64), one, splat_index(pts[:, :1], g), g)
    assert torch.allclose(cnt, _splat_loop(torch.ones(2, 2, 1, 2, 3, 1, dtype=torch.float64), pts[:, :1], g, (-2.0, 4.0)))
    # gradients reach both inputs, and only through kept points
    c, l = ctx.clone().requires_grad_(), logits.clone().requires_grad_()
    lift_splat(c, l, idx, g).sum().backward()
    assert c.grad.abs().sum() > 0 and l.grad.abs().sum() > 0
    with pytest.raises(ValueError, match="lift_splat"):
        lift_splat(ctx, logits[..., :2], idx, g)
    with pytest.raises(ValueError, match="splat_index"):
        splat_index(pts[0], g)


# --------------------------------------------------------------------------------------------------
# (b) ego-motion alignment
# --------------------------------------------------------------------------------------------------
def test_align_previous_puts_a_static_object_on_its_current_cell():
    g = BEVGrid()
    cen = g.centres(torch.float64).numpy()
    # sample 0 drives 3 m and turns 10° right, sample 1 3 m and 10° left, far apart in the world
    pose_prev = np.array([[100.0, 50.0, 0.3], [-40.0, 200.0, -2.0]])
    turn = np.radians([10.0, -10.0])
    pose_now = np.stack([pose_prev[:, 0] + 3 * np.cos(pose_prev[:, 2]), pose_prev[:, 1] + 3 * np.sin(pose_prev[:, 2]),
                         pose_prev[:, 2] + turn], -1)
    prev_cells = [(3, 10), (9, 6)]
    bev = torch.zeros(2, 3, 21, 21, dtype=torch.float64)
    want = []
    for b, (i, j) in enumerate(prev_cells):
        bev[b, b, i, j] = 1.0  # channel b: the object drawn on its previous-frame cell
        world = G.ego_to_world(cen[i, j], pose_prev[b, :2], pose_prev[b, 2])
        now = G.world_to_ego(world, pose_now[b, :2], pose_now[b, 2])  # the reference conversion (numpy)
        r, c, ins = g.cell_of(torch.from_numpy(now))
        off = (now - cen[int(r), int(c)]) / np.array([g.cell_x, g.cell_y])
        assert bool(ins) and np.abs(off).max() < 0.35, "test setup: the object must sit well inside a current cell"
        want.append((int(r), int(c)))
    assert want[0] != prev_cells[0] and want[1] != prev_cells[1]
    out = align_previous(bev, torch.from_numpy(pose_prev), torch.from_numpy(pose_now), g)
    for b, (r, c) in enumerate(want):
        peak = int(out[b, b].argmax())
        assert (peak // 21, peak % 21) == (r, c)
        assert float(out[b, b, r, c]) > 0.5
        assert float(out[b, 1 - b].abs().max()) == 0.0 and float(out[b, 2].abs().max()) == 0.0
    # no motion: the identity
    same = align_previous(bev, torch.from_numpy(pose_prev), torch.from_numpy(pose_prev), g)
    assert torch.allclose(same, bev, atol=1e-9)


# --------------------------------------------------------------------------------------------------
# (c) projection into the real rig, (d) the frustum round trip
# --------------------------------------------------------------------------------------------------
def _check_rig_projection(cal: dict) -> None:
    m = _ego2img(cal)
    pts = torch.tensor([[[10.0, 0.0, 0.0], [0.0, 10.0, 0.0], [0.0, -10.0, 0.0], [-10.0, 0.0, 0.0]]], dtype=torch.float64)
    uv, valid = project(pts, m, IMAGE_HW)
    assert uv.shape == (1, 4, 4, 2) and valid.shape == (1, 4, 4)
    f, l, r, b = (CAMERAS.index(k) for k in ("front", "left", "right", "back"))
    # 10 m ahead on the ground: horizontal centre of the front image (u = 192), below the horizon
    assert float(uv[0, f, 0, 0]) * 384 == pytest.approx(192.0, abs=1e-6)
    assert 0.5 < float(uv[0, f, 0, 1]) < 1.0
    # every point is seen by exactly the camera that faces it
    assert valid[0].T.tolist() == [[i == f for i in range(4)], [i == r for i in range(4)],
                                   [i == l for i in range(4)], [i == b for i in range(4)]]
    assert float(uv[0, r, 1, 0]) * 384 == pytest.approx(192.0, abs=1e-6)
    # the batch-shaped form gives the same
    uv2, valid2 = project(pts.expand(2, -1, -1), m.expand(2, -1, -1, -1), IMAGE_HW)
    assert torch.allclose(uv2[1], uv[0]) and torch.equal(valid2[1], valid[0])


def test_projection_with_the_collection_code_calibration(code_calibration):
    _check_rig_projection(code_calibration)


def test_projection_with_a_real_episode_calibration(demo, code_calibration):
    cal = demo.episodes[0].calibration
    _check_rig_projection(cal)
    for c in CAMERAS:
        for k in ("K", "cam2ego", "ego2img", "lidar2img"):
            np.testing.assert_allclose(cal[c][k], code_calibration[c][k], atol=1e-9, err_msg=f"{c} {k}")


def test_frustum_points_project_back_to_their_own_pixel(code_calibration):
    m = _ego2img(code_calibration)
    d = depth_bins()[::20]
    pts = frustum(m, IMAGE_HW, LABEL_HW, d, dtype=torch.float64)
    assert pts.shape == (4, 4, 24, 48, 3)
    ii, jj = torch.meshgrid(torch.arange(24, dtype=torch.float64), torch.arange(48, dtype=torch.float64), indexing="ij")
    want = torch.stack([(jj + 0.5) / 48, (ii + 0.5) / 24], -1)
    for c in range(4):
        uv, valid = project(pts[c].reshape(1, -1, 3), m, IMAGE_HW)
        assert valid[0, c].all()
        assert torch.allclose(uv[0, c].reshape(4, 24, 48, 2), want.expand(4, -1, -1, -1), atol=1e-9)
        hom = torch.cat([pts[c], torch.ones_like(pts[c][..., :1])], -1) @ m[c].T
        assert torch.allclose(hom[..., 2], d.double()[:, None, None].expand(4, 24, 48), atol=1e-9)  # depth d
    # the front camera's frustum runs forward from the camera; the back one backward
    assert float(pts[CAMERAS.index("front"), -1, 12, 24, 0]) > 30 and float(pts[CAMERAS.index("back"), -1, 12, 24, 0]) < -30


# --------------------------------------------------------------------------------------------------
# (e) depth bins and targets
# --------------------------------------------------------------------------------------------------
def test_depth_bins_and_targets():
    bins, edges = depth_bins(), depth_bin_edges()
    assert bins.shape == (80,) and edges.shape == (81,)
    assert float(bins[0]) == pytest.approx(1.25) and float(bins[-1]) == pytest.approx(40.75)
    assert float(edges[0]) == 1.0 and float(edges[-1]) == 41.0 and float(edges[18]) == pytest.approx(10.0)
    depth = torch.tensor([10.1, 1000.0, 0.5, 41.0, 40.9, 1.0, 10.0, float("nan")], dtype=torch.float16).reshape(1, 2, 2, 2)
    oh, valid = depth_target(depth, bins)
    assert oh.shape == (1, 2, 80, 2, 2) and oh.dtype == torch.float32 and valid.dtype == torch.bool
    flat_oh, flat_valid = oh.permute(0, 1, 3, 4, 2).reshape(8, 80), valid.reshape(8)
    assert flat_valid.tolist() == [True, False, False, False, True, True, True, False]
    assert flat_oh.sum(1).tolist() == [1, 0, 0, 0, 1, 1, 1, 0]
    assert flat_oh[0].argmax() == 18 and bins[18].item() == pytest.approx(10.25)  # 10.1 m in [10.0, 10.5)
    assert flat_oh[4].argmax() == 79 and flat_oh[5].argmax() == 0 and flat_oh[6].argmax() == 18


# --------------------------------------------------------------------------------------------------
# (f) the pillar encoder
# --------------------------------------------------------------------------------------------------
def test_pillar_encoder_cells_padding_and_empty_cells():
    torch.manual_seed(0)
    g = BEVGrid()
    enc = PillarEncoder(g, channels=8)
    with torch.no_grad():
        enc.linear.bias.fill_(0.3)  # so the hit cell is nonzero in most channels
    # sensor frame (LiDAR 2.5 m up): ego (10, 3, 0.5) -> sensor (10, 3, -2.0), cell (11, 12)
    pts = torch.zeros(2, 5, 4)
    pts[0, 0] = torch.tensor([10.0, 3.0, -2.0, 0.9])
    pts[0, 1] = torch.tensor([9.5, 3.4, -1.0, 0.5])  # same cell
    pts[0, 2] = torch.tensor([15.0, 0.0, 4.0, 0.5])  # ego z 6.5: above z_range, ignored
    pts[0, 3] = torch.tensor([60.0, 0.0, -2.0, 0.5])  # outside the grid, ignored
    pts[0, 4] = torch.tensor([-5.0, -15.0, -2.0, 0.5])  # padding (count 4): ignored
    pts[1, 0] = torch.tensor([-5.0, -15.0, -2.0, 0.5])  # sample 1: ego (-5, -15, 0.5) -> cell (19, 2); rest padding
    counts = torch.tensor([4, 1])
    out = enc(pts, counts)
    assert out.shape == (2, 8, 21, 21)
    c = g.centres()[11, 12]
    x = torch.stack([torch.tensor([10.0, 3.0, 0.5, 0.9, 10.0 - c[0], 3.0 - c[1]]),
                     torch.tensor([9.5, 3.4, 1.5, 0.5, 9.5 - c[0], 3.4 - c[1]])])
    with torch.no_grad():
        want = torch.relu(enc.norm(enc.linear(x))).max(0).values
    assert torch.allclose(out[0, :, 11, 12], want, atol=1e-6) and float(want.max()) > 0
    nz = out.abs().sum(1) > 0
    assert nz[0].nonzero().tolist() == [[11, 12]] and nz[1].nonzero().tolist() == [[19, 2]]
    # padding rows change nothing (the zero rows of real scans sit at ego (0, 0, 2.5), inside the grid)
    pts2 = pts.clone()
    pts2[0, 4] = torch.tensor([1.0, 1.0, 0.0, 1.0])
    pts2[1, 1:] = torch.randn(4, 4)
    assert torch.equal(enc(pts2, counts), out)
    assert torch.equal(enc(torch.zeros(1, 6, 4), torch.tensor([0])), torch.zeros(1, 8, 21, 21))
    out.sum().backward()
    assert enc.linear.weight.grad is not None and enc.linear.weight.grad.abs().sum() > 0


# --------------------------------------------------------------------------------------------------
# the data's conventions (real collection only)
# --------------------------------------------------------------------------------------------------
def test_stored_waypoints_and_lidar_frame_match_the_conventions(demo):
    ep, item = demo.episodes[0], demo[5]
    row = demo.locate(5)[1]
    fi = ep.meas["future_index"][row]
    fut = torch.from_numpy(ep.meas["pose"][fi[fi >= 0], :2])
    wp = world_to_ego(fut, item["pose"])
    assert torch.allclose(wp.float(), item["waypoints"][: len(fut)], atol=1e-4)
    # LiDAR points are in the sensor frame: flat-ground returns at z = -2.5 (the mount height)
    pts = item["lidar_points"][: int(item["lidar_count"])]
    assert np.asarray(ep.calibration["lidar"]["xyz"]).tolist() == [0.0, 0.0, 2.5]
    assert float(pts[:, 2].quantile(0.05)) == pytest.approx(-2.5, abs=0.02)
    assert float(pts[:, 2].min()) > -2.6
