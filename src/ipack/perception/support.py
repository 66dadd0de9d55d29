"""The workspace: the support plane the items stand on, its own extent, and what stands on it.

Several planes are fitted (sequential RANSAC); the horizontal ones are candidates. The floor is
often the largest, so the support plane is the candidate with the most item-sized things
standing on it within its extent (a table on the floor is too tall and too large to count as
an item of the floor). Structures above the plane but outside its extent (a robot base, a
chair, a second table) or taller than ``max_height`` are left out with a warning.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ipack.errors import SceneError
from ipack.perception.camera import Camera
from ipack.perception.depth_backend import Plane, table_frame

ITEM_MAX_HEIGHT = 0.45  # m: taller than this above a plane is not an item standing on it
ITEM_MAX_SIDE = 0.6  # m: wider than this is furniture, not an item (for choosing the plane)
EXTENT_MARGIN = 0.015  # m: items may overhang the plane's edge by this much


def depth_sigma(z: np.ndarray | float) -> np.ndarray:
    """Expected depth noise (std, m) of a stereo depth camera at depth ``z`` (grows as z^2)."""
    return 0.001 + 0.003 * np.asarray(z) ** 2


@dataclass
class Workspace:
    """The support plane, its extent (convex polygon in plane coordinates), the measuring frame
    (world z = plane normal, plane at z = 0), the pixels standing on the plane inside its
    extent, their height, and warnings about what was left out."""

    plane: Plane
    extent: np.ndarray
    T_world_camera: np.ndarray
    foreground: np.ndarray
    height: np.ndarray
    warnings: list[str] = field(default_factory=list)
    depth: np.ndarray | None = None  # the cleaned depth (flying and specular pixels dropped)
    noise: float = 0.0  # m: robust std of the depth noise on the table
    border: np.ndarray | None = None  # bool per extent edge: it is the image border, not the table's


def _ransac(pts: np.ndarray, tol: np.ndarray, rng: np.random.Generator, iterations: int) -> np.ndarray:
    """Inliers of the best of ``iterations`` random 3-point planes (scored all at once)."""
    tri = pts[rng.integers(0, len(pts), (iterations, 3))]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(n, axis=1)
    ok = norm > 1e-9
    n, a = n[ok] / norm[ok, None], tri[ok, 0]
    d = -(n * a).sum(axis=1)
    counts = np.zeros(len(n), int)
    for k in range(0, len(n), 50):
        counts[k : k + 50] = (np.abs(pts @ n[k : k + 50].T + d[k : k + 50]) < tol[:, None]).sum(axis=0)
    best = int(np.argmax(counts)) if len(n) else 0
    if not len(n):
        return np.zeros(len(pts), bool)
    return np.abs(pts @ n[best] + d[best]) < tol


def _refine(pts: np.ndarray) -> Plane:
    centroid = pts.mean(axis=0)
    _, _, vt = np.linalg.svd(pts - centroid, full_matrices=False)
    n = vt[2]
    d = float(-n @ centroid)
    if d < 0:  # the camera origin lies on the positive side
        n, d = -n, -d
    return Plane(n=n, d=d, inliers=len(pts))


def find_planes(points: np.ndarray, max_planes: int = 4, seed: int = 0, iterations: int = 200) -> list[Plane]:
    """Up to ``max_planes`` planes in (N, 3) camera points, largest first (sequential RANSAC
    with a depth-dependent inlier tolerance, each refined by least squares)."""
    pts = points[np.isfinite(points).all(axis=1)]
    if len(pts) < 100:
        raise SceneError("depth image has too few valid measurements to find the table")
    rng = np.random.default_rng(seed)
    rest = pts if len(pts) <= 8000 else pts[rng.choice(len(pts), 8000, replace=False)]
    total, planes = len(rest), []
    for _ in range(max_planes):
        if len(rest) < max(100, 0.03 * total):
            break
        tol = 2.5 * depth_sigma(rest[:, 2]) + 0.002
        inl = _ransac(rest, tol, rng, iterations)
        if inl.sum() < max(60, 0.03 * total):
            break
        plane = _refine(rest[inl])
        inl = np.abs(plane.height(rest)) < tol
        plane = _refine(rest[inl])
        planes.append(Plane(n=plane.n, d=plane.d, inliers=int(inl.sum())))
        rest = rest[np.abs(plane.height(rest)) >= 1.5 * tol]
    if not planes:
        raise SceneError("could not fit a table plane to the depth image")
    return planes


def _basis(n: np.ndarray) -> np.ndarray:
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    e1 = np.cross(n, a)
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(n, e1)], axis=1)  # (3, 2)


def _facing(pts: np.ndarray, n: np.ndarray, k: int = 6, max_deg: float = 35.0) -> np.ndarray:
    """Pixels whose local surface normal is within ``max_deg`` of ``n`` (NaN-safe)."""
    p = np.nan_to_num(pts)
    du = np.zeros_like(p)
    dv = np.zeros_like(p)
    du[:, k:-k] = p[:, 2 * k :] - p[:, : -2 * k]
    dv[k:-k] = p[2 * k :] - p[: -2 * k]
    c = np.cross(du, dv)
    cos = np.abs(c @ n) / np.maximum(np.linalg.norm(c, axis=-1), 1e-12)
    return cos > np.cos(np.radians(max_deg))


def _extent(pts: np.ndarray, plane: Plane, h: np.ndarray, valid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(hull equations (F, 3) in plane coordinates, inlier mask of the plane's main component)."""
    from scipy import ndimage
    from scipy.spatial import ConvexHull, QhullError

    z = np.where(valid, pts[..., 2], 1.0)
    w = valid.astype(float)
    den = np.maximum(ndimage.uniform_filter(w, 5), 1e-9)
    hs = ndimage.uniform_filter(np.where(valid, h, 0.0), 5) / den  # noise well above a sensor's
    inl = valid & ((np.abs(h) < 2.5 * depth_sigma(z) + 0.002) | (np.abs(hs) < 2.5 * depth_sigma(z)))
    ps = np.stack([ndimage.uniform_filter(np.nan_to_num(pts[..., c]) * w, 5) / den for c in range(3)], -1)
    small = inl[::2, ::2] & _facing(ps[::2, ::2], plane.n)  # not where walls cross the plane
    zs = np.where(den > 0.1, ps[..., 2], 100.0)[::2, ::2]  # small holes do not disconnect
    small &= ndimage.maximum_filter(zs, 3) - ndimage.minimum_filter(zs, 3) < 0.03 + 0.02 * zs  # 3D-connected
    lab, n = ndimage.label(ndimage.binary_opening(small, iterations=2))
    if n == 0:
        return np.zeros((0, 3)), inl
    hv = np.where(den > 0.1, hs, np.nan)[::2, ::2]
    keep = np.isin(lab, _patches(lab, n, small, hv, ps[::2, ::2] @ _basis(plane.n)))
    big = np.repeat(np.repeat(keep, 2, axis=0), 2, axis=1)
    main = big[: inl.shape[0], : inl.shape[1]] & inl
    core = ndimage.binary_erosion(keep, iterations=2)  # no strips up walls
    core = np.repeat(np.repeat(core, 2, axis=0), 2, axis=1)[: inl.shape[0], : inl.shape[1]] & inl
    uv = pts[core if core.sum() > 100 else main] @ _basis(plane.n)
    if len(uv) > 5000:
        uv = uv[np.random.default_rng(0).choice(len(uv), 5000, replace=False)]
    try:
        eq = ConvexHull(uv).equations
    except (QhullError, ValueError):
        return np.zeros((0, 3)), main
    return eq, main


