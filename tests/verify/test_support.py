"""The support rule of the validator: flat tops only, area share, bridging, centre, shapes."""

import pytest

from ipack import Container, Item, Scene
from ipack.model import Shape
from tests.verify.test_validator import make_plan

BOX = Container(id="box", dims=(0.3, 0.2, 0.2))


def _scene(*items: Item, **settings: object) -> Scene:
    sc = Scene(items=items, containers=[BOX])
    return sc.with_settings(**settings) if settings else sc


def _support(sc, rows) -> list[str]:
    from ipack.verify import validate

    return [v.message for v in validate(sc, make_plan(sc, rows, box=BOX)).violations if v.kind == "support"]


def test_bridging_two_tops_stands():
    blocks = [Item(id=f"b{k}", dims=(0.1, 0.1, 0.05)) for k in range(2)]
    board = Item(id="board", dims=(0.2, 0.1, 0.05))
    sc = _scene(*blocks, board)
    rows = [("b0", (0, 0, 0), 0), ("b1", (0.1, 0, 0), 0), ("board", (0, 0, 0.05), 0)]
    assert _support(sc, rows) == []
    # one block alone carries half the board: below min_support 0.6
    half = [("b0", (0, 0, 0), 0), ("b1", (0.2, 0, 0), 0), ("board", (0, 0, 0.05), 0)]
    assert any("50% of its footprint" in m for m in _support(sc, half))
    assert _support(sc.with_settings(min_support=0.5), half) == []


def test_centre_must_lie_inside_the_patches():
    """30 % supported at one end: enough area for min_support 0.3, but the centre overhangs."""
    block = Item(id="block", dims=(0.06, 0.1, 0.05))
    board = Item(id="board", dims=(0.2, 0.1, 0.05))
    sc = _scene(block, board, min_support=0.3)
    rows = [("block", (0, 0, 0), 0), ("board", (0, 0, 0.05), 0)]
    assert any("centre" in m for m in _support(sc, rows))
    # two blocks at both ends span the centre
    other = Item(id="other", dims=(0.06, 0.1, 0.05))
    sc2 = _scene(block, other, board, min_support=0.3)
    rows2 = [*rows, ("other", (0.14, 0, 0), 0)]
    assert _support(sc2, rows2) == []


@pytest.mark.parametrize(
    "under",
    [
        Item(id="u", dims=(0.1, 0.1, 0.1), shape=Shape.SPHERE),
        Item(id="u", dims=(0.1, 0.1, 0.1), shape=Shape.IRREGULAR),
        Item(id="u", dims=(0.1, 0.1, 0.1), shape=Shape.BAG),
        Item(id="u", dims=(0.1, 0.1, 0.1), stack_base=False),
        Item(id="u", name="orange", dims=(0.1, 0.1, 0.1)),  # the knowledge base: a sphere
        Item(id="u", name="punnet of strawberries", dims=(0.1, 0.1, 0.1)),  # poor base
    ],
    ids=["sphere", "irregular", "bag", "poor-base", "kb-orange", "kb-punnet"],
)
def test_only_flat_tops_carry(under):
    top = Item(id="t", dims=(0.1, 0.1, 0.05))
    sc = _scene(under, top)
    msgs = _support(sc, [("u", (0, 0, 0), 0), ("t", (0, 0, 0.1), 0)])
    assert msgs and "no flat top" in msgs[0]
    box = Item(id="u", dims=(0.1, 0.1, 0.1))
    assert _support(_scene(box, top), [("u", (0, 0, 0), 0), ("t", (0, 0, 0.1), 0)]) == []


def test_cylinder_carries_only_upright():
    can = Item(id="can", dims=(0.08, 0.08, 0.12), shape=Shape.CYLINDER)
    top = Item(id="t", dims=(0.08, 0.08, 0.03))
    sc = _scene(can, top)
    assert _support(sc, [("can", (0, 0, 0), 0), ("t", (0, 0, 0.12), 0)]) == []
    lying = _support(sc, [("can", (0, 0, 0), 2), ("t", (0, 0, 0.08), 0)])  # h along y: lying
    assert lying and "no flat top" in lying[0]


