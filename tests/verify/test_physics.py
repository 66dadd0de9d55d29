"""The physics check in real PyBullet: stable plans stand, unstable ones are caught."""

import json

import pytest

from ipack import Container, Item, Scene
from ipack.model import Shape, save_json
from ipack.solve import plan as solve
from tests.conftest import run_cli
from tests.verify.test_validator import make_plan

pytest.importorskip("pybullet")

from ipack.verify.physics import cylinder_vertices, item_mass, settle

BOX = Container(id="box", dims=(0.3, 0.2, 0.3))


def _scene(*items: Item) -> Scene:
    return Scene(items=items, containers=[BOX])


def test_a_solved_plan_with_real_shapes_stands():
    items = [
        Item(id="can", name="can of beans", dims=(0.074, 0.074, 0.11), mass=0.45),
        Item(id="cereal", name="cereal box", dims=(0.2, 0.07, 0.28), mass=0.5),
        Item(id="apple", name="apple", dims=(0.075, 0.075, 0.075), mass=0.2),
        Item(id="butter", name="butter", dims=(0.103, 0.053, 0.024), mass=0.25),
    ]
    sc = _scene(*items)
    p = solve(sc, time_limit=5)
    rep = settle(sc, p)
    assert rep.ok, rep.summary()
    assert rep.items == 4 and set(rep.moved) == {it.id for it in items}


def test_an_overhanging_box_tips():
    base = Item(id="base", dims=(0.1, 0.1, 0.1), mass=0.5)
    board = Item(id="board", dims=(0.2, 0.1, 0.02), mass=0.5)
    sc = _scene(base, board)
    p = make_plan(sc, [("base", (0, 0, 0), 0), ("board", (0.07, 0, 0.1), 0)], box=BOX)  # 70 % over air
    rep = settle(sc, p)
    assert [m.item_id for m in rep.movers] == ["board"]
    assert "board" in rep.summary()


def test_a_box_on_a_lying_can_does_not_stand():
    can = Item(id="can", dims=(0.08, 0.08, 0.2), shape=Shape.CYLINDER, mass=0.4)  # lies along x
    box = Item(id="box", dims=(0.12, 0.1, 0.03), mass=1.0)
    sc = _scene(can, box)
    # the box centre 2 cm off the can's crest (still over its bounding box): it rolls away
    p = make_plan(sc, [("can", (0.05, 0.05, 0), 5), ("box", (0.08, 0.06, 0.08), 0)], box=BOX)
    assert sc.item("can").placed_axis(5) == 0
    rep = settle(sc, p)
    assert rep.movers, rep.summary()


def test_shapes_and_masses():
    verts = cylinder_vertices((0.2, 0.08, 0.06), 0)
    xs, ys, zs = zip(*verts)
    assert max(xs) == pytest.approx(0.1) and max(ys) == pytest.approx(0.04) and max(zs) == pytest.approx(0.03)
    assert item_mass(Item(id="a", dims=(0.1, 0.1, 0.1), mass=0.7)) == 0.7
    assert item_mass(Item(id="a", dims=(0.1, 0.1, 0.1))) == pytest.approx(0.4)  # 1 l at 400 kg/m^3


def test_cli_validate_physics_exit_codes(tmp_path):
    base = Item(id="base", dims=(0.1, 0.1, 0.1), mass=0.5)
    board = Item(id="board", dims=(0.2, 0.1, 0.02), mass=0.5)
    sc = _scene(base, board)
    save_json(sc, tmp_path / "scene.json")
    save_json(
        make_plan(sc, [("base", (0, 0, 0), 0), ("board", (0.07, 0, 0.1), 0)], box=BOX), tmp_path / "bad.json"
    )
    save_json(
        make_plan(sc, [("base", (0, 0, 0), 0), ("board", (0.0, 0, 0.1), 0)], box=BOX), tmp_path / "ok.json"
    )
    bad = run_cli("validate", str(tmp_path / "scene.json"), str(tmp_path / "bad.json"), "--physics", "--json")
    assert bad.returncode == 1, bad.stderr
    out = json.loads(bad.stdout)
    assert not out["physics"]["ok"] and out["physics"]["movers"][0]["item_id"] == "board"
    ok = run_cli("validate", str(tmp_path / "scene.json"), str(tmp_path / "ok.json"), "--physics")
    assert ok.returncode == 1 and "physics" in ok.stdout  # valid geometry? no: 50 % support -> invalid
    assert "all 2 items stand" in ok.stdout


def test_a_load_on_an_overhang_tips_what_stands_alone():
    """The load-path rule in physics: a board 62.5 % on a block stands; a weight over the
    block keeps it standing; the same weight on its overhang tips both (the validator's
    'rests on the overhang'). hope-0-8's butter and orange fell this way."""
    from ipack.verify import validate

    block = Item(id="block", dims=(0.1, 0.1, 0.1), mass=0.5)
    board = Item(id="board", dims=(0.16, 0.1, 0.02), mass=0.1)
    weight = Item(id="weight", dims=(0.04, 0.1, 0.04), mass=0.5)
    sc = _scene(block, board, weight)
    base = [("block", (0, 0, 0), 0), ("board", (0, 0, 0.1), 0)]
    assert settle(sc, make_plan(sc, base, box=BOX)).ok
    over = make_plan(sc, [*base, ("weight", (0.05, 0, 0.12), 0)], box=BOX)
    assert validate(sc, over).ok and settle(sc, over).ok
    off = make_plan(sc, [*base, ("weight", (0.12, 0, 0.12), 0)], box=BOX)
    assert not validate(sc, off).ok
    rep = settle(sc, off)
    assert {m.item_id for m in rep.movers} >= {"board", "weight"}, rep.summary()


def test_meshes_touch_where_the_items_do():
    """Bullet's convex meshes carry a collision margin outside their vertices: the physics
    check builds them that much smaller, so a can placed on the floor rests on it (no 1 mm dip
    at the start) and a can 1 mm from a box is not pushed by it at the first step."""
    import pybullet as pb

    from ipack.verify.physics import MESH_MARGIN, collision_shape

    can = Item(id="can", dims=(0.066, 0.066, 0.1), shape=Shape.CYLINDER, cylinder_axis=0)
    block = Item(id="block", dims=(0.1, 0.1, 0.1))
    sc = _scene(can, block)
    plan = make_plan(sc, [("can", (0.0, 0.0, 0.0), 0), ("block", (0.101, 0.0, 0.0), 0)], box=BOX)
    cid = pb.connect(pb.DIRECT)
    try:
        floor = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=[1, 1, 0.01], physicsClientId=cid)
        pb.createMultiBody(0, floor, basePosition=[0, 0, -0.01], physicsClientId=cid)
        bodies = []
        for p in plan.placements:
            col = collision_shape(pb, cid, sc.item(p.item_id), p)
            bodies.append(pb.createMultiBody(0.3, col, basePosition=p.center, physicsClientId=cid))
        pb.performCollisionDetection(physicsClientId=cid)
        depth = [c[8] for c in pb.getContactPoints(bodyA=bodies[0], physicsClientId=cid)]
    finally:
        pb.disconnect(physicsClientId=cid)
    assert depth and min(depth) > -MESH_MARGIN / 10  # touches the floor, not 1 mm into it
    assert settle(sc, plan).ok
