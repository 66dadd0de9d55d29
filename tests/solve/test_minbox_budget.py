"""A search budget shared out over the checks still to come (issue 20)."""

import pytest

from ipack.model import Status
from ipack.solve.minbox import minbox
from ipack.solve.minbox.family import _Budget
from tests.conftest import cubes


def test_a_budget_call_gets_its_share_of_what_is_left():
    sc = cubes(2, 0.1, (1, 1, 1), deterministic=True)
    b = _Budget(sc, 10.0, 4.0)
    assert b.limit(4) == pytest.approx(1.0)  # a quarter of 4 s of work
    assert b.limit(2) == pytest.approx(1.5)  # half of the 3 s left
    assert b.limit() == pytest.approx(1.5)  # the rest
    assert b.spent
    assert _Budget(sc, 10.0, None).limit(8) == 10.0  # no budget: the full limit per call
    assert _Budget(sc, 0.5, 4.0).limit(2) == 0.5  # never more than the call's own limit


def test_an_undecided_box_leaves_budget_for_the_checks_after_it(monkeypatch):
    """A check that decides nothing (CP-SAT at its limit) no longer spends the whole search
    budget: each check gets what is left over the bisection steps still to come."""
    from ipack.solve.minbox import search

    limits: list[float] = []

    def undecided(scene, dims, name, time_limit, hint=None, models=None):  # type: ignore[no-untyped-def]
        limits.append(time_limit)
        return Status.UNKNOWN, None, True, "cpsat"

    monkeypatch.setattr(search, "settle_box", undecided)
    sc = cubes(4, 0.1, (1, 1, 1), deterministic=True)
    res = minbox(sc, shape="cube", protocol="paper", time_limit=10.0, budget=4.0)
    assert res.plan is None
    assert len(limits) >= 3  # the old search gave the first check all 4 s and stopped
    assert max(limits) < 4.0 and sum(limits) <= 4.0 + 1e-9
