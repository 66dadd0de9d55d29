"""The ``depth`` detector end to end: clean the depth, find the workspace, over-segment what
stands on the support plane and merge the over-segments into instances."""

from __future__ import annotations

import numpy as np

from ipack.perception.camera import Camera
from ipack.perception.depth_backend import Detection, Plane
from ipack.perception.segment import (
    _fill,
    _skimage,
    _smooth_points,
    cues,
    isolated_pixels,
    merge,
    oversegment,
)
from ipack.perception.support import (
    ITEM_MAX_HEIGHT,
    Workspace,
    _basis,
    _facing,
    _foot_unseen,
    find_workspace,
    inside_extent,
)


def segment_frame(
    depth_m: np.ndarray,
    camera: Camera,
    rgb: np.ndarray | None = None,
    roi: np.ndarray | None = None,
    min_height: float = 0.008,
    min_pixels: int = 150,
    plane: Plane | None = None,
    max_height: float | None = None,
) -> tuple[list[Detection], Workspace]:
    """Instance masks of the items standing on the support plane, and the workspace found."""
    from scipy import ndimage

    depth = np.where(np.isfinite(depth_m) & (depth_m > 0), depth_m, 0.0)
    depth = np.where(isolated_pixels(depth), 0.0, depth)
    ws = find_workspace(
        depth,
        camera,
        roi,
        min_height,
        ITEM_MAX_HEIGHT if max_height is None else max_height,
        min_pixels,
        plane,
    )
    ws.depth = depth
    fg = ws.foreground
    near = ndimage.binary_closing(fg, iterations=10) | ndimage.binary_fill_holes(fg)
    holes = (depth <= 0) & near & ndimage.binary_dilation(fg, iterations=10)
    if roi is not None:
        holes &= roi
    region = fg | holes
    lab = np.zeros(depth.shape, int)
    if region.any():
        ys, xs = np.nonzero(region)
        sl = (slice(max(ys.min() - 8, 0), ys.max() + 9), slice(max(xs.min() - 8, 0), xs.max() + 9))
        dz = _fill(depth[sl], fg[sl])
        pts = (camera.rays()[sl] * dz[..., None]).copy()
        c = cues(dz, pts, region[sl], None if rgb is None else rgb[sl], fg[sl], ws.noise)
        merged = merge(oversegment(region[sl], c), c, min_pixels)
        merged = join_split_supports(merged, np.nan_to_num(ws.height[sl]), c.lab)
        merged = absorb_fragments(merged, fg[sl], min_pixels)
        if rgb is not None:  # pieces of one item that its dropout holes kept apart meet again
            merged = merge(grow_into_holes(merged, depth[sl] > 0, c.colour), c, min_pixels)
            merged = join_same_solid(merged, np.nan_to_num(ws.height[sl]), c.lab, depth[sl] > 0)
        # a segment holding two items' top faces at different heights is split between them
        ps = _smooth_points(pts, fg[sl], 7)
        up, wall = _facing(ps, ws.plane.n, 3, 25.0), ~_facing(ps, ws.plane.n, 3, 70.0)
        uv = pts @ _basis(ws.plane.n)
        walls: list[tuple[int, int]] = []
        h_sl = np.nan_to_num(ws.height[sl])
        merged = split_levels(merged, h_sl, up, wall, uv, fg[sl], min_pixels, walls)
        if rgb is not None and walls:  # a lower item's wall split off the item on it meets the
            # rest of that item beside it (a tin's front split from the can on it)
            pairs = wall_neighbours(merged, walls)
            merged = join_same_solid(merged, h_sl, c.lab, depth[sl] > 0, only=pairs)
        lab[sl] = merged
    out = []
    below = np.nan_to_num(ws.height, nan=0.0) < -0.06
    for k, sl in enumerate(ndimage.find_objects(lab), start=1):
        if sl is None:
            continue
        m = lab[sl] == k
        if int((m & fg[sl]).sum()) < min_pixels:
            continue
        cam_k = camera.rays()[sl][m & fg[sl]] * depth[sl][m & fg[sl]][:, None]
        pts_k = cam_k @ _basis(ws.plane.n)
        # points whose foot is outside the image may stand on the table there (a support box
        # cut by the image border): the extent, seen only within the image, cannot rule them out
        inside = inside_extent(pts_k, ws.extent) | _foot_unseen(cam_k, ws.plane, camera)
        if (~inside).mean() > 0.5:
            ws.warnings.append(
                f"a structure at pixels {_box(sl)} stands mostly outside the table: not an item, left out"
            )
            continue
        table_edges = ws.extent if ws.border is None else ws.extent[~ws.border]
        if len(table_edges) and _on_edge_line(pts_k, ws.extent, table_edges):
            ws.warnings.append(
                f"a structure at pixels {_box(sl)} rises along the table's edge (its foot is the edge "
                "line, the table hides the rest): not an item, left out"
            )
            continue
        if _rises_from_below(lab == k, depth, below):
            ws.warnings.append(
                f"a structure at pixels {_box(sl)} continues below the table: not an item, left out"
            )
            continue
        full = np.zeros(lab.shape, bool)
        full[sl] = m
        hk = np.nan_to_num(ws.height[sl][m & fg[sl]])
        out.append((full, pts_k, hk))
    return [Detection(mask=m, box=mask_box(m)) for m in join_side_faces(out)], ws


