"""Constructive extreme-point heuristic (bottom-back-left), also used to seed exact solvers.

It respects every rule the exact models do (containment, padding, no_stack_on, no_contact,
support) but is incomplete: failing to find a packing proves nothing.
"""

from __future__ import annotations

import bisect
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from ipack.model import Status
from ipack.solve.base import Capabilities, Layout, Solution, SolverBackend, SolveResult
from ipack.solve.problem import PERMILLE, GridBox, Problem
from ipack.solve.registry import register
from ipack.solve.spatial import FloorIndex, Placed


class DeadlineExceeded(Exception):
    """The heuristic ran out of time before packing every item."""


class _Packer:
    """First fit over extreme points in bottom-back-left order, on a floor index: each check
    looks at the placed boxes near the candidate point only. Points where not even the smallest
    item (the componentwise least dims of all) fits are dropped for good: the space around a
    point only fills up, so they can never host an item (the result is that of checking them)."""

    def __init__(self, prob: Problem, box: GridBox):
        self.prob = prob
        self.L, self.W, self.H = box.dims
        self.pad = prob.pad
        self.down = [dict(zip((d for _, d in it.orients), it.down)) for it in prob.items]
        #: per item, placed dims -> inset of the top that holds a centre (round tops; the
        #: largest where a flat and a lying orientation share the dims)
        self.inset: list[dict[tuple[int, int, int], tuple[int, int]]] = []
        for it in prob.items:
            ins: dict[tuple[int, int, int], tuple[int, int]] = {}
            for (_, d), c in zip(it.orients, it.inset):
                old = ins.get(d, (0, 0))
                ins[d] = (max(old[0], c[0]), max(old[1], c[1]))
            self.inset.append(ins)
        self.gap: dict[tuple[int, int], int] = {}
        self.gmax: dict[int, int] = {}
        for a, b, g in prob.no_contact:
            self.gap[(a, b)] = max(self.gap.get((a, b), 0), g)
            self.gap[(b, a)] = self.gap[(a, b)]
            self.gmax[a] = max(self.gmax.get(a, 0), g)
            self.gmax[b] = max(self.gmax.get(b, 0), g)
        self.gaps: list[dict[int, int]] = [{} for _ in prob.items]  # i -> {k: gap}
        for (a, b), g in self.gap.items():
            self.gaps[a][b] = g
        self.not_on: list[set[int]] = [set() for _ in prob.items]  # i may not rest on these
        self.not_under: list[set[int]] = [set() for _ in prob.items]  # these may not rest on i
        for bottom, top in prob.no_stack:
            self.not_on[top].add(bottom)
            self.not_under[bottom].add(top)
        #: farthest side-by-side distance at which two items can still conflict
        self.reach = max([2 * self.pad, *self.gmax.values()])
        dims = [d for it in prob.items for _, d in it.orients] or [(1, 1, 1)]
        self.least = tuple(min(d[a] for d in dims) for a in range(3))
        sides = sorted(max(d[0], d[1]) for d in dims)
        self.cell = max(1, sides[len(sides) // 2] + self.reach)

    def ok(self, i: int, x: int, y: int, z: int, d: tuple[int, int, int], placed: Sequence[Placed]) -> bool:
        """Whether item ``i`` fits at (x, y, z) with placed dims ``d``, given the placed boxes
        ``placed`` (all those near it suffice)."""
        dx, dy, dz = d
        p, p2 = self.pad, 2 * self.pad
        if x < p or y < p or z < 0 or x + dx > self.L - p or y + dy > self.W - p or z + dz > self.H:
            return False
        on_top: list[tuple[int, int, int, tuple[int, int, int]]] = []
        gaps, under, over = self.gaps[i], self.not_on[i], self.not_under[i]
        x1, y1, z1 = x + dx, y + dy, z + dz
        for k, xk, yk, zk, dxk, dyk, dzk, flat in placed:
            sx, sy, sz = xk - x1, yk - y1, zk - z1  # signed gaps along each axis
            if x - xk - dxk > sx:
                sx = x - xk - dxk
            if y - yk - dyk > sy:
                sy = y - yk - dyk
            if z - zk - dzk > sz:
                sz = z - zk - dzk
            if gaps and k in gaps:
                g = gaps[k]
                side, zgap = (g if g > p2 else p2), g
            else:
                side, zgap = p2, 0
            if sx < side and sy < side and sz < zgap:
                return False
            if sx < 0 and sy < 0:  # footprints overlap: one is above the other
                if k in under and z >= zk + dzk:
                    return False
                if k in over and zk >= z1:
                    return False
                if flat and z == zk + dzk and k not in under:
                    on_top.append((k, xk, yk, (dxk, dyk, dzk)))
        return z == 0 or not self.prob.support or self.stands(i, x, y, d, on_top)

    def dead(self, x: int, y: int, z: int, near: Sequence[Placed]) -> bool:
        """Whether even the least dims overlap a placed box or leave the container at (x, y, z)."""
        dx, dy, dz = self.least
        p, p2 = self.pad, 2 * self.pad
        if x + dx > self.L - p or y + dy > self.W - p or z + dz > self.H:
            return True
        for _, xk, yk, zk, dxk, dyk, dzk, _ in near:
            if (
                max(xk - x - dx, x - xk - dxk) < p2
                and max(yk - y - dy, y - yk - dyk) < p2
                and max(zk - z - dz, z - zk - dzk) < 0
            ):
                return True
        return False

    def stands(
        self,
        i: int,
        x: int,
        y: int,
        d: tuple[int, int, int],
        on_top: Sequence[tuple[int, int, int, tuple[int, int, int]]],
    ) -> bool:
        """Whether the flat tops ``on_top`` (item, x, y, rounded-up dims) at i's bottom carry
        it: their patches under i's footprint (rounded-down dims) cover min_support of the
        rounded-up footprint, and the real centre lies inside the rectangle they span."""
        lo = self.down[i][d]
        area = 0
        bounds = []
        round_top = False
        for k, xk, yk, dk in on_top:
            hk = self.down[k][dk]
            ox = min(x + lo[0], xk + hk[0]) - max(x, xk)
            oy = min(y + lo[1], yk + hk[1]) - max(y, yk)
            if ox >= 1 and oy >= 1:
                area += ox * oy
                cx, cy = self.inset[k].get(dk, (0, 0))
                bounds.append((xk + cx, yk + cy, xk + hk[0] - cx, yk + hk[1] - cy))
                round_top = round_top or cx > 0 or cy > 0
        if not bounds or PERMILLE * area < self.prob.support_permille * d[0] * d[1]:
            return False
        if not (self.prob.centre_rule or round_top):
            return True
        mg = 2 * self.prob.margin
        return (
            2 * lo[0] >= d[0] + mg
            and 2 * lo[1] >= d[1] + mg
            and 2 * min(b[0] for b in bounds) + mg <= 2 * x + lo[0]
            and 2 * min(b[1] for b in bounds) + mg <= 2 * y + lo[1]
            and 2 * x + d[0] + mg <= 2 * max(b[2] for b in bounds)
            and 2 * y + d[1] + mg <= 2 * max(b[3] for b in bounds)
        )

    def _first_fit(
        self, i: int, pts: list[tuple[int, int, int]], index: FloorIndex
    ) -> tuple[tuple[int, int, int], int, tuple[int, int, int]] | None:
        """The lowest point (z, y, x order) and first orientation where item ``i`` fits; points
        no item can use are removed from ``pts`` on the way."""
        orients = self.prob.items[i].orients
        wx = max(d[0] for _, d in orients) + self.reach
        wy = max(d[1] for _, d in orients) + self.reach
        r = self.reach
        drop: list[int] = []
        best = None
        for n, (z, y, x) in enumerate(pts):
            near = index.near(x - r, y - r, x + wx, y + wy)
            for k, d in orients:
                if self.ok(i, x, y, z, d, near):
                    best = ((x, y, z), k, d)
                    break
            if best:
                break
            if self.dead(x, y, z, near):
                drop.append(n)
        for n in reversed(drop):
            del pts[n]
        return best

    def pack(self, order: Sequence[int], deadline: float | None = None) -> Layout | None:
        """A layout of the items in ``order``, or None when one does not fit; raises
        DeadlineExceeded once ``deadline`` (``time.perf_counter``) has passed."""
        index = FloorIndex(self.cell)
        pts: list[tuple[int, int, int]] = [(0, self.pad, self.pad)]  # (z, y, x), sorted
        have = set(pts)
        layout: Layout = {}
        p2 = 2 * self.pad
        for n_done, i in enumerate(order):
            if deadline is not None and n_done % 16 == 0 and time.perf_counter() > deadline:
                raise DeadlineExceeded(f"{n_done} of {len(order)} items placed")
            best = self._first_fit(i, pts, index)
            if best is None:
                return None
            (x, y, z), k, d = best
            index.add((i, x, y, z, *d, self.prob.items[i].flat_of(k)))
            layout[i] = (k, (float(x), float(y), float(z)))
            pts.remove((z, y, x))
            have.discard((z, y, x))
            g = max(p2, self.gmax.get(i, 0))  # room for items that must keep a gap from i
            cands = [(x + d[0] + p2, y, z), (x, y + d[1] + p2, z), (x, y, z + d[2])]
            if g > p2:
                cands += [(x + d[0] + g, y, z), (x, y + d[1] + g, z), (x, y, z + d[2] + g)]
            new = set(cands)
            for e in cands:
                if e[2] > 0:  # project down onto the floor and onto tops below
                    new.add((e[0], e[1], 0))
                    for _, xk, yk, zk, dxk, dyk, dzk, _f in index.at(e[0], e[1]):
                        if xk <= e[0] < xk + dxk and yk <= e[1] < yk + dyk and zk + dzk < e[2]:
                            new.add((e[0], e[1], zk + dzk))
            for ex, ey, ez in new:
                if (ez, ey, ex) not in have:
                    have.add((ez, ey, ex))
                    bisect.insort(pts, (ez, ey, ex))
        return layout


def _orders(prob: Problem) -> list[list[int]]:
    """A few item orders worth trying: fragile last, non-bases last, big first, tall first."""
    bottoms = {b: 0 for b in range(prob.n)}
    for b, _ in prob.no_stack:
        bottoms[b] += 1
    rng = range(prob.n)

    def footprint(i: int) -> int:
        return max(d[0] * d[1] for _, d in prob.items[i].orients)

    def carries(i: int) -> int:  # items that carry nothing go last
        return 0 if prob.items[i].ever_flat else 1

    keys: list[Callable[[int], tuple]] = [
        lambda i: (bottoms[i], -footprint(i), -prob.items[i].volume),
        lambda i: (carries(i), bottoms[i], -footprint(i), -prob.items[i].volume),
        lambda i: (-prob.items[i].volume,),
        lambda i: (-footprint(i), bottoms[i]),
        lambda i: (-max(d[2] for _, d in prob.items[i].orients), bottoms[i]),
    ]
    out: list[list[int]] = []
    for key in keys:
        o = sorted(rng, key=key)
        if o not in out:
            out.append(o)
    return out


@dataclass
class GreedyResult:
    """The best heuristic packing, each box's status, and why the search stopped early ('')."""

    solution: Solution | None
    per_box: dict[str, Status] = field(default_factory=dict)
    stopped: str = ""


def greedy_search(prob: Problem, deadline: float | None = None) -> GreedyResult:
    """Best heuristic packing in the cheapest cost class of boxes where one is found; at
    ``deadline`` (``time.perf_counter``) the search stops with the best layout so far."""
    out = GreedyResult(None)
    for box in prob.boxes:
        best = out.solution
        if best is not None and box.rank > prob.box(best.box_id).rank:
            break
        if not prob.plausible(box):
            out.per_box[box.id] = Status.INFEASIBLE
            continue
        packer = _Packer(prob, box)
        found: list[Layout] = []
        try:
            for o in _orders(prob):
                if (lay := packer.pack(o, deadline)) is not None:
                    found.append(lay)
        except DeadlineExceeded as e:
            out.stopped = f"the heuristic ran out of time in container '{box.id}' ({e})"
        out.per_box[box.id] = Status.FEASIBLE if found else Status.UNKNOWN
        for lay in found:
            sol = Solution(box.id, lay)
            if out.solution is None or sol.sum_z() < out.solution.sum_z():
                out.solution = sol
        if out.stopped:
            break
    return out


def greedy_solution(
    prob: Problem, deadline: float | None = None
) -> tuple[Solution | None, dict[str, Status]]:
    """``greedy_search`` as (best solution or None, status per box)."""
    res = greedy_search(prob, deadline)
    return res.solution, res.per_box


@register
class GreedyBackend(SolverBackend):
    """Extreme-point heuristic alone: fast, never proves optimality or infeasibility."""

    name = "greedy"
    description = "constructive extreme-point heuristic (bottom-back-left)"
    capabilities = Capabilities(proves_infeasibility=False, time_limit=True, hints=False)

    def solve(self, prob: Problem, time_limit: float, hint: Solution | None = None) -> SolveResult:
        deadline = None if prob.scene.settings.deterministic else time.perf_counter() + time_limit
        res = greedy_search(prob, deadline)
        note = f" ({res.stopped})" if res.stopped else ""
        if res.solution is None:
            infeasible = all(s is Status.INFEASIBLE for s in res.per_box.values()) and not res.stopped
            return SolveResult(
                Status.INFEASIBLE if infeasible else Status.UNKNOWN,
                None,
                "heuristic found no packing" + note,
                res.per_box,
            )
        return SolveResult(Status.FEASIBLE, res.solution, "heuristic packing" + note, res.per_box)
