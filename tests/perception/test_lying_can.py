"""A can lying on its side shows the camera only its near side and its top: its footprint falls
short of its diameter (0.5-0.8 of it on the bench's shiny cans) and its top is often lost to
dropout. A cylinder lying on the table along the footprint's length (its axis r above the
table) fitted to the cross-section gives the diameter (frames 22003 and 4007 at 45 degrees:
cans measured 121 x 33 x 48 and 109 x 60 x 72 mm for 124 x 56 x 56 and 109 x 77 x 77). A box's
flat top and an upright tin (its footprint wider than the fitted diameter) are no lying cans."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.perception.geometry import measure
from ipack.perception.room import realistic_frame
from ipack.perception.tracking import mask_iou
from tests.perception.frames import perceived


@pytest.mark.parametrize(("fs", "k"), [(22003, 8), (4007, 6)])
def test_a_lying_can_gets_its_diameter(fs: int, k: int) -> None:
    fr = realistic_frame(fs, 45.0, True)
    assert fr.items[k].kind == "lying_can"
    fr, res = perceived(fs)  # the bench's own noisy frame
    iou, j = max((mask_iou(d.mask, fr.seg == k), j) for j, d in enumerate(res.detections))
    assert iou >= 0.5
    got, true = res.scene.items[j].dims, fr.items[k].dims
    assert max(abs(a - b) for a, b in zip(got, true)) < 0.01


def _seen_half(rng: np.random.Generator, length: float, r: float) -> np.ndarray:
    """The points of a can lying along x that a camera at 45 degrees on the -y side sees: from
    its near side's equator over the top to 45 degrees beyond it, 1 mm noise."""
    x = rng.uniform(-length / 2, length / 2, 3000)
    a = rng.uniform(-np.pi / 2, np.pi / 4, 3000)  # angle from the crown, towards -y first
    p = np.c_[x, r * np.sin(a), r + r * np.cos(a)]
    return p + rng.normal(0, 0.001, p.shape)


def test_a_synthetic_lying_can() -> None:
    m = measure(_seen_half(np.random.default_rng(0), 0.12, 0.03))
    assert abs(m.dims[0] - 0.12) < 0.006 and abs(m.dims[1] - 0.06) < 0.004 and abs(m.dims[2] - 0.06) < 0.004


def test_a_box_seen_from_the_side_stays_a_box() -> None:
    rng = np.random.default_rng(2)
    top = np.c_[rng.uniform(-0.07, 0.07, 2000), rng.uniform(-0.025, 0.025, 2000), np.full(2000, 0.06)]
    face = np.c_[rng.uniform(-0.07, 0.07, 1500), np.full(1500, -0.025), rng.uniform(0, 0.06, 1500)]
    m = measure(np.concatenate([top, face]) + rng.normal(0, 0.001, (3500, 3)))
    assert abs(m.dims[1] - 0.05) < 0.006 and abs(m.dims[2] - 0.06) < 0.004


def test_an_upright_tin_stays_upright() -> None:
    rng = np.random.default_rng(3)
    a, rho = rng.uniform(0, 2 * np.pi, 3000), 0.05 * np.sqrt(rng.uniform(0, 1, 3000))
    top = np.c_[rho * np.cos(a), rho * np.sin(a), np.full(3000, 0.045)]
    b = rng.uniform(np.pi, 2 * np.pi, 1500)
    side = np.c_[0.05 * np.cos(b), 0.05 * np.sin(b), rng.uniform(0, 0.045, 1500)]
    m = measure(np.concatenate([top, side]) + rng.normal(0, 0.001, (4500, 3)))
    assert abs(m.dims[0] - 0.1) < 0.008 and abs(m.dims[1] - 0.1) < 0.008 and abs(m.dims[2] - 0.045) < 0.004
