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


def main_blob(xy: np.ndarray, cell: float = 0.004) -> np.ndarray:
    """The points of the largest connected patch of the footprint (4 mm cells, 8-connected):
    drops stray points a few centimetres away (noise, mixed pixels)."""
    from scipy import ndimage

    ij = np.floor((xy - xy.min(axis=0)) / cell).astype(int)
    occ = np.zeros(tuple(ij.max(axis=0) + 1), bool)
    occ[ij[:, 0], ij[:, 1]] = True
    lab, n = ndimage.label(occ, structure=np.ones((3, 3)))
    if n <= 1:
        return xy
    counts = np.bincount(lab[ij[:, 0], ij[:, 1]], minlength=n + 1)
    return xy[lab[ij[:, 0], ij[:, 1]] == int(np.argmax(counts))]


def measure(points_w: np.ndarray, top_window: float = 0.015) -> Measured:
    """Footprint rectangle of the points' xy (outliers trimmed) and the height of their top:
    the median of the points within ``top_window`` below the 90th percentile of z (robust to
    depth noise, which a maximum is not)."""
    if len(points_w) < 10:
        raise ValueError("too few points to measure")
    z = points_w[:, 2]
    q90 = float(np.quantile(z, 0.9))
    height = float(np.median(z[z >= q90 - top_window]))
    L, W, yaw, centre = footprint(points_w[:, :2])
    ball = sphere_fit(points_w)
    if ball is not None and abs(ball[2] - ball[3]) < 0.25 * ball[3] and max(L, W) < 2.6 * ball[3]:
        d = 2 * ball[3]  # a ball resting on the table: its visible cap under-measures every side
        return Measured(dims=(d, d, d), centre=(ball[0], ball[1]), yaw=0.0, points=len(points_w))
    disc = circle_fit(points_w[:, :2])
    if disc is not None and L < 1.25 * W and 2 * disc[2] < 1.3 * L:
        d = max(2 * disc[2], L)  # an upright round item: the arc seen gives the radius
        return Measured(dims=(d, d, height), centre=(disc[0], disc[1]), yaw=0.0, points=len(points_w))
    return Measured(dims=(L, W, height), centre=centre, yaw=yaw, points=len(points_w))


def sphere_fit(p: np.ndarray) -> tuple[float, float, float, float] | None:
    """(cx, cy, cz, r) of a least-squares sphere through the points when they lie on one (median
    residual within max(3 mm, 6 % of r), 90th percentile within 15 % of r), else None."""
    if len(p) < 50:
        return None
    A = np.c_[2 * p, np.ones(len(p))]
    sol, *_ = np.linalg.lstsq(A, (p**2).sum(axis=1), rcond=None)
    c = sol[:3]
    r2 = float(sol[3] + c @ c)
    if r2 <= 0:
        return None
    r = float(np.sqrt(r2))
    res = np.abs(np.linalg.norm(p - c, axis=1) - r)
    if not 0.02 <= r <= 0.15 or np.median(res) > max(0.003, 0.06 * r) or np.quantile(res, 0.9) > 0.15 * r:
        return None
    return float(c[0]), float(c[1]), float(c[2]), r


def circle_fit(xy: np.ndarray) -> tuple[float, float, float] | None:
    """(cx, cy, r) of a circle through the footprint's outline (its convex hull, vertices and
    points along the edges) when the outline is round (median residual within 4 % of r, 80th
    percentile within 8 %), else None."""
    from scipy.spatial import ConvexHull, QhullError

    xy = main_blob(xy)
    if len(xy) < 30:
        return None
    try:
        hull = xy[ConvexHull(xy).vertices]
    except (QhullError, ValueError):
        return None
    if len(hull) < 8:
        return None
    nxt = np.roll(hull, -1, axis=0)  # points along the outline's edges too: a box's straight
    hull = np.concatenate([hull + t * (nxt - hull) for t in (0.0, 0.25, 0.5, 0.75)])  # sides fail
    A = np.c_[2 * hull, np.ones(len(hull))]
    sol, *_ = np.linalg.lstsq(A, (hull**2).sum(axis=1), rcond=None)
    c = sol[:2]
    r2 = float(sol[2] + c @ c)
    if r2 <= 0:
        return None
    r = float(np.sqrt(r2))
    res = np.abs(np.linalg.norm(hull - c, axis=1) - r)
    if not 0.01 <= r <= 0.15 or np.median(res) > 0.04 * r or np.quantile(res, 0.8) > 0.08 * r:
        return None
    return float(c[0]), float(c[1]), r


