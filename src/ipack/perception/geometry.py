"""Item geometry from a mask and depth: oriented footprint extents on the table, height above
it, centre and yaw (world frame: table plane z = 0, z up)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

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
    e = np.roll(hull, -1, axis=0) - hull
    ok = np.linalg.norm(e, axis=1) >= 1e-12
    if not ok.any():
        return 0.0, 0.0, 0.0, (float(xy[:, 0].mean()), float(xy[:, 1].mean()))
    a = np.arctan2(e[ok, 1], e[ok, 0])  # every hull edge's direction at once
    c, s = np.cos(a), np.sin(a)
    R = np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (E, 2, 2)
    r = hull[None] @ R
    lo, hi = r.min(axis=1), r.max(axis=1)
    k = int(np.argmin(np.prod(hi - lo, axis=1)))  # the first smallest area
    centre = R[k] @ ((lo[k] + hi[k]) / 2)
    ext, yaw = hi[k] - lo[k], float(a[k])
    if ext[1] > ext[0]:
        ext, yaw = ext[::-1], yaw + np.pi / 2
    yaw = (yaw + np.pi / 2) % np.pi - np.pi / 2
    return float(ext[0]), float(ext[1]), float(yaw), (float(centre[0]), float(centre[1]))


def main_blob(xy: np.ndarray, cell: float = 0.004) -> np.ndarray:
    """The points of the large connected patches of the footprint (4 mm cells, 8-connected; a
    patch of at least a quarter of the largest): drops stray points a few centimetres away
    (noise, mixed pixels), keeps the pieces of a ring (a support's top around what is on it)."""
    from scipy import ndimage

    ij = np.floor((xy - xy.min(axis=0)) / cell).astype(int)
    occ = np.zeros(tuple(ij.max(axis=0) + 1), bool)
    occ[ij[:, 0], ij[:, 1]] = True
    lab, n = ndimage.label(occ, structure=np.ones((3, 3)))
    if n <= 1:
        return xy
    counts = np.bincount(lab[ij[:, 0], ij[:, 1]], minlength=n + 1)
    counts[0] = 0
    big = counts >= 0.25 * counts.max()  # the pieces of a support's top ring around what is on it
    return xy[big[lab[ij[:, 0], ij[:, 1]]]]


def top_height(z: np.ndarray, top_window: float = 0.015, share: float = 0.08) -> float:
    """The height of an item's top: the highest level (``top_window`` wide) that holds at least
    ``share`` of the points (a top face; the side walls spread over every level, and a few
    points of something standing on it or mixed pixels above it hold no level), refined to the
    median of the points within ``top_window`` of it until it settles (the level's mode);
    without such a level, the median of the points within ``top_window`` below the 90th
    percentile (robust to depth noise, which a maximum is not)."""
    zs = np.sort(z)
    lo = np.searchsorted(zs, zs - top_window / 2)
    hi = np.searchsorted(zs, zs + top_window / 2, side="right")
    full = np.nonzero(hi - lo >= max(share * len(zs), 10))[0]
    if len(full):
        c = float(np.median(zs[lo[full[-1]] : hi[full[-1]]]))
        for _ in range(5):  # to the level's mode: with strong noise its upper edge is the dense end
            a, b = np.searchsorted(zs, c - top_window), np.searchsorted(zs, c + top_window)
            c = float(np.median(zs[a:b]))
        return c
    q90 = float(np.quantile(z, 0.9))
    return float(np.median(z[z >= q90 - top_window]))


def measure(points_w: np.ndarray, top_window: float = 0.015) -> Measured:
    """Footprint rectangle of the points' xy (outliers trimmed), the height of their top
    (``top_height``), or a ball / an upright round item when the points fit one."""
    if len(points_w) < 10:
        raise ValueError("too few points to measure")
    height = top_height(points_w[:, 2], top_window)
    L, W, yaw, centre = footprint(points_w[:, :2])
    roundish = max(L, W) <= 0.32 and L < 1.8 * W  # a ball's visible cap projects to a round patch
    ball = (resting_ball_fit(points_w) or sphere_fit(points_w)) if roundish else None
    if ball is not None and not crown_seen(points_w, *ball):
        ball = None
    if ball is not None and abs(ball[2] - ball[3]) < 0.25 * ball[3] and max(L, W) < 2.6 * ball[3]:
        d = 2 * ball[3]  # a ball resting on the table: its visible cap under-measures every side
        return Measured(dims=(d, d, d), centre=(ball[0], ball[1]), yaw=0.0, points=len(points_w))
    # (a can on its side: no wider than its diameter, about its height, and longer)
    side = W <= 1.25 * height + 0.005 <= L + 0.005
    lying = lying_cylinder_fit(points_w, L, W, yaw, centre) if side else None
    if lying is not None:  # a can or bottle on its side: the arc seen gives the diameter
        off, r = lying
        cx, cy = centre[0] - np.sin(yaw) * off, centre[1] + np.cos(yaw) * off
        return Measured(dims=(L, 2 * r, 2 * r), centre=(float(cx), float(cy)), yaw=yaw, points=len(points_w))
    disc = circle_fit(points_w[:, :2])
    # (or seen in part, its footprint oblong: the circle spans its length, as the chord of
    # more than half a disc does, the footprint is at least half as deep as long (deeper
    # than the radius: more than half a disc; an arc-shaped item follows a circle too) and
    # the outline fills at most PART_FILL of its rectangle: a tin beside the can on it,
    # 106 x 65 mm on a 98 mm circle, fills 0.76)
    part = (
        disc is not None
        and 0.5 * L <= W < 0.8 * L
        and 2 * disc[2] >= 0.85 * L
        and circle_fit(points_w[:, :2], PART_FILL) is not None
    )
    if disc is not None and (L < 1.25 * W or part) and 2 * disc[2] < 1.3 * L:
        d = max(2 * disc[2], L)  # an upright round item: the arc seen gives the radius
        return Measured(dims=(d, d, height), centre=(disc[0], disc[1]), yaw=0.0, points=len(points_w))
    arc = arc_fit(points_w[:, :2]) if L <= 0.34 else None
    if arc is not None and 0.9 * L <= 2 * arc[2] <= 1.5 * L:
        d = 2 * arc[2]  # a round item seen in part: the visible arc gives the whole circle
        return Measured(dims=(d, d, height), centre=(arc[0], arc[1]), yaw=0.0, points=len(points_w))
    return Measured(dims=(L, W, height), centre=centre, yaw=yaw, points=len(points_w))


def lying_cylinder_fit(
    p: np.ndarray, L: float, W: float, yaw: float, centre: tuple[float, float]
) -> tuple[float, float] | None:
    """(offset across the footprint's length axis, radius) of a cylinder lying on the table
    along that axis (its axis r above the table; robust least squares on the cross-section
    of the points away from its ends, which are flat discs) when the points lie on it: a can
    or bottle on its side. Its visible points cover only the side facing the camera and the
    top, so its footprint is short of the diameter (0.5-0.8 of it on the bench's cans) and
    its top, the crown, is often lost to dropout. Accepted where the median residual is
    within max(3 mm, 8 % of r) and the 90th percentile within 25 % of r, the points that close
    to the circle span 70 degrees of it or more (a box's flat top on a circle through its
    crown spans under 50), those near the axis reach 2 r (within max(5 mm, 10 %)) and those
    0.55-0.8 r from it lie 0.12 r lower (a cap falls away; a flat top does not), the footprint
    is no wider than the diameter (+ max(5 mm, 10 % of r); an upright tin's is wider than
    twice its fitted radius) and at least as long. Else None."""
    from scipy.optimize import least_squares

    if len(p) < 50:
        return None
    c, s = np.cos(yaw), np.sin(yaw)
    rel = p[:, :2] - np.array(centre)
    u, v, z = rel @ np.array([c, s]), rel @ np.array([-s, c]), p[:, 2]
    mid = np.abs(u) < L / 2 - 0.01  # not its end faces
    if mid.sum() < 50:
        return None
    v, z = v[mid], z[mid]
    if len(v) > 800:
        pick = np.random.default_rng(0).choice(len(v), 800, replace=False)
        v, z = v[pick], z[pick]
    top = float(np.quantile(z, 0.95))

    def res(x: np.ndarray) -> np.ndarray:
        return np.hypot(v - x[0], z - x[1]) - x[1]

    start = [float(np.median(v[z > top - 0.005])), max(top / 2, 0.01)]
    try:
        sol = least_squares(res, start, loss="soft_l1", f_scale=0.003, max_nfev=50)
    except ValueError:
        return None
    v0, r = float(sol.x[0]), float(sol.x[1])
    if not 0.015 <= r <= 0.08 or L < 2 * r or W > 2 * r + max(0.005, 0.1 * r):
        return None
    e = np.abs(res(sol.x))
    if np.median(e) > max(0.003, 0.08 * r) or np.quantile(e, 0.9) > 0.25 * r:
        return None
    if np.ptp(z) < 0.8 * r or float(np.quantile(z, 0.9) - np.quantile(z, 0.1)) < 0.4 * r:
        return None
    rho = np.abs(v - v0)
    crown, ring = z[rho < 0.4 * r], z[(rho > 0.55 * r) & (rho < 0.8 * r) & (z > r)]
    if len(crown) < 0.05 * len(z) or float(np.median(crown)) < 2 * r - max(0.005, 0.1 * r):
        return None
    if len(ring) < 10 or float(np.median(crown) - np.median(ring)) < 0.12 * r:
        return None
    on = e < max(0.003, 0.08 * r)
    if on.sum() < 10:
        return None
    ang = np.degrees(np.arctan2(v[on] - v0, z[on] - r))  # 0 at the crown
    if float(np.quantile(ang, 0.95) - np.quantile(ang, 0.05)) < 70:
        return None
    return v0, r


def resting_ball_fit(p: np.ndarray) -> tuple[float, float, float, float] | None:
    """(cx, cy, r, r) of a ball resting on the table (centre r above z = 0) through the points
    (robust least squares; a visible cap alone pins the radius poorly, the table contact does
    not), when they lie on it: median residual within max(3 mm, 6 % of r), 90th percentile
    within max(6 mm, 15 % of r), the points rise over at least 0.8 r (their middle 80 % over
    0.4 r: a cap, not a flat top seen from above) and the crown is seen
    (the points near the axis reach 2 r: a can's flat top or a tin under a can do not). Else None."""
    from scipy.optimize import least_squares

    if len(p) < 50 or np.ptp(p[:, 2]) < 0.016:
        return None
    q = p if len(p) <= 600 else p[np.random.default_rng(0).choice(len(p), 600, replace=False)]
    xy0 = np.median(q[:, :2], axis=0)
    r0 = max(float(np.quantile(q[:, 2], 0.95)) / 2, 0.02)

    def res(x: np.ndarray) -> np.ndarray:
        return np.linalg.norm(q - np.array([x[0], x[1], x[2]]), axis=1) - x[2]

    def jac(x: np.ndarray) -> np.ndarray:
        v = q - np.array([x[0], x[1], x[2]])
        u = v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-12)
        return np.c_[-u[:, 0], -u[:, 1], -u[:, 2] - 1.0]

    try:
        sol = least_squares(res, [xy0[0], xy0[1], r0], jac, loss="soft_l1", f_scale=0.003, max_nfev=50)
    except ValueError:
        return None
    cx, cy, r = (float(v) for v in sol.x)
    e = np.abs(res(sol.x))
    spread = float(np.quantile(q[:, 2], 0.9) - np.quantile(q[:, 2], 0.1))
    if not 0.02 <= r <= 0.15 or np.ptp(q[:, 2]) < 0.8 * r or spread < 0.4 * r:  # a cap, not a flat top
        return None
    if np.median(e) > max(0.003, 0.06 * r) or np.quantile(e, 0.9) > max(0.006, 0.15 * r):
        return None
    return (cx, cy, r, r) if crown_seen(q, cx, cy, r, r) else None


