"""An upright round item seen in part, more than half of it (a tin beside the can standing on
it, the can hiding its far part), has an oblong footprint: the circle through its outline
spans the footprint's length, as the chord of more than half a disc does, and the outline
fills at most 0.88 of its rectangle (0.76-0.82 on the development frames): it gives the
diameter (frames 23001 and 4001 at 45 degrees: tins measured 90 x 86 and 111 x 82 mm for 115,
on circles of 98 and 106 mm). A small box whose noisy outline also passes the circle's residual
test fills more (0.93: frame 5009, a 60 x 42 mm box on a box) and stays a box."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.perception.geometry import measure
from ipack.perception.room import realistic_frame
from ipack.perception.tracking import mask_iou
from tests.perception.frames import perceived


def _measured(fs: int, k: int) -> tuple[float, float, float]:
    fr, res = perceived(fs)  # the bench's own noisy frame
    iou, j = max((mask_iou(d.mask, fr.seg == k), j) for j, d in enumerate(res.detections))
    assert iou >= 0.5
    return res.scene.items[j].dims


@pytest.mark.parametrize("fs", [23001, 4001])
def test_a_tin_seen_in_part_gets_its_diameter(fs: int) -> None:
    fr = realistic_frame(fs, 45.0, True)
    tin = 4
    assert fr.items[tin].kind == "cylinder"
    got = _measured(fs, tin)
    assert abs(got[0] - fr.items[tin].dims[0]) < 0.012 and abs(got[1] - fr.items[tin].dims[1]) < 0.012


def test_a_small_box_on_a_box_stays_a_box() -> None:
    got = _measured(5009, 3)
    assert got[1] < 0.055  # 42 mm wide (a disc would make it 69)


def test_an_oblong_box_is_no_disc() -> None:
    rng = np.random.default_rng(1)
    xy = rng.uniform([-0.055, -0.031], [0.055, 0.031], (4000, 2))
    m = measure(np.c_[xy, np.full(len(xy), 0.05)] + rng.normal(0, 0.001, (len(xy), 3)))
    assert abs(m.dims[0] - 0.11) < 0.006 and abs(m.dims[1] - 0.062) < 0.006
