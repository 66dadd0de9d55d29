"""Item profiles: knowledge-base properties fused with what the scene says (scene wins)."""

from __future__ import annotations

from dataclasses import dataclass

from ipack.model import Item
from ipack.semantics.kb import UNKNOWN, KnowledgeBase, Properties, Temperature, default_kb
from ipack.semantics.matching import Match, Matcher, default_matcher, normalize

#: words that make any product frozen ("frozen blueberries" are frozen, not fresh berries)
FROZEN_WORDS = {"frozen", "tiefkuehl", "tiefgekuehlt", "tk", "surgele", "congele", "deep-frozen"}


@dataclass(frozen=True)
class Profile:
    """Everything the rules need about one item. ``mass`` in kg (scene value if given)."""

    item: Item
    match: Match
    props: Properties
    mass: float
    mass_source: str  # scene | knowledge | default

    @property
    def label(self) -> str:
        return self.item.label

    @property
    def footprint(self) -> float:
        """Largest face area of the item's box, m^2."""
        a, b, c = sorted(self.item.dims)
        return b * c


def profile(item: Item, matcher: Matcher | None = None, kb: KnowledgeBase | None = None) -> Profile:
    """Match ``item`` by its name (or id) and fuse with the scene's mass."""
    m = (matcher or default_matcher()).match(item.name or item.id)
    kb = kb or (matcher.kb if matcher else default_kb())
    if m.class_id is None or m.confidence < (matcher or default_matcher()).threshold:
        props, typical = UNKNOWN, 0.5
        src = "default"
    else:
        cls = kb.get(m.class_id)
        props, typical, src = cls.props, cls.typical_mass, "knowledge"
    toks = set(normalize(item.name or item.id).split())
    if toks & FROZEN_WORDS and props.temperature is not Temperature.FROZEN:
        props = props.model_copy(
            update={"temperature": Temperature.FROZEN, "wet": True, "rigidity": props.rigidity.RIGID}
        )
    if item.mass is not None:
        return Profile(item, m, props, item.mass, "scene")
    return Profile(item, m, props, typical, src)
