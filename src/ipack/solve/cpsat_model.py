"""The CP-SAT model of one problem in one box: orientation literals, six relative-position
literals per pair, support, symmetry breaking, objective, hints and the solution read-back."""

from __future__ import annotations

import time
from typing import Any

from ipack.solve.base import Solution
from ipack.solve.problem import PERMILLE, GridBox, GridItem, Problem

#: a problem-level constraint key: ("stack", index into no_stack) or ("contact", index)
ConstraintKey = tuple[str, int]


def stack_heights(prob: Problem, H: int) -> list[int]:
    """Implied by support, per item ``i``: the heights up to ``H`` its bottom can rest at, as a
    bit set (bit v: height v). An item rests on the floor or on flat tops at its bottom's
    height, and each of them on the floor or on flat tops, so its bottom lies at the summed
    heights of a chain of distinct other items, each in an orientation with a flat top. The
    domain of z with these holes shortens CP-SAT's infeasibility proofs (the 122 CP-SAT calls
    of 20 bench-solvers vanilla searches, seed 0: 4.30 -> 3.72 deterministic seconds, search
    CPU 13.1 -> 10.9 s)."""
    mask = (1 << (H + 1)) - 1
    tops = [{d[2] for (_, d), f in zip(it.orients, it.flat) if f and d[2] <= H} for it in prob.items]
    out = []
    for i in range(prob.n):
        reach = 1
        for j, hs in enumerate(tops):
            if j == i or not hs:
                continue
            step = reach
            for h in hs:
                step |= (reach << h) & mask
            reach = step
        out.append(reach)
    return out


