"""Realistic tabletop frames rendered in PyBullet (extra ``ipack[sim]``), with ground truth:
a room (floor, the work table, a second table, a chair, a cabinet, a robot base on a
pedestal, an open container on a stand) and items on the table (boxes, upright cylinders,
spheres, thin items, irregular arcs, lying cans; touching pairs and stacks), seen by a camera
tilted 0-60 degrees. Sensor noise: ``ipack.perception.sensor``."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ipack.perception.camera import Camera
from ipack.perception.geometry import min_area_rect

TABLE_TOP = 0.74
PALETTE = [
    (200, 40, 40), (230, 200, 50), (40, 140, 60), (40, 80, 190), (240, 240, 230), (160, 90, 40),
    (230, 120, 30), (120, 50, 150), (25, 25, 30), (20, 30, 70), (180, 180, 190), (90, 160, 200),
]  # fmt: skip


@dataclass
class Part:
    """One visual primitive: box (half extents), cylinder (radius, length) or sphere (radius)."""

    shape: str
    size: tuple[float, ...]
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)


@dataclass
class TrueItem:
    """An item with its true dims (footprint l >= w, height) and rendering parts."""

    kind: str
    dims: tuple[float, float, float]
    parts: list[Part]
    colour: tuple[int, int, int]
    shiny: bool = False
    on: int | None = None  # index of the item it rests on


@dataclass
class Frame:
    """A rendered frame: exact depth, colour, per-pixel item index (-1 = not an item), the
    item list, the camera (with its true pose) and the dark/shiny surface masks."""

    rgb: np.ndarray
    depth: np.ndarray
    seg: np.ndarray
    items: list[TrueItem]
    camera: Camera
    dark: np.ndarray
    shiny: np.ndarray
    meta: dict = field(default_factory=dict)


def _yaw_q(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, float(np.sin(yaw / 2)), float(np.cos(yaw / 2)))


def _qmul(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float, float]:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def _footprint(parts: list[Part]) -> tuple[float, float]:
    """(length, width) of the minimum-area rectangle around the parts' footprint."""
    pts = []
    for p in parts:
        r = p.size[0] if p.shape != "box" else 0.0
        if p.shape == "box":
            hx, hy, hz = p.size
            corners = np.array(
                [[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
            )
            x, y, z, w = p.quat
            R = np.array(
                [
                    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
                ]
            )
            pts.append(corners @ R.T + np.array(p.pos))
        else:
            a = np.linspace(0, 2 * np.pi, 32, endpoint=False)
            pts.append(
                np.stack([p.pos[0] + r * np.cos(a), p.pos[1] + r * np.sin(a), np.full(32, p.pos[2])], 1)
            )
    allp = np.concatenate(pts)
    L, W, _, _ = min_area_rect(allp[:, :2])
    return L, W


def _item(kind: str, rng: np.random.Generator, x: float, y: float, z0: float, yaw: float) -> TrueItem:
    col = PALETTE[int(rng.integers(len(PALETTE)))]
    q = _yaw_q(yaw)
    if kind == "box":
        a, b = sorted(rng.uniform(0.05, 0.22, 2), reverse=True)
        h = rng.uniform(0.03, 0.2)
        return TrueItem(kind, (a, b, h), [Part("box", (a / 2, b / 2, h / 2), (x, y, z0 + h / 2), q)], col)
    if kind == "cylinder":
        d, h = rng.uniform(0.05, 0.1), rng.uniform(0.06, 0.2)
        return TrueItem(
            kind, (d, d, h), [Part("cylinder", (d / 2, h), (x, y, z0 + h / 2))], col, rng.random() < 0.4
        )
    if kind == "sphere":
        d = rng.uniform(0.06, 0.1)
        return TrueItem(kind, (d, d, d), [Part("sphere", (d / 2,), (x, y, z0 + d / 2))], col)
    if kind == "lying_can":
        d, h = rng.uniform(0.055, 0.085), rng.uniform(0.09, 0.16)
        quat = _qmul(q, (0.0, float(np.sin(np.pi / 4)), 0.0, float(np.cos(np.pi / 4))))  # axis along yaw
        return TrueItem(kind, (h, d, d), [Part("cylinder", (d / 2, h), (x, y, z0 + d / 2), quat)], col, True)
    if kind == "thin":
        a, b, h = rng.uniform(0.12, 0.18), rng.uniform(0.02, 0.07), rng.uniform(0.018, 0.025)
        return TrueItem(kind, (a, b, h), [Part("box", (a / 2, b / 2, h / 2), (x, y, z0 + h / 2), q)], col)
    # irregular: an arc of three segments (a banana-like item)
    seg, t = rng.uniform(0.06, 0.08), rng.uniform(0.03, 0.04)
    parts = []
    for k, bend in enumerate((-0.45, 0.0, 0.45)):
        a = yaw + bend
        cx = x + (k - 1) * seg * 0.9 * np.cos(yaw + bend / 2)
        cy = y + (k - 1) * seg * 0.9 * np.sin(yaw + bend / 2) + (0.012 if k != 1 else 0.0)
        parts.append(Part("box", (seg / 2, t / 2, t / 2), (cx, cy, z0 + t / 2), _yaw_q(a)))
    L, W = _footprint(parts)
    return TrueItem("irregular", (L, W, t), parts, (225, 205, 60))


def _fits(x: float, y: float, r: float, placed: list[tuple[float, float, float]], gap: float) -> bool:
    return all(np.hypot(x - a, y - b) > r + c + gap for a, b, c in placed)


def tabletop_items(
    rng: np.random.Generator, n: int, clutter: bool, half: tuple[float, float]
) -> list[TrueItem]:
    """``n`` items on the table (z = TABLE_TOP); with ``clutter`` also a touching pair, a
    stack of two and a can standing on a tin."""
    kinds = ["box", "box", "cylinder", "sphere", "thin", "irregular", "lying_can"]
    items: list[TrueItem] = []
    placed: list[tuple[float, float, float]] = []
    rx, ry = half[0] - 0.12, half[1] - 0.12
    if clutter:
        _clusters(rng, items, placed, rx, ry)
    tries = 0
    while len(items) < n and tries < 400:
        tries += 1
        kind = kinds[int(rng.integers(len(kinds)))]
        x, y, yaw = rng.uniform(-rx, rx), rng.uniform(-ry, ry), rng.uniform(-np.pi, np.pi)
        it = _item(kind, rng, x, y, TABLE_TOP, yaw)
        r = np.hypot(it.dims[0], it.dims[1]) / 2
        if _fits(x, y, r, placed, 0.015 if clutter else 0.04):
            items.append(it)
            placed.append((x, y, r))
    return items


def _clusters(rng: np.random.Generator, items: list[TrueItem], placed: list, rx: float, ry: float) -> None:
    for cluster in ("touching", "stack", "can_on_tin"):
        for _ in range(50):
            x, y, yaw = rng.uniform(-rx, rx), rng.uniform(-ry, ry), rng.uniform(-np.pi, np.pi)
            if cluster == "touching":
                a = _item("box", rng, x, y, TABLE_TOP, yaw)
                l2, w2, h2 = a.dims[0] * rng.uniform(0.6, 1.0), a.dims[1], rng.uniform(0.04, 0.2)
                off = a.dims[0] / 2 + 0.002 + l2 / 2
                bx, by = x + off * np.cos(yaw), y + off * np.sin(yaw)
                col = PALETTE[int(rng.integers(len(PALETTE)))]
                part = Part("box", (l2 / 2, w2 / 2, h2 / 2), (bx, by, TABLE_TOP + h2 / 2), _yaw_q(yaw))
                b = TrueItem("box", (max(l2, w2), min(l2, w2), h2), [part], col)
                group, r = [a, b], off + max(a.dims[0], l2) / 2
                x, y = (x + bx) / 2, (y + by) / 2
            elif cluster == "stack":
                a = _item("box", rng, x, y, TABLE_TOP, yaw)
                top = TABLE_TOP + a.dims[2]
                l2, w2 = a.dims[0] * rng.uniform(0.5, 0.8), a.dims[1] * rng.uniform(0.5, 0.9)
                h2 = rng.uniform(0.04, 0.12)
                col = PALETTE[int(rng.integers(len(PALETTE)))]
                b = TrueItem(
                    "box",
                    (max(l2, w2), min(l2, w2), h2),
                    [Part("box", (l2 / 2, w2 / 2, h2 / 2), (x, y, top + h2 / 2), _yaw_q(yaw + 0.3))],
                    col,
                    on=len(items),
                )
                group, r = [a, b], np.hypot(a.dims[0], a.dims[1]) / 2
            else:
                d, h = rng.uniform(0.09, 0.12), rng.uniform(0.04, 0.07)
                a = TrueItem(
                    "cylinder",
                    (d, d, h),
                    [Part("cylinder", (d / 2, h), (x, y, TABLE_TOP + h / 2))],
                    (180, 180, 190),
                    True,
                )
                d2, h2 = rng.uniform(0.055, 0.07), rng.uniform(0.08, 0.12)
                col = PALETTE[int(rng.integers(len(PALETTE)))]
                b = TrueItem(
                    "cylinder",
                    (d2, d2, h2),
                    [Part("cylinder", (d2 / 2, h2), (x, y, TABLE_TOP + h + h2 / 2))],
                    col,
                    on=len(items),
                )
                group, r = [a, b], d / 2
            if _fits(x, y, r, placed, 0.02):
                items.extend(group)
                placed.append((x, y, r))
                break
