"""Depth noise as stereo RGB-D cameras (RealSense D4xx-like) show it, applied to an exact
depth image: depth-dependent noise (sigma = base + k z^2, partly spatially correlated),
invalid bands where the second imager is occluded (left of foreground edges), holes on dark
and on shiny surfaces (shiny ones also give spikes), flying pixels mixed between foreground
and background at edges, random speckle and quantisation to the depth unit."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SensorNoise:
    """One noise level; ``NOISE_LEVELS`` holds the named ones."""

    name: str
    k: float = 0.0  # m^-1: sigma grows as k z^2
    base: float = 0.0  # m
    correlated: float = 0.5  # share of the variance that is spatially correlated
    baseline_px_m: float = 0.0  # f x baseline (px m): occlusion band width; 0 = none
    dark_dropout: float = 0.0  # share of a dark surface without depth
    shiny_dropout: float = 0.0
    flying: float = 0.0  # probability that an edge pixel is a mixed pixel
    speckle: float = 0.0  # probability of a random invalid pixel
    unit: float = 0.0  # m: depth quantisation step


NOISE_LEVELS = {
    "clean": SensorNoise("clean"),
    "low": SensorNoise("low", 0.0015, 0.0005, 0.5, 615 * 0.05, 0.2, 0.3, 0.3, 0.002, 0.001),
    "realistic": SensorNoise("realistic", 0.003, 0.0005, 0.5, 615 * 0.05, 0.3, 0.35, 0.5, 0.005, 0.001),
    "high": SensorNoise("high", 0.006, 0.001, 0.6, 615 * 0.05, 0.5, 0.55, 0.7, 0.01, 0.001),
}


def _blobs(shape: tuple[int, int], rng: np.random.Generator, share: float, scale: float = 4.0) -> np.ndarray:
    """A random blobby mask covering about ``share`` of the image."""
    from scipy import ndimage

    f = ndimage.gaussian_filter(rng.standard_normal(shape), scale)
    return f > np.quantile(f, 1.0 - share)


def occlusion_band(depth: np.ndarray, f_b: float, max_px: int = 40) -> np.ndarray:
    """Pixels the second (right) imager cannot see: a pixel is hidden when a nearer pixel to
    its right maps onto or past it (disparity = f b / z)."""
    H, W = depth.shape
    disp = np.where(depth > 0, f_b / np.maximum(depth, 1e-6), 0.0)
    occ = np.zeros((H, W), bool)
    for k in range(1, max_px + 1):
        occ[:, : W - k] |= disp[:, k:] - disp[:, : W - k] >= k
    return occ & (depth > 0)


def apply_noise(
    depth: np.ndarray,
    level: SensorNoise,
    rng: np.random.Generator,
    dark: np.ndarray | None = None,
    shiny: np.ndarray | None = None,
) -> np.ndarray:
    """``depth`` (metres, 0 = none) as the sensor would report it; ``dark`` / ``shiny`` are
    masks of surfaces with those materials."""
    from scipy import ndimage

    valid = depth > 0
    if level.k == 0 and level.base == 0:
        return depth.copy()
    out = depth.copy()
    H, W = depth.shape
    sigma = level.base + level.k * depth**2
    white = rng.standard_normal((H, W))
    corr = ndimage.gaussian_filter(rng.standard_normal((H, W)), 2.0)
    corr /= max(float(corr.std()), 1e-9)
    a = np.sqrt(level.correlated)
    out = out + sigma * (a * corr + np.sqrt(1 - a * a) * white)
    # flying pixels: mixed depth at discontinuities
    lo, hi = ndimage.minimum_filter(depth, 3), ndimage.maximum_filter(depth, 3)
    edge = valid & (hi - lo > 0.02) & (lo > 0)
    fly = edge & (rng.random((H, W)) < level.flying)
    mix = rng.random((H, W))
    out[fly] = (mix * lo + (1 - mix) * hi)[fly]
    holes = ~valid | (rng.random((H, W)) < level.speckle)
    if level.baseline_px_m > 0:
        holes |= occlusion_band(depth, level.baseline_px_m)
    if dark is not None and level.dark_dropout > 0:
        holes |= dark & _blobs((H, W), rng, level.dark_dropout)
    if shiny is not None and level.shiny_dropout > 0:
        holes |= shiny & _blobs((H, W), rng, level.shiny_dropout, 3.0)
        spikes = shiny & ~holes & (rng.random((H, W)) < 0.02)
        out[spikes] += rng.uniform(-0.08, 0.08, int(spikes.sum()))
    if level.unit > 0:
        out = np.round(out / level.unit) * level.unit
    out[holes] = 0.0
    return np.where(out > 0, out, 0.0)
