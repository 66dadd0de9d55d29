"""OR-Tools CP-SAT backend on the integer grid.

Containers are tried in order of cost class (cheapest first), so an ``optimal`` status means
every cheaper container was proven infeasible and ``sum z`` is optimal in the chosen one.
"""

from __future__ import annotations

import os
import time
from typing import Any

from ipack.errors import SolverError
from ipack.model import Status
from ipack.solve.base import Capabilities, Solution, SolverBackend, SolveResult
from ipack.solve.problem import PERMILLE, GridBox, Problem
from ipack.solve.registry import register

#: a problem-level constraint key: ("stack", index into no_stack) or ("contact", index)
ConstraintKey = tuple[str, int]


def _threads(requested: int) -> int:
    return requested if requested > 0 else max(1, min(8, os.cpu_count() or 1))


def deterministic_safety_net(seconds: float) -> float:
    """Wall-clock seconds after which a deterministic solve of ``seconds`` deterministic
    seconds is stopped anyway (and reported as an error): far beyond what the work takes on a
    loaded machine (model loading and presolve take up to 40x their deterministic time on an
    idle 2-core machine, 56x were measured at load 15)."""
    return max(600.0, 200.0 * seconds)


class _Builder:
    """One CP-SAT model of ``prob`` in ``box``.

    With ``assume=True`` every pairwise constraint is guarded by an assumption literal so that
    an infeasible model yields a core of constraints (conflict analysis).
    """

    def __init__(
        self,
        cp: Any,
        prob: Problem,
        box: GridBox,
        assume: bool = False,
        objective: str | None = None,
        deadline: float | None = None,
    ):
        self.cp, self.prob, self.box, self.assume = cp, prob, box, assume
        m = self.m = cp.CpModel()
        L, W, H = box.dims
        p, p2 = prob.pad, 2 * prob.pad
        self.trivially_infeasible = False
        self.out_of_time = False  # building passed ``deadline`` (perf_counter): the model is unfinished
        self.assumption: dict[ConstraintKey, Any] = {}
        self.x, self.y, self.z, self.d, self.dd, self.obool = [], [], [], [], [], []
        for i, it in enumerate(prob.items):
            ors = [(k, d) for k, d in it.orients if d[0] + p2 <= L and d[1] + p2 <= W and d[2] <= H]
            if not ors:
                self.trivially_infeasible = True
                return
            downs = [it.down_of(k) for k, _ in ors]
            bools: list[tuple[int, Any]]  # (orientation, its literal; None when it is the only one)
            if len(ors) == 1:
                bools = [(ors[0][0], None)]
                dims = tuple(ors[0][1])
                down = tuple(downs[0])
            else:
                bools = [(k, m.NewBoolVar(f"o{i}_{k}")) for k, _ in ors]
                m.AddExactlyOne(b for _, b in bools)
                dims = tuple(sum(b * d[a] for (_, b), (_, d) in zip(bools, ors)) for a in range(3))
                down = tuple(sum(b * dn[a] for (_, b), dn in zip(bools, downs)) for a in range(3))
            self.obool.append((bools, ors))
            lo = [min(d[a] for _, d in ors) for a in range(3)]
            x = m.NewIntVar(p, L - p - lo[0], f"x{i}")
            y = m.NewIntVar(p, W - p - lo[1], f"y{i}")
            z = m.NewIntVar(0, H - lo[2], f"z{i}")
            if len(ors) > 1:
                m.Add(x + dims[0] <= L - p)
                m.Add(y + dims[1] <= W - p)
                m.Add(z + dims[2] <= H)
            self.x.append(x)
            self.y.append(y)
            self.z.append(z)
            self.d.append(dims)
            self.dd.append(down)
        self.rel: dict[tuple[int, int], list[Any]] = {}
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
        if prob.support:
            self._support(stack_idx, contact)
        self._symmetry()
        if (objective or prob.scene.settings.objective) == "sum_z":
            # lexicographic: fewest reversed soft preferences, then items low
            reversed_ = [w * self._reversed(lo, up) for lo, up, w in prob.prefer]
            if reversed_:
                m.Minimize((prob.n * box.dims[2] + 1) * sum(reversed_) + sum(self.z))
            else:
                m.Minimize(sum(self.z))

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
        self.floor, self.sup = [], {}
        for i in range(n):
            fl = m.NewBoolVar(f"floor{i}")
            m.Add(z[i] == 0).OnlyEnforceIf(fl)
            lits, areas, patches = [fl], [], []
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
                    ov.append(o)
                    caps.append(cap)
                prod = m.NewIntVar(0, caps[0] * caps[1], f"pa{i}_{j}")
                m.AddMultiplicationEquality(prod, ov)
                a_ij = m.NewIntVar(0, caps[0] * caps[1], f"sa{i}_{j}")
                m.Add(a_ij <= prod)
                m.Add(a_ij == 0).OnlyEnforceIf(s.Not())
                areas.append(a_ij)
                patches.append((j, s))
                self.sup[(i, j)] = s
                lits.append(s)
            self.floor.append(fl)
            m.AddBoolOr(lits)
            if areas:
                m.Add(PERMILLE * sum(areas) >= need * self._area(i)).OnlyEnforceIf(fl.Not())
            else:
                m.Add(fl == 1)
            if prob.centre_rule:
                self._centre(i, fl, patches)

    def _centre(self, i: int, fl: Any, patches: list[tuple[int, Any]]) -> None:
        """i's real footprint centre lies inside the rectangle spanned by its supported
        patches, ``margin`` inside: on each side some supporter's patch reaches past it."""
        m, d, dd = self.m, self.d, self.dd
        mg = 2 * self.prob.margin
        for a, pos in ((0, self.x), (1, self.y)):
            # the patch starts at max(pos_i, pos_j), ends at min(pos_i + real_i, pos_j + real_j)
            m.Add(dd[i][a] >= mg).OnlyEnforceIf(fl.Not())
            m.Add(2 * dd[i][a] >= d[i][a] + mg).OnlyEnforceIf(fl.Not())
            lo, hi = [fl], [fl]
            for j, s in patches:
                left = m.NewBoolVar(f"cl{a}_{i}_{j}")
                m.Add(2 * pos[j] + mg <= 2 * pos[i] + dd[i][a]).OnlyEnforceIf(left)
                m.AddImplication(left, s)
                right = m.NewBoolVar(f"cr{a}_{i}_{j}")
                m.Add(2 * pos[i] + d[i][a] + mg <= 2 * (pos[j] + dd[j][a])).OnlyEnforceIf(right)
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
                groups.setdefault((it.orients, it.down, it.flat), []).append(i)
        for members in groups.values():
            for a, b in zip(members, members[1:]):
                self.m.Add(self.x[a] <= self.x[b])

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
        m = self.m
        pos = {}
        for i, (bools, ors) in enumerate(self.obool):
            k, (xi, yi, zi) = sol.layout[i]
            if k not in dict(ors):
                return  # the hint uses an orientation this box excludes: no hint
            pos[i] = (int(xi), int(yi), int(zi), dict(ors)[k], self.prob.items[i].down_of(k))
            m.AddHint(self.x[i], int(xi))
            m.AddHint(self.y[i], int(yi))
            m.AddHint(self.z[i], int(zi))
            for kk, b in bools:
                if b is not None:
                    m.AddHint(b, int(kk == k))
        p2 = 2 * self.prob.pad
        for (i, j), lits in self.rel.items():
            xi, yi, zi, di, _ = pos[i]
            xj, yj, zj, dj, _ = pos[j]
            vals = (
                xi + di[0] + p2 <= xj,
                xj + dj[0] + p2 <= xi,
                yi + di[1] + p2 <= yj,
                yj + dj[1] + p2 <= yi,
                zi + di[2] <= zj,
                zj + dj[2] <= zi,
            )
            for lit, v in zip(lits, vals):
                m.AddHint(lit, int(v))
        if self.prob.support:
            for i, fl in enumerate(self.floor):
                m.AddHint(fl, int(pos[i][2] == 0))
            for (i, j), s in self.sup.items():
                xi, yi, zi, di, ni = pos[i]
                xj, yj, zj, dj, nj = pos[j]
                v = (
                    zi == zj + dj[2]
                    and self.prob.items[j].flat_of(sol.layout[j][0])
                    and min(xi + ni[0], xj + nj[0]) - max(xi, xj) >= 1
                    and min(yi + ni[1], yj + nj[1]) - max(yi, yj) >= 1
                )
                m.AddHint(s, int(v))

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