def crown_seen(p: np.ndarray, cx: float, cy: float, cz: float, r: float) -> bool:
    """The points near the ball's vertical axis reach its top (cz + r) and those 0.55-0.8 r from
    the axis lie lower (by 0.12 r; a sphere's by 0.24 r): a ball's crown, not a can's flat top
    nor a tin whose middle a can on it hides."""
    rho = np.hypot(p[:, 0] - cx, p[:, 1] - cy)
    top = p[rho < 0.4 * r, 2]
    if len(top) < 0.05 * len(p) or float(np.median(top)) < cz + r - max(0.005, 0.1 * r):
        return False
    ring = p[(rho > 0.55 * r) & (rho < 0.8 * r) & (p[:, 2] > cz), 2]  # the cap falls away from the crown
    return len(ring) < 10 or float(np.median(top) - np.median(ring)) >= 0.12 * r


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
    if float(np.quantile(p[:, 2], 0.9) - np.quantile(p[:, 2], 0.1)) < 0.4 * r:  # a flat top, not a cap
        return None
    return float(c[0]), float(c[1]), float(c[2]), r


ROUND_FILL = 0.94  # a disc fills pi/4 of its smallest rectangle (0.77-0.92 seen), a box ~1 (0.96-0.99)
PART_FILL = 0.88  # more than half a disc seen: 0.76-0.82 on the dev frames, a small noisy box 0.93


