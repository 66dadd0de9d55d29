"""Pieces of one item rejoin: a side face over a neighbour's footprint with the neighbour's
top, a lower piece of an upright side on that side's outline, and a piece that continues
across the narrower one's whole width; an item on top, one beside, a support's side under an
item and two items touching at a corner stay apart. Thin items keep their length where
dropout left no depth."""

from __future__ import annotations

import numpy as np

from ipack.perception.geometry import Measured, _with_holes
from ipack.perception.instances import _joined_across, join_side_faces
from tests.support.frames import top_down_camera


def _region(mask: np.ndarray, x0: float, x1: float, y0: float, y1: float, top: float, n: int = 400):
    rng = np.random.default_rng(int(1000 * (x0 + y0 + top)) % 2**31)
    uv = np.c_[rng.uniform(x0, x1, n), rng.uniform(y0, y1, n)]
    return mask, uv, np.linspace(0.0, top, n)


def _mask(r0: int, r1: int, c0: int, c1: int) -> np.ndarray:
    m = np.zeros((60, 60), bool)
    m[r0:r1, c0:c1] = True
    return m


def test_side_face_joins_its_box_and_others_stay():
    box = _region(_mask(10, 40, 10, 40), 0.0, 0.2, 0.0, 0.1, 0.15, 2000)
    side = _region(_mask(40, 44, 10, 40), 0.0, 0.2, 0.095, 0.1, 0.15)  # its front face, same top
    on_top = _region(_mask(5, 10, 15, 30), 0.05, 0.15, 0.02, 0.08, 0.25)  # stands on it: higher top
    beside = _region(_mask(10, 40, 40, 44), 0.21, 0.3, 0.0, 0.1, 0.15)  # its own footprint
    out = join_side_faces([box, side, on_top, beside])
    assert len(out) == 3
    assert out[0].sum() == box[0].sum() + side[0].sum()  # the box took its side face
    assert {int(m.sum()) for m in out[1:]} == {int(on_top[0].sum()), int(beside[0].sum())}


def test_pieces_meeting_across_their_width_join_but_not_at_a_corner():
    a, b = _mask(10, 20, 5, 30), _mask(10, 20, 30, 55)  # a bar cut across its width
    assert _joined_across(a, b)
    c, d = _mask(5, 20, 5, 20), _mask(20, 35, 20, 35)  # touching at a corner
    assert not _joined_across(c, d)


def test_thin_item_length_over_its_dropout():
    cam, T = top_down_camera()  # looking straight down from 1 m
    depth = np.zeros((120, 160))
    mask = np.zeros((120, 160), bool)
    mask[55:65, 20:140] = True  # a 20 mm high bar, 0.2 m long at 1 m: 120 px
    depth[55:65, 20:80] = 0.98  # the right half dropped out
    pts = cam.backproject(depth)[mask & (depth > 0)] @ T[:3, :3].T + T[:3, 3]
    xy = pts[:, :2]
    m = Measured(
        dims=(float(np.ptp(xy[:, 0])), float(np.ptp(xy[:, 1])), 0.02),
        centre=tuple(xy.mean(0)),
        yaw=0.0,
        points=len(pts),
    )
    got = _with_holes(m, mask, depth, cam, T, pts)
    assert m.dims[0] < 0.11 and abs(got.dims[0] - 0.2) < 0.01  # its length, not the half with depth
    assert got.dims[1] == m.dims[1] and got.dims[2] == m.dims[2]


def _arc(r: float, z0: float, z1: float, n: int, seed: int, r_top: float | None = None):
    """Plan points and heights of the camera-facing half of an upright cylinder's side (radius
    ``r``, heights z0..z1), with its top disc of radius ``r_top`` at z1 if given."""
    rng = np.random.default_rng(seed)
    ang = rng.uniform(np.pi, 2 * np.pi, n)
    uv = np.c_[r * np.cos(ang), r * np.sin(ang)] + rng.normal(0, 0.001, (n, 2))
    h = rng.uniform(z0, z1, n)
    if r_top is not None:
        rho, phi = r_top * np.sqrt(rng.uniform(0, 1, n)), rng.uniform(0, 2 * np.pi, n)
        uv, h = np.r_[uv, np.c_[rho * np.cos(phi), rho * np.sin(phi)]], np.r_[h, np.full(n, z1)]
    return uv, h


def test_lower_piece_of_a_side_joins_but_a_support_under_an_item_does_not():
    upper = (_mask(10, 40, 20, 40), *_arc(0.03, 0.07, 0.16, 800, 1, r_top=0.03))  # can: top, upper side
    lower = (_mask(40, 50, 20, 40), *_arc(0.03, 0.0, 0.065, 300, 2))  # its shaded lower side
    assert len(join_side_faces([upper, lower])) == 1
    can = (_mask(10, 40, 20, 40), *_arc(0.03, 0.05, 0.16, 800, 3, r_top=0.03))  # a can on a tin
    tin = (_mask(40, 50, 20, 40), *_arc(0.038, 0.0, 0.045, 300, 4))  # the tin's side: 8 mm out
    assert len(join_side_faces([can, tin])) == 2


