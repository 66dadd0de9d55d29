"""Items to pack and containers to pack them into (SI units: metres, kilograms)."""

from __future__ import annotations

from enum import Enum
from functools import lru_cache

from pydantic import BaseModel, ConfigDict, Field, field_validator

from ipack.typed import Int32, Length, Mass, Volume


class Shape(str, Enum):
    """Coarse shape class of an item: what may rest on it, and how it is simulated."""

    BOX = "box"
    CYLINDER = "cylinder"
    SPHERE = "sphere"  #: round (fruit, balls): an ellipsoid inside its box
    IRREGULAR = "irregular"
    BAG = "bag"  #: deformable


@lru_cache(maxsize=4096)
def kb_shape(name: str) -> tuple[Shape, bool] | None:
    """(shape, stack_base good) of the knowledge-base class ``name`` matches, or None when the
    knowledge base does not recognise it (lazy import: the model does not need ipack.semantics)."""
    from ipack.semantics.kb import default_kb
    from ipack.semantics.matching import default_matcher

    matcher = default_matcher()
    m = matcher.match(name)
    if m.class_id is None or m.confidence < matcher.threshold:
        return None
    props = default_kb().get(m.class_id).props
    top = getattr(props, "top", None)  # flat | lidded | deformable | round | uneven
    return props.shape, props.stack_base == "good" and (top is None or top.value == "flat")


