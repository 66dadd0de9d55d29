"""Start poses on the table (pure geometry, no simulator)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ipack import Item
from ipack.errors import IpackError
from ipack.execute.layout import TABLE_REGION, overlap, random_layout, rect, shelf_layout, start_layout


def _items(n: int, dims: tuple[float, float, float] = (0.1, 0.05, 0.03)) -> list[Item]:
    return [Item(id=f"i{k}", dims=dims) for k in range(n)]


def test_rect_has_its_length_along_yaw():
    r = rect(1.0, 2.0, math.pi / 2, 0.4, 0.2)
    np.testing.assert_allclose(r.mean(axis=0), [1.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(np.ptp(r[:, 1]), 0.4, atol=1e-12)  # the length runs along y
    np.testing.assert_allclose(np.ptp(r[:, 0]), 0.2, atol=1e-12)


def test_overlap_separates_by_an_axis_of_either_rectangle():
    a = rect(0, 0, 0, 1, 1)
    assert overlap(a, rect(0.9, 0, 0, 1, 1))
    assert not overlap(a, rect(1.1, 0, 0, 1, 1))
    # turned by 45 degrees: the axis-aligned boxes would overlap, the real ones do not
    assert not overlap(a, rect(1.2, 1.2, math.pi / 4, 1, 0.2))


def test_random_layout_keeps_items_apart_inside_the_region():
    items = _items(5)
    poses = random_layout(items, np.random.default_rng(0))
    assert poses is not None and sorted(p.item.id for p in poses) == sorted(it.id for it in items)
    rects = [rect(p.x, p.y, p.yaw, p.item.dims[0] + 0.03, p.item.dims[1] + 0.03) for p in poses]
    (x0, x1), (y0, y1) = TABLE_REGION
    for k, r in enumerate(rects):
        assert r[:, 0].min() >= x0 and r[:, 0].max() <= x1 and r[:, 1].min() >= y0 and r[:, 1].max() <= y1
        assert not any(overlap(r, q) for q in rects[k + 1 :])
    assert all(p.geom == "box" for p in poses)


def test_the_same_seed_gives_the_same_layout():
    items = _items(6)
    a = start_layout(items, np.random.default_rng(7))
    b = start_layout(items, np.random.default_rng(7))
    c = start_layout(items, np.random.default_rng(8))
    assert a == b and a != c


def test_too_many_items_for_random_poses_fall_back_to_rows():
    items = _items(14, (0.12, 0.07, 0.03))
    assert random_layout(items, np.random.default_rng(0)) is None
    poses = start_layout(items, np.random.default_rng(0))
    assert len(poses) == 14
    for p in poses:  # rows: long sides along y, turned by at most 0.15 rad
        assert abs(p.yaw - math.pi / 2) <= 0.15


def test_no_room_for_rows_names_the_item():
    with pytest.raises(IpackError, match="no room on the table for item 'i"):
        shelf_layout(_items(40, (0.2, 0.15, 0.03)), np.random.default_rng(0))
