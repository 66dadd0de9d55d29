"""A budgeted search spends what is left below its smallest box, and a budgeted search of
many items keeps its CP-SAT checks without presolve first (issue 20, bench scale)."""

import numpy as np

from ipack.model import Container, Status
from ipack.solve.cpsat import CheckModels, CpSatBackend
from ipack.solve.minbox import minbox
from ipack.solve.minbox.checks import settle_box
from ipack.solve.problem import build_problem
from tests.conftest import cubes


def test_a_budget_left_when_the_bracket_closes_goes_on_smaller_boxes(monkeypatch):
    """An oracle that packs a box of ``a`` >= 0.3 m at once, and one of 0.28-0.3 m only when the
    check is given at least 1 s (as CP-SAT needs more time near the smallest box): the
    bisection's checks get a share of about 0.6 s and leave the bracket at 0.3 m; the budget
    left then goes on boxes below it, at half of what is left per check, and finds one.
    Before, the search stopped at 0.3 m with most of its budget unspent."""
    from ipack.solve.minbox import search

    sc = cubes(4, 0.1, (1, 1, 1), time_limit=10.0, threads=1)
    _, plan, _, _ = settle_box(sc, (0.5, 0.5, 0.5), "cpsat", 5.0)
    assert plan is not None
    asked: list[tuple[float, float]] = []

    def oracle(scene, dims, name, time_limit, hint=None, models=None):  # type: ignore[no-untyped-def]
        asked.append((dims[0], time_limit))
        if dims[0] >= 0.3 or (dims[0] >= 0.28 and time_limit >= 1.0):
            return Status.FEASIBLE, plan, True, "cpsat"
        return Status.UNKNOWN, None, True, "cpsat"

    monkeypatch.setattr(search, "settle_box", oracle)
    monkeypatch.setattr(search, "_polish", lambda *a, **k: None)
    res = minbox(sc, shape="cube", protocol="paper", time_limit=10.0, budget=4.0, candidates=False)
    assert res.dims is not None
    assert 0.28 <= res.dims[0] < 0.3  # found by the descent
    unbudgeted = minbox(sc, shape="cube", protocol="paper", time_limit=0.5, candidates=False)
    assert unbudgeted.dims is not None and unbudgeted.dims[0] >= 0.3  # no budget, no descent


def test_no_descent_below_a_box_proven_empty(monkeypatch):
    """Where the box just below the smallest is proven empty, the descent asks nothing below it."""
    from ipack.solve.minbox import search

    sc = cubes(4, 0.1, (1, 1, 1), time_limit=10.0, threads=1)
    _, plan, _, _ = settle_box(sc, (0.5, 0.5, 0.5), "cpsat", 5.0)
    asked: list[float] = []

    def oracle(scene, dims, name, time_limit, hint=None, models=None):  # type: ignore[no-untyped-def]
        asked.append(dims[0])
        if dims[0] >= 0.3:
            return Status.FEASIBLE, plan, True, "cpsat"
        return Status.INFEASIBLE, None, True, "cpsat"

    monkeypatch.setattr(search, "settle_box", oracle)
    monkeypatch.setattr(search, "_polish", lambda *a, **k: None)
    res = minbox(sc, shape="cube", protocol="paper", time_limit=10.0, budget=4.0, candidates=False)
    assert res.dims is not None and res.dims[0] >= 0.3
    lo = max(a for a in asked if a < 0.3)
    assert res.dims[0] - lo <= 0.002 + 1e-9  # the descent closed what the density stop left open ...
    assert asked.count(lo) == 1  # ... and asked nothing at or below the proof again


def test_a_check_that_needed_presolve_leaves_later_checks_staged_when_asked():
    """``CheckModels.stay_staged`` (set by a budgeted search of many items): a check that the
    first stage without presolve left open does not make the later checks start with
    presolve (``hard``); ``first_stage`` sets that stage's work. Without it, it does."""
    rng = np.random.default_rng(3)
    sc = cubes(1, 0.1, (1, 1, 1), threads=1, deterministic=True, objective="none")
    from ipack import Item

    items = [Item(id=f"i{k}", dims=tuple(float(v) for v in rng.uniform(0.05, 0.12, 3))) for k in range(10)]
    sc = sc.model_copy(update={"items": items})
    boxed = sc.with_containers([Container(id="minbox", dims=(0.2, 0.2, 0.2))])
    prob = build_problem(boxed)
    for stay, hard in ((False, True), (True, False)):
        models = CheckModels()
        models.first_stage, models.stay_staged = 1e-4, stay
        backend = CpSatBackend()
        status, _ = backend.solve_box(prob, prob.boxes[0], 2.0, None, shared=models)
        assert backend.staged == 1  # the tiny first stage decided nothing
        assert status is not Status.UNKNOWN
        assert models.hard is hard
