"""Which constraint generators a server runs: chosen by the operator, never by a client.

Threat model: a generator spec such as ``llm:openai-compatible/x?base_url=...&api_key_env=...``
says where a request goes and which environment variable's value travels with it as the
Bearer token. A client that could pick the spec could send the server's API keys (or any
environment variable) to an address of its choosing. So the operator names the allowed
generators when the server starts (``ipack serve --generators NAME=SPEC``, or a config file);
a client only picks one of those names, or combines them (``a,b`` fallback chain,
``vote:a,b,c``). Anything else, in particular any spec with options, is refused with 422
before a generator is built, so no connection is made.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

from ipack.errors import SceneError

if TYPE_CHECKING:
    from ipack.semantics.generators import ConstraintGenerator

#: Generators a server allows when the operator names none: both run offline.
DEFAULT_GENERATORS: dict[str, str] = {"none": "none", "knowledge": "knowledge"}

_NAME = re.compile(r"^[A-Za-z0-9_.\-]{1,64}$")
_VOTE = ("vote:", "vote-union:")


class GeneratorNotAllowed(SceneError):
    """A client asked for a generator the operator did not allow (REST 422)."""


def _short(text: str, n: int = 120) -> str:
    return text if len(text) <= n else text[:n] + f"... ({len(text)} characters)"


def parse_generator_entries(entries: Iterable[str]) -> dict[str, str]:
    """``NAME=SPEC`` or a bare ``SPEC`` (named by itself) per entry -> {name: spec}.

    ``NAME`` is letters, digits, ``_.-``; a spec such as ``llm:openai/gpt-5?timeout=30`` has a
    ``:`` before its first ``=`` and is therefore read as a bare spec."""
    out: dict[str, str] = {}
    for raw in entries:
        entry = raw.strip()
        if not entry:
            continue
        name, sep, spec = entry.partition("=")
        if not (sep and _NAME.match(name.strip())):
            name, spec = entry, entry
        name, spec = name.strip(), spec.strip()
        if not spec:
            raise SceneError(f"generator entry '{_short(entry)}': empty spec after '='")
        if name in out and out[name] != spec:
            raise SceneError(f"generator name '{name}' is given twice with different specs")
        out[name] = spec
    return out


def check_operator_specs(allowed: Mapping[str, str]) -> None:
    """Build every allowed generator once so a bad operator spec fails at start, not per request."""
    from ipack.semantics import get_generator

    if not allowed:
        raise SceneError("no constraint generator allowed: give at least one (e.g. knowledge)")
    for name, spec in allowed.items():
        try:
            get_generator(spec)
        except Exception as e:  # any failure is the operator's config error
            raise SceneError(f"generator '{name}' = '{_short(spec)}': {e}") from None


class GeneratorPolicy:
    """Resolve a client's generator request into an operator-approved spec."""

    def __init__(self, allowed: Mapping[str, str] | None = None):
        self.allowed: dict[str, str] = dict(DEFAULT_GENERATORS if allowed is None else allowed)
        self._by_spec = {spec: spec for spec in self.allowed.values()}

    @property
    def names(self) -> list[str]:
        """The names a client may use."""
        return sorted(self.allowed)

    def _member(self, requested: str, whole: str) -> str:
        r = requested.strip()
        if r in self.allowed:
            return self.allowed[r]
        if r in self._by_spec:
            return r
        raise GeneratorNotAllowed(
            f"constraint generator '{_short(r)}' is not allowed on this server"
            + (f" (in '{_short(whole)}')" if r != whole.strip() else "")
            + f"; allowed: {', '.join(self.names)} (the operator sets them with ipack serve --generators;"
            " clients cannot set base_url or api_key_env)"
        )

    def check(self, requested: str) -> None:
        """Raise GeneratorNotAllowed (naming the refused part) unless ``requested`` is allowed."""
        self._members(requested)

    def _members(self, requested: str) -> tuple[str, list[str]]:
        r = requested.strip()
        if not r:
            raise GeneratorNotAllowed(f"empty constraint generator name; allowed: {', '.join(self.names)}")
        if r in self.allowed or r in self._by_spec:
            return "one", [self._member(r, requested)]
        for head in _VOTE:
            if r.startswith(head):
                members = [m for m in r[len(head) :].split(",") if m.strip()]
                if len(members) < 2:
                    raise GeneratorNotAllowed(f"'{_short(r)}': a vote needs at least two members")
                return head[:-1], [self._member(m, requested) for m in members]
        parts = [p for p in r.split(",") if p.strip()]
        if len(parts) > 1:
            return "chain", [self._member(p, requested) for p in parts]
        return "one", [self._member(r, requested)]

    def build(self, requested: str) -> ConstraintGenerator:
        """The generator for ``requested``: an allowed name or spec, or a fallback chain / vote
        of allowed ones, built from the operator's specs only (never from client text)."""
        from ipack.semantics import get_generator
        from ipack.semantics.generators import FallbackChain
        from ipack.semantics.vote import VoteGenerator

        kind, specs = self._members(requested)
        gens = [get_generator(s) for s in specs]
        if kind == "one":
            return gens[0]
        if kind == "chain":
            return FallbackChain(gens)
        return VoteGenerator(gens, "majority" if kind == "vote" else "union")
