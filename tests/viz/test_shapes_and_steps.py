"""Figures and instructions: real shapes, one unit (mm) and one palette, steps in words."""

from __future__ import annotations

import numpy as np
import pytest

from ipack import Container, Item, Scene
from ipack.viz import draw_plan
from ipack.viz.instructions import instructions, step_text, write_steps
from ipack.viz.shapes import HIGHLIGHT, colour, item_mesh, solid
from ipack.viz.viewer import SLIDER_MARGIN, plan_figure
from tests.verify.test_validator import make_plan

BOX = Container(id="box", dims=(0.40, 0.30, 0.30))
BREAD = Item(id="bread", name="sliced bread loaf", dims=(0.26, 0.12, 0.12), mass=0.5, shape="box")
BOTTLE = Item(id="water", name="1 L bottle of water", dims=(0.08, 0.08, 0.26), mass=1.05, shape="cylinder")
ORANGE = Item(id="orange", name="orange", dims=(0.08, 0.08, 0.08), mass=0.2, shape="sphere")
MILK = Item(id="milk", name="1 L milk carton", dims=(0.07, 0.07, 0.195), mass=1.05, shape="box")


def _scene() -> Scene:
    return Scene(items=[BREAD, BOTTLE, ORANGE, MILK], containers=[BOX])


def _plan(scene: Scene):
    # bread along the back wall from the left, the bottle lying on it left to right (orientation 3:
    # its h along x), the orange in the front-right corner, the milk standing at the front-left
    return make_plan(
        scene,
        [
            ("bread", (0.0, 0.18, 0.0), 0),
            ("water", (0.0, 0.22, 0.12), 3),
            ("orange", (0.32, 0.0, 0.0), 0),
            ("milk", (0.0, 0.0, 0.0), 0),
        ],
        box=BOX,
    )


def test_steps_read_as_a_person_would_say_them():
    sc = _scene()
    p = _plan(sc)
    say = {q.item_id: step_text(q, p, sc) for q in p.placements}
    assert say["water"] == (
        "Lay the 1 L bottle of water on its side, running left to right, in the back-left corner, "
        "on top of the sliced bread loaf."
    )
    assert say["bread"].startswith("Lay the sliced bread loaf flat, long side left to right, ")
    assert "in the back-left corner, on the floor" in say["bread"]
    assert say["orange"] == "Put the orange, in the front-right corner, on the floor."
    assert say["milk"] == "Stand the 1 L milk carton upright, in the front-left corner, on the floor."
    lines = instructions(p, sc)
    assert [ln.split(". ")[0] for ln in lines] == ["1", "2", "3", "4"]
    assert "Corner at 0, 220, 120 mm" in lines[-1]


def test_cylinders_and_spheres_are_drawn_as_such():
    sc = _scene()
    p = _plan(sc)
    by = {q.item_id: q for q in p.placements}
    assert solid(by["water"], BOTTLE).axis == 0 and solid(by["bread"], BREAD).shape.value == "box"
    verts, _ = item_mesh(by["water"], BOTTLE)
    v = np.asarray(verts)
    assert v[:, 0].min() == pytest.approx(0) and v[:, 0].max() == pytest.approx(260)
    r = np.hypot(v[:-2, 1] - 260, v[:-2, 2] - 160)  # the rims: radius 40 mm around the axis
    assert np.allclose(r, 40)
    sv = np.asarray(item_mesh(by["orange"], ORANGE)[0])
    assert np.allclose(np.linalg.norm(sv - [360, 40, 40], axis=1), 40)
    assert len(item_mesh(by["bread"], BREAD)[0]) == 8
    fig = plan_figure(p, sc)
    meshes = {t.meta["item_id"]: t for t in fig.data if t.type == "mesh3d"}
    assert len(meshes["water"].x) == len(verts) and len(meshes["orange"].x) == len(sv)


def test_html_and_png_share_millimetres_and_colours(tmp_path):
    import matplotlib.image as mpimg

    sc = _scene()
    p = _plan(sc)
    fig = plan_figure(p, sc)
    assert fig.layout.scene.xaxis.title.text == "x [mm]" and fig.layout.scene.zaxis.title.text == "z [mm]"
    meshes = [t for t in fig.data if t.type == "mesh3d"]
    assert max(max(t.x) for t in meshes) <= 400 + 1e-6 and max(max(t.x) for t in meshes) > 300
    by = {q.item_id: q for q in p.placements}
    assert {t.meta["item_id"]: t.color for t in meshes} == {i: colour(by[i].order) for i in by}
    # the slider sits in a bottom margin of its own, below the 3D scene
    assert fig.layout.margin.b >= SLIDER_MARGIN and fig.layout.sliders[0].yanchor == "top"
    # the PNG paints the highlighted bread in the viewer's colour for its step
    only_bread = p.model_copy(update={"placements": (by["bread"],)})
    png = draw_plan(sc, only_bread, tmp_path / "b.png", highlight="bread")
    img = mpimg.imread(png)[:, :, :3]
    want = np.array([int(colour(by["bread"].order)[k : k + 2], 16) / 255 for k in (1, 3, 5)])
    near = np.linalg.norm(img - want, axis=2) < 0.08
    assert near.sum() > 2000


def _red_pixels(path) -> int:
    import matplotlib.image as mpimg

    img = mpimg.imread(path)[:, :, :3]
    red = np.array([int(HIGHLIGHT[k : k + 2], 16) / 255 for k in (1, 3, 5)])
    return int((np.linalg.norm(img - red, axis=2) < 0.15).sum())


def test_step_images_highlight_the_new_item(tmp_path):
    sc = _scene()
    p = _plan(sc)
    files = write_steps(p, sc, tmp_path / "steps")
    assert len(files) == 5 and files[-1].name == "steps.md"
    plain = draw_plan(sc, p, tmp_path / "plain.png")
    assert _red_pixels(plain) == 0
    assert all(_red_pixels(f) > 100 for f in files[:-1])
    md = files[-1].read_text()
    assert "on top of the sliced bread loaf" in md and md.count("![step") == 4
