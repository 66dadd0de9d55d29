"""Item geometry from a mask and depth: oriented footprint extents on the table, height above
it, centre and yaw (world frame: table plane z = 0, z up)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ipack.perception.camera import Camera


@dataclass(frozen=True)
class Measured:
    """Footprint extents (l >= w) and height in metres, centre (x, y) and yaw (rad) of l."""

    dims: tuple[float, float, float]
    centre: tuple[float, float]
    yaw: float
    points: int


def world_points(
    depth_m: np.ndarray, mask: np.ndarray, camera: Camera, T_world_camera: np.ndarray
) -> np.ndarray:
    """(N, 3) world points of the mask's valid depth pixels."""
    pts = camera.backproject(depth_m)[mask]
    pts = pts[np.isfinite(pts).all(axis=1)]
    return pts @ T_world_camera[:3, :3].T + T_world_camera[:3, 3]


def min_area_rect(xy: np.ndarray) -> tuple[float, float, float, tuple[float, float]]:
    """(length, width, yaw of the length axis, centre) of the smallest enclosing rectangle."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = xy[ConvexHull(xy).vertices]
    except (QhullError, ValueError):
        hull = xy
    best = None
    for i in range(len(hull)):
        e = hull[(i + 1) % len(hull)] - hull[i]
        if np.linalg.norm(e) < 1e-12:
            continue
        a = np.arctan2(e[1], e[0])
        c, s = np.cos(a), np.sin(a)
        r = hull @ np.array([[c, -s], [s, c]])
        lo, hi = r.min(axis=0), r.max(axis=0)
        area = float(np.prod(hi - lo))
        if best is None or area < best[0]:
            mid = (lo + hi) / 2
            centre = np.array([[c, -s], [s, c]]) @ mid
            best = (area, hi - lo, a, centre)
    if best is None:
        return 0.0, 0.0, 0.0, (float(xy[:, 0].mean()), float(xy[:, 1].mean()))
    _, ext, a, centre = best
    if ext[1] > ext[0]:
        ext, a = ext[::-1], a + np.pi / 2
    a = (a + np.pi / 2) % np.pi - np.pi / 2
    return float(ext[0]), float(ext[1]), float(a), (float(centre[0]), float(centre[1]))


def measure(points_w: np.ndarray, top_window: float = 0.015) -> Measured:
    """Footprint rectangle of the points' xy (outliers trimmed) and the height of their top:
    the median of the points within ``top_window`` below the 90th percentile of z (robust to
    depth noise, which a maximum is not)."""
    if len(points_w) < 10:
        raise ValueError("too few points to measure")
    z = points_w[:, 2]
    q90 = float(np.quantile(z, 0.9))
    height = float(np.median(z[z >= q90 - top_window]))
    xy = points_w[:, :2]
    med = np.median(xy, axis=0)
    r = np.linalg.norm(xy - med, axis=1)
    xy = xy[r <= np.quantile(r, 0.995) + 1e-9]
    L, W, yaw, centre = min_area_rect(xy)
    return Measured(dims=(L, W, height), centre=centre, yaw=yaw, points=len(points_w))