def circle_fit(xy: np.ndarray, max_fill: float | None = None) -> tuple[float, float, float] | None:
    """(cx, cy, r) of a circle through the footprint's outline (its convex hull, vertices and
    points along the edges) when the outline is round (median residual within 4 % of r, 80th
    percentile within 8 %) and does not fill its smallest rectangle (the hull's area under
    ``max_fill``, default ``ROUND_FILL``, of it: a box whose far corners noise rounds off can
    pass the residual test, 172 x 149 mm as a 204 mm disc), else None."""
    from scipy.spatial import ConvexHull, QhullError

    xy = main_blob(xy)
    if len(xy) < 30:
        return None
    try:
        ch = ConvexHull(xy)
    except (QhullError, ValueError):
        return None
    hull = xy[ch.vertices]
    if len(hull) < 8:
        return None
    L, W, _, _ = min_area_rect(hull)
    if ch.volume >= (ROUND_FILL if max_fill is None else max_fill) * L * W:  # (a 2D hull's volume: its area)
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


def _outline(xy: np.ndarray, step: float = 0.0015) -> np.ndarray | None:
    """Points every ``step`` metres along the convex hull of ``xy``, in order."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        hull = xy[ConvexHull(xy).vertices]
    except (QhullError, ValueError):
        return None
    nxt = np.roll(hull, -1, axis=0)
    seg = np.linalg.norm(nxt - hull, axis=1)
    n = np.where(seg > 0, np.ceil(seg / step), 0).astype(int)  # points per edge (np.arange's count)
    if not n.sum():
        return None
    e = np.repeat(np.arange(len(hull)), n)  # all edges at once
    i = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    t = (i * step) / np.maximum(seg, 1e-12)[e]
    return hull[e] + t[:, None] * (nxt - hull)[e]


def _circle(p: np.ndarray) -> tuple[np.ndarray, float] | None:
    A = np.c_[2 * p, np.ones(len(p))]
    sol, *_ = np.linalg.lstsq(A, (p**2).sum(axis=1), rcond=None)
    r2 = float(sol[2] + sol[:2] @ sol[:2])
    return (sol[:2], float(np.sqrt(r2))) if r2 > 0 else None


def _longest_runs(flags: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(length, end index) of the longest cyclic run of True in each row of ``flags`` (R, P)."""
    R, P = flags.shape
    f = np.concatenate([flags, flags], axis=1)
    idx = np.arange(2 * P)
    last_false = np.maximum.accumulate(np.where(f, -1, idx), axis=1)
    run = np.minimum(idx - last_false, P)
    end = run.argmax(axis=1)
    return run[np.arange(R), end], end % P


