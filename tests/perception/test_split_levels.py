"""A segment that holds two items' top faces at different heights is split between them: two
boxes of one colour side by side (fronts flush), a box on a box of its colour; one box, or a
box with a small piece of its support's top in its mask, stays whole."""

from __future__ import annotations

import numpy as np

from ipack.perception.instances import split_levels

PX = 0.002  # m per pixel of the plan grid (a view from straight above)


def _scene(height: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Labels (everything above the table one segment), noisy heights, up-facing pixels and
    plan coordinates of a top-down view of ``height``."""
    rng = np.random.default_rng(0)
    H, W = height.shape
    lab = (height > 0).astype(int)
    h = np.where(height > 0, height + rng.normal(0, 0.0015, height.shape), 0.0)
    yy, xx = np.mgrid[0:H, 0:W]
    uv = np.stack([xx * PX, yy * PX], -1).astype(float)
    return lab, h, lab > 0, uv


def _parts(height: np.ndarray) -> list[set[float]]:
    lab, h, up, uv = _scene(height)
    out = split_levels(lab, h, up, ~up, uv, lab > 0, 150)
    return [set(np.round(height[out == k], 3).tolist()) for k in range(1, int(out.max()) + 1)]


def test_two_boxes_side_by_side_at_different_heights_are_two_items():
    height = np.zeros((80, 160))
    height[10:60, 10:80] = 0.063  # a low box
    height[10:60, 81:150] = 0.173  # a tall one touching it, fronts flush
    parts = _parts(height)
    assert sorted(parts, key=min) == [{0.063}, {0.173}]


def test_tops_1_3_cm_apart_are_two_items():
    height = np.zeros((80, 160))
    height[10:60, 10:80], height[10:60, 81:150] = 0.137, 0.150
    assert len(_parts(height)) == 2


def test_a_box_on_a_box_of_its_colour_is_split_from_it():
    height = np.zeros((100, 100))
    height[10:90, 10:90] = 0.10  # the support's top
    height[30:70, 25:75] = 0.16  # the box standing on it
    parts = _parts(height)
    assert sorted(parts, key=min) == [{0.10}, {0.16}]


def test_one_box_stays_whole():
    height = np.zeros((80, 80))
    height[10:70, 10:70] = 0.12
    assert len(_parts(height)) == 1


def test_a_small_piece_of_the_support_top_in_an_items_mask_stays_in_it():
    height = np.zeros((80, 80))
    height[10:70, 10:70] = 0.15  # the item
    height[70:74, 10:70] = 0.08  # a strip of its support's top (under 15 % of the segment)
    assert len(_parts(height)) == 1


def test_frame_35006_finds_both_boxes_of_its_touching_pair():
    """A grey box 63 mm high touching a grey one 173 mm high, fronts flush: one 365 mm "item"
    before, both found now."""
    from ipack.perception.tracking import mask_iou

    from .frames import perceived

    fr, res = perceived(35006)
    for k in (0, 1):
        assert max(mask_iou(d.mask, fr.seg == k) for d in res.detections) >= 0.5


def _face_and_side(side_top: float, vertical: bool = True) -> int:
    """A box's top face (60 x 50 px, 0.186 m up) and below it in the image a piece of surface
    whose points lie 3 cm outside the face's footprint in plan, from the table up to
    ``side_top``; ``vertical``: that surface is upright (a wall), else it curves (a ball)."""
    H, W = 120, 70
    lab = np.zeros((H, W), int)
    lab[5:110, 5:65] = 1
    yy, xx = np.mgrid[0:H, 0:W]
    uv = np.stack([xx * PX, yy * PX], -1).astype(float)
    h = np.full((H, W), 0.186)
    up = np.zeros((H, W), bool)
    up[5:55, 5:65] = True  # the top face
    side = np.zeros((H, W), bool)
    side[55:110, 5:65] = True
    uv[side, 1] = 55 * PX + 0.03 + (yy[side] - 55) * 0.0002  # 3 cm beyond the face, a thin band
    h[side] = side_top * (110 - yy[side]) / 55.0
    wall = side if vertical else np.zeros((H, W), bool)
    out = split_levels(lab, h, up, wall, uv, lab > 0, 150)
    return int(out.max())


def test_the_side_of_a_support_under_an_item_of_its_colour_is_split_off():
    assert _face_and_side(0.125) == 2


def test_a_side_that_reaches_the_items_top_or_curves_stays_in_it():
    assert _face_and_side(0.18) == 1  # its own side (its top edge thinned by dropout)
    assert _face_and_side(0.125, vertical=False) == 1  # a ball's curved side


def test_the_side_of_a_support_larger_than_its_top_seen_stays_with_the_support():
    """A box (top 0.115 m) on a box of its colour whose top is seen only as a strip in front
    of it; the support's side beside the upper box's footprint (1.5 cm out in plan) is nearer
    the upper box's top than that strip, yet it is the support's: the upper box's own wall
    lies on its footprint."""
    H, W = 72, 64
    lab = np.zeros((H, W), int)
    h = np.zeros((H, W))
    uv = np.zeros((H, W, 2))
    up = np.zeros((H, W), bool)
    wall = np.zeros((H, W), bool)
    yy, xx = np.mgrid[0:H, 0:W]
    top = (yy < 40) & (xx < 50)  # the upper box's top, 100 x 80 mm
    front = (yy >= 40) & (yy < 55) & (xx < 50)  # its front wall, down to the support's top
    strip = (yy >= 55) & (yy < 70) & (xx < 60)  # the support's top seen in front of it
    side = (yy < 40) & (xx >= 50) & (xx < 62)  # the support's side, 1.5 cm beside the box
    uv[top] = np.stack([xx[top] * PX, yy[top] * PX], -1)
    h[top], up[top] = 0.115, True
    uv[front] = np.stack([xx[front] * PX, np.full(front.sum(), 0.08)], -1)
    h[front], wall[front] = 0.115 - (yy[front] - 40) * 0.003, True
    uv[strip] = np.stack([xx[strip] * PX - 0.01, 0.08 + (yy[strip] - 55) * PX], -1)
    h[strip], up[strip] = 0.065, True
    uv[side] = np.stack([0.115 + (xx[side] - 50) * 0.0001, yy[side] * PX], -1)
    h[side], wall[side] = 0.06 * (1 - yy[side] / 40), True
    lab[top | front | strip | side] = 1
    out = split_levels(lab, h, up, wall, uv, lab > 0, 150)
    assert out.max() == 2
    upper = out == out[top].max()
    assert upper[top].all() and upper[front].mean() > 0.9 and not upper[side].any()