def _patches(lab: np.ndarray, n: int, small: np.ndarray, hs: np.ndarray, uv: np.ndarray) -> list[int]:
    """The table's patches (labels of ``lab``): the largest, and every patch of at least 0.5 %
    of its size whose nearest pixels to the patches already in are joined by an image line
    that crosses nothing below the plane (``hs``: smoothed height, NaN where unmeasured),
    within 0.5 m in plane coordinates ``uv``: items or a robot in front split the visible
    table into pieces; a coplanar second table beyond the edge is reached only across the
    floor."""
    from scipy import ndimage

    counts = np.bincount(lab[small], minlength=n + 1)
    counts[0] = 0
    main = int(np.argmax(counts))
    cands = [k for k in range(1, n + 1) if k != main and counts[k] >= max(20, 0.005 * counts[main])]
    kept = {main}
    for _ in range(3):
        grew = False
        _, idx = ndimage.distance_transform_edt(~np.isin(lab, sorted(kept)), return_indices=True)
        for k in [c for c in cands if c not in kept]:
            ys, xs = np.nonzero(lab == k)
            d2 = (idx[0][ys, xs] - ys) ** 2 + (idx[1][ys, xs] - xs) ** 2
            j = int(np.argmin(d2))
            y0, x0, y1, x1 = ys[j], xs[j], idx[0][ys[j], xs[j]], idx[1][ys[j], xs[j]]
            t = np.linspace(0, 1, max(int(np.sqrt(d2[j])), 2))
            line = hs[np.round(y0 + t * (y1 - y0)).astype(int), np.round(x0 + t * (x1 - x0)).astype(int)]
            seen = line[np.isfinite(line)]
            gap = float(np.linalg.norm(uv[y0, x0] - uv[y1, x1]))
            if gap < 0.5 and len(seen) >= 0.5 * len(line) and not (seen < -0.03).any():
                kept.add(k)
                grew = True
        if not grew:
            break
    return sorted(kept)


