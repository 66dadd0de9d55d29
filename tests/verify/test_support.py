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
