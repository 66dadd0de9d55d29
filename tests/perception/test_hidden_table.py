"""An item standing near where the visible table ends hides the table under and beside
itself, so the extent (the hull of the table seen) cut it: the pixels of a surface mostly
inside the extent whose feet lie within 10 cm beyond it, no higher than its pixels inside,
are kept (a white box by the table's corner lost 44 % of its pixels and was missed, frame
3006; a box's top cut to 135 mm of 206, frame 4004). A piece that reaches the image border
is not extended: the white robot base just behind the table, touching a white box in the
image, rises beyond the border (frame 23003: taken in, it made the box 389 mm long)."""

from __future__ import annotations

import pytest

from ipack.perception.room import realistic_frame
from ipack.perception.tracking import mask_iou
from tests.perception.frames import perceived


def _found(fs: int, k: int) -> tuple[float, tuple[float, float, float], tuple[float, float, float]]:
    fr, res = perceived(fs)  # the bench's own noisy frame
    iou, j = max((mask_iou(d.mask, fr.seg == k), j) for j, d in enumerate(res.detections))
    return iou, res.scene.items[j].dims, fr.items[k].dims


@pytest.mark.parametrize(("fs", "k"), [(3006, 2), (4004, 0)])
def test_a_box_where_the_visible_table_ends_is_whole(fs: int, k: int) -> None:
    assert realistic_frame(fs, 45.0, True).items[k].kind == "box"
    iou, got, true = _found(fs, k)
    assert iou >= 0.5
    assert abs(got[0] - true[0]) < 0.015 and abs(got[1] - true[1]) < 0.02


def test_a_structure_beyond_the_image_border_stays_out() -> None:
    iou, got, _ = _found(23003, 6)
    assert iou >= 0.5 and got[0] < 0.35  # (389 mm with the robot base's strips taken in)
