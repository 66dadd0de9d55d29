"""The greedy packing and its restarts are not tried again in a box inside one where they found
nothing before in the same search (``CheckModels.unpacked``, ``ipack.solve.minbox.checks``):
the exact solve decides such a box anyway, and on the bench-solvers searches the heuristics
never packed one. Compaction of the last layout is still tried, and the search's boxes and
plans stay those of a search that tries the heuristics on every box."""

import pytest

from ipack.bench.instances import grocery_scenes
from ipack.bench.methods import get_method
from ipack.model import Status
from ipack.solve.cpsat import CheckModels
from ipack.solve.minbox import checks, minbox
from ipack.solve.minbox.checks import settle_box


def _scene(name: str = "hope-0-14", method: str = "vanilla"):  # type: ignore[no-untyped-def]
    seed = int(name.split("-")[1])
    sc = next(s for s in grocery_scenes(20, seed) if s.name == name)
    return get_method(method).prepare(sc).with_settings(time_limit=10.0, threads=1, deterministic=True)


def _counting(monkeypatch):  # type: ignore[no-untyped-def]
    """Record the box of every greedy + restarts call."""
    seen: list[tuple[int, int, int]] = []
    real = checks.heuristic_packing

    def counted(prob, box, *a, **k):  # type: ignore[no-untyped-def]
        seen.append(box.dims)
        return real(prob, box, *a, **k)

    monkeypatch.setattr(checks, "heuristic_packing", counted)
    return seen


def test_no_greedy_in_a_box_inside_one_where_it_failed(monkeypatch):
    sc = _scene()
    seen = _counting(monkeypatch)
    models = CheckModels()
    # 0.2548 x 0.1562^2 holds the items, but not by the greedy packing (CP-SAT packs it)
    big, small, other = (0.2548, 0.1562, 0.1562), (0.2548, 0.1523, 0.1523), (0.1562, 0.1562, 0.2548)
    status, plan, solved, why = settle_box(sc, big, "cpsat", 10.0, None, models)
    assert status.has_solution and solved and why == "cpsat"
    assert len(seen) == 1 and models.unpacked == [seen[0]]
    status, plan, solved, why = settle_box(sc, small, "cpsat", 10.0, None, models)
    assert len(seen) == 1  # inside a box where the greedy found nothing: not tried
    assert why == "cpsat" and status.has_solution and plan is not None and plan.validated
    # the greedy found nothing there either, had it been tried
    fresh = CheckModels()
    assert settle_box(sc, small, "cpsat", 10.0, None, fresh)[3] == "cpsat" and len(seen) == 2
    # a box not inside (longer along z): tried
    settle_box(sc, other, "cpsat", 10.0, None, models)
    assert len(seen) == 3


def test_greedy_still_tried_where_no_exact_solve_decides(monkeypatch):
    """With a heuristic-only backend (or beyond EXACT_MAX_ITEMS) the heuristics are the whole
    search: every box gets them."""
    sc = _scene()
    seen = _counting(monkeypatch)
    models = CheckModels()
    for dims in ((0.2548, 0.1562, 0.1562), (0.2548, 0.1523, 0.1523)):
        settle_box(sc, dims, "greedy", 10.0, None, models)
    assert len(seen) == 2


@pytest.mark.parametrize(("name", "method"), [("hope-0-14", "vanilla"), ("boxed-0-1", "ipack")])
def test_the_search_finds_the_same_box_and_plan_as_with_greedy_on_every_box(monkeypatch, name, method):
    sc = _scene(name, method)
    res = minbox(sc, solver="cpsat", protocol="paper", shape="paper")
    assert res.plan is not None and res.plan.validated
    seen = _counting(monkeypatch)
    skipped = minbox(sc, solver="cpsat", protocol="paper", shape="paper")
    n_skip = len(seen)
    real = checks._heuristics

    def every_box(prob, box, hint, seed, tries, models=None, exact=False):  # type: ignore[no-untyped-def]
        return real(prob, box, hint, seed, tries)  # no search state: the greedy on every box

    monkeypatch.setattr(checks, "_heuristics", every_box)
    seen.clear()
    every = minbox(sc, solver="cpsat", protocol="paper", shape="paper")
    assert n_skip < len(seen)  # some boxes skipped the greedy
    assert skipped.dims == every.dims == res.dims
    assert skipped.plan is not None and every.plan is not None
    assert skipped.plan.placements == every.plan.placements
    assert [c.status for c in skipped.calls] == [c.status for c in every.calls]
    assert all(c.status is not Status.UNKNOWN for c in skipped.calls)
