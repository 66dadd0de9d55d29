"""Soft ``prefer_below``: decides the stacking order where geometry leaves a choice, never
makes a plan infeasible or invalid."""

import pytest

from ipack import Constraints, Container, Item, NoStackOn, PreferBelow, Scene
from ipack.metrics.consistency import overlap_pairs
from ipack.solve import plan
from ipack.verify import validate


def _stacked(prefer=(), hard=()):
    # the box holds one 10 x 10 cm footprint: the two items must stack
    items = [Item(id="a", dims=(0.1, 0.1, 0.05)), Item(id="b", dims=(0.1, 0.1, 0.05))]
    cons = Constraints(no_stack_on=tuple(hard), prefer_below=tuple(prefer))
    return Scene(
        items=items, containers=[Container(id="c", dims=(0.1, 0.1, 0.1))], constraints=cons
    ).with_settings(orientation="stable", time_limit=10)


@pytest.mark.parametrize("lower,upper", [("a", "b"), ("b", "a")])
def test_preference_decides_the_order(lower, upper):
    sc = _stacked([PreferBelow(lower=lower, upper=upper, reason="test")])
    p = plan(sc, "cpsat")
    assert p.validated and overlap_pairs(p) == [(lower, upper)]


def test_preference_never_beats_a_hard_constraint():
    sc = _stacked([PreferBelow(lower="a", upper="b")], [NoStackOn(bottom="a", top="b")])
    p = plan(sc, "cpsat")
    assert p.validated and overlap_pairs(p) == [("b", "a")]


def test_reversed_preference_is_not_a_violation():
    sc = _stacked([PreferBelow(lower="a", upper="b")])
    # a plan made under the opposite preference stacks b below a: still valid for sc
    rev = plan(_stacked([PreferBelow(lower="b", upper="a")]), "cpsat")
    assert overlap_pairs(rev) == [("b", "a")]
    assert validate(sc, rev.model_copy(update={"constraints": sc.constraints})).ok