def test_a_support_is_not_taller_than_what_rests_on_it():
    from ipack.perception.geometry import measure_instances

    cam, T = top_down_camera()  # looking straight down from 1 m
    v, u = np.mgrid[0:120, 0:160]
    r = np.hypot(u - 80, v - 60)  # px; 1 px is about 1.6 mm at this depth
    depth = np.full((120, 160), 0.99)  # the table, 1 cm below the plane z = 0.01 (heights from 0)
    depth[r <= 28] = 0.95  # a tin 5 cm tall
    depth[r <= 18] = 0.85  # a can on it, 15 cm up
    can = r <= 18
    band = (u >= 112) & (u < 124) & (np.abs(v - 60) <= 30)  # table pixels the can's mask took in
    depth[band] = 0.988
    tin = (r > 18) & (r <= 28)
    measured, on = measure_instances(depth, [tin, can | band], cam, T)
    assert on[0] is None  # the tin does not rest on the can
    assert measured[0] is not None and measured[1] is not None
    assert abs(measured[0].dims[2] - 0.05) < 0.01 and measured[1].dims[2] > 0.1


def test_pixels_below_the_support_top_go_to_the_support():
    from ipack.perception.pipeline import support_pixels

    height = np.zeros((60, 60))
    tin, can = _mask(20, 35, 5, 35), _mask(5, 20, 10, 30)
    height[tin] = 0.05
    height[can] = 0.12
    can[20:30, 5:10] = True  # the can's segment took in a piece of the tin's side ...
    height[20:30, 5:10] = 0.03
    can[5:8, 30:34] = True  # ... and some table pixels
    height[5:8, 30:34] = 0.002
    sup = Measured(dims=(0.1, 0.1, 0.05), centre=(0.0, 0.0), yaw=0.0, points=100)
    top = Measured(dims=(0.06, 0.06, 0.07), centre=(0.0, 0.0), yaw=0.0, points=100)
    out = support_pixels([tin, can], [sup, top], [None, 0], height)
    assert out is not None
    assert out[1].sum() == 15 * 20 and out[1][5:20, 10:30].all()  # the can keeps only its own
    assert out[0][20:30, 5:10].all() and not out[0][5:8, 30:34].any()  # the tin gets its side
    assert support_pixels([tin, can], [sup, top], [None, None], height) is None  # nothing on a support


def test_upper_piece_of_a_side_joins_the_larger_lower_piece_but_a_can_on_a_support_does_not():
    # a dark can whose side dropout cut in two: the upper piece (top, upper side) is the
    # smaller one, the band between them (7.5 to 12 cm) has no depth (frame 8006)
    upper = (_mask(10, 25, 20, 40), *_arc(0.03, 0.12, 0.15, 150, 5, r_top=0.025))
    lower = (_mask(25, 50, 20, 40), *_arc(0.03, 0.0, 0.075, 600, 6))
    assert len(join_side_faces([upper, lower])) == 1
    can = (_mask(10, 25, 20, 40), *_arc(0.03, 0.05, 0.16, 300, 7, r_top=0.025))  # a can on a tin
    tin = (_mask(25, 50, 20, 40), *_arc(0.038, 0.0, 0.045, 600, 8))  # the tin's side: 8 mm out
    assert len(join_side_faces([can, tin])) == 2
    rng = np.random.default_rng(9)  # a can on a box: the box's top around it and its front face
    top = np.c_[rng.uniform(-0.1, 0.1, 900), rng.uniform(-0.05, 0.05, 900)]
    top = top[np.hypot(*top.T) > 0.03]
    front = np.c_[rng.uniform(-0.1, 0.1, 300), np.full(300, -0.05)]
    box = (_mask(25, 60, 0, 60), np.r_[top, front], np.r_[np.full(len(top), 0.05), rng.uniform(0, 0.05, 300)])
    can_on_box = (_mask(10, 25, 20, 40), *_arc(0.03, 0.05, 0.16, 300, 10))  # its top lost to dropout
    assert len(join_side_faces([can_on_box, box])) == 2
    # a box on a box of its size, front faces flush (frame 202002): no band between them
    x = rng.uniform(-0.028, 0.028, 1200)
    support = (_mask(25, 60, 20, 40), np.c_[x[:600], np.full(600, -0.03)], rng.uniform(0.0, 0.18, 600))
    on_it = (_mask(5, 25, 20, 40), np.c_[x[600:], np.full(600, -0.03)], rng.uniform(0.181, 0.3, 600))
    assert len(join_side_faces([on_it, support])) == 2
