"""perceive / run end to end: files in, scene and plan out; the VLM selection path."""

from __future__ import annotations

import json

import numpy as np
from PIL import Image

from ipack import load_scene
from ipack.perception import perceive, write_depth
from ipack.perception.synthetic import Solid, look_down_camera, render
from ipack.solve import plan
from tests.conftest import run_cli

SOLIDS = [
    Solid(-0.15, -0.08, 0.3, (0.2, 0.1, 0.07), colour=(220, 200, 60)),
    Solid(0.15, 0.1, -0.5, (0.12, 0.08, 0.15), colour=(60, 200, 60)),
    Solid(0.0, 0.2, 0.0, (0.066, 0.066, 0.1), "cylinder", (200, 50, 50)),
    Solid(-0.25, 0.22, 0.0, (0.16, 0.12, 0.02), colour=(120, 90, 60)),
]  # a flat tray


def _write_frame(tmp_path, cam, solids):
    rgb, depth, _ = render(cam, solids)
    Image.fromarray(rgb).save(tmp_path / "rgb.png")
    write_depth(tmp_path / "depth.png", depth, cam.depth_scale)
    (tmp_path / "K.json").write_text(json.dumps(cam.to_dict()))
    return rgb, depth


def test_perceive_and_run_cli(tmp_path):
    cam = look_down_camera()
    _write_frame(tmp_path, cam, SOLIDS[:3])
    r = run_cli(
        "perceive",
        str(tmp_path / "rgb.png"),
        str(tmp_path / "depth.png"),
        "-K",
        str(tmp_path / "K.json"),
        "-o",
        str(tmp_path / "scene.json"),
    )
    assert r.returncode == 0, r.stderr
    scene = load_scene(tmp_path / "scene.json")
    assert len(scene.items) == 3
    got = sorted(tuple(sorted(it.dims[:2], reverse=True)) + (it.dims[2],) for it in scene.items)
    want = sorted([(0.2, 0.1, 0.07), (0.12, 0.08, 0.15), (0.066, 0.066, 0.1)])
    np.testing.assert_allclose(got, want, atol=0.01)
    for it in scene.items:
        assert it.observed is not None and it.observed.sources["dims_used"] == "depth"
        assert it.mass > 0 and it.observed.sources["mass_used"] == "volume_estimate"
    assert Image.open(tmp_path / "scene_annotated.png").size == (640, 480)
    assert plan(scene).validated
    r = run_cli(
        "run",
        str(tmp_path / "rgb.png"),
        str(tmp_path / "depth.png"),
        "-K",
        str(tmp_path / "K.json"),
        "--out",
        str(tmp_path / "out"),
    )
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "PLAN.json").exists() and (tmp_path / "out" / "PLAN.png").exists()
    r = run_cli(
        "perceive", str(tmp_path / "rgb.png"), str(tmp_path / "rgb.png"), "-K", str(tmp_path / "K.json")
    )
    assert r.returncode == 2 and "depth must be a single-channel 16-bit PNG" in r.stderr


def test_vlm_selects_names_and_rejects_the_tray(llm_server):
    cam = look_down_camera()
    rgb, depth, _ = render(cam, SOLIDS)
    probe = perceive(rgb, depth, cam)  # which number is which region, from the masks
    number_of = {}
    for it in probe.scene.items:
        x, y, _ = it.observed.pose
        k = int(np.argmin([np.hypot(x - s.x, y - s.y) for s in SOLIDS]))
        number_of[k] = it.observed.label_number
    answer = {
        "items": [
            {
                "number": number_of[0],
                "name": "box of crackers",
                "dims": [0.21, 0.1, 0.07],
                "mass": 0.25,
                "confidence": 0.9,
            },
            {
                "number": number_of[1],
                "name": "1 l milk carton",
                "dims": [0.12, 0.08, 0.15],
                "mass": 1.05,
                "confidence": 0.8,
            },
            {
                "number": number_of[2],
                "name": "can of tomato soup",
                "dims": [0.07, 0.07, 0.1],
                "mass": 0.4,
                "confidence": 0.95,
            },
        ]
    }
    llm_server.push({"json": answer})
    res = perceive(rgb, depth, cam, vlm=f"openai-compatible/vlm?base_url={llm_server.url}/v1")
    names = sorted(it.name for it in res.scene.items)
    assert names == ["1 l milk carton", "box of crackers", "can of tomato soup"]  # no tray
    soup = next(it for it in res.scene.items if it.name == "can of tomato soup")
    assert soup.mass == 0.4 and soup.observed.sources["mass_used"] == "vlm"
    assert "kb_dims" in soup.observed.sources  # the knowledge base's typical size is reported
    body = json.dumps(llm_server.requests[-1]["body"])
    assert "image_url" in body and "labelled regions are: 1, 2, 3, 4" in body
