"""A packing problem: items, candidate containers, constraints and solver settings."""

from __future__ import annotations

from enum import Enum
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ipack.model.constraints import Constraints, class_ends
from ipack.model.item import Container, Item
from ipack.model.orientation import ALL_ORIENTATIONS, UPRIGHT_ORIENTATIONS, placed_dims
from ipack.typed import DEFAULT_GRID, Int32, Length, NonNegLength

#: Bounds the backends accept: CP-SAT takes 32-bit worker counts and seeds; no solve runs 10^6 s.
MAX_TIME_LIMIT = 1e6
MAX_THREADS = 1024


class OrientationPolicy(str, Enum):
    """Which of the six orientations an item may take (per-item settings override it)."""

    ANY = "any"  #: all six axis permutations
    STABLE = "stable"  #: shortest side vertical (both yaw turns)


class Settings(BaseModel):
    """Solver-facing settings of a scene."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    padding: NonNegLength = Field(
        0.0,
        description="Horizontal clearance around every item, metres: items keep 2*padding "
        "apart side by side and padding from the walls. Stacked items touch. Hardware mode: 0.005.",
    )
    orientation: OrientationPolicy = OrientationPolicy.ANY
    support: bool = Field(
        True,
        description="Every item rests on the floor or on the flat tops (a box's top, an upright "
        "cylinder's top, of a good stacking base) of one or more items: at least min_support of "
        "its footprint lies on them and the footprint centre lies inside the rectangle spanned "
        "by the supported patches.",
    )
    min_support: float = Field(
        0.6,
        gt=0,
        le=1,
        allow_inf_nan=False,
        description="Share of an item's footprint that must rest on flat tops (when not on the floor).",
    )
    support_margin: NonNegLength = Field(
        0.0,
        description="How far (metres) the centre of an item's footprint must lie inside the "
        "rectangle spanned by its supported patches; 0 allows the centre on the edge.",
    )
    time_limit: float = Field(
        30.0,
        gt=0,
        le=MAX_TIME_LIMIT,
        allow_inf_nan=False,
        strict=True,
        description="Seconds per solve (at most 10^6).",
    )
    solver: str = Field("cpsat", description="Backend name: cpsat, scip or greedy.")
    grid: Length = Field(
        DEFAULT_GRID, ge=1e-5, le=1.0, description="Integer grid of the cpsat backend, metres (1e-5 to 1)."
    )
    threads: Int32 = Field(0, le=MAX_THREADS, description="Solver threads; 0 = all cores (at most 8).")
    seed: Int32 = Field(0, description="Random seed handed to the solver (0 to 2^31 - 1).")
    deterministic: bool = Field(
        False,
        description="Reproducible solves: cpsat runs one worker and stops on a work budget "
        "(deterministic time = time_limit) instead of the clock, so the same scene gives the "
        "same plan on any machine; the clock (3 x time_limit) is only a safety net.",
    )
    objective: Literal["sum_z", "none"] = Field(
        "sum_z",
        description="sum_z: keep items low (minimise the summed bottom heights); none: stop at "
        "the first feasible packing (fast feasibility checks, e.g. inside the box search).",
    )


class Scene(BaseModel):
    """Everything a solver needs. Container frame: origin at the inner floor's min corner,
    x along the container's L, y along W, z up (metres)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    name: str = ""
    items: tuple[Item, ...] = Field(min_length=1)
    containers: tuple[Container, ...] = Field(min_length=1)
    constraints: Constraints = Constraints()
    settings: Settings = Settings()

    @model_validator(mode="after")
    def _check_references(self) -> Scene:
        seen: set[str] = set()
        for it in self.items:
            if it.id in seen:
                raise ValueError(f"duplicate item id '{it.id}'")
            seen.add(it.id)
        cids: set[str] = set()
        for box in self.containers:
            if box.id in cids:
                raise ValueError(f"duplicate container id '{box.id}'")
            cids.add(box.id)
        for ns in self.constraints.no_stack_on:
            _check_pair(ns.describe(), ns.bottom, ns.top, seen, "bottom", "top")
        for nc in self.constraints.no_contact:
            _check_pair(nc.describe(), nc.a, nc.b, seen, "a", "b")
        for pb in self.constraints.prefer_below:
            _check_pair(pb.describe(), pb.lower, pb.upper, seen, "lower", "upper")
        _check_classes(self.constraints, seen)
        return self

    def item(self, item_id: str) -> Item:
        """The item with this id (KeyError if absent)."""
        for it in self.items:
            if it.id == item_id:
                return it
        raise KeyError(item_id)

    def container(self, container_id: str) -> Container:
        """The container with this id (KeyError if absent)."""
        for c in self.containers:
            if c.id == container_id:
                return c
        raise KeyError(container_id)

    def allowed_orientations(self, item: Item) -> tuple[int, ...]:
        """Orientation indices ``item`` may take: per-item setting, else the scene policy."""
        if item.allowed_orientations is not None:
            return item.allowed_orientations
        if item.upright:
            return UPRIGHT_ORIENTATIONS
        if self.settings.orientation is OrientationPolicy.STABLE:
            shortest = min(item.dims)
            return tuple(k for k in ALL_ORIENTATIONS if placed_dims(item.dims, k)[2] == shortest)
        return ALL_ORIENTATIONS

    def with_constraints(self, constraints: Constraints) -> Scene:
        """A copy with the constraints replaced."""
        return self.model_copy(update={"constraints": constraints})

    def with_containers(self, containers: tuple[Container, ...] | list[Container]) -> Scene:
        """A copy with the candidate containers replaced."""
        return self.model_copy(update={"containers": tuple(containers)})

    def with_settings(self, **changes: object) -> Scene:
        """A copy with some settings changed (validated)."""
        data = self.settings.model_dump() | changes
        return self.model_copy(update={"settings": Settings.model_validate(data)})

    @property
    def item_volume(self) -> float:
        """Sum of the items' effective volumes, m^3."""
        return sum(it.effective_volume for it in self.items)

    @property
    def total_mass(self) -> float | None:
        """Sum of item masses in kg, or None if any mass is unknown."""
        if any(it.mass is None for it in self.items):
            return None
        return sum(it.mass for it in self.items)  # type: ignore[misc]


def _check_pair(desc: str, a: str, b: str, ids: set[str], fa: str, fb: str) -> None:
    for field, ref in ((fa, a), (fb, b)):
        if ref not in ids:
            raise ValueError(f"constraint names unknown item id '{ref}' in field '{field}': {desc}")
    if a == b:
        raise ValueError(f"constraint pairs item '{a}' with itself: {desc}")


def _check_classes(constraints: Constraints, ids: set[str]) -> None:
    """Every class names known items, each once, and every class constraint known classes."""
    classes: set[str] = set()
    for c in constraints.classes:
        if c.id in classes:
            raise ValueError(f"duplicate class id '{c.id}'")
        classes.add(c.id)
        if len(set(c.items)) != len(c.items):
            raise ValueError(f"class '{c.id}' lists an item twice")
        for ref in c.items:
            if ref not in ids:
                raise ValueError(f"class '{c.id}' names unknown item id '{ref}'")
    for cc in constraints.class_constraints:
        for field, ref in zip(("first", "second"), class_ends(cc)):
            if ref not in classes:
                raise ValueError(f"constraint names unknown class '{ref}' ({field} class): {cc.describe()}")