def border_edges(
    eq: np.ndarray, uv: np.ndarray, plane: Plane, camera: Camera, beyond: float = 0.03
) -> np.ndarray:
    """Which edges of the extent (hull equations ``eq``) are where the image ends, not where the
    table does: the point ``beyond`` metres outside the middle of the edge (the middle of the
    table's pixels ``uv`` within 1 cm of it) falls outside the image."""
    B = _basis(plane.n)
    out = np.zeros(len(eq), bool)
    if len(uv) > 5000:
        uv = uv[np.random.default_rng(0).choice(len(uv), 5000, replace=False)]
    for k, (a, b, c) in enumerate(eq):
        near = uv[np.abs(uv[:, 0] * a + uv[:, 1] * b + c) < 0.01]
        if len(near) < 5:
            continue
        mid = near.mean(axis=0)
        mid = mid - (mid @ (a, b) + c) * np.array([a, b]) + beyond * np.array([a, b])
        p = B @ mid - plane.d * plane.n
        if p[2] <= 1e-3:
            out[k] = True
            continue
        x, y = camera.project(p[None])[0]
        out[k] = not (0 <= x < camera.width and 0 <= y < camera.height)
    return out


def _foot_unseen(pts: np.ndarray, plane: Plane, camera: Camera) -> np.ndarray:
    """Points whose foot on the plane falls outside the image: the visible table may end at
    the border while the table goes on, so the extent cannot rule them out."""
    foot = pts - (pts @ plane.n + plane.d)[:, None] * plane.n
    ok = foot[:, 2] > 1e-3
    uv = np.full((len(pts), 2), -1.0)
    uv[ok] = camera.project(foot[ok])
    return ~ok | (uv[:, 0] < 0) | (uv[:, 0] >= camera.width) | (uv[:, 1] < 0) | (uv[:, 1] >= camera.height)


def inside_extent(uv: np.ndarray, eq: np.ndarray, margin: float = EXTENT_MARGIN) -> np.ndarray:
    """Which plane-coordinate points lie inside the hull (grown by ``margin``)."""
    if len(eq) == 0:
        return np.zeros(len(uv), bool)
    return (uv @ eq[:, :2].T + eq[:, 2]).max(axis=1) <= margin


