"""Motion planning: OMPL paths are collision-free, stop on a check budget and depend only on
the planner's own seed (in one process and across processes)."""

from __future__ import annotations

import hashlib
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pybullet")
pytest.importorskip("ompl")

from ipack.execute.motion import MotionPlanner, Shape

WALLED = [
    Shape("table", "box", (1.2, 1.6, 0.04), (0.45, 0.0, -0.02), (0, 0, 0, 1)),
    Shape("wall", "box", (0.3, 0.02, 0.5), (0.45, 0.0, 0.25), (0, 0, 0, 1)),
]


def _ends(mp: MotionPlanner) -> tuple[np.ndarray, np.ndarray]:
    a = mp.robot.ik(np.array([0.45, -0.25, 0.15]), 0.0)
    b = mp.robot.ik(np.array([0.45, 0.25, 0.15]), 0.0)
    assert a is not None and b is not None
    return a, b


def _path_digest(seed: int, plans: int = 1) -> tuple[int, int, str]:
    """Length, collision checks and a hash of the last of ``plans`` paths round the wall."""
    mp = MotionPlanner(seed=seed)
    try:
        mp.sync(WALLED)
        a, b = _ends(mp)
        for _ in range(plans):
            path = mp.plan(a, b)
        assert path is not None and mp.clock_stops == 0
        return len(path), mp.checks, hashlib.sha256(np.round(np.array(path), 9).tobytes()).hexdigest()
    finally:
        mp.close()


def test_ompl_path_avoids_an_obstacle():
    mp = MotionPlanner(time_limit=5.0, seed=3)
    try:
        r = mp.robot
        mp.sync(WALLED)
        a, b = _ends(mp)
        assert not mp.segment_valid(a, b)  # the straight joint-space move hits the wall
        path = mp.plan(a, b)
        assert path is not None and len(path) > 2
        np.testing.assert_allclose(path[0], a)
        np.testing.assert_allclose(path[-1], b)
        # every state of the dense path is clear of the wall (checked with margin 0)
        wall = mp.bodies["wall"]
        for q in path:
            r.set_joints(q)
            assert not mp.pb.getClosestPoints(r.body, wall, 0.0, physicsClientId=mp.cid)
        # consecutive states are close, so the path cannot jump through the wall
        assert max(np.max(np.abs(q1 - q0)) for q0, q1 in zip(path, path[1:])) <= 0.0101
    finally:
        mp.close()


def test_every_planner_honours_its_seed_in_one_process():
    first = _path_digest(3)
    _path_digest(5, plans=2)  # another planner draws OMPL random numbers in between
    assert _path_digest(3) == first
    # a planner's second solve has its own stream, the same in every planner of that seed
    assert _path_digest(3, plans=2) == _path_digest(3, plans=2)


_PLAN_SCRIPT = """
from tests.execute.test_motion import _path_digest
print("PATH", *_path_digest(3))
"""


def test_motion_plans_are_reproducible_across_processes():
    outs = []
    for _ in range(2):
        run = subprocess.run(
            [sys.executable, "-c", _PLAN_SCRIPT],
            capture_output=True,
            text=True,
            timeout=120,
            cwd=Path(__file__).resolve().parents[2],
        )
        assert run.returncode == 0, run.stderr[-2000:]
        outs.append(next(line for line in run.stdout.splitlines() if line.startswith("PATH")))
    assert outs[0] == outs[1]  # budgets count collision checks, not seconds
    assert outs[0] == "PATH " + " ".join(str(v) for v in _path_digest(3))  # and this process agrees


def test_motion_planning_stops_on_its_check_budget():
    mp = MotionPlanner(seed=3, max_checks=20)
    try:
        mp.sync(WALLED)
        a, b = _ends(mp)
        before = mp.checks
        assert mp.plan(a, b) is None  # 20 checks cannot get round the wall
        assert mp.checks - before < 200
    finally:
        mp.close()
