"""``data show``: one frame as a PNG — the four cameras (the future waypoints projected into the front
one with the stored ``ego2img``), the teacher's BEV and a top-down LiDAR view, with the labels."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np

from tt_data.episode import EpisodeFile
from tt_data.index import read_index
from tt_data.schema import CAMERAS
from tt_envs.sensors.bev import BevConfig, colorize

__all__ = ["draw_frame", "project_waypoints"]

TILE_W, TILE_H = 384, 192
SIDE = 2 * TILE_H  # the BEV and LiDAR panels are square
LIDAR_RANGE_M = 40.0


def project_waypoints(waypoints: np.ndarray, ego2img: np.ndarray, z: float = 0.0) -> np.ndarray:
    """(N, 2) ego-frame ground points -> (M, 2) pixel (u, v) of those in front of the camera."""
    p = np.column_stack([waypoints, np.full(len(waypoints), z), np.ones(len(waypoints))]) @ ego2img.T
    d = p[:, 2]
    ok = d > 0.1
    return p[ok, :2] / d[ok, None]


def _lidar_panel(points: np.ndarray, n: int) -> np.ndarray:
    img = np.zeros((SIDE, SIDE, 3), np.uint8)
    p = points[:n]
    s = SIDE / (2 * LIDAR_RANGE_M)
    u = (SIDE / 2 + p[:, 1] * s).astype(int)  # y right -> image right
    v = (SIDE / 2 - p[:, 0] * s).astype(int)  # x forward -> image up
    ok = (u >= 0) & (u < SIDE) & (v >= 0) & (v < SIDE)
    hgt = np.clip((p[ok, 2] + 2.5) / 6.0, 0, 1)  # sensor at 2.5 m: colour by height above ground
    img[v[ok], u[ok]] = np.stack([255 * hgt, 255 * (1 - hgt) * 0.8 + 50, 255 - 200 * hgt], 1).astype(np.uint8)
    cv2.circle(img, (SIDE // 2, SIDE // 2), 3, (255, 255, 255), -1)
    return img


def draw_frame(root: str | Path, episode: int, frame: int, out: str | Path) -> Path:
    """Write the PNG of row ``frame`` of episode ``episode`` of the collection in ``root``."""

    root, out = Path(root), Path(out)
    doc = read_index(root)
    if doc is None:
        raise FileNotFoundError(f"{root}: no index.json (not a collection folder)")
    entry = next((e for e in doc["episodes"] if int(e["episode"]) == int(episode)), None)
    if entry is None:
        raise ValueError(f"--episode: no episode {episode} in {root}; episodes: {[e['episode'] for e in doc['episodes']][:20]}")
    ep = EpisodeFile(root / entry["file"])
    if not 0 <= frame < ep.rows:
        raise IndexError(f"--frame: episode {episode} has rows 0..{ep.rows - 1}, got {frame}")
    out.parent.mkdir(parents=True, exist_ok=True)  # made when missing, as towns show and routes show do
    m = ep.meas[frame]
    rgb = ep.read("rgb", frame)
    tiles = []
    for c, img in zip(CAMERAS, rgb):
        h, w = img.shape[:2]
        t = cv2.resize(np.ascontiguousarray(img), (TILE_W, TILE_H), interpolation=cv2.INTER_LINEAR)
        if c == "front":
            valid = m["future_index"] >= 0
            uv = project_waypoints(m["waypoints"][valid].astype(np.float64), ep.calibration[c]["ego2img"])
            for u, v in uv * [TILE_W / w, TILE_H / h]:
                if 0 <= u < TILE_W and 0 <= v < TILE_H:
                    cv2.circle(t, (int(u), int(v)), 4, (255, 0, 0), -1)
        cv2.putText(t, c, (6, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 0), 1)
        tiles.append(t)
    cams = np.vstack([np.hstack(tiles[:2]), np.hstack(tiles[2:])])
    lay = ep.meta.get("bev_layout") or {}
    bev = ep.read("bev", frame)
    cfg = BevConfig(size_px=bev.shape[-1], pixels_per_meter=float(lay.get("pixels_per_meter", 2.5)),
                    ego_from_bottom_px=int(lay.get("ego_from_bottom_px", 20)))
    bev_img = cv2.resize(colorize(bev, cfg), (SIDE, SIDE), interpolation=cv2.INTER_NEAREST)
    pts, n = ep.lidar(frame)
    canvas = np.hstack([cams, bev_img, _lidar_panel(pts, n)])
    th, st, br = (float(v) for v in m["control"])
    text = (f"ep {episode} row {frame} tick {int(m['tick'])}  v {float(m['speed']):.1f} m/s  cmd {int(m['command'])}  "
            f"ctrl t{th:.2f} s{st:+.2f} b{br:.2f}  EB {bool(m['emergency_brake'])}  keep {bool(m['keep'])}  "
            f"teacher acc {float(m['teacher_action'][0]):+.2f}  value {float(m['teacher_value']):.2f}")
    bar = np.zeros((22, canvas.shape[1], 3), np.uint8)
    cv2.putText(bar, text, (6, 15), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1)
    img = np.vstack([canvas, bar])
    if not cv2.imwrite(str(out), img[..., ::-1]):
        raise ValueError(f"--out: could not write {out} (use a .png name)")
    return out
