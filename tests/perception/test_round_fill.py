"""A box whose corners noise rounds off is not a round item: its outline can pass a circle's
residual test, but it fills its smallest rectangle, which a disc (pi / 4 of it) does not."""

from __future__ import annotations

import numpy as np

from ipack.perception.geometry import measure


def _top(a: float, b: float, p: float) -> np.ndarray:
    """Points every 2 mm on a flat top 10 cm up, inside |x/a|^p + |y/b|^p <= 1."""
    g = np.mgrid[-0.1:0.1:0.002, -0.1:0.1:0.002].reshape(2, -1).T
    xy = g[np.abs(g[:, 0] / a) ** p + np.abs(g[:, 1] / b) ** p <= 1]
    return np.c_[xy, np.full(len(xy), 0.1)]


def test_a_box_with_rounded_corners_keeps_its_rectangle() -> None:
    m = measure(_top(0.08, 0.075, 6.0))  # 160 x 150 mm, corners rounded (fills 97 % of it)
    assert abs(m.dims[0] - 0.16) < 0.006 and abs(m.dims[1] - 0.15) < 0.006  # not a 187 mm disc


def test_a_disc_is_still_round() -> None:
    m = measure(_top(0.05, 0.05, 2.0))
    assert m.dims[0] == m.dims[1] and abs(m.dims[0] - 0.1) < 0.006
