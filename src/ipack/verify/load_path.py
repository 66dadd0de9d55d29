"""The load-path rule of support, as the validator checks it (floating point, real geometry).

Per-item support (``min_support``, the centre inside the supporting tops) makes each item
stand on its own; what an item carries must stand too. Two rules:

* **Nothing rests on an overhang.** Where ``j`` is off the floor, every item resting on ``j``
  has its contact patch with ``j`` (the overlap of their footprints) inside the rectangle
  spanned by ``j``'s own supported patches (a round top's inscribed rectangle). Then every load
  on ``j`` and ``j``'s own centre act over that rectangle, so their resultant does too, down to
  the floor (by induction over the stack). Without it, butter resting 63 % on a box with an
  orange on its overhanging part tips with the orange.
* **What rolls rests wholly on the tops.** A round item or a lying cylinder off the floor has
  its whole footprint inside that rectangle of its own supporters: a nudge rolls it, and over
  an edge it rolls off (a peach beside a lying can on a can's top rolls away).

Geometry is the validator's: axis-aligned boxes ``lo`` .. ``hi`` (metres, one row per item);
``span`` (x0, y0, x1, y1) per item as ``ipack.verify.pairs.support_patches`` returns it with
the supporters' insets.
"""

from __future__ import annotations

import numpy as np


def load_path_violations(
    ids: list[str],
    lo: np.ndarray,
    hi: np.ndarray,
    pairs: tuple[np.ndarray, np.ndarray],
    span: np.ndarray,
    carried: np.ndarray,
    rolls: np.ndarray,
    tol: float,
) -> list[tuple[tuple[str, ...], str]]:
    """(items, message) of every breach. ``pairs``: (item, supporter) index arrays of items
    resting on flat tops; ``carried``: per item, whether it stands off the floor on at least
    one top (its ``span`` is defined); ``rolls``: per item, whether it rolls as placed."""
    out: list[tuple[tuple[str, ...], str]] = []
    items, sups = pairs
    if len(items):
        on = carried[sups]
        i, j = items[on], sups[on]
        p0 = np.maximum(lo[i, :2], lo[j, :2])
        p1 = np.minimum(hi[i, :2], hi[j, :2])
        bad = ((p0 < span[j, :2] - tol) | (p1 > span[j, 2:] + tol)).any(axis=1)
        for a, b in zip(i[bad].tolist(), j[bad].tolist()):
            base = f"'{ids[b]}'"
            why = f"item '{ids[a]}' rests on the overhang of {base}, beyond the tops that carry {base}"
            out.append(((ids[a], ids[b]), why))
    wide = carried & rolls & ((lo[:, :2] < span[:, :2] - tol) | (hi[:, :2] > span[:, 2:] + tol)).any(axis=1)
    for a in np.flatnonzero(wide).tolist():
        out.append(((ids[a],), f"item '{ids[a]}' rolls and reaches beyond the tops that carry it"))
    return out
