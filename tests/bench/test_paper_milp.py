"""The paper's MILP on SCIP: the constraints as written, validated plans, the bench method."""

import pytest

from ipack import Container, Item, NoContact, NoStackOn, Scene, Status
from ipack.bench.methods import get_method
from ipack.model import Constraints
from ipack.solve.minbox import minbox
from tests.conftest import cubes, independent_check

pytest.importorskip("pyscipopt")

from ipack.bench.paper_milp import paper_milp_plan


def test_two_cubes_lie_on_the_floor_at_the_optimum():
    sc = cubes(2, 0.1, (0.2, 0.1, 0.2))
    p = paper_milp_plan(sc, time_limit=10)
    assert p.status is Status.OPTIMAL and p.validated
    assert all(q.position[2] == pytest.approx(0, abs=1e-6) for q in p.placements)  # min sum z
    assert independent_check(sc.with_settings(support=False), p) == []


def test_too_big_items_are_infeasible():
    items = [Item(id=f"t{i}", dims=(0.15, 0.15, 0.11), upright=True) for i in range(2)]
    sc = Scene(items=items, containers=[Container(id="box", dims=(0.2, 0.2, 0.2))])
    p = paper_milp_plan(sc, time_limit=10)
    assert p.status is Status.INFEASIBLE and not p.placements


def _pair(cons: Constraints) -> Scene:
    items = [Item(id=k, dims=(0.15, 0.15, 0.05), upright=True) for k in "ab"]
    return Scene(items=items, containers=[Container(id="box", dims=(0.2, 0.2, 0.2))], constraints=cons)


def test_set_f_puts_the_fragile_item_on_top():
    # (a, b) in F: b on a could damage a; the footprints must overlap, so a lies above b
    sc = _pair(Constraints(no_stack_on=(NoStackOn(bottom="a", top="b"),)))
    p = paper_milp_plan(sc, time_limit=10)
    assert p.status.has_solution and p.validated
    pos = {q.item_id: q for q in p.placements}
    assert pos["a"].position[2] >= pos["b"].top - 1e-6


def test_contact_avoidance_keeps_the_gap():
    items = [Item(id=k, dims=(0.1, 0.1, 0.1), upright=True) for k in "ab"]
    cons = Constraints(no_contact=(NoContact(a="a", b="b", gap=0.05),))
    sc = Scene(items=items, containers=[Container(id="box", dims=(0.25, 0.1, 0.1))], constraints=cons)
    p = paper_milp_plan(sc, time_limit=10)
    assert p.status.has_solution and p.validated
    x = sorted(q.position[0] for q in p.placements)
    assert x[1] - (x[0] + 0.1) >= 0.05 - 1e-6
    tight = sc.with_containers([Container(id="box", dims=(0.24, 0.1, 0.1))])
    assert paper_milp_plan(tight, time_limit=10).status is Status.INFEASIBLE


def test_no_support_is_asked_for():
    # a wide slab on a small cube: floats over its edges, which the paper's model allows;
    # a support rule would refuse it; the paper's plan validates under the paper's rules
    items = [
        Item(id="cube", dims=(0.05, 0.05, 0.05), upright=True),
        Item(id="slab", dims=(0.3, 0.3, 0.02), upright=True),
    ]
    sc = Scene(items=items, containers=[Container(id="box", dims=(0.3, 0.3, 0.07))])
    p = paper_milp_plan(sc, time_limit=10)
    assert p.status.has_solution and p.validated


def test_bench_methods_and_search():
    m = get_method("paper-milp")
    assert m.external and m.constraints == "knowledge"
    off = get_method("paper-milp:none")
    assert off.external and off.constraints == "none"
    sc = cubes(2, 0.1, (0.5, 0.5, 0.5), time_limit=10)
    res = minbox(sc, shape="cube", protocol="paper", check=off.check)
    assert res.plan is not None and res.plan.validated and res.plan.solver == "paper-milp"
    assert res.dims is not None and 0.2 - 1e-9 <= res.dims[0] <= 0.25 + 1e-9
