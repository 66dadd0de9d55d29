"""PySCIPOpt MILP backend: the paper's formulation.

Continuous positions, orientation binaries, pairwise big-M non-overlap with six
relative-position binaries, F forbids "top above bottom" while footprints overlap, and the
choice among K containers by binaries with big-M relaxation of the unchosen ones. Lengths are
in grid units (the same conservatively rounded dims the CP-SAT backend uses), positions are
continuous. Support is linear, hence stricter than CP-SAT's: one flat top carries each item
(no bridging) and the patch covers sqrt(min_support) of each side (capability ``bridging``
False); the load-path rule is exact but for padded side-by-side neighbours of a carried top
(stricter). Every plan meets the common rule the validator checks.
"""

from __future__ import annotations

import math
from typing import Any

from ipack.errors import SolverError
from ipack.model import Status
from ipack.solve.base import Capabilities, Solution, SolverBackend, SolveResult
from ipack.solve.problem import GridBox, GridItem, Problem
from ipack.solve.registry import register

#: Every status SCIP reports (``Model.getStatus``): a proof, or a limit / interruption whose
#: outcome is ``feasible`` with an incumbent and ``unknown`` without one (None here).
_STATUS: dict[str, Status | None] = {
    "optimal": Status.OPTIMAL,
    "infeasible": Status.INFEASIBLE,
    # every variable is bounded: "infeasible or unbounded" can only be infeasible
    "inforunbd": Status.INFEASIBLE,
    **dict.fromkeys(
        (
            "timelimit",
            "nodelimit",
            "totalnodelimit",
            "stallnodelimit",
            "gaplimit",
            "memlimit",
            "sollimit",
            "bestsollimit",
            "restartlimit",
            "primallimit",
            "duallimit",
            "userinterrupt",
            "terminate",
            "unknown",
        )
    ),
}


def scip_status(raw: str, has_solution: bool) -> Status:
    """ipack's status for SCIP's ``raw`` status; an unbounded model (a formulation error: every
    variable is bounded) or a status SCIP did not document is a SolverError naming it."""
    if raw == "unbounded":
        raise SolverError("SCIP reports the model unbounded: a formulation error (every variable is bounded)")
    if raw not in _STATUS:
        raise SolverError(f"SCIP ended with status '{raw}', which ipack cannot interpret")
    status = _STATUS[raw]
    if status is None:
        return Status.FEASIBLE if has_solution else Status.UNKNOWN
    return status


def _snap(v: float) -> float:
    r = round(v)
    return float(r) if abs(v - r) < 1e-6 else float(v)