@register
class CpSatBackend(SolverBackend):
    """Exact CP-SAT model: orientation literals, six relative-position literals per pair."""

    name = "cpsat"
    description = "OR-Tools CP-SAT on an integer grid (default)"
    capabilities = Capabilities(soft_preferences=True, min_volume=True, explain_conflicts=True)
    requires = "ortools"
    extra = "cpsat"

    def _status_map(self, cp: Any) -> dict[int, Status]:
        return {
            cp.OPTIMAL: Status.OPTIMAL,
            cp.FEASIBLE: Status.FEASIBLE,
            cp.INFEASIBLE: Status.INFEASIBLE,
            cp.UNKNOWN: Status.UNKNOWN,
        }

    def _solver(self, cp: Any, prob: Problem, seconds: float, workers: int | None = None) -> Any:
        solver = cp.CpSolver()
        solver.parameters.max_time_in_seconds = max(0.01, seconds)
        solver.parameters.num_workers = workers or _threads(prob.scene.settings.threads)
        if prob.scene.settings.deterministic:
            solver.parameters.num_workers = 1
            solver.parameters.max_deterministic_time = max(0.01, seconds)
            solver.parameters.max_time_in_seconds = deterministic_safety_net(seconds)
        solver.parameters.random_seed = prob.scene.settings.seed
        return solver

    def _solve(self, cp: Any, prob: Problem, solver: Any, model: Any) -> int:
        """``solver.Solve(model)``; a deterministic solve that the wall clock ended (not its
        work budget) is an error, because its outcome would depend on the machine's load."""
        code = solver.Solve(model)
        if prob.scene.settings.deterministic and code in (cp.FEASIBLE, cp.UNKNOWN):
            work, budget = solver.response_proto.deterministic_time, solver.parameters.max_deterministic_time
            if work < budget:
                raise SolverError(
                    f"a deterministic CP-SAT solve was stopped by its wall-clock safety net after "
                    f"{solver.wall_time:.1f} s with {work:.3f} of {budget:.3f} deterministic seconds "
                    "done: the result would depend on the machine; raise the limit or plan without "
                    "deterministic mode"
                )
        return int(code)

    def solve_box(
        self, prob: Problem, box: GridBox, seconds: float, hint: Solution | None = None
    ) -> tuple[Status, Solution | None]:
        """Solve in one container."""
        from ortools.sat.python import cp_model as cp

        if not prob.plausible(box):
            return Status.INFEASIBLE, None
        t0 = time.perf_counter()
        deadline = None if prob.scene.settings.deterministic else t0 + seconds
        b = _Builder(cp, prob, box, deadline=deadline)
        if b.trivially_infeasible:
            return Status.INFEASIBLE, None
        if b.out_of_time:  # building alone used the limit: plan() keeps the heuristic layout
            return Status.UNKNOWN, None
        if hint is not None and hint.box_id == box.id:
            b.add_hint(hint)
        status, solver = self._run(cp, prob, b, seconds, t0)
        return status, (b.solution(solver) if status.has_solution else None)

    def _run(
        self, cp: Any, prob: Problem, b: _Builder, seconds: float, built_from: float
    ) -> tuple[Status, Any]:
        """Solve a built model; building it (since ``built_from``) counts against ``seconds``
        unless solves are deterministic."""
        if not prob.scene.settings.deterministic:
            seconds -= time.perf_counter() - built_from
        solver = self._solver(cp, prob, seconds)
        code = self._solve(cp, prob, solver, b.m)
        if code == cp.MODEL_INVALID:
            raise SolverError(f"CP-SAT rejected the model: {b.m.Validate()}")
        return self._status_map(cp)[code], solver

    def min_volume(
        self,
        prob: Problem,
        box: GridBox,
        seconds: float,
        hint: Solution | None = None,
        max_volume: int | None = None,
        keep_preferences: bool = False,
    ) -> tuple[Status, Solution | None, tuple[int, int, int] | None]:
        """Smallest-volume box inside ``box`` (every side may shrink on its own) that holds
        every item: (status, a packing, the box's sides in grid units). The volume is the
        product of the three extents (CP-SAT multiplication constraints); ``optimal`` proves
        that no box within ``box`` has a smaller volume. ``max_volume`` (grid units^3) asks
        for at most that volume; ``keep_preferences`` treats the soft preferences as hard."""
        from ortools.sat.python import cp_model as cp

        if not prob.plausible(box):
            return Status.INFEASIBLE, None, None
        t0 = time.perf_counter()
        b = _Builder(cp, prob, box, objective="none")
        if b.trivially_infeasible:
            return Status.INFEASIBLE, None, None
        m = b.m
        ext = [b.extent(a) for a in range(3)]
        L, W, H = box.dims
        area = m.NewIntVar(0, L * W, "area")
        m.AddMultiplicationEquality(area, [ext[0], ext[1]])
        vol = m.NewIntVar(0, L * W * H, "volume")
        m.AddMultiplicationEquality(vol, [area, ext[2]])
        m.Add(vol >= sum(it.volume for it in prob.items))
        if max_volume is not None:
            m.Add(vol <= max_volume)
        if keep_preferences:
            b.forbid_reversed()
        m.Minimize(vol)
        if hint is not None and hint.box_id == box.id:
            b.add_hint(hint)
        status, solver = self._run(cp, prob, b, seconds, t0)
        if not status.has_solution:
            return status, None, None
        sides = (int(solver.Value(ext[0])), int(solver.Value(ext[1])), int(solver.Value(ext[2])))
        return status, b.solution(solver), sides

    def solve(self, prob: Problem, time_limit: float, hint: Solution | None = None) -> SolveResult:
        deadline = time.perf_counter() + time_limit
        per_box: dict[str, Status] = {}
        best: tuple[Status, Solution] | None = None
        all_cheaper_proven = True
        calls = 0
        ranks = sorted({b.rank for b in prob.boxes})
        for rank in ranks:
            group_proven = True
            for box in (b for b in prob.boxes if b.rank == rank):
                left = deadline - time.perf_counter()
                if prob.scene.settings.deterministic:
                    left = time_limit  # a work budget per box, whatever the clock says
                if left <= 0:
                    per_box.setdefault(box.id, Status.UNKNOWN)
                    group_proven = False
                    continue
                status, sol = self.solve_box(prob, box, left, hint)
                calls += 1
                per_box[box.id] = status
                if status is not Status.INFEASIBLE and status is not Status.OPTIMAL:
                    group_proven = False
                if sol is not None and (best is None or sol.sum_z() < best[1].sum_z()):
                    best = (status, sol)
            if best is not None:
                optimal = all_cheaper_proven and group_proven
                return SolveResult(
                    Status.OPTIMAL if optimal else Status.FEASIBLE, best[1], "", per_box, calls
                )
            all_cheaper_proven = all_cheaper_proven and group_proven
        status = Status.INFEASIBLE if all_cheaper_proven else Status.UNKNOWN
        return SolveResult(status, None, "", per_box, calls)

    def conflict(self, prob: Problem, box: GridBox, seconds: float) -> list[ConstraintKey] | None:
        """A small set of constraints that is infeasible in ``box`` (deletion-filtered core).

        Returns [] if the box is infeasible even without constraints, None if undecided.
        """
        from ortools.sat.python import cp_model as cp

        deadline = time.perf_counter() + seconds
        b = _Builder(cp, prob, box, assume=True)
        if b.trivially_infeasible:
            return []
        keys = list(b.assumption)
        lits = [b.assumption[k] for k in keys]
        b.m.AddAssumptions(lits)
        solver = self._solver(cp, prob, seconds, workers=1)
        code = self._solve(cp, prob, solver, b.m)
        if code != cp.INFEASIBLE:
            return None
        core_idx = {v.Index() for v in lits}
        core = [
            k
            for k, lit in zip(keys, lits)
            if lit.Index() in set(solver.SufficientAssumptionsForInfeasibility()) & core_idx
        ]
        # deletion filter: drop every constraint whose removal keeps the core infeasible
        # (deterministic: each trial gets the full work budget, the clock never cuts it short)
        deterministic = prob.scene.settings.deterministic
        i = 0
        while i < len(core):
            left = seconds if deterministic else deadline - time.perf_counter()
            if left <= 0:
                break
            trial = core[:i] + core[i + 1 :]
            b.m.ClearAssumptions()
            b.m.AddAssumptions([b.assumption[k] for k in trial])
            if self._solve(cp, prob, self._solver(cp, prob, left, workers=1), b.m) == cp.INFEASIBLE:
                core = trial
            else:
                i += 1
        return core
