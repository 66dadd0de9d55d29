"""A can standing on a tin of its colour, merged into one segment with the tin's front: the
tin's part beside the can (its side wall and the rim of its top seen beyond the can) is split
off as the lower item, and the tin's pieces that the split leaves apart meet again; a lower
box's side beside a taller box is not split off by that rule (no rim around the item on it)."""

from __future__ import annotations

import numpy as np

from ipack.perception.instances import split_levels

PX = 0.002  # m per pixel of the plan grid


def _can_on_tin() -> tuple[np.ndarray, ...]:
    """Rows 0-39: the can's top (13.6 cm); rows 40-59: the tin's side wall below it (5 cm
    down to 0.5 cm), rows 60-64: the tin's rim (5.5 cm, facing up, too small a face to be a
    level of its own)."""
    rng = np.random.default_rng(0)
    H, W = 70, 60
    h = np.zeros((H, W))
    up = np.zeros((H, W), bool)
    wall = np.zeros((H, W), bool)
    h[0:40, 0:40], up[0:40, 0:40] = 0.136, True
    h[40:60, 0:20] = np.linspace(0.05, 0.005, 20)[:, None]
    wall[40:60, 0:20] = True
    h[60:65, 0:20], up[60:65, 0:20] = 0.055, True
    m = (h > 0).astype(int)
    h = np.where(m > 0, h + rng.normal(0, 0.0005, h.shape), 0.0)
    yy, xx = np.mgrid[0:H, 0:W]
    uv = np.stack([xx * PX, yy * PX], -1).astype(float)
    return m, h, up, wall, uv


def test_a_tins_wall_with_its_rim_beside_the_can_is_split_off():
    lab, h, up, wall, uv = _can_on_tin()
    out = split_levels(lab, h, up, wall, uv, lab > 0, 150)
    assert int(out.max()) == 2
    can, tin = out[10, 10], out[50, 10]
    assert can != tin
    assert (out[0:40, 0:40] == can).all()
    assert (out[40:65, 0:20] == tin).all()


def test_a_ball_like_side_of_oblique_normals_stays_with_the_item():
    lab, h, up, wall, uv = _can_on_tin()
    wall[40:60, 0:20] = False  # sides curving between upright and up-facing: no wall
    up[60:65, 0:20] = False
    out = split_levels(lab, h, up, wall, uv, lab > 0, 150)
    assert int(out.max()) == 1


def test_bench_frame_45008_the_tin_under_the_can_is_one_item_and_no_piece_of_it_is_left():
    """Dev frame 45008 (bench seed 45): a can on a tin, the tin's front merged with the can and
    the rest of the tin a segment of its own (a phantom, the tin missed)."""
    from ipack.perception.tracking import mask_iou
    from tests.perception.frames import perceived

    fr, res = perceived(45008)
    tin = fr.seg == 4
    assert fr.items[4].kind == "cylinder" and fr.items[5].on == 4
    ious = sorted(mask_iou(d.mask, tin) for d in res.detections)
    assert ious[-1] > 0.5  # the tin found
    pieces = [d for d in res.detections if (d.mask & tin).sum() > 0.9 * d.mask.sum()]
    assert len(pieces) == 1  # and no other detection lies on it


def test_bench_frame_32002_a_lower_box_beside_a_taller_one_keeps_its_length():
    """Dev frame 32002: a 128 mm box (item 1) beside a taller box of its colour; a wall rule
    without the rim limit split the taller box's lower side off with the lower box's front and
    joined them with the lower box's top: 288 mm long."""
    from ipack.perception.tracking import mask_iou
    from tests.perception.frames import perceived

    fr, res = perceived(32002)
    iou, j = max((mask_iou(d.mask, fr.seg == 1), j) for j, d in enumerate(res.detections))
    assert iou > 0.5
    assert max(res.scene.items[j].dims[:2]) < 0.15