def _items_on(pts: np.ndarray, plane: Plane, valid: np.ndarray, min_pixels: int) -> tuple[int, np.ndarray]:
    """(pixels of item-sized things standing on the plane within its extent, hull equations)."""
    from scipy import ndimage

    h = np.where(valid, np.nan_to_num(pts @ plane.n + plane.d), 0.0)
    eq, _ = _extent(pts, plane, h, valid)
    above = valid & (h > 0.015) & (h < ITEM_MAX_HEIGHT)
    uv = np.zeros(h.shape + (2,))
    uv[above] = pts[above] @ _basis(plane.n)
    above[above] = inside_extent(uv[above], eq)
    lab, _ = ndimage.label(above)
    score = 0
    for k, sl in enumerate(ndimage.find_objects(lab), start=1):
        if sl is None:
            continue
        m = lab[sl] == k
        if m.sum() < min_pixels:
            continue
        q = uv[sl][m]
        if np.ptp(q[:, 0]) < ITEM_MAX_SIDE and np.ptp(q[:, 1]) < ITEM_MAX_SIDE and (h[sl][m].max() > 0.02):
            score += int(m.sum())
    return score, eq


def _best_support(pts: np.ndarray, valid: np.ndarray, cands: list[Plane], min_pixels: int) -> int:
    """Index of the candidate with the most item-sized things on it (``_items_on``; ties: the
    most inliers, then the last). A candidate whose pixels at item heights above it (a bound
    on its score) are fewer than the best score found cannot win and is not scored: the
    others' extents are not computed."""
    bounds = []
    for p in cands:
        h = np.where(valid, np.nan_to_num(pts @ p.n + p.d), 0.0)
        bounds.append(int((valid & (h > 0.015) & (h < ITEM_MAX_HEIGHT)).sum()))
    best: tuple[int, int, int] | None = None
    for k in sorted(range(len(cands)), key=lambda k: -bounds[k]):
        if best is not None and bounds[k] < best[0]:
            break
        best = max(best or (-1, 0, 0), (_items_on(pts, cands[k], valid, min_pixels)[0], cands[k].inliers, k))
    return best[2] if best is not None else 0


def _up_in_camera(camera: Camera, planes: list[Plane]) -> np.ndarray:
    if camera.T_world_camera is not None:
        return camera.T_world_camera[2, :3].copy()  # world z in camera coordinates
    facing = [p for p in planes if p.n[2] < -np.cos(np.radians(70))]  # seen from above
    return max(facing or planes, key=lambda p: p.inliers).n


