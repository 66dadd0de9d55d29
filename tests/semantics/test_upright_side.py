"""Which side is up for an item its class keeps upright, whatever frame its dims came in."""

from ipack import Container, Item, Scene
from ipack.model.orientation import placed_dims
from ipack.semantics.generators import apply_generator, kept_up
from ipack.semantics.kb import default_kb


def _scene(*items: Item) -> Scene:
    return Scene(items=items, containers=(Container(id="c", dims=(0.5, 0.5, 0.5)),))


def _heights(sc: Scene, item_id: str) -> set[float]:
    it = next(i for i in sc.items if i.id == item_id)
    return {placed_dims(it.dims, k)[2] for k in sc.allowed_orientations(it)}


def test_egg_carton_listed_on_its_end_lies_lid_up():
    # the paper's HOPE mesh of the 6-egg carton lists its 0.159 m length as z
    eggs = Item(id="eggs", name="6 eggs in a carton", dims=(0.0724, 0.1084, 0.159))
    out, d = apply_generator(_scene(eggs), "knowledge")
    assert "eggs" in d.upright and d.up["eggs"] == "shortest"
    assert _heights(out, "eggs") == {0.0724}  # lid up, on its largest face


def test_juice_carton_listed_lying_stands():
    juice = Item(id="oj", name="orange juice tetra pack", dims=(0.0715, 0.1925, 0.0728))
    out, _ = apply_generator(_scene(juice), "knowledge")
    assert _heights(out, "oj") == {0.1925}


def test_dims_already_upright_keep_the_upright_flag():
    eggs = Item(id="eggs", name="half egg carton", dims=(0.155, 0.105, 0.07))
    bleach = Item(id="b", name="bleach", dims=(0.098, 0.065, 0.25))
    out, _ = apply_generator(_scene(eggs, bleach), "knowledge")
    for it in out.items:
        assert it.upright and it.allowed_orientations is None


def test_the_scene_wins():
    fixed = Item(id="eggs", name="eggs", dims=(0.0724, 0.1084, 0.159), allowed_orientations=(0, 1))
    free = Item(id="e2", name="eggs", dims=(0.0724, 0.1084, 0.159), upright=True)
    assert kept_up(fixed, "shortest") is fixed and kept_up(free, "shortest") is free


def test_cups_and_jars_keep_their_given_axis():
    kb = default_kb()
    for cid in ("yogurt_cup", "jam_jar", "yogurt_tub"):
        assert kb.get(cid).props.up == "given"
    assert kb.get("wine_box").props.up == "given"  # a bag-in-box stands on its tap side's base