def mask_box(m: np.ndarray) -> tuple[int, int, int, int]:
    """The pixel box (x0, y0, x1, y1) of a mask, end exclusive."""
    ys, xs = np.nonzero(m)
    return (int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1)


def join_side_faces(
    regions: list[tuple[np.ndarray, np.ndarray, np.ndarray]], margin: float = 0.01
) -> list[np.ndarray]:
    """Give a region that is a face of a neighbour to it: ``regions`` are (mask, plane
    coordinates (N, 2) and heights (N,) of its points). A smaller region that touches a larger
    one, whose points lie over the larger one's footprint (90 % within ``margin`` of its
    rectangle, ``geometry.footprint``) and whose top is the larger one's (within max(2 cm, 15 %)), is a
    side face or a strip of it (a support's side beside what stands on it, a shaded side of a
    dark box that a colour edge cut off): an item on it has a higher top, its support a larger
    footprint, an item beside it a footprint of its own. So does a piece of one upright side
    that shading or a dropout band cut off, lower or higher: its points lie on the other piece's
    in plan (``_same_wall``; for a higher, smaller piece the larger lower one's points lie on
    its own, a wall under it, not the top face of a support around it, and a band of 1.5-6 cm
    without points lies between them: an item on a support starts where the support's top
    ends). Returns the masks."""
    from scipy import ndimage

    from ipack.perception.geometry import footprint

    if len(regions) < 2:
        return [r[0] for r in regions]
    rects: list[tuple[float, float, float, tuple[float, float]] | None] = []
    tops: list[float] = []
    lows: list[float] = []
    ends: list[tuple[float, float]] = []  # lowest and highest points (2nd, 98th percentiles)
    plan: list[np.ndarray] = []
    for _, uv, h in regions:
        q = uv if len(uv) <= 1500 else uv[np.random.default_rng(0).choice(len(uv), 1500, replace=False)]
        plan.append(q)
        rects.append(footprint(q) if len(q) >= 10 else None)
        tops.append(float(np.quantile(h, 0.9)) if len(h) else 0.0)
        lows.append(float(np.quantile(h, 0.05)) if len(h) else 0.0)
        ends.append((float(np.quantile(h, 0.02)), float(np.quantile(h, 0.98))) if len(h) else (0.0, 0.0))
    masks = [r[0].copy() for r in regions]
    size = [int(m.sum()) for m in masks]
    alive = [True] * len(masks)
    for a in sorted(range(len(masks)), key=lambda k: size[k]):
        grown = ndimage.binary_dilation(masks[a], iterations=3)
        best, contact = -1, 0
        for b in range(len(masks)):
            rect = rects[b]
            if b == a or not alive[b] or size[b] <= size[a] or rect is None:
                continue
            touch = int((grown & masks[b]).sum())
            same_top = abs(tops[a] - tops[b]) <= max(0.02, 0.15 * tops[b])
            # lower down b's own side (split off by shading or dropout): its top lower, b's
            # surface reaching down to it (across a dropout band), seen in plan on b's outline
            lower = tops[a] < tops[b] and lows[b] <= tops[a] + 0.04
            # or the upper piece of that side (the larger piece the lower one) across a band
            # without points (1.5-6 cm: an item standing on b starts where b's top ends), b's
            # points under a's own in plan (a wall, not a top face around a, a can on a box,
            # or a wider side, a can on a tin)
            band = ends[a][0] - ends[b][1]
            upper = tops[a] > tops[b] and 0.015 <= band <= 0.06 and rects[a] is not None
            if touch < 5:
                continue
            if same_top or (lower and _same_wall(plan[a], plan[b])):
                inner, outer = a, b
            elif upper and _same_wall(plan[b], plan[a]):
                inner, outer = b, a  # the lower piece lies over the upper one's footprint
            else:
                continue
            L, W, yaw, (cx, cy) = rects[outer] or rect
            c, s = np.cos(yaw), np.sin(yaw)
            loc = (regions[inner][1] - np.array([cx, cy])) @ np.array([[c, -s], [s, c]])
            over = (np.abs(loc[:, 0]) <= L / 2 + margin) & (np.abs(loc[:, 1]) <= W / 2 + margin)
            if len(loc) and float(over.mean()) >= 0.9 and touch > contact:
                best, contact = b, touch
        if best >= 0:
            masks[best] |= masks[a]
            size[best] += size[a]
            alive[a] = False
    return [m for m, ok in zip(masks, alive) if ok]


