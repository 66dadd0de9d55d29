"""plan() keeps a layout it has (issue 17.2): when the backend returns nothing within its
limit, the validated heuristic layout comes back as feasible, saying which stage found it."""

from __future__ import annotations

from ipack.model import Status
from ipack.solve import plan
from tests.conftest import cubes, independent_check


def test_limit_spent_before_the_solve_keeps_the_greedy_layout():
    sc = cubes(50, 0.05, (3.0, 3.0, 3.0), time_limit=1e-6)  # spent by the reduction alone
    p = plan(sc)
    assert p.status is Status.FEASIBLE and p.validated and p.found_by == "greedy"
    assert "time limit was spent before the solve" in p.message and "greedy layout" in p.message
    assert len(p.placements) == 50 and independent_check(sc, p) == []


def test_backend_out_of_work_budget_keeps_the_greedy_layout():
    # deterministic: CP-SAT stops on a tiny work budget (not the clock) with nothing found
    sc = cubes(20, 0.05, (3.0, 3.0, 3.0), time_limit=1e-4, deterministic=True, threads=1)
    p = plan(sc, "cpsat")
    assert p.validated and p.status is Status.FEASIBLE and p.found_by == "greedy"
    assert "cpsat found no packing within the time limit" in p.message
    assert len(p.placements) == 20 and independent_check(sc, p) == []


def test_exact_solution_says_its_backend():
    sc = cubes(4, 0.1, (0.3, 0.3, 0.3), time_limit=5, threads=1)
    p = plan(sc, "cpsat")
    assert p.found_by == "cpsat" and p.status is Status.OPTIMAL
    g = plan(sc, "greedy")
    assert g.found_by == "greedy" and g.validated


def test_no_layout_anywhere_stays_without_found_by():
    sc = cubes(9, 0.1, (0.2, 0.2, 0.2), time_limit=2, threads=1)  # 9 cubes cannot fit 8 places
    p = plan(sc, "cpsat")
    assert not p.status.has_solution and p.found_by == "" and p.placements == ()


def test_cpsat_model_building_stops_at_its_deadline():
    from ipack.solve.cpsat import CpSatBackend
    from ipack.solve.problem import build_problem

    prob = build_problem(cubes(30, 0.05, (1.0, 1.0, 1.0), threads=1))
    status, sol = CpSatBackend().solve_box(prob, prob.boxes[0], 0.0)  # no time: building gives up
    assert status is Status.UNKNOWN and sol is None
