"""Property tests: random and adversarial scenes, every backend validated, exact ones agree."""

import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from ipack import Container, Item, NoContact, NoStackOn, Scene, Status
from ipack.model import Constraints, Shape
from ipack.solve import get_backend
from ipack.solve import plan as solve
from tests.conftest import ALL, EXACT, independent_check
from tests.verify import bruteforce

# 0.1 mm resolution: exercises the conservative rounding onto the 1 mm grid
mm = st.integers(min_value=200, max_value=1600).map(lambda v: v / 10000)


@st.composite
def scenes(draw):
    n = draw(st.integers(2, 6))
    items = []
    for i in range(n):
        dims = (draw(mm), draw(mm), draw(mm))
        up = draw(st.booleans())
        shape = draw(st.sampled_from([None, Shape.BOX, Shape.CYLINDER, Shape.SPHERE, Shape.BAG]))
        items.append(Item(id=f"i{i}", dims=dims, upright=up, mass=0.2, shape=shape))
    big = max(max(it.dims) for it in items) + 0.01  # every item fits alone (with padding)
    side = st.integers(0, 1000).map(lambda v: round(big * (1 + 0.6 * v / 1000), 3))
    boxes = [
        Container(id=f"b{k}", dims=(draw(side), draw(side), draw(side)))
        for k in range(draw(st.integers(1, 2)))
    ]
    ids = [it.id for it in items]
    pairs = st.tuples(st.sampled_from(ids), st.sampled_from(ids)).filter(lambda p: p[0] != p[1])
    stack = draw(st.lists(pairs, max_size=4, unique=True))
    contact = draw(st.lists(pairs, max_size=2, unique=True))
    cons = Constraints(
        no_stack_on=tuple(NoStackOn(bottom=a, top=b) for a, b in stack),
        no_contact=tuple(NoContact(a=a, b=b, gap=draw(st.sampled_from([0.0, 0.01]))) for a, b in contact),
    )
    sc = Scene(items=items, containers=boxes, constraints=cons)
    return sc.with_settings(
        padding=draw(st.sampled_from([0.0, 0.005])),
        orientation=draw(st.sampled_from(["any", "stable"])),
        support=draw(st.booleans()),
        support_margin=draw(st.sampled_from([0.0, 0.01])),
        min_support=draw(st.sampled_from([0.4, 0.6, 0.8])),
        time_limit=20,
    )


def _plans(sc):
    return {s: solve(sc, solver=s) for s in ALL}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_backends_validate_and_agree(sc):
    plans = _plans(sc)
    event(f"cpsat: {plans['cpsat'].status.value}")
    for name, p in plans.items():
        assert p.validated, name
        assert independent_check(sc, p) == [], name
        assert bruteforce.validate(sc, p).summary() == "valid", name  # the load path too
    finished = {s: plans[s] for s in EXACT if plans[s].status in (Status.OPTIMAL, Status.INFEASIBLE)}
    if len(finished) == 2:
        a, b = finished["cpsat"], finished["scip"]
        if get_backend("scip").capabilities.bridging or not sc.settings.support:
            assert a.status == b.status
            if a.status is Status.OPTIMAL:
                assert a.objective.container_cost == pytest.approx(b.objective.container_cost)
                assert a.objective.sum_z == pytest.approx(b.objective.sum_z, abs=1e-6)
        elif b.status is Status.OPTIMAL:  # SCIP's stricter support: CP-SAT does at least as well
            assert a.status is Status.OPTIMAL
            cost = (a.objective.container_cost, a.objective.sum_z)
            assert cost <= (b.objective.container_cost, b.objective.sum_z + 1e-6)
        elif a.status is Status.INFEASIBLE:
            assert b.status is Status.INFEASIBLE
    if plans.get("greedy") and plans["greedy"].status.has_solution:
        for s in EXACT:
            assert plans[s].status is not Status.INFEASIBLE


@st.composite
def stacks(draw):
    """Flat boxes, cans and round items in a narrow, tall box: they must stack, overhang and
    bridge, so loads on overhangs and rollers on tops come up."""
    n = draw(st.integers(3, 5))
    side = st.integers(400, 1200).map(lambda v: v / 10000)
    items = []
    for i in range(n):
        shape = draw(st.sampled_from([Shape.BOX, Shape.BOX, Shape.CYLINDER, Shape.SPHERE]))
        dims = (draw(side), draw(side), draw(st.integers(200, 600).map(lambda v: v / 10000)))
        items.append(Item(id=f"s{i}", dims=dims, shape=shape, upright=draw(st.booleans()), mass=0.2))
    width = max(min(it.dims[:2]) for it in items) + 0.005
    length = round(max(max(it.dims) for it in items) * draw(st.sampled_from([1.0, 1.3])) + 0.005, 3)
    box = Container(id="col", dims=(length, round(width, 3), 0.4))
    return Scene(items=items, containers=[box]).with_settings(
        min_support=draw(st.sampled_from([0.5, 0.6])), time_limit=20
    )


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stacks())
def test_stacks_keep_the_load_path(sc):
    """Every backend's plan of a stack passes the all-pairs reference, which checks the
    load-path rule on its own (nothing on an overhang, rollers wholly on tops); an exact
    backend that proves a stack infeasible is not contradicted by the heuristic."""
    plans = _plans(sc)
    for name, p in plans.items():
        event(f"{name}: {p.status.value}")
        assert p.validated, name
        assert bruteforce.validate(sc, p).summary() == "valid", name
        if p.status.has_solution:
            event(f"{name}: {_levels(p)} levels")
    if plans["greedy"].status.has_solution:
        for s in EXACT:
            assert plans[s].status is not Status.INFEASIBLE, s


def _levels(p) -> int:
    """Distinct heights of bottoms in a plan (3 or more: something rests on a carried item)."""
    return len({round(q.position[2], 4) for q in p.placements})


@pytest.mark.parametrize("solver", EXACT)
def test_no_contact_gap_may_be_vertical_beside_a_no_stack_footprint(solver):
    """The example hypothesis caught (CP-SAT 0.030 against SCIP 0.031 m, both 'optimal'): the
    cube may not carry the bar and must keep 10 mm from it. The bar beside the cube's
    footprint, 10 mm higher, keeps both rules; SCIP's no-contact disjunction used to leave
    out "cube below the bar" as well, so it missed that layout and proved a worse optimum."""
    cube = Item(id="i0", dims=(0.02, 0.0201, 0.0201), mass=0.2)
    bar = Item(id="i1", dims=(0.0201, 0.0201, 0.0405), mass=0.2)
    sc = Scene(
        items=[cube, bar],
        containers=[Container(id="b0", dims=(0.051, 0.051, 0.051))],
        constraints=Constraints(
            no_stack_on=(NoStackOn(bottom="i0", top="i1"),), no_contact=(NoContact(a="i0", b="i1"),)
        ),
    ).with_settings(orientation="stable", support=False, time_limit=20)
    p = solve(sc, solver=solver)
    assert p.status is Status.OPTIMAL and p.validated
    assert independent_check(sc, p) == [] and bruteforce.validate(sc, p).summary() == "valid"
    assert p.objective.sum_z == pytest.approx(0.030, abs=1e-9)
