"""The measuring and workspace shortcuts give what the plain computation gives, and skip the
work they promise to skip: a point set is measured once across a frame's two measurements, a
support candidate that cannot win is not scored."""

from __future__ import annotations

import numpy as np
import pytest

import ipack.perception.geometry as G
import ipack.perception.support as S
from ipack.perception.depth_backend import Plane
from tests.support.frames import top_down_camera


def _stack() -> tuple[np.ndarray, list[np.ndarray]]:
    v, u = np.mgrid[0:120, 0:160]
    depth = np.full((120, 160), 0.99)  # the table, 1 cm below the plane z = 0.01
    tin = np.hypot(u - 45, v - 60) <= 28
    depth[tin] = 0.95
    can = np.hypot(u - 45, v - 60) <= 18
    depth[can] = 0.85
    box = (u >= 95) & (u < 150) & (v >= 30) & (v < 90)
    depth[box] = 0.9
    return depth, [tin & ~can, can, box]


def test_unchanged_masks_are_measured_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    cam, T = top_down_camera()
    depth, masks = _stack()
    want, want_on = G.measure_instances(depth, masks, cam, T)
    calls: list[int] = []
    measure = G.measure
    monkeypatch.setattr(G, "measure", lambda p, *a: calls.append(len(p)) or measure(p, *a))
    memo: dict[bytes, G.Measured] = {}
    got, on = G.measure_instances(depth, masks, cam, T, memo=memo)
    assert (got, on) == (want, want_on) and on[1] == 0  # the can rests on the tin
    first = len(calls)
    again, on2 = G.measure_instances(depth, masks, cam, T, memo=memo)  # the same masks again
    assert (again, on2) == (want, want_on) and len(calls) == first  # nothing measured anew


def test_a_support_candidate_that_cannot_win_is_not_scored(monkeypatch: pytest.MonkeyPatch) -> None:
    v, u = np.mgrid[0:60, 0:80]
    pts = np.stack([(u - 40) * 0.01, (v - 30) * 0.01, np.ones((60, 80))], -1)  # a plane 1 m away
    pts[20:40, 30:50, 2] = 0.9  # a 10 cm item on it
    valid = np.ones((60, 80), bool)
    table = Plane(n=np.array([0.0, 0.0, -1.0]), d=1.0, inliers=100)
    low = Plane(n=np.array([0.0, 0.0, -1.0]), d=1.5, inliers=50)  # 0.5 m below: nothing at item heights
    scored: list[float] = []
    items_on = S._items_on
    monkeypatch.setattr(S, "_items_on", lambda p, pl, *a: scored.append(pl.d) or items_on(p, pl, *a))
    assert S._best_support(pts, valid, [low, table], 10) == 1
    assert scored == [1.0]  # the lower plane's bound (no pixel at item height) is under the score


def test_the_5x5_median_is_numpys() -> None:
    rng = np.random.default_rng(3)
    a = rng.random((30, 40))
    where = rng.random((30, 40)) > 0.5
    pad = np.pad(a, 2, mode="symmetric")
    ys, xs = np.nonzero(where)
    want = np.zeros(a.shape)
    want[ys, xs] = [np.median(pad[y : y + 5, x : x + 5]) for y, x in zip(ys, xs)]
    assert np.array_equal(S._median5(a, where), want)


def test_the_rectangle_and_outline_match_the_edge_by_edge_computation() -> None:
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(5)
    for _ in range(20):
        xy = rng.random((300, 2)) * rng.random(2) * 0.2
        hull = xy[ConvexHull(xy).vertices]
        best = None
        for i in range(len(hull)):  # the smallest area over every hull edge's direction
            e = hull[(i + 1) % len(hull)] - hull[i]
            a = np.arctan2(e[1], e[0])
            r = hull @ np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
            area = float(np.prod(r.max(axis=0) - r.min(axis=0)))
            best = area if best is None else min(best, area)
        L, W, _, _ = G.min_area_rect(xy)
        assert L * W == pytest.approx(best, rel=1e-9)
        nxt = np.roll(hull, -1, axis=0)
        want = np.concatenate(
            [
                a + np.outer(np.arange(0, s, 0.0015) / s, b - a)
                for a, b, s in zip(hull, nxt, np.linalg.norm(nxt - hull, axis=1))
            ]
        )
        assert np.array_equal(G._outline(xy), want)
