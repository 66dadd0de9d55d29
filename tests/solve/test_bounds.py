"""Cheap proofs of a box check: each bound decides its own case, none contradicts CP-SAT."""

import numpy as np
import pytest

from ipack import Container, Item, NoContact, Scene, Status
from ipack.errors import ItemFitError
from ipack.model import Constraints
from ipack.solve.bounds import heuristic_packing, infeasible_reason
from ipack.solve.cpsat import CpSatBackend
from ipack.solve.minbox import _validated_plan, settle_box
from ipack.solve.problem import GridBox, build_problem, to_grid_down
from tests.conftest import cubes


def _reason(items, box, cons=Constraints(), **settings):
    """The bound deciding ``box`` (metres) for a problem built in a 1 m cube."""
    sc = Scene(items=items, containers=[Container(id="b", dims=(1, 1, 1))], constraints=cons)
    prob = build_problem(sc.with_settings(**settings) if settings else sc)
    g = prob.grid
    return infeasible_reason(prob, GridBox("b", tuple(to_grid_down(v, g) for v in box), 0.0, 0))


def _cube(k, s, **kw):
    return Item(id=f"c{k}", dims=(s, s, s), **kw)


def test_volume_bound():
    assert _reason([_cube(k, 0.1) for k in range(9)], (0.2, 0.2, 0.2)) == "volume"
    assert _reason([_cube(k, 0.1) for k in range(8)], (0.2, 0.2, 0.2)) is None


def test_volume_bound_counts_the_padding():
    # 8 cubes of 9 cm: 0.9 of a 20 cm cube; with 1 cm padding each grows to 11 x 11 cm
    assert _reason([_cube(k, 0.09) for k in range(8)], (0.2, 0.2, 0.2)) is None
    assert _reason([_cube(k, 0.09) for k in range(8)], (0.2, 0.2, 0.2), padding=0.01) == "volume"


def test_largest_item_bound():
    assert _reason([Item(id="rod", dims=(0.3, 0.01, 0.01))], (0.2, 0.2, 0.2)) == "largest-item"


def test_area_bound_for_items_too_tall_to_stack():
    # 12 cm cubes: no two stack in 20 cm, and 6 x 144 cm^2 outgrow a 36 x 20 cm floor (any
    # two of them still fit side by side, so no pairwise bound applies)
    assert _reason([_cube(k, 0.12) for k in range(6)], (0.36, 0.2, 0.2)) == "area"
    assert _reason([_cube(k, 0.12) for k in range(5)], (0.36, 0.2, 0.2)) is None


def test_pairwise_bound():
    big = _cube(0, 0.15)
    small = Item(id="s", dims=(0.06, 0.06, 0.06))
    assert _reason([big, small], (0.2, 0.2, 0.2)) == "pairwise"
    assert _reason([big, Item(id="s", dims=(0.05, 0.05, 0.05))], (0.2, 0.2, 0.2)) is None


def test_pairwise_bound_keeps_contact_gaps():
    a, b = _cube("a", 0.1), _cube("b", 0.1)
    for gap, want in ((0.06, "pairwise"), (0.05, None)):
        cons = Constraints(no_contact=(NoContact(a=a.id, b=b.id, gap=gap),))
        assert _reason([a, b], (0.25, 0.1, 0.1), cons) == want


