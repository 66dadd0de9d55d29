"""Constraint generators behind one interface, chosen by name (``none``, ``knowledge``,
``llm:<provider>/<model>``, a fallback chain such as ``llm:openai/gpt-5,knowledge``, or an
ensemble ``vote:llm:a,llm:b,knowledge``)."""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Protocol

from ipack.errors import IpackError, MissingDependencyError, ProviderError
from ipack.model import Constraints, Item, Scene
from ipack.model.orientation import ALL_ORIENTATIONS, placed_dims
from ipack.semantics.combine import MODES, derive_classes, derive_constraints
from ipack.semantics.learned import StackingModel
from ipack.semantics.matching import Match, Matcher, default_matcher
from ipack.semantics.profile import Profile, profile

log = logging.getLogger("ipack.semantics")

#: Scenes up to this many items get knowledge constraints between item pairs (the size the
#: exact backends, which read pairs, solve: ``ipack.solve.api.EXACT_MAX_ITEMS``); larger ones
#: constraints between classes of items (one per pair of distinct products:
#: ``Constraints.class_constraints``), which every consumer reads as the item pairs they stand
#: for. Pairs grow with the square of the items (about 0.7 per ordered pair: 63,000 at 300
#: items, 2 s to derive), classes with the products (2,527 for 10,000 grocery items, 0.3 s).
PAIRS_MAX_ITEMS = 50
#: Largest scene for generators that state item pairs only (LLMs, votes, chains of them).
PAIRWISE_MAX_ITEMS = 300


@dataclass
class Derivation:
    """Generated constraints plus what the generator learnt about each item."""

    constraints: Constraints
    matches: dict[str, Match] = field(default_factory=dict)
    upright: set[str] = field(default_factory=set)
    #: for upright items whose class says which side is up whatever the frame of the dims:
    #: ``shortest`` (lid up on the largest face) or ``longest`` (standing on the smallest face)
    up: dict[str, str] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    source: str = ""
    stats: dict = field(default_factory=dict)  # e.g. LLM latency and token counts


class ConstraintGenerator(Protocol):
    """From a scene's items to product-integrity constraints."""

    name: str

    def generate(self, scene: Scene) -> Derivation: ...


class NoConstraints:
    """Vanilla packing: no generated constraints."""

    name = "none"

    def generate(self, scene: Scene) -> Derivation:
        return Derivation(Constraints(), source=self.name)


class KnowledgeGenerator:
    """Offline generator: open-vocabulary matching into the knowledge base, then rules.

    ``hardware=None`` turns hardware mode (unstable-stacking rules) on when the scene has
    padding, as the paper's hardware setting does. With ``preferences`` it also emits soft
    ``prefer_below`` pairs. ``mode`` combines the written rules and the learned stacking
    model: ``both`` (default), ``rules`` or ``learned`` (see ``ipack.semantics.combine``);
    ``model`` replaces the bundled stacking model (the benchmark passes one fitted per fold).
    ``classes``: constraints between classes of items (``combine.derive_classes``) instead of
    item pairs; None (default): beyond ``PAIRS_MAX_ITEMS`` items.
    """

    name = "knowledge"

    def __init__(
        self,
        matcher: Matcher | None = None,
        hardware: bool | None = None,
        preferences: bool = True,
        mode: str = "both",
        model: StackingModel | None = None,
        classes: bool | None = None,
    ):
        self.matcher = matcher or default_matcher()
        self.classes = classes  # None: class constraints beyond PAIRS_MAX_ITEMS items
        self.hardware = hardware
        self.preferences = preferences
        if mode not in MODES:
            raise IpackError(f"unknown knowledge mode '{mode}'; choose one of {list(MODES)}")
        self.mode = mode
        self.model = model  # None: the bundled model
        self.name = "knowledge" if mode == "both" else f"knowledge:{mode}"

    def profiles(self, items: tuple[Item, ...]) -> list[Profile]:
        """One profile per item; items of one name and mass are matched once."""
        done: dict[tuple[str, float | None], Profile] = {}
        out = []
        for it in items:
            key = (it.name or it.id, it.mass)
            if key not in done:
                done[key] = profile(it, self.matcher)
                out.append(done[key])
            else:
                out.append(replace(done[key], item=it))
        return out

    def generate(self, scene: Scene) -> Derivation:
        profs = self.profiles(scene.items)
        hardware = self.hardware if self.hardware is not None else scene.settings.padding > 0
        by_class = self.classes if self.classes is not None else len(profs) > PAIRS_MAX_ITEMS
        if by_class:
            cons = derive_classes(profs, self.mode, hardware, self.preferences, self.model)
        else:
            stacks, contacts, soft = derive_constraints(
                profs, self.mode, hardware, self.preferences, self.model
            )
            cons = Constraints(
                no_stack_on=tuple(stacks), no_contact=tuple(contacts), prefer_below=tuple(soft)
            )
        d = Derivation(cons, source=self.name)
        for p in profs:
            d.matches[p.item.id] = p.match
            if p.match.class_id is None:
                msg = (
                    f"item '{p.item.id}' ({p.label!r}) is not in the knowledge base: "
                    "treated as moderately fragile with a poor stacking base"
                )
                d.warnings.append(msg)
                log.warning(msg)
            elif p.props.upright or p.props.leaks:
                d.upright.add(p.item.id)
                if p.props.up != "given":
                    d.up[p.item.id] = p.props.up
        return d