def _same_wall(a: np.ndarray, b: np.ndarray, tol: float = 0.003) -> bool:
    """In plan (points (N, 2) on the support plane), ``a`` lies on ``b``'s own points: the
    median distance from a point of ``a`` to the nearest of ``b`` is under ``tol``. A lower
    piece of one upright side lies on that side's outline; the side of a support under an item
    lies outside the item's (a tin under a can: 6 mm or more in the bench), its top between."""
    from scipy.spatial import cKDTree

    if len(a) < 10 or len(b) < 10:
        return False
    return float(np.median(cKDTree(b).query(a)[0])) < tol


def grow_into_holes(lab: np.ndarray, measured: np.ndarray, colour: np.ndarray, reach: int = 12) -> np.ndarray:
    """Give the pixels without depth near the segments (dropout on dark or shiny surfaces, the
    stereo occlusion band, edges) to the segment or the background they join without crossing
    a colour edge: a watershed over the colour gradient, seeded by the segments and by the
    measured pixels outside them (the table, the room). Measured pixels keep their label;
    holes farther than ``reach`` px from every segment stay background."""
    from scipy import ndimage

    sk = _skimage()
    n = int(lab.max())
    if n == 0:
        return lab
    dist = ndimage.distance_transform_edt(lab == 0)
    near = dist <= reach
    markers = np.where(lab > 0, lab, np.where(measured, n + 1, 0))
    grown = sk.segmentation.watershed(colour, markers, mask=(dist <= reach + 3) & (near | measured))
    out = np.where((lab == 0) & ~measured & near & (grown <= n), grown, lab)
    return out


