"""bench solvers: one search per (scene, method), pairs with the paper's MILP, ratios."""

import pytest

from ipack.bench.solvers import _pairs, _ratios, _summary, run_one
from tests.conftest import cubes

pytest.importorskip("pyscipopt")


def test_pairs_match_constraints():
    methods = ["ipack", "paper-milp", "vanilla", "paper-milp:none", "greedy"]
    assert _pairs(methods) == [
        ("ipack", "paper-milp"),
        ("vanilla", "paper-milp:none"),
        ("greedy", "paper-milp"),
    ]


def test_one_scene_against_the_paper_milp():
    sc = cubes(3, 0.1, (0.5, 0.5, 0.5)).model_copy(update={"name": "three"})
    rows = [run_one(sc, m, "paper", "paper", 10) for m in ("vanilla", "paper-milp:none")]
    assert all(r.status == "ok" and r.validated for r in rows)
    assert sum(rows[0].decided.values()) == rows[0].calls
    assert set(rows[1].decided) <= {"check", "largest-item"}
    rep = _ratios(rows, ("vanilla", "paper-milp:none"))
    assert [r.scene for r in rep.scenes] == ["three"]
    r = rep.scenes[0]
    assert r.time_ratio == pytest.approx(rows[1].time_s / rows[0].time_s)
    assert rows[0].density is not None and rows[1].density is not None
    assert r.not_worse == (rows[0].density >= rows[1].density - 1e-9)
    s = _summary(rows[:1])
    assert s.validated == 1 and s.median_time_s == rows[0].time_s
