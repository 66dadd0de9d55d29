"""Structured answers the models must return, and their strict validation.

Every answer is checked twice: by pydantic against the schema, then against the scene
(ids exist, no self-pairs, no repeats). A problem is never repaired silently: the answer is
rejected with messages that are fed back to the model (re-ask), or reported as a warning
when the fix is to drop an exact repeat.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ipack.model import Constraints, NoContact, NoStackOn


class StackPair(BaseModel):
    """``top`` must not rest on ``bottom``."""

    model_config = ConfigDict(extra="forbid")
    bottom: str
    top: str
    reason: str


class ContactPair(BaseModel):
    """``a`` and ``b`` must not touch."""

    model_config = ConfigDict(extra="forbid")
    a: str
    b: str
    reason: str


class ConstraintAnswer(BaseModel):
    """The JSON object a model returns for constraint generation."""

    model_config = ConfigDict(extra="forbid")
    no_stack_on: list[StackPair]
    no_contact: list[ContactPair]
    unstable_stacking: list[StackPair]


class SeenItem(BaseModel):
    """One region the VLM judged to be an item to pack."""

    model_config = ConfigDict(extra="forbid")
    number: int
    name: str = Field(min_length=1, max_length=200)
    dims: list[float] = Field(min_length=3, max_length=3)
    mass: float
    confidence: float = Field(ge=0.0, le=1.0)


class SelectionAnswer(BaseModel):
    """The JSON object a VLM returns for item selection."""

    model_config = ConfigDict(extra="forbid")
    items: list[SeenItem]


class AnswerInvalid(Exception):
    """The answer cannot be used; ``errors`` are fed back to the model."""

    def __init__(self, errors: list[str]):
        super().__init__("; ".join(errors))
        self.errors = errors


@dataclass
class Parsed:
    """A validated answer and what was dropped on the way (with messages)."""

    constraints: Constraints = field(default_factory=Constraints)
    items: list[SeenItem] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)


_FENCE = re.compile(r"^```(?:json)?\s*(.*?)\s*```$", re.S)


def extract_json(text: str) -> Any:
    """The JSON value in ``text``: the whole text, or the body of one ```json fence."""
    if not isinstance(text, str) or not text.strip():
        raise AnswerInvalid(["the answer is empty; expected one JSON object"])
    s = text.strip()
    m = _FENCE.match(s)
    if m:
        s = m.group(1)
    try:
        return json.loads(s)
    except (json.JSONDecodeError, RecursionError) as e:
        msg = str(e) if isinstance(e, json.JSONDecodeError) else "nesting too deep"
        raise AnswerInvalid([f"the answer is not valid JSON ({msg})"]) from None


def _schema_errors(e: ValidationError) -> list[str]:
    out = []
    for err in e.errors()[:20]:
        loc = ".".join(str(p) for p in err["loc"]) or "(root)"
        out.append(f"{loc}: {err['msg']}")
    return out


def _pair_errors(
    known: set[str], kind: str, k: int, xy: tuple[str, str], fields: tuple[str, str]
) -> list[str]:
    """Why row ``k`` of ``kind`` pairing ``xy`` is refused: unknown ids, or an item with itself."""
    errors = [
        f"{kind}[{k}].{f}: unknown item id {v!r} (known ids: {', '.join(sorted(known)[:40])})"
        for f, v in zip(fields, xy)
        if v not in known
    ]
    if not errors and xy[0] == xy[1]:
        errors.append(f"{kind}[{k}]: pairs an item with itself ({xy[0]!r})")
    return errors


def _stacks(
    ans: ConstraintAnswer,
    known: set[str],
    source: str,
    hardware: bool,
    errors: list[str],
    warnings: list[str],
) -> dict[tuple[str, str], NoStackOn]:
    """The no_stack_on (and, in hardware mode, unstable_stacking) rows as constraints, once each."""
    stacks: dict[tuple[str, str], NoStackOn] = {}
    for kind, rows in (("no_stack_on", ans.no_stack_on), ("unstable_stacking", ans.unstable_stacking)):
        for k, p in enumerate(rows):
            bad = _pair_errors(known, kind, k, (p.bottom, p.top), ("bottom", "top"))
            errors += bad
            if bad:
                continue
            if kind == "unstable_stacking" and not hardware:
                warnings.append(
                    f"{source}: unstable_stacking[{k}] ({p.top!r} on {p.bottom!r}) "
                    "ignored: not in hardware mode"
                )
                continue
            pair = (p.bottom, p.top)
            if pair in stacks:
                warnings.append(f"{source}: {kind}[{k}] repeats '{p.top}' on '{p.bottom}'; kept once")
                continue
            stacks[pair] = NoStackOn(
                bottom=p.bottom, top=p.top, reason=p.reason[:300], source=source, rule=kind
            )
    return stacks


def _contacts(
    ans: ConstraintAnswer, known: set[str], source: str, gap: float, errors: list[str], warnings: list[str]
) -> dict[frozenset[str], NoContact]:
    """The no_contact rows as constraints with ``gap``, once per unordered pair."""
    contacts: dict[frozenset[str], NoContact] = {}
    for k, c in enumerate(ans.no_contact):
        bad = _pair_errors(known, "no_contact", k, (c.a, c.b), ("a", "b"))
        errors += bad
        if bad:
            continue
        both = frozenset((c.a, c.b))
        if both in contacts:
            warnings.append(f"{source}: no_contact[{k}] repeats '{c.a}'/'{c.b}'; kept once")
            continue
        contacts[both] = NoContact(
            a=c.a, b=c.b, gap=gap, reason=c.reason[:300], source=source, rule="no_contact"
        )
    return contacts


def parse_constraints(text: str, ids: list[str], source: str, hardware: bool, gap: float) -> Parsed:
    """Validate a constraint answer against the scene's item ``ids``.

    Rejected (AnswerInvalid): invalid JSON, schema mismatch, unknown ids, self-pairs. A list
    left out is read as empty, and unstable-stacking pairs outside hardware mode are ignored,
    each with a warning. Exact repeats
    and pairs listed in two lists are kept once, with a warning naming them."""
    data = extract_json(text)
    warnings: list[str] = []
    if isinstance(data, dict):  # a left-out list is an empty one (models drop empty keys)
        for key in ConstraintAnswer.model_fields:
            if key not in data:
                data[key] = []
                warnings.append(f"{source}: the answer leaves out '{key}'; read as an empty list")
    try:
        ans = ConstraintAnswer.model_validate(data)
    except ValidationError as e:
        raise AnswerInvalid(_schema_errors(e)) from None
    known = set(ids)
    errors: list[str] = []
    stacks = _stacks(ans, known, source, hardware, errors, warnings)
    contacts = _contacts(ans, known, source, gap, errors, warnings)
    if errors:
        raise AnswerInvalid(errors)
    return Parsed(
        Constraints(no_stack_on=tuple(stacks.values()), no_contact=tuple(contacts.values())),
        warnings=warnings,
    )


#: Plausibility bounds for VLM estimates (metres, kilograms).
MAX_DIM, MAX_MASS = 2.0, 50.0


def parse_selection(text: str, numbers: list[int]) -> Parsed:
    """Validate an item-selection answer against the label ``numbers`` drawn on the image."""
    data = extract_json(text)
    try:
        ans = SelectionAnswer.model_validate(data)
    except ValidationError as e:
        raise AnswerInvalid(_schema_errors(e)) from None
    known = set(numbers)
    errors, seen = [], set()
    for k, it in enumerate(ans.items):
        if it.number not in known:
            errors.append(
                f"items[{k}].number: {it.number} is not a label on the image (labels: {sorted(known)})"
            )
        elif it.number in seen:
            errors.append(f"items[{k}].number: {it.number} is listed twice")
        seen.add(it.number)
        if not all(0 < d <= MAX_DIM for d in it.dims):
            errors.append(f"items[{k}].dims: {it.dims} must be metres in (0, {MAX_DIM}]")
        if not 0 < it.mass <= MAX_MASS:
            errors.append(f"items[{k}].mass: {it.mass} must be kg in (0, {MAX_MASS}]")
    if errors:
        raise AnswerInvalid(errors)
    return Parsed(items=list(ans.items))
