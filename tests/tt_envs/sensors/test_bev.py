"""Numbers of the privileged BEV (tt_envs.sensors.bev): pixel convention, channels, rasterisation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tt_envs.sensors.bev import (
    BevConfig,
    BevRenderer,
    StaticLayers,
    colorize,
    rasterize_static_layers,
    world_to_pixel,
)

EGO = np.array([123.4, -56.7])
YAW = 0.7
CFG = BevConfig()
ROW0, COL0 = CFG.ego_pixel  # (151, 96)


def fwd(yaw: float) -> np.ndarray:
    return np.array([math.cos(yaw), math.sin(yaw)])


def right(yaw: float) -> np.ndarray:  # y-south world, yaw clockwise: right = (-sin, cos)
    return np.array([-math.sin(yaw), math.cos(yaw)])


def blank_static(center=EGO, half=60.0, ppm=5.0) -> StaticLayers:
    return rasterize_static_layers([], [], [], (center[0] - half, center[1] - half,
                                                center[0] + half, center[1] + half), ppm)


def empty_slots(n=4):
    return [None] * n


def render(renderer, ego=EGO, yaw=YAW, route=None, vehicles=None, pedestrians=None, lights=None,
           stops=None, **kw):
    return renderer.render(ego, yaw, route, vehicles or empty_slots(), pedestrians or empty_slots(),
                           lights or empty_slots(), stops or empty_slots(), **kw)


def centroid(mask: np.ndarray) -> tuple[float, float]:
    rows, cols = np.nonzero(mask)
    assert rows.size > 0, "empty mask"
    return rows.mean(), cols.mean()


@pytest.fixture(scope="module")
def renderer() -> BevRenderer:
    return BevRenderer(CFG, blank_static())


def test_shape_dtype_and_ego_pixel(renderer):
    bev = render(renderer)
    assert bev.shape == (15, 192, 192) and bev.dtype == np.uint8
    assert CFG.ego_pixel == (151, 96)
    assert CFG.num_channels == 15
    assert not bev.any()


def test_vehicle_10m_ahead_lands_50px_up_in_now_slot(renderer):
    pos = EGO + 10.0 * fwd(YAW)
    veh = [None, None, None, np.array([[pos[0], pos[1], YAW, 4.0, 2.0]])]
    bev = render(renderer, vehicles=veh)
    r, c = centroid(bev[6] > 0)
    assert abs(r - (ROW0 - 50)) < 0.5 and abs(c - COL0) < 0.5
    rows, cols = np.nonzero(bev[6])
    assert 19 <= rows.max() - rows.min() + 1 <= 21  # 4 m long, along the image vertical
    assert 9 <= cols.max() - cols.min() + 1 <= 11  # 2 m wide
    assert set(np.unique(bev[6])) == {0, 255}
    assert not bev[3:6].any() and not bev[7:].any() and not bev[:3].any()


def test_vehicle_4m_right_lands_20px_right(renderer):
    pos = EGO + 4.0 * right(YAW)
    bev = render(renderer, vehicles=[None, None, None, np.array([[pos[0], pos[1], YAW, 4.0, 2.0]])])
    r, c = centroid(bev[6] > 0)
    assert abs(r - ROW0) < 0.5 and abs(c - (COL0 + 20)) < 0.5


def test_vehicle_orientation_and_history_slots(renderer):
    # slot 0 (oldest): 6 m ahead, perpendicular -> horizontal box; slot 1: 3 m left, 5 m behind
    p0 = EGO + 6.0 * fwd(YAW)
    p1 = EGO - 3.0 * right(YAW) - 5.0 * fwd(YAW)
    veh = [np.array([[p0[0], p0[1], YAW + math.pi / 2, 6.0, 2.0]]),
           np.array([[p1[0], p1[1], YAW, 4.0, 2.0]]), np.zeros((0, 5)), None]
    bev = render(renderer, vehicles=veh)
    rows, cols = np.nonzero(bev[3])
    assert 29 <= cols.max() - cols.min() + 1 <= 31 and 9 <= rows.max() - rows.min() + 1 <= 11
    r, c = centroid(bev[3] > 0)
    assert abs(r - (ROW0 - 30)) < 0.5 and abs(c - COL0) < 0.5
    r, c = centroid(bev[4] > 0)
    assert abs(r - (ROW0 + 25)) < 0.5 and abs(c - (COL0 - 15)) < 0.5
    assert not bev[5].any() and not bev[6].any()


def test_culling_keeps_partly_visible_drops_far(renderer):
    top = EGO + 33.0 * fwd(YAW)  # 12 m bus centred beyond the top edge (30.2 m) but reaching 27 m
    far = EGO + 500.0 * fwd(YAW)
    veh = [None, None, None, np.array([[top[0], top[1], YAW, 12.0, 2.5], [far[0], far[1], YAW, 4, 2]])]
    bev = render(renderer, vehicles=veh)
    rows, _ = np.nonzero(bev[6])
    assert rows.min() == 0 and abs(rows.max() - (ROW0 - 135)) <= 1


def test_pedestrian_scaling_and_min_size(renderer):
    small = EGO + 8.0 * fwd(YAW)  # 0.3 x 0.3 -> x2 = 0.6 -> min 0.8 m = 4 px
    big = EGO + 8.0 * fwd(YAW) + 6.0 * right(YAW)  # 1.0 x 0.5 -> 2.0 x 1.0 m = 10 x 5 px
    peds = [None, np.array([[small[0], small[1], YAW, 0.3, 0.3], [big[0], big[1], YAW, 1.0, 0.5]]),
            None, None]
    bev = render(renderer, pedestrians=peds)
    m = bev[8] > 0
    left, right_ = m[:, : COL0 + 15], m[:, COL0 + 15:]
    rows, cols = np.nonzero(left)
    assert 4 <= rows.max() - rows.min() + 1 <= 5 and 4 <= cols.max() - cols.min() + 1 <= 5
    assert abs(rows.mean() - (ROW0 - 40)) < 0.5 and abs(cols.mean() - COL0) < 0.5
    rows, cols = np.nonzero(right_)
    assert 10 <= rows.max() - rows.min() + 1 <= 11 and 5 <= cols.max() - cols.min() + 1 <= 6
    # odd pixel sizes: edges on half pixels, cv2 may include either boundary pixel (<= 0.5 px bias)
    assert abs(rows.mean() - (ROW0 - 40)) <= 0.5 and abs(cols.mean() + COL0 + 15 - (COL0 + 30)) <= 0.5
    assert not np.delete(bev, 8, axis=0).any()


def test_lights_and_stop_signs(renderer):
    a = EGO + 10.0 * fwd(YAW) - 2.0 * right(YAW)
    b = EGO + 10.0 * fwd(YAW) + 2.0 * right(YAW)
    c = EGO + 20.0 * fwd(YAW) - 2.0 * right(YAW)
    d = EGO + 20.0 * fwd(YAW) + 2.0 * right(YAW)
    segs = np.array([[a, b], [c, d], [c, d]])
    vals = np.array([170, 80, 255], np.uint8)  # red drawn over green on the same segment
    stop_c = EGO + 5.0 * fwd(YAW) + 8.0 * right(YAW)
    stop = [stop_c + 0.5 * np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]])]
    lights = [None, None, (segs, vals), None]
    bev = render(renderer, lights=lights, stops=[None, None, None, stop])
    assert not bev[11].any() and not bev[12].any() and not bev[:11].any()
    tl = bev[13]
    assert set(np.unique(tl)) == {0, 170, 255}
    r, col = centroid(tl == 170)
    assert abs(r - (ROW0 - 50)) < 0.5 and abs(col - COL0) < 0.5
    r, col = centroid(tl == 255)
    assert abs(r - (ROW0 - 100)) < 0.5 and abs(col - COL0) < 0.5
    rows, _ = np.nonzero(tl == 170)
    assert 5 <= rows.max() - rows.min() + 1 <= 8  # "a few px" thick line
    assert set(np.unique(bev[14])) == {0, 255}
    r, col = centroid(bev[14] > 0)
    assert abs(r - (ROW0 - 25)) < 0.5 and abs(col - (COL0 + 40)) < 0.5


def test_route_polyline_first_80_points(renderer):
    # 80 points straight ahead (0..7.9 m), then 20 more turning right: only the first 80 are drawn
    ahead = [EGO + 0.1 * i * fwd(YAW) for i in range(80)]
    turn = [ahead[-1] + (i + 1) * 0.5 * right(YAW) for i in range(20)]
    route = np.array(ahead + turn)
    bev = render(renderer, route=route)
    ch = bev[1]
    assert set(np.unique(ch)) == {0, 255}
    row = ROW0 - 20  # 4 m ahead
    cols = np.nonzero(ch[row])[0]
    assert 15 <= cols.size <= 17 and abs(cols.mean() - COL0) < 0.6
    assert not ch[:, COL0 + 12:].any()  # the turn (points 80..99) is not drawn
    assert not bev[0].any() and not bev[2:].any()


def test_buffer_reuse_and_copy(renderer):
    pos = EGO + 5.0 * fwd(YAW)
    veh = [None, None, None, np.array([[pos[0], pos[1], YAW, 4.0, 2.0]])]
    b1 = render(renderer, vehicles=veh)
    snap = render(renderer, vehicles=veh, copy=True)
    assert snap is not b1 and snap[6].any()
    b2 = render(renderer)
    assert b2 is b1 and not b2.any()  # the internal buffer is cleared / overwritten
    assert snap[6].any()


def test_static_road_rotates_with_ego():
    # ego heading south (+90 deg): world +x strip 10 m ahead (south) looks horizontal; a world-y strip
    # 4 m west (= ego's right) looks vertical, 20 px right of the ego. Static raster at 10 px/m.
    ego = np.array([40.0, 25.0])
    yaw = math.pi / 2
    strip_x = np.array([[-100, 33.0], [200, 33.0], [200, 37.0], [-100, 37.0]])  # y in [33, 37]
    strip_y = np.array([[35.0, -100], [37.0, -100], [37.0, 200], [35.0, 200]])  # x in [35, 37]
    solid = [np.array([[-100.0, 25.0 - 6.0], [200.0, 25.0 - 6.0]])]  # 6 m north = behind the ego
    static = rasterize_static_layers([strip_x], solid, [], (-50, -50, 150, 150), 10.0)
    bev = BevRenderer(CFG, static).render(ego, yaw, None, empty_slots(), empty_slots(), empty_slots(),
                                          empty_slots())
    road = bev[0] > 0
    rows = np.nonzero(road.any(axis=1))[0]
    assert road[rows].all()  # full-width band
    assert abs(rows.min() - (ROW0 - 60)) <= 1 and abs(rows.max() - (ROW0 - 40)) <= 1
    static2 = rasterize_static_layers([strip_y], [], [], (-50, -50, 150, 150), 10.0)
    bev2 = BevRenderer(CFG, static2).render(ego, yaw, None, empty_slots(), empty_slots(),
                                            empty_slots(), empty_slots())
    road2 = bev2[0] > 0
    cols = np.nonzero(road2.any(axis=0))[0]
    assert road2[:, cols].all()  # full-height band
    assert abs(cols.mean() - (COL0 + 20)) <= 0.6 and 9 <= cols.size <= 11
    mk_rows = np.nonzero(bev[2].any(axis=1))[0]
    assert abs(mk_rows.mean() - (ROW0 + 30)) <= 1 and set(np.unique(bev[2])) == {0, 255}
    assert bev[2][mk_rows].all()


def test_static_outside_raster_is_zero():
    static = rasterize_static_layers([np.array([[0, 0], [10, 0], [10, 10], [0, 10.0]])], [], [],
                                     (0, 0, 10, 10), 5.0)
    assert static.road.all()
    bev = BevRenderer(CFG, static).render((5.0, 5.0), 0.3, None, empty_slots(), empty_slots(),
                                          empty_slots(), empty_slots())
    assert bev[0].any() and not bev[0].all() and bev[0][0, 0] == 0


def test_world_to_pixel_and_broken_dashes():
    origin = (-20.0, 30.0)
    xy = np.array([[-20.0 + 7.3 / 5, 30.0 + 2.9 / 5]])
    cr = world_to_pixel(xy, origin, 5.0)
    assert np.floor(cr).astype(int).tolist() == [[7, 2]]
    static = rasterize_static_layers([], [], [np.array([[0.0, 5.0], [30.0, 5.0]])], (0, 0, 40, 10), 5.0)
    assert static.origin_xy == (0.0, 0.0) and static.road.shape == (50, 200)
    assert np.floor(static.world_to_pixel(np.array([10.1, 5.1]))).astype(int).tolist() == [50, 25]
    mk = static.markings
    assert set(np.unique(mk)) == {0, 120}
    row = (mk == 120).any(axis=0).astype(int)
    runs = np.count_nonzero(np.diff(np.concatenate([[0], row, [0]])) == 1)
    assert runs == 5  # 30 m at 3 m on / 3 m off
    on = np.count_nonzero(row)
    assert 5 * 15 <= on <= 5 * 19  # 15 px per dash plus the line caps


def test_config_validation():
    with pytest.raises(ValueError, match="size_px"):
        BevConfig(size_px=0)
    with pytest.raises(ValueError, match="pixels_per_meter"):
        BevConfig(pixels_per_meter=-1.0)
    with pytest.raises(ValueError, match="history_ticks"):
        BevConfig(history_ticks=(-1, -5))
    with pytest.raises(ValueError, match="ego_from_bottom_px"):
        BevConfig(ego_from_bottom_px=500)
    with pytest.raises(ValueError, match="route_thickness_px"):
        BevConfig(route_thickness_px=0)
    with pytest.raises(ValueError, match="interpolation"):
        BevConfig(interpolation="cubic")
    with pytest.raises(ValueError, match="markings"):
        StaticLayers(np.zeros((4, 4), np.uint8), np.zeros((4, 5), np.uint8), 5.0, (0.0, 0.0))


def test_non_square_config():
    cfg = BevConfig(width_px=128, height_px=96, ego_from_bottom_px=20)
    r = BevRenderer(cfg, blank_static())
    pos = EGO + 10.0 * fwd(YAW) + 2.0 * right(YAW)
    bev = r.render(EGO, YAW, None, [None, None, None, np.array([[pos[0], pos[1], YAW, 2.0, 2.0]])],
                   empty_slots(), empty_slots(), empty_slots())
    assert bev.shape == (15, 96, 128) and cfg.ego_pixel == (75, 64)
    rr, cc = centroid(bev[6] > 0)
    assert abs(rr - 25) < 0.5 and abs(cc - 74) < 0.5


def test_colorize(renderer):
    pos = EGO + 10.0 * fwd(YAW)
    bev = render(renderer, vehicles=[None, None, None, np.array([[pos[0], pos[1], YAW, 4.0, 2.0]])])
    img = colorize(bev)
    assert img.shape == (192, 192, 3) and img.dtype == np.uint8
    assert img[ROW0, COL0].min() > 200  # ego white-ish
    b = img[ROW0 - 50, COL0]
    assert b[2] > b[0] and b[2] > 200  # vehicle blue


def test_static_and_dynamic_layers_agree_at_any_yaw():
    # a world-axis-aligned 3 m road square and a 3 m x 3 m vehicle with yaw 0 at the same world point
    # must land on the same BEV pixels although one is warped and the other drawn
    ego, yaw = np.array([10.0, -20.0]), 0.7
    pos = ego + 9.0 * fwd(yaw) + 5.0 * right(yaw)
    sq = pos + 1.5 * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1.0]])
    static = rasterize_static_layers([sq], [], [], (-40, -70, 60, 30), 10.0)
    r = BevRenderer(CFG, static)
    bev = r.render(ego, yaw, None, [None, None, None, np.array([[pos[0], pos[1], 0.0, 3.0, 3.0]])],
                   empty_slots(), empty_slots(), empty_slots())
    road, veh = bev[0] > 0, bev[6] > 0
    iou = (road & veh).sum() / (road | veh).sum()
    assert iou > 0.85
    (r0, c0), (r1, c1) = centroid(road), centroid(veh)
    assert abs(r0 - r1) < 0.5 and abs(c0 - c1) < 0.5
    assert abs(r1 - (ROW0 - 45)) < 0.5 and abs(c1 - (COL0 + 25)) < 0.5
    uv = r.world_to_bev(pos, ego, yaw)
    assert np.allclose(uv, [COL0 + 25, ROW0 - 45])


def test_lights_shared_geometry_per_slot_values(renderer):
    a = EGO + 12.0 * fwd(YAW) - 3.0 * right(YAW)
    b = EGO + 12.0 * fwd(YAW) + 3.0 * right(YAW)
    far = EGO + 300.0 * fwd(YAW)
    segs = np.array([[a, b], [far, far + 3.0]])  # shared by all slots, the far one is culled
    lights = [(segs, np.array([80, 80], np.uint8)), None, (segs, np.array([170, 80], np.uint8)),
              (segs, np.array([255, 255], np.uint8))]
    bev = render(renderer, lights=lights)
    assert set(np.unique(bev[11])) == {0, 80}
    assert not bev[12].any()
    assert set(np.unique(bev[13])) == {0, 170}
    assert set(np.unique(bev[14])) == {0, 255}
    rows, cols = np.nonzero(bev[14])
    # 6 m = 30 px plus half the 6 px thickness at each end
    assert abs(rows.mean() - (ROW0 - 60)) < 0.5 and 36 <= cols.max() - cols.min() + 1 <= 38
    with pytest.raises(ValueError, match="lights"):
        render(renderer, lights=[(segs, np.array([80], np.uint8)), None, None, None])


def test_linear_interpolation_config():
    ego = np.array([0.0, 0.0])
    strip = np.array([[-100, 8.0], [100, 8.0], [100, 12.0], [-100, 12.0]])  # 10 m ahead at yaw +90 deg
    static = rasterize_static_layers([strip], [], [], (-50, -50, 50, 50), 5.0)
    cfg = BevConfig(interpolation="linear")
    bev = BevRenderer(cfg, static).render(ego, math.pi / 2, None, empty_slots(), empty_slots(),
                                          empty_slots(), empty_slots())
    rows = np.nonzero((bev[0] > 127).any(axis=1))[0]
    # cv2 fills every pixel a polygon overlaps (as Roach's cv2 drawing): up to +1 px per side
    assert abs(rows.mean() - (ROW0 - 50)) <= 1.0 and 20 <= rows.size <= 23
    assert (bev[0][rows] > 127).all()
