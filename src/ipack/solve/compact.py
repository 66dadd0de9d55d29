"""Compaction: slide a packing found in a larger box towards the back-left walls, so that it
may fit a smaller box of a search without any solve.

The items are grouped into stacks (connected by resting contacts: one item's bottom on
another's top with overlapping footprints) and every stack moves rigidly, so every support
relation inside a stack is kept exactly. Stacks slide along x, then y (twice), each as far as
the walls and the items in its way allow, with the clearances of the model (``2 * pad`` side
by side, the gap of a ``no_contact`` rule); items whose heights touch or overlap count as in
the way, so no new resting contact arises between stacks. The heights never change. A layout
that ends inside the box is returned and, like any heuristic's, validated before it counts.
"""

from __future__ import annotations

from ipack.solve.base import Solution
from ipack.solve.problem import GridBox, Problem

_Box = list[list[int]]  # per item: [x, y, z, dx, dy, dz]


def _placed(prob: Problem, sol: Solution) -> _Box | None:
    """Per item: position and placed dims on the grid (None: an orientation it may not take)."""
    out = []
    for i, it in enumerate(prob.items):
        if i not in sol.layout:
            return None
        k, pos = sol.layout[i]
        dims = dict(it.orients).get(k)
        if dims is None:
            return None
        out.append([int(pos[0]), int(pos[1]), int(pos[2]), *dims])
    return out


def _stacks(b: _Box) -> list[int]:
    """Union-find root of every item: items joined by a resting contact share a stack."""
    n = len(b)
    root = list(range(n))

    def find(i: int) -> int:
        while root[i] != i:
            root[i] = root[root[i]]
            i = root[i]
        return i

    for i in range(n):
        for j in range(n):
            if (
                i != j
                and b[i][2] == b[j][2] + b[j][5]
                and _overlap(b, i, j, 0, 0)
                and _overlap(b, i, j, 1, 0)
            ):
                root[find(i)] = find(j)
    return [find(i) for i in range(n)]


def _overlap(b: _Box, i: int, j: int, axis: int, gap: int) -> bool:
    """Whether i and j come closer than ``gap`` along ``axis`` (open intervals)."""
    return b[i][axis] < b[j][axis] + b[j][axis + 3] + gap and b[j][axis] < b[i][axis] + b[i][axis + 3] + gap


def _gaps(prob: Problem) -> dict[tuple[int, int], int]:
    """The larger clearance a ``no_contact`` rule asks of a pair (both orders)."""
    g: dict[tuple[int, int], int] = {}
    for a, c, gap in prob.no_contact:
        g[(a, c)] = g[(c, a)] = max(g.get((a, c), 0), gap)
    return g


def _slide(prob: Problem, b: _Box, root: list[int], axis: int, gaps: dict[tuple[int, int], int]) -> None:
    """Slide every stack towards 0 along ``axis`` (x or y), nearest the wall first."""
    p, n = prob.pad, len(b)
    other = 1 - axis
    stacks: dict[int, list[int]] = {}
    for i in range(n):
        stacks.setdefault(root[i], []).append(i)
    order = sorted(stacks.values(), key=lambda s: min(b[i][axis] for i in s))
    for members in order:
        inside = set(members)
        shift = min(b[i][axis] - p for i in members)
        for i in members:
            for j in range(n):
                if j in inside:
                    continue
                g = gaps.get((i, j), 0)
                side = max(2 * p, g)
                # in the way: overlapping (or touching, or within a contact gap) in z and
                # closer than the side clearance along the other horizontal axis
                in_z = b[i][2] <= b[j][2] + b[j][5] + g and b[j][2] <= b[i][2] + b[i][5] + g
                if not in_z or not _overlap(b, i, j, other, side):
                    continue
                if b[j][axis] >= b[i][axis] + b[i][axis + 3]:
                    continue  # ahead of i: sliding back only widens the gap
                shift = min(shift, max(0, b[i][axis] - (b[j][axis] + b[j][axis + 3] + side)))
        if shift > 0:
            for i in members:
                b[i][axis] -= shift


def compact(prob: Problem, box: GridBox, sol: Solution) -> Solution | None:
    """``sol`` slid towards the back-left walls, if it then lies inside ``box`` (else None)."""
    b = _placed(prob, sol)
    if b is None:
        return None
    root = _stacks(b)
    gaps = _gaps(prob)
    for axis in (0, 1, 0, 1):
        _slide(prob, b, root, axis, gaps)
    L, W, H = box.dims
    p = prob.pad
    for r in b:
        if r[0] < p or r[1] < p or r[2] < 0 or r[0] + r[3] + p > L or r[1] + r[4] + p > W or r[2] + r[5] > H:
            return None
    layout = {i: (sol.layout[i][0], (float(r[0]), float(r[1]), float(r[2]))) for i, r in enumerate(b)}
    return Solution(box.id, layout)
