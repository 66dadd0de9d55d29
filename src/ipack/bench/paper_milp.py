"""The paper's MILP exactly as written, on SCIP: the reference every speed claim compares with.

Planning step of the paper (Sec. III-B), one container of fixed dims ``(W, D, H)``:

- continuous positions ``(x_i, y_i, z_i)`` of each item's min corner;
- orientation binaries: each item takes exactly one of its allowed 90-degree rotations, its
  placed extents are the binaries' linear combination;
- 1. every item lies fully inside the container;
- 2. no two bounding boxes overlap: six relative-position binaries per pair (left, right,
  behind, in front, below, above), each a big-M inequality with M the container side, at
  least one true;
- 3. for ``(i, j)`` in ``F`` (placing ``j`` on ``i`` could damage ``i``: ipack's
  ``no_stack_on`` with bottom ``i``, top ``j``) overlapping footprints put ``i`` above ``j``:
  the literal "``i`` below ``j``" is dropped from the pair's disjunction;
- contact avoidance (``no_contact``): the pair keeps the gap on every side, by a second
  six-literal disjunction with the gap added;
- the 5 mm collision padding (``settings.padding``) and the restricted orientations
  (``allowed_orientations``) of the hardware mode when the scene asks for them;
- objective: minimise the summed vertical positions, returning the best incumbent at the
  time limit.

Nothing is added: no support constraint, no symmetry breaking, no grid, no hint. Lengths are
modelled in millimetres (a unit change only, for SCIP's tolerances); positions stay
continuous. The plan is validated against the paper's own rules (support off).
"""

from __future__ import annotations

import time
from typing import Any

from ipack.model import Placement, Plan, Scene, Status
from ipack.model.orientation import placed_dims
from ipack.solve.api import ordered_placements
from ipack.verify import validate

#: metres -> model units
SCALE = 1000.0


def paper_scene(scene: Scene) -> Scene:
    """The scene under the paper's rules: no support requirement (the paper states none)."""
    return scene.with_settings(support=False)


