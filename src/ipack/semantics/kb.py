"""The item knowledge base: product classes with the properties a packer needs.

Loaded from ``ipack/data/knowledge_base.yaml`` (schema documented in that file). Written from
product semantics; never fitted to human-preference tables.
"""

from __future__ import annotations

from enum import Enum
from functools import lru_cache
from importlib import resources
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ipack.errors import IpackError
from ipack.model import Shape


class Rigidity(str, Enum):
    RIGID = "rigid"
    FIRM = "firm"
    SOFT = "soft"


class Temperature(str, Enum):
    FROZEN = "frozen"
    CHILLED = "chilled"
    AMBIENT = "ambient"


class Contamination(str, Enum):
    NONE = "none"
    CHEMICAL = "chemical"
    RAW_MEAT = "raw_meat"


class Top(str, Enum):
    """What the item's upper face offers as a base for another item."""

    FLAT = "flat"  # a flat face that carries load: box, can, carton, jar
    LIDDED = "lidded"  # a film, foil or snap lid (cup, tub, punnet, sealed tray): not a base
    DEFORMABLE = "deformable"  # gives way: bag, pouch, loaf, tube
    ROUND = "round"  # curved: fruit, balls; things roll off
    UNEVEN = "uneven"  # irregular: handles, caps, bunches, lying bottles


class Packaging(str, Enum):
    """The item's outer packaging."""

    LOOSE = "loose"  # none: fruit, vegetables, balls, crockery, tools
    CAN = "can"
    GLASS = "glass"
    BOTTLE = "bottle"  # plastic bottle
    CARTON = "carton"  # drinks carton, egg carton
    BOX = "box"  # cardboard box or hard plastic box
    BAG = "bag"
    TUB = "tub"  # cup or tub with a lid
    TRAY = "tray"  # film-sealed tray
    PUNNET = "punnet"
    TUBE = "tube"


def _default_top(v: dict[str, Any]) -> str:
    shape, rigidity, base = v.get("shape"), v.get("rigidity"), v.get("stack_base")
    if shape in ("sphere", Shape.SPHERE):
        return "round"
    if shape in ("bag", Shape.BAG) or rigidity in ("soft", Rigidity.SOFT):
        return "deformable"
    if base == "poor" or shape in ("irregular", Shape.IRREGULAR):
        return "uneven"
    return "flat"


def _default_packaging(v: dict[str, Any]) -> str:
    shape = Shape(v["shape"]).value if v.get("shape") is not None else "irregular"
    if shape == "bag":
        return "bag"
    if shape == "box":
        return "box"
    if shape == "cylinder":
        if v.get("breakable"):
            return "glass"
        return "can" if v.get("rigidity") in ("rigid", Rigidity.RIGID) else "bottle"
    return "loose"


class Properties(BaseModel):
    """Packing-relevant properties of a product class (units: kg, m). ``top`` and
    ``packaging`` default to what shape, rigidity and stacking base imply."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    @model_validator(mode="before")
    @classmethod
    def _derive_defaults(cls, data: Any) -> Any:
        if isinstance(data, dict):
            data = dict(data)
            if data.get("top") is None:
                data["top"] = _default_top(data)
            if data.get("packaging") is None:
                data["packaging"] = _default_packaging(data)
        return data

    shape: Shape
    rigidity: Rigidity
    crush_kg: float = Field(ge=0, description="Load on top it survives, kg (0 = none).")
    breakable: bool
    stack_base: str = Field(pattern="^(good|poor)$")
    temperature: Temperature
    wet: bool
    moisture_sensitive: bool
    contamination: Contamination
    food: bool
    ready_to_eat: bool
    upright: bool
    leaks: bool = Field(
        False, description="Liquid that leaks when laid down (cleaning liquids): kept upright like upright."
    )
    up: str = Field(
        "given",
        pattern="^(given|shortest|longest)$",
        description=(
            "Which side is 'up' for an item kept upright: given (the item's own h axis), "
            "shortest (a tray, punnet or egg carton lies lid up on its largest face) or longest "
            "(a carton or bottle stands on its smallest face), whatever frame the dims came in."
        ),
    )
    top: Top
    packaging: Packaging


class ItemClass(BaseModel):
    """One product class of the knowledge base."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    id: str
    family: str
    aliases: tuple[str, ...]
    dims: tuple[float, float, float]
    mass: tuple[float, float]
    props: Properties

    @property
    def typical_mass(self) -> float:
        """Midpoint of the mass range, kg."""
        return (self.mass[0] + self.mass[1]) / 2

    @property
    def generic(self) -> bool:
        """A packaging-only fallback class (e.g. 'can', 'bottle')."""
        return self.id.startswith("generic_")


#: Properties assumed for items the knowledge base does not recognise: treat them as
#: moderately fragile food with a poor stacking base, so nothing heavy lands on them.
UNKNOWN = Properties(
    shape=Shape.IRREGULAR,
    rigidity=Rigidity.FIRM,
    crush_kg=0.25,
    breakable=False,
    stack_base="poor",
    temperature=Temperature.AMBIENT,
    wet=False,
    moisture_sensitive=False,
    contamination=Contamination.NONE,
    food=True,
    ready_to_eat=True,
    upright=False,
    top=Top.UNEVEN,
    packaging=Packaging.LOOSE,
)


class KnowledgeBase(BaseModel):
    """All classes, by id."""

    version: int
    classes: dict[str, ItemClass]

    def __len__(self) -> int:
        return len(self.classes)

    def get(self, class_id: str) -> ItemClass:
        try:
            return self.classes[class_id]
        except KeyError:
            raise IpackError(f"unknown knowledge-base class '{class_id}'") from None


def parse_kb(data: dict[str, Any], origin: str = "knowledge base") -> KnowledgeBase:
    """Build a KnowledgeBase from its YAML structure (families + classes)."""
    families = data.get("families", {})
    classes: dict[str, ItemClass] = {}
    for row in data.get("classes", []):
        row = dict(row)
        cid = row.get("id", "?")
        fam = row.get("family")
        if fam not in families:
            raise IpackError(f"{origin}: class '{cid}' names unknown family '{fam}'")
        base = {k: row.pop(k) for k in ("id", "family", "aliases", "dims", "mass")}
        props = {**families[fam], **row}
        try:
            cls = ItemClass(**base, props=Properties(**props))
        except ValidationError as e:
            raise IpackError(f"{origin}: class '{cid}': {e.errors()[0]['msg']}") from None
        if cid in classes:
            raise IpackError(f"{origin}: duplicate class id '{cid}'")
        classes[cid] = cls
    return KnowledgeBase(version=int(data.get("version", 0)), classes=classes)


@lru_cache(maxsize=1)
def default_kb() -> KnowledgeBase:
    """The bundled knowledge base."""
    text = resources.files("ipack.data").joinpath("knowledge_base.yaml").read_text("utf-8")
    # the C loader when PyYAML has it: the pure-Python one takes about 1 s for this file,
    # paid by the first plan of every process
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return parse_kb(yaml.load(text, Loader=loader), "knowledge_base.yaml")
