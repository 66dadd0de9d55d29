"""Every installed backend on the same canned scenes, each plan checked twice."""

import pytest

from ipack import Container, Item, ItemFitError, NoContact, NoStackOn, Scene, SceneError, Status
from ipack.errors import SolverError
from ipack.model import Constraints, Shape
from ipack.solve import get_backend
from ipack.solve import plan as solve
from tests.conftest import ALL, EXACT, cubes, independent_check


def _ok(scene, p):
    assert p.validated
    assert independent_check(scene, p) == []


@pytest.mark.parametrize("solver", ALL)
def test_eight_cubes_fill_a_box(solver):
    sc = cubes(8, 0.1, (0.2, 0.2, 0.2))
    p = solve(sc, solver=solver, time_limit=5)
    assert p.status.has_solution
    _ok(sc, p)


@pytest.mark.parametrize("solver", EXACT)
def test_optimal_sum_z(solver):
    sc = cubes(2, 0.1, (0.2, 0.1, 0.2))
    p = solve(sc, solver=solver)
    assert p.status is Status.OPTIMAL and p.objective.sum_z == pytest.approx(0)
    _ok(sc, p)


@pytest.mark.parametrize("solver", EXACT)
def test_infeasible_without_constraints(solver):
    items = [Item(id=f"t{i}", dims=(0.15, 0.15, 0.11), upright=True) for i in range(2)]
    sc = Scene(items=items, containers=[Container(id="box", dims=(0.2, 0.2, 0.2))])
    p = solve(sc, solver=solver)
    assert p.status is Status.INFEASIBLE and not p.placements and p.validated


@pytest.mark.parametrize("solver", EXACT)
def test_cycle_of_no_stack_is_infeasible_and_explained(solver):
    items = [Item(id=k, dims=(0.15, 0.15, 0.05), upright=True) for k in "abcd"]
    cyc = (
        NoStackOn(bottom="a", top="b", reason="r1"),
        NoStackOn(bottom="b", top="c"),
        NoStackOn(bottom="c", top="a"),
    )
    extra = (NoStackOn(bottom="d", top="a"),)  # not needed for the conflict
    box = Container(id="box", dims=(0.2, 0.2, 0.2))
    sc = Scene(items=items, containers=[box], constraints=Constraints(no_stack_on=cyc + extra))
    p = solve(sc, solver=solver)
    assert p.status is Status.INFEASIBLE
    assert len(p.conflict) == 3 and all(c.describe() in p.conflict for c in cyc)
    free = sc.with_constraints(Constraints(no_stack_on=extra))
    q = solve(free, solver=solver)
    assert q.status.has_solution
    _ok(free, q)


@pytest.mark.parametrize("solver", ALL)
def test_no_stack_on_respected(solver):
    items = [
        Item(id="eggs", dims=(0.15, 0.15, 0.05), upright=True),
        Item(id="can", dims=(0.15, 0.15, 0.05), upright=True),
    ]
    box = Container(id="box", dims=(0.16, 0.16, 0.2))
    sc = Scene(
        items=items,
        containers=[box],
        constraints=Constraints(no_stack_on=(NoStackOn(bottom="eggs", top="can"),)),
    )
    p = solve(sc, solver=solver)
    assert p.status.has_solution
    assert p.placement("can").position[2] == 0 and p.placement("eggs").position[2] > 0
    _ok(sc, p)


@pytest.mark.parametrize("solver", EXACT)
def test_no_contact_gap(solver):
    gap = Constraints(no_contact=(NoContact(a="c0", b="c1", gap=0.01),))
    tight = cubes(2, 0.1, (0.205, 0.1, 0.1)).with_constraints(gap)
    assert solve(tight, solver=solver).status is Status.INFEASIBLE
    roomy = cubes(2, 0.1, (0.21, 0.1, 0.1)).with_constraints(gap)
    p = solve(roomy, solver=solver)
    assert p.status.has_solution
    _ok(roomy, p)


@pytest.mark.parametrize("solver", EXACT)
def test_padding(solver):
    assert solve(cubes(2, 0.1, (0.2, 0.1, 0.1)), solver=solver).status.has_solution
    padded = cubes(2, 0.1, (0.2, 0.11, 0.1), padding=0.005)
    assert solve(padded, solver=solver).status is Status.INFEASIBLE
    ok = cubes(2, 0.1, (0.22, 0.11, 0.1), padding=0.005)
    p = solve(ok, solver=solver)
    assert p.status.has_solution
    _ok(ok, p)


