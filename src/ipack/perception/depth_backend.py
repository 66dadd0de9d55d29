"""The classical ``depth`` detector: no weights. Fit the table plane in the point cloud
(RANSAC + least squares), keep what stands above it, split it into connected regions and
return one instance mask per region, with the table frame it found."""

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
) -> tuple[list[Detection], Plane]:
    """Instance masks of everything standing more than ``min_height`` (or 4 sigma of the
    table's depth noise, if larger) above the table."""
    from scipy import ndimage

    pts = camera.backproject(depth_m)
    flat = pts.reshape(-1, 3)
    plane = plane or fit_plane(flat)
    h = plane.height(pts)
    hv = h[np.isfinite(h)]
    near = hv[np.abs(hv) < 0.02]
    sigma = 1.4826 * float(np.median(np.abs(near - np.median(near)))) if len(near) else 0.0
    threshold = max(min_height, 4.0 * sigma)  # above the table's own depth noise
    fg = np.nan_to_num(h, nan=-1.0) > threshold
    if max_height is not None:  # ignore what hangs above, e.g. an arm or a lifted item
        fg &= np.nan_to_num(h, nan=np.inf) <= max_height
    fg = ndimage.binary_opening(fg, iterations=1)
    # split regions where depth jumps (touching items at different heights)
    jump = np.zeros_like(fg)
    hz = np.nan_to_num(h, nan=0.0)
    jump[:, 1:] |= np.abs(np.diff(hz, axis=1)) > 0.02
    jump[1:, :] |= np.abs(np.diff(hz, axis=0)) > 0.02
    labels, n = ndimage.label(fg & ~jump)
    out = []
    for k, sl in enumerate(ndimage.find_objects(labels), start=1):
        if sl is None:
            continue
        m = labels == k
        m = ndimage.binary_dilation(m, iterations=1) & fg  # give back the jump pixels
        if m.sum() < min_pixels:
            continue
        ys, xs = np.nonzero(m)
        out.append(
            Detection(mask=m, box=(int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1))
        )
    return out, plane
