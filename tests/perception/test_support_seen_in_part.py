"""An item whose lowest points sit on a lower item's top rests on it when 40 % of its points lie
over that item's footprint (a support seen in part: the rest hidden by what stands on it, by an
item in front, or by dropout on a dark top); an item beside a lower one does not."""

from __future__ import annotations

import numpy as np

from ipack.perception.geometry import Measured, _lies_over


def _box_points(
    rng: np.random.Generator, x0: float, x1: float, z0: float, z1: float, n: int = 1500, n_front: int = 1500
) -> np.ndarray:
    """Points on the top (z1) and the front face (y = 0, z0..z1) of a box over x0..x1."""
    top = np.c_[rng.uniform(x0, x1, n), rng.uniform(0.0, 0.08, n), np.full(n, z1)]
    front = np.c_[rng.uniform(x0, x1, n_front), np.zeros(n_front), rng.uniform(z0, z1, n_front)]
    return np.concatenate([top, front])


def test_an_item_half_over_a_support_seen_in_part_with_its_base_on_its_top_lies_over_it():
    rng = np.random.default_rng(0)
    support = _box_points(rng, 0.0, 0.12, 0.0, 0.11)  # seen: 12 cm of a longer box
    seen = Measured(dims=(0.12, 0.08, 0.11), centre=(0.06, 0.04), yaw=0.0, points=len(support))
    top = _box_points(rng, 0.0, 0.2, 0.11, 0.22, 2000, 0)  # 20 cm long, its front face seen
    front = _box_points(rng, 0.0, 0.12, 0.11, 0.22, 0, 500)  # over the support's part in view
    item = np.concatenate([top, front])  # 72 % within 1 cm of the part seen, 30 % 1 cm inside
    assert _lies_over(item, support, 0.11, seen)


def test_an_item_half_over_but_its_base_away_from_the_lower_top_does_not():
    rng = np.random.default_rng(1)
    support = _box_points(rng, 0.0, 0.12, 0.0, 0.11)
    seen = Measured(dims=(0.12, 0.08, 0.11), centre=(0.06, 0.04), yaw=0.0, points=len(support))
    item = _box_points(rng, 0.0, 0.2, 0.16, 0.25, 2000, 500)  # its lowest points 5 cm above that top
    assert not _lies_over(item, support, 0.11, seen)


def test_an_item_beside_a_lower_one_does_not():
    rng = np.random.default_rng(2)
    support = _box_points(rng, 0.0, 0.08, 0.0, 0.11)
    seen = Measured(dims=(0.08, 0.08, 0.11), centre=(0.04, 0.04), yaw=0.0, points=len(support))
    item = _box_points(rng, 0.085, 0.2, 0.11, 0.22)  # feet hidden behind it, beside it in plan
    assert not _lies_over(item, support, 0.11, seen)


def test_frame_35002_a_box_on_a_dark_box_whose_top_dropout_hides_counts_from_its_top():
    """The orange box (168 x 124 x 110 mm) on a dark box: measured 228 mm high from the table
    before (the dark top's dropout left a 190 x 80 mm strip of the support, under 75 % of the
    box over it)."""
    from ipack.perception.tracking import mask_iou

    from .frames import perceived

    fr, res = perceived(35002)
    k = max(range(len(res.detections)), key=lambda i: mask_iou(res.detections[i].mask, fr.seg == 3))
    assert abs(res.scene.items[k].dims[2] - 0.110) < 0.02


def test_the_tall_box_of_a_touching_pair_behind_the_lower_one_does_not():
    """Its front face stands on the lower box's far edge (within 1 cm of its rectangle, half
    its points), its top beyond: nothing lies 1 cm inside the lower box's rectangle."""
    rng = np.random.default_rng(3)
    support = _box_points(rng, 0.0, 0.08, 0.0, 0.06)
    seen = Measured(dims=(0.08, 0.08, 0.06), centre=(0.04, 0.04), yaw=0.0, points=len(support))
    n = 1500
    front = np.c_[np.full(n, 0.081), rng.uniform(0.0, 0.08, n), rng.uniform(0.06, 0.14, n)]
    top = np.c_[rng.uniform(0.1, 0.2, n), rng.uniform(0.0, 0.08, n), np.full(n, 0.14)]
    assert not _lies_over(np.concatenate([front, top]), support, 0.06, seen)
