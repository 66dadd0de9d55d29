"""MJCF loads in MuJoCo with every item where the plan puts it; CollisionObjects round-trip."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ipack.export import from_collision_objects, to_collision_objects, to_mjcf, to_pybullet_primitives
from ipack.model import Shape
from ipack.model.orientation import matrix_from_quat_wxyz, rotation_matrix
from ipack.semantics import apply_generator
from ipack.solve import plan


@pytest.fixture(scope="module")
def packed():
    from ipack.model.io import demo_scene

    scene, _ = apply_generator(demo_scene(), "knowledge")
    return scene, plan(scene)


def test_mjcf_loads_in_mujoco_with_planned_poses(packed):
    mujoco = pytest.importorskip("mujoco")  # in the test extra; skip only outside it
    scene, p = packed
    origin = (0.3, -0.2, 0.05)
    model = mujoco.MjModel.from_xml_string(to_mjcf(p, scene, origin=origin))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    for pl in p.placements:
        gid = model.body(f"item_{pl.item_id}").geomadr[0]
        centre = data.geom_xpos[gid]
        xmat = data.geom_xmat[gid].reshape(3, 3)
        np.testing.assert_allclose(centre, np.add(pl.center, origin), atol=1e-9)
        if pl.shape is Shape.CYLINDER:  # drawn as a cylinder along its recorded axis
            assert model.geom_type[gid] == mujoco.mjtGeom.mjGEOM_CYLINDER
            assert abs(xmat[pl.cylinder_axis, 2]) == pytest.approx(1.0)
            assert 2 * model.geom_size[gid][1] == pytest.approx(pl.dims[pl.cylinder_axis])
        else:
            extents = np.abs(xmat) @ (2 * model.geom_size[gid])  # world AABB of the box geom
            np.testing.assert_allclose(extents, pl.dims, atol=1e-6)
        assert model.body_mass[model.body(f"item_{pl.item_id}").id] == pytest.approx(
            scene.item(pl.item_id).mass
        )


def test_mjcf_plan_is_physically_stable_for_a_second(packed):
    mujoco = pytest.importorskip("mujoco")
    scene, p = packed
    model = mujoco.MjModel.from_xml_string(to_mjcf(p, scene))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    start = {pl.item_id: data.body(f"item_{pl.item_id}").xpos.copy() for pl in p.placements}
    for _ in range(int(1.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
    drift = {k: float(np.linalg.norm(data.body(f"item_{k}").xpos - v)) for k, v in start.items()}
    assert max(drift.values()) < 0.02, drift  # a supported plan does not collapse


def test_quaternions_rotate_own_dims_onto_placed_dims(packed):
    scene, p = packed
    for pl in p.placements:
        R = rotation_matrix(pl.orientation)
        np.testing.assert_allclose(np.abs(R) @ np.array(scene.item(pl.item_id).dims), pl.dims, atol=1e-9)


def test_collision_objects_round_trip(packed):
    scene, p = packed
    objs = to_collision_objects(p, scene, frame_id="box_link", origin=(1.0, 2.0, 0.5))
    again = json.loads(json.dumps(objs))
    assert all(o["header"]["frame_id"] == "box_link" and o["operation"] == 0 for o in again)
    assert all(set(o["primitive_poses"][0]["orientation"]) == {"x", "y", "z", "w"} for o in again)
    rows = {r[0]: r for r in from_collision_objects(again)}
    for pl in p.placements:
        iid, dims, centre, q = rows[pl.item_id]
        assert dims == scene.item(pl.item_id).dims  # full side lengths, own frame
        np.testing.assert_allclose(np.subtract(centre, (1.0, 2.0, 0.5)), pl.center, atol=1e-12)
        np.testing.assert_allclose(q, pl.quat_wxyz, atol=1e-12)


def test_pybullet_primitives_use_xyzw(packed):
    scene, p = packed
    rows = to_pybullet_primitives(p, scene)
    for r, pl in zip(rows, sorted(p.placements, key=lambda q: q.order)):
        assert r["id"] == pl.item_id
        x, y, z, w = r["baseOrientation"]
        if pl.shape is Shape.CYLINDER:  # the body's z turned onto the cylinder's axis
            assert r["shape"] == "GEOM_CYLINDER" and r["height"] == pytest.approx(pl.dims[pl.cylinder_axis])
            assert abs(matrix_from_quat_wxyz((w, x, y, z))[pl.cylinder_axis, 2]) == pytest.approx(1.0)
        else:
            assert r["shape"] == "GEOM_BOX" and (w, x, y, z) == pl.quat_wxyz
            assert r["halfExtents"] == [d / 2 for d in scene.item(pl.item_id).dims]
    assert {r["shape"] for r in rows} == {"GEOM_BOX", "GEOM_CYLINDER"}  # the demo's cans and bottle


def test_spheres_export_as_spheres():
    from ipack import Container, Item, Scene

    sc = Scene(
        items=[Item(id="ball", name="tennis ball", dims=(0.065, 0.065, 0.065))],
        containers=[Container(id="box", dims=(0.1, 0.1, 0.1))],
    )
    p = plan(sc)
    assert p.placements[0].shape is Shape.SPHERE
    assert to_pybullet_primitives(p, sc)[0]["shape"] == "GEOM_SPHERE"
    assert 'type="sphere"' in to_mjcf(p, sc)


def test_export_cli(tmp_path, demo):
    from tests.conftest import run_cli

    scene_path = tmp_path / "scene.json"
    scene_path.write_text(demo.model_dump_json())
    r = run_cli("plan", str(scene_path), "-o", str(tmp_path / "plan.json"))
    assert r.returncode == 0, r.stderr
    r = run_cli("export", str(tmp_path / "plan.json"), str(scene_path), "-f", "moveit", "--frame-id", "tray")
    assert r.returncode == 0, r.stderr
    assert {o["id"] for o in json.loads(r.stdout)} == {it.id for it in demo.items}
    r = run_cli("export", str(tmp_path / "plan.json"), "-f", "urdf")
    assert r.returncode == 2 and "unknown format 'urdf'" in r.stderr
    r = run_cli("export", str(tmp_path / "plan.json"), "--origin", "1,2")
    assert r.returncode == 2 and "--origin must be three numbers" in r.stderr
    r = run_cli(
        "view",
        str(tmp_path / "plan.json"),
        str(scene_path),
        "-o",
        str(tmp_path / "v.html"),
        "--png",
        str(tmp_path / "v.png"),
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "v.html").stat().st_size > 1e6 and (tmp_path / "v.png").exists()