def test_knowledge_base_shapes_and_axes():
    assert (
        Item(id="x", name="can of tomato soup", dims=(0.066, 0.066, 0.101)).resolved_shape is Shape.CYLINDER
    )
    assert Item(
        id="x", name="can of tomato soup", dims=(0.066, 0.066, 0.1), shape=Shape.BOX
    ).resolved_shape is (Shape.BOX)
    assert Item(id="x", name="mystery widget", dims=(0.1, 0.1, 0.1)).resolved_shape is Shape.BOX
    # HOPE lists cans with their axis along y
    soup = Item(id="x", name="can of Alphabet Soup", dims=(0.0661, 0.0835, 0.0712))
    assert soup.axis == 1 and soup.placed_axis(0) == 1 and soup.placed_axis(2) == 2
    assert soup.flat_top(2) and not soup.flat_top(0)


def test_recorded_shape_must_match_the_scene():
    from ipack.verify import validate

    can = Item(id="can", dims=(0.08, 0.08, 0.12), shape=Shape.CYLINDER)
    sc = _scene(can)
    plan = make_plan(sc, [("can", (0, 0, 0), 0)], box=BOX)
    good = plan.model_copy(
        update={
            "placements": (
                plan.placements[0].model_copy(update={"shape": Shape.CYLINDER, "cylinder_axis": 2}),
            )
        }
    )
    assert validate(sc, good).ok
    bad = plan.model_copy(
        update={"placements": (plan.placements[0].model_copy(update={"shape": Shape.BOX}),)}
    )
    assert {v.kind for v in validate(sc, bad).violations} == {"shape"}
    axis = plan.model_copy(
        update={
            "placements": (
                plan.placements[0].model_copy(update={"shape": Shape.CYLINDER, "cylinder_axis": 0}),
            )
        }
    )
    assert {v.kind for v in validate(sc, axis).violations} == {"shape"}


def test_a_centre_beyond_a_round_rim_tips():
    """The strawberry on the can that the 50-scene stability bench saw tip 21 degrees: 61 % of
    its footprint over the can's bounding square and its centre inside that square, but outside
    the round top (the rectangle inscribed in the top holds a centre; a box top holds it all)."""
    can = Item(id="can", dims=(0.102, 0.102, 0.139), shape=Shape.CYLINDER)
    berry = Item(id="berry", dims=(0.044, 0.044, 0.055))
    sc = _scene(can, berry)
    rows = [("can", (0.001, 0.03, 0), 0), ("berry", (0.059, 0.013, 0.139), 0)]
    assert any("centre" in m for m in _support(sc, rows))
    # the same footprint on a box of the can's size stands
    block = Item(id="can", dims=(0.102, 0.102, 0.139))
    assert _support(_scene(block, berry), rows) == []
    # centred on the can it stands
    assert _support(sc, [("can", (0.001, 0.03, 0), 0), ("berry", (0.03, 0.059, 0.139), 0)]) == []


@pytest.mark.parametrize("solver", ["cpsat", "scip", "greedy"])
def test_every_backend_holds_centres_inside_a_round_rim(solver: str):
    """Four 25 mm slabs on the top of a can that fills the box floor: on a box top they all
    stand; on the can's round top the two outer slabs' centres lie beyond the inscribed
    rectangle, so the exact backends prove the scene infeasible and greedy finds nothing."""
    from ipack.solve import plan
    from ipack.verify import validate

    if solver == "scip":
        pytest.importorskip("pyscipopt")
    box = Container(id="c", dims=(0.1, 0.1, 0.2))
    slabs = [Item(id=f"s{k}", dims=(0.025, 0.1, 0.02), stack_base=False, upright=True) for k in range(4)]
    for shape, stands in ((Shape.BOX, True), (Shape.CYLINDER, False)):
        base = Item(id="base", dims=(0.1, 0.1, 0.12), shape=shape, upright=True)
        sc = Scene(items=[base, *slabs], containers=[box]).with_settings(
            time_limit=5, threads=1, deterministic=True, padding=0
        )
        p = plan(sc, solver=solver)
        assert p.status.has_solution == stands, (shape, p.status)
        if stands:
            assert validate(sc, p).ok
        elif solver != "greedy":
            assert p.status.value == "infeasible"


def _both(sc, rows) -> list[str]:
    """The support messages of the validator, checked against the all-pairs reference."""
    from tests.verify import bruteforce

    msgs = _support(sc, rows)
    ref = bruteforce.validate(sc, make_plan(sc, rows, box=BOX)).violations
    assert sorted(msgs) == sorted(v.message for v in ref if v.kind == "support")
    return msgs


