"""A box check inside a box the search already proved empty is settled without a proof of its
own (``settle_box``, ``CheckModels.empty``): the lying paper-family boxes below a lying box that
held nothing, while their turned twins settle the bracket (bench-solvers scene boxed-0-1,
knowledge constraints off: lying (0.265, a, a) boxes are empty, turned (a, a, 0.265) ones hold
the items)."""

import pytest

from ipack.bench.instances import grocery_scenes
from ipack.bench.methods import get_method
from ipack.model import Status
from ipack.solve.cpsat import CheckModels
from ipack.solve.minbox import minbox
from ipack.solve.minbox.checks import settle_box


def _scene():  # type: ignore[no-untyped-def]
    sc = next(s for s in grocery_scenes(2, 0) if s.name == "boxed-0-1")
    return get_method("vanilla").prepare(sc).with_settings(time_limit=10.0, threads=1, deterministic=True)


def test_a_box_inside_an_empty_one_is_empty_without_a_solve():
    sc = _scene()
    models = CheckModels()
    big, small, turned = (0.265, 0.2344, 0.2344), (0.265, 0.2266, 0.2266), (0.2266, 0.2266, 0.265)
    status, plan, solved, why = settle_box(sc, big, "cpsat", 10.0, None, models)
    assert (status, plan, solved, why) == (Status.INFEASIBLE, None, True, "cpsat")
    status, plan, solved, why = settle_box(sc, small, "cpsat", 10.0, None, models)
    assert (status, plan, solved, why) == (Status.INFEASIBLE, None, False, "inside-empty")
    # it is empty: a search of its own proves it with CP-SAT
    assert settle_box(sc, small, "cpsat", 10.0, None, CheckModels())[::3] == (Status.INFEASIBLE, "cpsat")
    # the turned box is not inside the lying one: decided on its own, and it holds the items
    status, plan, solved, why = settle_box(sc, turned, "cpsat", 10.0, None, models)
    assert status.has_solution and plan is not None and plan.validated and why != "inside-empty"


def test_the_search_skips_the_lying_proofs_and_finds_the_same_box():
    sc = _scene()
    res = minbox(sc, solver="cpsat", protocol="paper", shape="paper")
    assert res.dims is not None and res.plan is not None and res.plan.validated
    inside = [c for c in res.calls if c.decided_by == "inside-empty"]
    assert inside and all(c.status is Status.INFEASIBLE and not c.solved for c in inside)
    for c in inside:  # each is empty indeed
        status = settle_box(sc, c.dims, "cpsat", 10.0, None, CheckModels())[0]
        assert status is Status.INFEASIBLE
    # the box every search of this scene found before (924c9fb, all its checks proved)
    assert res.dims == pytest.approx((0.22265625, 0.22265625, 0.265))
