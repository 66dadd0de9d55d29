"""``ipack bench stability`` on one seeded scene (real solver, real PyBullet)."""

import json

import pytest

from tests.conftest import run_cli

pytest.importorskip("pybullet")


def test_stability_rows_and_table():
    from ipack.bench.stability import run_stability, stability_table

    trials, rows = run_stability(
        n=1, seed=0, methods=["greedy", "ipack"], time_limit=2, min_support=0.7, deterministic=True
    )
    assert [r.method for r in rows] == ["greedy", "ipack"]
    assert all(t.status == "ok" and t.items == 9 for t in trials), [t.error for t in trials]
    assert all(r.plans == 1 and r.items == 9 for r in rows)
    assert rows[1].plans_moving == 0, [t.movers for t in trials]  # ipack's plan stands
    table = stability_table(rows, trials, "1 scene")
    assert rows[1].density == trials[1].density and 0 < (rows[1].density or 0) < 1
    assert f"| ipack | 1 | 0 (0%) | 0/9 (0.0%) | {rows[1].density:.3f} | 0 | 0 |" in table


def test_cli_bench_stability_json():
    r = run_cli(
        "bench",
        "stability",
        "--n",
        "1",
        "--methods",
        "greedy",
        "--time-limit",
        "1",
        "--min-support",
        "0.8",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["rows"][0]["method"] == "greedy" and out["rows"][0]["plans"] == 1


def test_planned_shapes_proxies():
    from ipack.bench.instances import PLAN_SHAPES, grocery_scenes, planned_shapes
    from ipack.model.item import Shape

    sc = grocery_scenes(2, 0, False)[0]
    shapes = [it.resolved_shape for it in sc.items]
    assert Shape.SPHERE in shapes and planned_shapes(sc, "real") == sc
    no_roll = planned_shapes(sc, "no-roll")
    for a, b in zip(sc.items, no_roll.items):
        assert b.resolved_shape is (Shape.IRREGULAR if a.resolved_shape is Shape.SPHERE else a.resolved_shape)
        assert b.resolved_stack_base == a.resolved_stack_base
    box = planned_shapes(sc, "box")
    assert all(b.resolved_shape is Shape.BOX for b in box.items)
    assert [b.resolved_stack_base for b in box.items] == [a.resolved_stack_base for a in sc.items]
    assert all(b.resolved_stack_base for b in planned_shapes(sc, "box-base").items)
    assert set(PLAN_SHAPES) == {"real", "no-roll", "box", "box-base"}


def test_cli_bench_stability_refuses_bad_options():
    r = run_cli("bench", "stability", "--n", "1", "--plan-shapes", "cubes")
    assert r.returncode != 0 and "unknown plan shapes 'cubes'" in r.stderr + r.stdout
    r = run_cli("bench", "stability", "--n", "1", "--min-support", "0")
    assert r.returncode != 0 and "not in (0, 1]" in r.stderr + r.stdout


def test_jolt_rolls_a_loose_ball_not_a_box():
    """A 0.2 g jolt rolls a ball with room to roll; a box on the floor holds (friction 0.25)."""
    from ipack.bench.stability import jolt_movers
    from ipack.model import Container, Item, Scene
    from ipack.model.item import Shape
    from ipack.solve import plan as solve_plan

    sc = Scene(
        items=(
            Item(id="ball", dims=(0.07, 0.07, 0.07), mass=0.1, shape=Shape.SPHERE),
            Item(id="crate", dims=(0.1, 0.1, 0.1), mass=0.5, shape=Shape.BOX),
        ),
        containers=(Container(id="tray", dims=(0.4, 0.4, 0.15)),),
    )
    plan = solve_plan(sc.with_settings(time_limit=5, threads=1), "greedy", explain=False)
    assert plan.status.has_solution
    movers = jolt_movers(sc, plan)
    assert any(m.startswith("item 'ball'") for m in movers), movers
    assert not any("crate" in m for m in movers), movers
