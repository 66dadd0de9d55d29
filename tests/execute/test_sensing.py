"""Sensing geometry (pure numpy, no simulator): boxes blanked, the start region, mask naming
and tracking."""

from __future__ import annotations

import numpy as np

from ipack.execute.sensing import blank_footprints, in_region, name_masks, track


def _grid(n: int = 10) -> np.ndarray:
    """World points of an n x n image: pixel (r, c) sees (x, y) = (c / 10, r / 10)."""
    r, c = np.mgrid[0:n, 0:n]
    return np.stack([c / 10, r / 10, np.zeros((n, n))], axis=-1)


def _mask(n: int, rows: slice, cols: slice) -> np.ndarray:
    m = np.zeros((n, n), dtype=bool)
    m[rows, cols] = True
    return m


def test_container_footprints_are_blanked_with_a_clearance():
    depth = np.ones((10, 10))
    out = blank_footprints(depth, _grid(), [(0.3, 0.3, 0.2, 0.2)], clearance=0.05)
    assert out is not depth and depth.min() == 1.0  # the input is kept
    assert (out[3:6, 3:6] == 0).all()  # x, y in 0.25 .. 0.55
    assert out[2, 2] == 1.0 and out[6, 6] == 1.0 and out[3, 6] == 1.0
    assert (out == 0).sum() == 9


def test_start_region_with_margin():
    region = ((0.0, 1.0), (-0.5, 0.5))
    assert in_region(np.array([1.04, 0.0]), region, margin=0.05)
    assert not in_region(np.array([1.06, 0.0]), region, margin=0.05)
    assert not in_region(np.array([0.5, -0.6]), region, margin=0.05)


def test_masks_are_named_by_the_body_most_of_their_pixels_show():
    seg = np.zeros((10, 10), dtype=int)
    seg[0:4, 0:4] = 7
    seg[6:10, 6:10] = 9
    a = _mask(10, slice(0, 5), slice(0, 5))  # mostly body 7, a little table (0)
    b = _mask(10, slice(6, 10), slice(5, 10))  # body 9 and a column of table
    named = name_masks([a, b], seg, {"tuna": 9, "butter": 7, "gone": 3})
    assert set(named) == {"tuna", "butter"}
    assert named["butter"] is a and named["tuna"] is b


def test_tracking_carries_identities_over_to_moved_masks():
    a = _mask(20, slice(0, 4), slice(0, 4))
    b = _mask(20, slice(10, 14), slice(10, 14))
    tracked = {"a": a, "b": b}
    moved_b = _mask(20, slice(11, 15), slice(10, 14))
    moved_a = _mask(20, slice(0, 4), slice(1, 5))
    out = track(tracked, [moved_b, moved_a])
    assert out["a"] is moved_a and out["b"] is moved_b
    # an item that was picked leaves no mask: it drops out
    assert list(track(tracked, [moved_b])) == ["b"]
