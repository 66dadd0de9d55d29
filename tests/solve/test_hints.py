"""CP-SAT solution hints (``CpSatModel.add_hint``): a valid layout hints a packing CP-SAT
accepts with every hinted variable fixed; a layout the box excludes gives no hint at all."""

import numpy as np
from ortools.sat.python import cp_model as cp

from ipack import Container, Item, Scene
from ipack.model import Shape
from ipack.solve.base import Solution
from ipack.solve.cpsat import CpSatBackend
from ipack.solve.cpsat_model import CpSatModel
from ipack.solve.problem import build_problem


def _problem(seed: int):
    rng = np.random.default_rng(seed)
    shapes = (Shape.BOX, Shape.CYLINDER, Shape.SPHERE)
    items = []
    for k in range(5):
        shape = shapes[k % 3]
        a, b, c = (float(v) for v in rng.uniform(0.04, 0.09, 3))
        items.append(Item(id=f"i{k}", dims=(a, a, c) if shape is Shape.CYLINDER else (a, b, c), shape=shape))
    sc = Scene(items=items, containers=[Container(id="c", dims=(0.16, 0.14, 0.2))])
    return build_problem(sc.with_settings(objective="none", support=True, threads=1, padding=0.002))


def test_a_layout_hinted_with_every_hinted_variable_fixed_is_a_packing():
    """Hints of every kind (positions, orientations, extents, relations, floor and support
    literals) agree with the layout: CP-SAT, with each hinted variable fixed to its hint, still
    finds a packing, on square and oblong floors (the layout mirrored or turned as the
    symmetry breaking asks)."""
    for seed in (1, 2, 3):
        prob = _problem(seed)
        box = prob.boxes[0]
        status, sol = CpSatBackend().solve_box(prob, box, 30)
        assert sol is not None, status
        b = CpSatModel(cp, prob, box, objective="none")
        b.add_hint(sol)
        hint = b.m.Proto().solution_hint
        assert len(hint.vars) == len(hint.values) > 3 * prob.n
        solver = cp.CpSolver()
        solver.parameters.num_workers = 1
        solver.parameters.fix_variables_to_their_hinted_value = True
        assert solver.Solve(b.m) in (cp.OPTIMAL, cp.FEASIBLE)


def test_a_layout_with_an_orientation_the_box_excludes_gives_no_hint():
    """One item of the layout in an orientation the model does not have: no variable is
    hinted at all (the hint used to stop there, leaving the earlier items hinted)."""
    prob = _problem(1)
    box = prob.boxes[0]
    _, sol = CpSatBackend().solve_box(prob, box, 30)
    assert sol is not None
    layout = dict(sol.layout)
    k, pos = layout[prob.n - 1]
    layout[prob.n - 1] = (99, pos)  # no item has an orientation 99
    b = CpSatModel(cp, prob, box, objective="none")
    b.add_hint(Solution(sol.box_id, layout))
    assert len(b.m.Proto().solution_hint.vars) == 0
