"""Ensembles: several generators merged by majority or union (``vote:a,b,c``,
``vote-union:a,b,c``). Each kept constraint records which sources agreed."""

from __future__ import annotations

import logging

from ipack.errors import MissingDependencyError, ProviderError
from ipack.model import Constraints, NoContact, NoStackOn, Scene
from ipack.semantics.generators import ConstraintGenerator, Derivation

log = logging.getLogger("ipack.semantics")


class VoteGenerator:
    """Majority (more than half of the members that answered) or union of members."""

    def __init__(self, members: list[ConstraintGenerator], mode: str = "majority"):
        if mode not in ("majority", "union"):
            raise ProviderError(f"unknown vote mode '{mode}'; choose majority or union")
        if len(members) < 2:
            raise ProviderError(
                "a vote needs at least two generators, e.g. "
                "'vote:llm:openai/gpt-5,llm:anthropic/claude-sonnet-4-5,knowledge'"
            )
        self.members, self.mode = members, mode
        self.name = ("vote" if mode == "majority" else "vote-union") + ":" + ",".join(m.name for m in members)

    def generate(self, scene: Scene) -> Derivation:
        results: list[tuple[str, Derivation]] = []
        warnings: list[str] = []
        for m in self.members:
            try:
                results.append((m.name, m.generate(scene)))
            except (ProviderError, MissingDependencyError) as e:
                warnings.append(f"vote: {m.name} abstains: {e}")
                log.warning("vote: %s abstains: %s", m.name, e)
        if not results:
            raise ProviderError("vote: every member failed: " + "; ".join(warnings))
        n = len(results)
        need = 1 if self.mode == "union" else n // 2 + 1
        stack_votes: dict[tuple[str, str], list[tuple[str, NoStackOn]]] = {}
        contact_votes: dict[frozenset[str], list[tuple[str, NoContact]]] = {}
        for name, d in results:
            for c in d.constraints.no_stack_on:
                votes = stack_votes.setdefault((c.bottom, c.top), [])
                if name not in [v[0] for v in votes]:
                    votes.append((name, c))
            for nc in d.constraints.no_contact:
                votes2 = contact_votes.setdefault(frozenset((nc.a, nc.b)), [])
                if name not in [v[0] for v in votes2]:
                    votes2.append((name, nc))
        stacks = []
        for (bottom, top), votes in stack_votes.items():
            if len(votes) >= need:
                first = votes[0][1]
                stacks.append(
                    NoStackOn(
                        bottom=bottom,
                        top=top,
                        reason=first.reason,
                        rule=first.rule,
                        source=f"vote {len(votes)}/{n}: " + "+".join(v[0] for v in votes),
                    )
                )
        contacts = []
        for _, votes2 in contact_votes.items():
            if len(votes2) >= need:
                first2 = votes2[0][1]
                contacts.append(
                    NoContact(
                        a=first2.a,
                        b=first2.b,
                        gap=max(v[1].gap for v in votes2),
                        reason=first2.reason,
                        rule=first2.rule,
                        source=f"vote {len(votes2)}/{n}: " + "+".join(v[0] for v in votes2),
                    )
                )
        upright_votes: dict[str, int] = {}
        for _, d in results:
            for iid in d.upright:
                upright_votes[iid] = upright_votes.get(iid, 0) + 1
        out = Derivation(
            Constraints(no_stack_on=tuple(stacks), no_contact=tuple(contacts)),
            upright={i for i, k in upright_votes.items() if k >= need},
            warnings=warnings + [w for _, d in results for w in d.warnings],
            source=self.name,
        )
        out.matches = {k: v for _, d in results for k, v in d.matches.items()}
        out.stats = {"members": {name: d.stats for name, d in results}, "answered": n, "needed": need}
        return out