def _arc(p: np.ndarray, c: np.ndarray, r: float) -> np.ndarray:
    """Indices of the longest stretch of the outline ``p`` within the arc tolerance of a circle."""
    ok = np.abs(np.linalg.norm(p - c, axis=1) - r) < max(0.002, 0.04 * r)
    n, end = _longest_runs(ok[None])
    return (int(end[0]) - np.arange(int(n[0]))[::-1]) % len(p)


def arc_fit(xy: np.ndarray, min_arc_deg: float = 120.0) -> tuple[float, float, float] | None:
    """(cx, cy, r) of an upright round item seen in part (an occluded can, a tin under the can
    on it, a can whose top dropped out): a contiguous stretch of the footprint's outline over at
    least ``min_arc_deg`` degrees lies on a circle (within max(2 mm, 4 % of r)) and the rest of
    the outline lies inside it (97 % within max(4 mm, 10 % of r)). Straight sides (a box)
    never follow a circle that far. Candidate circles: 150 random outline triples at once."""
    xy = main_blob(xy)
    if len(xy) < 30:
        return None
    p = _outline(xy)
    if p is None or len(p) < 20:
        return None
    tri = p[np.random.default_rng(0).integers(0, len(p), (150, 3))]
    a, b, c3 = tri[:, 0], tri[:, 1], tri[:, 2]  # circumcircles in closed form
    d = 2 * (a[:, 0] * (b[:, 1] - c3[:, 1]) + b[:, 0] * (c3[:, 1] - a[:, 1]) + c3[:, 0] * (a[:, 1] - b[:, 1]))
    ok = np.abs(d) > 1e-12
    a, b, c3, d = a[ok], b[ok], c3[ok], d[ok]
    sa, sb, sc = (a**2).sum(1), (b**2).sum(1), (c3**2).sum(1)
    ux = (sa * (b[:, 1] - c3[:, 1]) + sb * (c3[:, 1] - a[:, 1]) + sc * (a[:, 1] - b[:, 1])) / d
    uy = (sa * (c3[:, 0] - b[:, 0]) + sb * (a[:, 0] - c3[:, 0]) + sc * (b[:, 0] - a[:, 0])) / d
    cen = np.stack([ux, uy], 1)
    rad = np.linalg.norm(a - cen, axis=1)
    keep = (rad >= 0.01) & (rad <= 0.15)
    if not keep.any():
        return None
    cen, rad = cen[keep], rad[keep]
    dist = np.linalg.norm(p[None] - cen[:, None], axis=2)
    runs, _ = _longest_runs(np.abs(dist - rad[:, None]) < np.maximum(0.002, 0.04 * rad)[:, None])
    k = int(runs.argmax())
    n_run, c, r = int(runs[k]), cen[k], float(rad[k])
    for _ in range(2):  # refine on the arc (kept only if the arc does not shrink)
        run = _arc(p, c, r)
        fit = _circle(p[run]) if len(run) >= 10 else None
        if fit is None or len(_arc(p, *fit)) < n_run:
            break
        n_run, (c, r) = len(_arc(p, *fit)), fit
    res = np.linalg.norm(p - c, axis=1) - r
    run = _arc(p, c, r)
    ang = np.unwrap(np.arctan2(*(p[run] - c).T[::-1]))
    if not 0.01 <= r <= 0.15 or len(run) < 10 or np.degrees(np.ptp(ang)) < min_arc_deg:
        return None
    if np.quantile(res, 0.97) > max(0.004, 0.1 * r):  # the outline bulges out of the circle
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


