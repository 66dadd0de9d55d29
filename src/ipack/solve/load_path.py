"""The load-path rule of support on the grid, for the constructive heuristic (the CP-SAT and
SCIP models state it in their own terms; ``ipack.verify.load_path`` has the rule and why).

An item off the floor has a *span*: the rectangle (x0, y0, x1, y1, grid units) spanned by the
tops that carry it, each top shrunk by its inset (a round top's inscribed rectangle) and taken
with rounded-down dims. Not clipped to the item's own footprint: the checks below compare it
with rounded-up extents, which keeps them valid for the real geometry.
"""

from __future__ import annotations

from collections.abc import Sequence

#: (x0, y0, x1, y1) in grid units
Span = tuple[int, int, int, int]


def span_of(tops: Sequence[Span]) -> Span:
    """The rectangle spanned by the (inset, rounded-down) tops carrying an item."""
    x0, y0, x1, y1 = zip(*tops)
    return (min(x0), min(y0), max(x1), max(y1))


def within(span: Span, x0: int, y0: int, x1: int, y1: int) -> bool:
    """Whether the rectangle x0..x1, y0..y1 lies inside ``span``."""
    return span[0] <= x0 and span[1] <= y0 and x1 <= span[2] and y1 <= span[3]


def rests_off_overhang(
    x: int, y: int, d: Sequence[int], xk: int, yk: int, dk: Sequence[int], span_k: Span | None
) -> bool:
    """Whether an item at (x, y) with rounded-up dims ``d`` may rest on item k at (xk, yk) with
    rounded-up dims ``dk``: k stands on the floor (``span_k`` None), or their shared patch lies
    inside k's span (nothing rests on an overhang)."""
    if span_k is None:
        return True
    return within(span_k, max(x, xk), max(y, yk), min(x + d[0], xk + dk[0]), min(y + d[1], yk + dk[1]))


def roller_held(x: int, y: int, d: Sequence[int], span: Span) -> bool:
    """Whether a rolling item (round, or a lying cylinder) at (x, y) with rounded-up dims ``d``
    lies wholly inside the span of the tops that carry it."""
    return within(span, x, y, x + d[0], y + d[1])