def join_same_solid(
    lab: np.ndarray,
    height: np.ndarray,
    colour: np.ndarray,
    measured: np.ndarray,
    solidity: float = 0.8,
    only: set[tuple[int, int]] | None = None,
) -> np.ndarray:
    """Join neighbouring segments that are pieces of one solid: the same colour (or the same
    hue, a lit and a shaded half of a shiny can), tops at the same height (within max(1 cm,
    10 %: a can standing on a tin beside a box of its colour rises 13 % above it), no height
    step along their common boundary (median within 1.5 cm across it; a gap of two pixels
    counts as a boundary, of five where it has no depth) and a compact union
    (``solidity`` of its convex hull, holes filled; 0.55 where they meet across the narrower
    one's whole width): a dark or shiny item that dropout cut in two, a lying can split along
    its length, an item bent in the middle (a banana). With ``only``, only those pairs
    (smaller label first) are joined."""
    from scipy import ndimage

    from ipack.perception.segment import COLOUR_CLOSE, _colour_distance, _solidity

    n = int(lab.max())
    if n < 2:
        return lab
    idx = np.arange(1, n + 1)
    h = np.where(measured, height, np.nan)
    top = np.array(
        [np.nanquantile(h[lab == k], 0.9) if np.isfinite(h[lab == k]).any() else np.nan for k in idx]
    )
    col = np.stack([np.asarray(ndimage.mean(colour[..., q], lab, idx)) for q in range(3)], 1)
    steps: dict[tuple[int, int], list[float]] = {}
    # across a gap of two pixels, or of five where the gap has no depth (dropout between pieces)
    wide = ~measured & (lab == 0)  # no depth, no segment (no evidence of a gap either)
    g = np.where(
        lab > 0, lab, np.where(wide, ndimage.maximum_filter(lab, 11), ndimage.maximum_filter(lab, 5))
    )
    h1 = np.nan_to_num(h, nan=-1.0)
    hg = np.where(lab > 0, h, np.where(wide, ndimage.maximum_filter(h1, 11), ndimage.maximum_filter(h1, 5)))
    hg = np.where(hg < -0.5, np.nan, hg)
    for la, lb, ha, hb in ((g[:, :-1], g[:, 1:], hg[:, :-1], hg[:, 1:]), (g[:-1], g[1:], hg[:-1], hg[1:])):
        sel = (la != lb) & (la > 0) & (lb > 0) & np.isfinite(ha) & np.isfinite(hb)
        for x, y, d in zip(la[sel].tolist(), lb[sel].tolist(), np.abs(ha[sel] - hb[sel]).tolist()):
            steps.setdefault((min(x, y), max(x, y)), []).append(d)
    parent = list(range(n + 1))

    def root(k: int) -> int:
        while parent[k] != k:
            k = parent[k]
        return k

    for (a, b), d in sorted(steps.items(), key=lambda kv: -len(kv[1])):
        if only is not None and (a, b) not in only:
            continue
        ta, tb = top[a - 1], top[b - 1]
        if len(d) < 5 or not np.isfinite(ta + tb) or abs(ta - tb) > max(0.01, 0.10 * max(ta, tb)):
            continue
        dc, ds = _colour_distance(col[a - 1], col[b - 1])
        if float(np.median(d)) > 0.015 or not (
            dc <= COLOUR_CLOSE or (ds < 0.6 * COLOUR_CLOSE and dc < 2 * COLOUR_CLOSE)
        ):
            continue
        ra, rb = root(a), root(b)
        if ra == rb:
            continue
        members = [k for k in range(1, n + 1) if root(k) in (ra, rb)]
        sol = _solidity(np.isin(lab, members), fill=True, unknown=wide)
        if sol >= solidity or (sol >= 0.55 and _joined_across(lab == a, lab == b)):
            parent[rb] = ra
    roots = np.array([root(k) for k in range(n + 1)])
    _, out = np.unique(roots[lab], return_inverse=True)
    return out.reshape(lab.shape)


def wall_neighbours(lab: np.ndarray, walls: list[tuple[int, int]], reach: int = 2) -> set[tuple[int, int]]:
    """The pairs (smaller label first) of a wall part ``w`` and a segment that borders both
    it and the item ``u`` above it (``walls``: pairs (w, u) from ``split_levels``), within
    ``reach`` pixels: the rest of the lower item beside the higher one."""
    from scipy import ndimage

    def touching(k: int) -> set[int]:
        m = lab == k
        ring = lab[ndimage.binary_dilation(m, iterations=reach) & ~m]
        return {int(j) for j in np.unique(ring) if j > 0 and j != k}

    out: set[tuple[int, int]] = set()
    for w, u in walls:
        for j in touching(w) & touching(u):
            out.add((min(w, j), max(w, j)))
    return out


def _joined_across(a: np.ndarray, b: np.ndarray, share: float = 0.6) -> bool:
    """The two masks meet along at least ``share`` of the narrower one's width (its largest
    inscribed disc): one piece continues into the other across its whole section (an item bent
    or seen around a bend), not two items that touch at a point or along a short stretch."""
    from scipy import ndimage

    ys, xs = np.nonzero(a | b)
    sl = (slice(max(ys.min() - 3, 0), ys.max() + 4), slice(max(xs.min() - 3, 0), xs.max() + 4))
    a, b = ndimage.binary_fill_holes(a[sl]), ndimage.binary_fill_holes(b[sl])
    band = a & ndimage.binary_dilation(b, iterations=2)  # two pixels deep along the contact
    width = 2 * min(float(ndimage.distance_transform_edt(m).max()) for m in (a, b))
    return float(band.sum()) / 2 >= share * width > 0


