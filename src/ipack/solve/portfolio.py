"""Two cores on one box check: CP-SAT in one thread, randomised heuristic restarts in the other.

CP-SAT releases the GIL while it searches, so a Python local search runs beside it; the first
to settle the box wins: a heuristic packing stops CP-SAT, a CP-SAT answer stops the restarts.
Never used for deterministic solves (whichever wins would depend on timing).
"""

from __future__ import annotations

import dataclasses
import threading
from typing import Any

from ipack.solve.base import Solution, SolveResult
from ipack.solve.bounds import heuristic_packing
from ipack.solve.cpsat import CpSatBackend
from ipack.solve.problem import GridBox, Problem

#: restarts per round of the heuristic worker (it checks for CP-SAT's answer between rounds)
ROUND = 8


class _Stoppable(CpSatBackend):
    """CP-SAT whose running solver can be stopped from another thread."""

    def __init__(self) -> None:
        self.live: Any = None
        self.stopped = False
        self.lock = threading.Lock()

    def _solver(self, cp: Any, prob: Problem, seconds: float, workers: int | None = None) -> Any:
        solver = super()._solver(cp, prob, seconds, workers)
        with self.lock:
            self.live = solver
            if self.stopped:
                solver.parameters.max_time_in_seconds = 0.001
        return solver

    def stop(self) -> None:
        with self.lock:
            self.stopped = True
            if self.live is not None:
                self.live.stop_search()


def race(
    prob: Problem, box: GridBox, seconds: float, hint: Solution | None, rounds: int, seed: int
) -> tuple[SolveResult | None, Solution | None]:
    """CP-SAT (one worker) against ``rounds`` x ``ROUND`` heuristic restarts on ``box``:
    (CP-SAT's result or None if the heuristic won first, the heuristic's packing or None)."""
    backend = _Stoppable()
    out: dict[str, SolveResult] = {}
    one = dataclasses.replace(prob, boxes=(box,), scene=prob.scene.with_settings(threads=1))

    def exact() -> None:
        out["cpsat"] = backend.solve(one, seconds, hint)

    worker = threading.Thread(target=exact, daemon=True)
    worker.start()
    found: Solution | None = None
    for r in range(rounds):
        if not worker.is_alive():
            break
        found, _ = heuristic_packing(one, box, ROUND, seed + r, greedy_first=False)
        if found is not None:
            backend.stop()
            break
    worker.join()
    return out.get("cpsat"), found