def _not_larger(top: Measured, support: Measured) -> bool:
    """The item on top is not larger than its support (by footprint area, or by length where
    the support is seen in part: a tin's crescent under a can)."""
    return (
        top.dims[0] * top.dims[1] < 1.2 * support.dims[0] * support.dims[1]
        or top.dims[0] <= support.dims[0] + 0.01
    )


def _top_beside(p: np.ndarray, m: Measured) -> float:
    """The top of the points ``p`` outside the footprint of ``m`` (a support's top beside what
    stands on it: the base of the item on it, in the support's mask, lifts the top there)."""
    c, s = np.cos(m.yaw), np.sin(m.yaw)
    loc = (p[:, :2] - np.array(m.centre)) @ np.array([[c, -s], [s, c]])
    out = (np.abs(loc[:, 0]) > m.dims[0] / 2 + 0.005) | (np.abs(loc[:, 1]) > m.dims[1] / 2 + 0.005)
    return top_height(p[out, 2] if out.sum() >= 30 else p[:, 2])


def _above(p: np.ndarray, top: float, m: Measured, memo: dict[bytes, Measured] | None = None) -> Measured:
    """``m`` measured from the points of ``p`` above ``top`` only (a support's ring taken
    into the mask of the item on it would widen it)."""
    own = p[p[:, 2] > top + 0.01]
    return measure_memo(own, memo) if len(own) >= 10 else m