def footprint(xy: np.ndarray) -> tuple[float, float, float, tuple[float, float]]:
    """Minimum-area rectangle of the main patch of ``xy`` (0.5 % farthest points trimmed)."""
    xy = main_blob(xy)
    med = np.median(xy, axis=0)
    r = np.linalg.norm(xy - med, axis=1)
    return min_area_rect(xy[r <= np.quantile(r, 0.995) + 1e-9])


def occluding_edges(depth_m: np.ndarray, jump: float = 0.02) -> np.ndarray:
    """Pixels within 2 px of a depth discontinuity: where mixed (flying) pixels are, whose
    positions slide along the ray and would widen a footprint."""
    from scipy import ndimage

    d = np.where(depth_m > 0, depth_m, np.nan)
    hi = ndimage.maximum_filter(np.nan_to_num(d, nan=0.0), 5)
    lo = -ndimage.maximum_filter(-np.nan_to_num(d, nan=np.inf), 5)
    return (hi - lo > jump) & (depth_m > 0)


def _core(mask: np.ndarray, edge: np.ndarray) -> np.ndarray:
    """The mask less its occluding-edge pixels (unless that leaves too little)."""
    core = mask & ~edge
    return core if core.sum() >= max(30, 0.3 * mask.sum()) else mask


def _over(xy: np.ndarray, m: Measured, margin: float = 0.01) -> float:
    """Share of the points ``xy`` over the footprint rectangle of ``m``."""
    c, s = np.cos(m.yaw), np.sin(m.yaw)
    loc = (xy - np.array(m.centre)) @ np.array([[c, -s], [s, c]])
    inside = (np.abs(loc[:, 0]) <= m.dims[0] / 2 + margin) & (np.abs(loc[:, 1]) <= m.dims[1] / 2 + margin)
    return float(inside.mean()) if len(xy) else 0.0


def measure_instances(
    depth_m: np.ndarray, masks: list[np.ndarray], camera: Camera, T_world_camera: np.ndarray
) -> tuple[list[Measured | None], list[int | None]]:
    """Measure every mask; an item whose footprint lies over a lower item's footprint (and whose
    lowest points are not below that item's top) rests on it: its height is counted from that
    top. Returns the measurements and, per item, the index of the item it rests on."""
    cloud = camera.backproject(depth_m)
    R, t = T_world_camera[:3, :3], T_world_camera[:3, 3]
    edge = occluding_edges(depth_m)
    pts = [(lambda q: q[np.isfinite(q).all(axis=1)] @ R.T + t)(cloud[_core(m, edge)]) for m in masks]
    out: list[Measured | None] = [measure(p) if len(p) >= 10 else None for p in pts]
    on: list[int | None] = [None] * len(masks)
    tops = [m.dims[2] if m is not None else 0.0 for m in out]
    for a, ma in enumerate(list(out)):
        if ma is None:
            continue
        low = float(np.quantile(pts[a][:, 2], 0.05))
        below = [
            b
            for b, mb in enumerate(out)
            if b != a and mb is not None and tops[b] < tops[a] - 0.01 and low > tops[b] - 0.03
        ]
        below = [b for b in below if _over(pts[a][:, :2], out[b]) > 0.75]  # type: ignore[arg-type]
        below = [b for b in below if ma.dims[0] * ma.dims[1] < 1.2 * out[b].dims[0] * out[b].dims[1]]  # type: ignore[union-attr]
        if below:
            b = max(below, key=lambda k: tops[k])
            own = pts[a][pts[a][:, 2] > tops[b] + 0.01]  # not the support's top around its base
            mine = measure(own) if len(own) >= 10 else ma
            out[a] = Measured(
                dims=(mine.dims[0], mine.dims[1], ma.dims[2] - tops[b]),
                centre=mine.centre,
                yaw=mine.yaw,
                points=ma.points,
            )
            on[a] = b
    for a, sup in enumerate(on):  # a support extends at least under what rests on it
        if sup is not None and (mb := out[sup]) is not None:
            L, W, yaw, centre = footprint(np.concatenate([pts[sup][:, :2], pts[a][:, :2]]))
            out[sup] = Measured(dims=(L, W, mb.dims[2]), centre=centre, yaw=yaw, points=mb.points)
    return out, on
