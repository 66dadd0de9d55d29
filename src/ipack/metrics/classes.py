"""Preference classes for items through the knowledge base.

A preference table (BoxED's or a survey's) names its own classes ("005_tomato_soup_can").
Each table class is matched into the knowledge base by its readable name; an item is matched
by its name. The item's preference class is then the table class of the same knowledge-base
class, else the nearest table class of the same family, else the nearest table class overall,
"nearest" by the knowledge base's packing features (shape, rigidity, base, breakability, crush
tolerance, food, temperature) and by mass and volume. Every match says how it was made.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

from ipack.model import Item, Scene
from ipack.semantics import KnowledgeBase, default_kb
from ipack.semantics.kb import Properties
from ipack.semantics.matching import Matcher
from ipack.semantics.profile import profile

_RIGIDITY = {"rigid": 0, "firm": 1, "soft": 2}


@dataclass(frozen=True)
class PrefClass:
    """A preference-table class with the knowledge-base class its readable name matches."""

    id: str
    name: str
    kb_class: str | None
    family: str | None
    mass: float | None  # kg
    volume: float | None  # m^3 of the bounding box


@dataclass(frozen=True)
class ClassMatch:
    """How one item got its preference class (``pref_class`` None: unscored)."""

    item_id: str
    pref_class: str | None
    how: str  # mapping | category | same class | same family | nearest | unknown
    kb_class: str | None = None
    distance: float | None = None
    family: str | None = None

    def describe(self) -> str:
        """One human line, e.g. "beans -> 005_tomato_soup_can (same family canned: ...)"."""
        if self.pref_class is None:
            why = f"knowledge-base class {self.kb_class}" if self.kb_class else "not in the knowledge base"
            return f"{self.item_id} -> no preference class ({why}; its pairs are unscored)"
        if self.how == "mapping":
            detail = "from --classes"
        elif self.how == "category":
            detail = "the item's category"
        elif self.how == "same class":
            detail = f"same knowledge-base class {self.kb_class}"
        else:
            where = f"same family {self.family}" if self.how == "same family" else "nearest of all classes"
            detail = f"{where}: {self.kb_class} by features, distance {self.distance:.2f}"
        return f"{self.item_id} -> {self.pref_class} ({detail})"


def _boxed_names() -> dict[str, tuple[str, float, float]]:
    """BoxED class -> (readable name, mass kg, box volume m^3) from the bundled object list."""
    text = resources.files("ipack.data").joinpath("boxed_objects.csv").read_text("utf-8")
    out = {}
    for row in csv.DictReader(text.splitlines()):
        vol = float(row["length_m"]) * float(row["width_m"]) * float(row["height_m"])
        out[row["class"]] = (row["name_readable"], float(row["mass_kg"]), vol)
    return out


@lru_cache(maxsize=1)
def _boxed() -> dict[str, tuple[str, float, float]]:
    return _boxed_names()


def readable(class_id: str) -> str:
    """A table class id as words: '005_tomato_soup_can' -> 'tomato soup can'."""
    return re.sub(r"^\d+[_ ]+", "", class_id).replace("_", " ").strip()


def preference_classes(
    table_classes: set[str] | list[str], kb: KnowledgeBase | None = None
) -> list[PrefClass]:
    """Every table class, sorted, with its knowledge-base class (None if its name matches none)."""
    kb = kb or default_kb()
    matcher = _matcher(kb)
    out = []
    for cid in sorted(table_classes):
        name, mass, vol = _boxed().get(cid, (readable(cid), None, None))
        m = matcher.match(name)
        kbc = kb.classes.get(m.class_id) if m.class_id and m.confidence >= matcher.threshold else None
        if kbc is not None and mass is None:
            mass = kbc.typical_mass
            vol = math.prod(kbc.dims)
        out.append(PrefClass(cid, name, kbc.id if kbc else None, kbc.family if kbc else None, mass, vol))
    return out


def _matcher(kb: KnowledgeBase) -> Matcher:
    return _default_matcher() if kb is default_kb() else Matcher(kb)


@lru_cache(maxsize=1)
def _default_matcher() -> Matcher:
    return Matcher(default_kb())


def feature_distance(
    a: Properties, b: Properties, mass: tuple[float, float], vol: tuple[float, float]
) -> float:
    """Distance between two classes' packing features (0 = same features, mass and volume)."""
    d = 1.0 * (a.shape != b.shape)
    d += 0.5 * abs(_RIGIDITY[a.rigidity.value] - _RIGIDITY[b.rigidity.value])
    d += 0.75 * (a.stack_base != b.stack_base) + 0.75 * (a.breakable != b.breakable)
    d += 0.3 * abs(math.log((a.crush_kg + 0.05) / (b.crush_kg + 0.05)))
    d += 0.5 * (a.food != b.food) + 0.25 * (a.temperature != b.temperature) + 0.25 * (a.upright != b.upright)
    if min(mass) > 0:
        d += 0.4 * abs(math.log(mass[0] / mass[1]))
    if min(vol) > 0:
        d += 0.2 * abs(math.log(vol[0] / vol[1]))
    return d


def nearest_class(item: Item, classes: list[PrefClass], kb: KnowledgeBase | None = None) -> ClassMatch:
    """The table class nearest to ``item`` through the knowledge base (see the module doc)."""
    kb = kb or default_kb()
    prof = profile(item, _matcher(kb), kb)
    kb_id = prof.match.class_id
    if kb_id is None or kb_id not in kb.classes:
        return ClassMatch(item.id, None, "unknown")
    own = kb.get(kb_id)
    known = [c for c in classes if c.kb_class is not None]
    same = [c for c in known if c.kb_class == kb_id]
    if same:
        return ClassMatch(item.id, same[0].id, "same class", kb_id, 0.0, own.family)
    family = [c for c in known if c.family == own.family]
    pool, how = (family, "same family") if family else (known, "nearest")
    if not pool:
        return ClassMatch(item.id, None, "unknown", kb_id, family=own.family)
    vol = item.box_volume
    scored = []
    for c in pool:
        other = kb.get(c.kb_class)  # type: ignore[arg-type]
        d = feature_distance(prof.props, other.props, (prof.mass, c.mass or 0.0), (vol, c.volume or 0.0))
        scored.append((d, c.id))
    d, cid = min(scored)
    return ClassMatch(item.id, cid, how, kb_id, round(d, 3), own.family)


def match_classes(
    scene: Scene,
    table_classes: set[str],
    mapping: dict[str, str] | None = None,
    kb: KnowledgeBase | None = None,
) -> dict[str, ClassMatch]:
    """Preference class of every item: ``mapping``, else a ``category`` the table knows, else the
    nearest table class through the knowledge base (None where nothing matches)."""
    classes: list[PrefClass] | None = None
    out: dict[str, ClassMatch] = {}
    for it in scene.items:
        if mapping and it.id in mapping:
            out[it.id] = ClassMatch(it.id, mapping[it.id], "mapping")
        elif it.category and it.category in table_classes:
            out[it.id] = ClassMatch(it.id, it.category, "category")
        else:
            if classes is None:
                classes = preference_classes(table_classes, kb)
            out[it.id] = nearest_class(it, classes, kb)
    return out
