"""A new user's first hour (issue 19): what the README promises works as written."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]

BROWSER_TEST = """
from tests.support.browser import browser_page

def test_needs_a_browser():
    with browser_page() as (page, problems):
        page.goto("about:blank")
"""


def _run_browser_test(tmp_path: Path, ci: str | None) -> subprocess.CompletedProcess:
    test = tmp_path / "test_browser_needed.py"
    test.write_text(BROWSER_TEST)
    env = {k: v for k, v in os.environ.items() if k != "CI"}
    env["PATH"] = str(Path(sys.executable).parent)  # no chromium on this PATH
    env["PYTHONPATH"] = str(ROOT)
    if ci is not None:
        env["CI"] = ci
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider", str(test)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=env,
        timeout=300,
    )


def test_browser_tests_skip_with_a_reason_without_chromium(tmp_path):
    r = _run_browser_test(tmp_path, ci=None)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "1 skipped" in r.stdout and "chromium is not installed" in r.stdout
    assert "apt-get install chromium" in r.stdout


@pytest.mark.parametrize("ci", ["true", "1"])
def test_browser_tests_fail_loudly_under_ci_without_chromium(tmp_path, ci):
    r = _run_browser_test(tmp_path, ci=ci)
    assert r.returncode == 1, r.stdout + r.stderr
    assert "1 failed" in r.stdout and "CI=true but Debian's chromium is not installed" in r.stdout


MINI = (
    "items:\n"
    "  - {id: a, name: can of tomato soup, dims: [0.066, 0.066, 0.101], mass: 0.35}\n"
    "  - {id: b, name: can of baked beans, dims: [0.074, 0.074, 0.110], mass: 0.45}\n"
    "  - {id: c, name: sliced bread loaf, dims: [0.26, 0.12, 0.12], mass: 0.5}\n"
    "containers:\n  - {id: big, dims: [0.6, 0.5, 0.4]}\n"
)


def test_a_minbox_plan_carries_its_box_and_validates(tmp_path):
    from ipack import load_plan, load_scene, minbox, validate
    from ipack.model import save_json

    scene_path = tmp_path / "scene.yaml"
    scene_path.write_text(MINI)
    scene = load_scene(scene_path)
    res = minbox(scene, shape="cube", time_limit=5)
    assert res.plan is not None and res.plan.container is not None
    assert res.plan.container.dims == res.plan.container_dims == res.dims
    save_json(res.plan, tmp_path / "minbox_plan.json")
    loaded = load_plan(tmp_path / "minbox_plan.json")
    assert validate(scene, loaded).ok
    r = run_cli("validate", str(scene_path), str(tmp_path / "minbox_plan.json"))
    assert r.returncode == 0 and "valid" in r.stdout, r.stdout + r.stderr
    # a box the plan shrinks by hand is checked, not trusted
    small = loaded.container.model_copy(update={"dims": (0.1, 0.1, 0.1)})
    bad = loaded.model_copy(update={"container": small, "container_dims": (0.1, 0.1, 0.1)})
    rep = validate(scene, bad)
    assert not rep.ok and any(v.kind == "containment" for v in rep.violations)
    # a plan naming a box it does not carry is still rejected
    assert not validate(scene, loaded.model_copy(update={"container": None})).ok


def test_minbox_is_never_worse_than_the_scenes_own_candidates():
    from ipack import Container, Item, Scene, validate
    from ipack.solve.minbox import FAMILIES, minbox

    rods = [Item(id=f"rod{i}", dims=(0.5, 0.05, 0.05), mass=0.2) for i in range(2)]
    scene = Scene(items=rods, containers=[Container(id="sleeve", dims=(0.51, 0.11, 0.06))])
    cube = minbox(scene, shape="cube", time_limit=5, candidates=False)
    assert cube.dims is not None and cube.dims[0] >= 0.5  # a cube of at least 0.5 m
    res = minbox(scene, shape="cube", time_limit=5)
    assert res.dims == (0.51, 0.11, 0.06) and res.plan is not None and validate(scene, res.plan).ok
    assert "candidate 'sleeve'" in res.message and FAMILIES[res.shape] in res.message
    assert res.plan.container is None  # a scene container: validated against the scene's own


def test_version_and_help_without_type_tags():
    from importlib.metadata import version

    r = run_cli("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"ipack {version('ipack')}"
    for cmd in ([], ["plan"], ["minbox"], ["score"], ["demo"], ["view"], ["export"], ["prefs", "classes"]):
        r = run_cli(*cmd, "--help")
        assert r.returncode == 0, r.stderr
        for tag in ("<bool>", "<str>", "<float>", "<int>", "<path>"):
            assert tag not in r.stdout, (cmd, tag)
    assert "--version" in run_cli("--help").stdout


def test_errors_under_json_are_json(tmp_path):
    import json

    r = run_cli("plan", str(tmp_path / "missing.yaml"), "--json")
    assert r.returncode == 2 and json.loads(r.stdout) == {
        "error": f"{tmp_path / 'missing.yaml'}: file not found",
        "exit_code": 2,
    }
    r = run_cli("plan", "--no-such-option", "--json")
    assert r.returncode == 2 and "--no-such-option" in json.loads(r.stdout)["error"]
    r = run_cli("plan", str(tmp_path / "missing.yaml"))  # without --json: one line on stderr
    assert (
        r.returncode == 2
        and r.stdout == ""
        and r.stderr.strip() == f"error: {tmp_path / 'missing.yaml'}: file not found"
    )


def test_demo_writes_its_scene_and_names_its_path(tmp_path):
    from ipack import load_scene
    from ipack.model.io import demo_scene

    r = run_cli("demo", "--write-scene", str(tmp_path / "scene.yaml"))
    assert r.returncode == 0 and "wrote the demo scene" in r.stdout
    assert load_scene(tmp_path / "scene.yaml") == demo_scene()
    r = run_cli("demo", "--out", str(tmp_path / "out"))
    assert r.returncode == 0 and "demo_scene.yaml (start from a copy: ipack demo --write-scene" in r.stdout


def test_score_maps_items_through_the_knowledge_base_and_prints_four_digits(tmp_path):
    from ipack import Container, Item, Scene
    from ipack.model import save_json
    from tests.verify.test_validator import make_plan

    box = Container(id="box", dims=(0.4, 0.3, 0.4))
    scene = Scene(
        items=[
            Item(id="coffee", name="can of coffee", dims=(0.102, 0.102, 0.139), mass=0.41),
            Item(id="mustard", name="mustard bottle", dims=(0.095, 0.058, 0.19), mass=0.6),
            Item(id="thing", name="qwxz blorf", dims=(0.1, 0.1, 0.1), mass=0.2),
        ],
        containers=[box],
    )
    plan = make_plan(
        scene,
        [("coffee", (0, 0, 0), 0), ("mustard", (0, 0, 0.139), 0), ("thing", (0.2, 0, 0), 0)],
        box=box,
    )
    save_json(scene, tmp_path / "scene.json")
    save_json(plan, tmp_path / "plan.json")
    # a stack on the unknown item: reported as unscored, not an error
    r = run_cli("score", str(tmp_path / "scene.json"), str(tmp_path / "plan.json"))
    assert r.returncode == 0, r.stderr
    assert "coffee -> 002_master_chef_can (same knowledge-base class coffee_can)" in r.stdout
    assert "thing -> no preference class" in r.stdout
    assert "'mustard' above 'coffee': P = 0.3974 < 0.4" in r.stdout  # BoxED: 0.3974, not "0.40 < 0.4"
    r = run_cli("prefs", "classes")
    assert r.returncode == 0 and "24 classes" in r.stdout and "005_tomato_soup_can" in r.stdout


def test_the_demo_is_scored_without_a_class_mapping(tmp_path):
    import json

    assert run_cli("demo", "--out", str(tmp_path), "--write-scene", str(tmp_path / "s.yaml")).returncode == 0
    assert run_cli("demo", "--out", str(tmp_path)).returncode == 0
    r = run_cli("score", str(tmp_path / "s.yaml"), str(tmp_path / "PLAN.json"), "--json")
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert set(out["classes"]) == {
        "eggs",
        "bread",
        "bananas",
        "strawberries",
        "soup",
        "beans",
        "water",
        "milk",
        "spinach",
    }
    assert all(c["pref_class"] for c in out["classes"].values())


def test_unit_mistakes_and_made_up_masses_are_named(tmp_path):
    (tmp_path / "mm.yaml").write_text(
        "items:\n  - {id: eggs, name: 6 eggs in a carton, dims: [155, 105, 70], mass: 0.4}\n"
        "containers:\n  - {id: box, dims: [420, 320, 220]}\n"
    )
    r = run_cli("constraints", str(tmp_path / "mm.yaml"))
    assert r.returncode == 0, r.stderr
    assert "item 'eggs': dims [155.0, 105.0, 70.0] m lie outside 1 mm - 5 m" in r.stderr
    assert "container 'box'" in r.stderr and "written in millimetres?" in r.stderr
    scene = tmp_path / "mini.yaml"
    scene.write_text(MINI)
    assert run_cli("plan", str(scene), "-o", str(tmp_path / "p.json")).returncode == 0
    r = run_cli("export", str(tmp_path / "p.json"), "-f", "pybullet", "-o", str(tmp_path / "pb.json"))
    assert r.returncode == 0 and "every item 0.2 kg" in r.stderr
    r = run_cli(
        "export", str(tmp_path / "p.json"), str(scene), "-f", "pybullet", "-o", str(tmp_path / "pb.json")
    )
    assert r.returncode == 0 and "0.2 kg" not in r.stderr


def test_minbox_table_names_the_family_and_units(tmp_path):
    scene = tmp_path / "mini.yaml"
    scene.write_text(MINI)
    r = run_cli("minbox", str(scene), "--shape", "cube", "-t", "5")
    assert r.returncode == 0, r.stderr
    assert "cube family (a, a, a)" in r.stdout and "largest infeasible" in r.stdout
    assert " mm (" in r.stdout and " L)" in r.stdout and r.stdout.count(" s ") >= 2
    r = run_cli("minbox", str(scene), "--shape", "free", "-t", "5", "-o", str(tmp_path / "m.json"))
    assert r.returncode == 0, r.stderr
    assert "free shape" in r.stdout and "largest infeasible" not in r.stdout
    assert run_cli("validate", str(scene), str(tmp_path / "m.json")).returncode == 0
