import pytest

from ipack import Container, Item, Scene, SceneError
from ipack.metrics import consistency, density, load_preferences, overlap_pairs
from ipack.metrics.consistency import PreferenceTable
from tests.verify.test_validator import make_plan

BOX = Container(id="box", dims=(0.3, 0.2, 0.2))
PREFS = PreferenceTable(p={("can", "bread"): 0.9, ("bread", "can"): 0.1}, n={})


def scene(cat_a="can", cat_b="bread"):
    return Scene(
        items=[
            Item(id="a", dims=(0.1, 0.1, 0.1), category=cat_a),
            Item(id="b", dims=(0.1, 0.1, 0.05), category=cat_b),
        ],
        containers=[BOX],
    )


def test_stacking_against_preference_is_a_violation():
    sc = scene()
    good = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0, 0, 0.1), 0)], box=BOX)  # bread on can
    bad = make_plan(sc, [("b", (0, 0, 0), 0), ("a", (0, 0, 0.05), 0)], box=BOX)  # can on bread
    assert overlap_pairs(good) == [("a", "b")]
    assert consistency(sc, good, PREFS).c == 0
    rep = consistency(sc, bad, PREFS)
    assert rep.c == 1 and rep.n_o == 1 and rep.violations[0][:2] == ("b", "a")


def test_side_by_side_is_not_an_overlap():
    sc = scene()
    side = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0), 0)], box=BOX)
    rep = consistency(sc, side, PREFS)
    assert rep.n_o == 0 and rep.c == 0


def test_theta_and_same_class():
    sc = scene("x", "x")
    stacked = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0, 0, 0.1), 0)], box=BOX)
    assert consistency(sc, stacked, PREFS, theta=0.6).c == 1  # P(x<=x) = 0.5 < 0.6
    assert consistency(sc, stacked, PREFS, theta=0.4).c == 0


def test_missing_class_is_an_error_and_missing_pair_is_reported():
    sc = Scene(
        items=[Item(id="a", dims=(0.1, 0.1, 0.1)), Item(id="b", dims=(0.1, 0.1, 0.05))], containers=[BOX]
    )
    plan = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0, 0, 0.1), 0)], box=BOX)
    with pytest.raises(SceneError, match="item 'a' has no preference class"):
        consistency(sc, plan, PREFS)
    rep = consistency(sc, plan, PREFS, mapping={"a": "can", "b": "soap"})
    assert rep.unscored == [("can", "soap")] and rep.c == 0


def test_bundled_boxed_table():
    prefs = load_preferences()
    assert len(prefs.p) == 552 and len(prefs.classes) == 24
    for (a, b), p in prefs.p.items():
        assert prefs.p[(b, a)] == pytest.approx(1 - p, abs=1e-3)


def test_density():
    sc = scene()
    plan = make_plan(sc, [("a", (0, 0, 0), 0), ("b", (0.15, 0, 0), 0)], box=BOX)
    assert density(sc, plan) == pytest.approx(0.0015 / 0.012)
