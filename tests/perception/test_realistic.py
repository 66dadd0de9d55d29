"""Realistic frames and sensor noise: ground truth is consistent, the noise has the properties
of a stereo depth camera, and the detector meets the bench targets on a couple of frames."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.bench.perception import _row, evaluate_realistic
from ipack.perception.room import realistic_frame
from ipack.perception.sensor import NOISE_LEVELS, apply_noise, occlusion_band


@pytest.fixture(scope="module")
def frames():
    # development frames (bench --seed 7); the README's table reports on other seeds
    return [realistic_frame(s, 45.0, clutter=True) for s in (7000, 7001)]


def test_frame_ground_truth(frames):
    fr = frames[0]
    assert fr.depth.shape == (480, 640) and fr.rgb.shape == (480, 640, 3)
    assert len(fr.items) >= 8 and {it.kind for it in fr.items} >= {"box", "cylinder"}
    assert any(it.on is not None for it in fr.items)  # a stack
    visible = [int((fr.seg == k).sum()) for k in range(len(fr.items))]
    assert sum(v > 200 for v in visible) >= 6
    # the floor is in view at 45 degrees: depth well beyond the table
    assert np.quantile(fr.depth[fr.depth > 0], 0.95) > 1.4


def test_sensor_noise_properties(frames):
    fr = frames[0]
    rng = np.random.default_rng(0)
    noisy = apply_noise(fr.depth, NOISE_LEVELS["realistic"], rng, fr.dark, fr.shiny)
    valid = (fr.depth > 0) & (noisy > 0)
    assert 0.02 < 1 - valid.sum() / (fr.depth > 0).sum() < 0.4  # holes, not a blank frame
    assert np.allclose(noisy[valid] * 1000, np.round(noisy[valid] * 1000))  # 1 mm depth unit
    err = (noisy - fr.depth)[valid]
    near, far = valid & (fr.depth < 0.9), valid & (fr.depth > 1.5)
    assert np.std((noisy - fr.depth)[far]) > 2 * np.std((noisy - fr.depth)[near])  # grows with depth
    assert np.median(np.abs(err)) < 0.01
    # dark and shiny surfaces lose more depth than the rest
    lost = (fr.depth > 0) & (noisy == 0)
    assert lost[fr.shiny | fr.dark].mean() > 2 * lost[~(fr.shiny | fr.dark)].mean()
    band = occlusion_band(np.where(np.arange(100)[None, :] < 50, 1.0, 0.8).repeat(5, 0), 30.0)
    assert band[:, 43:50].all() and not band[:, :40].any() and not band[:, 50:].any()


def test_detector_on_two_noisy_tilted_cluttered_frames(frames):
    rows = [evaluate_realistic(fr, "realistic", seed=fr.meta["seed"]) for fr in frames]  # as the bench
    row = _row("45 deg", rows)
    assert row.recall >= 0.9  # 1.0 on these two
    assert row.phantoms_per_10_frames <= 5  # at most one in the two frames (none measured)
    assert row.median_dims_error_m <= 0.010  # the target; 6.6 mm on these two
    assert row.p90_dims_error_m <= 0.020  # the target; 14.8 mm on these two
    assert 0.7 < row.mean_mask_iou <= 1.0