def join_split_supports(lab: np.ndarray, height: np.ndarray, colour: np.ndarray) -> np.ndarray:
    """Rejoin the pieces of one item's top that an item standing on it cuts apart: regions
    that border the same higher region, lie at the same height (medians within 1.5 cm, upper
    ends, their 90th percentiles, within max(2 cm, 20 %): a grey tin behind a grey box under
    a box shares the median height of the box's front, not its top, 66 mm for 90) and have
    the same colour."""
    from scipy import ndimage

    from ipack.perception.segment import COLOUR_CLOSE

    n = int(lab.max())
    if n < 3:
        return lab
    idx = np.arange(1, n + 1)
    top = np.asarray(ndimage.median(height, lab, idx))
    # (a piece's median mixes its top with its side; its upper end is the top itself)
    upper = np.asarray(
        ndimage.labeled_comprehension(height, lab, idx, lambda v: np.quantile(v, 0.9), float, 0.0)
    )
    col = np.stack([np.asarray(ndimage.mean(colour[..., k], lab, idx)) for k in range(3)], 1)
    parent = list(range(n + 1))

    def root(k: int) -> int:
        while parent[k] != k:
            k = parent[k]
        return k

    for k, sl in enumerate(ndimage.find_objects(lab), start=1):
        if sl is None:
            continue
        grown = tuple(slice(max(s.start - 2, 0), s.stop + 2) for s in sl)
        m = lab[grown] == k
        ring = lab[grown][ndimage.binary_dilation(m, iterations=2) & ~m]
        nbs = [int(j) for j in np.unique(ring) if j > 0 and j != k and top[j - 1] < top[k - 1] - 0.015]
        for a in nbs:
            for b in nbs:
                hi = max(upper[a - 1], upper[b - 1])
                if (
                    a < b
                    and abs(top[a - 1] - top[b - 1]) < 0.015
                    and abs(upper[a - 1] - upper[b - 1]) <= max(0.02, 0.2 * hi)
                ):
                    ca, cb = col[a - 1], col[b - 1]
                    if np.hypot(*(ca[1:] - cb[1:])) + 0.25 * abs(ca[0] - cb[0]) < COLOUR_CLOSE:
                        parent[root(b)] = root(a)
    roots = np.array([root(k) for k in range(n + 1)])
    _, out = np.unique(roots[lab], return_inverse=True)
    return out.reshape(lab.shape)


def _box(sl: tuple[slice, ...]) -> tuple[int, int, int, int]:
    return (sl[1].start, sl[0].start, sl[1].stop, sl[0].stop)


def _rises_from_below(mask: np.ndarray, depth: np.ndarray, below: np.ndarray) -> bool:
    """The region's surface continues (no depth jump) into pixels well below the table plane:
    a robot base, a chair back or a shelf beside the table, not an item standing on it."""
    from scipy import ndimage

    ys, xs = np.nonzero(mask)
    sl = (slice(max(ys.min() - 4, 0), ys.max() + 5), slice(max(xs.min() - 4, 0), xs.max() + 5))
    m, d = mask[sl], depth[sl]
    ring = ndimage.binary_dilation(m, iterations=3) & ~m & below[sl] & (d > 0)
    if ring.sum() < 10:
        return False
    near = ndimage.maximum_filter(np.where(m, d, 0.0), 7)
    return int((np.abs(d[ring] - near[ring]) < 0.03).sum()) >= 10


def _on_edge_line(uv: np.ndarray, extent: np.ndarray, edges: np.ndarray, band: float = 0.015) -> bool:
    """Nearly all of the region's points have their foot within ``band`` of the extent's
    boundary along one of the table's own ``edges`` (not where the image ends): a surface
    rising just behind the table's edge (a robot pedestal, a cabinet), whose foot the table
    hides; an item on the table has a top whose feet lie inside."""
    d = uv @ extent[:, :2].T + extent[:, 2]
    inside = -d.max(axis=1)  # distance inside the hull
    to_edge = -(uv @ edges[:, :2].T + edges[:, 2]).max(axis=1)
    return float(((inside < band) & (to_edge < band)).mean()) > 0.85


def _fragment(m: np.ndarray, measured: int, min_pixels: int) -> bool:
    """Too few measured pixels, or a strip (edge pixels, a shaded side) that an opening erases."""
    return measured < min_pixels or ndimage_opening(m).sum() < 0.25 * m.sum()


