"""Every installed backend does what its capabilities declare, and only that; code reads the
capabilities (and the registry's preference order), never a backend's name."""

from __future__ import annotations

import pytest

from ipack.errors import SolverError
from ipack.model import Constraints, NoStackOn, PreferBelow, Status
from ipack.solve import get_backend, plan
from ipack.solve.problem import build_problem
from ipack.solve.registry import PREFERENCE, available, backend_for, capable, registered
from ipack.solve.scip import scip_status
from tests.conftest import ALL, cubes


def _tube(n: int = 3, height: float = 1.0, **settings: object):
    """``n`` 10 cm cubes in a 12 cm wide tube: they can only stand on one another."""
    return cubes(n, 0.1, (0.12, 0.12, height), **settings)


def _no_stacking(sc):
    ids = [it.id for it in sc.items]
    cons = Constraints(no_stack_on=[NoStackOn(bottom=a, top=b) for a in ids for b in ids if a != b])
    return sc.model_copy(update={"constraints": cons})


def test_available_and_registered_follow_the_preference_order():
    assert registered()[: len(PREFERENCE)] == list(PREFERENCE)
    names = available()
    assert names == [n for n in PREFERENCE if n in names] + [n for n in names if n not in PREFERENCE]
    assert "greedy" in names and names[-1] == "greedy"  # the heuristic is the last resort


def test_an_unknown_capability_is_an_error_naming_the_known_ones():
    with pytest.raises(SolverError, match="unknown solver capability 'telepathy'.*min_volume"):
        capable("telepathy")


def test_greedy_declares_what_it_does():
    caps = get_backend("greedy").capabilities
    assert not caps.hints and not caps.proves_infeasibility and caps.time_limit  # stops at its deadline
    assert not caps.soft_preferences and not caps.min_volume and not caps.explain_conflicts


@pytest.mark.parametrize("solver", ALL)
def test_infeasibility_is_proven_only_where_declared(solver):
    sc = _tube(3, height=0.25)  # two cubes fit on top of each other, three do not
    res = get_backend(solver).solve(build_problem(sc), 10.0)
    if get_backend(solver).capabilities.proves_infeasibility:
        assert res.status is Status.INFEASIBLE
    else:
        assert res.status is Status.UNKNOWN and res.solution is None


@pytest.mark.parametrize("solver", ALL)
def test_min_volume_exactly_where_declared(solver):
    backend = get_backend(solver)
    sc = cubes(3, 0.1, (0.4, 0.4, 0.4), padding=0.0)
    prob = build_problem(sc)
    if not backend.capabilities.min_volume:
        with pytest.raises(SolverError, match=rf"solver '{solver}' cannot minimise.*cpsat"):
            backend.min_volume(prob, prob.boxes[0], 5.0)
        return
    status, sol, sides = backend.min_volume(prob, prob.boxes[0], 10.0)
    assert status is Status.OPTIMAL and sol is not None and sides is not None
    side = round(0.1 / sc.settings.grid)
    assert sides[0] * sides[1] * sides[2] == 3 * side**3  # three cubes in a row, no waste


@pytest.mark.parametrize("solver", ALL)
def test_conflicts_are_explained_exactly_where_declared(solver):
    backend = get_backend(solver)
    sc = _no_stacking(_tube())
    prob = build_problem(sc)
    if not backend.capabilities.explain_conflicts:
        with pytest.raises(SolverError, match=rf"solver '{solver}' cannot explain conflicts"):
            backend.conflict(prob, prob.boxes[0], 5.0)
    else:
        keys = backend.conflict(prob, prob.boxes[0], 10.0)
        assert keys and all(kind == "stack" for kind, _ in keys)


@pytest.mark.parametrize("solver", [s for s in ALL if get_backend(s).capabilities.proves_infeasibility])
def test_any_planner_explains_infeasibility_with_a_backend_that_can(solver):
    p = plan(_no_stacking(_tube()), solver=solver)
    assert p.status is Status.INFEASIBLE
    if capable("explain_conflicts"):
        assert p.conflict and "cannot all hold" in p.message
    explainer = backend_for("explain_conflicts", solver)
    assert explainer is None or explainer.capabilities.explain_conflicts
    if get_backend(solver).capabilities.explain_conflicts:
        assert explainer is not None and explainer.name == solver  # the planning backend itself


@pytest.mark.parametrize("solver", ALL)
def test_soft_preferences_are_weighed_where_declared_and_reported_where_not(solver):
    # two cubes that must stack; c0 should rather sit on top (c1 below): lower=c1, upper=c0
    sc = _tube(2, height=0.3)
    sc = sc.model_copy(
        update={"constraints": Constraints(prefer_below=[PreferBelow(lower="c1", upper="c0")])}
    )
    p = plan(sc, solver=solver)
    assert p.status.has_solution and p.validated
    z = {q.item_id: q.position[2] for q in p.placements}
    if get_backend(solver).capabilities.soft_preferences:
        assert z["c1"] < z["c0"]
        assert "ignores soft preferences" not in p.message
    else:
        assert f"solver '{solver}' ignores soft preferences (1 prefer_below)" in p.message


@pytest.mark.parametrize("solver", [s for s in ALL if get_backend(s).capabilities.hints])
def test_backends_that_take_hints_accept_a_layout_and_ignore_one_for_another_box(solver):
    from ipack.solve.greedy import greedy_solution

    sc = cubes(4, 0.1, (0.3, 0.3, 0.3))
    prob = build_problem(sc)
    hint, _ = greedy_solution(prob)
    assert hint is not None
    for h in (hint, type(hint)("elsewhere", hint.layout)):
        res = get_backend(solver).solve(prob, 10.0, h)
        assert res.status is Status.OPTIMAL and res.solution is not None


@pytest.mark.parametrize(
    ("raw", "has", "want"),
    [
        ("optimal", True, Status.OPTIMAL),
        ("infeasible", False, Status.INFEASIBLE),
        ("inforunbd", False, Status.INFEASIBLE),
        ("timelimit", True, Status.FEASIBLE),
        ("timelimit", False, Status.UNKNOWN),
        ("sollimit", True, Status.FEASIBLE),
        ("nodelimit", False, Status.UNKNOWN),
        ("memlimit", True, Status.FEASIBLE),
        ("gaplimit", True, Status.FEASIBLE),
        ("userinterrupt", False, Status.UNKNOWN),
        ("unknown", False, Status.UNKNOWN),
    ],
)
def test_every_scip_status_has_a_meaning(raw, has, want):
    assert scip_status(raw, has) is want


def test_an_unbounded_or_undocumented_scip_status_is_an_error():
    with pytest.raises(SolverError, match="unbounded: a formulation error"):
        scip_status("unbounded", False)
    with pytest.raises(SolverError, match="status 'weird'"):
        scip_status("weird", True)
