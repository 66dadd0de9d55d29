"""The HTML viewer, opened in real headless Chromium."""

from __future__ import annotations

import re
from pathlib import Path

from ipack.semantics import apply_generator
from ipack.solve import plan
from ipack.viz.viewer import VIEW_DIV, instructions, write_steps, write_view
from tests.support.browser import browser_page

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"


def test_viewer_renders_every_item_without_console_errors(demo, tmp_path):
    scene, _ = apply_generator(demo, "knowledge")
    p = plan(scene)
    html = write_view(p, tmp_path / "view.html", scene)
    text = html.read_text()
    assert re.search(r"<script[^>]*\bsrc=", text) is None and len(text) > 1_000_000
    with browser_page() as (page, problems):
        fetched: list[str] = []  # the page must need no network: record and block any fetch
        page.route("http*://**", lambda route: (fetched.append(route.request.url), route.abort()))
        page.goto(html.as_uri())
        page.wait_for_selector(f"#{VIEW_DIV} .main-svg")
        names = page.evaluate(
            f"document.getElementById('{VIEW_DIV}').data"
            ".filter(t => t.type === 'mesh3d').map(t => t.meta.item_id)"
        )
        assert sorted(names) == sorted(it.id for it in scene.items)
        legend = page.evaluate(f"document.querySelector('#{VIEW_DIV} .legend').textContent")
        for it in scene.items:
            assert it.label in legend
        assert page.locator(f"#{VIEW_DIV} .slider-container").count() == 1
        # the slider sits below the 3D scene (it used to cover its bottom and the y label)
        scene_box = page.locator(f"#{VIEW_DIV} #scene").bounding_box()
        slider_box = page.locator(f"#{VIEW_DIV} .slider-container").bounding_box()
        assert slider_box["y"] >= scene_box["y"] + scene_box["height"] - 1
        titles = page.evaluate(f"document.getElementById('{VIEW_DIV}').layout.scene.yaxis.title.text")
        assert titles == "y [mm]"
        # step back to 3 items with the slider's own restyle: only 3 meshes stay visible
        page.evaluate(f"""(() => {{ const d = document.getElementById('{VIEW_DIV}');
            return Plotly.restyle(d, d.layout.sliders[0].steps[3].args[0]); }})()""")
        shown = page.evaluate(
            f"document.getElementById('{VIEW_DIV}').data"
            ".filter(t => t.type === 'mesh3d' && t.visible === true).length"
        )
        assert shown == 3
        page.evaluate(f"""(() => {{ const d = document.getElementById('{VIEW_DIV}');
            return Plotly.restyle(d, d.layout.sliders[0].steps.at(-1).args[0]); }})()""")
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "viewer.png"))
        assert problems == [] and fetched == []
    assert (ARTIFACTS / "viewer.png").stat().st_size > 10_000


def test_hover_names_constraints_and_reasons(demo):
    from ipack.viz.viewer import plan_figure

    scene, _ = apply_generator(demo, "knowledge")
    p = plan(scene)
    fig = plan_figure(p, scene)
    eggs = next(t for t in fig.data if t.type == "mesh3d" and t.meta["item_id"] == "eggs")
    assert "constraints:" in eggs.hovertext and "must not rest on" in eggs.hovertext
    assert "mass:" in eggs.hovertext


def test_steps_and_instructions(demo, tmp_path):
    p = plan(demo)
    lines = instructions(p, demo)
    assert len(lines) == len(demo.items) and lines[0].startswith("1. ") and "on the floor" in lines[0]
    files = write_steps(p, demo, tmp_path / "steps")
    assert len(files) == len(demo.items) + 1 and all(f.stat().st_size > 0 for f in files)
    assert (tmp_path / "steps" / "steps.md").read_text().count("![step") == len(demo.items)
