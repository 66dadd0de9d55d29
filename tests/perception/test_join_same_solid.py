"""Two touching segments of one colour with no step between them are pieces of one solid only
where their tops agree within max(1 cm, 10 %): a can standing on a tin rises 13 % above the
box of its colour beside it."""

from __future__ import annotations

import numpy as np

from ipack.perception.instances import join_same_solid


def _pair(top_left: float) -> int:
    H, W = 60, 80
    lab = np.zeros((H, W), int)
    lab[10:50, 10:40], lab[10:50, 40:70] = 1, 2
    height = np.zeros((H, W))
    height[10:50, 40:70] = 0.138  # a box's top
    # the left piece rises from the box's top at their boundary to ``top_left`` (no step)
    height[10:50, 10:40] = np.linspace(top_left, 0.138, 30)[None, :]
    colour = np.zeros((H, W, 3))
    colour[...] = (45.0, 60.0, 45.0)
    measured = lab > 0
    return len(np.unique(join_same_solid(lab, height, colour, measured))) - 1


def test_pieces_whose_tops_agree_are_one_solid():
    assert _pair(0.146) == 1


def test_an_item_13_percent_taller_beside_one_of_its_colour_stays_apart():
    assert _pair(0.160) == 2