def _measuring_frame(camera: Camera, plane: Plane, main: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """The given world pose shifted so that the plane is z = 0, else the plane's own frame."""
    if camera.T_world_camera is None:
        return table_frame(plane)
    T = camera.T_world_camera.copy()
    zw = pts[main] @ T[2, :3] + T[2, 3]
    T[2, 3] -= float(np.median(zw)) if len(zw) else 0.0
    return T


def _describe(pts_w: np.ndarray) -> str:
    ext = np.ptp(pts_w, axis=0) * 1000
    c = pts_w.mean(axis=0)
    return f"{ext[0]:.0f} x {ext[1]:.0f} x {ext[2]:.0f} mm near ({c[0]:.2f}, {c[1]:.2f}) m"


def find_workspace(
    depth_m: np.ndarray,
    camera: Camera,
    roi: np.ndarray | None = None,
    min_height: float = 0.008,
    max_height: float = ITEM_MAX_HEIGHT,
    min_pixels: int = 150,
    plane: Plane | None = None,
    valid: np.ndarray | None = None,
) -> Workspace:
    """The support plane, its extent and the foreground standing on it (see module doc)."""
    from scipy import ndimage

    pts = camera.backproject(depth_m)
    valid = np.isfinite(pts).all(axis=-1) if valid is None else valid & np.isfinite(pts).all(axis=-1)
    if roi is not None:
        valid = valid & roi
    if plane is None:
        planes = find_planes(pts[valid])
        up = _up_in_camera(camera, planes)
        cands = [p for p in planes if abs(p.n @ up) > np.cos(np.radians(15))] or planes[:1]
        half, vhalf = pts[::2, ::2], valid[::2, ::2]
        plane = cands[_best_support(half, vhalf, cands, min_pixels // 4)]
    h = np.where(valid, np.nan_to_num(pts @ plane.n + plane.d), np.nan)
    eq, main = _extent(pts, plane, np.nan_to_num(h), valid)
    T = _measuring_frame(camera, plane, main, pts)
    w = valid.astype(float)
    hs = ndimage.uniform_filter(np.nan_to_num(h) * w, 5) / np.maximum(ndimage.uniform_filter(w, 5), 1e-9)
    # the table's noise, per unit z^2 (a stereo camera's grows with the square of the depth)
    z2 = np.where(valid, np.nan_to_num(pts[..., 2]), 1.0) ** 2
    k_s = 1.4826 * float(np.median(np.abs(hs[main]) / z2[main])) if main.any() else 0.0
    k_r = 1.4826 * float(np.median(np.abs(np.nan_to_num(h[main])) / z2[main])) if main.any() else 0.0
    raw = k_r * float(np.median(z2[main])) if main.any() else 0.0
    thr = np.maximum(min_height, 3.0 * k_s * z2)  # 3 sigma of the smoothed height at that depth
    above = valid & (hs > thr) & (np.nan_to_num(h, nan=-1.0) > 0.5 * thr)
    hm = _median5(np.nan_to_num(h, nan=0.0), above)  # edge-preserving: no bleed onto the table
    above &= hm > 0.5 * np.maximum(thr, k_r * z2)
    above = ndimage.binary_opening(above, iterations=1)
    inside = np.zeros_like(above)
    inside[above] = inside_extent(pts[above] @ _basis(plane.n), eq) | _foot_unseen(pts[above], plane, camera)
    low = above & (np.nan_to_num(h) <= max_height)
    inside |= hidden_table(low, inside, pts, plane, eq, depth_m)
    fg = low & inside
    warnings = _left_out(above & ~fg, pts, T, inside, min_pixels)
    border = border_edges(eq, pts[main] @ _basis(plane.n), plane, camera)
    return Workspace(
        plane=plane,
        extent=eq,
        T_world_camera=T,
        foreground=fg,
        height=h,
        warnings=warnings,
        noise=raw,
        border=border,
    )


HIDDEN_REACH = 0.1  # m: how far beyond the visible table an item standing on it may hide it


def hidden_table(
    low: np.ndarray, inside: np.ndarray, pts: np.ndarray, plane: Plane, eq: np.ndarray, depth_m: np.ndarray
) -> np.ndarray:
    """Pixels of ``low`` (above the plane, item height) outside the extent that belong to a
    surface mostly inside it: an item standing near where the visible table ends hides the
    table under and beside itself, so the extent (the hull of the table seen) cuts it (a box
    by the table's corner lost half its top). Surfaces are the connected pieces of ``low``
    without the pixels at depth steps (``geometry.occluding_edges``: something behind the
    table, seen past an item, is apart from it); a piece more than half inside the extent
    takes in its pixels whose feet lie within ``HIDDEN_REACH`` of it and that are no higher
    than its pixels inside (1 cm over their 95th percentile), unless it reaches the image
    border (a robot base or a cabinet just behind the table rises beyond it and above the item
    it touches in the image). The checks on whole
    regions (standing mostly outside the table, along its edge line, below it) still apply."""
    from scipy import ndimage

    from ipack.perception.geometry import occluding_edges

    out = low & ~inside
    if not out.any() or len(eq) == 0:
        return np.zeros_like(low)
    lab, n = ndimage.label(low & ~occluding_edges(depth_m))
    n_in = np.bincount(lab[inside & (lab > 0)], minlength=n + 1)
    n_out = np.bincount(lab[out & (lab > 0)], minlength=n + 1)
    mostly = (n_in > n_out) & (n_out > 0)
    rim = np.unique(np.r_[lab[0], lab[-1], lab[:, 0], lab[:, -1]])
    mostly[rim] = False  # (a structure rising beyond the image border: its rest is unseen)
    mostly[0] = False
    add = np.zeros_like(low)
    h = np.nan_to_num(pts @ plane.n + plane.d)
    for k in np.nonzero(mostly)[0]:
        piece = lab == k
        cand = piece & out
        top = float(np.quantile(h[piece & inside], 0.95))  # no higher outside than inside
        uv = pts[cand] @ _basis(plane.n)
        near = (uv @ eq[:, :2].T + eq[:, 2]).max(axis=1) <= HIDDEN_REACH  # (unit normals: distances)
        add[cand] = near & (h[cand] <= top + 0.01)
    return add


def _median5(a: np.ndarray, where: np.ndarray) -> np.ndarray:
    """The 5x5 median of ``a`` at the pixels ``where`` (0 elsewhere; edges padded by reflection):
    only where it is needed, which a full-frame median filter is not."""
    ys, xs = np.nonzero(where)
    out = np.zeros(a.shape)
    if not len(ys):
        return out
    pad = np.pad(a, 2, mode="symmetric")
    W = pad.shape[1]
    offsets = np.array([dy * W + dx for dy in range(-2, 3) for dx in range(-2, 3)])
    win = pad.ravel()[((ys + 2) * W + xs + 2)[:, None] + offsets[None]]  # (N, 25) in one gather
    win.partition(12, axis=1)  # the 13th of 25 values: the median (4x faster than np.median)
    out[ys, xs] = win[:, 12]
    return out


def _left_out(
    rest: np.ndarray, pts: np.ndarray, T: np.ndarray, inside: np.ndarray, min_pixels: int
) -> list[str]:
    from scipy import ndimage

    lab, _ = ndimage.label(rest)
    out = []
    for k, sl in enumerate(ndimage.find_objects(lab), start=1):
        if sl is None:
            continue
        m = lab[sl] == k
        if m.sum() < 4 * min_pixels:
            continue
        pw = pts[sl][m] @ T[:3, :3].T + T[:3, 3]
        why = "rises from outside the table's extent" if not inside[sl][m].mean() > 0.5 else "is too tall"
        out.append(f"a structure ({_describe(pw)}) {why}: not an item, left out")
    return out


def roi_mask(spec: str, width: int, height: int) -> np.ndarray:
    """A region of interest from ``"x,y x,y x,y ..."`` (a pixel polygon) or a mask image path
    (non-zero = inside); one clear error otherwise."""
    from pathlib import Path

    from PIL import Image, ImageDraw

    p = Path(spec)
    if p.suffix.lower() in (".png", ".jpg", ".jpeg", ".bmp", ".pgm"):
        try:
            with Image.open(p) as im:
                m = np.asarray(im.convert("L")) > 0
        except OSError as e:
            raise SceneError(f"--roi {spec}: cannot read the mask image: {e}") from None
        if m.shape != (height, width):
            raise SceneError(f"--roi {spec}: mask is {m.shape[1]}x{m.shape[0]}, the frame {width}x{height}")
        return m
    try:
        poly = [tuple(float(v) for v in pt.split(",")) for pt in spec.replace(";", " ").split()]
    except ValueError:
        poly = []
    if len(poly) < 3 or any(len(pt) != 2 for pt in poly):
        raise SceneError(f"--roi '{spec}': expected a mask image or at least 3 pixel points 'x,y x,y x,y'")
    canvas = Image.new("L", (width, height), 0)
    ImageDraw.Draw(canvas).polygon([(x, y) for x, y in poly], fill=1)
    return np.asarray(canvas) > 0