@pytest.mark.parametrize("solver", ALL)
def test_smallest_feasible_container_chosen(solver):
    sc = cubes(4, 0.1, (0.2, 0.2, 0.1)).with_containers(
        [
            Container(id="huge", dims=(1, 1, 1)),
            Container(id="tiny", dims=(0.15, 0.15, 0.15)),
            Container(id="fit", dims=(0.2, 0.2, 0.1)),
            Container(id="roomy", dims=(0.3, 0.3, 0.3)),
        ]
    )
    p = solve(sc, solver=solver)
    assert p.container_id == "fit"
    _ok(sc, p)
    if solver != "greedy":
        assert p.status is Status.OPTIMAL


@pytest.mark.parametrize("solver", EXACT)
def test_explicit_cost_beats_volume(solver):
    sc = cubes(2, 0.1, (1, 1, 1)).with_containers(
        [
            Container(id="small", dims=(0.2, 0.1, 0.1), cost=5.0),
            Container(id="big-cheap", dims=(0.4, 0.4, 0.4), cost=1.0),
        ]
    )
    assert solve(sc, solver=solver).container_id == "big-cheap"


def test_mass_limit_filters_containers():
    sc = cubes(2, 0.1, (1, 1, 1)).with_containers(
        [
            Container(id="weak", dims=(0.3, 0.3, 0.3), max_mass=0.15),
            Container(id="strong", dims=(0.4, 0.4, 0.4), max_mass=5),
        ]
    )
    assert solve(sc).container_id == "strong"


def test_item_that_fits_nowhere_is_named():
    sc = Scene(
        items=[Item(id="pole", dims=(2.0, 0.05, 0.05))],
        containers=[Container(id="box", dims=(0.5, 0.5, 0.5))],
    )
    with pytest.raises(ItemFitError, match="item 'pole' with dims"):
        solve(sc)


def test_max_mass_needs_masses():
    sc = Scene(
        items=[Item(id="a", dims=(0.1, 0.1, 0.1))],
        containers=[Container(id="box", dims=(0.5, 0.5, 0.5), max_mass=1)],
    )
    with pytest.raises(SceneError, match="no mass"):
        solve(sc)


def test_unknown_solver_is_a_clear_error():
    with pytest.raises(SolverError, match="unknown solver 'gurobi'"):
        get_backend("gurobi")


@pytest.mark.parametrize("solver", EXACT)
def test_time_limit_returns_validated_incumbent(solver):
    import random

    rng = random.Random(3)
    items = [
        Item(id=f"i{k}", dims=tuple(rng.choice([0.05, 0.07, 0.09, 0.11]) for _ in range(3)))
        for k in range(14)
    ]
    sc = Scene(items=items, containers=[Container(id="box", dims=(0.3, 0.25, 0.2))])
    p = solve(sc, solver=solver, time_limit=1.0)
    assert p.timings.total_s < 15
    if p.status.has_solution:
        _ok(sc, p)


@pytest.mark.parametrize("solver", EXACT)
def test_demo_scene(solver, demo):
    p = solve(demo, solver=solver, time_limit=5)
    assert p.status.has_solution
    if get_backend(solver).capabilities.bridging:
        assert p.container_id == "small"
    if solver == "cpsat":
        assert p.status is Status.OPTIMAL
    _ok(demo, p)


def _two(top: Item, base: Item, box: tuple[float, float, float], **settings: object) -> Scene:
    sc = Scene(items=[base, top], containers=[Container(id="box", dims=box)])
    return sc.with_settings(**settings) if settings else sc


@pytest.mark.parametrize("solver", ALL)
def test_min_support_share(solver):
    """An 18 cm item on a 10 cm base rests 56 % of its footprint: enough at 0.5, not at 0.6."""
    base = Item(id="base", dims=(0.1, 0.1, 0.05), upright=True)
    top = Item(id="lid", dims=(0.18, 0.1, 0.05), upright=True)
    sc = _two(top, base, (0.19, 0.1, 0.1))
    sc = sc.with_constraints(Constraints(no_stack_on=(NoStackOn(bottom="lid", top="base"),)))
    if solver != "greedy":
        assert solve(sc, solver=solver).status is Status.INFEASIBLE
    if not get_backend(solver).capabilities.bridging:
        return  # its linear rule covers sqrt(min_support) of each side: 10 of 18 cm is too little
    low = sc.with_settings(min_support=0.5)
    p = solve(low, solver=solver)
    assert p.status.has_solution and p.placement("lid").position[2] > 0
    _ok(low, p)


