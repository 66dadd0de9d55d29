"""What a smallest-box search asks for (box family, protocol) and what it returns."""

from __future__ import annotations

from enum import Enum

from pydantic import BaseModel, ConfigDict

from ipack.errors import IpackError
from ipack.model import ConstraintDerivation, Plan, Status
from ipack.typed import Vec3


class BoxShape(str, Enum):
    PAPER = "paper"
    CUBE = "cube"
    PROPORTIONAL = "proportional"
    FREE = "free"  #: paper family first, then every side shrunk on its own


class Protocol(str, Enum):
    PAPER = "paper"
    IPACK = "ipack"


#: What each family searches, in words (printed by ``ipack minbox``).
FAMILIES = {
    BoxShape.PAPER: (
        "paper family (max(a, largest item + 5 mm + 2 x padding), a, a); stood on its end where "
        "an upright item is taller than a"
    ),
    BoxShape.CUBE: "cube family (a, a, a)",
    BoxShape.PROPORTIONAL: "proportional family (the first candidate's proportions, scaled)",
    BoxShape.FREE: "free shape (every side on its own, from the paper family's box)",
}


def parse_search(shape: BoxShape | str, protocol: Protocol | str) -> tuple[BoxShape, Protocol]:
    """The shape and protocol by name; an unknown name is an error listing the valid ones."""
    try:
        shp = BoxShape(shape)
    except ValueError:
        raise IpackError(
            f"unknown box shape '{shape}'; choose " + ", ".join(s.value for s in BoxShape)
        ) from None
    try:
        proto = Protocol(protocol)
    except ValueError:
        raise IpackError(
            f"unknown protocol '{protocol}'; choose " + ", ".join(p.value for p in Protocol)
        ) from None
    return shp, proto


class MinBoxCall(BaseModel):
    """One feasibility check of the search."""

    model_config = ConfigDict(frozen=True)

    dims: Vec3
    status: Status
    seconds: float
    solved: bool  # False when decided without a solver call (a bound or a heuristic packing)
    #: what settled the box: a bound of ``ipack.solve.bounds`` (largest-item, volume, area,
    #: pairwise, floor), a heuristic packing (greedy, local-search), or the solver / check by name
    decided_by: str = ""


class MinBoxResult(BaseModel):
    """Outcome of a smallest-box search."""

    shape: BoxShape
    protocol: Protocol
    solver: str
    dims: Vec3 | None = None
    density: float | None = None
    plan: Plan | None = None
    calls: list[MinBoxCall] = []
    solver_calls: int = 0
    total_s: float = 0.0
    per_call_s: float = 0.0
    lower_bound_dims: Vec3
    lower_bound_volume: float
    gap: float | None = None  # box volume / lower-bound volume - 1
    infeasible_below: Vec3 | None = None
    infeasible_below_proven: bool = False
    message: str = ""
    derivation: ConstraintDerivation | None = None  # set by ipack.minbox (generated constraints)


def _note(res: MinBoxResult, text: str) -> None:
    """Append ``text`` to the result's message."""
    res.message = f"{res.message}; {text}" if res.message else text
