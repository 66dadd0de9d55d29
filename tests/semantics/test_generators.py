import builtins
import io
import pathlib

import pytest

from ipack import Container, Item, Scene
from ipack.errors import IpackError
from ipack.semantics import KnowledgeGenerator, Matcher, apply_generator, get_generator
from ipack.semantics import kb as kb_module
from ipack.solve import plan as solve


def scene(*items, padding=0.0):
    sc = Scene(items=items, containers=[Container(id="b", dims=(0.6, 0.4, 0.4))])
    return sc.with_settings(padding=padding)


def pairs(d):
    stack = {(c.bottom, c.top) for c in d.constraints.no_stack_on}
    contact = {frozenset((c.a, c.b)) for c in d.constraints.no_contact}
    return stack, contact


EGGS = Item(id="eggs", name="6 eggs in a carton", dims=(0.155, 0.105, 0.07))
CAN = Item(id="can", name="can of baked beans", dims=(0.074, 0.074, 0.11), mass=0.45)
BREAD = Item(id="bread", name="sliced bread", dims=(0.26, 0.12, 0.12))
SPINACH = Item(id="spinach", name="frozen spinach 450 g", dims=(0.17, 0.12, 0.04))
BLEACH = Item(id="bleach", name="Domestos bleach", dims=(0.098, 0.065, 0.25))
APPLE = Item(id="apple", name="apple", dims=(0.075, 0.075, 0.075), mass=0.2)
CHICKEN = Item(id="chicken", name="chicken breast", dims=(0.22, 0.16, 0.05))
SALAD = Item(id="salad", name="iceberg lettuce", dims=(0.18, 0.18, 0.14))
BERRIES = Item(id="berries", name="strawberries", dims=(0.18, 0.12, 0.07))


def test_heavy_on_fragile_and_reason():
    d = KnowledgeGenerator().generate(scene(EGGS, CAN))
    stack, _ = pairs(d)
    assert ("eggs", "can") in stack and ("can", "eggs") not in stack
    c = next(c for c in d.constraints.no_stack_on if (c.bottom, c.top) == ("eggs", "can"))
    assert c.source == "knowledge" and c.rule == "heavy_on_fragile" and "0.45 kg" in c.reason


def test_nothing_on_berries():
    light = Item(id="feather", name="tea bags", dims=(0.1, 0.07, 0.07), mass=0.05)
    stack, _ = pairs(KnowledgeGenerator().generate(scene(BERRIES, light)))
    assert ("berries", "feather") in stack


def test_scene_mass_wins():
    light_can = CAN.model_copy(update={"mass": 0.05})
    stack, _ = pairs(KnowledgeGenerator().generate(scene(EGGS, light_can)))
    assert ("eggs", "can") not in stack


@pytest.mark.parametrize(
    "a,b,rule",
    [
        (SPINACH, BREAD, "condensation"),
        (BLEACH, APPLE, "chemical_near_food"),
        (CHICKEN, SALAD, "raw_meat_near_ready"),
    ],
)
def test_no_contact_rules(a, b, rule):
    d = KnowledgeGenerator().generate(scene(a, b))
    assert [c.rule for c in d.constraints.no_contact] == [rule]


def test_hardware_mode_adds_unstable_stacking():
    can2 = CAN.model_copy(update={"id": "can2"})
    plain, _ = pairs(KnowledgeGenerator().generate(scene(CAN, can2)))
    hw, _ = pairs(KnowledgeGenerator().generate(scene(CAN, can2, padding=0.005)))
    assert ("can", "can2") not in plain and ("can", "can2") in hw


def test_deterministic():
    sc = scene(EGGS, CAN, BREAD, SPINACH, BLEACH, APPLE, CHICKEN, SALAD, BERRIES)
    a = KnowledgeGenerator().generate(sc).constraints
    b = KnowledgeGenerator().generate(sc).constraints
    assert a == b and len(a) > 10


