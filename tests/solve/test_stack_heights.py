"""The heights an item's bottom can rest at with support on (``stack_heights``): sums of the
heights of chains of other items with flat tops; CP-SAT's z domains keep every packing."""

from ipack import Container, Item, Scene
from ipack.model import Shape, Status
from ipack.solve.cpsat import CpSatBackend
from ipack.solve.cpsat_model import stack_heights
from ipack.solve.problem import build_problem


def _heights(bits: int) -> set[int]:
    return {v for v in range(bits.bit_length()) if bits >> v & 1}


def _scene(items: list[Item], dims: tuple[float, float, float]) -> Scene:
    sc = Scene(items=items, containers=[Container(id="b", dims=dims)])
    return sc.with_settings(objective="none", support=True)


def test_bottoms_rest_on_chains_of_other_items_with_flat_tops():
    """Two upright boxes (10 and 20 mm tall) and a ball (no flat top): each item's bottom can be
    at 0 or at the summed heights of the *other* flat-topped items, never on the ball."""
    items = [
        Item(id="a", dims=(0.05, 0.05, 0.01), upright=True),
        Item(id="b", dims=(0.05, 0.05, 0.02), upright=True),
        Item(id="ball", dims=(0.03, 0.03, 0.03), shape=Shape.SPHERE),
    ]
    prob = build_problem(_scene(items, (0.2, 0.2, 0.2)).with_settings(grid=0.001))
    hs = stack_heights(prob, 200)
    assert _heights(hs[0]) == {0, 20}
    assert _heights(hs[1]) == {0, 10}
    assert _heights(hs[2]) == {0, 10, 20, 30}
    assert _heights(stack_heights(prob, 25)[2]) == {0, 10, 20}  # capped at the box height


def test_a_tower_that_needs_every_chain_height_is_still_found():
    """Three 40 mm cubes in a 42 x 42 x 130 mm box stand only as one tower: the z domains (with
    holes) must hold 40 and 80 mm, and CP-SAT finds the tower; one 39 mm tall box less height
    leaves no packing."""
    cubes = [Item(id=f"c{k}", dims=(0.04, 0.04, 0.04)) for k in range(3)]
    for height, want in ((0.13, {Status.OPTIMAL, Status.FEASIBLE}), (0.119, {Status.INFEASIBLE})):
        prob = build_problem(_scene(cubes, (0.042, 0.042, height)))
        out = CpSatBackend().solve(prob, 10.0)
        assert out.status in want
        if out.solution is not None:
            zs = sorted(round(p[2]) for _, p in out.solution.layout.values())
            assert zs == [0, 40, 80]
