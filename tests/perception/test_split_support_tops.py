"""Pieces of a support's top cut apart by the item on it are rejoined only where their upper
ends agree too, not their medians alone: a grey tin behind a grey box with a box on it
borders that box too, and its median height (66 mm) is the median of the box's front face,
not of its top (90 mm). Development frame 20002 at 45 degrees: the tin and the box were one
292 x 117 mm item and the tin was lost."""

from __future__ import annotations

import numpy as np

from ipack.perception.instances import join_split_supports
from ipack.perception.tracking import mask_iou
from tests.perception.frames import perceived


def test_tin_behind_a_box_of_its_colour_stays_apart() -> None:
    fs = 20002
    fr, res = perceived(fs)  # the bench's own noisy frame
    box, tin = 2, 4
    assert fr.items[tin].kind == "cylinder" and fr.items[3].on == box
    iou, k = max((mask_iou(d.mask, fr.seg == box), k) for k, d in enumerate(res.detections))
    assert iou > 0.7
    assert res.scene.items[k].dims[0] < fr.items[box].dims[0] + 0.02
    assert max(mask_iou(d.mask, fr.seg == tin) for d in res.detections) >= 0.5


def test_pieces_with_one_top_are_rejoined() -> None:
    lab = np.zeros((40, 60), int)
    lab[10:30, 5:20], lab[10:30, 20:40], lab[10:30, 40:55] = 1, 2, 3  # left piece, item on it, right
    colour = np.zeros((40, 60, 3))
    height = np.where(lab == 2, 0.15, 0.08)
    out = join_split_supports(lab, height, colour)
    assert out[20, 10] == out[20, 50] != out[20, 30]
    # the left piece: a top at 11 cm and a front face down to 5 cm (median 8 cm, as the right
    # piece's), the right piece's top at 8 cm: 3 cm lower, another item (a tin behind the box)
    height[10:20, 5:20], height[20:30, 5:20] = 0.11, 0.05
    out = join_split_supports(lab, height, colour)
    assert out[20, 10] != out[20, 50]
