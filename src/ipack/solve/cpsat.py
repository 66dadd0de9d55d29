"""OR-Tools CP-SAT backend on the integer grid (the model itself: ``ipack.solve.cpsat_model``).

Containers are tried in order of cost class (cheapest first), so an ``optimal`` status means
every cheaper container was proven infeasible and ``sum z`` is optimal in the chosen one.
"""

from __future__ import annotations

import os
import time
from typing import Any

from ipack.errors import SolverError
from ipack.model import Status
from ipack.solve.base import Capabilities, Solution, SolverBackend, SolveResult
from ipack.solve.cpsat_model import ConstraintKey, CpSatModel
from ipack.solve.problem import GridBox, Problem
from ipack.solve.registry import register


def _threads(requested: int) -> int:
    return requested if requested > 0 else max(1, min(8, os.cpu_count() or 1))


def deterministic_safety_net(seconds: float) -> float:
    """Wall-clock seconds after which a deterministic solve of ``seconds`` deterministic
    seconds is stopped anyway (and reported as an error): far beyond what the work takes on a
    loaded machine (model loading and presolve take up to 40x their deterministic time on an
    idle 2-core machine, 56x were measured at load 15)."""
    return max(600.0, 200.0 * seconds)


#: CP-SAT parameters for a model without an objective (a box check: does a packing exist?).
#: Measured on the 108 CP-SAT checks of 10 ``bench solvers`` scenes (ipack and vanilla, paper
#: protocol): an easy check spent most of its time in presolve's repeated passes and the LP
#: relaxation; one presolve pass and no LP cut the median check from 0.32 s to 0.16 s and the
#: checks' total by about a third, the hard infeasibility proofs included. Without SAT
#: inprocessing (clause vivification and the like between restarts, which pays off in long
#: searches, not in these short ones) the 187 checks of 20 scenes (ipack, vanilla) replayed
#: took 27 % less deterministic time and 11 % less CPU time, with the same verdicts.
#: Without presolve at all (issue 20): presolve was about three quarters of a check's wall
#: time (0.05-0.08 s of a 0.07-0.1 s check); the 229 CP-SAT calls of 40 searches (20 scenes,
#: seed 0, ipack and vanilla) replayed took 18.5 -> 13.5 s CPU (median call 0.059 -> 0.021 s),
#: the same verdict on every call; the slowest proof 0.86 -> 1.4 s.
#: A shared-model check (``CheckModels``) that this much deterministic work without presolve
#: leaves undecided is solved again with presolve (``CpSatBackend._run_staged``). On the 246
#: CP-SAT calls of 40 bench-solvers searches (seed 7, ipack and vanilla) replayed: presolve
#: off 21.9 s CPU (slowest call 2.0 s), on 25.0 s (1.0 s), off then on after 0.1: 19.9 s
#: (1.15 s); after 0.02 or 0.05: 23.0 / 23.1 s. Once a check of a search needed presolve, the
#: search's later checks (near that box) start with it (``CheckModels.hard``): bench-solvers
#: vanilla seed 0, CP-SAT deterministic time 3.25 -> 2.90 s, slowest search 0.98 -> 0.71 s.
PRESOLVE_AFTER = 0.1
FEASIBILITY_PARAMS = {
    "linearization_level": 0,
    "max_presolve_iterations": 1,
    "use_sat_inprocessing": False,
    "cp_model_presolve": False,
}