class _Model:
    """The MILP of ``scene`` in its first container, built with PySCIPOpt."""

    def __init__(self, scene: Scene, time_limit: float):
        from pyscipopt import Model, quicksum

        self.scene, self.q = scene, quicksum
        box = scene.containers[0]
        self.W, self.D, self.H = (v * SCALE for v in box.dims)
        self.pad = scene.settings.padding * SCALE
        m = self.m = Model("paper-milp")
        m.hideOutput()
        m.setParam("limits/time", max(0.01, time_limit))
        m.setParam("randomization/randomseedshift", scene.settings.seed)
        self.x: list[Any] = []
        self.y: list[Any] = []
        self.z: list[Any] = []
        self.d: list[list[Any]] = []
        self.o: list[list[tuple[int, Any]]] = []
        for i, it in enumerate(scene.items):
            self._item(i, it.dims, scene.allowed_orientations(it))
        idx = {it.id: k for k, it in enumerate(scene.items)}
        f_set = {(idx[c.bottom], idx[c.top]) for c in scene.constraints.no_stack_on}
        for i in range(len(scene.items)):
            for j in range(i + 1, len(scene.items)):
                # (i, j) in F: i may not lie below j; (j, i) in F: j may not lie below i
                drop = (False, False, False, False, (i, j) in f_set, (j, i) in f_set)
                self._disjunction(i, j, 2 * self.pad, 0.0, drop)
        for c in scene.constraints.no_contact:
            i, j = sorted((idx[c.a], idx[c.b]))
            gap = c.gap * SCALE
            self._disjunction(i, j, max(gap, 2 * self.pad), gap, (False,) * 6)
        m.setObjective(quicksum(self.z), "minimize")

    def _item(self, i: int, dims: tuple[float, float, float], allowed: tuple[int, ...]) -> None:
        m, q, p = self.m, self.q, self.pad
        seen: dict[tuple[float, ...], int] = {}
        for k in allowed:
            seen.setdefault(tuple(v * SCALE for v in placed_dims(dims, k)), k)
        ob = [(k, m.addVar(vtype="B", name=f"o{i}_{k}")) for k in seen.values()]
        m.addCons(q(v for _, v in ob) == 1)
        ext = [q(v * dd[a] for (_, v), dd in zip(ob, seen)) for a in range(3)]
        x = m.addVar(lb=p, ub=self.W, name=f"x{i}")
        y = m.addVar(lb=p, ub=self.D, name=f"y{i}")
        z = m.addVar(lb=0.0, ub=self.H, name=f"z{i}")
        m.addCons(x + ext[0] <= self.W - p)  # 1. inside the container
        m.addCons(y + ext[1] <= self.D - p)
        m.addCons(z + ext[2] <= self.H)
        self.x.append(x)
        self.y.append(y)
        self.z.append(z)
        self.d.append(ext)
        self.o.append(ob)

    def _disjunction(self, i: int, j: int, side: float, zgap: float, drop: tuple[bool, ...]) -> None:
        """2. (and 3.): at least one relative position holds, each by a big-M inequality."""
        m, x, y, z, d = self.m, self.x, self.y, self.z, self.d
        rows = (
            (x[i] + d[i][0] + side - x[j], self.W + side),
            (x[j] + d[j][0] + side - x[i], self.W + side),
            (y[i] + d[i][1] + side - y[j], self.D + side),
            (y[j] + d[j][1] + side - y[i], self.D + side),
            (z[i] + d[i][2] + zgap - z[j], self.H + zgap),
            (z[j] + d[j][2] + zgap - z[i], self.H + zgap),
        )
        lits = []
        for s, ((expr, big), off) in enumerate(zip(rows, drop)):
            if off:
                continue
            b = m.addVar(vtype="B", name=f"r{i}_{j}_{s}_{side:g}")
            m.addCons(expr <= big * (1 - b))
            lits.append(b)
        m.addCons(self.q(lits) >= 1)

    def placements(self) -> list[Placement]:
        m, sol = self.m, self.m.getBestSol()
        box = self.scene.containers[0]
        rows = []
        for i, it in enumerate(self.scene.items):
            k = max(self.o[i], key=lambda kv: m.getSolVal(sol, kv[1]))[0]
            dims = placed_dims(it.dims, k)
            pos = tuple(max(0.0, m.getSolVal(sol, v[i]) / SCALE) for v in (self.x, self.y, self.z))
            rows.append((it.id, pos, dims, k))
        return list(ordered_placements(self.scene, box.id, rows))


def paper_milp_plan(scene: Scene, time_limit: float | None = None) -> Plan:
    """Solve the paper's MILP for ``scene`` in its first container (SCIP, the scene's time
    limit unless given) and validate the result under the paper's rules. A plan the
    validator rejects comes back as ``unknown`` with the reasons, never as a packing."""
    from ipack.solve.scip import ScipBackend

    ScipBackend.import_solver()  # one clear line when pyscipopt is missing
    scene = paper_scene(scene)
    t0 = time.perf_counter()
    mdl = _Model(scene, time_limit if time_limit is not None else scene.settings.time_limit)
    mdl.m.optimize()
    raw = mdl.m.getStatus()
    took = time.perf_counter() - t0
    if mdl.m.getNSols() == 0:
        status = Status.INFEASIBLE if raw == "infeasible" else Status.UNKNOWN
        plan = Plan(status=status, solver="paper-milp", constraints=scene.constraints, message=raw)
        plan.timings.solve_s = plan.timings.total_s = took
        return plan
    box = scene.containers[0]
    plan = Plan(
        status=Status.OPTIMAL if raw == "optimal" else Status.FEASIBLE,
        solver="paper-milp",
        container_id=box.id,
        container_dims=box.dims,
        placements=tuple(mdl.placements()),
        constraints=scene.constraints,
        message=f"SCIP status '{raw}'",
    )
    plan.timings.solve_s = plan.timings.total_s = took
    rep = validate(scene, plan)
    if not rep.ok:
        return Plan(
            status=Status.UNKNOWN,
            solver="paper-milp",
            constraints=scene.constraints,
            message=f"SCIP's plan failed validation: {rep.summary()}",
        )
    return plan.model_copy(update={"validated": True})