def ndimage_opening(m: np.ndarray) -> np.ndarray:
    from scipy import ndimage

    return ndimage.binary_opening(np.pad(m, 3), iterations=3)


def absorb_fragments(lab: np.ndarray, fg: np.ndarray, min_pixels: int) -> np.ndarray:
    """Give each fragment (see ``_fragment``) to the neighbour it shares the longest boundary
    with; fragments with no neighbour stay (the caller drops those too small to measure)."""
    from scipy import ndimage

    n = int(lab.max())
    for k, sl in enumerate(ndimage.find_objects(lab), start=1):
        if sl is None:
            continue
        grown = tuple(slice(max(s.start - 1, 0), s.stop + 1) for s in sl)
        m = lab[grown] == k
        if not m.any() or not _fragment(m, int((m & fg[grown]).sum()), min_pixels):
            continue
        ring = ndimage.binary_dilation(m) & ~m
        nb = lab[grown][ring]
        nb = nb[(nb > 0) & (nb != k)]
        if len(nb) >= 5:
            lab[grown][m] = np.bincount(nb, minlength=n + 1).argmax()
    return lab


LEVEL_BIN = 0.005  # m: height bins of the up-facing pixels
LEVEL_GAP = 0.01  # m: two top faces (a valley between them) this far apart in height: two items' tops
RIM = 0.04  # m: how far around an item's top face a support's rim seen beside it reaches


def split_levels(
    lab: np.ndarray,
    height: np.ndarray,
    up: np.ndarray,
    wall: np.ndarray,
    uv: np.ndarray,
    measured: np.ndarray,
    min_pixels: int,
    walls: list[tuple[int, int]] | None = None,
) -> np.ndarray:
    """Split a segment that holds two items' top faces: up-facing pixels (``up``) at two
    heights at least ``LEVEL_GAP`` apart, each a face of its own (``_top_levels``). A box of
    one colour beside a lower or higher one (their fronts flush, one plane with no crease) or
    on a box of its colour, a can on a tin, merged into one segment, measured as one item of
    both lengths or of both heights. ``uv``: plane coordinates (H, W, 2) of every pixel;
    ``height`` above the table; ``measured``: pixels with their own depth. Each part must keep
    ``min_pixels`` and 15 % of the segment. Returns the new labels; ``walls`` gets a pair
    (lower part, the item above it) of labels for each part split off as a wall below an
    item's only top face (``_wall_below``)."""
    from scipy import ndimage

    out = lab.copy()
    nxt = int(lab.max()) + 1
    for k, sl in enumerate(ndimage.find_objects(lab), start=1):
        if sl is None:
            continue
        m = lab[sl] == k
        found: list[tuple[np.ndarray, np.ndarray]] = []
        parts = _split_one(m, height[sl], up[sl], wall[sl], uv[sl], measured[sl], min_pixels, walls=found)
        labels = [k]
        for part in parts[1:]:
            out[sl][part] = nxt
            labels.append(nxt)
            nxt += 1
        for w, u in found:
            iw = [labels[i] for i, p in enumerate(parts) if p is w]
            iu = [labels[i] for i, p in enumerate(parts) if p is u]
            if walls is not None and iw and iu:
                walls.append((iw[0], iu[0]))
    return out


def _top_levels(m: np.ndarray, h: np.ndarray, up: np.ndarray, ok: np.ndarray) -> list[np.ndarray]:
    """The top faces in the mask ``m``, lowest first: runs of occupied 5 mm height bins of its
    measured up-facing pixels, each holding 100 px and 5 % of the mask in one connected patch
    (a face, not a band of a side wall crossing the level or noise); each face with all its
    pixels at that level (a support's top cut into pieces by what stands on it)."""
    from scipy import ndimage

    top = m & up & ok
    hs = h[top]
    if len(hs) < 200:
        return []
    bins = np.floor(hs / LEVEL_BIN).astype(int)
    lo = bins.min()
    counts = np.bincount(bins - lo)
    occupied = counts >= max(8, 0.01 * len(hs))
    runs, n = ndimage.label(occupied)
    need = max(100, 0.05 * int(m.sum()))
    out = []
    spans = [_valleys(counts, np.nonzero(runs == r)[0]) for r in range(1, n + 1)]
    for idx in (i for span in spans for i in span):
        a, b = (lo + idx[0]) * LEVEL_BIN, (lo + idx[-1] + 1) * LEVEL_BIN
        face = top & (h >= a) & (h < b)
        if face.sum() < need:
            continue
        patches, np_ = ndimage.label(face, structure=np.ones((3, 3)))
        sizes = np.bincount(patches.ravel())[1:]
        if np_ and sizes.max() >= need:
            out.append(face)  # all of it: the pieces of a support's top around what is on it
    return out