class CheckModels:
    """One CP-SAT model for the box checks of a search (issue 20): built once, for the first
    box checked (or the largest box the search has asked about, ``cover``), with the box
    sides as variables; each later check of a box within it fixes the sides by their domains
    and clears the hints, so no check builds a model again. A box larger along some axis (a
    search that doubles its box) builds one new model for the largest sides seen; a different
    problem (other items or constraints) builds its own."""

    def __init__(self) -> None:
        self.outer: tuple[int, int, int] = (0, 0, 0)  # grid units: the largest sides asked about
        self.model: CpSatModel | None = None
        self.key: tuple[Any, ...] | None = None
        self.builds = 0  # models built
        self.uses = 0  # checks solved with one of them
        self.polishes = 0  # final re-plans solved with one of them (``polish``)
        #: the search's grid problem (``ipack.solve.minbox.checks``: each check re-boxes it,
        #: ``rebox``) and the scene it was reduced from
        self.problem: Problem | None = None
        self.problem_of: object = None
        #: the end of the search's budget (``time.perf_counter``; None: none): a model built for
        #: a check may take until then, and the build is charged to the budget, not to the
        #: check's own limit (a share of the budget, ``ipack.solve.minbox.family._Budget``)
        self.build_by: float | None = None
        #: grid boxes of this search's problem proven to hold no packing (a cheap proof or a
        #: solve): a box inside one of them holds none either (``ipack.solve.minbox.checks``)
        self.empty: list[tuple[int, int, int]] = []
        #: grid boxes of this search's problem where the greedy packing and its restarts found
        #: nothing: in a box inside one of them they are not tried again (``ipack.solve.minbox.checks``)
        self.unpacked: list[tuple[int, int, int]] = []
        #: a check of this search needed the presolve stage (``CpSatBackend._run_staged``): the
        #: later checks, all near that box, start with presolve
        self.hard = False
        #: deterministic seconds of a check's first stage without presolve (None:
        #: ``PRESOLVE_AFTER``), and whether a check that needed presolve leaves the later ones
        #: staged (no ``hard``): a budgeted search of many items (``ipack.solve.minbox``) sets both
        self.first_stage: float | None = None
        self.stay_staged = False

    def cover(self, dims: tuple[int, int, int]) -> None:
        """The search asks about a box of ``dims`` (grid units, decided by a solve or not): a
        model built from now on holds it too."""
        self.outer = (max(self.outer[0], dims[0]), max(self.outer[1], dims[1]), max(self.outer[2], dims[2]))

    @staticmethod
    def _key(prob: Problem) -> tuple[Any, ...]:
        return (
            prob.items,
            prob.no_stack,
            prob.no_contact,
            prob.prefer,
            prob.pad,
            prob.grid,
            prob.support,
            prob.margin,
            prob.min_support,
        )

    def get(self, cp: Any, prob: Problem, box: GridBox, deadline: float | None) -> CpSatModel | None:
        """The shared model fixed to ``box`` (None: building it ran past ``deadline``)."""
        key = self._key(prob)
        b = self.model
        if b is None or self.key != key or any(box.dims[a] > b.box.dims[a] for a in range(3)):
            was = b.box.dims if b is not None and self.key == key else (0, 0, 0)
            sides = tuple(max(box.dims[a], was[a], self.outer[a]) for a in range(3))
            outer = GridBox(box.id, sides, box.cost, box.rank)  # type: ignore[arg-type]
            b = CpSatModel(cp, prob, outer, objective="none", deadline=deadline, shared=True)
            self.builds += 1
            if b.out_of_time:
                self.model = self.key = None
                return None
            self.model, self.key = b, key
        if b.trivially_infeasible:
            return b
        b.fix(box.dims)
        self.uses += 1
        return b

    def polish(
        self, backend: CpSatBackend, prob: Problem, hint: Solution, work: float
    ) -> tuple[Status, Solution | None] | None:
        """The search's final re-plan on its shared model (no model built again): ``prob``'s
        box (within the model's sides; deterministic settings) with the objective ``sum_z``,
        seeded with ``hint``, stopped after ``work`` deterministic seconds; the objective and
        the hints are cleared afterwards. None: no shared model holds this box."""
        from ortools.sat.python import cp_model as cp

        box = prob.boxes[0]
        b = self.model
        if b is None or self.key != self._key(prob) or any(box.dims[a] > b.box.dims[a] for a in range(3)):
            return None
        if b.trivially_infeasible:
            return Status.INFEASIBLE, None
        b.fix(box.dims)
        self.polishes += 1
        b._objective("sum_z")
        b.add_hint(hint)
        solver = backend._solver(cp, prob, work)
        for k, v in FEASIBILITY_PARAMS.items():
            setattr(solver.parameters, k, v)
        code = backend._solve(cp, prob, solver, b.m)
        status = backend._status_map(cp)[code] if code != cp.MODEL_INVALID else Status.UNKNOWN
        sol = b.solution(solver) if status.has_solution else None
        b.m.ClearObjective()
        b.m.ClearHints()
        return status, sol


