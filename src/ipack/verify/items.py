"""Per-item rules of the validator: container, orientation, placed dims, pose, recorded shape
and containment, with the numeric parts vectorised over all placed items."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ipack.model import Container, Item, Placement, Scene
from ipack.model.orientation import placed_dims

#: Adds one violation: (kind, items, message).
Add = Callable[[str, tuple[str, ...], str], None]


def rotations(quats: np.ndarray) -> np.ndarray:
    """(n, 3, 3) rotation matrices of (n, 4) quaternions in (w, x, y, z) order."""
    w, x, y, z = quats.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def _close(a: np.ndarray, b: np.ndarray, atol: float) -> np.ndarray:
    """Row-wise ``np.allclose`` (same rtol)."""
    return np.isclose(a, b, atol=atol).reshape(len(a), -1).all(axis=1)


def shape_record(it: Item, p: Placement) -> str:
    """A recorded shape or cylinder axis that contradicts the scene ('' when consistent)."""
    if p.shape is not None and p.shape is not it.resolved_shape:
        return f"item '{it.id}' recorded as {p.shape.value}, the scene makes it {it.resolved_shape.value}"
    if p.shape is not None and p.cylinder_axis != it.placed_axis(p.orientation):
        return (
            f"item '{it.id}' records cylinder axis {p.cylinder_axis}, orientation {p.orientation} "
            f"puts it along {it.placed_axis(p.orientation)}"
        )
    return ""


def check_items(
    scene: Scene, box: Container, items: Sequence[Item], pls: Sequence[Placement], tol: float, add: Add
) -> None:
    """Every per-item rule for the placed ``items`` (placements ``pls``, same order)."""
    if not pls:
        return
    dims = np.array([p.dims for p in pls], dtype=float)
    pos = np.array([p.position for p in pls], dtype=float)
    expect = np.array([placed_dims(it.dims, p.orientation) for it, p in zip(items, pls)], dtype=float)
    raw = np.array([it.dims for it in items], dtype=float)
    rot = rotations(np.array([p.quat_wxyz for p in pls], dtype=float))
    unit = _close(rot @ rot.transpose(0, 2, 1), np.broadcast_to(np.eye(3), rot.shape), 1e-6)
    turns = _close(np.einsum("nij,nj->ni", np.abs(rot), raw), dims, tol)
    dims_ok = _close(dims, expect, tol)
    centre_ok = _close(pos + dims / 2, np.array([p.center for p in pls], dtype=float), tol)
    inside = _inside(box, pos, dims, scene.settings.padding, tol)
    for n, (it, p) in enumerate(zip(items, pls)):
        i = it.id
        if p.container_id != box.id:
            add("container", (i,), f"item '{i}' is in container '{p.container_id}', plan chose '{box.id}'")
        allowed = scene.allowed_orientations(it)
        if p.orientation not in allowed:
            add("orientation", (i,), f"item '{i}' uses orientation {p.orientation}, allowed {list(allowed)}")
        if not dims_ok[n]:
            e = placed_dims(it.dims, p.orientation)
            add("dims", (i,), f"item '{i}' placed dims {p.dims} != {e} for orientation {p.orientation}")
        if not unit[n]:
            add("pose", (i,), f"item '{i}' quaternion is not a unit rotation")
        elif not turns[n]:
            add("pose", (i,), f"item '{i}' quaternion does not turn dims {it.dims} into {p.dims}")
        if why := shape_record(it, p):
            add("shape", (i,), why)
        if not centre_ok[n]:
            add("pose", (i,), f"item '{i}' centre {p.center} != position + dims/2")
        if not inside[n]:
            add(
                "containment",
                (i,),
                f"item '{i}' at {p.position} size {p.dims} sticks out of "
                f"container '{box.id}' {box.dims} (padding {scene.settings.padding} m)",
            )


def _inside(box: Container, pos: np.ndarray, dims: np.ndarray, pad: float, tol: float) -> np.ndarray:
    """Per item: inside the container, ``pad`` from the walls (not from floor or lid)."""
    L, W, H = box.dims
    top = pos + dims
    return ~(
        (pos[:, 0] < pad - tol)
        | (pos[:, 1] < pad - tol)
        | (pos[:, 2] < -tol)
        | (top[:, 0] > L - pad + tol)
        | (top[:, 1] > W - pad + tol)
        | (top[:, 2] > H + tol)
    )
