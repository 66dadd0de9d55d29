"""Split what stands on the table into instances: depth discontinuities, surface normals
(concave creases), and colour edges feed a marker watershed (scikit-image) that
over-segments; neighbouring segments are then merged when the boundary between them has no
depth jump and no concave crease and either bends convexly (one solid's own edge) or is flat
with similar colour (or one side is a fragment), and their union stays convex-ish. A stacked
item stays apart from the one it rests on (a jump seen from above, a concave crease from the
side). Zero-depth holes inside an item are filled; isolated (flying, specular) pixels are
dropped first."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ipack.errors import MissingDependencyError
from ipack.perception.support import depth_sigma

CONCAVE = -0.3  # (n1 - n2) . (x1 - x2) / |x1 - x2| below this: a concave crease
CONVEX = 0.25
COLOUR_CLOSE = 12.0  # Lab chroma distance (+ a quarter of the lightness difference)
NECK = 2.0  # px: a distance peak this much above its neck seeds its own segment
ISLAND = 20  # px: an unseeded edge-free island at least this large seeds its own segment
FRAGMENT_COLOUR = 3.0  # a fragment of a neighbour within this many COLOUR_CLOSE of its colour
SOLIDITY = 0.7  # a merged union must fill at least this much of its convex hull


def _skimage() -> Any:
    try:
        import skimage.color
        import skimage.morphology
        import skimage.segmentation
    except ImportError:
        raise MissingDependencyError("scikit-image", "perception", "the depth detector") from None
    return skimage


def isolated_pixels(depth_m: np.ndarray, radius: int = 2, min_support: int = 5) -> np.ndarray:
    """Pixels with fewer than ``min_support`` neighbours (in a (2r+1)^2 window) at a similar
    depth: flying pixels at edges and specular spikes."""
    H, W = depth_m.shape
    pad = np.pad(depth_m, radius)
    tol = np.maximum(0.01, 4 * depth_sigma(depth_m))
    count = np.zeros((H, W), np.int16)
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            if dx or dy:
                nb = pad[radius + dy : radius + dy + H, radius + dx : radius + dx + W]
                count += (nb > 0) & (np.abs(nb - depth_m) < tol)
    return (depth_m > 0) & (count < min_support)


def steps(dz: np.ndarray, tol: np.ndarray) -> np.ndarray:
    """Depth discontinuities: a difference between neighbours above ``tol`` and well above the
    slope on either side (a surface seen at a grazing angle is steep, not a step)."""
    out = np.zeros(dz.shape, bool)
    for axis in (0, 1):
        d = np.abs(np.diff(dz, axis=axis))
        left = np.roll(d, 1, axis=axis)
        right = np.roll(d, -1, axis=axis)
        step = (d > np.take(tol, range(d.shape[axis]), axis=axis)) & (d > 2.5 * np.maximum(left, right))
        pad = [(0, 0), (0, 0)]
        pad[axis] = (0, 1)
        out |= np.pad(step, pad)
    return out


def _fill(values: np.ndarray, known: np.ndarray) -> np.ndarray:
    """``values`` with unknown pixels set to the nearest known one."""
    from scipy import ndimage

    if known.all() or not known.any():
        return values
    idx = ndimage.distance_transform_edt(~known, return_distances=False, return_indices=True)
    return values[tuple(idx)]


def _smooth_points(pts: np.ndarray, weight: np.ndarray, size: int = 7) -> np.ndarray:
    from scipy import ndimage

    w = weight.astype(float)
    den = ndimage.uniform_filter(w, size)
    out = np.empty_like(pts)
    for c in range(3):
        out[..., c] = ndimage.uniform_filter(np.nan_to_num(pts[..., c]) * w, size) / np.maximum(den, 1e-9)
    return out


def _normals(p: np.ndarray, k: int = 2) -> np.ndarray:
    du = np.zeros_like(p)
    dv = np.zeros_like(p)
    du[:, k:-k] = p[:, 2 * k :] - p[:, : -2 * k]
    dv[k:-k] = p[2 * k :] - p[: -2 * k]
    n = np.cross(du, dv)
    n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-12)
    flip = (n * p).sum(axis=-1) > 0  # face the camera
    n[flip] *= -1
    return n


def _convexity(p: np.ndarray, n: np.ndarray, k: int = 3) -> tuple[np.ndarray, np.ndarray]:
    """(horizontal, vertical) maps of (n1 - n2) . (x1 - x2) / |x1 - x2| over +-k pixels:
    negative at concave creases, positive at convex edges."""
    out = []
    for axis in (1, 0):
        c = np.zeros(p.shape[:2])
        sl_a = [slice(None), slice(None)]
        sl_b = [slice(None), slice(None)]
        sl_c = [slice(None), slice(None)]
        sl_a[axis], sl_b[axis], sl_c[axis] = slice(0, -2 * k), slice(2 * k, None), slice(k, -k)
        dx = p[tuple(sl_a)] - p[tuple(sl_b)]
        dn = n[tuple(sl_a)] - n[tuple(sl_b)]
        c[tuple(sl_c)] = (dx * dn).sum(axis=-1) / np.maximum(np.linalg.norm(dx, axis=-1), 1e-9)
        out.append(c)
    return out[0], out[1]


@dataclass
class Cues:
    """Per-pixel evidence for boundaries (all (H, W))."""

    jump: np.ndarray  # bool: a depth discontinuity in the 3x3 neighbourhood
    measured: np.ndarray  # bool: the pixel has its own depth (not a filled hole)
    conv_h: np.ndarray
    conv_v: np.ndarray
    colour: np.ndarray  # Lab gradient magnitude
    lab: np.ndarray  # (H, W, 3)
    reliable: np.ndarray | None = None  # bool: most of the window has its own depth


def cues(
    depth_m: np.ndarray,
    pts: np.ndarray,
    fg: np.ndarray,
    rgb: np.ndarray | None,
    measured: np.ndarray,
    noise: float = 0.0,
) -> Cues:
    """Depth jumps, convexity and colour edges inside the foreground (``measured``: pixels
    with their own depth; geometric evidence comes from those only; ``noise``: the depth noise
    measured on the table, which raises the thresholds where it exceeds a stereo camera's)."""
    from scipy import ndimage

    sk = _skimage()
    dz = ndimage.median_filter(depth_m, 3)  # keeps steps sharp (a mean spreads them into ramps)
    sigma = np.maximum(depth_sigma(dz), 0.6 * noise)
    near = ndimage.binary_dilation(measured, iterations=2)
    jump = ndimage.binary_dilation(steps(dz, 0.67 * (0.01 + 2 * sigma)) & near)
    ps = _smooth_points(pts, fg & measured, 11 if noise < 0.006 else 17)
    ch, cv = _convexity(ps, _normals(ps, 4), 6)
    seen = ndimage.uniform_filter((fg & measured).astype(float), 11) > 0.3  # enough own depth
    ch, cv = np.where(seen, ch, 0.0), np.where(seen, cv, 0.0)
    reliable = ndimage.uniform_filter((fg & measured).astype(float), 11) > 0.6
    if rgb is not None:
        lab = sk.color.rgb2lab(rgb)
        g = sum(ndimage.sobel(lab[..., c], 0) ** 2 + ndimage.sobel(lab[..., c], 1) ** 2 for c in range(3))
        colour = np.sqrt(g) / 8.0
    else:
        lab, colour = np.zeros(depth_m.shape + (3,)), np.zeros(depth_m.shape)
    return Cues(jump=jump, measured=measured, conv_h=ch, conv_v=cv, colour=colour, lab=lab, reliable=reliable)


def oversegment(fg: np.ndarray, c: Cues) -> np.ndarray:
    """Marker watershed over the combined edge strength; labels 1..n, 0 = background."""
    from scipy import ndimage

    sk = _skimage()
    concave = np.clip((-np.minimum(c.conv_h, c.conv_v) - 0.25) / 0.35, 0, 1)
    edge = np.maximum.reduce([c.jump.astype(float), concave, np.clip(c.colour / 25.0, 0, 0.8)])
    low = fg & (edge < 0.35)
    dist = ndimage.distance_transform_edt(low)
    # one marker per distance peak: a gap in an edge leaves a neck, which splits the marker
    seeds = (sk.morphology.h_maxima(dist, NECK) > 0) & (dist >= 3)
    markers, n = ndimage.label(seeds, structure=np.ones((3, 3)))
    # an edge-free island too narrow for a distance peak (the ring of a tin left beside the
    # can standing on it) is a surface of its own: it seeds too, or a neighbour floods it
    isl, m = ndimage.label(low)
    if m:
        seeded = np.zeros(m + 1, bool)
        seeded[isl[markers > 0]] = True
        new = ~seeded & (np.bincount(isl.ravel(), minlength=m + 1) >= ISLAND)
        new[0] = False
        add = new[isl]
        _, ids = np.unique(isl[add], return_inverse=True)
        markers[add] = n + 1 + ids.ravel()
    lab = sk.segmentation.watershed(edge, markers, mask=fg)
    rest, m = ndimage.label(fg & (lab == 0))  # foreground pieces no marker reached
    lab[rest > 0] = rest[rest > 0] + lab.max()
    return lab


def _pairs(lab: np.ndarray, c: Cues) -> dict[tuple[int, int], np.ndarray]:
    """(a, b) -> [boundary length, jumps, concave, convex] along the 4-neighbour boundary."""
    stats: dict[tuple[int, int], np.ndarray] = {}
    rel = c.reliable if c.reliable is not None else np.ones(lab.shape, bool)
    for a, b, ja, jb, ca, cb, ra, rb in (
        (lab[:, :-1], lab[:, 1:], c.jump[:, :-1], c.jump[:, 1:], c.conv_h[:, :-1], c.conv_h[:, 1:])
        + (rel[:, :-1], rel[:, 1:]),
        (lab[:-1], lab[1:], c.jump[:-1], c.jump[1:], c.conv_v[:-1], c.conv_v[1:], rel[:-1], rel[1:]),
    ):
        sel = (a != b) & (a > 0) & (b > 0)
        lo, hi = np.minimum(a[sel], b[sel]), np.maximum(a[sel], b[sel])
        conv = (ca[sel] + cb[sel]) / 2
        sure = ra[sel] & rb[sel]  # creases count where the depth is mostly measured (not in holes)
        key = lo.astype(np.int64) * (lab.max() + 1) + hi
        uk, inv = np.unique(key, return_inverse=True)
        cols = [np.ones_like(conv), (ja[sel] | jb[sel]).astype(float), (conv < CONCAVE) & sure, conv > CONVEX]
        sums = np.stack([np.bincount(inv, weights=v, minlength=len(uk)) for v in cols], axis=1)
        for k, s in zip(uk, sums):
            pair = (int(k // (lab.max() + 1)), int(k % (lab.max() + 1)))
            stats[pair] = stats.get(pair, 0) + s
    return stats


def _solidity(mask: np.ndarray, fill: bool = False, unknown: np.ndarray | None = None) -> float:
    """Share of its convex hull that the mask fills (gaps of a few pixels closed; with
    ``fill``, holes inside the outline too: dropout specks in a dark or shiny item; pixels of
    ``unknown`` (no depth, no segment) count as filled: they are no evidence of a gap)."""
    sk = _skimage()
    ys, xs = np.nonzero(mask)
    box = (slice(ys.min(), ys.max() + 1), slice(xs.min(), xs.max() + 1))
    crop = mask[box]
    if crop.shape[0] < 3 or crop.shape[1] < 3:
        return 1.0
    from scipy import ndimage

    crop = ndimage.binary_closing(np.pad(crop, 3), iterations=3)  # gaps between pieces of one item
    if fill:
        crop = ndimage.binary_fill_holes(crop)
    hull = sk.morphology.convex_hull_image(crop)
    if unknown is not None:
        crop = crop | np.pad(unknown[box], 3)
    return float((crop & hull).sum() / max(hull.sum(), 1))


class _Clusters:
    """Union-find over segments that keeps, per pair of clusters, the summed boundary
    statistics of all their segment pairs (so a short cue-free contact cannot join two items
    whose long common boundary is a crease or a step)."""

    def __init__(self, n: int, stats: dict[tuple[int, int], np.ndarray]):
        self.parent = list(range(n + 1))
        self.members: dict[int, list[int]] = {k: [k] for k in range(n + 1)}
        self.between: dict[int, dict[int, np.ndarray]] = {k: {} for k in range(n + 1)}
        for (a, b), v in stats.items():
            self.between[a][b] = self.between[b][a] = v.copy()

    def root(self, k: int) -> int:
        while self.parent[k] != k:
            self.parent[k] = self.parent[self.parent[k]]
            k = self.parent[k]
        return k

    def union(self, ra: int, rb: int) -> None:
        self.parent[rb] = ra
        self.members[ra] += self.members.pop(rb)
        for other, v in self.between.pop(rb).items():
            nb = self.between[other]
            del nb[rb]
            if other == ra:
                continue
            nb[ra] = nb.get(ra, 0) + v
            self.between[ra][other] = nb[ra]
        self.between[ra].pop(rb, None)


ACHROMATIC = 10.0  # Lab chroma under which a colour has no hue to compare (greys, black, white)
SHADE_RATIO = 0.25  # a shaded face keeps more of the lit one's lightness (0.52 seen; means mix in neighbours)


def _colour_distance(a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """(Lab distance: chroma + a quarter of the lightness difference; shading-free distance:
    chroma scaled to a common lightness, as a face in shadow has the same hue, less chroma).
    Two greys have no hue to tell them apart, only their lightness: they are one colour
    (under shading) only where the darker keeps ``SHADE_RATIO`` of the lighter one's
    lightness (a grey tin, L 50, beside a black box, L 6, is not the box's lit side: a
    quarter of their lightness difference is under ``COLOUR_CLOSE``); else both distances
    are infinite."""
    grey = max(float(np.hypot(*a[1:])), float(np.hypot(*b[1:]))) < ACHROMATIC
    dark, light = sorted((max(float(a[0]), 5.0), max(float(b[0]), 5.0)))
    if grey and dark < SHADE_RATIO * light:
        return float("inf"), float("inf")
    dc = float(np.hypot(*(a[1:] - b[1:])) + 0.25 * abs(a[0] - b[0]))
    ds = float(np.hypot(*(a[1:] / max(a[0], 25.0) - b[1:] / max(b[0], 25.0))) * 50.0)
    return dc, ds


def _may_join(v: np.ndarray, dc: float, ds: float, fragment: bool) -> bool:
    """The whole boundary between two clusters has no step and no dominant concave crease,
    and it bends convexly (or curves gently) with the same hue, or is flat with the same
    colour, or one side is a fragment."""
    nb, jumps, conc, conv = (float(x) for x in v)
    if nb < 3 or jumps / nb > 0.35 or (conc / nb > 0.3 and conc > 0.5 * conv):
        return False
    if fragment or dc < COLOUR_CLOSE:
        return True
    return (conv / nb > 0.45 and dc < 3 * COLOUR_CLOSE) or (conc / nb < 0.1 and ds < 0.5 * COLOUR_CLOSE)


def merge(lab: np.ndarray, c: Cues, min_pixels: int) -> np.ndarray:
    """Merge over-segments (see module doc); returns relabelled 1..n."""
    n = int(lab.max())
    if n <= 1:
        return lab
    area = np.bincount(lab.ravel(), minlength=n + 1).astype(float)
    colour = np.stack(
        [np.bincount(lab.ravel(), weights=c.lab[..., k].ravel(), minlength=n + 1) for k in range(3)], 1
    )
    stats = _pairs(lab, c)
    cl = _Clusters(n, stats)
    solid = {k: 1.0 for k in range(n + 1)}
    order = sorted(stats.items(), key=lambda kv: (kv[1][1] + kv[1][2]) / kv[1][0] - 0.01 * kv[1][0])
    for (a, b), _ in order:
        ra, rb = cl.root(a), cl.root(b)
        if ra == rb:
            continue
        small, big = sorted((area[ra], area[rb]))
        dc, ds = _colour_distance(colour[ra] / area[ra], colour[rb] / area[rb])
        # a piece small beside a large neighbour is a fragment of it only where its colour could
        # be that neighbour's (a strip along its edge, shading): the visible part of another
        # item (a shiny tin beside a tall box) is not
        fragment = small < 0.6 * min_pixels or (small < 0.08 * big and dc < FRAGMENT_COLOUR * COLOUR_CLOSE)
        if not _may_join(cl.between[ra][rb], dc, ds, fragment):
            continue
        v = cl.between[ra][rb]
        if not fragment and not (v[3] / v[0] > 0.6 and v[2] / v[0] < 0.1):  # a convex edge: one solid
            sol = _solidity(np.isin(lab, cl.members[ra] + cl.members[rb]))
            if sol < min(SOLIDITY, 0.9 * min(solid[ra], solid[rb])):
                continue
            solid[ra] = sol
        cl.union(ra, rb)
        area[ra] += area[rb]
        colour[ra] += colour[rb]
    roots = np.array([cl.root(k) for k in range(n + 1)])
    out = roots[lab]
    _, out = np.unique(out, return_inverse=True)
    return out.reshape(lab.shape)
