"""Product-integrity constraints between items, each with a reason and a source."""

from __future__ import annotations

from typing import Literal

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


class Constraints(BaseModel):
    """All pairwise constraints of a scene."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    no_stack_on: tuple[NoStackOn, ...] = ()
    no_contact: tuple[NoContact, ...] = ()
    prefer_below: tuple[PreferBelow, ...] = Field(
        (), description="Soft stacking preferences (not constraints: never enforced)."
    )

    def all(self) -> list[Constraint]:
        """Every hard constraint, no_stack_on first (soft preferences are not included)."""
        return [*self.no_stack_on, *self.no_contact]

    @property
    def n_hard(self) -> int:
        """Number of hard constraints (no_stack_on and no_contact)."""
        return len(self.no_stack_on) + len(self.no_contact)

    @property
    def n_soft(self) -> int:
        """Number of soft preferences (prefer_below)."""
        return len(self.prefer_below)

    def __len__(self) -> int:
        """Every entry, hard constraints and soft preferences alike (``n_hard``, ``n_soft``)."""
        return self.n_hard + self.n_soft

    def merged(self, other: Constraints) -> Constraints:
        """Union of two constraint sets (order kept, exact duplicates removed)."""
        stack = list(dict.fromkeys([*self.no_stack_on, *other.no_stack_on]))
        contact = list(dict.fromkeys([*self.no_contact, *other.no_contact]))
        soft = list(dict.fromkeys([*self.prefer_below, *other.prefer_below]))
        return Constraints(no_stack_on=tuple(stack), no_contact=tuple(contact), prefer_below=tuple(soft))

    def subset(self, keep: list[Constraint]) -> Constraints:
        """The constraints in ``keep`` (by identity of value)."""
        ks = set(keep)
        return Constraints(
            no_stack_on=tuple(c for c in self.no_stack_on if c in ks),
            no_contact=tuple(c for c in self.no_contact if c in ks),
            prefer_below=self.prefer_below,
        )
