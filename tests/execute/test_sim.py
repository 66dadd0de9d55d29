"""Execution in PyBullet: a short episode end to end, the robot-executable scene, recovery."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ipack import Container, Item, Scene
from ipack.execute import run_episode, sim_scene
from ipack.semantics import apply_generator
from tests.conftest import run_cli

pytest.importorskip("pybullet")
pytest.importorskip("ompl")

ITEMS = [
    Item(id="butter", name="butter", dims=(0.103, 0.053, 0.024), mass=0.25),
    Item(id="tuna", name="canned tuna", dims=(0.066, 0.066, 0.033), mass=0.15),
    Item(id="ketchup", name="bottle of ketchup", dims=(0.148, 0.064, 0.043), mass=0.4),
]
BOXES = [Container(id="small", dims=(0.26, 0.2, 0.12)), Container(id="large", dims=(0.34, 0.26, 0.16))]


def test_short_headless_episode_end_to_end():
    # a deterministic plan: the same episode on any machine (CP-SAT workers racing to one of
    # several optimal layouts would make the plan, and so the episode, depend on the load)
    scene, _ = apply_generator(Scene(name="three", items=ITEMS, containers=BOXES), "knowledge")
    res, ep = run_episode(scene.with_settings(deterministic=True, time_limit=2.0), seed=1)
    ep.close()
    assert not res.debug_attach and res.note == "friction grasps"
    assert res.container_id == "small"
    assert [it.success for it in res.items] == [True, True, True], [
        (it.item_id, it.cause) for it in res.items
    ]
    assert res.success_rate == 1.0
    for it in res.items:
        assert it.picked and it.placed and it.position_error_m < 0.05
        assert it.crush_limit_n > 0 and it.grip_force_n >= 5.0
    assert res.density_settled == pytest.approx(res.density_plan)
    assert res.C_settled is not None and res.N_o_settled is not None
    assert res.collision_checks > 0 and res.motion_plans >= 6


def test_sim_scene_keeps_items_as_they_lie():
    s = sim_scene(Scene(items=ITEMS, containers=BOXES))
    for it in s.items:
        assert it.allowed_orientations == (0, 1)
    tuna = next(i for i in s.items if i.id == "tuna")
    assert tuna.shape.value == "cylinder" and tuna.dims[2] == pytest.approx(0.033)
    ketchup = next(i for i in s.items if i.id == "ketchup")
    assert ketchup.shape.value == "box" and ketchup.dims[2] == pytest.approx(0.043)
    assert s.settings.padding == 0.005


def test_sim_cli_json(tmp_path):
    p = tmp_path / "scene.json"
    p.write_text(Scene(name="cli", items=ITEMS[:2], containers=BOXES).model_dump_json())
    r = run_cli("sim", str(p), "--json", "--out", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    rep = json.loads(r.stdout)
    assert rep["success_rate"] == 1.0 and len(rep["items"]) == 2
    assert (tmp_path / "out" / "final.png").stat().st_size > 1000
    assert json.loads((tmp_path / "out" / "result.json").read_text())["success_rate"] == 1.0


def test_an_item_wedged_in_the_hand_is_put_back_on_the_table():
    from ipack.execute.task import make_episode
    from ipack.solve import plan as solve_plan

    scene = sim_scene(Scene(name="three", items=ITEMS, containers=BOXES))
    ep = make_episode(scene, solve_plan(scene), seed=1)
    try:
        ep.setup()
        w, r = ep.world, ep.world.robot
        q = r.ik(np.array([0.45, 0.0, 0.25]), 0.0)
        r.set_joints(q)
        r.command(q)
        r.grip(r.max_opening)
        w.step(60)
        hp, hq = r.ee_pose()
        # the butter held by its 53 mm width between the fingers, as if caught with a
        # neighbour (its long side across the closing direction)
        yaw = ep.mover.hand_yaw() + np.pi / 2
        quat = w.p.getQuaternionFromEuler([0, 0, yaw])
        w.p.resetBasePositionAndOrientation(w.items["butter"].body, list(hp), quat)
        r.grip(0.0, force=20.0)
        w.step(120)
        assert ep.mover.in_hand() == ["butter"]
        assert ep.mover.clear_hand(ep.spawn) == ["butter"]
        w.step(120)
        assert ep.mover.in_hand() == []
        pos, _ = w.pose("butter")
        assert pos[2] < 0.03  # lying on the table again
        assert np.linalg.norm(pos[:2] - np.array(ep.spawn["butter"])) < 0.05
    finally:
        ep.close()
