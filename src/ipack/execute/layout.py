"""Where the items start: random poses on the table's start region, or dense rows when random
poses do not fit. Pure geometry (numpy): poses are computed, the world places the bodies."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ipack.errors import IpackError
from ipack.model import Item

#: x and y range (m) of the table region where items start.
TABLE_REGION = ((0.22, 0.70), (-0.265, 0.265))
#: Tries per item for a random pose clear of the items placed before it.
RANDOM_TRIES = 3000


@dataclass(frozen=True)
class StartPose:
    """An item lying on the table: centre (x, y), yaw of its long side, simulated primitive."""

    item: Item
    geom: str
    x: float
    y: float
    yaw: float


def rect(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    """Corners (4 x 2) of a rectangle centred at (x, y) with its length along ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    u, v = np.array([c, s]) * length / 2, np.array([-s, c]) * width / 2
    return np.array([[x, y]]) + np.array([u + v, u - v, -u - v, -u + v])


def overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test for two convex quadrilaterals."""
    for poly in (a, b):
        for k in range(4):
            e = poly[(k + 1) % 4] - poly[k]
            n = np.array([-e[1], e[0]])
            pa, pb = a @ n, b @ n
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def _geom(item: Item) -> str:
    return item.shape.value if item.shape is not None else "box"


def random_layout(
    items: Sequence[Item], rng: np.random.Generator, region: tuple = TABLE_REGION, clearance: float = 0.03
) -> list[StartPose] | None:
    """Random poses (largest footprint first), each footprint grown by ``clearance`` inside
    ``region`` and clear of the others; None when an item finds no such pose."""
    placed: list[np.ndarray] = []
    out = []
    (x0, x1), (y0, y1) = region
    for it in sorted(items, key=lambda i: -i.dims[0] * i.dims[1]):
        for _ in range(RANDOM_TRIES):
            yaw = float(rng.uniform(-1.2, 1.2))
            r = rect(
                float(rng.uniform(x0, x1)),
                float(rng.uniform(y0, y1)),
                yaw,
                it.dims[0] + clearance,
                it.dims[1] + clearance,
            )
            inside = (
                r[:, 0].min() >= x0 and r[:, 0].max() <= x1 and r[:, 1].min() >= y0 and r[:, 1].max() <= y1
            )
            if inside and not any(overlap(r, q) for q in placed):
                break
        else:
            return None
        placed.append(r)
        cx, cy = r.mean(axis=0)
        out.append(StartPose(it, _geom(it), float(cx), float(cy), yaw))
    return out


def shelf_layout(
    items: Sequence[Item], rng: np.random.Generator, region: tuple = TABLE_REGION, gap: float = 0.03
) -> list[StartPose]:
    """Dense fallback: rows across ``region`` (long sides along y), each item turned by a small
    random yaw; an error names the first item that finds no room."""
    (x0, x1), (y0, y1) = region
    x, y, row_depth = x0, y0, 0.0
    out = []
    for it in sorted(items, key=lambda i: -i.dims[1]):
        L, W = it.dims[0], it.dims[1]  # the long side runs along y in a row
        if y + L > y1:
            x, y, row_depth = x + row_depth + gap, y0, 0.0
        if x + W > x1:
            raise IpackError(
                f"no room on the table for item '{it.id}' (the start region "
                f"is {x1 - x0:.2f} x {y1 - y0:.2f} m)"
            )
        yaw = math.pi / 2 + float(rng.uniform(-0.15, 0.15))
        out.append(StartPose(it, _geom(it), x + W / 2, y + L / 2, yaw))
        y += L + gap
        row_depth = max(row_depth, W)
    return out


def start_layout(items: Sequence[Item], rng: np.random.Generator) -> list[StartPose]:
    """Random poses if they fit, else rows (drawing on after the random tries)."""
    poses = random_layout(items, rng)
    return poses if poses is not None else shelf_layout(items, rng)