@register
class CpSatBackend(SolverBackend):
    """Exact CP-SAT model: orientation literals, six relative-position literals per pair."""

    name = "cpsat"
    description = "OR-Tools CP-SAT on an integer grid (default)"
    capabilities = Capabilities(soft_preferences=True, min_volume=True, explain_conflicts=True)
    requires = "ortools"
    extra = "cpsat"
    #: the lighter ``FEASIBILITY_PARAMS`` for every solve, an objective's too (a short polish)
    light = False
    #: checks solved again with presolve (``_run_staged``), per backend instance
    staged = 0

    def _status_map(self, cp: Any) -> dict[int, Status]:
        return {
            cp.OPTIMAL: Status.OPTIMAL,
            cp.FEASIBLE: Status.FEASIBLE,
            cp.INFEASIBLE: Status.INFEASIBLE,
            cp.UNKNOWN: Status.UNKNOWN,
        }

    def _solver(self, cp: Any, prob: Problem, seconds: float, workers: int | None = None) -> Any:
        solver = cp.CpSolver()
        solver.parameters.max_time_in_seconds = max(0.01, seconds)
        solver.parameters.num_workers = workers or _threads(prob.scene.settings.threads)
        if prob.scene.settings.deterministic:
            solver.parameters.num_workers = 1
            solver.parameters.max_deterministic_time = max(0.01, seconds)
            solver.parameters.max_time_in_seconds = deterministic_safety_net(seconds)
        solver.parameters.random_seed = prob.scene.settings.seed
        if self.light or prob.scene.settings.objective == "none":
            for k, v in FEASIBILITY_PARAMS.items():
                setattr(solver.parameters, k, v)
        return solver

    def _solve(self, cp: Any, prob: Problem, solver: Any, model: Any) -> int:
        """``solver.Solve(model)``; a deterministic solve that the wall clock ended (not its
        work budget) is an error, because its outcome would depend on the machine's load."""
        code = solver.Solve(model)
        if prob.scene.settings.deterministic and code in (cp.FEASIBLE, cp.UNKNOWN):
            work, budget = solver.response_proto.deterministic_time, solver.parameters.max_deterministic_time
            if work < budget:
                raise SolverError(
                    f"a deterministic CP-SAT solve was stopped by its wall-clock safety net after "
                    f"{solver.wall_time:.1f} s with {work:.3f} of {budget:.3f} deterministic seconds "
                    "done: the result would depend on the machine; raise the limit or plan without "
                    "deterministic mode"
                )
        return int(code)

    def solve_box(
        self,
        prob: Problem,
        box: GridBox,
        seconds: float,
        hint: Solution | None = None,
        shared: CheckModels | None = None,
    ) -> tuple[Status, Solution | None]:
        """Solve in one container (with ``shared``, a box check without an objective: the
        search's one model, fixed to this box)."""
        from ortools.sat.python import cp_model as cp

        if not prob.plausible(box):
            return Status.INFEASIBLE, None
        t0 = time.perf_counter()
        deadline = None if prob.scene.settings.deterministic else t0 + seconds
        if shared is not None and prob.scene.settings.objective == "none":
            builds, by = shared.builds, shared.build_by
            b = shared.get(cp, prob, box, deadline if deadline is None or by is None else max(deadline, by))
            if b is None:
                return Status.UNKNOWN, None
            if by is not None and shared.builds > builds:
                t0 = time.perf_counter()  # the search's budget paid for the build
        else:
            b = CpSatModel(cp, prob, box, deadline=deadline)
        if b.trivially_infeasible:
            return Status.INFEASIBLE, None
        if b.out_of_time:  # building alone used the limit: plan() keeps the heuristic layout
            return Status.UNKNOWN, None
        if hint is not None and hint.box_id == box.id:
            b.add_hint(hint)
        if b.shared:
            status, solver = self._run_staged(cp, prob, b, seconds, t0, shared)
        else:
            status, solver = self._run(cp, prob, b, seconds, t0)
        return status, (b.solution(solver) if status.has_solution else None)

    def _run_staged(
        self,
        cp: Any,
        prob: Problem,
        b: CpSatModel,
        seconds: float,
        built_from: float,
        shared: CheckModels | None = None,
    ) -> tuple[Status, Any]:
        """A box check in two stages: without presolve for ``PRESOLVE_AFTER`` deterministic
        seconds (most checks end there), then, if undecided, with presolve for what is left
        (the hard infeasibility proofs, which presolve shortens). Once a check of the search
        (``shared``) needed the second stage, its later checks, all in boxes near that one,
        skip the first (``CheckModels.hard``)."""
        det = prob.scene.settings.deterministic
        t1 = time.perf_counter()
        left = seconds if det else seconds - (t1 - built_from)
        if shared is None or not shared.hard:
            stage = shared.first_stage if shared is not None and shared.first_stage else PRESOLVE_AFTER
            first = min(seconds, stage)
            solver = self._solver(cp, prob, left)
            solver.parameters.max_deterministic_time = first
            code = self._solve(cp, prob, solver, b.m)
            if code == cp.MODEL_INVALID:
                raise SolverError(f"CP-SAT rejected the model: {b.m.Validate()}")
            ran_out = solver.response_proto.deterministic_time >= first - 1e-9
            left = seconds - first if det else left - (time.perf_counter() - t1)
            if code != cp.UNKNOWN or not ran_out or left < 0.01:
                return self._status_map(cp)[code], solver
        self.staged += 1
        if shared is not None and not shared.stay_staged:
            shared.hard = True
        second = self._solver(cp, prob, left)
        second.parameters.cp_model_presolve = True
        code = self._solve(cp, prob, second, b.m)
        return self._status_map(cp)[code], second

    def _run(
        self, cp: Any, prob: Problem, b: CpSatModel, seconds: float, built_from: float
    ) -> tuple[Status, Any]:
        """Solve a built model; building it (since ``built_from``) counts against ``seconds``
        unless solves are deterministic."""
        if not prob.scene.settings.deterministic:
            seconds -= time.perf_counter() - built_from
        solver = self._solver(cp, prob, seconds)
        code = self._solve(cp, prob, solver, b.m)
        if code == cp.MODEL_INVALID:
            raise SolverError(f"CP-SAT rejected the model: {b.m.Validate()}")
        return self._status_map(cp)[code], solver

    def min_volume(
        self,
        prob: Problem,
        box: GridBox,
        seconds: float,
        hint: Solution | None = None,
        max_volume: int | None = None,
        keep_preferences: bool = False,
    ) -> tuple[Status, Solution | None, tuple[int, int, int] | None]:
        """Smallest-volume box inside ``box`` (every side may shrink on its own) that holds
        every item: (status, a packing, the box's sides in grid units). The volume is the
        product of the three extents (CP-SAT multiplication constraints); ``optimal`` proves
        that no box within ``box`` has a smaller volume. ``max_volume`` (grid units^3) asks
        for at most that volume; ``keep_preferences`` treats the soft preferences as hard."""
        from ortools.sat.python import cp_model as cp

        if not prob.plausible(box):
            return Status.INFEASIBLE, None, None
        t0 = time.perf_counter()
        # no mirror symmetry: the extents are measured from the low walls
        b = CpSatModel(cp, prob, box, objective="none", mirror=False)
        if b.trivially_infeasible:
            return Status.INFEASIBLE, None, None
        m = b.m
        ext = [b.extent(a) for a in range(3)]
        L, W, H = box.dims
        area = m.NewIntVar(0, L * W, "area")
        m.AddMultiplicationEquality(area, [ext[0], ext[1]])
        vol = m.NewIntVar(0, L * W * H, "volume")
        m.AddMultiplicationEquality(vol, [area, ext[2]])
        m.Add(vol >= sum(it.volume for it in prob.items))
        if max_volume is not None:
            m.Add(vol <= max_volume)
        if keep_preferences:
            b.forbid_reversed()
        m.Minimize(vol)
        if hint is not None and hint.box_id == box.id:
            b.add_hint(hint)
        status, solver = self._run(cp, prob, b, seconds, t0)
        if not status.has_solution:
            return status, None, None
        sides = (int(solver.Value(ext[0])), int(solver.Value(ext[1])), int(solver.Value(ext[2])))
        return status, b.solution(solver), sides

    def solve(
        self,
        prob: Problem,
        time_limit: float,
        hint: Solution | None = None,
        shared: CheckModels | None = None,
    ) -> SolveResult:
        deadline = time.perf_counter() + time_limit
        per_box: dict[str, Status] = {}
        best: tuple[Status, Solution] | None = None
        all_cheaper_proven = True
        calls = 0
        ranks = sorted({b.rank for b in prob.boxes})
        for rank in ranks:
            group_proven = True
            for box in (b for b in prob.boxes if b.rank == rank):
                left = deadline - time.perf_counter()
                if prob.scene.settings.deterministic:
                    left = time_limit  # a work budget per box, whatever the clock says
                if left <= 0:
                    per_box.setdefault(box.id, Status.UNKNOWN)
                    group_proven = False
                    continue
                status, sol = self.solve_box(prob, box, left, hint, shared)
                calls += 1
                per_box[box.id] = status
                if status is not Status.INFEASIBLE and status is not Status.OPTIMAL:
                    group_proven = False
                if sol is not None and (best is None or sol.sum_z() < best[1].sum_z()):
                    best = (status, sol)
            if best is not None:
                optimal = all_cheaper_proven and group_proven
                return SolveResult(
                    Status.OPTIMAL if optimal else Status.FEASIBLE, best[1], "", per_box, calls
                )
            all_cheaper_proven = all_cheaper_proven and group_proven
        status = Status.INFEASIBLE if all_cheaper_proven else Status.UNKNOWN
        return SolveResult(status, None, "", per_box, calls)

    def conflict(self, prob: Problem, box: GridBox, seconds: float) -> list[ConstraintKey] | None:
        """A small set of constraints that is infeasible in ``box`` (deletion-filtered core).

        Returns [] if the box is infeasible even without constraints, None if undecided.
        """
        from ortools.sat.python import cp_model as cp

        deadline = time.perf_counter() + seconds
        b = CpSatModel(cp, prob, box, assume=True)
        if b.trivially_infeasible:
            return []
        keys = list(b.assumption)
        lits = [b.assumption[k] for k in keys]
        b.m.AddAssumptions(lits)
        solver = self._solver(cp, prob, seconds, workers=1)
        code = self._solve(cp, prob, solver, b.m)
        if code != cp.INFEASIBLE:
            return None
        core_idx = {v.Index() for v in lits}
        core = [
            k
            for k, lit in zip(keys, lits)
            if lit.Index() in set(solver.SufficientAssumptionsForInfeasibility()) & core_idx
        ]
        # deletion filter: drop every constraint whose removal keeps the core infeasible
        # (deterministic: each trial gets the full work budget, the clock never cuts it short)
        deterministic = prob.scene.settings.deterministic
        i = 0
        while i < len(core):
            left = seconds if deterministic else deadline - time.perf_counter()
            if left <= 0:
                break
            trial = core[:i] + core[i + 1 :]
            b.m.ClearAssumptions()
            b.m.AddAssumptions([b.assumption[k] for k in trial])
            if self._solve(cp, prob, self._solver(cp, prob, left, workers=1), b.m) == cp.INFEASIBLE:
                core = trial
            else:
                i += 1
        return core
