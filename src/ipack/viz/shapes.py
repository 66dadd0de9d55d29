"""What the viewer and the figure share: one colour per placement step, and each item's solid
(box, cylinder along its placed axis, or ellipsoid) as a triangle mesh in millimetres."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ipack.model import Item, Placement, Shape
from ipack.model.orientation import PERMUTATIONS

#: Tableau 10 then four more: the same colour for step k in the HTML viewer and the PNG.
PALETTE = (
    "#4e79a7",
    "#f28e2b",
    "#e15759",
    "#76b7b2",
    "#59a14f",
    "#edc948",
    "#b07aa1",
    "#ff9da7",
    "#9c755f",
    "#bab0ac",
    "#1f77b4",
    "#2ca02c",
    "#d62728",
    "#9467bd",
)
HIGHLIGHT = "#ff0000"  #: outline of the newly placed item in a step image (in no palette colour)
SEGMENTS = 24  #: facets around a cylinder or an ellipsoid
#: the 12 edges of a box as vertex pairs of ``box_mesh``
BOX_EDGES = ((0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7))


def colour(order: int) -> str:
    """Hex colour of the item placed at step ``order`` (0-based)."""
    return PALETTE[order % len(PALETTE)]


@dataclass(frozen=True)
class Solid:
    """An item's drawn shape: ``axis`` is the container axis of a cylinder's axis."""

    shape: Shape
    axis: int | None = None


def _item_axis(item: Item) -> int:
    """The item axis a cylinder runs along: the side whose two others are closest (ties: h)."""
    given = getattr(item, "axis", None)
    if isinstance(given, int):
        return given
    d = item.dims

    def spread(ax: int) -> float:
        a, b = (d[k] for k in range(3) if k != ax)
        return abs(a - b) / max(a, b)

    return min((2, 0, 1), key=spread)


def solid(p: Placement, item: Item | None) -> Solid:
    """The shape to draw: what the plan records, else the item's (resolved) shape, else a box.
    Irregular items and bags are drawn as their boxes."""
    shape = getattr(p, "shape", None)
    if shape is None and item is not None:
        shape = getattr(item, "resolved_shape", None) or item.shape
    if shape is Shape.SPHERE:
        return Solid(Shape.SPHERE)
    if shape is Shape.CYLINDER:
        axis = getattr(p, "cylinder_axis", None)
        if axis is None:
            axis = PERMUTATIONS[p.orientation].index(_item_axis(item)) if item is not None else 2
        return Solid(Shape.CYLINDER, axis)
    return Solid(Shape.BOX)


Mesh = tuple[list[tuple[float, float, float]], list[tuple[int, int, int]]]


def box_mesh(lo: tuple[float, ...], size: tuple[float, ...]) -> Mesh:
    """Vertices and triangles of an axis-aligned box."""
    x, y, z = lo
    dx, dy, dz = size
    v = [(x + dx * i, y + dy * j, z + dz * k) for k in (0, 1) for j in (0, 1) for i in (0, 1)]
    quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    tris = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return v, tris


def _frame(axis: int) -> tuple[int, int, int]:
    """(u, v, w) container axes: w along the solid's axis, u and v across it."""
    u, v = (k for k in range(3) if k != axis)
    return u, v, axis


def cylinder_mesh(lo: tuple[float, ...], size: tuple[float, ...], axis: int, n: int = SEGMENTS) -> Mesh:
    """A cylinder (elliptic if its box's cross-section is not square) filling its box."""
    u, v, w = _frame(axis)
    c = [lo[k] + size[k] / 2 for k in range(3)]
    verts: list[tuple[float, float, float]] = []
    for end in (0.0, 1.0):
        for s in range(n):
            a = 2 * math.pi * s / n
            p = [0.0, 0.0, 0.0]
            p[u] = c[u] + size[u] / 2 * math.cos(a)
            p[v] = c[v] + size[v] / 2 * math.sin(a)
            p[w] = lo[w] + size[w] * end
            verts.append((p[0], p[1], p[2]))
    for end in (0.0, 1.0):  # cap centres
        p = list(c)
        p[w] = lo[w] + size[w] * end
        verts.append((p[0], p[1], p[2]))
    tris = []
    for s in range(n):
        t = (s + 1) % n
        tris += [(s, t, n + t), (s, n + t, n + s), (2 * n, t, s), (2 * n + 1, n + s, n + t)]
    return verts, tris


def ellipsoid_mesh(lo: tuple[float, ...], size: tuple[float, ...], n: int = SEGMENTS) -> Mesh:
    """An ellipsoid touching the faces of its box."""
    c = [lo[k] + size[k] / 2 for k in range(3)]
    r = [size[k] / 2 for k in range(3)]
    rings = n // 2
    verts = [(c[0], c[1], c[2] - r[2])]
    for i in range(1, rings):
        th = math.pi * i / rings
        for s in range(n):
            ph = 2 * math.pi * s / n
            verts.append(
                (
                    c[0] + r[0] * math.sin(th) * math.cos(ph),
                    c[1] + r[1] * math.sin(th) * math.sin(ph),
                    c[2] - r[2] * math.cos(th),
                )
            )
    verts.append((c[0], c[1], c[2] + r[2]))
    top = len(verts) - 1
    tris = [(0, 1 + (s + 1) % n, 1 + s) for s in range(n)]
    for i in range(rings - 2):
        a0, b0 = 1 + i * n, 1 + (i + 1) * n
        for s in range(n):
            t = (s + 1) % n
            tris += [(a0 + s, a0 + t, b0 + t), (a0 + s, b0 + t, b0 + s)]
    last = 1 + (rings - 2) * n
    tris += [(top, last + s, last + (s + 1) % n) for s in range(n)]
    return verts, tris


def item_mesh(p: Placement, item: Item | None, scale: float = 1000.0) -> Mesh:
    """The placed item's solid as a mesh, in metres x ``scale`` (default millimetres)."""
    lo = tuple(v * scale for v in p.position)
    size = tuple(v * scale for v in p.dims)
    s = solid(p, item)
    if s.shape is Shape.SPHERE:
        return ellipsoid_mesh(lo, size)
    if s.shape is Shape.CYLINDER and s.axis is not None:
        return cylinder_mesh(lo, size, s.axis)
    return box_mesh(lo, size)


def outline(p: Placement, item: Item | None, scale: float = 1000.0) -> list[list[tuple[float, float, float]]]:
    """Polylines that outline the solid: a box's 12 edges, a cylinder's two rims, an
    ellipsoid's equator."""
    lo = tuple(v * scale for v in p.position)
    size = tuple(v * scale for v in p.dims)
    s = solid(p, item)
    if s.shape is Shape.BOX:
        v, _ = box_mesh(lo, size)
        return [[v[a], v[b]] for a, b in BOX_EDGES]
    axis = s.axis if s.axis is not None else 2
    u, v_, w = _frame(axis)
    c = [lo[k] + size[k] / 2 for k in range(3)]
    ends = (0.0, 1.0) if s.shape is Shape.CYLINDER else (0.5,)
    out = []
    for end in ends:
        ring = []
        for step in range(SEGMENTS + 1):
            a = 2 * math.pi * step / SEGMENTS
            q = [0.0, 0.0, 0.0]
            q[u] = c[u] + size[u] / 2 * math.cos(a)
            q[v_] = c[v_] + size[v_] / 2 * math.sin(a)
            q[w] = lo[w] + size[w] * end
            ring.append((q[0], q[1], q[2]))
        out.append(ring)
    return out
