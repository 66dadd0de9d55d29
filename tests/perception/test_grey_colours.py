"""Greys have no hue: a grey tin beside a black box is no face of the box in shade (their
lightness differs far more than shading makes it), while a white box's shaded side still is
one colour with its lit top."""

from __future__ import annotations

import numpy as np

from ipack.perception.segment import COLOUR_CLOSE, _colour_distance, _may_join


def _joins(a: tuple[float, float, float], b: tuple[float, float, float]) -> bool:
    dc, ds = _colour_distance(np.array(a), np.array(b))
    flat = np.array([40.0, 0.0, 0.0, 0.0])  # a boundary of 40 px without a step or a crease
    return _may_join(flat, dc, ds, fragment=False)


def test_a_grey_tin_and_a_black_box_are_not_one_colour() -> None:
    tin, box = (49.6, 1.4, -3.6), (5.7, 0.9, -2.3)  # mean Lab of the two in a rendered frame
    assert not _joins(tin, box)


def test_shading_still_joins_the_faces_of_one_grey_or_coloured_item() -> None:
    assert _joins((92.0, 0.5, 1.0), (55.0, 0.3, 0.8))  # a white box's top and its shaded side
    assert _joins((7.9, 0.5, -1.0), (4.4, 0.4, -0.8))  # a black box's faces
    assert _joins((13.3, 0.5, 4.9), (4.6, 0.7, -1.6))  # a black can's top, table pixels in its mean
    assert _joins((50.0, 60.0, 40.0), (30.0, 36.0, 24.0))  # a red face and its shaded side
    dc, _ = _colour_distance(np.array([60.0, 0.0, 0.0]), np.array([58.0, 1.0, 0.0]))
    assert dc < COLOUR_CLOSE