def measure_memo(points_w: np.ndarray, memo: dict[bytes, Measured] | None) -> Measured:
    """``measure``, looked up in ``memo`` (keyed by a digest of the points) where given: the
    second measurement of a frame's masks (after pixels moved between an item and its
    support) meets the unchanged masks' points again."""
    if memo is None:
        return measure(points_w)
    import hashlib

    p = np.ascontiguousarray(points_w)
    key = hashlib.blake2b(p.tobytes(), digest_size=16).digest() + str(p.shape).encode()
    if key not in memo:
        memo[key] = measure(p)
    return memo[key]


def _in_round_support(p: np.ndarray, support: np.ndarray, top: float) -> bool:
    """The points ``p`` above ``top`` (the support's top beside the item: what is not the
    support's ring in the item's mask) lie within the circle of a round support seen in part
    (a tin seen only as a crescent or ring around the can on it: its footprint rectangle is the
    sliver, its outline still follows the circle)."""
    return len(support) >= 30 and _in_circle(p, top, lambda: arc_fit(support[:, :2]))


def _in_circle(p: np.ndarray, top: float, arc: Callable[[], tuple[float, float, float] | None]) -> bool:
    """75 % of the points ``p`` above ``top`` + 1 cm lie within the circle ``arc()`` (+5 mm);
    ``arc`` is called only where there are such points to judge (a fit that may be cached)."""
    own = p[p[:, 2] > top + 0.01, :2]
    if len(own) < 10:
        return False
    fit = arc()
    if fit is None:
        return False
    cx, cy, r = fit
    inside = np.linalg.norm(own - np.array([cx, cy]), axis=1) <= r + 0.005
    return float(inside.mean()) > 0.75


ON_TOP_ANGLE = 180.0  # degrees around an item that a support it sits on shows its top


def _base_and_ring(
    p: np.ndarray, support: np.ndarray, top: float
) -> tuple[float, np.ndarray, np.ndarray] | None:
    """The lowest points of the item of points ``p`` (its 5 % height and what lies within 1 cm
    of it) and the support's points at its top, or None where either is too few to judge or
    the item's base is not well above the table (3 cm)."""
    low = float(np.quantile(p[:, 2], 0.05))
    base = p[p[:, 2] < low + 0.01]
    ring = support[support[:, 2] > top - 0.01]
    if len(base) < 10 or len(ring) < 20 or low < 0.03:
        return None
    return low, base, ring


def _lies_over(p: np.ndarray, support: np.ndarray, top: float, m: Measured) -> bool:
    """The item of points ``p`` lies over the support's footprint rectangle ``m``: 75 % of its
    points within 1 cm of it, or 40 % within 1 cm of it and 25 % 1 cm inside it where its lowest
    points sit on the support's top (median 3D distance to the support's points at its top under
    2 cm): a support seen in part (the rest hidden by what stands on it, by an item in front or
    by dropout on a dark top) has a short rectangle, and two items standing side by side do not
    overlap in plan (the tall box of a touching pair behind the lower one, which hides its feet,
    has its front face on that box's edge and nothing 1 cm inside it)."""
    from scipy.spatial import cKDTree

    share = _over(p[:, :2], m)
    if share > 0.75:
        return True
    if share <= 0.4 or _over(p[:, :2], m, -0.01) <= 0.25:
        return False
    seen = _base_and_ring(p, support, top)
    return seen is not None and float(np.median(cKDTree(seen[2]).query(seen[1])[0])) < 0.02


def _band_support(p: np.ndarray, support: np.ndarray, top: float) -> bool:
    """The item of points ``p`` stands on a support seen only as a band around its base (a
    tin's ring in front of the can on it, the rest hidden by the can): the item's lowest points
    are well above the table and near the support's top (median 3D distance to its points
    within 2.5 cm: the corner where they meet has no clean depth) and the support's top points
    lie in plan within 2.5 cm of the item's points (90 %; the top of a lower item in front of
    an item whose feet it hides spreads over its whole depth, a gap away)."""
    from scipy.spatial import cKDTree

    seen = _base_and_ring(p, support, top)
    if seen is None:
        return False
    _, base, ring = seen
    if float(np.median(cKDTree(ring).query(base)[0])) > 0.025:
        return False
    return float(np.quantile(cKDTree(p[:, :2]).query(ring[:, :2])[0], 0.9)) < 0.025


