"""CP-SAT against the heuristic worker on one box: whichever settles it, the answer is right."""

from ipack import Status
from ipack.solve.minbox import _validated_plan, minbox
from ipack.solve.portfolio import race
from ipack.solve.problem import build_problem
from tests.conftest import cubes


def test_race_on_a_feasible_box_gives_a_valid_packing():
    sc = cubes(8, 0.1, (0.2, 0.2, 0.2), objective="none")
    sc = sc.with_containers([sc.containers[0].model_copy(update={"id": "minbox"})])
    prob = build_problem(sc)
    out, found = race(prob, prob.boxes[0], 10, None, rounds=4, seed=0)
    assert found is not None or (out is not None and out.status.has_solution)
    sol = found if found is not None else out.solution
    _validated_plan(sc, (0.2, 0.2, 0.2), prob, Status.FEASIBLE, sol)  # raises if invalid


def test_race_on_an_infeasible_box_is_cp_sats_proof():
    sc = cubes(9, 0.1, (0.2, 0.2, 0.2), objective="none")
    prob = build_problem(sc)
    out, found = race(prob, prob.boxes[0], 20, None, rounds=2, seed=0)
    assert found is None and out is not None and out.status is Status.INFEASIBLE


def test_two_core_search_finds_the_same_cube():
    res = minbox(cubes(8, 0.1, (1, 1, 1), threads=2), shape="cube", protocol="ipack")
    assert res.plan is not None and res.plan.validated
    assert 0.2 <= res.dims[0] <= 0.2 + 0.002 + 1e-9
