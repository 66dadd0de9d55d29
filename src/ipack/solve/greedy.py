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
from ipack.model.constraints import class_index
from ipack.solve.base import Capabilities, Layout, Solution, SolverBackend, SolveResult
from ipack.solve.load_path import Span, rests_off_overhang, roller_held, span_of
from ipack.solve.problem import PERMILLE, GridBox, Problem, to_grid_up
from ipack.solve.registry import register
from ipack.solve.spatial import FloorIndex, Placed

#: ``_Packer.fit``: the item fits; a constraint keeps it off for good; no flat tops carry it
#: (yet); it overlaps a wall or a placed box (for good, and so does any larger item).
FITS, BLOCKED, UNSUPPORTED, OVERLAPS = 0, 1, 2, 3
#: Overlapping dims remembered per point (the smallest first come; more cost more checks).
MAX_OVERLAPS = 6
#: After every point in (z, y, x) order (``bisect`` sentinel).
_LAST = (1 << 62, 1 << 62, 1 << 62)
#: No class constraints: no gaps, nothing forbidden.
_NONE: tuple[dict[int, int], set[int], set[int]] = ({}, set(), set())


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
        #: per item, the placed dims in which it rolls (round, a lying cylinder)
        self.rolls = [{d for (_, d), r in zip(it.orients, it.roll) if r} for it in prob.items]
        #: span of the tops carrying each placed item off the floor (the load-path rule)
        self.span: dict[int, Span] = {}
        self._span: Span | None = None  # the span of the last candidate that stands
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
        self._classes(prob)
        #: items of one kind fit the same points: same grid shape, same class atom and no
        #: constraint with a single item (those get a kind of their own)
        kinds: dict[tuple[object, ...], int] = {}
        self.kind = [
            kinds.setdefault(
                (it.orients, it.down, it.flat, it.inset, it.roll, self.atom[i])
                + ((i,) if self.not_on[i] or self.not_under[i] or self.gaps[i] else ()),
                len(kinds),
            )
            for i, it in enumerate(prob.items)
        ]
        #: per point (z, y, x): the kinds that a placed box or a constraint keeps off it for good
        self.blocked: dict[tuple[int, int, int], set[int]] = {}
        #: per point (z, y, x): placed dims that overlapped a wall or a placed box there
        self.overlaps: dict[tuple[int, int, int], list[tuple[int, int, int]]] = {}
        #: per height: the points (y, x) where an item found no flat tops to carry it
        self.unsupported: dict[int, set[tuple[int, int]]] = {}
        #: per kind: the point where its last item went, and when (items placed before it)
        self.cursor: dict[int, tuple[tuple[int, int, int], int]] = {}
        #: (when, point): points added, or that a new top may carry an item at, in time order
        self.fresh: list[tuple[int, tuple[int, int, int]]] = []
        self.live: set[tuple[int, int, int]] = set()  # the points in the pack's list
        self.at: dict[tuple[int, int], list[tuple[int, int, int]]] = {}  # points by floor cell
        self.max_dx = max((d[0] for it in prob.items for _, d in it.orients), default=1)
        self.max_dy = max((d[1] for it in prob.items for _, d in it.orients), default=1)
        #: farthest side-by-side distance at which two items can still conflict
        self.reach = max([2 * self.pad, *self.gmax.values(), *self.atom_gmax])
        #: per item: how far right of / behind a point a placed box may conflict with it
        self.wx = [max(d[0] for _, d in it.orients) + self.reach for it in prob.items]
        self.wy = [max(d[1] for _, d in it.orients) + self.reach for it in prob.items]
        dims = [d for it in prob.items for _, d in it.orients] or [(1, 1, 1)]
        self.least = tuple(min(d[a] for d in dims) for a in range(3))
        sides = sorted(max(d[0], d[1]) for d in dims)
        self.cell = max(1, sides[len(sides) // 2] + self.reach)

    def _classes(self, prob: Problem) -> None:
        """The scene's class constraints by atom (``ipack.model.constraints.ClassIndex``):
        per atom, the atoms it may not rest on, those that may not rest on it, and the
        no_contact gaps (grid units) to other atoms."""
        ci = class_index(prob.scene.constraints, [it.id for it in prob.items])
        self.atom = ci.atom
        n = ci.n_atoms
        self.atom_on: list[set[int]] = [set() for _ in range(n)]  # atom may not rest on these
        self.atom_under: list[set[int]] = [set() for _ in range(n)]  # these may not rest on atom
        for bottom, top in ci.stack:
            self.atom_on[top].add(bottom)
            self.atom_under[bottom].add(top)
        self.atom_gaps: list[dict[int, int]] = [{} for _ in range(n)]
        for (a, b), c in ci.contact.items():
            self.atom_gaps[a][b] = to_grid_up(c.gap, prob.grid)
        self.atom_gmax = [max(g.values(), default=0) for g in self.atom_gaps]
        for i, a in enumerate(ci.atom):
            if a >= 0 and self.atom_gmax[a] > self.gmax.get(i, 0):
                self.gmax[i] = self.atom_gmax[a]

    def ok(self, i: int, x: int, y: int, z: int, d: tuple[int, int, int], placed: Sequence[Placed]) -> bool:
        """Whether item ``i`` fits at (x, y, z) with placed dims ``d``, given the placed boxes
        ``placed`` (all those near it suffice)."""
        return self.fit(i, x, y, z, d, placed) == FITS

    def fit(self, i: int, x: int, y: int, z: int, d: tuple[int, int, int], placed: Sequence[Placed]) -> int:
        """``FITS``, ``BLOCKED`` (by a constraint with a placed box: for good, as placed boxes
        stay), ``OVERLAPS`` (the walls or a placed box, padding included: for good, and for any
        item at least as large) or ``UNSUPPORTED`` (more boxes at its bottom may carry it later)."""
        dx, dy, dz = d
        p, p2 = self.pad, 2 * self.pad
        if x < p or y < p or z < 0 or x + dx > self.L - p or y + dy > self.W - p or z + dz > self.H:
            return OVERLAPS
        on_top: list[tuple[int, int, int, tuple[int, int, int]]] = []
        touch: list[tuple[int, int, tuple[int, int, int], Span]] = []  # tops at (or 1 below) z
        gaps, under, over = self.gaps[i], self.not_on[i], self.not_under[i]
        atom, ai = self.atom, self.atom[i]
        agaps, aunder, aover = (
            (self.atom_gaps[ai], self.atom_on[ai], self.atom_under[ai]) if ai >= 0 else _NONE
        )
        x1, y1, z1 = x + dx, y + dy, z + dz
        for k, xk, yk, zk, dxk, dyk, dzk, flat in placed:
            sx, sy, sz = xk - x1, yk - y1, zk - z1  # signed gaps along each axis
            if x - xk - dxk > sx:
                sx = x - xk - dxk
            if y - yk - dyk > sy:
                sy = y - yk - dyk
            if z - zk - dzk > sz:
                sz = z - zk - dzk
            g = gaps[k] if gaps and k in gaps else -1
            if agaps and atom[k] in agaps and agaps[atom[k]] > g:
                g = agaps[atom[k]]
            if g >= 0:
                side, zgap = (g if g > p2 else p2), g
            else:
                side, zgap = p2, 0
            if sx < side and sy < side and sz < zgap:
                return OVERLAPS if sx < p2 and sy < p2 and sz < 0 else BLOCKED
            if sx < 0 and sy < 0:  # footprints overlap: one is above the other
                not_on = k in under or (aunder and atom[k] in aunder)
                if not_on and z >= zk + dzk:
                    return BLOCKED
                if (k in over or (aover and atom[k] in aover)) and zk >= z1:
                    return BLOCKED
                if flat and z == zk + dzk and not not_on:
                    on_top.append((k, xk, yk, (dxk, dyk, dzk)))
                if flat and z - 1 <= zk + dzk <= z and k in self.span:
                    touch.append((xk, yk, (dxk, dyk, dzk), self.span[k]))
        if z == 0 or not self.prob.support or self.stands(i, x, y, d, on_top, touch):
            return FITS
        return UNSUPPORTED

    def dead(self, x: int, y: int, z: int, near: Sequence[Placed]) -> bool:
        """Whether even the least dims overlap a placed box or leave the container at (x, y, z)."""
        dx, dy, dz = self.least
        p, p2 = self.pad, 2 * self.pad
        if x + dx > self.L - p or y + dy > self.W - p or z + dz > self.H:
            return True
        x1, y1, z1 = x + dx, y + dy, z + dz
        for _, xk, yk, zk, dxk, dyk, dzk, _ in near:
            # max(a, b) < t is a < t and b < t: the signed gaps along each axis
            if (
                xk - x1 < p2
                and x - xk - dxk < p2
                and yk - y1 < p2
                and y - yk - dyk < p2
                and zk < z1
                and z < zk + dzk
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
        touch: Sequence[tuple[int, int, tuple[int, int, int], Span]] = (),
    ) -> bool:
        """Whether the flat tops ``on_top`` (item, x, y, rounded-up dims) at i's bottom carry
        it: their patches under i's footprint (rounded-down dims) cover min_support of the
        rounded-up footprint, and the real centre lies inside the rectangle they span; and the
        load-path rule (``ipack.solve.load_path``) for the tops i touches (``touch``: x, y,
        rounded-up dims and span of each top off the floor at or one step below i's bottom)."""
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
        mg = 2 * self.prob.margin
        if (self.prob.centre_rule or round_top) and not (
            2 * lo[0] >= d[0] + mg
            and 2 * lo[1] >= d[1] + mg
            and 2 * min(b[0] for b in bounds) + mg <= 2 * x + lo[0]
            and 2 * min(b[1] for b in bounds) + mg <= 2 * y + lo[1]
            and 2 * x + d[0] + mg <= 2 * max(b[2] for b in bounds)
            and 2 * y + d[1] + mg <= 2 * max(b[3] for b in bounds)
        ):
            return False
        span = span_of(bounds)
        if d in self.rolls[i] and not roller_held(x, y, d, span):
            return False
        if not all(rests_off_overhang(x, y, d, xk, yk, dk, sk) for xk, yk, dk, sk in touch):
            return False
        self._span = span
        return True

    def _try(
        self, i: int, pt: tuple[int, int, int], index: FloorIndex
    ) -> tuple[tuple[tuple[int, int, int], int, tuple[int, int, int]] | None, list[Placed] | None]:
        """Item ``i`` at point ``pt`` (z, y, x) in its first fitting orientation, or None (then
        the point is recorded: blocked for good for the item's kind, overlapping for its dims,
        or unsupported for now); and the placed boxes near the point (None: the point lies
        in a placed box, nothing can use it)."""
        z, y, x = pt
        for _, xk, yk, zk, dxk, dyk, dzk, _f in index.at(x, y):
            if xk <= x < xk + dxk and yk <= y < yk + dyk and zk <= z < zk + dzk:
                return None, None
        orients = self.prob.items[i].orients
        over = self.overlaps.get(pt)
        if over and _dominated(orients, over):
            return None, []  # every orientation is at least as large as one that overlapped here
        r = self.reach
        near = index.near(x - r, y - r, x + self.wx[i], y + self.wy[i])
        for_good = True
        for k, d in orients:
            why = self.fit(i, x, y, z, d, near)
            if why == FITS:
                return ((x, y, z), k, d), near
            if why == OVERLAPS:
                seen = self.overlaps.setdefault(pt, [])
                if len(seen) < MAX_OVERLAPS and not _dominated(((k, d),), seen):
                    seen.append(d)
            for_good = for_good and why != UNSUPPORTED
        if for_good:
            self.blocked.setdefault(pt, set()).add(self.kind[i])
        else:
            self.unsupported.setdefault(z, set()).add((y, x))
        return None, near

    def _first_fit(
        self, i: int, pts: list[tuple[int, int, int]], index: FloorIndex, now: int
    ) -> tuple[tuple[int, int, int], int, tuple[int, int, int]] | None:
        """The lowest point (z, y, x order) and first orientation where item ``i`` fits; points
        no item can use are removed from ``pts`` on the way. An item of a kind placed before
        starts at the point where the last one went (``cursor``): every point below it failed
        for the kind then, and fails still, unless it is new since (``fresh``) or a box placed
        since may carry an item there (``_reopen``); those are tried first."""
        kind, blocked = self.kind[i], self.blocked
        best = None
        start = 0
        cur = self.cursor.get(kind)
        if cur is not None:
            c_pt, seen = cur
            j = bisect.bisect_right(self.fresh, (seen, _LAST))
            for pt in sorted({p for _, p in self.fresh[j:] if p < c_pt and p in self.live}):
                if kind not in blocked.get(pt, ()):
                    best, _ = self._try(i, pt, index)
                    if best:
                        break
            start = bisect.bisect_left(pts, c_pt)
        if best is None:
            drop: list[int] = []
            for n in range(start, len(pts)):
                pt = pts[n]
                if kind in blocked.get(pt, ()):
                    continue  # an item of this kind was blocked here for good
                best, near = self._try(i, pt, index)
                if best:
                    break
                if near is None or (near and self.dead(pt[2], pt[1], pt[0], near)):
                    drop.append(n)
            for n in reversed(drop):
                self.live.discard(pts[n])
                del pts[n]
        if best is not None:
            (x, y, z), _, _ = best
            self.cursor[kind] = ((z, y, x), now)
        return best

    def _reopen(self, x: int, y: int, d: tuple[int, int, int], top: int, now: int) -> None:
        """A flat top placed at height ``top`` over (x, y) + ``d``: the points at that height
        where an item resting on it would stand, unsupported before, are fresh again."""
        at = self.unsupported.get(top)
        if not at:
            return
        x0, y0 = x - self.max_dx, y - self.max_dy
        x1, y1 = x + d[0], y + d[1]
        hit = [(py, px) for py, px in at if x0 < px < x1 and y0 < py < y1]
        for py, px in hit:
            at.discard((py, px))
            if (top, py, px) in self.live:
                self.fresh.append((now, (top, py, px)))

    def _cover(
        self, x: int, y: int, z: int, d: tuple[int, int, int], pts: list[tuple[int, int, int]]
    ) -> None:
        """Drop the points that the box just placed at (x, y, z) with dims ``d`` holds: no item
        can use them (``at``: points by floor cell, those dropped earlier included)."""
        c = self.cell
        x1, y1, z1 = x + d[0], y + d[1], z + d[2]
        for cx in range(x // c, (x1 - 1) // c + 1):
            for cy in range(y // c, (y1 - 1) // c + 1):
                cell = self.at.get((cx, cy))
                if not cell:
                    continue
                keep = []
                for pt in cell:
                    if pt not in self.live:
                        continue
                    pz, py, px = pt
                    if x <= px < x1 and y <= py < y1 and z <= pz < z1:
                        self.live.discard(pt)
                        del pts[bisect.bisect_left(pts, pt)]
                    else:
                        keep.append(pt)
                self.at[(cx, cy)] = keep

    def pack(self, order: Sequence[int], deadline: float | None = None) -> Layout | None:
        """A layout of the items in ``order``, or None when one does not fit; raises
        DeadlineExceeded once ``deadline`` (``time.perf_counter``) has passed."""
        index = FloorIndex(self.cell)
        self.blocked, self.unsupported, self.cursor, self.overlaps = {}, {}, {}, {}
        pts: list[tuple[int, int, int]] = [(0, self.pad, self.pad)]  # (z, y, x), sorted
        have = set(pts)
        self.live = set(pts)
        self.fresh = [(0, pts[0])]
        self.at = {(self.pad // self.cell, self.pad // self.cell): [pts[0]]}
        layout: Layout = {}
        self.span = {}
        p2 = 2 * self.pad
        for n_done, i in enumerate(order):
            if deadline is not None and n_done % 16 == 0 and time.perf_counter() > deadline:
                raise DeadlineExceeded(f"{n_done} of {len(order)} items placed")
            best = self._first_fit(i, pts, index, n_done)
            if best is None:
                return None
            (x, y, z), k, d = best
            flat = self.prob.items[i].flat_of(k)
            index.add((i, x, y, z, *d, flat))
            layout[i] = (k, (float(x), float(y), float(z)))
            if z > 0 and self.prob.support and self._span is not None:
                self.span[i] = self._span
            del pts[bisect.bisect_left(pts, (z, y, x))]
            have.discard((z, y, x))
            self.live.discard((z, y, x))
            self._cover(x, y, z, d, pts)
            now = n_done + 1
            if flat:
                self._reopen(x, y, d, z + d[2], now)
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
                    self.live.add((ez, ey, ex))
                    self.fresh.append((now, (ez, ey, ex)))
                    self.at.setdefault((ex // self.cell, ey // self.cell), []).append((ez, ey, ex))
                    bisect.insort(pts, (ez, ey, ex))
        return layout


def _dominated(orients: Sequence[tuple[int, tuple[int, int, int]]], over: list[tuple[int, int, int]]) -> bool:
    """Whether every placed dims of ``orients`` is at least as large, along each axis, as
    some dims in ``over``."""
    for _, d in orients:
        for o in over:
            if d[0] >= o[0] and d[1] >= o[1] and d[2] >= o[2]:
                break
        else:
            return False
    return True


def _class_bottoms(prob: Problem) -> list[int]:
    """Per item, how many items the class constraints keep off it (as their item pairs would)."""
    ci = class_index(prob.scene.constraints, [it.id for it in prob.items])
    size = [0] * ci.n_atoms
    for a in ci.atom:
        if a >= 0:
            size[a] += 1
    per = [0] * ci.n_atoms
    for b, t in ci.stack:
        per[b] += size[t] - (t == b)
    return [per[a] if a >= 0 else 0 for a in ci.atom]


def _orders(prob: Problem) -> list[list[int]]:
    """A few item orders worth trying: fragile last, non-bases last, big first, tall first."""
    bottoms = {b: 0 for b in range(prob.n)}
    for b, _ in prob.no_stack:
        bottoms[b] += 1
    if prob.scene.constraints.class_constraints:
        for b, extra in enumerate(_class_bottoms(prob)):
            bottoms[b] += extra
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