def _knowledge(spec: str) -> ConstraintGenerator:
    """``knowledge`` (rules + learned), ``knowledge:rules`` or ``knowledge:learned``."""
    _, _, mode = spec.partition(":")
    return KnowledgeGenerator(mode=mode.strip() or "both")


def _knowledge_embed(spec: str) -> ConstraintGenerator:
    from ipack.semantics.embedding import EmbeddingMatcher

    gen = KnowledgeGenerator(matcher=EmbeddingMatcher())
    gen.name = "knowledge-embed"
    return gen


def _llm(spec: str) -> ConstraintGenerator:
    from ipack.semantics.llm import LLMGenerator

    return LLMGenerator(spec)


_FACTORIES: dict[str, Callable[[str], ConstraintGenerator]] = {
    "none": lambda spec: NoConstraints(),
    "knowledge": lambda spec: _knowledge(spec),
    "knowledge-embed": _knowledge_embed,
    "llm": _llm,
}


def register_generator(prefix: str, factory: Callable[[str], ConstraintGenerator]) -> None:
    """Make generators available under ``prefix`` (e.g. 'llm' for 'llm:openai/gpt-5')."""
    _FACTORIES[prefix] = factory


_VOTES = ("vote", "vote-union")


def split_specs(text: str) -> list[str]:
    """Split a comma-separated list of generator specs; a ``vote:`` or ``vote-union:`` entry
    takes the rest of the list as its members (``a,vote:b,c`` -> ``a``, ``vote:b,c``)."""
    parts = text.split(",")
    out: list[str] = []
    for k, p in enumerate(parts):
        if p.strip().partition(":")[0] in _VOTES and ":" in p:
            out.append(",".join(parts[k:]).strip())
            break
        if p.strip():
            out.append(p.strip())
    return out


def get_generator(spec: str) -> ConstraintGenerator:
    """A generator by name; 'a,b' is a fallback chain tried in order; 'vote:a,b,c' a
    majority vote and 'vote-union:a,b,c' the union of several generators."""
    parts = split_specs(spec)
    if not parts:
        raise IpackError("empty constraint generator name")
    if len(parts) > 1:
        return FallbackChain([get_generator(p) for p in parts])
    head0, sep, rest = parts[0].partition(":")
    if sep and head0 in _VOTES:
        from ipack.semantics.vote import VoteGenerator

        members = [get_generator(p) for p in split_specs(rest)]
        return VoteGenerator(members, "majority" if head0 == "vote" else "union")
    head = parts[0].split(":", 1)[0]
    if head not in _FACTORIES:
        raise IpackError(
            f"unknown constraint generator '{parts[0]}'; choose one of "
            f"{sorted(_FACTORIES)} (or a comma-separated fallback chain)"
        )
    return _FACTORIES[head](parts[0])


class FallbackChain:
    """Try generators in order; the first that succeeds wins."""

    def __init__(self, chain: list[ConstraintGenerator]):
        self.chain = chain
        self.name = ",".join(g.name for g in chain)

    def generate(self, scene: Scene) -> Derivation:
        errors = []
        for g in self.chain:
            try:
                return g.generate(scene)
            except (ProviderError, MissingDependencyError) as e:
                errors.append(f"{g.name}: {e}")
                log.warning("constraint generator %s failed, trying the next: %s", g.name, e)
        raise ProviderError("every constraint generator failed: " + "; ".join(errors))


def apply_generator(scene: Scene, spec: str | ConstraintGenerator = "knowledge") -> tuple[Scene, Derivation]:
    """The scene with generated constraints merged into its own (the user's are kept) and
    upright set on items the generator knows must stay upright (unless the scene says)."""
    gen = get_generator(spec) if isinstance(spec, str) else spec
    d = gen.generate(scene)
    items = tuple(kept_up(it, d.up.get(it.id, "given")) if it.id in d.upright else it for it in scene.items)
    out = scene.model_copy(update={"items": items, "constraints": scene.constraints.merged(d.constraints)})
    return out, d


def kept_up(item: Item, up: str = "given") -> Item:
    """``item`` kept upright, unless the scene already fixes its orientations. ``up`` says
    which side is up: ``given`` (the item's own h axis), ``shortest`` or ``longest`` (its
    shortest or longest side vertical, in any frame the dims came in: an egg carton whose dims
    list its 0.16 m length last lies lid up, a juice carton listed lying stands)."""
    if item.allowed_orientations is not None or item.upright:
        return item
    if up != "given":
        side = min(item.dims) if up == "shortest" else max(item.dims)
        if item.dims[2] != side:
            keep = tuple(k for k in ALL_ORIENTATIONS if placed_dims(item.dims, k)[2] == side)
            return item.model_copy(update={"allowed_orientations": keep})
    return item.model_copy(update={"upright": True})
