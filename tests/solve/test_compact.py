"""Compaction of a layout towards the back-left walls (``ipack.solve.compact``)."""

from ipack import Container, Item, Scene
from ipack.model import Status
from ipack.solve.base import Solution
from ipack.solve.compact import compact
from ipack.solve.minbox.checks import _validated_plan
from ipack.solve.problem import build_problem


def _scene(dims: tuple[float, float, float], items: list[Item], padding: float = 0.0) -> Scene:
    return Scene(
        items=items,
        containers=[Container(id="minbox", dims=dims)],
        settings={"padding": padding, "grid": 0.001},
    )


def _cube(name: str, side: float = 0.1) -> Item:
    return Item(id=name, dims=(side, side, side))


def test_spread_layout_slides_into_the_smaller_box_and_validates():
    items = [_cube("a"), _cube("b"), _cube("c")]
    # a in the far corner, b on top of a, c to the side: 0.5 m wide as placed
    spread = Solution(
        "minbox", {0: (0, (400.0, 400.0, 0.0)), 1: (0, (400.0, 400.0, 100.0)), 2: (0, (150.0, 380.0, 0.0))}
    )
    small_scene = _scene((0.2, 0.1, 0.2), items)
    small = build_problem(small_scene)
    sol = compact(small, small.boxes[0], spread)
    assert sol is not None
    (_, pa), (_, pb), (_, pc) = sol.layout[0], sol.layout[1], sol.layout[2]
    assert pb[:2] == pa[:2] and pb[2] == pa[2] + 100  # b still rests squarely on a
    assert {pa[0], pc[0]} == {0.0, 100.0} and pa[1] == pc[1] == 0.0
    plan = _validated_plan(small_scene, (0.2, 0.1, 0.2), small, Status.FEASIBLE, sol, "compaction")
    assert plan.validated


def test_clearances_are_kept():
    items = [_cube("a"), _cube("b")]
    sc = _scene((0.3, 0.12, 0.1), items, padding=0.005)
    prob = build_problem(sc)
    sol = compact(
        prob, prob.boxes[0], Solution("minbox", {0: (0, (5.0, 5.0, 0.0)), 1: (0, (180.0, 5.0, 0.0))})
    )
    assert sol is not None
    assert sol.layout[1][1][0] == 115.0  # a's far side (105) + 2 x padding
    assert _validated_plan(sc, (0.3, 0.12, 0.1), prob, Status.FEASIBLE, sol, "compaction").validated


def test_a_stack_too_tall_for_the_box_is_no_layout():
    items = [_cube("a"), _cube("b")]
    tall = Solution("minbox", {0: (0, (0.0, 0.0, 0.0)), 1: (0, (0.0, 0.0, 100.0))})
    prob = build_problem(_scene((0.2, 0.2, 0.15), items))
    assert compact(prob, prob.boxes[0], tall) is None
