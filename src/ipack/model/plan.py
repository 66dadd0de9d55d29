"""A solved packing plan: one validated placement per item in one chosen container."""

from __future__ import annotations

from enum import Enum
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from ipack.model.constraints import Constraints
from ipack.model.item import Container, Shape
from ipack.typed import QuatWXYZ, Vec3

FRAME_DOC = (
    "container frame: origin at the inner floor's min corner, x along L, y along W, z up; "
    "metres; quaternions (w, x, y, z) rotate item-frame vectors into the container frame"
)


class Status(str, Enum):
    """Outcome of a solve, common to every backend."""

    OPTIMAL = "optimal"
    FEASIBLE = "feasible"
    INFEASIBLE = "infeasible"
    UNKNOWN = "unknown"

    @property
    def has_solution(self) -> bool:
        """True for optimal and feasible."""
        return self in (Status.OPTIMAL, Status.FEASIBLE)


class Placement(BaseModel):
    """Where one item goes. ``position`` is the min corner of its placed box."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    item_id: str
    container_id: str
    position: Vec3 = Field(description="Min corner [x, y, z], metres, container frame.")
    dims: Vec3 = Field(description="Placed extents [dx, dy, dz], metres.")
    orientation: int = Field(ge=0, le=5, description="Orientation index (ipack.model.orientation).")
    center: Vec3 = Field(description="Box centre [x, y, z], metres, container frame.")
    quat_wxyz: QuatWXYZ = Field(description="Item-to-container rotation, (w, x, y, z).")
    order: int = Field(ge=0, description="Placement step, 0 = first to place.")
    shape: Shape | None = Field(None, description="The item's shape (None: not recorded).")
    cylinder_axis: int | None = Field(
        None, ge=0, le=2, description="Cylinders: the container axis (0 = x, 1 = y, 2 = z) of its axis."
    )

    @property
    def top(self) -> float:
        """z of the top face, metres."""
        return self.position[2] + self.dims[2]


class Objective(BaseModel):
    """Objective values: container cost first, then the sum of bottom z (metres)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    container_cost: float | None = None
    sum_z: float | None = None


class Timings(BaseModel):
    """Wall-clock seconds spent in each phase."""

    model_config = ConfigDict(extra="forbid")

    total_s: float = 0.0
    heuristic_s: float = 0.0
    solve_s: float = 0.0
    validate_s: float = 0.0


class ConstraintDerivation(BaseModel):
    """Which constraints a generator added to the scene's own before planning (``ipack.plan``)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    generator: str = Field(description="The generator asked: none, knowledge, llm:..., a chain or a vote.")
    source: str = Field("", description="The generator that answered (one member of a fallback chain).")
    generated: Constraints = Field(
        Constraints(), description="The constraints it derived (merged with the scene's own)."
    )
    upright: tuple[str, ...] = Field((), description="Items it keeps upright.")
    warnings: tuple[str, ...] = Field((), description="What it could not place (unknown items, ...).")
    seconds: float = Field(0.0, ge=0, description="Wall-clock seconds spent generating (API calls included).")
    stats: dict[str, Any] = Field(
        default_factory=dict, description="The generator's own figures (LLM latency, tokens, cache hits)."
    )


class Plan(BaseModel):
    """The result of planning a scene."""

    model_config = ConfigDict(extra="forbid")

    scene_name: str = ""
    status: Status
    solver: str
    container_id: str | None = None
    container_dims: Vec3 | None = None
    container: Container | None = Field(
        None,
        description="The container itself when it is not one of the scene's candidates (the box "
        "of a min-box search); the validator checks the plan against it.",
    )
    placements: tuple[Placement, ...] = ()
    objective: Objective = Objective()
    timings: Timings = Timings()
    constraints: Constraints = Constraints()
    conflict: tuple[str, ...] = Field(
        (), description="When infeasible: a small set of constraints that cannot hold together."
    )
    message: str = ""
    found_by: str = Field(
        "",
        description="Which stage found the layout: the backend's name, or 'greedy' (or 'hint') when "
        "the backend found nothing within the limit and the validated heuristic layout is kept.",
    )
    validated: bool = Field(
        False,
        frozen=True,  # not assignable: ipack.verify.check returns the validated copy
        description="True once ipack.verify passed on this plan (set by ipack.verify.check only).",
    )
    derivation: ConstraintDerivation | None = Field(
        None, description="The generated constraints behind this plan (None: not planned by ipack.plan)."
    )
    frame: str = FRAME_DOC

    @property
    def order(self) -> list[str]:
        """Item ids in placement order."""
        return [p.item_id for p in sorted(self.placements, key=lambda p: p.order)]

    def placement(self, item_id: str) -> Placement:
        """The placement of one item (KeyError if absent)."""
        for p in self.placements:
            if p.item_id == item_id:
                return p
        raise KeyError(item_id)
