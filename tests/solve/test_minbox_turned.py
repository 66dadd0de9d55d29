"""A paper-family box that does not hold the items lying is tried turned up before it counts as
too small (``_Family.turned``): the same box, the same volume, another side down."""

import pytest

from ipack import Container, Item, Scene
from ipack.solve.api import plan
from ipack.solve.minbox import BoxShape, _Family, minbox
from tests.conftest import independent_check

# a tuna can, a toothpaste tube and a toothbrush (the BoxED items of bench-solvers scene
# boxed-0-9 that keep the effect): lying, (0.195, a, a) needs a = 0.0898 m; turned up,
# (a, a, 0.195) holds them at a = 0.0859 m (the tube and the brush standing beside the can)
ITEMS = (
    Item(id="tuna", name="tuna fish can", dims=(0.085, 0.085, 0.033), mass=0.171),
    Item(id="paste", name="toothpaste tube", dims=(0.19, 0.05, 0.035), mass=0.11),
    Item(id="brush", name="toothbrush", dims=(0.19, 0.025, 0.02), mass=0.018),
)


def _scene() -> Scene:
    sc = Scene(items=ITEMS, containers=[Container(id="c", dims=(1, 1, 1))])
    return sc.with_settings(time_limit=10, threads=1, deterministic=True)


def test_turned_is_the_lying_box_stood_on_its_end():
    sc = _scene()
    fam = _Family(sc, BoxShape.PAPER, None)
    floor = 0.19 + 0.005
    assert fam.turned(0.1, fam.dims(0.1)) == pytest.approx((0.1, 0.1, floor))
    assert fam.turned(0.3, fam.dims(0.3)) is None  # a above the floor: a cube, nothing to turn
    assert fam.turned(0.03, fam.dims(0.03)) is None  # the can does not fit it standing either
    assert _Family(sc, BoxShape.CUBE, None).turned(0.1, (0.1, 0.1, 0.1)) is None


def test_a_box_too_small_lying_but_not_standing_is_not_the_search_floor():
    sc = _scene()
    res = minbox(sc, shape="paper", protocol="ipack")
    assert res.dims is not None and res.plan is not None and res.plan.validated
    a, b, c = res.dims
    assert a == pytest.approx(b) and c == pytest.approx(0.195) and a < 0.195  # stood on its end
    boxed = sc.with_containers([Container(id="minbox", dims=res.dims)])
    assert independent_check(boxed, res.plan) == []
    # the same box lying does not hold them: without the turn the search stopped above it
    lying = sc.with_containers([Container(id="lying", dims=(c, a, b))]).with_settings(objective="none")
    assert not plan(lying, explain=False).status.has_solution
    turned = [k for k in res.calls if k.dims[2] == pytest.approx(0.195) and k.dims[0] < 0.195]
    assert any(k.status.has_solution for k in turned)