def _on_top(p: np.ndarray, support: np.ndarray, top: float) -> bool:
    """The lowest points of ``p`` sit on the support's top: well above the table, at that top
    (within 1.5 cm), touching its points (median 3D distance under 1 cm), and that top is seen
    on more than half the angle around the item (10-degree sectors about its plan centre). A
    support seen in part (the item on it hides the rest) has a short footprint; a taller item
    beside a lower one it touches has that top on one side only (under 180 degrees)."""
    from scipy.spatial import cKDTree

    seen = _base_and_ring(p, support, top)
    if seen is None or abs(seen[0] - top) > 0.015:
        return False
    _, base, ring = seen
    if float(np.median(cKDTree(ring).query(base)[0])) >= 0.01:
        return False
    c = np.median(p[:, :2], axis=0)
    sectors = np.unique(np.floor(np.degrees(np.arctan2(ring[:, 1] - c[1], ring[:, 0] - c[0])) / 10.0))
    return 10 * len(sectors) > ON_TOP_ANGLE


THIN = 0.04  # m: an item this low is seen from above: its pixels without depth lie on its top


def _with_holes(
    m: Measured, mask: np.ndarray, depth_m: np.ndarray, camera: Camera, T: np.ndarray, pts: np.ndarray
) -> Measured:
    """A thin item's length with its pixels that have no depth (dropout on a dark or shiny top
    cuts it short) placed where their rays meet the plane half its height up (within half the
    height of the true place for any view), when they are at least 10 % of its mask: those
    along its length axis, within its measured width (holes at its sides are the stereo
    occlusion band and edge pixels), extend it along the axis."""
    holes = mask & ~(depth_m > 0)
    if holes.sum() < 0.1 * mask.sum() or len(pts) < 10:
        return m
    rays = camera.rays()[holes] @ T[:3, :3].T  # world directions
    ok = rays[:, 2] < -1e-6  # rays going down
    t = (0.5 * m.dims[2] - T[2, 3]) / np.where(ok, rays[:, 2], -1.0)
    xy = (T[:3, 3] + t[:, None] * rays)[ok, :2]
    c, s = np.cos(m.yaw), np.sin(m.yaw)
    axis, side = np.array([c, s]), np.array([-s, c])
    u, v = (xy - np.array(m.centre)) @ axis, (xy - np.array(m.centre)) @ side
    u = u[(np.abs(v) <= m.dims[1] / 2 + 0.003) & (np.abs(u) <= m.dims[0] / 2 + 0.1)]
    if len(u) < 10:
        return m
    lo, hi = min(-m.dims[0] / 2, float(np.quantile(u, 0.01))), max(m.dims[0] / 2, float(np.quantile(u, 0.99)))
    if hi - lo <= m.dims[0] + 0.003:
        return m
    centre = np.array(m.centre) + (lo + hi) / 2 * axis
    dims = (hi - lo, m.dims[1], m.dims[2])
    return Measured(dims=dims, centre=(float(centre[0]), float(centre[1])), yaw=m.yaw, points=m.points)