class _MilpModel:
    """The paper's big-M MILP of ``prob`` over the candidate ``boxes``, built into SCIP model ``m``."""

    def __init__(self, m: Any, prob: Problem, boxes: list[GridBox]):
        from pyscipopt import quicksum

        self.m, self.prob, self.boxes = m, prob, boxes
        self.Lm, self.Wm, self.Hm = (max(b.dims[a] for b in boxes) for a in range(3))
        self.u = {b.id: m.addVar(vtype="B", name=f"u_{b.id}") for b in boxes}
        m.addCons(quicksum(self.u.values()) == 1)
        self.x: list[Any] = []
        self.y: list[Any] = []
        self.z: list[Any] = []
        self.d: list[list[Any]] = []  # placed dims (rounded up), linear in the orientation binaries
        self.dn: list[list[Any]] = []  # placed dims rounded down
        self.obin: list[tuple[list[tuple[int, Any]], list[Any]]] = []  # (orientation binaries, orients)
        for i, it in enumerate(prob.items):
            self._add_item(i, it)
        self.stack = set(prob.no_stack)
        self.contact: dict[tuple[int, int], list[int]] = {}
        for ia, ib, g in prob.no_contact:
            self.contact.setdefault((ia, ib), []).append(g)
        self.rel: dict[tuple[int, int], list[Any]] = {}
        self.rvars: list[tuple[int, int, int, int, int, Any]] = []  # (i, j, side, zgap, relation, var)
        self.svars: dict[tuple[int, int], Any] = {}
        self.fvars: list[Any] = []
        p2 = 2 * prob.pad
        for i in range(prob.n):
            for j in range(i + 1, prob.n):
                # set F: (bottom i, top j) forbids "i below j"; (bottom j, top i) forbids "j below i"
                forbid = (False, False, False, False, (i, j) in self.stack, (j, i) in self.stack)
                self.rel[(i, j)] = self._relations(i, j, p2, 0, forbid)
                # a no-contact gap is its own disjunction: every relation may keep the gap (the
                # stacking rule is already stated above; forbidding "i below j" here as well
                # would also forbid i below j with a gap, beside it and clear of its footprint)
                for g in self.contact.get((i, j), []):
                    self._relations(i, j, max(g, p2), g, (False,) * 6)
        if prob.support:
            self._support()

    def _add_item(self, i: int, it: GridItem) -> None:
        """Item ``i``'s orientation binaries, dims and positions; only the chosen box binds."""
        from pyscipopt import quicksum

        m, boxes, u = self.m, self.boxes, self.u
        Lm, Wm, Hm = self.Lm, self.Wm, self.Hm
        p, p2 = self.prob.pad, 2 * self.prob.pad
        ors = [
            (k, dd)
            for k, dd in it.orients
            if any(dd[0] + p2 <= b.dims[0] and dd[1] + p2 <= b.dims[1] and dd[2] <= b.dims[2] for b in boxes)
        ]
        ob = [(k, m.addVar(vtype="B", name=f"o{i}_{k}")) for k, _ in ors]
        m.addCons(quicksum(v for _, v in ob) == 1)
        dims = [quicksum(v * dd[a] for (_, v), (_, dd) in zip(ob, ors)) for a in range(3)]
        down = [quicksum(v * it.down_of(k)[a] for k, v in ob) for a in range(3)]
        xi = m.addVar(lb=p, ub=Lm, name=f"x{i}")
        yi = m.addVar(lb=p, ub=Wm, name=f"y{i}")
        zi = m.addVar(lb=0, ub=Hm, name=f"z{i}")
        for b in boxes:  # big-M: only the chosen container binds
            m.addCons(xi + dims[0] <= b.dims[0] - p + (Lm + p) * (1 - u[b.id]))
            m.addCons(yi + dims[1] <= b.dims[1] - p + (Wm + p) * (1 - u[b.id]))
            m.addCons(zi + dims[2] <= b.dims[2] + Hm * (1 - u[b.id]))
        self.x.append(xi)
        self.y.append(yi)
        self.z.append(zi)
        self.d.append(dims)
        self.dn.append(down)
        self.obin.append((ob, ors))

    def _relations(self, i: int, j: int, side: int, zg: int, forbid: tuple[bool, ...]) -> list[Any]:
        """Relative-position binaries of pair (i, j) with clearances (those in ``forbid`` left out)."""
        from pyscipopt import quicksum

        m, x, y, z, d = self.m, self.x, self.y, self.z, self.d
        Lm, Wm, Hm = self.Lm, self.Wm, self.Hm
        spec = (
            (x[i] + d[i][0] + side - x[j], Lm + side),
            (x[j] + d[j][0] + side - x[i], Lm + side),
            (y[i] + d[i][1] + side - y[j], Wm + side),
            (y[j] + d[j][1] + side - y[i], Wm + side),
            (z[i] + d[i][2] + zg - z[j], Hm + zg),
            (z[j] + d[j][2] + zg - z[i], Hm + zg),
        )
        lits = []
        for s, ((expr, big), off) in enumerate(zip(spec, forbid)):
            if off:
                continue
            v = m.addVar(vtype="B", name=f"r{i}_{j}_{s}_{side}_{zg}")
            m.addCons(expr <= big * (1 - v))
            lits.append((s, v))
            self.rvars.append((i, j, side, zg, s, v))
        m.addCons(quicksum(v for _, v in lits) >= 1)
        return lits

    def _support(self) -> None:
        """One flat top carries i: patch sides >= sqrt(min_support) of i's sides (a linear,
        stricter form of the area rule; bridging needs products: CP-SAT has it)."""
        from pyscipopt import quicksum

        m, z, prob, n = self.m, self.z, self.prob, self.prob.n
        r = math.ceil(math.sqrt(prob.min_support) * 1e6) / 1e6
        big = 2 * (self.Lm + self.Wm + self.Hm)
        for i in range(n):
            fl = m.addVar(vtype="B", name=f"floor{i}")
            self.fvars.append(fl)
            m.addCons(z[i] <= self.Hm * (1 - fl))
            lits = [fl]
            for j in range(n):
                pair = (min(i, j), max(i, j))
                if j == i or (j, i) in self.stack or any(g > 0 for g in self.contact.get(pair, [])):
                    continue
                flat = [v for k, v in self.obin[j][0] if prob.items[j].flat_of(k)]
                if not flat:
                    continue
                s = m.addVar(vtype="B", name=f"sup{i}_{j}")
                m.addCons(s <= quicksum(flat))
                self._supported_by(i, j, s, r, big)
                lits.append(s)
                self.svars[(i, j)] = s
            m.addCons(quicksum(lits) >= 1)
        self._load_path(big)

    def _load_path(self, big: float) -> None:
        """The load-path rule (``ipack.verify.load_path``): where j stands on a top, every item
        touching j's top from above keeps its patch inside the rectangle ``[lo, hi]`` that j's
        supporters' (inset) tops bound, and a rolling j lies wholly inside it. The touch binary
        is forced by the geometry (no side-by-side relation, i not below j nor two grid steps
        above its top), so a support binary left at 0 does not escape the rule; side by side
        uses the padded relations, which is stricter where padding is positive."""
        from pyscipopt import quicksum

        m, prob, d, dn = self.m, self.prob, self.d, self.dn
        sups: dict[int, list[tuple[int, Any]]] = {}
        for (i, j), s in self.svars.items():
            sups.setdefault(i, []).append((j, s))
        for j, it in enumerate(prob.items):
            ob = self.obin[j][0]
            rolls = [v for k, v in ob if it.roll_of(k)]
            flat = [v for k, v in ob if it.flat_of(k)]
            if j not in sups or not (rolls or flat):
                continue
            fl = self.fvars[j]
            touches = self._touches(j, flat, big) if flat else []
            for a, pos in ((0, self.x), (1, self.y)):
                lo = m.addVar(lb=-big, ub=big, name=f"slo{a}_{j}")
                hi = m.addVar(lb=-big, ub=big, name=f"shi{a}_{j}")
                for k, s in sups[j]:
                    c = quicksum(v * prob.items[k].inset_of(kk)[a] for kk, v in self.obin[k][0])
                    m.addCons(lo >= pos[k] + c - big * (1 - s))
                    m.addCons(hi <= pos[k] + dn[k][a] - c + big * (1 - s))
                if rolls:
                    r = quicksum(rolls)
                    m.addCons(pos[j] >= lo - big * (1 - r) - big * fl)
                    m.addCons(pos[j] + d[j][a] <= hi + big * (1 - r) + big * fl)
                if touches:
                    e_lo = m.addVar(vtype="B", name=f"el{a}_{j}")
                    m.addCons(pos[j] >= lo - big * (1 - e_lo))
                    e_hi = m.addVar(vtype="B", name=f"eh{a}_{j}")
                    m.addCons(pos[j] + d[j][a] <= hi + big * (1 - e_hi))
                    for i, t in touches:
                        m.addCons(pos[i] >= lo - big * (1 - t) - big * e_lo - big * fl)
                        m.addCons(pos[i] + d[i][a] <= hi + big * (1 - t) + big * e_hi + big * fl)

    def _touches(self, j: int, flat: list[Any], big: float) -> list[tuple[int, Any]]:
        """(i, t) for every other item i: t is 1 whenever i may rest on j's flat top."""
        from pyscipopt import quicksum

        m, z, d = self.m, self.z, self.d
        out = []
        for i in range(self.prob.n):
            if i == j:
                continue
            rel = dict(self.rel[(min(i, j), max(i, j))])
            below = 4 if i < j else 5  # i below j
            wit = [v for s, v in rel.items() if s < 4 or s == below]
            far = m.addVar(vtype="B", name=f"far{i}_{j}")
            m.addCons(z[i] >= z[j] + d[j][2] + 2 - big * (1 - far))
            t = m.addVar(vtype="B", name=f"touch{i}_{j}")
            m.addCons(t + quicksum(wit) + far + (1 - quicksum(flat)) >= 1)
            out.append((i, t))
        return out

    def _supported_by(self, i: int, j: int, s: Any, r: float, big: float) -> None:
        """With ``s``: i rests on j's top, the patch covers ``r`` of each side, centre inside."""
        m, x, y, z, d, dn = self.m, self.x, self.y, self.z, self.d, self.dn
        m.addCons(z[i] - z[j] - d[j][2] <= big * (1 - s))
        m.addCons(z[j] + d[j][2] - z[i] <= big * (1 - s))
        for a, pos in ((0, x), (1, y)):
            need = r * d[i][a]
            m.addCons(need - (pos[i] + dn[i][a] - pos[j]) <= big * (1 - s))
            m.addCons(need - (pos[j] + dn[j][a] - pos[i]) <= big * (1 - s))
            m.addCons(need - dn[j][a] <= big * (1 - s))
            m.addCons(need - dn[i][a] <= big * (1 - s))
        if self.prob.centre_rule or self.prob.items[j].round_top:
            # real centre of i over j's real footprint (a round top: the rectangle inscribed
            # in it), margin inside
            from pyscipopt import quicksum

            mg = 2 * self.prob.margin
            ob = self.obin[j][0]
            cx, cy = (quicksum(v * self.prob.items[j].inset_of(k)[a] for k, v in ob) for a in (0, 1))
            m.addCons(2 * (x[j] + cx) + mg - 2 * x[i] - dn[i][0] <= big * (1 - s))
            m.addCons(2 * x[i] + d[i][0] - 2 * (x[j] + dn[j][0] - cx) + mg <= big * (1 - s))
            m.addCons(2 * (y[j] + cy) + mg - 2 * y[i] - dn[i][1] <= big * (1 - s))
            m.addCons(2 * y[i] + d[i][1] - 2 * (y[j] + dn[j][1] - cy) + mg <= big * (1 - s))
            m.addCons(mg + d[i][0] - 2 * dn[i][0] <= big * (1 - s))
            m.addCons(mg + d[i][1] - 2 * dn[i][1] <= big * (1 - s))

    def set_objective(self) -> None:
        """Cheapest container class first, then (``sum_z``) items low; feasibility only otherwise."""
        from pyscipopt import quicksum

        m, boxes, u = self.m, self.boxes, self.u
        weight = self.prob.n * self.Hm + 1
        low = self.prob.scene.settings.objective == "sum_z"
        m.setObjective(
            weight * quicksum(b.rank * u[b.id] for b in boxes) + (quicksum(self.z) if low else 0), "minimize"
        )
        if not low and len({b.rank for b in boxes}) == 1:
            m.setParam("limits/solutions", 1)  # feasibility only: the first packing will do

    def add_hint(self, hint: Solution) -> None:
        """``hint`` as a complete start solution (box, orientations, positions, binaries)."""
        m = self.m
        sol = m.createPartialSol()
        for b in self.boxes:
            m.setSolVal(sol, self.u[b.id], float(b.id == hint.box_id))
        for i, (ob, _) in enumerate(self.obin):
            k, (hx, hy, hz) = hint.layout[i]
            for kk, v in ob:
                m.setSolVal(sol, v, float(kk == k))
            m.setSolVal(sol, self.x[i], hx)
            m.setSolVal(sol, self.y[i], hy)
            m.setSolVal(sol, self.z[i], hz)
        for var, val in _hint_values(self.prob, hint, self.rvars, self.svars, self.fvars):
            m.setSolVal(sol, var, val)
        m.addSol(sol)

    def solution(self) -> Solution:
        """The best solution found: the chosen box and every item's orientation and position."""
        m = self.m
        best = m.getBestSol()
        box = max(self.boxes, key=lambda b: m.getSolVal(best, self.u[b.id]))
        layout = {}
        for i, (ob, _) in enumerate(self.obin):
            k = max(ob, key=lambda kv: m.getSolVal(best, kv[1]))[0]
            layout[i] = (
                k,
                (
                    _snap(m.getSolVal(best, self.x[i])),
                    _snap(m.getSolVal(best, self.y[i])),
                    _snap(m.getSolVal(best, self.z[i])),
                ),
            )
        return Solution(box.id, layout)


