"""Beyond ``EXACT_MAX_ITEMS`` items the min-box search runs no exact solve, as ``plan`` does
(issue 20: CP-SAT found no packing within its limit there, and built a 4 s model to say so)."""

import pytest

from ipack.model import Status
from ipack.solve.api import EXACT_MAX_ITEMS
from ipack.solve.minbox import minbox
from tests.conftest import cubes


@pytest.mark.parametrize("n", [EXACT_MAX_ITEMS, EXACT_MAX_ITEMS + 1])
def test_beyond_exact_max_items_a_box_the_heuristics_leave_open_stays_undecided(monkeypatch, n):
    """The heuristics decide a large scene's box (with the restarts of a heuristic-only
    search), or nothing does: no exact solve is called beyond EXACT_MAX_ITEMS."""
    from ipack.solve.cpsat import CpSatBackend
    from ipack.solve.minbox import checks

    class Solved(Exception):
        pass

    def solve(self, prob, time_limit, hint=None, shared=None):  # type: ignore[no-untyped-def]
        raise Solved

    tries: list[int] = []

    def nothing(prob, box, t, *a):  # type: ignore[no-untyped-def]
        tries.append(t)
        return None, ""

    monkeypatch.setattr(checks, "infeasible_reason", lambda prob, box: None)
    monkeypatch.setattr(checks, "heuristic_packing", nothing)
    monkeypatch.setattr(CpSatBackend, "solve", solve)
    sc = cubes(n, 0.01, (1, 1, 1), threads=1)
    if n <= EXACT_MAX_ITEMS:
        with pytest.raises(Solved):
            checks.settle_box(sc, (0.5, 0.5, 0.5), "cpsat", 5.0)
        assert tries == [checks.LOCAL_SEARCH_TRIES]
    else:
        out = checks.settle_box(sc, (0.5, 0.5, 0.5), "cpsat", 5.0)
        assert out == (Status.UNKNOWN, None, False, "too-large")
        assert tries == [checks.HEURISTIC_ONLY_TRIES]


def test_beyond_exact_max_items_the_paper_polish_builds_no_cp_sat_model(monkeypatch):
    """A large scene's search finds its box with the heuristics and keeps their validated plan:
    no final CP-SAT re-plan (which built the whole model first)."""
    from ipack.solve.minbox import refine

    called: list[int] = []
    monkeypatch.setattr(refine, "_polish_work", lambda *a, **k: called.append(1))
    res = minbox(cubes(EXACT_MAX_ITEMS + 1, 0.05, (1, 1, 1), threads=1), shape="cube", protocol="paper")
    assert res.plan is not None and res.plan.validated
    assert called == []
    assert res.solver_calls == 0 and all(c.decided_by != "cpsat" for c in res.calls)
