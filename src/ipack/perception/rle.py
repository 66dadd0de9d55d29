"""Run-length encoding of boolean masks (row-major, first run = 0s)."""

from __future__ import annotations

import numpy as np


def encode(mask: np.ndarray) -> list[int]:
    flat = mask.ravel().astype(bool)
    if flat.size == 0:
        return []
    idx = np.flatnonzero(flat[1:] != flat[:-1]) + 1
    runs = np.diff(np.concatenate([[0], idx, [flat.size]])).tolist()
    return [0, *runs] if flat[0] else runs


def decode(runs: list[int], width: int, height: int) -> np.ndarray:
    flat = np.zeros(width * height, dtype=bool)
    pos, val = 0, False
    for r in runs:
        if val:
            flat[pos : pos + r] = True
        pos += r
        val = not val
    return flat.reshape(height, width)