def test_bounds_never_contradict_cp_sat():
    """Seeded random instances near the edge: a bound's "infeasible" is CP-SAT's too, and
    a heuristic packing is a valid plan."""
    rng = np.random.default_rng(7)
    decided = 0
    for trial in range(25):
        n = int(rng.integers(2, 5))
        items = [Item(id=f"i{k}", dims=tuple(float(v) for v in rng.uniform(0.04, 0.14, 3))) for k in range(n)]
        box = tuple(float(v) for v in rng.uniform(0.1, 0.22, 3))
        sc = Scene(items=items, containers=[Container(id="minbox", dims=box)])
        sc = sc.with_settings(objective="none")
        try:
            prob = build_problem(sc)
        except ItemFitError:
            continue  # an item fits no orientation: the largest-item case, tested above
        why = infeasible_reason(prob, prob.boxes[0])
        status, _ = CpSatBackend().solve_box(prob, prob.boxes[0], 20)
        assert status is not Status.UNKNOWN
        if why is not None:
            decided += 1
            assert status is Status.INFEASIBLE, (trial, why)
        sol, how = heuristic_packing(prob, prob.boxes[0], tries=5, seed=trial)
        if sol is not None:
            assert status.has_solution
            _validated_plan(sc, box, prob, Status.FEASIBLE, sol, how)  # raises if invalid
    assert decided >= 3  # the bounds do decide some of them


def test_heuristic_packing_is_reproducible():
    sc = cubes(8, 0.1, (0.2, 0.2, 0.2))
    prob = build_problem(sc)
    sol, how = heuristic_packing(prob, prob.boxes[0])
    assert sol is not None and how == "greedy"
    a = heuristic_packing(prob, prob.boxes[0], tries=10, seed=3)
    assert a == heuristic_packing(prob, prob.boxes[0], tries=10, seed=3)


@pytest.mark.parametrize("side,status,by", [(0.19, "infeasible", "volume"), (0.2, "feasible", "greedy")])
def test_settle_box_without_the_solver(side, status, by):
    sc = cubes(8, 0.1, (1, 1, 1))
    st, plan, solved, why = settle_box(sc, (side, side, side), "cpsat", 5)
    assert st.value == status and why == by and not solved
    assert (plan is not None and plan.validated) == (status == "feasible")


def test_implied_constraints_never_change_the_verdict():
    """Seeded scenes of boxes, cans and round items on square and oblong floors near the edge
    (support and the load-path rule on): the CP-SAT model with its implied constraints, the
    stack heights and the swap and mirror symmetries gives the verdict of the rules alone, and
    its packing is a valid plan."""
    from ortools.sat.python import cp_model as cp

    from ipack.model import Shape
    from ipack.solve.cpsat_model import CpSatModel

    rng = np.random.default_rng(11)
    shapes = (Shape.BOX, Shape.CYLINDER, Shape.SPHERE)
    verdicts = set()
    for trial in range(16):
        n = int(rng.integers(3, 6))
        items = []
        for k in range(n):
            shape = shapes[int(rng.integers(0, 3))]
            a, b, c = (float(v) for v in rng.uniform(0.04, 0.1, 3))
            dims = (a, a, c) if shape is Shape.CYLINDER else (a, b, c)
            items.append(Item(id=f"i{k}", dims=dims, shape=shape))
        side = float(rng.uniform(0.11, 0.16))
        depth = side if trial % 2 == 0 else float(rng.uniform(0.09, 0.16))
        box = (side, depth, float(rng.uniform(0.1, 0.16)))
        sc = Scene(items=items, containers=[Container(id="minbox", dims=box)])
        sc = sc.with_settings(objective="none", support=True)
        try:
            prob = build_problem(sc)
        except ItemFitError:
            continue  # an item fits no orientation
        got = []
        for implied in (True, False):
            b = CpSatModel(cp, prob, prob.boxes[0], implied=implied)
            if b.trivially_infeasible:
                got.append("INFEASIBLE")
                continue
            solver = cp.CpSolver()
            solver.parameters.num_workers = 1
            solver.parameters.max_time_in_seconds = 60
            code = solver.Solve(b.m)
            got.append(solver.StatusName(code))
            if implied and code in (cp.OPTIMAL, cp.FEASIBLE):
                _validated_plan(sc, box, prob, Status.FEASIBLE, b.solution(solver), "cpsat")
        assert got[0] == got[1], (trial, got)
        verdicts.add(got[0])
    assert {"OPTIMAL", "INFEASIBLE"} <= verdicts  # both kinds of verdict were compared


