"""The knowledge generator between classes of items (issue 17.6): the same constraints as
the item-pair derivation, stored once per pair of distinct products."""

from __future__ import annotations

import pytest

from ipack.bench.instances import random_scenes
from ipack.semantics.combine import derive_classes, derive_constraints
from ipack.semantics.generators import PAIRS_MAX_ITEMS, PAIRWISE_MAX_ITEMS, KnowledgeGenerator


def _stacks(cs):
    return {(c.bottom, c.top, c.rule) for c in cs}


def _contacts(cs):
    return {(frozenset((c.a, c.b)), c.gap, c.rule) for c in cs}


def _soft(cs):
    return {(c.lower, c.upper, c.weight, c.rule) for c in cs}


@pytest.mark.parametrize("mode", ["both", "rules", "learned"])
@pytest.mark.parametrize("hardware", [False, True])
def test_class_constraints_stand_for_exactly_the_item_pairs(mode, hardware):
    sc = random_scenes(70, 1, seed=5)[0]
    profs = KnowledgeGenerator().profiles(sc.items)
    stacks, contacts, soft = derive_constraints(profs, mode, hardware)
    by_class = derive_classes(profs, mode, hardware)
    assert len(by_class.class_constraints) < len(stacks) + len(contacts) + len(soft)
    ex = by_class.expanded()
    assert _stacks(ex.no_stack_on) == _stacks(stacks)
    assert _contacts(ex.no_contact) == _contacts(contacts)
    assert _soft(ex.prefer_below) == _soft(soft)
    assert by_class.n_hard == len(stacks) + len(contacts) and by_class.n_soft == len(soft)


def test_the_generator_states_classes_beyond_the_pair_size_only():
    small = random_scenes(30, 1, seed=1)[0]
    d = KnowledgeGenerator().generate(small)
    assert d.constraints.no_stack_on and not d.constraints.class_constraints
    forced = KnowledgeGenerator(classes=True).generate(small)
    assert forced.constraints.classes and not forced.constraints.no_stack_on
    assert forced.constraints.n_hard == d.constraints.n_hard
    large = random_scenes(PAIRS_MAX_ITEMS + 1, 1, seed=1)[0]
    big = KnowledgeGenerator().generate(large).constraints
    assert big.class_constraints and not big.no_stack_on
    assert sum(len(c.items) for c in big.classes) <= len(large.items)


def test_copies_share_one_profile_and_keep_their_own_item():
    sc = random_scenes(40, 1, seed=2)[0]
    profs = KnowledgeGenerator().profiles(sc.items)
    assert [p.item for p in profs] == list(sc.items)


def test_pairwise_generators_are_refused_beyond_the_pair_size():
    from ipack.bench.time_limits import scale_scene
    from ipack.errors import SceneError
    from ipack.pipeline import derive, minbox

    sc = scale_scene(PAIRWISE_MAX_ITEMS + 1)
    with pytest.raises(SceneError, match="states constraints per item pair"):
        derive(sc, "knowledge,none")
    with pytest.raises(SceneError, match="box search supports at most"):
        minbox(sc)
    run, rec = derive(sc, "knowledge")
    assert run.constraints.class_constraints and rec.generated.classes == run.constraints.classes


def test_a_vote_counts_pairs_at_any_size():
    from ipack.pipeline import generator

    sc = random_scenes(PAIRS_MAX_ITEMS + 10, 1, seed=3)[0]
    vote = generator("vote-union:knowledge,none")
    d = vote.generate(sc)
    alone = KnowledgeGenerator(classes=False).generate(sc)
    assert not d.constraints.class_constraints
    assert {(c.bottom, c.top) for c in d.constraints.no_stack_on} == {
        (c.bottom, c.top) for c in alone.constraints.no_stack_on
    }
