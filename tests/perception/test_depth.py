"""The depth detector, geometry, tracking and grasps on frames rendered with known truth."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ipack.bench.perception import evaluate_frame, random_tabletop
from ipack.errors import SceneError
from ipack.perception import Camera, left_its_place, match, top_down_grasp
from ipack.perception.depth_backend import detect, fit_plane, table_frame
from ipack.perception.geometry import measure, world_points
from ipack.perception.rle import decode, encode
from ipack.perception.synthetic import Solid, look_down_camera, render


@pytest.mark.parametrize("seed", range(4))
def test_finds_every_item_within_1cm_on_clean_frames(seed):
    rng = np.random.default_rng(seed)
    solids = random_tabletop(6, rng)
    r = evaluate_frame(look_down_camera(), solids, noise=0.0, seed=seed)
    assert r["tp"] == r["items"] == r["detections"] == len(solids)
    assert max(r["errors"]) < 0.01


def test_world_frame_from_the_table_when_no_pose_is_given():
    cam = look_down_camera(tilt_deg=10)
    solids = [
        Solid(0.0, -0.05, 0.4, (0.18, 0.09, 0.06)),
        Solid(0.15, 0.05, 0.0, (0.07, 0.07, 0.12), "cylinder"),
    ]
    _, depth, _ = render(cam, solids)
    bare = Camera(K=cam.K, width=cam.width, height=cam.height)  # no T_world_camera
    dets, plane = detect(depth, bare)
    T = table_frame(plane)
    got = sorted(measure(world_points(depth, d.mask, bare, T)).dims for d in dets)
    want = sorted([(0.18, 0.09, 0.06), (0.07, 0.07, 0.12)])
    np.testing.assert_allclose(got, want, atol=0.006)
    # the plane normal is the world z axis: table points have z = 0 in that frame
    pts = bare.backproject(depth)[depth > 0] @ T[:3, :3].T + T[:3, 3]
    assert abs(np.median(pts[:, 2])) < 1e-3


def test_noise_degrades_gracefully():
    rng = np.random.default_rng(5)
    sets = [random_tabletop(5, rng) for _ in range(3)]
    cam = look_down_camera()
    med = []
    for noise in (0.0, 0.002, 0.005):
        errs = []
        for k, s in enumerate(sets):
            r = evaluate_frame(cam, s, noise, k)
            assert r["tp"] == len(s)  # every item is still found
            errs += r["errors"]
        med.append(float(np.median(errs)))
    assert med[0] < 0.003 and med[1] < 0.006 and med[2] < 0.012
    assert med[0] <= med[1] <= med[2]


def test_plane_fit_rejects_empty_depth():
    cam = look_down_camera()
    with pytest.raises(SceneError, match="too few valid"):
        fit_plane(cam.backproject(np.zeros((cam.height, cam.width))).reshape(-1, 3))


def test_tracking_keeps_identities_when_items_move_slightly():
    cam = look_down_camera()
    solids = random_tabletop(5, np.random.default_rng(9))
    _, d0, _ = render(cam, solids)
    moved = [Solid(s.x + 0.01, s.y - 0.008, s.yaw + 0.05, s.dims, s.shape, s.colour) for s in solids]
    _, d1, _ = render(cam, moved)
    a, _ = detect(d0, cam)
    b, _ = detect(d1, cam)
    perm = [3, 0, 4, 1, 2]  # shuffle the new list: matching must not rely on order
    new = [b[i].mask for i in perm]
    m = match([x.mask for x in a], new)
    assert {i: m[i] for i in range(5)} == {i: perm[i] for i in range(5)}
    # one item picked up: its table mask no longer overlaps anything
    _, d2, _ = render(cam, moved[1:])
    c, _ = detect(d2, cam)
    gone = [x.mask for x in c]
    assert left_its_place(b[0].mask, gone)
    assert not left_its_place(b[1].mask, gone)


def test_grasp_from_a_synthetic_mask():
    # a 0.2 x 0.06 m rectangle rotated by 30 degrees, top at z = 0.05
    rng = np.random.default_rng(1)
    u, v = rng.uniform(-0.1, 0.1, 4000), rng.uniform(-0.03, 0.03, 4000)
    a = np.radians(30)
    pts = np.stack(
        [0.3 + u * np.cos(a) - v * np.sin(a), -0.1 + u * np.sin(a) + v * np.cos(a), np.full_like(u, 0.05)],
        axis=1,
    )
    g = top_down_grasp(pts, z_offset=-0.01)
    assert g.position == pytest.approx((0.3, -0.1, 0.04), abs=3e-3)
    # fingers close along the short side: perpendicular to the 30-degree long axis
    diff = (g.yaw - (a + np.pi / 2) + np.pi / 2) % np.pi - np.pi / 2
    assert abs(diff) < 0.02
    assert g.width == pytest.approx(0.06, abs=0.003)


def test_grasp_on_rendered_item_is_on_the_item():
    cam = look_down_camera()
    s = Solid(0.1, 0.05, 0.7, (0.16, 0.07, 0.09))
    _, depth, _ = render(cam, [s])
    (d,), _ = detect(depth, cam)
    g = top_down_grasp(world_points(depth, d.mask, cam, cam.T_world_camera))
    assert g.position[:2] == pytest.approx((0.1, 0.05), abs=0.004)
    assert g.position[2] == pytest.approx(0.09, abs=0.01)  # mostly the top face
    assert g.width == pytest.approx(0.07, abs=0.01)


def test_rle_round_trip():
    rng = np.random.default_rng(0)
    for _ in range(20):
        m = rng.random((13, 17)) > 0.6
        assert (decode(encode(m), 17, 13) == m).all()
    assert encode(np.ones((2, 2), bool)) == [0, 4]


def test_intrinsics_errors(tmp_path):
    p = tmp_path / "K.json"
    p.write_text(
        json.dumps({"K": [[600, 0, 320], [0, 600, 240]], "depth_scale": 0.001, "width": 640, "height": 480})
    )
    with pytest.raises(SceneError, match="'K' must be a 3x3"):
        Camera.from_json(p)
    p.write_text(json.dumps({"K": [[600, 0, 320], [0, 600, 240], [0, 0, 1]], "width": 640, "height": 480}))
    with pytest.raises(SceneError, match="missing field 'depth_scale'"):
        Camera.from_json(p)
    p.write_text(
        json.dumps(
            {
                "K": [[600, 0, 320], [0, 600, 240], [0, 0, 1]],
                "width": 640,
                "height": 480,
                "depth_scale": 0.001,
                "T_world_camera": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
            }
        )
    )
    with pytest.raises(SceneError, match="rigid"):
        Camera.from_json(p)


def test_strong_white_noise_still_finds_the_items():
    """10 mm white noise per pixel (well above a real sensor's at 0.9 m): the workspace and the
    step/crease thresholds follow the noise measured on the table, so items are still found."""
    rng = np.random.default_rng(3)
    sets = [random_tabletop(6, rng) for _ in range(2)]
    results = [evaluate_frame(look_down_camera(), s, 0.01, k) for k, s in enumerate(sets)]
    tp, total = sum(r["tp"] for r in results), sum(r["items"] for r in results)
    assert tp >= 0.8 * total
    assert float(np.median([e for r in results for e in r["errors"]])) < 0.03


def test_bench_report_is_a_model():
    from ipack.bench.perception import SyntheticReport, perception_markdown, run_perception_bench

    rep = run_perception_bench(scenes=1, items=3, noises=(0.0,), seed=2)
    assert isinstance(rep, SyntheticReport) and rep.rows[0].recall == 1.0
    assert "| 0.0 | 1.000 |" in perception_markdown(rep, 1, 3)
    assert rep.model_dump(mode="json")["rows"][0]["items"] == 3
