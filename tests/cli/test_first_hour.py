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
