"""Items mapped to preference classes through the knowledge base."""

from ipack import Container, Item, Scene
from ipack.metrics import consistency, load_preferences
from ipack.metrics.classes import match_classes, preference_classes, readable
from ipack.solve import plan
from tests.verify.test_validator import make_plan

BOX = Container(id="box", dims=(0.4, 0.3, 0.3))


def test_every_boxed_class_has_a_knowledge_base_class():
    classes = preference_classes(load_preferences().classes)
    assert len(classes) == 24 and all(c.kb_class for c in classes)
    by_id = {c.id: c for c in classes}
    assert by_id["005_tomato_soup_can"].kb_class == "soup_can"
    assert by_id["100_half_egg_carton"].family == "eggs"
    assert readable("021_bleach_cleanser") == "bleach cleanser"


def test_demo_items_get_the_same_class_else_the_family_else_the_nearest(demo):
    m = match_classes(demo, load_preferences().classes)
    assert m["eggs"].pref_class == "100_half_egg_carton" and m["eggs"].how == "same class"
    assert m["beans"].pref_class == "005_tomato_soup_can" and m["beans"].how == "same family"
    assert m["water"].pref_class == "006_mustard_bottle" and m["water"].how == "same family"
    assert m["milk"].how == "nearest" and m["milk"].pref_class is not None
    assert m["spinach"].pref_class is not None
    assert "same family plastic_bottle" in m["water"].describe()
    assert all(x.pref_class for x in m.values())


def test_mapping_and_category_win_and_unknown_items_are_unscored():
    sc = Scene(
        items=[
            Item(id="a", name="can of tomato soup", dims=(0.07, 0.07, 0.1)),
            Item(id="b", name="qwxz blorf", dims=(0.1, 0.1, 0.05)),
            Item(id="c", name="tin", dims=(0.1, 0.1, 0.05), category="013_apple"),
        ],
        containers=[BOX],
    )
    table = load_preferences()
    m = match_classes(sc, table.classes, mapping={"a": "101_bread"})
    assert m["a"].pref_class == "101_bread" and m["a"].how == "mapping"
    assert m["c"].pref_class == "013_apple" and m["c"].how == "category"
    assert m["b"].pref_class is None and "unscored" in m["b"].describe()
    p = make_plan(sc, [("b", (0, 0, 0), 0), ("a", (0, 0, 0.05), 0), ("c", (0.2, 0, 0), 0)], box=BOX)
    rep = consistency(sc, p, table, nearest=True)
    assert rep.n_o == 1 and rep.c == 0 and rep.unscored_items == [("b", "a")]


def test_demo_plan_is_scored_with_nearest_classes(demo):
    p = plan(demo)
    rep = consistency(demo, p, nearest=True)
    assert set(rep.matches) == {it.id for it in demo.items}
    assert rep.unscored == [] and rep.n_o >= 1
