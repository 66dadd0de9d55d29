"""Deterministic mode: CP-SAT solves stop on their work budget, never on the clock.

The solves here end on their limit without a proof (status ``feasible``), the case in which a
clock would decide the outcome; they must give the same layout in-process and in a fresh
process whatever the machine's load, and a solve the wall clock stopped is an error.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from ipack import Container
from ipack.bench.instances import paper_scenes, random_scenes
from ipack.errors import SolverError
from ipack.model import Status
from ipack.semantics import apply_generator
from ipack.solve import cpsat
from ipack.solve.minbox import minbox
from ipack.solve.problem import build_problem

pytest.importorskip("ortools")

_MIN_VOLUME = """
from ipack import Container
from ipack.bench.instances import paper_scenes
from ipack.semantics import apply_generator
from ipack.solve.cpsat import CpSatBackend
from ipack.solve.problem import build_problem
sc, _ = apply_generator(
    paper_scenes(1, 0)[0].with_settings(time_limit=0.1, threads=1, deterministic=True), "knowledge"
)
prob = build_problem(sc.with_containers([Container(id="caps", dims=(0.3, 0.3, 0.3))]))
status, sol, sides = CpSatBackend().min_volume(prob, prob.boxes[0], 0.1)
print("RESULT", status.value, sides, sorted(sol.layout.items()))
"""


def _run_min_volume_here() -> str:
    ns: dict[str, object] = {}
    out: list[str] = []
    ns["print"] = lambda *a: out.append(" ".join(str(v) for v in a))
    exec(_MIN_VOLUME, ns)
    return out[-1]


def test_a_solve_ended_by_its_work_budget_is_identical_in_and_across_processes():
    first, second = _run_min_volume_here(), _run_min_volume_here()
    assert first.startswith("RESULT feasible")  # the budget ended it, not a proof
    assert first == second
    run = subprocess.run([sys.executable, "-c", _MIN_VOLUME], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    assert next(line for line in run.stdout.splitlines() if line.startswith("RESULT")) == first


def test_a_deterministic_solve_stopped_by_the_clock_is_an_error(monkeypatch: pytest.MonkeyPatch):
    # a safety net of 1 ms: the clock stops the solve long before its 0.1 s of work
    monkeypatch.setattr(cpsat, "deterministic_safety_net", lambda seconds: 0.001)
    sc, _ = apply_generator(
        paper_scenes(1, 0)[0].with_settings(time_limit=0.1, threads=1, deterministic=True), "knowledge"
    )
    prob = build_problem(sc.with_containers([Container(id="caps", dims=(0.3, 0.3, 0.3))]))
    with pytest.raises(SolverError, match="wall-clock safety net"):
        cpsat.CpSatBackend().min_volume(prob, prob.boxes[0], 0.1)


def test_the_safety_net_is_far_beyond_the_work_budget():
    # a min-volume solve took 56x its deterministic time in wall-clock seconds at load 15
    assert cpsat.deterministic_safety_net(5.0) >= 100 * 5.0
    assert cpsat.deterministic_safety_net(0.01) >= 300


def test_a_deterministic_search_budget_counts_work_not_seconds():
    sc = random_scenes(8, 1, 0)[0].with_settings(time_limit=0.05, threads=1, deterministic=True)
    runs = [minbox(sc, shape="free", protocol="ipack", budget=0.2) for _ in range(2)]
    for r in runs:
        assert "search budget of 0.2 s spent" in r.message
        # each call is charged the work it is granted (its share of the budget, at least
        # 0.01 s and at most its 0.05 s limit), and the grants add up to the budget
        assert 4 <= r.solver_calls <= 20
    assert [(c.dims, c.status) for c in runs[0].calls] == [(c.dims, c.status) for c in runs[1].calls]
    assert runs[0].dims == runs[1].dims


def test_conflict_analysis_is_deterministic():
    from ipack.model import Constraints, NoStackOn
    from ipack.solve.api import plan
    from tests.conftest import cubes

    # three 10 cm cubes in a 12 cm tube must stack, and no cube may go on another
    sc = cubes(3, 0.1, (0.12, 0.12, 1.0), deterministic=True, time_limit=0.5)
    ids = [it.id for it in sc.items]
    cons = Constraints(no_stack_on=[NoStackOn(bottom=a, top=b) for a in ids for b in ids if a != b])
    sc = sc.model_copy(update={"constraints": cons})
    plans = [plan(sc) for _ in range(2)]
    assert plans[0].status is Status.INFEASIBLE
    assert plans[0].conflict and plans[0].conflict == plans[1].conflict
