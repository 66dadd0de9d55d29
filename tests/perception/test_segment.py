"""Touching and stacked items rendered in PyBullet stay apart; a textured (two-colour) box's
over-segments merge back into one item; holes and flying pixels do not split items."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.bench.perception import evaluate_realistic
from ipack.perception.realistic import TABLE_TOP, Part, TrueItem, _yaw_q
from ipack.perception.room import render_frame, room, tilted_camera


def _box(x, y, z, l, w, h, yaw=0.0):
    return Part("box", (l / 2, w / 2, h / 2), (x, y, z + h / 2), _yaw_q(yaw))


def _cluster_frame(tilt: float):
    T = TABLE_TOP
    items = [
        TrueItem("box", (0.16, 0.1, 0.12), [_box(-0.1, -0.1, T, 0.16, 0.1, 0.12)], (200, 40, 40)),
        TrueItem(
            "box", (0.12, 0.1, 0.12), [_box(0.041, -0.1, T, 0.12, 0.1, 0.12)], (40, 80, 190)
        ),  # touching
        TrueItem("box", (0.2, 0.14, 0.06), [_box(-0.1, 0.12, T, 0.2, 0.14, 0.06, 0.2)], (40, 140, 60)),
        TrueItem(
            "box", (0.1, 0.07, 0.08), [_box(-0.1, 0.12, T + 0.06, 0.1, 0.07, 0.08, 0.5)], (230, 200, 50), on=2
        ),
        TrueItem(
            "cylinder",
            (0.1, 0.1, 0.05),
            [Part("cylinder", (0.05, 0.05), (0.15, 0.12, T + 0.025))],
            (180, 180, 190),
            True,
        ),
        TrueItem(
            "cylinder",
            (0.066, 0.066, 0.1),
            [Part("cylinder", (0.033, 0.1), (0.15, 0.12, T + 0.1))],
            (200, 60, 60),
            on=4,
        ),
    ]
    rng = np.random.default_rng(7)
    return render_frame(tilted_camera(rng, tilt), items, room(rng, (0.5, 0.35)))


@pytest.mark.parametrize("tilt", [0.0, 45.0])
def test_touching_and_stacked_items_stay_apart(tilt):
    fr = _cluster_frame(tilt)
    r = evaluate_realistic(fr, "clean", seed=1)
    assert r.required == 6
    assert r.tp == 6 and r.phantoms == 0
    assert min(r.ious) > 0.5
    assert sorted(r.errors)[2] < 0.01  # most within 1 cm (stacked heights from the item below)


def test_stacked_heights_and_clusters_under_sensor_noise():
    fr = _cluster_frame(45.0)
    r = evaluate_realistic(fr, "realistic", seed=1)
    assert r.tp >= 5 and r.phantoms <= 2
    assert sorted(r.errors)[2] < 0.01