def _wall_below(
    m: np.ndarray,
    h: np.ndarray,
    wall_px: np.ndarray,
    uv: np.ndarray,
    ok: np.ndarray,
    face: np.ndarray,
    z_top: float,
    min_pixels: int,
    margin: float = 0.015,
    up_px: np.ndarray | None = None,
) -> np.ndarray | None:
    """The pixels of ``m`` that are an upright wall of another item below its only top face
    (``face``, at ``z_top``): measured pixels over ``margin`` outside that face's footprint
    rectangle in plan, 80 % of them on a vertical surface (``wall_px``) or facing up
    (``up_px``) 3 cm below ``z_top`` (a tin's rim beside the can on it; a ball's sides curve),
    spanning 3 cm of height and topping out 3 cm below ``z_top`` (a dark box's own side whose
    top dropout thinned reaches up to its top), with the pixels under their top connected to
    them, all that at least ``min_pixels`` and 15 % of the segment (the pixels outside the
    footprint alone under that only within ``RIM`` of it: a support's rim around the item on
    it, not a box's side beside it): the side of a support of the item's colour under it, the
    side of a tin under a can. None where there is none."""
    from scipy import ndimage

    from ipack.perception.geometry import footprint

    pix = m & ok
    dist = np.zeros(m.shape)
    dist[pix] = _rect_distance(uv[pix], footprint(uv[face]))
    pieces, n = ndimage.label(dist > margin, structure=np.ones((3, 3)))
    if n == 0:
        return None
    sizes = np.bincount(pieces.ravel())[1:]
    out = np.isin(pieces, 1 + np.nonzero(sizes >= 0.25 * sizes.max())[0])
    need = max(min_pixels, 0.15 * int(pix.sum()))
    # under that size only as a ring close around the face (within ``RIM`` of its footprint):
    # a support's rim and side around the item on it, not the side of a box beside it
    small = int(out.sum()) < need
    if small and float(np.quantile(dist[out], 0.95)) > RIM:
        return None
    z = h[out]
    # upright, or facing up well below the top face: the lower item's own top (a tin's rim
    # seen beside the can on it); a ball's sides curve between the two
    upright = wall_px[out] if up_px is None else wall_px[out] | (up_px[out] & (z < z_top - 0.03))
    if not out.any() or float(np.mean(upright)) < 0.8:
        return None
    top, span = float(np.quantile(z, 0.95)), float(np.quantile(z, 0.95) - np.quantile(z, 0.05))
    if top > z_top - 0.03 or span < 0.03:
        return None
    grown = ndimage.binary_propagation(out, mask=m & (~ok | (h <= top + 0.005)))
    if int((grown & ok).sum()) < need:  # the lower item: the wall and what continues it below
        return None
    rest = m & ~grown
    if int((rest & ok).sum()) < need:
        return None
    # not the item's own side further down (a shiny can's side below a dropout band, its top
    # face seen in part): in plan that lies on the item's own side above it
    own = rest & ok & wall_px & (h < z_top - 0.01)
    if int(own.sum()) >= 10 and _same_wall(uv[grown & ok], uv[own], 0.005):
        return None
    return grown


def _plan_distance(a: np.ndarray, b: np.ndarray, cap: int = 3000) -> np.ndarray:
    """Distance in plan from each point of ``a`` to the nearest of ``b`` (at most ``cap`` of
    them, evenly taken)."""
    from scipy.spatial import cKDTree

    if len(b) > cap:
        b = b[:: int(np.ceil(len(b) / cap))]
    return np.asarray(cKDTree(b).query(a)[0])


