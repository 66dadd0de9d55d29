"""``ipack.plan`` / ``ipack.minbox``: one entry point for Python, the command line and REST."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import httpx
import pytest

import ipack
from ipack import Container, IpackError, Item, NoStackOn, Scene
from ipack.model import save_json
from ipack.model.io import demo_scene
from ipack.service import ServiceConfig
from ipack.service.testing import running_server
from tests.conftest import run_cli

#: one worker, a deterministic work budget: the same search wherever the scene is planned
SCENE = demo_scene().with_settings(time_limit=20, threads=1, deterministic=True)


def _layout(plan: dict[str, Any]) -> tuple[object, ...]:
    """What a plan decides (no timings): status, box, every placement, the constraints used."""
    return (
        plan["status"],
        plan["container_id"],
        sorted((p["item_id"], p["position"], p["orientation"], p["order"]) for p in plan["placements"]),
        plan["constraints"],
        plan["derivation"]["generator"],
        plan["derivation"]["generated"],
    )


def test_same_scene_same_plan_from_python_cli_and_rest(tmp_path: Path) -> None:
    py = ipack.plan(SCENE)  # the defaults of all three: the offline knowledge base
    assert py.status.has_solution and py.validated
    assert py.derivation is not None and py.derivation.generator == "knowledge"
    assert len(py.derivation.generated) > 0 and py.derivation.generated.prefer_below

    save_json(SCENE, tmp_path / "scene.json")
    r = run_cli("plan", str(tmp_path / "scene.json"), "--json")
    assert r.returncode == 0, r.stderr
    cli = json.loads(r.stdout)

    with running_server(ServiceConfig(workers=1)) as url:
        resp = httpx.post(f"{url}/v1/plan", json=SCENE.model_dump(mode="json"), timeout=120)
    assert resp.status_code == 200, resp.text
    rest = resp.json()

    want = _layout(py.model_dump(mode="json"))
    assert _layout(cli) == want
    assert _layout(rest) == want


def test_constraints_none_plans_the_scene_as_given() -> None:
    own = NoStackOn(bottom="a", top="b")
    scene = Scene(
        items=[
            Item(id="a", name="eggs", dims=(0.1, 0.1, 0.1)),
            Item(id="b", name="milk", dims=(0.1, 0.1, 0.1)),
        ],
        containers=[Container(id="box", dims=(0.3, 0.3, 0.3))],
        constraints=ipack.Constraints(no_stack_on=(own,)),
    ).with_settings(time_limit=5, threads=1)
    bare = ipack.plan(scene, None)
    assert bare.constraints.no_stack_on == (own,) and not bare.constraints.prefer_below
    assert bare.derivation is not None and bare.derivation.generator == "none"
    full = ipack.plan(scene)  # knowledge keeps the scene's own constraint and adds its own
    assert own in full.constraints.no_stack_on
    assert full.derivation is not None and full.derivation.generated.no_stack_on
    assert set(full.constraints.no_stack_on) == {own, *full.derivation.generated.no_stack_on}


def test_minbox_records_its_derivation() -> None:
    scene = SCENE.model_copy(update={"items": SCENE.items[:4]})
    res = ipack.minbox(scene, shape="cube", protocol="paper")
    assert res.plan is not None and res.plan.validated
    assert res.derivation is not None and res.derivation.generator == "knowledge"
    assert res.plan.derivation == res.derivation
    assert set(res.derivation.generated.all()) <= set(res.plan.constraints.all())


def test_unknown_generator_is_one_clear_error() -> None:
    with pytest.raises(IpackError, match="unknown constraint generator 'bogus'"):
        ipack.plan(SCENE, "bogus")