def test_a_hint_is_turned_to_the_swap_symmetry():
    """On a square floor the pivot item is asked for x <= y; a hint with the pivot's x > y is
    given turned (x and y swapped, orientations quarter-turned), so it stays a solution."""
    from ortools.sat.python import cp_model as cp

    from ipack.solve.base import Solution
    from ipack.solve.cpsat_model import CpSatModel

    items = [Item(id="long", dims=(0.12, 0.05, 0.04)), Item(id="cube", dims=(0.04, 0.04, 0.04))]
    sc = Scene(items=items, containers=[Container(id="b", dims=(0.2, 0.2, 0.1))])
    prob = build_problem(sc.with_settings(objective="none"))
    b = CpSatModel(cp, prob, prob.boxes[0])
    assert b.pivot == 0  # the largest item
    k_long = next(k for k, d in prob.items[0].orients if d == (120, 50, 40))
    k_cube = prob.items[1].orients[0][0]
    # the long item along x at x = 30 > y = 10 (its centre in the low half of x and y): the
    # swap the symmetry excludes
    b.add_hint(Solution("b", {0: (k_long, (30.0, 10.0, 0.0)), 1: (k_cube, (0.0, 100.0, 0.0))}))
    hint = b.m.Proto().solution_hint
    vals = dict(zip(hint.vars, hint.values))
    assert (vals[b.x[0].Index()], vals[b.y[0].Index()]) == (10, 30)
    assert (vals[b.x[1].Index()], vals[b.y[1].Index()]) == (100, 0)
    solver = cp.CpSolver()
    solver.parameters.num_workers = 1
    assert solver.Solve(b.m) == cp.OPTIMAL
    sol = b.solution(solver)
    assert sol.layout[0][1][0] <= sol.layout[0][1][1]


@pytest.mark.parametrize("floor", [(0.2, 0.2), (0.2, 0.15)])
def test_a_hint_is_reflected_to_the_mirror_symmetry(floor):
    """The largest item's footprint centre lies in the low half of x and y (reflecting a
    packing keeps every rule); a hint with it in the high halves is given reflected along both
    axes, so it stays a solution, on square floors (with the swap) and oblong ones."""
    from ortools.sat.python import cp_model as cp

    from ipack.solve.base import Solution
    from ipack.solve.cpsat_model import CpSatModel

    items = [Item(id="long", dims=(0.12, 0.05, 0.04)), Item(id="cube", dims=(0.04, 0.04, 0.04))]
    sc = Scene(items=items, containers=[Container(id="b", dims=(*floor, 0.1))])
    prob = build_problem(sc.with_settings(objective="none"))
    b = CpSatModel(cp, prob, prob.boxes[0])
    assert b.mirrored == 0  # the largest item
    L, W = (round(v * 1000) for v in floor)
    k_long = next(k for k, d in prob.items[0].orients if d == (120, 50, 40))
    k_cube = prob.items[1].orients[0][0]
    # centre (135, W - 30) > (L / 2, W / 2): reflected to x = L - 75 - 120 = 5, y = 5 (x <= y:
    # no swap after it)
    b.add_hint(Solution("b", {0: (k_long, (75.0, W - 55.0, 0.0)), 1: (k_cube, (0.0, 0.0, 0.0))}))
    hint = b.m.Proto().solution_hint
    vals = dict(zip(hint.vars, hint.values))
    assert (vals[b.x[0].Index()], vals[b.y[0].Index()]) == (5, 5)
    assert (vals[b.x[1].Index()], vals[b.y[1].Index()]) == (L - 40, W - 40)
    solver = cp.CpSolver()
    solver.parameters.num_workers = 1
    assert solver.Solve(b.m) == cp.OPTIMAL
    x, y, _ = b.solution(solver).layout[0][1]
    k = b.solution(solver).layout[0][0]
    d = dict(prob.items[0].orients)[k]
    assert 2 * x + d[0] <= L and 2 * y + d[1] <= W
