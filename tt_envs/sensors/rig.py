"""The camera rig: pinhole cameras as data (:class:`CameraSpec`), ThinkTwice's four-camera rig, and the
projection matrices, without the renderer (numpy only: the students and the dataset need the rig, not
OpenCV; :mod:`tt_envs.sensors.camera` renders it).

Camera model (CARLA's). A :class:`CameraSpec` is mounted at ``(x, y, z)`` metres in the **ego frame**
(x forward, y right, z up, origin on the ground under the ego's centre) with ``(roll, pitch, yaw)`` in
degrees, CARLA's rotation convention (``yaw`` positive to the right, ``pitch`` positive nose up; the
rotation matrix is CARLA's ``Transform.get_matrix()``). The camera's own frame is CARLA's too: x along
the optical axis, y right, z up. Images follow OpenCV: ``u`` to the right, ``v`` down, the optical frame
is ``x_cv = y_cam, y_cv = -z_cam, z_cv = x_cam`` and the intrinsics are CARLA's
``K = [[f, 0, W/2], [0, f, H/2], [0, 0, 1]]`` with ``f = W / (2 tan(fov/2))`` (``fov`` horizontal).
Pixel ``(row i, col j)`` covers ``u in [j, j+1), v in [i, i+1)`` (its centre is ``(j + 0.5, i + 0.5)``),
so ``floor`` of a projected ``(u, v)`` is the pixel index. ``depth`` is CARLA's depth camera value: the
distance **along the optical axis** (``z_cv``) in metres, :data:`SKY_DEPTH_M` (CARLA's 1000 m far
plane) for the sky. Matrices: :attr:`CameraSpec.K`, :attr:`CameraSpec.cam2ego` (4×4 pose of the camera
frame in the ego frame), :attr:`CameraSpec.ego2img` (4×4, the ``lidar2img`` of BEV codebases with the
ego frame as the "lidar" frame: ``[u·d, v·d, d, 1]ᵀ = ego2img @ [x, y, z, 1]ᵀ``; see :func:`lidar2img`
for a LiDAR mounted elsewhere).

Default resolution: **640×320** per camera (the rig of SPEC §6 has four cameras, FOV 150°). With
``f = W / (2 tan 75°) = 0.134 W = 85.7 px``: a 1.8 m pedestrian 20 m ahead is ``85.7 · 1.8 / 20 = 7.7
px`` tall (≥ 6 with margin; 512 px would give 6.2, too close to the bound) and a traffic-light head
(0.5 m × 1.2 m) 25 m ahead covers ``1.7 × 4.1`` px (≥ 4 px; at 512 px it would be 1.4 × 3.3). The 2:1
aspect is that of the 896×448 crop ThinkTwice's model sees, and 640×320 keeps the four cameras within
the renderer's CPU budget (``perf/bench_camera.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["CAM_TO_CV", "DEFAULT_FOV", "DEFAULT_HEIGHT", "DEFAULT_WIDTH", "OUTPUTS", "SKY_DEPTH_M", "CameraSpec",
           "carla_rotation", "default_rig", "lidar2img"]

DEFAULT_WIDTH = 640
DEFAULT_HEIGHT = 320
DEFAULT_FOV = 150.0
#: Depth of the sky (CARLA's depth camera far plane, m).
SKY_DEPTH_M = 1000.0
OUTPUTS = ("rgb", "depth", "semantic")

#: Camera frame (x forward, y right, z up) -> OpenCV optical frame (x right, y down, z forward).
CAM_TO_CV = np.array([[0.0, 1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


# --------------------------------------------------------------------------------------------------
# Camera specification
# --------------------------------------------------------------------------------------------------
def carla_rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """3×3 rotation of CARLA's ``Transform.get_matrix()`` (angles in degrees)."""
    r, p, y = (math.radians(float(a)) for a in (roll, pitch, yaw))
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([
        [cp * cy, cy * sp * sr - sy * cr, -cy * sp * cr - sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, -sy * sp * cr + cy * sr],
        [sp, -cp * sr, cp * cr],
    ])


