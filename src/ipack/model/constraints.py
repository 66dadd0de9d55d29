"""Product-integrity constraints between items, each with a reason and a source."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from ipack.typed import DEFAULT_CONTACT_GAP, NonNegLength

#: Where a constraint came from: ``user``, ``knowledge`` or ``llm:<model>``.
Source = str


class NoStackOn(BaseModel):
    """``top`` must not rest above ``bottom`` where their xy-footprints overlap (paper's set F)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["no_stack_on"] = "no_stack_on"
    bottom: str = Field(min_length=1, description="Item that would be damaged / is below.")
    top: str = Field(min_length=1, description="Item that must not be above ``bottom``.")
    reason: str = ""
    source: Source = "user"
    rule: str | None = None

    def describe(self) -> str:
        """One-line human description."""
        why = f" ({self.reason})" if self.reason else ""
        return f"no_stack_on: '{self.top}' must not rest on '{self.bottom}'{why} [{self.source}]"


class NoContact(BaseModel):
    """Items ``a`` and ``b`` must keep at least ``gap`` metres apart (side by side or stacked)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["no_contact"] = "no_contact"
    a: str = Field(min_length=1)
    b: str = Field(min_length=1)
    gap: NonNegLength = DEFAULT_CONTACT_GAP
    reason: str = ""
    source: Source = "user"
    rule: str | None = None

    def describe(self) -> str:
        """One-line human description."""
        why = f" ({self.reason})" if self.reason else ""
        return (
            f"no_contact: '{self.a}' and '{self.b}' keep >= {self.gap * 1000:.0f} mm apart"
            f"{why} [{self.source}]"
        )


class PreferBelow(BaseModel):
    """Soft: ``lower`` should rather sit below ``upper`` than above it where their footprints
    overlap. Never enforced and never a validation error; the ``cpsat`` backend minimises the
    weighted number of reversed pairs before keeping items low."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["prefer_below"] = "prefer_below"
    lower: str = Field(min_length=1)
    upper: str = Field(min_length=1)
    weight: int = Field(1, ge=1, le=1000)
    reason: str = ""
    source: Source = "user"
    rule: str | None = None

    def describe(self) -> str:
        """One-line human description."""
        why = f" ({self.reason})" if self.reason else ""
        return f"prefer_below: '{self.lower}' rather below '{self.upper}'{why} [{self.source}, soft]"


Constraint = NoStackOn | NoContact


class ItemClass(BaseModel):
    """A named set of items (e.g. the copies of one product, which share a knowledge-base
    profile): a class constraint holds for every item of its classes."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    id: str = Field(min_length=1)
    items: tuple[str, ...] = Field(min_length=1, description="Item ids, each once.")


class ClassNoStackOn(BaseModel):
    """``no_stack_on`` for every pair of distinct items (bottom of class ``bottom``, top of
    class ``top``): stored once for the two classes instead of once per item pair."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["no_stack_on"] = "no_stack_on"
    bottom: str = Field(min_length=1, description="Class (``Constraints.classes`` id) below.")
    top: str = Field(min_length=1, description="Class whose items must not rest on ``bottom``'s.")
    reason: str = ""
    source: Source = "user"
    rule: str | None = None

    def pair(self, bottom: str, top: str) -> NoStackOn:
        """The constraint between two of its items."""
        return NoStackOn(bottom=bottom, top=top, reason=self.reason, source=self.source, rule=self.rule)

    def describe(self) -> str:
        """One-line human description."""
        why = f" ({self.reason})" if self.reason else ""
        return (
            f"no_stack_on: no item of class '{self.top}' rests on one of class '{self.bottom}'"
            f"{why} [{self.source}]"
        )


class ClassNoContact(BaseModel):
    """``no_contact`` for every pair of distinct items of classes ``a`` and ``b``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["no_contact"] = "no_contact"
    a: str = Field(min_length=1)
    b: str = Field(min_length=1)
    gap: NonNegLength = DEFAULT_CONTACT_GAP
    reason: str = ""
    source: Source = "user"
    rule: str | None = None

    def pair(self, a: str, b: str) -> NoContact:
        """The constraint between two of its items."""
        return NoContact(a=a, b=b, gap=self.gap, reason=self.reason, source=self.source, rule=self.rule)

    def describe(self) -> str:
        """One-line human description."""
        why = f" ({self.reason})" if self.reason else ""
        return (
            f"no_contact: items of classes '{self.a}' and '{self.b}' keep >= {self.gap * 1000:.0f} mm "
            f"apart{why} [{self.source}]"
        )


class ClassPreferBelow(BaseModel):
    """Soft ``prefer_below`` for every pair of distinct items of classes ``lower``, ``upper``."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["prefer_below"] = "prefer_below"
    lower: str = Field(min_length=1)
    upper: str = Field(min_length=1)
    weight: int = Field(1, ge=1, le=1000)
    reason: str = ""
    source: Source = "user"
    rule: str | None = None

    def pair(self, lower: str, upper: str) -> PreferBelow:
        """The preference between two of its items."""
        return PreferBelow(
            lower=lower,
            upper=upper,
            weight=self.weight,
            reason=self.reason,
            source=self.source,
            rule=self.rule,
        )

    def describe(self) -> str:
        """One-line human description."""
        why = f" ({self.reason})" if self.reason else ""
        return (
            f"prefer_below: items of class '{self.lower}' rather below those of '{self.upper}'{why} "
            f"[{self.source}, soft]"
        )


ClassConstraint = Annotated[ClassNoStackOn | ClassNoContact | ClassPreferBelow, Field(discriminator="kind")]
#: A hard constraint, between two items or between two classes of items.
HardConstraint = NoStackOn | NoContact | ClassNoStackOn | ClassNoContact


def class_ends(c: ClassConstraint) -> tuple[str, str]:
    """The two classes of a class constraint: (bottom, top), (a, b) or (lower, upper)."""
    if isinstance(c, ClassNoStackOn):
        return c.bottom, c.top
    if isinstance(c, ClassNoContact):
        return c.a, c.b
    return c.lower, c.upper


def _class_pairs(
    first: tuple[str, ...], second: tuple[str, ...], unordered: bool
) -> Iterator[tuple[str, str]]:
    """(x, y), x of ``first`` and y of ``second``, x != y; ``unordered``: each pair of items once."""
    seen: set[frozenset[str]] = set()
    for x in first:
        for y in second:
            if x == y:
                continue
            if unordered:
                key = frozenset((x, y))
                if key in seen:
                    continue
                seen.add(key)
            yield x, y


class Constraints(BaseModel):
    """All constraints of a scene: between two items, or between two classes of items
    (``classes`` names the classes; a class constraint holds for every pair of distinct items
    of its two classes, and stands for that many item-pair constraints everywhere)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    no_stack_on: tuple[NoStackOn, ...] = ()
    no_contact: tuple[NoContact, ...] = ()
    prefer_below: tuple[PreferBelow, ...] = Field(
        (), description="Soft stacking preferences (not constraints: never enforced)."
    )
    classes: tuple[ItemClass, ...] = Field(
        (), description="Named sets of items that class constraints refer to (large scenes)."
    )
    class_constraints: tuple[ClassConstraint, ...] = Field(
        (),
        description="Constraints between two classes: each holds for every pair of distinct items "
        "of its classes (one entry instead of one per item pair; soft prefer_below included).",
    )

    def all(self) -> list[HardConstraint]:
        """Every hard constraint, no_stack_on first, then those between classes (soft
        preferences are not included)."""
        return [*self.no_stack_on, *self.no_contact, *self.class_hard()]

    def class_hard(self) -> list[ClassNoStackOn | ClassNoContact]:
        """The hard constraints between classes."""
        return [c for c in self.class_constraints if not isinstance(c, ClassPreferBelow)]

    def class_soft(self) -> list[ClassPreferBelow]:
        """The soft preferences between classes."""
        return [c for c in self.class_constraints if isinstance(c, ClassPreferBelow)]

    def members(self) -> dict[str, tuple[str, ...]]:
        """Class id -> item ids."""
        return {c.id: c.items for c in self.classes}

    def _covered(self, c: ClassConstraint, sizes: dict[str, int]) -> int:
        """Item pairs a class constraint stands for (classes of a generator are disjoint)."""
        first, second = class_ends(c)
        na, nb = sizes.get(first, 0), sizes.get(second, 0)
        if first != second:
            return na * nb
        return na * (na - 1) // (2 if isinstance(c, ClassNoContact) else 1)

    @property
    def n_hard(self) -> int:
        """Number of hard item-pair constraints, those that class constraints stand for included."""
        sizes = {c.id: len(c.items) for c in self.classes}
        return (
            len(self.no_stack_on)
            + len(self.no_contact)
            + sum(self._covered(c, sizes) for c in self.class_hard())
        )

    @property
    def n_soft(self) -> int:
        """Number of soft item-pair preferences (prefer_below), class ones counted per pair."""
        sizes = {c.id: len(c.items) for c in self.classes}
        return len(self.prefer_below) + sum(self._covered(c, sizes) for c in self.class_soft())

    def __len__(self) -> int:
        """Every entry, hard constraints and soft preferences alike (``n_hard``, ``n_soft``)."""
        return self.n_hard + self.n_soft

    def merged(self, other: Constraints) -> Constraints:
        """Union of two constraint sets (order kept, exact duplicates removed). A class id
        both define must name the same items (ValueError otherwise)."""
        stack = list(dict.fromkeys([*self.no_stack_on, *other.no_stack_on]))
        contact = list(dict.fromkeys([*self.no_contact, *other.no_contact]))
        soft = list(dict.fromkeys([*self.prefer_below, *other.prefer_below]))
        classes = {c.id: c for c in self.classes}
        for c in other.classes:
            if c.id in classes and classes[c.id] != c:
                raise ValueError(f"class '{c.id}' is defined twice with different items")
            classes.setdefault(c.id, c)
        between = list(dict.fromkeys([*self.class_constraints, *other.class_constraints]))
        return Constraints(
            no_stack_on=tuple(stack),
            no_contact=tuple(contact),
            prefer_below=tuple(soft),
            classes=tuple(classes.values()),
            class_constraints=tuple(between),
        )

    def subset(self, keep: list[HardConstraint]) -> Constraints:
        """The hard constraints in ``keep`` (by identity of value), every soft preference."""
        ks = set(keep)
        return Constraints(
            no_stack_on=tuple(c for c in self.no_stack_on if c in ks),
            no_contact=tuple(c for c in self.no_contact if c in ks),
            prefer_below=self.prefer_below,
            classes=self.classes,
            class_constraints=tuple(
                c for c in self.class_constraints if c in ks or isinstance(c, ClassPreferBelow)
            ),
        )

    def expanded(self) -> Constraints:
        """The same constraints between items only: every class constraint as its item pairs
        (after the item-pair ones, duplicates removed). Grows with the square of the items:
        for the exact backends, which run on small scenes only."""
        if not self.class_constraints:
            return self
        m = self.members()
        stack, contact, soft = list(self.no_stack_on), list(self.no_contact), list(self.prefer_below)
        for c in self.class_constraints:
            if isinstance(c, ClassNoStackOn):
                stack += [c.pair(x, y) for x, y in _class_pairs(m[c.bottom], m[c.top], False)]
            elif isinstance(c, ClassNoContact):
                contact += [c.pair(x, y) for x, y in _class_pairs(m[c.a], m[c.b], True)]
            else:
                soft += [c.pair(x, y) for x, y in _class_pairs(m[c.lower], m[c.upper], False)]
        return Constraints(
            no_stack_on=tuple(dict.fromkeys(stack)),
            no_contact=tuple(dict.fromkeys(contact)),
            prefer_below=tuple(dict.fromkeys(soft)),
        )


@dataclass(frozen=True)
class ClassIndex:
    """The class constraints by item, for checks over placed pairs: items in the same
    classes share an atom, and a class constraint binds pairs of atoms. Built once per scene
    (``Constraints.class_index``); the work grows with the classes, not the item pairs."""

    #: per item (in the order given): its atom, -1 for an item in no class
    atom: tuple[int, ...]
    #: (bottom atom, top atom) -> the first class no_stack_on that forbids it
    stack: dict[tuple[int, int], ClassNoStackOn]
    #: (atom, atom), both orders -> the class no_contact with the largest gap
    contact: dict[tuple[int, int], ClassNoContact]
    #: (lower atom, upper atom) -> the first class prefer_below
    prefer: dict[tuple[int, int], ClassPreferBelow]

    @property
    def n_atoms(self) -> int:
        return max(self.atom, default=-1) + 1


def class_index(constraints: Constraints, ids: list[str] | tuple[str, ...]) -> ClassIndex:
    """``constraints``' class constraints over the items ``ids`` (see ``ClassIndex``)."""
    of: dict[str, list[int]] = {}
    for k, cls in enumerate(constraints.classes):
        for iid in cls.items:
            of.setdefault(iid, []).append(k)
    atoms: dict[tuple[int, ...], int] = {}
    atom = tuple(atoms.setdefault(tuple(of[i]), len(atoms)) if i in of else -1 for i in ids)
    with_class: dict[str, list[int]] = {}
    for key, a in atoms.items():
        for k in key:
            with_class.setdefault(constraints.classes[k].id, []).append(a)
    stack: dict[tuple[int, int], ClassNoStackOn] = {}
    contact: dict[tuple[int, int], ClassNoContact] = {}
    prefer: dict[tuple[int, int], ClassPreferBelow] = {}
    for c in constraints.class_constraints:
        first, second = class_ends(c)
        for p in with_class.get(first, []):
            for q in with_class.get(second, []):
                if isinstance(c, ClassNoStackOn):
                    stack.setdefault((p, q), c)
                elif isinstance(c, ClassNoContact):
                    for key2 in ((p, q), (q, p)):
                        if key2 not in contact or contact[key2].gap < c.gap:
                            contact[key2] = c
                else:
                    prefer.setdefault((p, q), c)
    return ClassIndex(atom, stack, contact, prefer)