@pytest.mark.parametrize("solver", ALL)
def test_support_margin(solver):
    base = Item(id="base", dims=(0.1, 0.1, 0.05), upright=True)
    top = Item(id="lid", dims=(0.12, 0.1, 0.05), upright=True)
    sc = _two(top, base, (0.13, 0.1, 0.1))
    sc = sc.with_constraints(Constraints(no_stack_on=(NoStackOn(bottom="lid", top="base"),)))
    p = solve(sc, solver=solver)
    assert p.status.has_solution
    _ok(sc, p)
    strict = sc.with_settings(support_margin=0.06)  # centre must lie 6 cm inside a 10 cm patch
    q = solve(strict, solver=solver)
    if solver != "greedy":
        assert q.status is Status.INFEASIBLE


@pytest.mark.parametrize("solver", ALL)
def test_bridging_over_two_tops(solver):
    """A 20 cm board rests on two 10 cm blocks side by side (bridging); backends that do
    not bridge prove it infeasible."""
    items = [Item(id=f"block{k}", dims=(0.1, 0.1, 0.05), upright=True) for k in range(2)]
    items.append(Item(id="board", dims=(0.2, 0.1, 0.05), upright=True))
    sc = Scene(items=items, containers=[Container(id="box", dims=(0.2, 0.1, 0.1))])
    sc = sc.with_constraints(
        Constraints(no_stack_on=tuple(NoStackOn(bottom="board", top=f"block{k}") for k in range(2)))
    )
    p = solve(sc, solver=solver)
    if get_backend(solver).capabilities.bridging:
        assert p.status.has_solution and p.placement("board").position[2] == pytest.approx(0.05)
        _ok(sc, p)
    else:  # its own model proves it infeasible; ipack.plan may fall back on the greedy hint
        assert p.status is Status.INFEASIBLE or (p.found_by != solver and "infeasible" in p.message)


@pytest.mark.parametrize("solver", ALL)
@pytest.mark.parametrize(
    "under",
    [
        Item(id="ball", dims=(0.1, 0.1, 0.1), shape=Shape.SPHERE),
        Item(id="loaf", dims=(0.1, 0.1, 0.1), shape=Shape.IRREGULAR),
        Item(id="pouch", dims=(0.1, 0.1, 0.1), shape=Shape.BAG),
        Item(id="lidded", dims=(0.1, 0.1, 0.1), shape=Shape.BOX, stack_base=False),
    ],
    ids=lambda it: it.id,
)
def test_only_flat_tops_carry(solver, under):
    """Round, irregular, bagged and poor-base items carry nothing: in a one-item-wide column
    the box goes below them."""
    block = Item(id="block", dims=(0.1, 0.1, 0.1))
    sc = _two(under, block, (0.1, 0.1, 0.2))
    p = solve(sc, solver=solver)
    assert p.status.has_solution
    assert p.placement(under.id).position[2] == pytest.approx(0.1)
    _ok(sc, p)
    pinned = sc.with_constraints(Constraints(no_stack_on=(NoStackOn(bottom="block", top=under.id),)))
    if solver != "greedy":
        assert solve(pinned, solver=solver).status is Status.INFEASIBLE


@pytest.mark.parametrize("solver", ALL)
def test_lying_cylinder_is_no_base_upright_one_is(solver):
    """A can lying on its side carries nothing; standing, its flat lid does."""
    can = Item(id="tin", dims=(0.1, 0.1, 0.2), shape=Shape.CYLINDER)
    slab = Item(id="slab", dims=(0.2, 0.1, 0.1), upright=True)
    cons = Constraints(no_stack_on=(NoStackOn(bottom="slab", top="tin"),))
    lying = Scene(items=[can, slab], containers=[Container(id="box", dims=(0.2, 0.1, 0.2))], constraints=cons)
    if solver != "greedy":
        assert solve(lying, solver=solver).status is Status.INFEASIBLE
    assert not can.flat_top(2) and can.flat_top(0) and can.placed_axis(2) == 1
    short = Item(id="tin", dims=(0.1, 0.1, 0.1), shape=Shape.CYLINDER, upright=True)
    cube = Item(id="slab", dims=(0.1, 0.1, 0.1))
    sc = lying.model_copy(
        update={"items": (short, cube), "containers": (Container(id="box", dims=(0.1, 0.1, 0.2)),)}
    )
    p = solve(sc, solver=solver)
    assert p.status.has_solution and p.placement("slab").position[2] == pytest.approx(0.1)
    assert p.placement("tin").shape is Shape.CYLINDER and p.placement("tin").cylinder_axis == 2
    _ok(sc, p)


