"""Constructive extreme-point heuristic (bottom-back-left), also used to seed exact solvers.

It respects every rule the exact models do (containment, padding, no_stack_on, no_contact,
support) but is incomplete: failing to find a packing proves nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ipack.model import Status
from ipack.solve.base import Capabilities, Layout, Solution, SolverBackend, SolveResult
from ipack.solve.problem import PERMILLE, GridBox, Problem
from ipack.solve.registry import register

_Placed = tuple[int, int, int, int, int, int, int, bool]  # idx, x, y, z, dx, dy, dz, flat top


class _Packer:
    def __init__(self, prob: Problem, box: GridBox):
        self.prob = prob
        self.L, self.W, self.H = box.dims
        self.pad = prob.pad
        self.stack = set(prob.no_stack)
        self.down = [dict(zip((d for _, d in it.orients), it.down)) for it in prob.items]
        self.gap: dict[tuple[int, int], int] = {}
        self.gmax: dict[int, int] = {}
        for a, b, g in prob.no_contact:
            self.gap[(a, b)] = max(self.gap.get((a, b), 0), g)
            self.gap[(b, a)] = self.gap[(a, b)]
            self.gmax[a] = max(self.gmax.get(a, 0), g)
            self.gmax[b] = max(self.gmax.get(b, 0), g)

    def ok(self, i: int, x: int, y: int, z: int, d: tuple[int, int, int], placed: Sequence[_Placed]) -> bool:
        dx, dy, dz = d
        p, p2 = self.pad, 2 * self.pad
        if x < p or y < p or z < 0 or x + dx > self.L - p or y + dy > self.W - p or z + dz > self.H:
            return False
        on_top: list[tuple[int, int, int, tuple[int, int, int]]] = []
        for k, xk, yk, zk, dxk, dyk, dzk, flat in placed:
            sx = max(xk - x - dx, x - xk - dxk)
            sy = max(yk - y - dy, y - yk - dyk)
            sz = max(zk - z - dz, z - zk - dzk)
            g = self.gap.get((i, k))
            side, zgap = (max(g, p2), g) if g is not None else (p2, 0)
            if not (sx >= side or sy >= side or sz >= zgap):
                return False
            if sx < 0 and sy < 0:  # footprints overlap: one is above the other
                if (k, i) in self.stack and z >= zk + dzk:
                    return False
                if (i, k) in self.stack and zk >= z + dz:
                    return False
                if flat and z == zk + dzk and (k, i) not in self.stack:
                    on_top.append((k, xk, yk, (dxk, dyk, dzk)))
        return z == 0 or not self.prob.support or self.stands(i, x, y, d, on_top)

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
        for k, xk, yk, dk in on_top:
            hk = self.down[k][dk]
            ox = min(x + lo[0], xk + hk[0]) - max(x, xk)
            oy = min(y + lo[1], yk + hk[1]) - max(y, yk)
            if ox >= 1 and oy >= 1:
                area += ox * oy
                bounds.append((xk, yk, xk + hk[0], yk + hk[1]))
        if not bounds or PERMILLE * area < self.prob.support_permille * d[0] * d[1]:
            return False
        if not self.prob.centre_rule:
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

    def pack(self, order: Sequence[int]) -> Layout | None:
        placed: list[_Placed] = []
        eps: set[tuple[int, int, int]] = {(self.pad, self.pad, 0)}
        layout: Layout = {}
        p2 = 2 * self.pad
        for i in order:
            best = None
            for pt in sorted(eps, key=lambda e: (e[2], e[1], e[0])):
                for k, d in self.prob.items[i].orients:
                    if self.ok(i, *pt, d, placed):
                        best = (pt, k, d)
                        break
                if best:
                    break
            if best is None:
                return None
            (x, y, z), k, d = best
            placed.append((i, x, y, z, *d, self.prob.items[i].flat_of(k)))
            layout[i] = (k, (float(x), float(y), float(z)))
            eps.discard((x, y, z))
            g = max(p2, self.gmax.get(i, 0))  # room for items that must keep a gap from i
            cands = [(x + d[0] + p2, y, z), (x, y + d[1] + p2, z), (x, y, z + d[2])]
            if g > p2:
                cands += [(x + d[0] + g, y, z), (x, y + d[1] + g, z), (x, y, z + d[2] + g)]
            for e in cands:
                eps.add(e)
                if e[2] > 0:  # project down onto the floor and onto tops below
                    eps.add((e[0], e[1], 0))
                    for _, xk, yk, zk, dxk, dyk, dzk, _f in placed:
                        if xk <= e[0] < xk + dxk and yk <= e[1] < yk + dyk and zk + dzk < e[2]:
                            eps.add((e[0], e[1], zk + dzk))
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


def greedy_solution(prob: Problem) -> tuple[Solution | None, dict[str, Status]]:
    """Best heuristic packing in the cheapest cost class of boxes where one is found."""
    per_box: dict[str, Status] = {}
    best: Solution | None = None
    for box in prob.boxes:
        if best is not None and box.rank > prob.box(best.box_id).rank:
            break
        if not prob.plausible(box):
            per_box[box.id] = Status.INFEASIBLE
            continue
        packer = _Packer(prob, box)
        found = [lay for o in _orders(prob) if (lay := packer.pack(o)) is not None]
        per_box[box.id] = Status.FEASIBLE if found else Status.UNKNOWN
        for lay in found:
            sol = Solution(box.id, lay)
            if best is None or sol.sum_z() < best.sum_z():
                best = sol
    return best, per_box


@register
class GreedyBackend(SolverBackend):
    """Extreme-point heuristic alone: fast, never proves optimality or infeasibility."""

    name = "greedy"
    description = "constructive extreme-point heuristic (bottom-back-left)"
    capabilities = Capabilities(proves_infeasibility=False, time_limit=False, hints=False)

    def solve(self, prob: Problem, time_limit: float, hint: Solution | None = None) -> SolveResult:
        sol, per_box = greedy_solution(prob)
        if sol is None:
            infeasible = all(s is Status.INFEASIBLE for s in per_box.values())
            return SolveResult(
                Status.INFEASIBLE if infeasible else Status.UNKNOWN,
                None,
                "heuristic found no packing",
                per_box,
            )
        return SolveResult(Status.FEASIBLE, sol, "heuristic packing", per_box)