@register
class ScipBackend(SolverBackend):
    """MILP solved by SCIP, one model over all K candidate containers."""

    name = "scip"
    description = "PySCIPOpt MILP, the paper's big-M formulation"
    capabilities = Capabilities(bridging=False)
    requires = "pyscipopt"
    extra = "scip"

    def solve(self, prob: Problem, time_limit: float, hint: Solution | None = None) -> SolveResult:
        from pyscipopt import Model

        boxes = [b for b in prob.boxes if prob.plausible(b)]
        per_box = {b.id: Status.INFEASIBLE for b in prob.boxes if b not in boxes}
        if not boxes:
            return SolveResult(Status.INFEASIBLE, None, "no container can hold the items", per_box, 0)
        m = Model("ipack")
        m.hideOutput()
        m.setParam("limits/time", max(0.01, time_limit))
        m.setParam("randomization/randomseedshift", prob.scene.settings.seed)
        m.setParam("numerics/feastol", 1e-7)
        model = _MilpModel(m, prob, boxes)
        model.set_objective()
        if hint is not None and hint.box_id in model.u:
            model.add_hint(hint)
        m.optimize()
        raw = m.getStatus()
        has = m.getNSols() > 0
        status = scip_status(raw, has)
        if status is Status.INFEASIBLE or not has:
            for b in boxes:
                per_box[b.id] = status
            return SolveResult(status, None, f"SCIP status '{raw}'", per_box, 1)
        sol = model.solution()
        per_box[sol.box_id] = status
        return SolveResult(status, sol, f"SCIP status '{raw}'", per_box, 1)


