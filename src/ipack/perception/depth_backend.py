"""The classical ``depth`` detector's data types and plane helpers (no weights); the
detector itself is ``ipack.perception.instances`` (workspace in ``support``, segmentation in
``segment``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ipack.errors import SceneError
from ipack.perception.camera import Camera


@dataclass
class Plane:
    """n . p + d = 0 in camera coordinates, n pointing towards the camera (up)."""

    n: np.ndarray
    d: float
    inliers: int

    def height(self, pts: np.ndarray) -> np.ndarray:
        return pts @ self.n + self.d


@dataclass
class Detection:
    """One instance: a boolean mask and its pixel box (x0, y0, x1, y1)."""

    mask: np.ndarray
    box: tuple[int, int, int, int]
    score: float = 1.0
    label: str = ""


def fit_plane(points: np.ndarray, threshold: float = 0.005, iterations: int = 300, seed: int = 0) -> Plane:
    """RANSAC plane through (N, 3) points, refined by least squares on its inliers."""
    pts = points[np.isfinite(points).all(axis=1)]
    if len(pts) < 100:
        raise SceneError("depth image has too few valid measurements to find the table")
    rng = np.random.default_rng(seed)
    sample = pts if len(pts) <= 20000 else pts[rng.choice(len(pts), 20000, replace=False)]
    best_n, best_d, best_count = None, 0.0, -1
    for _ in range(iterations):
        a, b, c = sample[rng.choice(len(sample), 3, replace=False)]
        n = np.cross(b - a, c - a)
        norm = np.linalg.norm(n)
        if norm < 1e-9:
            continue
        n /= norm
        d = -n @ a
        count = int((np.abs(sample @ n + d) < threshold).sum())
        if count > best_count:
            best_n, best_d, best_count = n, d, count
    if best_n is None:
        raise SceneError("could not fit a table plane to the depth image")
    inl = pts[np.abs(pts @ best_n + best_d) < threshold]
    centroid = inl.mean(axis=0)
    _, _, vt = np.linalg.svd(inl - centroid, full_matrices=False)
    n = vt[2]
    d = -n @ centroid
    if d < 0:  # camera origin (0,0,0) must lie on the positive side: n . 0 + d > 0
        n, d = -n, -d
    return Plane(n=n, d=float(d), inliers=len(inl))


def table_frame(plane: Plane) -> np.ndarray:
    """T_world_camera with world z = the plane normal and the origin below the camera."""
    z = plane.n
    x = np.array([1.0, 0.0, 0.0]) - z * z[0]
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R_cw = np.stack([x, y, z])  # rows: world axes in camera coordinates
    origin_cam = -plane.d * z  # foot of the perpendicular from the camera
    T = np.eye(4)
    T[:3, :3] = R_cw
    T[:3, 3] = -R_cw @ origin_cam
    return T


def detect(
    depth_m: np.ndarray,
    camera: Camera,
    min_height: float = 0.008,
    min_pixels: int = 150,
    plane: Plane | None = None,
    max_height: float | None = None,
    rgb: np.ndarray | None = None,
) -> tuple[list[Detection], Plane]:
    """Instance masks of the items standing on the support plane (see
    ``ipack.perception.instances``) and that plane."""
    from ipack.perception.instances import segment_frame

    dets, ws = segment_frame(depth_m, camera, rgb, None, min_height, min_pixels, plane, max_height)
    return dets, ws.plane
