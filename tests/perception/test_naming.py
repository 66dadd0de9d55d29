"""Naming items without a VLM: names in label order, '-' for no item, size contradictions."""

from __future__ import annotations

import numpy as np
import pytest

from ipack.errors import IpackError
from ipack.perception import perceive
from ipack.perception.naming import parse_names, size_conflict
from ipack.perception.synthetic import Solid, look_down_camera, render

SOLIDS = [
    Solid(-0.15, -0.08, 0.3, (0.21, 0.158, 0.06), colour=(220, 200, 60)),  # a cracker box lying flat
    Solid(0.15, 0.1, 0.0, (0.066, 0.066, 0.101), "cylinder", (200, 50, 50)),  # a soup can
    Solid(0.1, -0.15, -0.4, (0.2, 0.12, 0.09), colour=(60, 120, 200)),
]


def _numbers(res) -> dict[int, int]:
    out = {}
    for it in res.scene.items:
        x, y, _ = it.observed.pose
        out[int(np.argmin([np.hypot(x - s.x, y - s.y) for s in SOLIDS]))] = it.observed.label_number
    return out


def test_names_in_label_order_feed_the_knowledge_base():
    cam = look_down_camera()
    rgb, depth, _ = render(cam, SOLIDS)
    num = _numbers(perceive(rgb, depth, cam))
    names = [""] * 3
    names[num[0] - 1], names[num[1] - 1], names[num[2] - 1] = "cracker box", "soup can", "-"
    res = perceive(rgb, depth, cam, names=", ".join(names))
    got = {it.name: it for it in res.scene.items}
    assert sorted(got) == ["cracker box", "soup can"]  # '-' is not an item
    soup = got["soup can"]
    assert soup.observed.sources["mass_used"] == "kb" and "kb_dims" in soup.observed.sources
    assert soup.observed.sources["dims_used"] == "kb_standard"
    assert not any("contradicts" in w for w in res.warnings)


def test_a_size_that_contradicts_the_name_is_flagged():
    cam = look_down_camera()
    rgb, depth, _ = render(cam, SOLIDS)
    num = _numbers(perceive(rgb, depth, cam))
    names = ["mug"] * 3
    names[num[2] - 1] = "soup can"  # a 200 x 120 x 90 mm box called a soup can
    res = perceive(rgb, depth, cam, names=names)
    wrong = next(it for it in res.scene.items if it.observed.label_number == num[2])
    assert "contradicts a typical 'soup can'" in wrong.observed.sources["size_conflict"]
    assert any(f"item{num[2]} (soup can)" in w and "contradicts" in w for w in res.warnings)
    assert wrong.observed.confidence < 0.5


def test_names_errors():
    assert parse_names("a, b", 3) == ["a", "b", ""]
    with pytest.raises(IpackError, match="3 names for 2 numbered items"):
        parse_names("a, b, c", 2)
    with pytest.raises(IpackError, match="an empty name"):
        parse_names("a,,b", 3)
    assert size_conflict((0.07, 0.066, 0.1), (0.066, 0.066, 0.101), "soup can") is None
    assert size_conflict((0.1, 0.101, 0.066), (0.066, 0.066, 0.101), "soup can") is None  # on its side


def test_label_names_a_perceived_scene_and_flags_contradictions(tmp_path):
    """``ipack label SCENE``: the numbers are asked for in label order (Enter keeps, '-' drops)."""
    from typer.testing import CliRunner

    from ipack.cli.app import app
    from ipack.model import load_scene, save_json
    from ipack.perception.naming import label_order, name_scene
    from tests.conftest import run_cli

    cam = look_down_camera()
    rgb, depth, _ = render(cam, SOLIDS)
    res = perceive(rgb, depth, cam)
    num = _numbers(res)
    path = tmp_path / "scene.json"
    save_json(res.scene, path)
    answers = [""] * 3
    answers[num[1] - 1], answers[num[2] - 1] = "soup can", "-"
    out = CliRunner().invoke(app, ["label", str(path)], input="\n".join(answers) + "\n")
    assert out.exit_code == 0, out.output
    named = sorted(load_scene(path).items, key=label_order)
    assert len(named) == 2 and [it.observed.label_number for it in named] == sorted([num[0], num[1]])
    soup = next(it for it in named if it.name == "soup can")
    assert soup.observed.sources["mass_used"] == "kb" and "size_conflict" not in soup.observed.sources
    kept = next(it for it in named if it.observed.label_number == num[0])
    assert kept.name == "" and kept.mass == res.scene.items[num[0] - 1].mass  # Enter keeps it as it was
    # a box called a soup can is flagged, and '-' on every item is an error
    wrong, warnings = name_scene(res.scene, ["", "", ""][: num[2] - 1] + ["soup can"])
    flagged = next(it for it in wrong.items if it.observed.label_number == num[2])
    assert "contradicts a typical 'soup can'" in flagged.observed.sources["size_conflict"]
    assert flagged.observed.confidence < res.scene.items[num[2] - 1].observed.confidence
    assert any("contradicts" in w for w in warnings)
    with pytest.raises(IpackError, match="every item is marked"):
        name_scene(res.scene, "-, -, -")
    bad = run_cli("label", str(path), "--names", "a, b, c, d")
    assert bad.returncode == 2 and "4 names for 2 numbered items" in bad.stderr + bad.stdout