def test_unknown_item_warns_and_stays_conservative():
    odd = Item(id="odd", name="zzqx vrrp", dims=(0.1, 0.1, 0.1))
    d = KnowledgeGenerator().generate(scene(odd, CAN))
    assert d.matches["odd"].class_id is None and "odd" in d.warnings[0]
    stack, _ = pairs(d)
    assert ("odd", "can") in stack  # a 0.45 kg can does not go on an unknown item


def test_apply_keeps_user_constraints_and_sets_upright():
    from ipack.model import Constraints, NoStackOn

    user = NoStackOn(bottom="can", top="eggs", reason="mine")
    sc = scene(EGGS, CAN).with_constraints(Constraints(no_stack_on=(user,)))
    out, d = apply_generator(sc, "knowledge")
    assert user in out.constraints.no_stack_on
    assert out.item("eggs").upright and "eggs" in d.upright
    p = solve(out)
    assert p.validated and user in p.constraints.no_stack_on


def test_registry():
    assert (
        get_generator("none").generate(scene(EGGS, CAN)).constraints
        == get_generator("none").generate(scene(EGGS)).constraints
    )
    with pytest.raises(IpackError, match="unknown constraint generator"):
        get_generator("oracle")


def test_generator_never_opens_a_preference_table(monkeypatch):
    """The knowledge generator must derive constraints from semantics only."""
    opened: list[str] = []
    real_open, _real_io_open, real_path_open = builtins.open, io.open, pathlib.Path.open

    def spy(file, *a, **k):
        opened.append(str(file))
        if "preference" in str(file).lower():
            raise AssertionError(f"generator opened a preference table: {file}")
        return real_open(file, *a, **k)

    def spy_path(self, *a, **k):
        opened.append(str(self))
        if "preference" in str(self).lower():
            raise AssertionError(f"generator opened a preference table: {self}")
        return real_path_open(self, *a, **k)

    monkeypatch.setattr(builtins, "open", spy)
    monkeypatch.setattr(io, "open", spy)
    monkeypatch.setattr(pathlib.Path, "open", spy_path)
    kb_module.default_kb.cache_clear()  # force a fresh read under the spy
    try:
        gen = KnowledgeGenerator(matcher=Matcher(kb_module.default_kb()))
        d = gen.generate(scene(EGGS, CAN, BREAD, SPINACH, BLEACH, APPLE))
    finally:
        monkeypatch.undo()
        kb_module.default_kb.cache_clear()
    assert len(d.constraints) > 0
    assert any("knowledge_base.yaml" in p for p in opened)  # the spy saw the KB being read
    assert not any("preference" in p.lower() for p in opened)


def test_frozen_modifier_makes_any_product_frozen():
    berries = Item(id="fb", name="frozen blueberries 500 g", dims=(0.2, 0.15, 0.05))
    d = KnowledgeGenerator().generate(scene(berries, BREAD))
    assert d.matches["fb"].class_id == "blueberries"
    assert [c.rule for c in d.constraints.no_contact] == ["condensation"]


def test_sturdy_items_are_preferred_below_softly():
    cereal = Item(id="cereal", name="box of cornflakes", dims=(0.19, 0.07, 0.28), mass=0.5)
    d = KnowledgeGenerator(mode="rules").generate(scene(cereal, APPLE, CAN))
    soft = {(c.lower, c.upper): c for c in d.constraints.prefer_below}
    assert ("cereal", "apple") in soft and ("apple", "cereal") not in soft
    assert ("can", "apple") in soft and soft[("can", "apple")].rule == "sturdy_below"
    # the weight grows with the gap in base quality: box over fruit > box over can
    assert soft[("cereal", "apple")].weight > soft[("cereal", "can")].weight
    assert "sturdier" in soft[("can", "apple")].reason
    # soft preferences are not constraints: they never join the hard set
    assert all(c.kind != "prefer_below" for c in d.constraints.all())
    assert not KnowledgeGenerator(preferences=False).generate(scene(cereal, APPLE)).constraints.prefer_below