class CpSatModel:
    """One CP-SAT model of ``prob`` in ``box``.

    With ``assume=True`` every pairwise constraint is guarded by an assumption literal so that
    an infeasible model yields a core of constraints (conflict analysis). ``implied`` adds
    constraints the rules imply (overlap sums of support, no lone small top under a rolling
    item, the floor's and each top's area as capacities) and breaks the swap symmetry of a
    square floor; neither changes which boxes are feasible, both shorten CP-SAT's
    infeasibility proofs (deterministic time on the 86 CP-SAT checks of 20 ``bench solvers``
    scenes, ipack: 7.35 -> 4.23 s).
    """

    def __init__(
        self,
        cp: Any,
        prob: Problem,
        box: GridBox,
        assume: bool = False,
        objective: str | None = None,
        deadline: float | None = None,
        implied: bool = True,
        shared: bool = False,
        mirror: bool = True,
    ):
        self.cp, self.prob, self.box, self.assume = cp, prob, box, assume
        #: one model for every box within ``box`` (a search's checks): the sides are variables
        #: bounded by ``box.dims``, fixed for each check by ``fix`` (no objective, no assumptions)
        self.shared = shared
        self.sides: tuple[Any, Any, Any] | None = None
        self.floor_area: Any = None  # shared: the box's floor area, fixed with the sides
        self.square: Any = None  # shared: a literal fixed to whether the floor is square
        self.fixed_dims: tuple[int, int, int] | None = None  # shared: the box checked now
        #: state the implied constraints and the swap symmetry (False: the rules alone, for
        #: tests that compare both)
        self.implied = implied
        #: break the mirror symmetries in x and y (``_mirror_symmetry``); off for a min-volume
        #: model, whose extents are measured from the low walls
        self.mirror = mirror and implied
        self.mirrored: int | None = None  # the item whose centre the mirror symmetry places
        self.m = cp.CpModel()
        self.trivially_infeasible = False  # an item fits the box in no orientation
        self.out_of_time = False  # building passed ``deadline`` (perf_counter): the model is unfinished
        self.assumption: dict[ConstraintKey, Any] = {}
        self.x: list[Any] = []  # position variables, grid units
        self.y: list[Any] = []
        self.z: list[Any] = []
        self.d: list[tuple[Any, ...]] = []  # placed dims (rounded up): ints or linear expressions
        self.dd: list[tuple[Any, ...]] = []  # placed dims rounded down
        self.obool: list[tuple[list[tuple[int, Any]], list[Any]]] = []  # (orientation literals, orients)
        self.rel: dict[tuple[int, int], list[Any]] = {}
        self.floor: list[Any] = []  # set by _support
        self.sup: dict[tuple[int, int], Any] = {}
        self.patches: list[list[tuple[int, Any]]] = []  # per item: (supporter, literal), set by _support
        self.pivot: int | None = None  # the item asked for x <= y (``_swap_symmetry``)
        self.turned: list[dict[int, int]] = []  # per item: orientation -> its quarter-turned twin
        #: (item, variable, its value per orientation) of every extent variable, for hints
        self.valued: list[tuple[int, Any, dict[int, int]]] = []
        if shared:
            self.sides = tuple(self.m.NewIntVar(0, v, f"side{a}") for a, v in enumerate(box.dims))
            self.floor_area = self.m.NewIntVar(0, box.dims[0] * box.dims[1], "floor_area")
        #: per item, with support on: the heights its bottom can take (``stack_heights``)
        self.heights = stack_heights(prob, box.dims[2]) if prob.support and implied else None
        for i, it in enumerate(prob.items):
            if not self._add_item(i, it):
                self.trivially_infeasible = True
                return
        stack_idx = {pair: k for k, pair in enumerate(prob.no_stack)}
        contact: dict[tuple[int, int], list[tuple[int, int]]] = {}
        for k, (a, b, g) in enumerate(prob.no_contact):
            contact.setdefault((a, b), []).append((k, g))
        n = prob.n
        for i in range(n):
            if deadline is not None and time.perf_counter() > deadline:
                self.out_of_time = True
                return
            for j in range(i + 1, n):
                self._add_pair(i, j, stack_idx, contact)
        if prob.support:
            self._support(stack_idx, contact)
        self._symmetry()
        self._objective(objective)

    def _add_item(self, i: int, it: GridItem) -> bool:
        """Item ``i``'s orientation literals, dims and position variables (False: it fits the
        box in no orientation)."""
        m = self.m
        L, W, H = self.box.dims
        p, p2 = self.prob.pad, 2 * self.prob.pad
        ors = [(k, d) for k, d in it.orients if d[0] + p2 <= L and d[1] + p2 <= W and d[2] <= H]
        if not ors:
            return False
        downs = [it.down_of(k) for k, _ in ors]
        bools: list[tuple[int, Any]]  # (orientation, its literal; None when it is the only one)
        if len(ors) == 1:
            bools = [(ors[0][0], None)]
            dims = tuple(ors[0][1])
            down = tuple(downs[0])
        else:
            bools = [(k, m.NewBoolVar(f"o{i}_{k}")) for k, _ in ors]
            m.AddExactlyOne(b for _, b in bools)
            # each extent as a variable of its own (equal to its sum over the orientation
            # literals): the pair constraints then have three terms, not 2 + orientations, which
            # presolve and propagation handle far better (deterministic time of the replayed
            # bench-solvers solves about 2.9x lower, the same verdicts)
            dims = tuple(self._var(i, f"d{a}_{i}", bools, [d[a] for _, d in ors]) for a in range(3))
            down = tuple(self._var(i, f"n{a}_{i}", bools, [dn[a] for dn in downs]) for a in range(3))
        self.obool.append((bools, ors))
        lo = [min(d[a] for _, d in ors) for a in range(3)]
        x = m.NewIntVar(p, L - p - lo[0], f"x{i}")
        y = m.NewIntVar(p, W - p - lo[1], f"y{i}")
        if self.heights is not None:  # resting on the floor or on a stack of other items
            top = H - lo[2]
            z = m.NewIntVarFromDomain(
                self.cp.Domain.FromValues([v for v in range(top + 1) if self.heights[i] >> v & 1]), f"z{i}"
            )
        else:
            z = m.NewIntVar(0, H - lo[2], f"z{i}")
        if self.sides is not None:  # the walls of the box being checked
            m.Add(x + dims[0] <= self.sides[0] - p)
            m.Add(y + dims[1] <= self.sides[1] - p)
            m.Add(z + dims[2] <= self.sides[2])
        elif len(ors) > 1:
            m.Add(x + dims[0] <= L - p)
            m.Add(y + dims[1] <= W - p)
            m.Add(z + dims[2] <= H)
        self.x.append(x)
        self.y.append(y)
        self.z.append(z)
        self.d.append(dims)
        self.dd.append(down)
        return True

    def _add_pair(
        self,
        i: int,
        j: int,
        stack_idx: dict[tuple[int, int], int],
        contact: dict[tuple[int, int], list[tuple[int, int]]],
    ) -> None:
        """Pair (i, j) does not overlap; its no_stack_on and no_contact constraints."""
        m = self.m
        p2 = 2 * self.prob.pad
        base = self._relations(i, j, p2, 0, "r")
        self.rel[(i, j)] = base
        m.AddBoolOr(base)
        for a_, b_ in ((0, 1), (2, 3), (4, 5)):
            m.AddBoolOr([base[a_].Not(), base[b_].Not()])
        # no_stack_on (bottom i, top j) forbids "i below j" (base[4]); (j, i) forbids base[5]
        for pair, lit in (((i, j), base[4]), ((j, i), base[5])):
            if pair in stack_idx:
                guard = self._guard(("stack", stack_idx[pair]))
                if guard is None:
                    m.Add(lit == 0)
                else:
                    m.AddImplication(guard, lit.Not())
        for k, g in contact.get((i, j), []):
            gap = self._relations(i, j, max(g, p2), g, f"c{k}_")
            guard = self._guard(("contact", k))
            ct = m.AddBoolOr(gap)
            if guard is not None:
                ct.OnlyEnforceIf(guard)

    def _var(self, i: int, name: str, bools: list[tuple[int, Any]], values: list[int]) -> Any:
        """The value of the chosen orientation (``values`` aligned with ``bools``): an int when
        all agree, else an IntVar over them equal to their sum over the orientation literals."""
        vals = sorted(set(values))
        if len(vals) == 1:
            return vals[0]
        v = self.m.NewIntVarFromDomain(self.cp.Domain.FromValues(vals), name)
        self.m.Add(v == sum(b * w for (_, b), w in zip(bools, values)))
        self.valued.append((i, v, {k: w for (k, _), w in zip(bools, values)}))
        return v

    def _objective(self, objective: str | None) -> None:
        """``sum_z`` lexicographic: fewest reversed soft preferences, then items low."""
        if (objective or self.prob.scene.settings.objective) != "sum_z":
            return
        reversed_ = [w * self._reversed(lo, up) for lo, up, w in self.prob.prefer]
        if reversed_:
            self.m.Minimize((self.prob.n * self.box.dims[2] + 1) * sum(reversed_) + sum(self.z))
        else:
            self.m.Minimize(sum(self.z))

    def _guard(self, key: ConstraintKey) -> Any:
        """The assumption literal guarding a constraint (None: enforce unconditionally)."""
        if not self.assume:
            return None
        if key not in self.assumption:
            self.assumption[key] = self.m.NewBoolVar(f"a_{key[0]}{key[1]}")
        return self.assumption[key]

    def _relations(self, i: int, j: int, side: int, zgap: int, tag: str) -> list[Any]:
        """Six literals: i left/right/behind/in front of/below/above j (with clearances)."""
        m, x, y, z, d = self.m, self.x, self.y, self.z, self.d
        spec = (
            (x[i] + d[i][0] + side, x[j]),
            (x[j] + d[j][0] + side, x[i]),
            (y[i] + d[i][1] + side, y[j]),
            (y[j] + d[j][1] + side, y[i]),
            (z[i] + d[i][2] + zgap, z[j]),
            (z[j] + d[j][2] + zgap, z[i]),
        )
        lits = []
        for s, (lhs, rhs) in enumerate(spec):
            b = m.NewBoolVar(f"{tag}{i}_{j}_{s}")
            m.Add(lhs <= rhs).OnlyEnforceIf(b)
            lits.append(b)
        return lits

    def _flat(self, j: int) -> Any:
        """True, False or a linear expression (0/1): whether j's top is flat as placed."""
        bools, ors = self.obool[j]
        it = self.prob.items[j]
        flats = [it.flat_of(k) for k, _ in ors]
        if all(flats) or not any(flats):
            return all(flats)
        return sum(b for (_, b), f in zip(bools, flats) if f)

    def _area(self, i: int) -> Any:
        """i's footprint area on the grid (rounded up): linear in its orientation literals."""
        bools, ors = self.obool[i]
        if len(ors) == 1:
            return ors[0][1][0] * ors[0][1][1]
        lits: list[Any] = [b for _, b in bools]
        return sum(b * (d[0] * d[1]) for b, (_, d) in zip(lits, ors))

    def _support(self, stack_idx: dict, contact: dict) -> None:
        """Support that stands: i rests on the floor, or on the flat tops of items j (``sup``)
        whose patches under i's footprint cover at least min_support of it; the footprint
        centre lies inside the rectangle the patches span (stated when not implied). Overlaps
        use rounded-down dims and the footprint rounded-up dims, so the real geometry holds."""
        m, x, y, z, d, dd = self.m, self.x, self.y, self.z, self.d, self.dd
        prob = self.prob
        n = prob.n
        need = prob.support_permille
        self.floor, self.sup, self.patches = [], {}, []
        riders: dict[int, list[Any]] = {}  # per supporter: the patch areas on its top
        for i in range(n):
            fl = m.NewBoolVar(f"floor{i}")
            m.Add(z[i] == 0).OnlyEnforceIf(fl)
            lits, areas, patches = [fl], [], []
            spans: tuple[list[Any], list[Any]] = ([], [])  # per axis: the patches' overlaps
            for j in range(n):
                if j == i or not prob.items[j].ever_flat:
                    continue
                blocked = (j, i) in stack_idx or any(
                    g > 0 for _, g in contact.get((min(i, j), max(i, j)), [])
                )
                if blocked and not self.assume:
                    continue
                s = m.NewBoolVar(f"sup{i}_{j}")
                m.Add(z[i] == z[j] + d[j][2]).OnlyEnforceIf(s)
                flat = self._flat(j)
                if flat is not True:
                    m.Add(flat == 1).OnlyEnforceIf(s)
                below = self.rel[(i, j)][5] if i < j else self.rel[(j, i)][4]  # j below i
                m.AddImplication(s, below)
                ov, caps = [], []
                for a, pos in ((0, x), (1, y)):
                    cap = min(max(e[a] for e in prob.items[i].down), max(e[a] for e in prob.items[j].down))
                    o = m.NewIntVar(0, cap, f"ov{a}_{i}_{j}")
                    m.Add(o <= pos[i] + dd[i][a] - pos[j]).OnlyEnforceIf(s)
                    m.Add(o <= pos[j] + dd[j][a] - pos[i]).OnlyEnforceIf(s)
                    m.Add(o <= dd[i][a])
                    m.Add(o <= dd[j][a])
                    m.Add(o >= 1).OnlyEnforceIf(s)
                    if self.implied:
                        m.Add(o == 0).OnlyEnforceIf(s.Not())  # no patch: no overlap counted
                    ov.append(o)
                    caps.append(cap)
                spans[0].append(ov[0])
                spans[1].append(ov[1])
                prod = m.NewIntVar(0, caps[0] * caps[1], f"pa{i}_{j}")
                m.AddMultiplicationEquality(prod, ov)
                a_ij = m.NewIntVar(0, caps[0] * caps[1], f"sa{i}_{j}")
                m.Add(a_ij <= prod)
                m.Add(a_ij == 0).OnlyEnforceIf(s.Not())
                areas.append(a_ij)
                riders.setdefault(j, []).append(a_ij)
                patches.append((j, s))
                self.sup[(i, j)] = s
                lits.append(s)
            self.floor.append(fl)
            self.patches.append(patches)
            m.AddBoolOr(lits)
            if areas:
                m.Add(PERMILLE * sum(areas) >= need * self._area(i)).OnlyEnforceIf(fl.Not())
                # implied, linear: each patch is at most i's depth, so the overlaps along
                # either axis sum to min_support of i's extent (CP-SAT propagates the product
                # above weakly)
                for a in range(2 if self.implied else 0):
                    m.Add(PERMILLE * sum(spans[a]) >= need * d[i][a]).OnlyEnforceIf(fl.Not())
            else:
                m.Add(fl == 1)
            if prob.centre_rule or any(prob.items[j].round_top for j, _ in patches):
                self._centre(i, fl, patches)
        if self.implied:
            self._capacities(riders)
        self._load_path(stack_idx, contact)

    def _capacities(self, riders: dict[int, list[Any]]) -> None:
        """Implied: the items on the floor have disjoint footprints within it, and the items
        resting on one top (all at its height) disjoint patches within that top."""
        m = self.m
        L, W, _ = self.box.dims
        used = []
        for i, fl in enumerate(self.floor):
            cap = max(d[0] * d[1] for _, d in self.obool[i][1])
            fa = m.NewIntVar(0, cap, f"fa{i}")
            m.Add(fa >= self._area(i) - cap * (1 - fl))
            used.append(fa)
        m.Add(sum(used) <= (L * W if self.floor_area is None else self.floor_area))
        for j, areas in riders.items():
            if len(areas) < 2:
                continue
            bools, ors = self.obool[j]
            it = self.prob.items[j]
            tops = [it.down_of(k)[0] * it.down_of(k)[1] for k, _ in ors]
            top = tops[0] if len(ors) == 1 else sum(b * t for (_, b), t in zip(bools, tops))
            m.Add(sum(areas) <= top)

    def _rolls(self, i: int) -> Any:
        """True, False or a literal: whether i rolls as placed (round, or a lying cylinder)."""
        bools, ors = self.obool[i]
        it = self.prob.items[i]
        rolls = [it.roll_of(k) for k, _ in ors]
        if all(rolls) or not any(rolls):
            return all(rolls)
        r = self.m.NewBoolVar(f"roll{i}")
        self.m.Add(r == sum(b for (_, b), f in zip(bools, rolls) if f))
        return r

    def _touches(self, stack_idx: dict, contact: dict) -> dict[int, list[tuple[int, Any]]]:
        """Per item j that may stand on tops with a flat top: (i, t) for every other item i,
        where t holds whenever i rests on j's top as the validator sees it (i's bottom at j's
        top or one grid step above it, footprints overlapping: rounding may leave that step)
        and j is flat as placed. The load-path rule binds on t, not on the support literals,
        which a solver could leave false for a top it need not count. Pairs the constraints
        keep apart (i not above j, or a vertical gap of two grid steps) need none."""
        m, x, y, z, d = self.m, self.x, self.y, self.z, self.d
        out: dict[int, list[tuple[int, Any]]] = {}
        for j, it in enumerate(self.prob.items):
            if not it.ever_flat or not self.patches[j]:
                continue
            flat = self._flat(j)
            not_flat: list[Any] = []
            if flat is not True:
                nf = m.NewBoolVar(f"nflat{j}")
                m.Add(flat == 0).OnlyEnforceIf(nf)
                not_flat.append(nf)
            for i in range(self.prob.n):
                if i == j:
                    continue
                gaps = [g for _, g in contact.get((min(i, j), max(i, j)), [])]
                if not self.assume and ((j, i) in stack_idx or max(gaps, default=0) >= 2):
                    continue
                pair = self.rel[(min(i, j), max(i, j))]
                below = pair[4] if i < j else pair[5]  # i below j
                if self.prob.pad == 0:
                    apart = pair[:4]
                else:
                    apart = []
                    for s, (lhs, rhs) in enumerate(
                        (
                            (x[i] + d[i][0], x[j]),
                            (x[j] + d[j][0], x[i]),
                            (y[i] + d[i][1], y[j]),
                            (y[j] + d[j][1], y[i]),
                        )
                    ):
                        b = m.NewBoolVar(f"ap{i}_{j}_{s}")
                        m.Add(lhs <= rhs).OnlyEnforceIf(b)
                        apart.append(b)
                far = m.NewBoolVar(f"far{i}_{j}")
                m.Add(z[i] >= z[j] + d[j][2] + 2).OnlyEnforceIf(far)
                t = m.NewBoolVar(f"touch{i}_{j}")
                m.AddBoolOr([t, *apart, below, far, *not_flat])
                out.setdefault(j, []).append((i, t))
        return out

    def _load_path(self, stack_idx: dict, contact: dict) -> None:
        """The load-path rule (``ipack.verify.load_path``): where j stands on tops, the patch of
        every item resting on j lies inside the rectangle ``[lo, hi]`` spanned by j's supported
        patches (nothing rests on an overhang), and a rolling j lies wholly inside it. ``lo``
        is bounded below by some supporter's (inset) top edge, ``hi`` above; neither is clipped
        to j's footprint, so the rounded-up extents compared with them keep the real rule."""
        m, d, dd = self.m, self.d, self.dd
        carried = self._touches(stack_idx, contact)
        for j in range(self.prob.n):
            rolls = self._rolls(j)
            if not self.patches[j] or (j not in carried and rolls is False):
                continue
            if rolls is not False and self.implied:
                self._no_lone_supporter(j, rolls)
            fl = self.floor[j]
            for a, pos in ((0, self.x), (1, self.y)):
                side = self.box.dims[a]
                lo = m.NewIntVar(0, side, f"slo{a}_{j}")
                hi = m.NewIntVar(0, side, f"shi{a}_{j}")
                first, last = [fl], [fl]
                for k, s in self.patches[j]:
                    c = self._inset(k, a)
                    b = m.NewBoolVar(f"sl{a}_{j}_{k}")
                    m.Add(pos[k] + c <= lo).OnlyEnforceIf(b)
                    m.AddImplication(b, s)
                    first.append(b)
                    b = m.NewBoolVar(f"sh{a}_{j}_{k}")
                    m.Add(pos[k] + dd[k][a] - c >= hi).OnlyEnforceIf(b)
                    m.AddImplication(b, s)
                    last.append(b)
                m.AddBoolOr(first)
                m.AddBoolOr(last)
                if rolls is not False:
                    on = [fl.Not()] if rolls is True else [fl.Not(), rolls]
                    m.Add(pos[j] >= lo).OnlyEnforceIf(on)
                    m.Add(pos[j] + d[j][a] <= hi).OnlyEnforceIf(on)
                if j in carried:
                    # the patch starts at max(pos_i, pos_j), ends at min(pos_i + d_i, pos_j + d_j)
                    edge_lo = m.NewBoolVar(f"el{a}_{j}")
                    m.Add(pos[j] >= lo).OnlyEnforceIf(edge_lo)
                    edge_hi = m.NewBoolVar(f"eh{a}_{j}")
                    m.Add(pos[j] + d[j][a] <= hi).OnlyEnforceIf(edge_hi)
                    for i, s in carried[j]:
                        m.Add(pos[i] >= lo).OnlyEnforceIf([s, fl.Not(), edge_lo.Not()])
                        m.Add(pos[i] + d[i][a] <= hi).OnlyEnforceIf([s, fl.Not(), edge_hi.Not()])

    def _no_lone_supporter(self, j: int, rolls: Any) -> None:
        """Implied by the rule below, stated as clauses CP-SAT propagates at once: a rolling j
        resting on a top too small to hold its whole footprint (inset included, in every pair
        of orientations) rests on some other top too."""
        bools, ors = self.obool[j]
        it = self.prob.items[j]
        rolling = [d for k, d in ors if it.roll_of(k)]
        for k, s in self.patches[j]:
            sup = self.prob.items[k]
            tops = [
                (sup.down_of(kk)[0] - 2 * sup.inset_of(kk)[0], sup.down_of(kk)[1] - 2 * sup.inset_of(kk)[1])
                for kk, _ in self.obool[k][1]
                if sup.flat_of(kk)
            ]
            if any(e[0] <= t[0] and e[1] <= t[1] for e in rolling for t in tops):
                continue
            clause = [s.Not(), *(t for kk, t in self.patches[j] if kk != k)]
            if rolls is not True:
                clause.append(rolls.Not())
            self.m.AddBoolOr(clause)

    def _inset(self, j: int, a: int) -> Any:
        """j's grid inset along axis ``a`` of the top that holds a centre (the rectangle in an
        upright cylinder's round top), linear in its orientation literals."""
        bools, ors = self.obool[j]
        it = self.prob.items[j]
        cs = [it.inset_of(k)[a] for k, _ in ors]
        if len(ors) == 1 or len(set(cs)) == 1:
            return cs[0]
        return sum(b * c for (_, b), c in zip(bools, cs))

    def _centre(self, i: int, fl: Any, patches: list[tuple[int, Any]]) -> None:
        """i's real footprint centre lies inside the rectangle spanned by its supported
        patches, ``margin`` inside: on each side some supporter's patch reaches past it. A
        round top counts with the rectangle inscribed in it (``GridItem.inset``)."""
        m, d, dd = self.m, self.d, self.dd
        mg = 2 * self.prob.margin
        for a, pos in ((0, self.x), (1, self.y)):
            # the patch starts at max(pos_i, pos_j), ends at min(pos_i + real_i, pos_j + real_j)
            m.Add(dd[i][a] >= mg).OnlyEnforceIf(fl.Not())
            m.Add(2 * dd[i][a] >= d[i][a] + mg).OnlyEnforceIf(fl.Not())
            lo, hi = [fl], [fl]
            for j, s in patches:
                c = self._inset(j, a)
                left = m.NewBoolVar(f"cl{a}_{i}_{j}")
                m.Add(2 * (pos[j] + c) + mg <= 2 * pos[i] + dd[i][a]).OnlyEnforceIf(left)
                m.AddImplication(left, s)
                right = m.NewBoolVar(f"cr{a}_{i}_{j}")
                m.Add(2 * pos[i] + d[i][a] + mg <= 2 * (pos[j] + dd[j][a] - c)).OnlyEnforceIf(right)
                m.AddImplication(right, s)
                lo.append(left)
                hi.append(right)
            m.AddBoolOr(lo)
            m.AddBoolOr(hi)

    def _symmetry(self) -> None:
        """Order interchangeable items (same orientations, same constraint roles) by x."""
        prob = self.prob
        roles: dict[int, set] = {i: set() for i in range(prob.n)}
        for b, t in prob.no_stack:
            roles[b].add(("b", t))
            roles[t].add(("t", b))
        for a, b, g in prob.no_contact:
            roles[a].add(("c", b, g))
            roles[b].add(("c", a, g))
        groups: dict[tuple, list[int]] = {}
        for i, it in enumerate(prob.items):
            if not roles[i]:
                groups.setdefault((it.orients, it.down, it.flat, it.inset, it.roll), []).append(i)
        for members in groups.values():
            for a, b in zip(members, members[1:]):
                self.m.Add(self.x[a] <= self.x[b])
        grouped = [i for ms in groups.values() if len(ms) > 1 for i in ms]
        self._swap_symmetry(grouped)
        self._mirror_symmetry(grouped)

    def _mirror_symmetry(self, grouped: list[int]) -> None:
        """Reflecting a packing along x (x -> L - x - dx) or y keeps every rule: the walls and
        clearances, overlaps, support, the centre and load-path rules and the constraints are
        all symmetric, and gravity is along z. So the largest item not ordered above
        (``grouped``; the swap symmetry's pivot) has its footprint centre in the low half of
        the box along x and along y. With the swap symmetry too: reflect until the centre lies
        in the low quarter, then swap x and y if x > y, then reorder interchangeable items."""
        if not self.mirror:
            return
        free = [i for i in range(self.prob.n) if i not in set(grouped)]
        if not free:
            return
        p = max(free, key=lambda i: (self.prob.items[i].volume, -i))
        assert self.pivot is None or self.pivot == p
        self.mirrored = p
        for a, pos in ((0, self.x), (1, self.y)):
            side = self.sides[a] if self.sides is not None else self.box.dims[a]
            self.m.Add(2 * pos[p] + self.d[p][a] <= side)

    def _swap_symmetry(self, grouped: list[int]) -> None:
        """On a square floor where every item may also stand turned a quarter (its footprint's
        sides swapped, all else alike), swapping x and y maps each packing to one: ask the
        largest item not ordered above (``grouped``) for x <= y."""
        L, W, _ = self.box.dims
        if (L != W and not self.shared) or not self.implied:
            return
        swap: list[dict[int, int]] = []
        for i, (_, ors) in enumerate(self.obool):
            it = self.prob.items[i]
            # the twins among all allowed orientations: on a square floor within the largest
            # box (shared), an orientation fits only if its twin fits; one whose twin does not
            # fit that box is never used on a square floor
            every = it.orients if self.shared else ors
            key = {(d, it.down_of(k), it.inset_of(k), it.flat_of(k), it.roll_of(k)): k for k, d in every}
            turned: dict[int, int] = {}
            for k, d in ors:
                dn, c = it.down_of(k), it.inset_of(k)
                twin = key.get(
                    ((d[1], d[0], d[2]), (dn[1], dn[0], dn[2]), (c[1], c[0]), it.flat_of(k), it.roll_of(k))
                )
                if twin is None:
                    return
                turned[k] = twin
            swap.append(turned)
        free = [i for i in range(self.prob.n) if i not in set(grouped)]
        if not free:
            return
        self.pivot = max(free, key=lambda i: (self.prob.items[i].volume, -i))
        self.turned = swap
        ct = self.m.Add(self.x[self.pivot] <= self.y[self.pivot])
        if self.shared:
            self.square = self.m.NewBoolVar("square")
            ct.OnlyEnforceIf(self.square)

    def fix(self, dims: tuple[int, int, int]) -> None:
        """A shared model (``shared``): check the box of ``dims`` (grid units, each within the
        sides it was built for) from now on; the hints are cleared."""
        assert self.sides is not None and all(dims[a] <= self.box.dims[a] for a in range(3))
        proto = self.m.Proto()
        fixed = [(v, dims[a]) for a, v in enumerate(self.sides)]
        fixed.append((self.floor_area, dims[0] * dims[1]))
        if self.square is not None:
            fixed.append((self.square, int(dims[0] == dims[1])))
        for var, value in fixed:
            dom = proto.variables[var.Index()].domain
            dom[0] = dom[1] = value
        self.m.ClearHints()
        self.fixed_dims = dims

    def _reversed(self, lo: int, up: int) -> Any:
        """The literal "``up`` below ``lo``" (a soft preference reversed)."""
        return self.rel[(min(lo, up), max(lo, up))][5 if lo < up else 4]

    def forbid_reversed(self) -> None:
        """Make every soft preference hard (no reversed pair at all)."""
        for lo, up, _ in self.prob.prefer:
            self.m.Add(self._reversed(lo, up) == 0)

    def extent(self, axis: int) -> Any:
        """A variable bounded below by every item's far side along ``axis`` (plus the wall
        clearance for x and y), for minimising the box's sides."""
        m, p = self.m, (self.prob.pad if axis < 2 else 0)
        pos = (self.x, self.y, self.z)[axis]
        e = m.NewIntVar(0, self.box.dims[axis], f"extent{axis}")
        for i in range(self.prob.n):
            m.Add(pos[i] + self.d[i][axis] + p <= e)
        # the volume bound: the items' smallest volumes fill the other two sides' slab
        other = [self.box.dims[a] for a in range(3) if a != axis]
        vol = sum(min(d[0] * d[1] * d[2] for _, d in it.orients) for it in self.prob.items)
        m.Add(e * (other[0] * other[1]) >= vol)
        return e

    def add_hint(self, sol: Solution) -> None:
        """Hint ``sol`` (mirrored and turned into the half the symmetry breaking keeps): every
        position, orientation, extent, relation and support literal. A layout with an
        orientation this box excludes gives no hint at all. The values are collected first
        and written into the model's hint in one go: ``CpModel.add_hint`` appends to the
        protocol buffer one value at a time (about 15 us each, 370 values per 9-item hint)."""
        now = self.fixed_dims
        square = not self.shared or (now is not None and now[0] == now[1])
        if self.mirrored is not None:
            sol = self._mirror(sol, now if now is not None else self.box.dims)
        if self.pivot is not None and square and sol.layout[self.pivot][1][0] > sol.layout[self.pivot][1][1]:
            sol = self._turn(sol)
        keys: list[Any] = []  # variables (none negated: every hinted one is made here)
        vals: list[int] = []
        pos = {}
        for i, (bools, ors) in enumerate(self.obool):
            k, (xi, yi, zi) = sol.layout[i]
            if k not in dict(ors):
                return  # the hint uses an orientation this box excludes: no hint
            pos[i] = (int(xi), int(yi), int(zi), dict(ors)[k], self.prob.items[i].down_of(k))
            keys += (self.x[i], self.y[i], self.z[i])
            vals += (int(xi), int(yi), int(zi))
            for kk, b in bools:
                if b is not None:
                    keys.append(b)
                    vals.append(int(kk == k))
        for i, v, val in self.valued:
            keys.append(v)
            vals.append(val[sol.layout[i][0]])
        p2 = 2 * self.prob.pad
        for (i, j), lits in self.rel.items():
            xi, yi, zi, di, _ = pos[i]
            xj, yj, zj, dj, _ = pos[j]
            keys += lits
            vals += (
                int(xi + di[0] + p2 <= xj),
                int(xj + dj[0] + p2 <= xi),
                int(yi + di[1] + p2 <= yj),
                int(yj + dj[1] + p2 <= yi),
                int(zi + di[2] <= zj),
                int(zj + dj[2] <= zi),
            )
        if self.prob.support:
            for i, fl in enumerate(self.floor):
                keys.append(fl)
                vals.append(int(pos[i][2] == 0))
            for (i, j), s in self.sup.items():
                xi, yi, zi, di, ni = pos[i]
                xj, yj, zj, dj, nj = pos[j]
                keys.append(s)
                vals.append(
                    int(
                        zi == zj + dj[2]
                        and self.prob.items[j].flat_of(sol.layout[j][0])
                        and min(xi + ni[0], xj + nj[0]) - max(xi, xj) >= 1
                        and min(yi + ni[1], yj + nj[1]) - max(yi, yj) >= 1
                    )
                )
        hint = self.m.Proto().solution_hint
        hint.vars.extend([v.Index() for v in keys])
        hint.values.extend(vals)

    def _mirror(self, sol: Solution, dims: tuple[int, int, int]) -> Solution:
        """``sol`` reflected along x and / or y so that the mirrored item's centre lies in the
        low half of ``dims`` (the reflections ``_mirror_symmetry`` excludes)."""
        assert self.mirrored is not None
        size = {}
        for i, (k, _) in sol.layout.items():
            d = dict(self.prob.items[i].orients).get(k)
            if d is None:
                return sol  # an orientation the item does not have: add_hint drops the hint
            size[i] = d
        p0 = sol.layout[self.mirrored][1]
        flip = [2 * p0[a] + size[self.mirrored][a] > dims[a] for a in range(2)]
        if not any(flip):
            return sol
        layout = {}
        for i, (k, pos) in sol.layout.items():
            q = [dims[a] - pos[a] - size[i][a] if a < 2 and flip[a] else pos[a] for a in range(3)]
            layout[i] = (k, (q[0], q[1], q[2]))
        return Solution(sol.box_id, layout)

    def _turn(self, sol: Solution) -> Solution:
        """``sol`` with x and y swapped (the mirror the swap symmetry excludes); an orientation
        this box excludes is kept (``add_hint`` then drops the hint)."""
        layout = {}
        for i, (k, (xi, yi, zi)) in sol.layout.items():
            layout[i] = (self.turned[i].get(k, k), (yi, xi, zi))
        return Solution(sol.box_id, layout)

    def solution(self, solver: Any) -> Solution:
        layout = {}
        for i, (bools, _ors) in enumerate(self.obool):
            k = next(kk for kk, b in bools if b is None or solver.BooleanValue(b))
            layout[i] = (
                k,
                (
                    float(solver.Value(self.x[i])),
                    float(solver.Value(self.y[i])),
                    float(solver.Value(self.z[i])),
                ),
            )
        return Solution(self.box.id, layout)
