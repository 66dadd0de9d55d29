"""A box standing on a box flush with its front face is no arm hanging above the table: the
table is looked for 3 cm above it under the box's lowest points, not at their feet, which lie
on the support's front edge (development frame 22004 at 45 degrees: a green box on an orange
one was left out as "hangs above the table")."""

from __future__ import annotations

from ipack.perception.tracking import mask_iou
from tests.perception.frames import perceived


def test_a_box_on_a_box_is_kept() -> None:
    fs = 22004
    fr, res = perceived(fs)  # the bench's own noisy frame
    top = 3  # the 158 x 41 x 78 mm box on item 2
    assert fr.items[top].on == 2
    assert max(mask_iou(d.mask, fr.seg == top) for d in res.detections) > 0.7
    assert not any("hangs above the table" in w for w in res.warnings)