class Observation(BaseModel):
    """How perception saw an item: table pose, mask, where each estimate came from."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    detector: str = Field(description="Detector backend, e.g. 'depth'.")
    pose: tuple[float, float, float] = Field(
        description="On the table: x, y (m) of the footprint centre and yaw (rad) of its long "
        "side, in the world frame (table plane z = 0, z up)."
    )
    box: tuple[int, int, int, int] = Field(description="Pixel box x0, y0, x1, y1.")
    mask_rle: list[int] = Field(
        default_factory=list,
        description=("Mask run lengths over the row-major flattened image, starting with a run of 0s."),
    )
    image_size: tuple[int, int] = Field((0, 0), description="Width, height in pixels.")
    label_number: int | None = Field(None, description="Number drawn for the VLM.")
    sources: dict[str, list[float] | float | str] = Field(
        default_factory=dict,
        description="Each source's estimate, e.g. depth_dims, vlm_dims, "
        "kb_dims, vlm_mass, kb_mass, and what was used.",
    )
    confidence: float = Field(1.0, ge=0.0, le=1.0)


#: An ellipse's (a round top's) inscribed rectangle leaves (1 - 1/sqrt(2)) / 2 of each side of
#: the bounding rectangle free on each side (sides a/sqrt(2) x b/sqrt(2)).
INSCRIBED_INSET = (1 - 0.5**0.5) / 2


class Item(BaseModel):
    """One item. ``dims = [l, w, h]`` in metres along the item's own x, y, z axes."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    id: str = Field(min_length=1, description="Unique item id.")
    name: str = Field("", description="Free-text description, e.g. '6 eggs in a carton'.")
    dims: tuple[Length, Length, Length] = Field(description="[l, w, h] in metres.")
    mass: Mass | None = Field(None, description="Mass in kg, if known.")
    category: str | None = Field(None, description="Optional class, e.g. a preference class.")
    shape: Shape | None = Field(
        None,
        description="box | cylinder | sphere | irregular | bag; None: the knowledge-base class "
        "matched by name (or id), else box (see ``resolved_shape``).",
    )
    cylinder_axis: int | None = Field(
        None,
        ge=0,
        le=2,
        strict=True,
        description="For cylinders: the item axis (0 = l, 1 = w, 2 = h) the cylinder runs along; "
        "None: the side that differs from the other two (the round cross-section).",
    )
    stack_base: bool | None = Field(
        None,
        description="Whether its flat top may carry other items; None: the knowledge base "
        "(poor bases: fruit, punnets, lidded cups and tubs, bottles), else yes. Only a box's top "
        "and an upright cylinder's top are flat.",
    )
    volume: Volume | None = Field(
        None, description="True volume in m^3 (e.g. convex hull) for density; default l*w*h."
    )
    allowed_orientations: tuple[Int32, ...] | None = Field(
        None, description="Subset of orientation indices 0..5 (see ipack.model.orientation)."
    )
    upright: bool = Field(False, description="Keep the item's own h axis vertical.")
    observed: Observation | None = Field(None, description="Perception provenance, if any.")

    @field_validator("allowed_orientations")
    @classmethod
    def _check_orientations(cls, v: tuple[int, ...] | None) -> tuple[int, ...] | None:
        if v is None:
            return v
        if not v:
            raise ValueError("must list at least one orientation index (0..5)")
        bad = [k for k in v if not 0 <= k <= 5]
        if bad:
            raise ValueError(f"orientation indices must be 0..5, got {bad}")
        if len(set(v)) != len(v):
            raise ValueError("orientation indices must be unique")
        return tuple(v)

    @property
    def label(self) -> str:
        """Display name: the name if given, else the id."""
        return self.name or self.id

    @property
    def resolved_shape(self) -> Shape:
        """The scene's shape, else the knowledge base's, else box."""
        if self.shape is not None:
            return self.shape
        kb = kb_shape(self.name or self.id)
        return kb[0] if kb is not None else Shape.BOX

    @property
    def resolved_stack_base(self) -> bool:
        """Whether a flat top of this item may carry others (scene, else knowledge base, else yes)."""
        if self.stack_base is not None:
            return self.stack_base
        kb = kb_shape(self.name or self.id)
        return kb[1] if kb is not None else True

    @property
    def axis(self) -> int:
        """The item axis a cylinder runs along: given, else the side whose two others are
        closest to each other (ties: h)."""
        if self.cylinder_axis is not None:
            return self.cylinder_axis
        d = self.dims

        def spread(ax: int) -> float:
            a, b = (d[k] for k in range(3) if k != ax)
            return abs(a - b) / max(a, b)

        return min((2, 0, 1), key=spread)

    def placed_axis(self, k: int) -> int | None:
        """For a cylinder in orientation ``k``: the container axis (0 = x, 1 = y, 2 = z) its
        axis lies along; None for other shapes."""
        if self.resolved_shape is not Shape.CYLINDER:
            return None
        from ipack.model.orientation import PERMUTATIONS

        return PERMUTATIONS[k].index(self.axis)

    def flat_top(self, k: int) -> bool:
        """Whether items may rest on this item in orientation ``k``: a box's top or an upright
        cylinder's top, of an item that is a good stacking base."""
        if not self.resolved_stack_base:
            return False
        shape = self.resolved_shape
        return shape is Shape.BOX or (shape is Shape.CYLINDER and self.placed_axis(k) == 2)

    def rolls(self, k: int) -> bool:
        """Whether the item rolls in orientation ``k``: a round item, or a cylinder lying on
        its side. Off the floor it must rest wholly over the tops that carry it (a nudge rolls
        it; on an edge it rolls off)."""
        shape = self.resolved_shape
        return shape is Shape.SPHERE or (shape is Shape.CYLINDER and self.placed_axis(k) != 2)

    def top_inset(self, k: int) -> tuple[float, float]:
        """How far (x, y, metres) the top that holds a resting item's centre lies inside this
        item's footprint in orientation ``k``: 0 for a box; for an upright cylinder the
        rectangle inscribed in its round top (``INSCRIBED_INSET`` of each side on each side),
        so a centre over the corners of the bounding square, beyond the rim, tips."""
        if self.resolved_shape is not Shape.CYLINDER or not self.flat_top(k):
            return (0.0, 0.0)
        from ipack.model.orientation import placed_dims

        a, b, _ = placed_dims(self.dims, k)
        return (INSCRIBED_INSET * a, INSCRIBED_INSET * b)

    @property
    def box_volume(self) -> float:
        """Volume of the bounding box, m^3."""
        l, w, h = self.dims
        return l * w * h

    @property
    def effective_volume(self) -> float:
        """Volume used for density: ``volume`` if given, else the box volume (m^3)."""
        return self.volume if self.volume is not None else self.box_volume


class Container(BaseModel):
    """A candidate container. ``dims = [L, W, H]`` are inner dimensions in metres."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    id: str = Field(min_length=1)
    name: str = ""
    dims: tuple[Length, Length, Length] = Field(description="Inner [L, W, H] in metres.")
    max_mass: Mass | None = Field(None, description="Maximum total item mass, kg.")
    cost: float | None = Field(
        None,
        ge=0,
        le=1e12,
        allow_inf_nan=False,
        strict=True,
        description="Selection cost; default: inner volume.",
    )

    @property
    def volume(self) -> float:
        """Inner volume, m^3."""
        l, w, h = self.dims
        return l * w * h

    @property
    def effective_cost(self) -> float:
        """The cost used to rank containers: ``cost`` or the inner volume."""
        return self.cost if self.cost is not None else self.volume
