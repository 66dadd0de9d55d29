"""Orientation and consistency rules a careful packer expects from the knowledge base (issue 15.3)."""

from ipack.bench.instances import grocery_scenes
from ipack.model import Container, Item, Scene
from ipack.semantics import apply_generator

BOX = Container(id="box", dims=(0.5, 0.5, 0.5))


def _derive(*items: Item):
    return apply_generator(Scene(items=items, containers=[BOX]), "knowledge")


def test_leaking_and_open_items_stay_upright():
    items = [
        Item(id="bleach", name="bleach cleanser bottle", dims=(0.098, 0.065, 0.25), mass=1.1),
        Item(id="oil", name="olive oil", dims=(0.07, 0.07, 0.28), mass=1.0),
        Item(id="tomatoes", name="cherry tomatoes", dims=(0.12, 0.1, 0.06), mass=0.25),
        Item(id="cup", name="yogurt cup", dims=(0.07, 0.07, 0.09), mass=0.15),
        Item(id="water", name="1.5 l water", dims=(0.09, 0.09, 0.31), mass=1.5),
    ]
    sc, d = _derive(*items)
    assert {"bleach", "oil", "tomatoes", "cup"} <= d.upright
    assert "water" not in d.upright  # a sealed bottle may lie (and then carries nothing)
    assert all(sc.item(i).upright for i in ("bleach", "oil", "tomatoes", "cup"))


def test_toilet_paper_is_not_bruised_and_messages_read_well():
    tp = Item(id="tp", name="toilet paper", dims=(0.4, 0.3, 0.12), mass=1.0)
    can = Item(id="can", name="can of soup", dims=(0.066, 0.066, 0.101), mass=0.4)
    spinach = Item(id="sp", name="frozen spinach", dims=(0.17, 0.12, 0.04), mass=0.45)
    sc, _ = _derive(tp, can, spinach)
    assert not [c for c in sc.constraints.no_stack_on if c.bottom == "tp" and c.rule == "hard_on_soft"]
    texts = [c.describe() for c in sc.constraints.all()]
    assert any("condensation from frozen spinach" in t for t in texts)
    assert not any("frozen frozen" in t for t in texts)


def test_no_preference_contradicts_a_hard_rule():
    for scene in grocery_scenes(6, seed=3, constrained=False):
        sc, _ = apply_generator(scene, "knowledge")
        forbidden = {(c.bottom, c.top) for c in sc.constraints.no_stack_on}
        # none weighs against a stacking that is forbidden anyway; one that asks for a forbidden
        # order weighs against the pair's only allowed stacking and says so ("rather not stacked")
        assert not [p for p in sc.constraints.prefer_below if (p.upper, p.lower) in forbidden], scene.name
        asks = [p for p in sc.constraints.prefer_below if (p.lower, p.upper) in forbidden]
        assert all(p.rule == "learned_unsure" and p.reason.startswith("rather not") for p in asks), scene.name