def measure_instances(
    depth_m: np.ndarray,
    masks: list[np.ndarray],
    camera: Camera,
    T_world_camera: np.ndarray,
    prior: dict[int, tuple[int, float]] | None = None,
    memo: dict[bytes, Measured] | None = None,
) -> tuple[list[Measured | None], list[int | None]]:
    """Measure every mask; an item whose footprint lies over a lower item's footprint (or
    within the circle of a round one seen in part), and whose lowest points are not below that
    item's top measured beside the item, rests on it: its height is counted from that top.
    ``prior``: item -> (support, support's top) found before the masks were refined (pixels
    handed to the support can hide the signs); such a support is kept where it is still lower.
    ``memo``: measurements of point sets already measured (shared by the calls of one frame).
    Returns the measurements and, per item, the index of the item it rests on."""
    cloud = camera.backproject(depth_m)
    R, t = T_world_camera[:3, :3], T_world_camera[:3, 3]
    edge = occluding_edges(depth_m)
    pts = [(lambda q: q[np.isfinite(q).all(axis=1)] @ R.T + t)(cloud[_core(m, edge)]) for m in masks]
    out: list[Measured | None] = [measure_memo(p, memo) if len(p) >= 10 else None for p in pts]
    for k, m in enumerate(out):
        if m is not None and m.dims[2] < THIN:
            out[k] = _with_holes(m, masks[k], depth_m, camera, T_world_camera, pts[k])
    on: list[int | None] = [None] * len(masks)
    tops = [m.dims[2] if m is not None else 0.0 for m in out]
    arcs: dict[int, tuple[float, float, float] | None] = {}  # a support's arc, fitted once

    def arc_of(b: int) -> tuple[float, float, float] | None:
        if b not in arcs:
            arcs[b] = arc_fit(pts[b][:, :2])
        return arcs[b]

    for a, ma in enumerate(list(out)):
        if ma is None:
            continue
        # (only a lower item can be a support: the others' tops beside it are not needed)
        top_of = {
            b: _top_beside(pts[b], ma)
            for b, mb in enumerate(out)
            if b != a and mb is not None and tops[b] < tops[a]
        }
        # a support's top beside the item is below the item's top and its base, and the support
        # as a whole is not taller than the item (a can whose mask took in some of the tin
        # under it rests on the tin, not the tin on the can)
        # (or within the circle of a round support seen in part, whose ring its mask may have
        # taken in down the support's side: a few more of its points may lie below that top)
        low12 = float(np.quantile(pts[a][:, 2], 0.12))
        below = [b for b, tb in top_of.items() if tb < tops[a] - 0.01 and tops[b] < tops[a]]
        # (its mask may hold some of the support's side below that top: dark or shiny faces
        # with no edge between them; 12 % of its points may lie lower)
        over = [
            b
            for b in below
            if low12 > top_of[b] - 0.03
            and _lies_over(pts[a], pts[b], top_of[b], out[b])  # type: ignore[arg-type]
            and _not_larger(_above(pts[a], top_of[b], ma, memo), out[b])  # type: ignore[arg-type]
        ]
        # within the circle of a round support: not larger than it by that test itself (its
        # footprint rectangle, the crescent seen, may be smaller than what stands on it)
        below = over + [
            b
            for b in below
            if b not in over
            and low12 > top_of[b] - 0.03
            and (
                (len(pts[b]) >= 30 and _in_circle(pts[a], top_of[b], partial(arc_of, b)))
                or _band_support(pts[a], pts[b], top_of[b])
                or (_over(pts[a][:, :2], out[b]) > 0.5 and _on_top(pts[a], pts[b], top_of[b]))  # type: ignore[arg-type]
            )
        ]
        if prior and a in prior and out[prior[a][0]] is not None:
            b, tb = prior[a]  # (its top as first measured: the pixels handed over since lower it)
            if b in below or (not below and tb < tops[a] - 0.01 and tops[b] < tops[a]):
                below, top_of[b] = [b], min(tb, tops[b])
        if below:
            b = max(below, key=lambda k: top_of[k])
            tb = top_of[b]
            own = pts[a][pts[a][:, 2] > tb + 0.01]  # not the support's top around its base
            mine = measure_memo(own, memo) if len(own) >= 10 else ma
            out[a] = Measured(
                dims=(mine.dims[0], mine.dims[1], ma.dims[2] - tb),
                centre=mine.centre,
                yaw=mine.yaw,
                points=ma.points,
            )
            on[a] = b
            if tb < tops[b] - 0.005 and (mb := out[b]) is not None:  # its top was lifted by a's base
                out[b] = Measured(
                    dims=(mb.dims[0], mb.dims[1], tb), centre=mb.centre, yaw=mb.yaw, points=mb.points
                )
                tops[b] = tb
    for a, sup in enumerate(on):  # a support extends at least under what rests on it
        if sup is not None and (mb := out[sup]) is not None:
            both = np.concatenate([pts[sup][:, :2], pts[a][:, :2]])
            L, W, yaw, centre = footprint(both)
            if L > mb.dims[0] + 0.005 or W > mb.dims[1] + 0.005:  # (a disc fit already covers it)
                arc = arc_fit(both) if L <= 0.34 else None  # a tin seen in part around the can on it
                if arc is not None and 0.9 * L <= 2 * arc[2] <= 1.5 * L:
                    L, W, yaw, centre = 2 * arc[2], 2 * arc[2], 0.0, (arc[0], arc[1])
                out[sup] = Measured(dims=(L, W, mb.dims[2]), centre=centre, yaw=yaw, points=mb.points)
    return out, on
