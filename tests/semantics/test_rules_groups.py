"""The rules run once per pair of distinct profiles (issue 17.6) and must give exactly what a
plain double loop over the items gives, in the same order."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.bench.time_limits import scale_scene
from ipack.model import NoContact, NoStackOn
from ipack.semantics import rules
from ipack.semantics.generators import KnowledgeGenerator


def _every_pair(profiles, hardware):
    """Reference: every rule on every ordered pair (stacking) and unordered pair (contact)."""
    stack_rules = rules.STACK_RULES + (rules.HARDWARE_STACK_RULES if hardware else ())
    stacks, contacts = [], []
    for b in profiles:
        for t in profiles:
            if b is t:
                continue
            for rule in stack_rules:
                if why := rule(b, t):
                    stacks.append(
                        NoStackOn(
                            bottom=b.item.id,
                            top=t.item.id,
                            reason=why,
                            source="knowledge",
                            rule=rule.__name__,
                        )
                    )
                    break
    for i, a in enumerate(profiles):
        for b in profiles[i + 1 :]:
            for rule in rules.CONTACT_RULES:
                if why := rule(a, b) or rule(b, a):
                    contacts.append(
                        NoContact(
                            a=a.item.id, b=b.item.id, reason=why, source="knowledge", rule=rule.__name__
                        )
                    )
                    break
    return stacks, contacts


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("hardware", [False, True])
def test_grouped_rules_equal_the_double_loop(seed, hardware):
    sc = scale_scene(60, seed=seed)  # drawn with replacement: repeated products
    profs = KnowledgeGenerator().profiles(sc.items)
    np.random.default_rng(seed).shuffle(profs)
    groups = rules.ProfileGroups(profs)
    assert len(groups.members) < len(profs)  # some products repeat, so grouping matters
    stacks, contacts = rules.derive(profs, hardware=hardware)
    ref_stacks, ref_contacts = _every_pair(profs, hardware)
    assert stacks == ref_stacks and contacts == ref_contacts
    assert stacks and contacts


def test_two_items_of_one_product_constrain_each_other():
    sc = scale_scene(200, seed=0)
    profs = KnowledgeGenerator().profiles(sc.items)
    groups = rules.ProfileGroups(profs)
    big = max(groups.members, key=len)
    assert len(big) >= 2
    stacks, _ = rules.derive(profs)
    fired = rules.STACK_RULES[0](profs[big[0]], profs[big[1]]) or any(
        r(profs[big[0]], profs[big[1]]) for r in rules.STACK_RULES
    )
    pair = {(c.bottom, c.top) for c in stacks}
    assert ((profs[big[0]].item.id, profs[big[1]].item.id) in pair) == bool(fired)
