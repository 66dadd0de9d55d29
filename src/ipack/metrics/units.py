"""Plausibility of a scene's units: dims in metres and masses in kilograms.

A scene written in millimetres or grams is valid input, so nothing rejects it; these checks
warn instead. Every length must lie within 1 mm - 5 m, and an item whose name matches a
knowledge-base class may not be more than ``FACTOR`` times larger or smaller than the class's
typical size (or mass range).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ipack.model import Container, Item, Scene

if TYPE_CHECKING:
    from ipack.semantics import ItemClass

MIN_SIDE = 0.001  # m
MAX_SIDE = 5.0  # m
FACTOR = 10.0  #: "far outside": this many times the knowledge base's size or mass range


def _guess(ratio: float, unit: str) -> str:
    """A hint naming the likely unit mistake for a ratio to the expected value."""
    hints = {"m": [(1000, "millimetres"), (100, "centimetres")], "kg": [(1000, "grams")]}
    for k, name in hints[unit]:
        if 0.5 * k <= ratio <= 2 * k:
            return f"; written in {name}?"
    return ""


def _mm(dims: tuple[float, ...]) -> str:
    return " x ".join(f"{v * 1000:.4g}" for v in dims) + " mm"


def _size_hint(item_or_box: Item | Container) -> str:
    """The likely unit of oversized dims: from the knowledge base's size for a matched item,
    else millimetres or centimetres where that gives a size a grocery box can have."""
    big = max(item_or_box.dims)
    if isinstance(item_or_box, Item) and (cls := _kb_class(item_or_box)) is not None:
        return _guess(big / max(cls.dims), "m")
    if MIN_SIDE <= big / 1000 <= 2.0:
        return "; written in millimetres?"
    if big / 100 <= 2.0:
        return "; written in centimetres?"
    return ""


def range_warnings(scene: Scene) -> list[str]:
    """Lengths outside 1 mm - 5 m (items and containers)."""
    out = []
    for kind, things in (("item", scene.items), ("container", scene.containers)):
        for t in things:
            if any(not MIN_SIDE <= v <= MAX_SIDE for v in t.dims):
                hint = _size_hint(t) if max(t.dims) > MAX_SIDE else ""
                out.append(
                    f"{kind} '{t.id}': dims {list(t.dims)} m lie outside 1 mm - 5 m; dims are in metres{hint}"
                )
    return out


def _kb_class(item: Item) -> ItemClass | None:
    from ipack.semantics import default_kb
    from ipack.semantics.matching import default_matcher

    m = default_matcher().match(item.name or item.id)
    return default_kb().get(m.class_id) if m.class_id is not None else None


def _kb_warning(item: Item) -> str:
    cls = _kb_class(item)
    if cls is None:
        return ""
    ratio = max(item.dims) / max(cls.dims)
    what = f"item '{item.id}' ({item.label!r})"
    if not 1 / FACTOR <= ratio <= FACTOR:
        return (
            f"{what}: dims {_mm(item.dims)} are {ratio:.3g}x the size the knowledge base knows for "
            f"{cls.id} ({_mm(cls.dims)}); dims are in metres{_guess(ratio, 'm')}"
        )
    lo, hi = cls.mass
    if item.mass is not None and lo > 0 and not lo / FACTOR <= item.mass <= hi * FACTOR:
        r = item.mass / ((lo + hi) / 2)
        return (
            f"{what}: mass {item.mass:g} kg is far outside the {lo:g}-{hi:g} kg the knowledge base "
            f"knows for {cls.id}; masses are in kilograms{_guess(r, 'kg')}"
        )
    return ""


def unit_warnings(scene: Scene, knowledge: bool = True) -> list[str]:
    """Every length outside 1 mm - 5 m, and (``knowledge``) every item whose dims or mass lie
    far outside what the knowledge base knows for its matched class. One line each."""
    out = range_warnings(scene)
    flagged = {w.split("'")[1] for w in out if w.startswith("item ")}
    if knowledge:
        for it in scene.items:
            if it.id not in flagged and (w := _kb_warning(it)):
                out.append(w)
    return out
