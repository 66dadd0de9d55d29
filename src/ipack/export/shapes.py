"""The primitive an exported item is drawn as: a box, a cylinder along its axis, or a sphere."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ipack.model import Item, Placement, Shape
from ipack.model.orientation import quat_wxyz_from_matrix, rotation_matrix

#: rotations taking local z onto item axis 0 (x), 1 (y), 2 (z)
_Z_TO_AXIS = (
    np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),
    np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),
    np.eye(3),
)


@dataclass(frozen=True)
class Primitive:
    """``kind`` box | cylinder | sphere. Box: ``size`` = full sides in the item frame, the pose's
    rotation is the placement's. Cylinder: (radius, length) along the primitive's local z;
    sphere: (radius,). ``local_quat_wxyz`` turns the primitive's frame into the item frame,
    ``quat_wxyz`` into the container frame."""

    kind: str
    size: tuple[float, ...]
    local_quat_wxyz: tuple[float, float, float, float]
    quat_wxyz: tuple[float, float, float, float]


def primitive(item: Item, p: Placement) -> Primitive:
    """How ``item`` placed as ``p`` is exported (inscribed in its box for round shapes)."""
    shape = item.resolved_shape
    ident = (1.0, 0.0, 0.0, 0.0)
    if shape is Shape.CYLINDER:
        a = item.axis
        others = [item.dims[k] for k in range(3) if k != a]
        local = _Z_TO_AXIS[a]
        quat = quat_wxyz_from_matrix(rotation_matrix(p.orientation) @ local)
        return Primitive("cylinder", (min(others) / 2, item.dims[a]), quat_wxyz_from_matrix(local), quat)
    if shape is Shape.SPHERE:
        return Primitive("sphere", (min(item.dims) / 2,), ident, p.quat_wxyz)
    return Primitive("box", tuple(item.dims), ident, p.quat_wxyz)
