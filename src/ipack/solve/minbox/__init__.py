"""Smallest-box search: shrink a box family until the items no longer fit.

Box families (``shape``), all parametrised by one side ``a`` in metres:
- ``paper``: ``(max(a, floor), a, a)`` from a 0.5 m cube; the first side is never below the
  largest item dimension + 5 mm + 2 x padding (the paper's evaluation code). Where an item
  fits that box only standing on its end, ``(a, a, max(a, floor))`` (an egg carton or a
  bleach bottle that must stay upright and is taller than ``a``), the box stands: the same box
  turned up, of the same volume; otherwise it lies as in the paper;
- ``cube``: ``(a, a, a)``;
- ``proportional``: ``a * ref / ref[0]`` keeps a given box's proportions;
- ``free``: the ``paper`` family first, then every side on its own, which finds flatter or
  narrower boxes the one-parameter families cannot express. With CP-SAT and the ipack protocol
  one solve minimises the box volume directly (the product of the three sides, each within
  ``VOLUME_CAP`` times the box found; repeated around the new box while the optimum reaches a
  cap); otherwise coordinate descent bisects each side down to ``tol``.

Protocols:
- ``paper``: halve after a feasible solve, double after an infeasible one; once bracketed,
  bisect until every side's bracket is at most ``tol``; also stop as soon as the density of two
  consecutive feasible boxes differs by less than 0.01 (the authors' evaluation);
- ``ipack`` (default): start the bracket at the proven lower bound (no solve needed) and bisect
  to full convergence; every check stops at the first packing (``objective="none"``, seeded
  with the last feasible layout) and the final box is solved once more with the scene's own
  objective (items kept low).
Unknown outcomes (time limit without a solution) count as infeasible for the search and are
reported as such.

The package holds: ``result`` (shapes, protocols, the result models), ``family`` (box families,
geometric floors, the search budget), ``checks`` (one box: bounds, heuristics, one solve),
``refine`` (side-by-side and min-volume shrinking, preferences, polish) and ``search`` (the
search itself and the candidates check). The ``_`` helpers re-exported here stay importable
from ``ipack.solve.minbox`` as before the split.
"""

from ipack.solve.minbox.checks import LOCAL_SEARCH_TRIES, RACE_ROUNDS, settle_box
from ipack.solve.minbox.checks import _plan_box as _plan_box
from ipack.solve.minbox.checks import _validated_plan as _validated_plan
from ipack.solve.minbox.family import PAPER_MARGIN, PAPER_START, lower_bound
from ipack.solve.minbox.family import _Family as _Family
from ipack.solve.minbox.family import _fits_alone as _fits_alone
from ipack.solve.minbox.refine import VOLUME_CAP, reversed_preferences
from ipack.solve.minbox.result import FAMILIES, BoxShape, MinBoxCall, MinBoxResult, Protocol, parse_search
from ipack.solve.minbox.search import (
    MAX_SIDE,
    PAPER_DENSITY_STOP,
    PAPER_POLISH_S,
    PAPER_POLISH_WORK,
    against_candidates,
    minbox,
)

__all__ = [
    "FAMILIES",
    "LOCAL_SEARCH_TRIES",
    "MAX_SIDE",
    "PAPER_DENSITY_STOP",
    "PAPER_MARGIN",
    "PAPER_POLISH_S",
    "PAPER_POLISH_WORK",
    "PAPER_START",
    "RACE_ROUNDS",
    "VOLUME_CAP",
    "BoxShape",
    "MinBoxCall",
    "MinBoxResult",
    "Protocol",
    "against_candidates",
    "lower_bound",
    "minbox",
    "parse_search",
    "reversed_preferences",
    "settle_box",
]