def _valleys(counts: np.ndarray, idx: np.ndarray, deep: float = 0.1) -> list[np.ndarray]:
    """The run of bins ``idx`` cut at its valleys: a bin holding under ``deep`` of the peaks
    on both sides of it (two top faces 1-2 cm apart whose noise tails meet)."""
    if len(idx) < 3:
        return [idx]
    c = counts[idx]
    k = 1 + int(np.argmin(c[1:-1]))
    if c[k] >= deep * min(c[:k].max(), c[k + 1 :].max()):
        return [idx]
    return _valleys(counts, idx[:k], deep) + _valleys(counts, idx[k + 1 :], deep)


def _rect_distance(uv: np.ndarray, rect: tuple[float, float, float, tuple[float, float]]) -> np.ndarray:
    """Plan distance of the points ``uv`` (N, 2) outside the rectangle (0 inside)."""
    L, W, yaw, (cx, cy) = rect
    c, s = np.cos(yaw), np.sin(yaw)
    loc = (uv - np.array([cx, cy])) @ np.array([[c, -s], [s, c]])
    return np.hypot(np.maximum(np.abs(loc[:, 0]) - L / 2, 0), np.maximum(np.abs(loc[:, 1]) - W / 2, 0))


def _split_one(
    m: np.ndarray,
    h: np.ndarray,
    up: np.ndarray,
    wall_px: np.ndarray,
    uv: np.ndarray,
    ok: np.ndarray,
    min_pixels: int,
    depth: int = 2,
    walls: list[tuple[np.ndarray, np.ndarray]] | None = None,
) -> list[np.ndarray]:
    """``m`` as [remainder, split-off parts...]: the highest top face's item is the pixels
    nearer its face's footprint rectangle than the lower face's, or over it (within 1 cm)
    and 1 cm above the lower face (an item standing on the other); the rest is the lower
    item, split again where it holds two faces itself."""
    from scipy import ndimage

    from ipack.perception.geometry import footprint

    levels = _top_levels(m, h, up, ok)
    if not levels or depth == 0:
        return [m]
    hi = levels[-1]
    z_hi = float(np.median(h[hi]))
    below = [f for f in levels[:-1] if z_hi - float(np.median(h[f])) >= LEVEL_GAP]
    if not below:
        wall = _wall_below(m, h, wall_px, uv, ok, hi, z_hi, min_pixels, up_px=up)
        if wall is None:
            return [m]
        parts = [wall, m & ~wall]
        if walls is not None:
            walls.append((parts[0], parts[1]))
        return parts
    lo = max(below, key=lambda f: int(f.sum()))  # the largest lower face
    z_lo = float(np.median(h[lo]))
    r_hi, r_lo = footprint(uv[hi]), footprint(uv[lo])
    pix = m & ok
    p = uv[pix]
    d_hi, d_lo = _rect_distance(p, r_hi), _rect_distance(p, r_lo)
    above = (d_hi <= 0.01) & (h[pix] > z_lo + 0.01)  # the higher item's own, over the lower top
    # lower down, nearer the higher face: the higher item's wall only where in plan it lies on
    # that item's own points above (one upright face: the taller of two boxes side by side),
    # not on a wall of its own (the side of a support larger than its top seen)
    near = (d_hi + 0.005 < d_lo) & ~above
    if near.any() and above.sum() >= 10:
        near[near] = _plan_distance(p[near], p[above]) < 0.005
    upper = above | near
    lab = np.zeros(m.shape, int)
    lab[pix] = np.where(upper, 1, 2)
    # pixels without depth go with the nearest measured pixel
    idx = ndimage.distance_transform_edt(lab == 0, return_distances=False, return_indices=True)
    lab = np.where(m, lab[tuple(idx)], 0)
    # each part keeps its large connected pieces; stray bits go to the other part
    for v in (1, 2):
        pieces, n = ndimage.label(lab == v)
        if n > 1:
            sizes = np.bincount(pieces.ravel())[1:]
            stray = np.isin(pieces, 1 + np.nonzero(sizes < 0.25 * sizes.max())[0])
            lab[stray] = 3 - v
    a, b = lab == 1, lab == 2
    need = max(min_pixels, 0.15 * int(pix.sum()))
    if int((a & ok).sum()) < need or int((b & ok).sum()) < need:
        return [m]
    rest = _split_one(b, h, up, wall_px, uv, ok, min_pixels, depth - 1, walls)
    return [rest[0], a, *rest[1:]]
