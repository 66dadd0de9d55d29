"""Top-down grasps from a mask and depth (the paper's rule): the item's points from the mask
projected onto the depth image; a vertical approach; the fingers close along the mask's
smaller principal component; grasp at the mask centroid, z at the mean depth (plus offset)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Grasp:
    """World-frame grasp: position (m), yaw of the closing direction (rad), opening width (m)."""

    position: tuple[float, float, float]
    yaw: float
    width: float


def top_down_grasp(points_w: np.ndarray, z_offset: float = 0.0) -> Grasp:
    """Grasp for the item whose world points (from its mask) are ``points_w`` (N x 3)."""
    if len(points_w) < 10:
        raise ValueError("too few points for a grasp")
    xy = points_w[:, :2]
    c = xy.mean(axis=0)
    cov = np.cov((xy - c).T)
    evals, evecs = np.linalg.eigh(cov)
    minor = evecs[:, 0]  # smallest variance: the fingers close along it
    yaw = float(np.arctan2(minor[1], minor[0]))
    yaw = (yaw + np.pi / 2) % np.pi - np.pi / 2
    proj = (xy - c) @ minor
    width = float(proj.max() - proj.min())
    z = float(points_w[:, 2].mean()) + z_offset
    return Grasp(position=(float(c[0]), float(c[1]), z), yaw=yaw, width=width)
