"""Identity tracking across frames (Hungarian matching on mask IoU and centroid distance) and
grasp verification by mask IoU, as in the paper."""

from __future__ import annotations

import numpy as np


def mask_iou(a: np.ndarray, b: np.ndarray) -> float:
    inter = np.logical_and(a, b).sum()
    union = np.logical_or(a, b).sum()
    return float(inter / union) if union else 0.0


def centroid(mask: np.ndarray) -> np.ndarray:
    ys, xs = np.nonzero(mask)
    return np.array([xs.mean(), ys.mean()]) if len(xs) else np.array([np.nan, np.nan])


def match(
    prev: list[np.ndarray],
    new: list[np.ndarray],
    w_iou: float = 1.0,
    w_dist: float = 1.0,
    dist_scale: float = 50.0,
    max_cost: float = 1.5,
) -> dict[int, int]:
    """Assign new masks to previous ones: cost = w_iou (1 - IoU) + w_dist * d / dist_scale
    (d = centroid distance in pixels); pairs above ``max_cost`` stay unmatched.
    Returns {new index: previous index}."""
    from scipy.optimize import linear_sum_assignment

    if not prev or not new:
        return {}
    cost = np.zeros((len(new), len(prev)))
    cp = [centroid(m) for m in prev]
    for i, m in enumerate(new):
        c = centroid(m)
        for j, pm in enumerate(prev):
            cost[i, j] = (
                w_iou * (1 - mask_iou(m, pm)) + w_dist * float(np.linalg.norm(c - cp[j])) / dist_scale
            )
    rows, cols = linear_sum_assignment(cost)
    return {int(i): int(j) for i, j in zip(rows, cols) if cost[i, j] <= max_cost}


def left_its_place(before: np.ndarray, current: list[np.ndarray], threshold: float = 0.3) -> bool:
    """Grasp check: no current mask overlaps the item's table mask by IoU >= threshold."""
    return all(mask_iou(before, m) < threshold for m in current)
