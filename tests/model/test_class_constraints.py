"""Constraints between classes of items (issue 17.6): validated like item pairs, serialised
faithfully, expanded to exactly the item pairs they stand for."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

from ipack.model import Constraints, Container, Item, NoContact, NoStackOn, Scene, load_scene, save_json
from ipack.model.constraints import ClassNoContact, ClassNoStackOn, ClassPreferBelow, ItemClass, class_index


def _scene(constraints: Constraints) -> Scene:
    items = [Item(id=f"i{k}", dims=(0.1, 0.1, 0.1)) for k in range(5)]
    return Scene(items=items, containers=[Container(id="box", dims=(1, 1, 1))], constraints=constraints)


CLASSES = (ItemClass(id="eggs", items=("i0", "i1")), ItemClass(id="cans", items=("i2", "i3", "i4")))
BETWEEN = (
    ClassNoStackOn(bottom="eggs", top="cans", reason="heavy on fragile", source="knowledge", rule="r1"),
    ClassNoStackOn(bottom="eggs", top="eggs", rule="r2"),
    ClassNoContact(a="cans", b="cans", gap=0.02, rule="r3"),
    ClassPreferBelow(lower="cans", upper="eggs", weight=3, rule="r4"),
)


def test_expanded_gives_every_item_pair_once_and_counts_agree():
    cons = Constraints(
        no_stack_on=(NoStackOn(bottom="i2", top="i0"),), classes=CLASSES, class_constraints=BETWEEN
    )
    ex = cons.expanded()
    assert not ex.class_constraints
    stacks = {(c.bottom, c.top, c.rule) for c in ex.no_stack_on}
    assert {(b, t, "r1") for b in ("i0", "i1") for t in ("i2", "i3", "i4")} <= stacks
    assert {("i0", "i1", "r2"), ("i1", "i0", "r2"), ("i2", "i0", None)} <= stacks
    assert len(stacks) == 6 + 2 + 1
    assert {frozenset((c.a, c.b)) for c in ex.no_contact} == {
        frozenset(p) for p in (("i2", "i3"), ("i2", "i4"), ("i3", "i4"))
    }
    assert all(c.gap == 0.02 and c.rule == "r3" for c in ex.no_contact)
    assert {(c.lower, c.upper, c.weight) for c in ex.prefer_below} == {
        (lo, up, 3) for lo in ("i2", "i3", "i4") for up in ("i0", "i1")
    }
    assert cons.n_hard == len(ex.no_stack_on) + len(ex.no_contact)
    assert cons.n_soft == len(ex.prefer_below)
    assert len(cons.all()) == 1 + 3  # one item pair, three hard class constraints


def test_a_scene_with_classes_round_trips(tmp_path):
    sc = _scene(Constraints(classes=CLASSES, class_constraints=BETWEEN))
    save_json(sc, tmp_path / "s.json")
    back = load_scene(tmp_path / "s.json")
    assert back == sc
    assert back.constraints.class_constraints[2] == BETWEEN[2]


@pytest.mark.parametrize(
    ("classes", "between", "message"),
    [
        ((ItemClass(id="a", items=("i0", "nope")),), (), "class 'a' names unknown item id 'nope'"),
        ((ItemClass(id="a", items=("i0",)), ItemClass(id="a", items=("i1",))), (), "duplicate class id 'a'"),
        ((ItemClass(id="a", items=("i0", "i0")),), (), "class 'a' lists an item twice"),
        (CLASSES, (ClassNoStackOn(bottom="eggs", top="milk"),), "unknown class 'milk'"),
    ],
)
def test_bad_classes_are_one_clear_error(classes, between, message):
    with pytest.raises(ValidationError, match=message):
        _scene(Constraints(classes=classes, class_constraints=between))


def test_merging_a_class_with_other_items_is_refused():
    a = Constraints(classes=(ItemClass(id="x", items=("i0",)),))
    b = Constraints(classes=(ItemClass(id="x", items=("i1",)),))
    assert a.merged(a) == a
    with pytest.raises(ValueError, match="class 'x' is defined twice"):
        a.merged(b)


def test_class_index_binds_atoms_as_the_pairs_do():
    cons = Constraints(classes=CLASSES, class_constraints=BETWEEN)
    ids = ["i0", "i1", "i2", "i3", "i4", "loose"]
    ci = class_index(cons, ids)
    assert ci.atom[0] == ci.atom[1] != ci.atom[2] == ci.atom[3] and ci.atom[5] == -1
    pairs = cons.expanded()
    for c in pairs.no_stack_on:
        assert (ci.atom[ids.index(c.bottom)], ci.atom[ids.index(c.top)]) in ci.stack
    for nc in pairs.no_contact:
        assert ci.contact[(ci.atom[ids.index(nc.a)], ci.atom[ids.index(nc.b)])].gap == nc.gap
    assert len(ci.stack) == 2 and set(ci.contact) == {(ci.atom[2], ci.atom[2])}


def test_a_contact_pair_is_the_same_either_way_round():
    nc = ClassNoContact(a="eggs", b="cans").pair("i0", "i2")
    assert isinstance(nc, NoContact) and nc.gap == 0.01
