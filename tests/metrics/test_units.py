"""Unit mistakes (millimetres, grams) are named, not planned silently."""

from ipack import Container, Item, Scene
from ipack.metrics.units import unit_warnings


def test_demo_in_metres_has_no_warning(demo):
    assert unit_warnings(demo) == []


def test_a_scene_in_millimetres_is_named_item_by_item(demo):
    items = [it.model_copy(update={"dims": tuple(v * 1000 for v in it.dims)}) for it in demo.items]
    scene = Scene(items=items, containers=[Container(id="small", dims=(420, 320, 220))])
    ws = unit_warnings(scene)
    assert len(ws) == len(items) + 1
    assert ws[0].startswith("item 'eggs': dims [155.0, 105.0, 70.0] m lie outside 1 mm - 5 m")
    assert all("written in millimetres?" in w for w in ws)
    assert ws[-1].startswith("container 'small'")


def test_far_from_the_knowledge_base_or_below_a_millimetre():
    scene = Scene(
        items=[
            Item(id="eggs", name="6 eggs in a carton", dims=(0.155, 0.105, 0.07), mass=400),
            Item(id="water", name="1 L bottle of water", dims=(2.6, 0.8, 0.8)),
            Item(id="chip", dims=(0.0005, 0.1, 0.1)),
            Item(id="thing", dims=(0.1, 0.1, 0.1), mass=400),  # unknown to the knowledge base: no claim
        ],
        containers=[Container(id="b", dims=(3, 3, 3))],
    )
    ws = unit_warnings(scene)
    assert len(ws) == 3
    assert "chip" in ws[0] and "outside 1 mm - 5 m" in ws[0]
    eggs = next(w for w in ws if "'eggs'" in w)
    assert "mass 400 kg" in eggs and "egg_carton" in eggs and "grams?" in eggs
    water = next(w for w in ws if "'water'" in w)
    assert "x the size the knowledge base knows" in water and "centimetres?" not in water
    assert unit_warnings(scene, knowledge=False) == [ws[0]]