@dataclass(frozen=True)
class CameraSpec:
    """One camera (CARLA ``sensor.camera.*`` attributes); see the module docstring for the frames."""

    id: str = "front"
    x: float = 1.5
    y: float = 0.0
    z: float = 2.5
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    width: int = DEFAULT_WIDTH
    height: int = DEFAULT_HEIGHT
    fov: float = DEFAULT_FOV

    def __post_init__(self) -> None:
        if not isinstance(self.id, str) or not self.id:
            raise ValueError(f"CameraSpec.id: expected a non-empty string, got {self.id!r}")
        for k in ("width", "height"):
            v = getattr(self, k)
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 8 <= v <= 8192:
                raise ValueError(f"CameraSpec.{k}: expected an int in [8, 8192], got {v!r}")
        if not (isinstance(self.fov, (int, float)) and 1.0 <= self.fov <= 170.0):
            raise ValueError(f"CameraSpec.fov: expected degrees in [1, 170], got {self.fov!r}")
        for k in ("x", "y", "z", "roll", "pitch", "yaw"):
            v = getattr(self, k)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise ValueError(f"CameraSpec.{k}: expected a finite number, got {v!r}")
        if not self.z > 0.0:
            raise ValueError(f"CameraSpec.z: the camera must be above the ground (z > 0), got {self.z!r}")

    @property
    def focal(self) -> float:
        """Focal length in pixels, ``W / (2 tan(fov / 2))``."""
        return self.width / (2.0 * math.tan(math.radians(self.fov) / 2.0))

    @staticmethod
    def fov_of(width: int, focal: float) -> float:
        """The horizontal field of view (deg) of a ``width``-pixel camera with focal length ``focal``
        pixels: the inverse of :attr:`focal` (a stored calibration's ``K[0, 0]`` → its FOV)."""
        return math.degrees(2.0 * math.atan(width / (2.0 * focal)))

    @property
    def K(self) -> np.ndarray:
        f = self.focal
        return np.array([[f, 0.0, self.width / 2.0], [0.0, f, self.height / 2.0], [0.0, 0.0, 1.0]])

    @property
    def rotation(self) -> np.ndarray:
        return carla_rotation(self.roll, self.pitch, self.yaw)

    @property
    def level(self) -> bool:
        return self.pitch == 0.0 and self.roll == 0.0

    @property
    def cam2ego(self) -> np.ndarray:
        """4×4 pose of the camera frame (x forward, y right, z up) in the ego frame."""
        m = np.eye(4)
        m[:3, :3] = self.rotation
        m[:3, 3] = (self.x, self.y, self.z)
        return m

    @property
    def ego2cam(self) -> np.ndarray:
        return np.linalg.inv(self.cam2ego)

    @property
    def ego2img(self) -> np.ndarray:
        """4×4 ``K4 @ CAM_TO_CV @ ego2cam``: ego ``[x, y, z, 1]`` -> ``[u d, v d, d, 1]`` (d = depth)."""
        k4 = np.eye(4)
        k4[:3, :3] = self.K
        return k4 @ CAM_TO_CV @ self.ego2cam

    def project(self, points_ego: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Ego-frame points ``(..., 3)`` -> image ``(..., 2)`` ``(u, v)`` and depth ``(...)``.

        Points behind the camera get a depth <= 0 (their ``(u, v)`` is meaningless).
        """
        p = np.asarray(points_ego, np.float64)
        h = np.concatenate([p, np.ones(p.shape[:-1] + (1,))], axis=-1) @ self.ego2img.T
        d = h[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            uv = h[..., :2] / d[..., None]
        return uv, d


def default_rig(width: int = DEFAULT_WIDTH, height: int = DEFAULT_HEIGHT, fov: float = DEFAULT_FOV) -> tuple[CameraSpec, ...]:
    """ThinkTwice's four cameras (SPEC §6): front, left, right, back."""
    return (
        CameraSpec("front", 1.5, 0.0, 2.5, 0.0, 0.0, 0.0, width, height, fov),
        CameraSpec("left", 0.0, -0.3, 2.5, 0.0, 0.0, -90.0, width, height, fov),
        CameraSpec("right", 0.0, 0.3, 2.5, 0.0, 0.0, 90.0, width, height, fov),
        CameraSpec("back", -1.6, 0.0, 2.5, 0.0, 0.0, 180.0, width, height, fov),
    )


def lidar2img(spec: CameraSpec, lidar_xyz: Sequence[float] = (0.0, 0.0, 2.5)) -> np.ndarray:
    """4×4 LiDAR-frame -> image matrix for a LiDAR at ``lidar_xyz`` in the ego frame with the ego's axes."""
    t = np.eye(4)
    t[:3, 3] = np.asarray(lidar_xyz, np.float64)
    return spec.ego2img @ t