def test_greedy_keeps_gaps_for_no_contact_items():
    """An item that must not touch any other still finds a place (gap extreme points)."""
    items = [Item(id=f"c{i}", dims=(0.1, 0.1, 0.1)) for i in range(4)]
    cons = Constraints(no_contact=tuple(NoContact(a="c0", b=f"c{i}", gap=0.01) for i in (1, 2, 3)))
    sc = Scene(items=items, containers=[Container(id="box", dims=(0.5, 0.5, 0.5))], constraints=cons)
    p = solve(sc, solver="greedy")
    assert p.status.has_solution
    _ok(sc, p)


def _overhang_scene(pinned: bool = True) -> Scene:
    """A board rests 62.5 % on a block (its own support is fine); a heavy weight may go only
    over the board's overhang (not above the block, not under the board)."""
    block = Item(id="block", dims=(0.1, 0.1, 0.1), upright=True, mass=0.5)
    board = Item(id="board", dims=(0.16, 0.1, 0.02), upright=True, mass=0.1)
    weight = Item(id="weight", dims=(0.05, 0.1, 0.04), upright=True, mass=1.0)
    cons = [NoStackOn(bottom="board", top="block"), NoStackOn(bottom="weight", top="board")]
    if pinned:
        cons.append(NoStackOn(bottom="block", top="weight"))
    return Scene(
        items=[block, board, weight],
        containers=[Container(id="box", dims=(0.16, 0.1, 0.3))],
        constraints=Constraints(no_stack_on=tuple(cons)),
    )


@pytest.mark.parametrize("solver", ALL)
def test_nothing_rests_on_an_overhang(solver):
    """The load-path rule: the board stands on its own, but a weight on its overhang tips it,
    so only the part of the board's top over the block carries."""
    if solver != "greedy":
        assert solve(_overhang_scene(), solver=solver).status is Status.INFEASIBLE
    free = _overhang_scene(pinned=False)
    p = solve(free, solver=solver)
    assert p.status.has_solution
    _ok(free, p)
    block, weight = p.placement("block"), p.placement("weight")
    assert block.position[0] - 1e-9 <= weight.position[0]
    assert weight.position[0] + weight.dims[0] <= block.position[0] + block.dims[0] + 1e-9


@pytest.mark.parametrize("solver", ALL)
@pytest.mark.parametrize(
    "roller",
    [
        Item(id="melon", dims=(0.12, 0.1, 0.1), shape=Shape.SPHERE, upright=True),
        Item(id="tin", dims=(0.12, 0.1, 0.1), shape=Shape.CYLINDER, cylinder_axis=0, upright=True),
    ],
    ids=["sphere", "lying-cylinder"],
)
def test_what_rolls_rests_wholly_on_the_top(solver, roller):
    """A round item or a lying can 12 cm long on a 10 cm top rests 83 % on it, centre inside,
    but rolls off the edge: it has to lie wholly on tops. An irregular item of the same size
    may overhang."""
    block = Item(id="block", dims=(0.1, 0.1, 0.1), upright=True)
    sc = _two(roller, block, (0.12, 0.1, 0.3))
    assert roller.rolls(0)
    if solver != "greedy":
        assert solve(sc, solver=solver).status is Status.INFEASIBLE
    loaf = roller.model_copy(update={"shape": Shape.IRREGULAR, "cylinder_axis": None})
    sc2 = _two(loaf, block, (0.12, 0.1, 0.3))
    p = solve(sc2, solver=solver)
    assert p.status.has_solution and p.placement(loaf.id).position[2] == pytest.approx(0.1)
    _ok(sc2, p)
    wide = _two(roller, block.model_copy(update={"dims": (0.12, 0.1, 0.1)}), (0.12, 0.1, 0.3))
    q = solve(wide, solver=solver)
    assert q.status.has_solution and q.placement(roller.id).position[2] == pytest.approx(0.1)
    _ok(wide, q)
