"""Cheap proofs that settle one box of a search before an exact solver is called.

Every bound is a relaxation of the grid model every backend solves (items rounded up, the box
rounded down, ``pad`` from the walls and ``2 * pad`` between items side by side), so "a bound
says infeasible" implies "the exact solver would say infeasible":

- ``largest-item``: some item fits the box in no allowed orientation;
- ``volume``: the items, each grown by ``pad`` on its four sides, outgrow the box volume;
- ``area``: items that cannot share a column (two of them are too tall to stack, along z, or
  too long to lie side by side, along x or y) must have disjoint projections, whose areas
  outgrow the box's face;
- ``pairwise``: two items that can be separated along no axis in any orientations;
- ``floor`` (with support on): items that no other item can carry (no flat top that fits the
  box with them above it, or a ``no_stack_on`` rule against it) stand on the floor, whose
  area their footprints outgrow.

A packing found by the extreme-point heuristic (``greedy``) or by its randomised restarts
(``local-search``: item orders and orientation preferences drawn from a seeded generator, a
fixed number of tries) proves a box feasible; it is validated like any solver's plan.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from ipack.solve.base import Solution
from ipack.solve.greedy import _Packer, greedy_solution
from ipack.solve.problem import GridBox, GridItem, Problem


def _fitting(prob: Problem, it: GridItem, box: GridBox) -> list[tuple[int, int, int]]:
    """The placed dims of ``it`` that fit ``box`` alone."""
    L, W, H = box.dims
    p2 = 2 * prob.pad
    return [d for _, d in it.orients if d[0] + p2 <= L and d[1] + p2 <= W and d[2] <= H]


def _mins(prob: Problem, box: GridBox) -> np.ndarray | None:
    """Per item: the smallest fitting extent along x, y, z, the smallest grown volume and the
    smallest grown projection on the yz, xz and xy faces (None: an item fits no orientation)."""
    p2 = 2 * prob.pad
    rows = []
    for it in prob.items:
        ds = _fitting(prob, it, box)
        if not ds:
            return None
        rows.append(
            (
                min(d[0] for d in ds),
                min(d[1] for d in ds),
                min(d[2] for d in ds),
                min((d[0] + p2) * (d[1] + p2) * d[2] for d in ds),
                min((d[1] + p2) * d[2] for d in ds),
                min((d[0] + p2) * d[2] for d in ds),
                min((d[0] + p2) * (d[1] + p2) for d in ds),
            )
        )
    return np.array(rows, dtype=np.int64)


def infeasible_reason(prob: Problem, box: GridBox) -> str | None:
    """The name of the first cheap bound that proves no packing of ``prob`` fits ``box``, or
    None when none does (the box may still be infeasible)."""
    mins = _mins(prob, box)
    if mins is None:
        return "largest-item"
    L, W, H = box.dims
    if int(mins[:, 3].sum()) > L * W * H:
        return "volume"
    p4 = 4 * prob.pad
    # along z: two items taller than H/2 never stack; along x, y: two items longer than half
    # the free length (walls and gap included) never lie side by side
    caps = ((0, L - p4, W * H, 4), (1, W - p4, L * H, 5), (2, H, L * W, 6))
    for axis, free, face, col in caps:
        big = 2 * mins[:, axis] > free
        if int(mins[big, col].sum()) > face:
            return "area"
    sep = np.zeros((prob.n, prob.n), dtype=bool)
    for axis, free, _, _ in caps:
        sep |= mins[:, axis][:, None] + mins[:, axis][None, :] <= free
    for a, b, g in prob.no_contact:  # a gap along every axis
        extra = max(g, 2 * prob.pad) - 2 * prob.pad
        ok = any(mins[a, ax] + mins[b, ax] + extra <= free for ax, free, _, _ in caps[:2])
        sep[a, b] = sep[b, a] = ok or mins[a, 2] + mins[b, 2] + g <= H
    np.fill_diagonal(sep, True)
    if not sep.all():
        return "pairwise"
    if prob.support and _floor_bound(prob, box, mins):
        return "floor"
    return None


def _floor_bound(prob: Problem, box: GridBox, mins: np.ndarray) -> bool:
    """True when the items that can rest on nothing but the floor outgrow its area."""
    L, W, H = box.dims
    p2 = 2 * prob.pad
    base = []  # per item: the lowest flat top it offers (None: it carries nothing here)
    for it in prob.items:
        flat = it.flat if len(it.flat) == len(it.orients) else (True,) * len(it.orients)
        tops = [
            d[2]
            for (_, d), f in zip(it.orients, flat)
            if f and d[0] + p2 <= L and d[1] + p2 <= W and d[2] <= H
        ]
        base.append(min(tops) if tops else None)
    banned = set(prob.no_stack)  # (bottom, top)
    area = 0
    for i in range(prob.n):
        carried = any(
            (t := base[j]) is not None and (j, i) not in banned and t + int(mins[i, 2]) <= H
            for j in range(prob.n)
            if j != i
        )
        if not carried:
            area += int(mins[i, 6])
    return area > L * W


#: the fields of ``GridItem`` that may hold one value per orientation (``_shuffled``)
_TUPLE_FIELDS = tuple(f.name for f in dataclasses.fields(GridItem) if f.name not in ("id", "mass", "volume"))


def _shuffled(it: GridItem, rng: np.random.Generator) -> GridItem:
    """``it`` with its orientations (and every tuple aligned with them) in a random order."""
    n = len(it.orients)
    if n < 2:
        return it
    perm = rng.permutation(n).tolist()
    changes: dict[str, Any] = {}
    for name in _TUPLE_FIELDS:
        v = getattr(it, name)
        if isinstance(v, tuple) and len(v) == n:
            changes[name] = tuple(v[k] for k in perm)
    return dataclasses.replace(it, **changes)


def heuristic_packing(
    prob: Problem, box: GridBox, tries: int = 0, seed: int = 0, greedy_first: bool = True
) -> tuple[Solution | None, str]:
    """A packing of ``prob`` in ``box`` by the extreme-point heuristic, then by ``tries``
    randomised restarts (seeded, so the same call gives the same answer): (solution, which
    one found it); (None, "") when none did, which proves nothing."""
    one = dataclasses.replace(prob, boxes=(box,))
    if greedy_first:
        sol, _ = greedy_solution(one)
        if sol is not None:
            return sol, "greedy"
    rng = np.random.default_rng(seed)
    for _ in range(tries):
        shuffled = dataclasses.replace(one, items=tuple(_shuffled(it, rng) for it in one.items))
        layout = _Packer(shuffled, box).pack([int(i) for i in rng.permutation(prob.n)])
        if layout is not None:
            return Solution(box.id, layout), "local-search"
    return None, ""
