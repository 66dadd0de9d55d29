"""The six axis-aligned orientations of a box and their rotations.

Item frame: ``dims = [l, w, h]`` lie along the item's local x, y, z axes.
Orientation ``k`` places local axis ``PERMUTATIONS[k][a]`` along container axis ``a``, so the
placed extents are ``dims[PERMUTATIONS[k]]``. Rotations are proper (det = +1) and map item-frame
vectors to container-frame vectors: ``v_container = R @ v_item``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

#: Orientation index -> permutation of (l, w, h) onto (x, y, z).
PERMUTATIONS: tuple[tuple[int, int, int], ...] = (
    (0, 1, 2),  # 0: as given, h vertical
    (1, 0, 2),  # 1: turned 90 deg about z, h vertical
    (0, 2, 1),  # 2: w vertical
    (2, 0, 1),  # 3: w vertical, turned
    (1, 2, 0),  # 4: l vertical
    (2, 1, 0),  # 5: l vertical, turned
)
ALL_ORIENTATIONS: tuple[int, ...] = tuple(range(6))
#: Orientations that keep the item's own height axis vertical.
UPRIGHT_ORIENTATIONS: tuple[int, ...] = (0, 1)


def placed_dims(dims: tuple[float, float, float], k: int) -> tuple[float, float, float]:
    """Extents (x, y, z) in metres of an item with ``dims`` in orientation ``k``."""
    p = PERMUTATIONS[k]
    return (dims[p[0]], dims[p[1]], dims[p[2]])


@lru_cache(maxsize=6)
def rotation_matrix(k: int) -> np.ndarray:
    """(3, 3) proper rotation taking item-frame vectors to container-frame vectors."""
    p = PERMUTATIONS[k]
    r = np.zeros((3, 3))
    for axis in range(3):
        r[axis, p[axis]] = 1.0
    if np.linalg.det(r) < 0:
        r[0, p[0]] = -1.0
    r.setflags(write=False)
    return r


def quat_wxyz_from_matrix(r: np.ndarray) -> tuple[float, float, float, float]:
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix."""
    m = np.asarray(r, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = 2.0 * np.sqrt(tr + 1.0)
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s)
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = ((m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s)
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s)
    qa = np.array(q)
    qa /= np.linalg.norm(qa)
    if qa[0] < 0:
        qa = -qa
    return tuple(float(round(v, 12)) + 0.0 for v in qa)  # type: ignore[return-value]


def matrix_from_quat_wxyz(q: tuple[float, float, float, float]) -> np.ndarray:
    """(3, 3) rotation matrix of a unit quaternion in (w, x, y, z) order."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_wxyz(k: int) -> tuple[float, float, float, float]:
    """Quaternion (w, x, y, z) of orientation ``k``."""
    return quat_wxyz_from_matrix(rotation_matrix(k))
