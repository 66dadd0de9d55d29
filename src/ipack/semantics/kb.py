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
from pydantic import BaseModel, ConfigDict, Field, ValidationError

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


class Properties(BaseModel):
    """Packing-relevant properties of a product class (units: kg, m)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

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
    return parse_kb(yaml.safe_load(text), "knowledge_base.yaml")
