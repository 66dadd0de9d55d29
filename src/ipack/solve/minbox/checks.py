"""Is there a packing in one box? The cheap proofs and heuristics first, then one solve."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator

from ipack.errors import ItemFitError, PlanInvalidError
from ipack.model import Container, Plan, Scene, Status
from ipack.solve.api import EXACT_MAX_ITEMS, solution_to_plan
from ipack.solve.api import plan as plan_scene
from ipack.solve.base import Solution, SolveResult
from ipack.solve.bounds import heuristic_packing, infeasible_reason
from ipack.solve.compact import compact
from ipack.solve.cpsat import CheckModels, CpSatBackend
from ipack.solve.portfolio import race
from ipack.solve.problem import GridBox, Problem, build_problem, rebox
from ipack.solve.registry import get_backend
from ipack.typed import Vec3
from ipack.verify import check as check_plan


def _plan_box(
    scene: Scene,
    dims: Vec3,
    name: str,
    time_limit: float | None,
    hint: Solution | None = None,
    check: Callable[[Scene], Plan] | None = None,
    feasibility: bool = True,
) -> Plan:
    """One feasibility check in a box of ``dims``. An item that fits no box on the solver's
    grid (float and grid rounding can disagree by a hair) is an infeasible box, not an error.
    With ``feasibility`` the solver stops at the first packing (no objective)."""
    boxed = scene.with_containers([Container(id="minbox", dims=dims)])
    if check is not None:
        return check(boxed)
    if feasibility:
        boxed = boxed.with_settings(objective="none")
    try:
        return plan_scene(boxed, name, time_limit, hint=hint, explain=False)
    except ItemFitError as e:
        return Plan(status=Status.INFEASIBLE, solver=name, message=str(e))


def _as_hint(scene: Scene, p: Plan) -> Solution:
    """A feasible layout as a solver hint for the next (smaller) box, on the grid."""
    g = scene.settings.grid
    idx = {it.id: k for k, it in enumerate(scene.items)}
    layout = {
        idx[q.item_id]: (q.orientation, tuple(round(v / g) * 1.0 for v in q.position)) for q in p.placements
    }
    return Solution("minbox", layout)  # type: ignore[arg-type]


def _grid_problem(scene: Scene, dims: Vec3) -> Problem | None:
    """The grid problem of ``scene`` in one box of ``dims`` (None: an item fits no box)."""
    try:
        return build_problem(scene.with_containers([Container(id="minbox", dims=dims)]))
    except ItemFitError:
        return None


def _validated_plan(
    scene: Scene, dims: Vec3, prob: Problem, status: Status, sol: Solution, name: str = "cpsat"
) -> Plan:
    """A solver layout (on ``prob``'s grid) as a validated plan in a box of ``dims``."""
    boxed = scene.with_containers([Container(id="minbox", dims=dims)])
    return check_plan(boxed, solution_to_plan(boxed, prob, SolveResult(status, sol), name))


#: randomised heuristic restarts before the exact solver is called on a box. In 40 bench-solvers
#: searches (ipack, vanilla) 24 restarts failed on 189 boxes (4.0 s) and packed 17 (9 within the
#: first 6); with CP-SAT checks now about 0.1 s, 6 restarts search faster (median ipack search
#: 0.67 -> 0.58 s at load 7), the boxes unchanged
LOCAL_SEARCH_TRIES = 6
#: restarts where the backend cannot decide a box itself (``greedy``: it never proves a box
#: empty, so the restarts are its whole search). Cutting them to 6 with the exact backends
#: cost the greedy method 6 % density on the stability scenes (0.357 -> 0.334, deterministic)
HEURISTIC_ONLY_TRIES = 24
#: with two cores (``threads`` != 1, not deterministic): rounds of heuristic restarts run
#: beside CP-SAT on a box the cheap checks left open (``ipack.solve.portfolio``)
RACE_ROUNDS = 64


def _heuristics(
    prob: Problem,
    box: GridBox,
    hint: Solution | None,
    seed: int,
    tries: int = LOCAL_SEARCH_TRIES,
    models: CheckModels | None = None,
    exact: bool = False,
) -> Iterator[tuple[Solution, str]]:
    """Candidate packings, cheapest first: the last layout slid towards the walls
    (``compaction``), the greedy packing, then ``tries`` randomised restarts. With ``models``
    and an ``exact`` solver to decide after them, the greedy packing and the restarts are
    skipped in a box inside one where they found nothing before in this search
    (``CheckModels.unpacked``): on the 40 vanilla bench-solvers searches of seeds 0 and 11
    they packed none of the 164 such boxes, and cost 0.8 s of CPU there."""
    if hint is not None:
        sol = compact(prob, box, hint)
        if sol is not None:
            yield sol, "compaction"
    if exact and models is not None and _inside(box.dims, models.unpacked):
        return
    sol, how = heuristic_packing(prob, box, tries, seed)
    if sol is not None:
        yield sol, how
    elif models is not None:
        models.unpacked.append(box.dims)


def _inside(dims: tuple[int, int, int], boxes: list[tuple[int, int, int]]) -> bool:
    """Whether a box of ``dims`` is no longer along any axis than one of ``boxes``."""
    return any(all(dims[a] <= e[a] for a in range(3)) for e in boxes)


def settle_box(
    scene: Scene,
    dims: Vec3,
    name: str,
    time_limit: float,
    hint: Solution | None = None,
    models: CheckModels | None = None,
) -> tuple[Status, Plan | None, bool, str]:
    """Does every item fit a box of ``dims``? Cheap proofs first (``ipack.solve.bounds``), then
    the heuristic packings (the last layout compacted, greedy, restarts), then one feasibility
    solve of backend ``name`` seeded with ``hint``. Returns (status, validated plan or None,
    whether the solver ran, what decided). The time the cheap steps take counts against
    ``time_limit`` (unless solves are deterministic). ``models``: the search's one CP-SAT
    model for its checks (``CheckModels``), built on the first CP-SAT check; it also keeps the
    boxes the search proved empty, and a box inside one of them (no side longer) is empty
    without any proof of its own (``inside-empty``: a paper-family box that lies, after a
    larger lying one held nothing and its turned twin settled the bracket); and the boxes where
    the greedy packing and its restarts found nothing, which are not tried again in a box
    inside one of them when an exact solve decides (``_heuristics``)."""
    t0 = time.perf_counter()
    boxed = scene.with_containers([Container(id="minbox", dims=dims)]).with_settings(objective="none")
    try:
        if models is not None and models.problem is not None and models.problem_of is scene:
            prob = rebox(models.problem, boxed)  # the items reduced once per search
        else:
            prob = build_problem(boxed)
            if models is not None:
                models.problem, models.problem_of, models.empty, models.unpacked = prob, scene, [], []
    except ItemFitError:
        return Status.INFEASIBLE, None, False, "largest-item"
    box = prob.boxes[0]
    if models is not None and _inside(box.dims, models.empty):
        return Status.INFEASIBLE, None, False, "inside-empty"
    why = infeasible_reason(prob, box)
    if why is not None:
        if models is not None:
            models.empty.append(box.dims)
        return Status.INFEASIBLE, None, False, why
    backend = get_backend(name)
    # beyond EXACT_MAX_ITEMS the exact solve is skipped, as ``plan`` skips it: the heuristics
    # decide (with the restarts of a heuristic-only search) or the box stays undecided
    exact = backend.capabilities.proves_infeasibility and prob.n <= EXACT_MAX_ITEMS
    tries = LOCAL_SEARCH_TRIES if exact else HEURISTIC_ONLY_TRIES
    for sol, how in _heuristics(prob, box, hint, scene.settings.seed, tries, models, exact):
        try:
            return Status.FEASIBLE, _validated_plan(scene, dims, prob, Status.FEASIBLE, sol, how), False, how
        except PlanInvalidError:
            pass  # a heuristic that breaks a rule proves nothing: the exact solver decides
    if backend.capabilities.proves_infeasibility and not exact:
        return Status.UNKNOWN, None, False, "too-large"
    if not scene.settings.deterministic:
        time_limit = max(0.01, time_limit - (time.perf_counter() - t0))
    if isinstance(backend, CpSatBackend) and scene.settings.threads != 1 and not scene.settings.deterministic:
        out, found = race(prob, box, time_limit, hint, RACE_ROUNDS, scene.settings.seed + 1)
        if found is not None:
            try:
                plan = _validated_plan(scene, dims, prob, Status.FEASIBLE, found, "local-search")
                return Status.FEASIBLE, plan, True, "local-search"
            except PlanInvalidError:
                out = out or backend.solve(prob, time_limit, hint)
        assert out is not None
    elif isinstance(backend, CpSatBackend):
        out = backend.solve(prob, time_limit, hint, shared=models)
    else:
        out = backend.solve(prob, time_limit, hint)
    if out.solution is None:
        if out.status is Status.INFEASIBLE and models is not None:
            models.empty.append(box.dims)
        return out.status, None, True, name
    return out.status, _validated_plan(scene, dims, prob, out.status, out.solution, name), True, name
