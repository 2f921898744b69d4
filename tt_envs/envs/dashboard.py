"""The ``rgb_array`` dashboard of ``ThinkTwice-Route-v0``: cameras, BEV, LiDAR top view, route, text.

Layout (tiles of 320×160 px)::

    +--------+--------+--------+
    |  left  | front  | right  |
    +--------+--------+--------+
    |  back  |BEV|LiDAR|  text |
    +--------+--------+--------+

The BEV tile also shows the route; the text tile the measurements, command and this tick's events.
"""

from __future__ import annotations

import math
from typing import Callable

import cv2
import numpy as np

from tt_envs.constants import RoadOption
from tt_envs.sensors.bev import colorize
from tt_envs.sensors.scene import colorize_semantic

TILE_W, TILE_H = 320, 160
#: LiDAR top view: metres shown around the ego in each direction.
LIDAR_VIEW_M = 40.0


def _tile(img: np.ndarray | None, label: str) -> np.ndarray:
    t = np.zeros((TILE_H, TILE_W, 3), np.uint8)
    if img is not None:
        t[:] = cv2.resize(img, (TILE_W, TILE_H), interpolation=cv2.INTER_AREA)
    cv2.putText(t, label, (6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 0), 1, cv2.LINE_AA)
    return t


def lidar_top_view(points: np.ndarray, count: int, size: int = TILE_H) -> np.ndarray:
    """Points (sensor frame) as a top view: forward up, right to the right, brighter = higher."""
    img = np.zeros((size, size, 3), np.uint8)
    p = points[:count]
    if len(p):
        k = size / (2.0 * LIDAR_VIEW_M)
        u = (size / 2 + p[:, 1] * k).astype(np.int32)
        v = (size / 2 - p[:, 0] * k).astype(np.int32)
        ok = (u >= 0) & (u < size) & (v >= 0) & (v < size)
        z = np.clip((p[ok, 2] + 2.5) / 4.0, 0.0, 1.0)
        img[v[ok], u[ok]] = np.stack([80 + 175 * z, 255 - 100 * z, 255 * (1 - z)], axis=1).astype(np.uint8)
    c = size // 2
    cv2.rectangle(img, (c - 2, c - 5), (c + 2, c + 5), (255, 255, 255), -1)
    return img


def dashboard(world, sensors, draw: Callable[[str, np.ndarray], np.ndarray] | None = None) -> np.ndarray:
    """The (320, 960, 3) RGB dashboard of a world and its :class:`~tt_envs.sensors.suite.SensorSuite`;
    ``draw(camera, rgb) -> rgb`` marks up each camera image before it is tiled (an agent's :meth:`draw`)."""
    images = sensors.images() if sensors.cameras is not None else {}

    def cam(cid: str) -> np.ndarray:
        d = images.get(cid, {})
        if "rgb" in d:
            return _tile(draw(cid, d["rgb"].copy()) if draw is not None else d["rgb"], cid)
        if "semantic" in d:
            return _tile(colorize_semantic(d["semantic"]), cid + " (semantic)")
        return _tile(None, cid + " (off)")

    top = np.concatenate([cam("left"), cam("front"), cam("right")], axis=1)
    bev = cv2.resize(colorize(world.render_bev()), (TILE_H, TILE_H), interpolation=cv2.INTER_NEAREST)
    if sensors.lidar is not None:
        lid = lidar_top_view(*sensors.scan())
    else:
        lid = np.zeros((TILE_H, TILE_H, 3), np.uint8)
    mid = np.concatenate([bev, lid], axis=1)
    cv2.putText(mid, "BEV", (6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 0), 1, cv2.LINE_AA)
    cv2.putText(mid, "LiDAR", (TILE_H + 6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 0), 1, cv2.LINE_AA)
    text = np.zeros((TILE_H, TILE_W, 3), np.uint8)
    m = world.measurements()
    ev = world.last_events
    lines = [
        f"t {world.time:6.1f} s   speed {m.speed * 3.6:5.1f} km/h",
        f"thr {m.control[0]:.2f} steer {m.control[1]:+.2f} brk {m.control[2]:.2f}",
        f"command {RoadOption(m.command).name}",
        f"target ({m.target_point[0]:+.1f}, {m.target_point[1]:+.1f}) m",
        f"route {ev.route_progress_m:6.0f} / {ev.route_length_m:.0f} m",
        f"compass {math.degrees(m.imu[6]):5.1f} deg",
    ]
    alerts = [c.kind for c in ev.collisions] + ["red light"] * len(ev.red_lights) + ["stop sign"] * sum(s.infraction for s in ev.stop_signs)
    if ev.outside_lane or ev.wrong_way:
        alerts.append("wrong way" if ev.wrong_way else "outside lane")
    for k, line in enumerate(lines):
        cv2.putText(text, line, (8, 20 + 20 * k), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (230, 230, 230), 1, cv2.LINE_AA)
    if alerts:
        cv2.putText(text, ", ".join(alerts)[:40], (8, 20 + 20 * len(lines)), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 80, 80), 1, cv2.LINE_AA)
    bottom = np.concatenate([cam("back"), mid, text], axis=1)
    return np.concatenate([top, bottom], axis=0)
