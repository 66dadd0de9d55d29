"""Pairwise rules of the validator, vectorised: a sweep along x finds the item pairs close
enough to matter, numpy checks them (overlap and padding, placement order, support); the
constraint rules (``no_contact``, ``no_stack_on``) are checked per constraint in one go.

Geometry is that of the validator (``ipack.verify.validator``): items are axis-aligned boxes
``lo`` .. ``hi`` (metres, one row per placed item, in scene order)."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

from ipack.model.constraints import Constraints, class_index

#: Candidate pairs per chunk of the sweep (bounds the memory of a crowded scene).
CHUNK_PAIRS = 2_000_000


def near_pairs(lo: np.ndarray, hi: np.ndarray, reach: float) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """Chunks of index pairs (a, b), a < b, holding every pair whose x-intervals lie less than
    ``reach`` apart (their x-separation ``max(lo_b - hi_a, lo_a - hi_b)`` is below ``reach``),
    and possibly a few more; each pair once."""
    n = len(lo)
    if n < 2:
        return
    order = np.argsort(lo[:, 0], kind="stable")
    lo_x = lo[order, 0]
    ends = np.searchsorted(lo_x, hi[order, 0] + reach, side="right")  # first sorted b out of reach
    counts = np.maximum(ends - np.arange(n) - 1, 0)
    start = 0
    while start < n:
        stop = start + 1
        total = int(counts[start])
        while stop < n and total + int(counts[stop]) <= CHUNK_PAIRS:
            total += int(counts[stop])
            stop += 1
        c = counts[start:stop]
        pa = np.repeat(np.arange(start, stop), c)
        first = np.cumsum(c) - c
        pb = pa + 1 + (np.arange(len(pa)) - np.repeat(first, c))
        a, b = order[pa], order[pb]
        yield np.minimum(a, b), np.maximum(a, b)
        start = stop


def separations(lo: np.ndarray, hi: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Signed gaps (len(a), 3) between boxes ``a`` and ``b`` along each axis (< 0: overlap)."""
    return np.maximum(lo[b] - hi[a], lo[a] - hi[b])


def sorted_pairs(a: np.ndarray, b: np.ndarray) -> list[tuple[int, int]]:
    """(a, b) pairs in lexicographic order, as Python ints."""
    if not len(a):
        return []
    k = np.lexsort((b, a))
    return list(zip(a[k].tolist(), b[k].tolist()))


def support_of(
    lo: np.ndarray,
    hi: np.ndarray,
    flat: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    stol: float,
    tol: float,
) -> tuple[np.ndarray, np.ndarray]:
    """(item, supporter) pairs among candidates ``a``-``b`` (both ways round): the supporter's
    flat top lies at the item's bottom (to within ``stol``) and their footprints share a
    patch wider than ``tol`` both ways."""
    items, sups = np.concatenate([a, b]), np.concatenate([b, a])
    px = np.minimum(hi[items, 0], hi[sups, 0]) - np.maximum(lo[items, 0], lo[sups, 0])
    py = np.minimum(hi[items, 1], hi[sups, 1]) - np.maximum(lo[items, 1], lo[sups, 1])
    keep = (np.abs(lo[items, 2] - hi[sups, 2]) <= stol) & (px > tol) & (py > tol) & flat[sups]
    return items[keep], sups[keep]


