"""The command line as a user runs it (subprocesses, real files)."""

import json

import pytest

from ipack import load_plan, load_scene, validate
from tests.conftest import run_cli


def test_demo_offline_writes_plan_and_png(tmp_path):
    r = run_cli("demo", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    assert "optimal" in r.stdout and "eggs" in r.stdout
    plan = load_plan(tmp_path / "PLAN.json")
    assert plan.validated and len(plan.placements) == 9
    png = (tmp_path / "PLAN.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_plan_validate_roundtrip(tmp_path, demo):
    scene = tmp_path / "scene.json"
    scene.write_text(demo.model_dump_json())
    out = tmp_path / "plan.json"
    r = run_cli("plan", str(scene), "-o", str(out), "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["status"] in ("optimal", "feasible") and data["validated"]
    assert validate(load_scene(scene), load_plan(out)).ok
    r = run_cli("validate", str(scene), str(out))
    assert r.returncode == 0 and "valid" in r.stdout


def test_validate_rejects_tampered_plan(tmp_path, demo):
    scene = tmp_path / "scene.json"
    scene.write_text(demo.model_dump_json())
    out = tmp_path / "plan.json"
    assert run_cli("plan", str(scene), "-o", str(out)).returncode == 0
    data = json.loads(out.read_text())
    data["placements"][1]["position"] = data["placements"][0]["position"]
    data["placements"][1]["center"] = [
        a + b / 2 for a, b in zip(data["placements"][1]["position"], data["placements"][1]["dims"])
    ]
    out.write_text(json.dumps(data))
    r = run_cli("validate", str(scene), str(out), "--json")
    assert r.returncode == 1
    kinds = {v["kind"] for v in json.loads(r.stdout)["violations"]}
    assert "overlap" in kinds


def test_minbox_json(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text(
        "items:\n"
        + "".join(f"  - {{id: c{i}, dims: [0.1, 0.1, 0.1]}}\n" for i in range(4))
        + "containers:\n  - {id: c, dims: [1, 1, 1]}\n"
    )
    out = tmp_path / "p.json"
    r = run_cli("minbox", str(scene), "--shape", "cube", "--json", "-o", str(out))
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["dims"][0] == pytest.approx(0.2, abs=0.0021)
    assert len(data["calls"]) >= 2 and load_plan(out).validated  # boxes checked (bounds, heuristics, solves)


def test_unknown_shape_or_protocol_is_one_clear_error(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text(
        "items:\n  - {id: a, dims: [0.1, 0.1, 0.1]}\ncontainers:\n  - {id: c, dims: [1, 1, 1]}\n"
    )
    for args, msg in (
        (("minbox", str(scene), "--shape", "blob"), "unknown box shape 'blob'"),
        (
            ("bench", "scale", "--sizes", "6", "--trials", "1", "--shape", "blob"),
            "unknown box shape 'blob'; choose paper, cube, proportional, free",
        ),
        (
            ("bench", "paper", "--trials", "1", "--protocol", "fast"),
            "unknown protocol 'fast'; choose paper, ipack",
        ),
    ):
        r = run_cli(*args, "--out", str(tmp_path / "o")) if args[0] == "bench" else run_cli(*args)
        assert r.returncode == 2 and msg in r.stderr and "Traceback" not in r.stderr


def test_bench_semantics_bound_needs_the_participants_split():
    for args, msg in (
        (("--bound", "0.3"), "--bound needs --split participants"),
        (("--split", "classes", "--n", "1", "--bound", "0.3"), "needs --split participants"),
    ):
        r = run_cli("bench", "semantics", *args)
        assert r.returncode == 2 and msg in r.stderr and "Traceback" not in r.stderr


def test_bench_semantics_explain_says_why_knowledge_needs_a_larger_box():
    r = run_cli("bench", "semantics", "--explain")
    assert r.returncode == 2 and "--explain needs --split" in r.stderr and "Traceback" not in r.stderr
    args = ("--split", "participants", "--folds", "2", "--n", "1", "--time-limit", "1", "--deterministic")
    r = run_cli("bench", "semantics", *args, "--explain", "--json")
    assert r.returncode == 0, r.stderr
    rep = json.loads(r.stdout)
    dens = {(t["fold"], t["scene"], t["method"]): t["density"] for t in rep["trials"]}
    larger = [k for k in dens if k[2] == "both" and dens[k] < dens[(k[0], k[1], "vanilla")] - 1e-9]
    assert rep["explained"]["larger_box_scenes"] == len(larger)
    assert all(0 < v <= len(larger) for v in rep["explained"]["box_cost"].values())


def test_schema_is_json_schema():
    r = run_cli("schema")
    assert r.returncode == 0
    assert "items" in json.loads(r.stdout)["properties"]
    assert "placements" in json.loads(run_cli("schema", "plan").stdout)["properties"]


BAD = {
    "neg.yaml": (
        "items:\n  - {id: eggs, dims: [0.1, -0.1, 0.1]}\ncontainers:\n  - {id: c, dims: [1, 1, 1]}\n",
        "item 'eggs' field 'dims'",
    ),
    "nan.json": (
        '{"items": [{"id": "a", "dims": [NaN, 0.1, 0.1]}], "containers": [{"id": "c", "dims": [1, 1, 1]}]}',
        "items[0].dims[0]: nan is not a finite number",
    ),
    "dup.yaml": (
        "items:\n  - {id: a, dims: [0.1, 0.1, 0.1]}\n  - {id: a, dims: [0.1, 0.1, 0.1]}\n"
        "containers:\n  - {id: c, dims: [1, 1, 1]}\n",
        "duplicate item id 'a'",
    ),
    "ref.yaml": (
        "items:\n  - {id: a, dims: [0.1, 0.1, 0.1]}\ncontainers:\n"
        "  - {id: c, dims: [1, 1, 1]}\nconstraints:\n  no_stack_on:\n"
        "    - {bottom: a, top: ghost}\n",
        "unknown item id 'ghost'",
    ),
    "fit.yaml": (
        "items:\n  - {id: pole, dims: [2, 0.1, 0.1]}\ncontainers:\n  - {id: c, dims: [1, 1, 1]}\n",
        "item 'pole' with dims [2.0, 0.1, 0.1]",
    ),
    "syntax.json": ('{"items": [\n  {"id": "a",\n}', "syntax.json:3"),
    "syntax.yaml": ("items: [\n  {id: a\ncontainers: x\n", "syntax.yaml:"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_is_one_line_exit_2(tmp_path, name):
    text, expect = BAD[name]
    p = tmp_path / name
    p.write_text(text)
    r = run_cli("plan", str(p))
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and "Traceback" not in r.stdout
    assert expect in " ".join(r.stderr.split()), r.stderr
    assert len(r.stderr.strip().splitlines()) <= 3


def test_infeasible_scene_lists_conflict(tmp_path):
    p = tmp_path / "cycle.yaml"
    p.write_text(
        "items:\n"
        + "".join(f"  - {{id: {k}, dims: [0.15, 0.15, 0.05], upright: true}}\n" for k in "abc")
        + "containers:\n  - {id: box, dims: [0.2, 0.2, 0.2]}\n"
        + "constraints:\n  no_stack_on:\n    - {bottom: a, top: b}\n    - {bottom: b, top: c}\n"
        + "    - {bottom: c, top: a}\n"
    )
    r = run_cli("plan", str(p), "--json")
    assert r.returncode == 1
    data = json.loads(r.stdout)
    assert data["status"] == "infeasible" and len(data["conflict"]) == 3


def test_unknown_solver_exit_2(tmp_path, demo):
    p = tmp_path / "s.json"
    p.write_text(demo.model_dump_json())
    r = run_cli("plan", str(p), "--solver", "nope")
    assert r.returncode == 2 and "unknown solver 'nope'" in r.stderr


def test_constraints_command_explains(tmp_path, demo):
    p = tmp_path / "s.json"
    p.write_text(demo.model_dump_json())
    r = run_cli("constraints", str(p))
    assert r.returncode == 0
    assert "egg_carton" in r.stdout and "heavy_on_fragile" in r.stdout
    data = json.loads(run_cli("constraints", str(p), "--json").stdout)
    assert data["constraints"]["no_stack_on"] and data["matches"]["eggs"]["class_id"] == "egg_carton"


def test_demo_derives_constraints_with_reasons(tmp_path):
    r = run_cli("demo", "--out", str(tmp_path))
    assert r.returncode == 0
    assert "knowledge base" in r.stdout and "[knowledge]" in r.stdout
    plan = load_plan(tmp_path / "PLAN.json")
    assert len(plan.constraints) > 10
    assert all(c.source == "knowledge" and c.reason for c in plan.constraints.all())


def test_score_command(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text(
        "items:\n"
        "  - {id: can, name: tomato soup can, category: 005_tomato_soup_can, dims: [0.1, 0.1, 0.1]}\n"
        "  - {id: bread, name: bread, category: 101_bread, dims: [0.1, 0.1, 0.05]}\n"
        "containers:\n  - {id: box, dims: [0.1, 0.1, 0.16]}\n"
    )
    plan = tmp_path / "p.json"
    assert run_cli("plan", str(scene), "-c", "none", "-o", str(plan)).returncode == 0
    r = run_cli("score", str(scene), str(plan), "--json")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert data["N_o"] == 1 and data["C"] in (0, 1)
    # the written rules keep the can off the bread, so C is 0 (the default 'knowledge' adds the
    # learned model's 'bread not on the can' too, and then this box is too small to hold both)
    assert run_cli("plan", str(scene), "-c", "knowledge:rules", "-o", str(plan)).returncode == 0
    assert json.loads(run_cli("score", str(scene), str(plan), "--json").stdout)["C"] == 0


def test_exit_codes_follow_the_error_hierarchy():
    from ipack.cli.app import exit_code
    from ipack.errors import InfeasibleError, PlanInvalidError, SceneError, SimulationError, SolverError

    assert [exit_code(e("x")) for e in (SceneError, SolverError)] == [2, 2]  # the input's fault
    assert [exit_code(e("x")) for e in (InfeasibleError, SimulationError, PlanInvalidError)] == [1, 1, 1]


def test_bench_perception_seeds_per_item_agrees_with_its_rows():
    for args, msg in (
        (("--seeds", "7"), "apply to --realistic only"),
        (("--realistic", "--per-item"), "--per-item needs --seeds"),
        (("--realistic", "--seeds", "7,x"), "is not a comma-separated list of integers"),
    ):
        r = run_cli("bench", "perception", *args)
        assert r.returncode == 2 and msg in r.stderr and "Traceback" not in r.stderr
    r = run_cli(
        "bench", "perception", "--realistic", "--seeds", "7,8", "--frames", "1", "--per-item", "--json"
    )
    assert r.returncode == 0, r.stderr
    rep = json.loads(r.stdout)
    assert [row["row"] for row in rep["rows"]] == ["seed 7", "seed 8", "all seeds"]
    assert [f["frame_seed"] for f in rep["frames_detail"]] == [7000, 8000]
    for row, frame in zip(rep["rows"], rep["frames_detail"]):
        kinds = [o["outcome"] for o in frame["outcomes"]]
        found = [o for o in frame["outcomes"] if o["outcome"] == "found"]
        assert row["items"] == frame["required"] == len(found) + kinds.count("missed") > 0
        assert row["recall"] == pytest.approx(len(found) / row["items"])
        assert kinds.count("phantom") == frame["phantoms"]
        # every found item's error is its largest dims error, and they are the row's errors
        for o in found:
            err = max(abs(a - b) for a, b in zip(o["measured_dims_m"], o["true_dims_m"]))
            assert o["error_m"] == pytest.approx(err) and o["mask_iou"] >= 0.5
        assert sorted(o["error_m"] for o in found) == pytest.approx(sorted(frame["errors"]))
    both = rep["rows"][2]
    assert both["frames"] == 2 and both["items"] == rep["rows"][0]["items"] + rep["rows"][1]["items"]