def test_nothing_rests_on_an_overhang():
    """The butter of the 50-scene stability bench (hope-0-8): it rests 63 % on a box, centre
    inside, and stands alone; an orange on its overhanging part tips the pair. A board 62.5 %
    on a block carries what lies over the block, not what reaches past it."""
    block = Item(id="block", dims=(0.1, 0.1, 0.1))
    board = Item(id="board", dims=(0.16, 0.1, 0.02))
    weight = Item(id="weight", dims=(0.04, 0.1, 0.04))
    sc = _scene(block, board, weight)
    base = [("block", (0, 0, 0), 0), ("board", (0, 0, 0.1), 0)]
    assert _both(sc, base) == []
    assert _both(sc, [*base, ("weight", (0.05, 0, 0.12), 0)]) == []  # over the block
    for x in (0.08, 0.12):  # reaching past the block's edge, or wholly over the overhang
        msgs = _both(sc, [*base, ("weight", (x, 0, 0.12), 0)])
        assert msgs == ["item 'weight' rests on the overhang of 'board', beyond the tops that carry 'board'"]
    # the board on the floor, fully on a block, or bridging two blocks carries anywhere
    assert _both(sc, [("board", (0, 0, 0), 0), ("weight", (0.12, 0, 0.02), 0)]) == []
    wide = Item(id="block", dims=(0.16, 0.1, 0.1))
    assert _both(_scene(wide, board, weight), [*base, ("weight", (0.12, 0, 0.12), 0)]) == []
    other = Item(id="other", dims=(0.04, 0.1, 0.1))
    bridged = [*base, ("other", (0.12, 0, 0), 0), ("weight", (0.12, 0, 0.12), 0)]
    assert _both(_scene(block, other, board, weight), bridged) == []


def test_the_load_path_counts_a_top_one_grid_step_below():
    """A top within the grid below an item's bottom carries it (the validator's tolerance), so
    the load-path rule applies to it too."""
    block = Item(id="block", dims=(0.1, 0.1, 0.1))
    board = Item(id="board", dims=(0.16, 0.1, 0.02))
    weight = Item(id="weight", dims=(0.04, 0.1, 0.04))
    sc = _scene(block, board, weight)
    rows = [("block", (0, 0, 0), 0), ("board", (0, 0, 0.1), 0), ("weight", (0.12, 0, 0.1205), 0)]
    assert any("overhang" in m for m in _both(sc, rows))


@pytest.mark.parametrize(
    "roller",
    [
        Item(id="r", dims=(0.06, 0.06, 0.06), shape=Shape.SPHERE),
        Item(id="r", dims=(0.06, 0.06, 0.06), shape=Shape.CYLINDER, cylinder_axis=0),
    ],
    ids=["sphere", "lying-cylinder"],
)
def test_what_rolls_rests_wholly_on_tops(roller):
    """The peach beside a lying can on a can's top (boxed-0-47) and greedy's lying can on a
    can's top (hope-0-28) rolled off: a round item or a lying cylinder off the floor lies
    wholly over its supporters' tops (a round top: its inscribed rectangle)."""
    block = Item(id="block", dims=(0.1, 0.1, 0.1))
    sc = _scene(block, roller)
    assert roller.rolls(0)
    assert _both(sc, [("block", (0, 0, 0), 0), ("r", (0.02, 0.02, 0.1), 0)]) == []
    msgs = _both(sc, [("block", (0, 0, 0), 0), ("r", (0.05, 0.02, 0.1), 0)])  # 83 %, centre inside
    assert msgs == ["item 'r' rolls and reaches beyond the tops that carry it"]
    assert _both(sc, [("r", (0.15, 0, 0), 0)]) == []  # on the floor it may roll against walls
    upright = Item(id="r", dims=(0.06, 0.06, 0.06), shape=Shape.CYLINDER, cylinder_axis=2)
    assert _both(_scene(block, upright), [("block", (0, 0, 0), 0), ("r", (0.05, 0.02, 0.1), 0)]) == []
    # on a can's round top: inside the inscribed rectangle (14.6 mm in from each side) only
    can = Item(id="block", dims=(0.1, 0.1, 0.1), shape=Shape.CYLINDER, cylinder_axis=2)
    sc2 = _scene(can, roller)
    assert _both(sc2, [("block", (0, 0, 0), 0), ("r", (0.02, 0.02, 0.1), 0)]) == []
    assert any("rolls" in m for m in _both(sc2, [("block", (0, 0, 0), 0), ("r", (0.01, 0.02, 0.1), 0)]))
