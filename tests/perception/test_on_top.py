"""An item whose lowest points sit on a lower item's top rests on it where that top is seen
on more than half the angle around it (a box on a larger box); a taller item behind a lower
one that hides its feet, whose top lies on one side of it only, does not."""

from __future__ import annotations

import numpy as np

from ipack.perception.geometry import _on_top


def _box_faces(rng: np.random.Generator, half: float, base: float, top: float, sides: int = 2) -> np.ndarray:
    """Points on the top and the front faces (-x, and -y for two) of a box centred on the origin."""
    n = 800
    u, z = rng.uniform(-half, half, n), rng.uniform(base, top, n)
    faces = [np.c_[np.full(n, -half), u, z], np.c_[u, np.full(n, -half), z]][:sides]
    faces.append(np.c_[rng.uniform(-half, half, (n, 2)), np.full(n, top)])
    return np.concatenate(faces)


def test_a_box_on_a_larger_box_sits_on_its_top():
    rng = np.random.default_rng(0)
    item = _box_faces(rng, 0.04, 0.10, 0.20)
    xy = rng.uniform(-0.10, 0.10, (4000, 2))
    xy = xy[(np.abs(xy) > 0.045).any(axis=1)]  # the support's top around the item's footprint
    xy = xy[(xy[:, 0] < 0.02) | (xy[:, 1] < 0.02)]  # less what the item hides behind it
    support = np.c_[xy, np.full(len(xy), 0.10)]
    assert _on_top(item, support, 0.10)


def test_a_taller_item_behind_a_lower_one_does_not_sit_on_it():
    rng = np.random.default_rng(1)
    item = _box_faces(rng, 0.04, 0.10, 0.20, sides=1)  # seen from -x, its feet hidden by the box in front
    xy = np.c_[rng.uniform(-0.14, -0.041, 2000), rng.uniform(-0.05, 0.05, 2000)]
    support = np.c_[xy, np.full(len(xy), 0.10)]  # the lower box's top, in front only
    assert not _on_top(item, support, 0.10)
