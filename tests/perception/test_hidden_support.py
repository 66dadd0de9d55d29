"""An item standing on a support that a taller item in front hides, the support seen only as a
thin upright strip (left out as a side of something), is measured from that strip's top, not
from the table (development frames 2005 and 22005 at 45 degrees: a green box on a brown box
behind a white one measured 261 mm tall for 71; a can on a tin behind a box 161 mm for 107)."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.perception.geometry import Measured
from ipack.perception.tracking import mask_iou
from tests.perception.frames import perceived


@pytest.mark.parametrize(("fs", "top"), [(2005, 3), (22005, 5)])
def test_item_on_a_hidden_support(fs: int, top: int) -> None:
    fr, res = perceived(fs)  # the bench's own noisy frame
    assert fr.items[top].on is not None
    iou, k = max((mask_iou(d.mask, fr.seg == top), k) for k, d in enumerate(res.detections))
    assert iou > 0.6
    assert abs(res.scene.items[k].dims[2] - fr.items[top].dims[2]) < 0.02


def _box_points(x0: float, x1: float, y0: float, y1: float, z0: float, z1: float) -> np.ndarray:
    g = np.stack(np.meshgrid(np.linspace(x0, x1, 12), np.linspace(y0, y1, 12), indexing="ij"), -1).reshape(
        -1, 2
    )
    top = np.c_[g, np.full(len(g), z1)]
    side = np.c_[np.linspace(x0, x1, 60), np.full(60, y0), np.linspace(z0, z1, 60)]
    return np.concatenate([top, side])


def test_a_strip_beside_the_item_or_at_table_level_is_no_support() -> None:
    from ipack.perception.pipeline import on_hidden_support

    item = _box_points(0.0, 0.10, 0.0, 0.05, 0.20, 0.27)  # only its upper part seen
    m = Measured(dims=(0.10, 0.05, 0.27), centre=(0.05, 0.025), yaw=0.0, points=len(item))
    under = np.c_[np.full(40, 0.02), np.full(40, -0.01), np.linspace(0.17, 0.19, 40)]
    lifted = on_hidden_support(item, [under], m)
    assert lifted is not None and abs(lifted.dims[2] - 0.08) < 0.015  # from the strip's top
    away = under + np.array([0.2, 0.0, 0.0])  # 10 cm beside its footprint
    assert on_hidden_support(item, [away], m) is None
    low = np.c_[under[:, :2], np.linspace(0.0, 0.02, 40)]  # a strip at the table's level
    assert on_hidden_support(item, [low], m) is None
    feet = np.concatenate([item, np.c_[item[:50, :2], np.zeros(50)]])  # its feet seen on the table
    assert on_hidden_support(feet, [under], m) is None
