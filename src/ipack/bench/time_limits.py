"""Time-limit rows of ``ipack bench robustness``: plan growing scenes with a time limit and
check that the answer comes within 1.2x the limit plus validation (a validated plan, or a
message that says why there is none), or is a clear refusal beyond the supported size
(``ipack.solve.api.MAX_ITEMS``)."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from ipack.errors import IpackError
from ipack.model import Container, Scene

if TYPE_CHECKING:
    from ipack.bench.robustness import Row


def scale_scene(n: int, seed: int = 0) -> Scene:
    """``n`` grocery items in one container whose floor holds them all side by side (its area
    is the sum of their largest footprints / 0.8) and whose height is twice the tallest item:
    a scene the heuristic packs, so that a time-limit row times a plan, not a failure."""
    from ipack.bench.instances import random_scenes

    sc = random_scenes(n, 1, seed=seed)[0]
    floor = sum(sorted(it.dims)[1] * sorted(it.dims)[2] for it in sc.items) / 0.8
    side, height = floor**0.5, 2 * max(max(it.dims) for it in sc.items)
    return sc.with_containers([Container(id="big", dims=(side, side, height))])


def time_limits(sizes: list[int], limit: float) -> list[Row]:
    """Plan ``n`` items with ``limit`` seconds (knowledge constraints): the answer within
    1.2x the limit plus validation, or a clear refusal beyond the supported size."""
    from ipack.bench.robustness import Row
    from ipack.pipeline import plan

    rows: list[Row] = []
    for n in sizes:
        row = Row(f"time limit at {n:,} items")
        sc = scale_scene(n).with_settings(time_limit=limit, threads=1)
        t0 = time.perf_counter()
        try:
            p = plan(sc, "knowledge")
        except IpackError as e:
            row.add("supports at most" in str(e), str(e))
            row.notes.append(f"refused in {time.perf_counter() - t0:.2f} s: {str(e)[:150]}")
            rows.append(row)
            continue
        wall, tm = time.perf_counter() - t0, p.timings
        answered = p.validated if p.status.has_solution else bool(p.message)
        in_time = wall <= 1.2 * limit + tm.validate_s + 0.05
        row.add(in_time and answered, f"{wall:.2f} s for a {limit:g} s limit ({p.status.value})")
        what = f"found by {p.found_by}" if p.status.has_solution else f"no plan: {_tail(p.message)}"
        row.notes.append(
            f"{wall:.2f} s ({p.status.value}, {what}): constraints "
            f"{p.derivation.seconds if p.derivation else 0:.2f} s, heuristic {tm.heuristic_s:.2f} s, "
            f"solve {tm.solve_s:.2f} s, validation {tm.validate_s:.2f} s"
        )
        rows.append(row)
    return rows


def time_limit_sizes() -> tuple[int, ...]:
    """The sizes of the time-limit rows: 10, 100, 300, 1,000, 10,000 and the supported size
    (beyond ``MAX_ITEMS`` a row checks the refusal)."""
    from ipack.solve.api import MAX_ITEMS

    return tuple(sorted({10, 100, 300, 1_000, 10_000, MAX_ITEMS}))


def _tail(message: str, n: int = 120) -> str:
    """The last part of ``message`` (its last clause says why), cut at a word, not inside one."""
    if len(message) <= n:
        return message
    cut = message[-n:]
    return "..." + cut[cut.find(" ") + 1 :] if " " in cut else "..." + cut