def support_patches(
    lo: np.ndarray, hi: np.ndarray, items: np.ndarray, sups: np.ndarray, inset: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per item (one row per box): how many supporters, the area of their patches under its
    footprint (summed in supporter order, as a plain sum would), and the rectangle the
    patches span (x0, y0, x1, y1). ``inset`` (one (x, y) row per box) shrinks each
    supporter's top for the span only: a round top holds a centre only over the rectangle
    inscribed in it."""
    n = len(lo)
    k = np.lexsort((sups, items))
    items, sups = items[k], sups[k]
    p0 = np.maximum(lo[items, :2], lo[sups, :2])
    p1 = np.minimum(hi[items, :2], hi[sups, :2])
    count = np.bincount(items, minlength=n)
    area = np.zeros(n)
    np.add.at(area, items, (p1[:, 0] - p0[:, 0]) * (p1[:, 1] - p0[:, 1]))
    if inset is not None:
        p0 = np.maximum(lo[items, :2], lo[sups, :2] + inset[sups])
        p1 = np.minimum(hi[items, :2], hi[sups, :2] - inset[sups])
    span = np.empty((n, 4))
    span[:, :2], span[:, 2:] = np.inf, -np.inf
    np.minimum.at(span[:, 0], items, p0[:, 0])
    np.minimum.at(span[:, 1], items, p0[:, 1])
    np.maximum.at(span[:, 2], items, p1[:, 0])
    np.maximum.at(span[:, 3], items, p1[:, 1])
    return count, area, span


class ClassRules:
    """The class constraints (``Constraints.class_constraints``) checked on the near pairs of
    the sweep: by atom (``class_index``), so the work grows with the placed pairs that are
    close, not with the item pairs the constraints stand for. ``check`` each chunk of
    candidate pairs, then ``report``."""

    def __init__(self, constraints: Constraints, ids: list[str], pad: float, stol: float, tol: float):
        ci = class_index(constraints, ids)
        n = ci.n_atoms
        self.atom = np.array(ci.atom, dtype=int)
        self.active = bool(ci.stack or ci.contact)
        self.pad, self.stol, self.tol = pad, stol, tol
        #: (bottom atom, top atom) -> index into ``stack_of`` + 1 (0: allowed)
        self.stack = np.zeros((n + 1, n + 1), dtype=int)  # row / column n: in no class
        self.stack_of = list(ci.stack.values())
        for k, (b, t) in enumerate(ci.stack):
            self.stack[b, t] = k + 1
        self.gap = np.full((n + 1, n + 1), np.nan)
        self.contact_of = list(dict.fromkeys(ci.contact.values()))
        self.contact = np.zeros((n + 1, n + 1), dtype=int)
        pos = {c: k for k, c in enumerate(self.contact_of)}
        for (a, b), c in ci.contact.items():
            self.gap[a, b] = c.gap
            self.contact[a, b] = pos[c] + 1
        self.reach = max([c.gap for c in self.contact_of], default=0.0)
        self.found_stack: list[tuple[np.ndarray, np.ndarray]] = []
        self.found_contact: list[tuple[np.ndarray, np.ndarray]] = []

    def check(self, lo: np.ndarray, hi: np.ndarray, a: np.ndarray, b: np.ndarray) -> None:
        """Record the pairs among candidates ``a``-``b`` that break a class constraint."""
        if not self.active or not len(a):
            return
        n = self.stack.shape[0] - 1
        pa, pb = self.atom[a], self.atom[b]
        pa, pb = np.where(pa < 0, n, pa), np.where(pb < 0, n, pb)
        sx, sy, sz = separations(lo, hi, a, b).T
        tol = self.tol
        g = self.gap[pa, pb]
        has = ~np.isnan(g)
        if has.any():
            gg = np.where(has, g, 0.0)
            side = np.maximum(gg, 2 * self.pad)
            bad = has & ~((sx >= side - tol) | (sy >= side - tol) | (sz >= gg - tol))
            self.found_contact.append((a[bad], b[bad]))
        over = (sx < -tol) & (sy < -tol)
        for bottom, top, pbot, ptop in ((a, b, pa, pb), (b, a, pb, pa)):
            bad = over & (self.stack[pbot, ptop] > 0) & (lo[top, 2] >= hi[bottom, 2] - self.stol)
            self.found_stack.append((bottom[bad], top[bad]))

    def report(self, ids: list[str], add: Callable[[str, tuple[str, ...], str], None]) -> None:
        """Add one violation per broken item pair, naming the class constraint's pair."""
        n = self.stack.shape[0] - 1

        def atom(i: int) -> int:
            return int(self.atom[i]) if self.atom[i] >= 0 else n

        for bottom, top in _unique(self.found_stack):
            c = self.stack_of[self.stack[atom(bottom), atom(top)] - 1]
            add(
                "no_stack_on", (ids[bottom], ids[top]), f"violated {c.pair(ids[bottom], ids[top]).describe()}"
            )
        for x, y in _unique(self.found_contact):
            cc = self.contact_of[self.contact[atom(x), atom(y)] - 1]
            add("no_contact", (ids[x], ids[y]), f"violated {cc.pair(ids[x], ids[y]).describe()}")


def _unique(chunks: list[tuple[np.ndarray, np.ndarray]]) -> list[tuple[int, int]]:
    if not chunks:
        return []
    a = np.concatenate([c[0] for c in chunks])
    b = np.concatenate([c[1] for c in chunks])
    return list(dict.fromkeys(sorted_pairs(a, b)))