def _hint_values(
    prob: Problem,
    hint: Solution,
    rvars: list[tuple[int, int, int, int, int, Any]],
    svars: dict[tuple[int, int], Any],
    fvars: list[Any],
) -> list[tuple[Any, float]]:
    """Values of the relation and support binaries under ``hint``, so that SCIP gets a
    complete start (items the hint bridges keep their support binaries open)."""
    pos, up, dn = {}, {}, {}
    for i, it in enumerate(prob.items):
        k, p = hint.layout[i]
        ors = dict(it.orients)
        if k not in ors:
            return []
        pos[i], up[i], dn[i] = p, ors[k], it.down_of(k)
    out: list[tuple[Any, float]] = []
    for i, j, side, zg, s, v in rvars:
        a, lo, hi = s // 2, (i, j)[s % 2], (j, i)[s % 2]
        gap = side if a < 2 else zg
        out.append((v, float(pos[lo][a] + up[lo][a] + gap <= pos[hi][a] + 1e-9)))
    r = math.sqrt(prob.min_support)
    for i, fl in enumerate(fvars):
        on_floor = pos[i][2] == 0
        held = {
            j: all(
                min(pos[i][a] + dn[i][a], pos[j][a] + dn[j][a]) - max(pos[i][a], pos[j][a]) >= r * up[i][a]
                for a in (0, 1)
            )
            and pos[i][2] == pos[j][2] + up[j][2]
            and prob.items[j].flat_of(hint.layout[j][0])
            for (ii, j) in svars
            if ii == i
        }
        if not on_floor and not any(held.values()):
            continue
        out.append((fl, float(on_floor)))
        out += [(svars[(i, j)], float(h and not on_floor)) for j, h in held.items()]
    return out
