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
