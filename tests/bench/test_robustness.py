"""The robustness campaign's own parts: the independent checker fails bad plans; the cheap
categories pass on the current code."""

from __future__ import annotations

from ipack.bench.robustness import check_plan, leaked_keys, table, tracebacks
from ipack.solve import plan
from tests.conftest import cubes


def test_checker_accepts_a_valid_plan_and_flags_broken_ones():
    sc = cubes(4, 0.1, (0.3, 0.3, 0.3), time_limit=5, threads=1)
    p = plan(sc, "greedy")
    assert check_plan(sc, p) == []
    a, b = p.placements[0], p.placements[1]
    moved = p.model_copy(
        update={"placements": (a, b.model_copy(update={"position": a.position}), *p.placements[2:])}
    )
    assert any("overlap" in e for e in check_plan(sc, moved))
    lifted = a.model_copy(update={"position": (a.position[0], a.position[1], 0.15)})
    floating = p.model_copy(update={"placements": (lifted, *p.placements[1:])})
    assert any("floats" in e or "overlap" in e for e in check_plan(sc, floating))
    assert check_plan(sc, p.model_copy(update={"placements": p.placements[1:]}))


def test_tracebacks_and_leaked_keys_categories_pass(tmp_path):
    rows = [tracebacks(tmp_path), leaked_keys(4)]
    assert all(r.tried > 0 and r.failed == 0 for r in rows), table(rows)


def test_time_limit_rows_refuse_beyond_the_supported_size_and_plan_below():
    from ipack.bench.time_limits import time_limit_sizes, time_limits
    from ipack.solve.api import MAX_ITEMS

    assert {10, 100, 1_000, 10_000} <= set(time_limit_sizes()) and MAX_ITEMS in time_limit_sizes()
    small, refused = time_limits([10, MAX_ITEMS + 1], 2.0)
    assert small.tried == 1 and "found by" in small.notes[-1]  # planned (time is the bench's concern)
    assert refused.passed == 1 and f"at most {MAX_ITEMS:,} items" in refused.notes[-1]
