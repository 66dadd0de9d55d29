"""The workspace: the support plane is the table (not the larger floor), only what stands on it
within its extent is kept, the rest is reported; ROI; flying/specular pixel removal."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.errors import SceneError
from ipack.perception.camera import Camera
from ipack.perception.realistic import TABLE_TOP
from ipack.perception.room import realistic_frame
from ipack.perception.segment import isolated_pixels
from ipack.perception.support import find_workspace, roi_mask
from ipack.perception.synthetic import look_down_camera, render


@pytest.fixture(scope="module")
def tilted_frame():
    return realistic_frame(4, 60.0, clutter=False)  # the floor, a second table, a chair, a robot base


def _bare(cam: Camera) -> Camera:
    return Camera(K=cam.K, width=cam.width, height=cam.height, depth_scale=cam.depth_scale)


def test_support_plane_is_the_table_not_the_floor(tilted_frame):
    fr = tilted_frame
    ws = find_workspace(fr.depth, _bare(fr.camera))
    # the chosen plane holds the table top: world points of table pixels are at height ~0
    T_true = fr.camera.T_world_camera
    pts = fr.camera.backproject(fr.depth)
    world = pts @ T_true[:3, :3].T + T_true[:3, 3]
    table = (np.abs(world[..., 2] - TABLE_TOP) < 0.005) & (fr.seg < 0)
    assert np.nanmedian(np.abs(ws.height[table])) < 0.005
    floor = (world[..., 2] < 0.01) & (fr.depth > 0)
    assert floor.sum() > 5000  # the floor is in view, and it is far below the chosen plane
    assert np.nanmedian(ws.height[floor]) < -0.6
    # the foreground is (almost) only item pixels; furniture and the robot base are reported
    items = fr.seg >= 0
    assert (ws.foreground & ~items).sum() < 0.05 * ws.foreground.sum()
    assert (ws.foreground & items).sum() > 0.8 * items.sum()
    assert any("outside the table's extent" in w for w in ws.warnings)


def test_given_pose_is_shifted_to_the_plane(tilted_frame):
    fr = tilted_frame
    ws = find_workspace(fr.depth, fr.camera)  # pose given: world z up, table at z = 0.74
    assert ws.T_world_camera[2, 3] == pytest.approx(fr.camera.T_world_camera[2, 3] - TABLE_TOP, abs=0.005)


def test_roi_keeps_only_what_is_inside():
    cam = look_down_camera()
    from ipack.perception.synthetic import Solid

    solids = [
        Solid(-0.15, 0.0, 0.2, (0.12, 0.08, 0.06)),
        Solid(0.15, 0.0, 0.0, (0.07, 0.07, 0.1), "cylinder"),
    ]
    _, depth, seg = render(cam, solids)
    left = roi_mask(
        f"0,0 {cam.width // 2},0 {cam.width // 2},{cam.height} 0,{cam.height}", cam.width, cam.height
    )
    ws = find_workspace(depth, cam, roi=left)
    assert ws.foreground[seg == 0].mean() > 0.9 and not ws.foreground[seg == 1].any()


def test_roi_errors(tmp_path):
    with pytest.raises(SceneError, match="at least 3 pixel points"):
        roi_mask("10,10 20,20", 64, 48)
    with pytest.raises(SceneError, match="at least 3 pixel points"):
        roi_mask("a,b c,d e,f", 64, 48)
    from PIL import Image

    Image.fromarray(np.zeros((10, 10), np.uint8)).save(tmp_path / "m.png")
    with pytest.raises(SceneError, match="mask is 10x10, the frame 64x48"):
        roi_mask(str(tmp_path / "m.png"), 64, 48)


def test_isolated_pixels_are_flying_and_specular_ones():
    depth = np.full((40, 40), 1.0)
    depth[:, 20:] = 0.8  # a clean step: no pixel on it is isolated
    depth[10, 10] = 1.2  # a specular spike
    depth[30, 20] = 0.9  # a flying pixel between the two surfaces
    flagged = isolated_pixels(depth)
    assert flagged[10, 10] and flagged[30, 20]
    assert flagged.sum() == 2
