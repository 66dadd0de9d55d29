"""Smallest-box search: shrink a box family until the items no longer fit.

Box families (``shape``), all parametrised by one side ``a`` in metres:
- ``paper``: ``(max(a, floor), a, a)`` from a 0.5 m cube; the first side is never below the
  largest item dimension + 5 mm + 2 x padding (the paper's evaluation code);
- ``cube``: ``(a, a, a)``;
- ``proportional``: ``a * ref / ref[0]`` keeps a given box's proportions;
- ``free``: the ``paper`` family first, then every side on its own, which finds flatter or
  narrower boxes the one-parameter families cannot express. With CP-SAT and the ipack protocol
  one solve minimises the box volume directly (the product of the three sides, each within
  ``VOLUME_CAP`` times the box found; repeated around the new box while the optimum reaches a
  cap); otherwise coordinate descent bisects each side down to ``tol``.

Protocols:
- ``paper``: halve after a feasible solve, double after an infeasible one; once bracketed,
  bisect until every side's bracket is at most ``tol``; also stop as soon as the density of two
  consecutive feasible boxes differs by less than 0.01 (the authors' evaluation);
- ``ipack`` (default): start the bracket at the proven lower bound (no solve needed) and bisect
  to full convergence; every check stops at the first packing (``objective="none"``, seeded
  with the last feasible layout) and the final box is solved once more with the scene's own
  objective (items kept low).
Unknown outcomes (time limit without a solution) count as infeasible for the search and are
reported as such.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from enum import Enum

from pydantic import BaseModel, ConfigDict

from ipack.errors import IpackError, ItemFitError, PlanInvalidError, SceneError
from ipack.model import ConstraintDerivation, Container, Plan, Scene, Status
from ipack.model.orientation import placed_dims
from ipack.solve.api import plan as plan_scene
from ipack.solve.api import solution_to_plan
from ipack.solve.base import Solution, SolveResult
from ipack.solve.bounds import heuristic_packing, infeasible_reason
from ipack.solve.cpsat import CpSatBackend
from ipack.solve.portfolio import race
from ipack.solve.problem import Problem, build_problem, to_grid_down
from ipack.solve.registry import get_backend
from ipack.typed import Vec3
from ipack.verify import check as check_plan

PAPER_START = 0.5
PAPER_MARGIN = 0.005
PAPER_DENSITY_STOP = 0.01
#: seconds the paper protocol's final re-plan with the scene's objective may take (its checks
#: only ask whether the items fit); only a proven optimum replaces the feasibility plan
PAPER_POLISH_S = 1.0


class BoxShape(str, Enum):
    PAPER = "paper"
    CUBE = "cube"
    PROPORTIONAL = "proportional"
    FREE = "free"  #: paper family first, then every side shrunk on its own


class Protocol(str, Enum):
    PAPER = "paper"
    IPACK = "ipack"


def parse_search(shape: BoxShape | str, protocol: Protocol | str) -> tuple[BoxShape, Protocol]:
    """The shape and protocol by name; an unknown name is an error listing the valid ones."""
    try:
        shp = BoxShape(shape)
    except ValueError:
        raise IpackError(
            f"unknown box shape '{shape}'; choose " + ", ".join(s.value for s in BoxShape)
        ) from None
    try:
        proto = Protocol(protocol)
    except ValueError:
        raise IpackError(
            f"unknown protocol '{protocol}'; choose " + ", ".join(p.value for p in Protocol)
        ) from None
    return shp, proto


class MinBoxCall(BaseModel):
    """One feasibility check of the search."""

    model_config = ConfigDict(frozen=True)

    dims: Vec3
    status: Status
    seconds: float
    solved: bool  # False when decided without a solver call (a bound or a heuristic packing)
    #: what settled the box: a bound of ``ipack.solve.bounds`` (largest-item, volume, area,
    #: pairwise, floor), a heuristic packing (greedy, local-search), or the solver / check by name
    decided_by: str = ""


class MinBoxResult(BaseModel):
    """Outcome of a smallest-box search."""

    shape: BoxShape
    protocol: Protocol
    solver: str
    dims: Vec3 | None = None
    density: float | None = None
    plan: Plan | None = None
    calls: list[MinBoxCall] = []
    solver_calls: int = 0
    total_s: float = 0.0
    per_call_s: float = 0.0
    lower_bound_dims: Vec3
    lower_bound_volume: float
    gap: float | None = None  # box volume / lower-bound volume - 1
    infeasible_below: Vec3 | None = None
    infeasible_below_proven: bool = False
    message: str = ""
    derivation: ConstraintDerivation | None = None  # set by ipack.minbox (generated constraints)


class _Family:
    def __init__(self, scene: Scene, shape: BoxShape, ref: Vec3 | None):
        self.shape = shape
        pad = scene.settings.padding
        self.floor = max(max(it.dims) for it in scene.items) + PAPER_MARGIN + 2 * pad
        self.ref = ref

    def dims(self, a: float) -> Vec3:
        if self.shape is BoxShape.PAPER:
            return (max(a, self.floor), a, a)
        if self.shape is BoxShape.CUBE:
            return (a, a, a)
        assert self.ref is not None
        return (a, a * self.ref[1] / self.ref[0], a * self.ref[2] / self.ref[0])

    def start(self) -> float:
        return self.ref[0] if self.shape is BoxShape.PROPORTIONAL and self.ref else PAPER_START


def _fits_alone(scene: Scene, dims: Vec3) -> bool:
    pad = scene.settings.padding
    return all(
        any(
            d[0] + 2 * pad <= dims[0] and d[1] + 2 * pad <= dims[1] and d[2] <= dims[2]
            for d in (placed_dims(it.dims, k) for k in scene.allowed_orientations(it))
        )
        for it in scene.items
    )


def _side_floor(scene: Scene, axis: int) -> float:
    """No box side can be shorter than what every item needs along ``axis`` alone."""
    pad = 2 * scene.settings.padding if axis < 2 else 0.0
    return (
        max(min(placed_dims(it.dims, k)[axis] for k in scene.allowed_orientations(it)) for it in scene.items)
        + pad
    )


class _Budget:
    """Seconds per solver call, capped by what is left of an optional whole-search budget.

    With deterministic solves the budget counts work, not the clock: every call is charged
    the full limit it is granted (deterministic seconds), so the same calls run on any machine."""

    def __init__(self, scene: Scene, time_limit: float | None, total: float | None):
        self.base = time_limit if time_limit is not None else scene.settings.time_limit
        self.total = total or None
        self.work = scene.settings.deterministic
        self.granted = 0.0
        self.deadline = time.perf_counter() + total if total and not self.work else None

    def limit(self) -> float:
        """The limit of the next solver call (granting it, in deterministic mode)."""
        if self.total is None:
            return self.base
        if self.work:
            give = max(0.01, min(self.base, self.total - self.granted))
            self.granted += give
            return give
        assert self.deadline is not None
        return max(0.01, min(self.base, self.deadline - time.perf_counter()))

    @property
    def spent(self) -> bool:
        if self.total is None:
            return False
        if self.work:
            return self.granted >= self.total - 0.01
        assert self.deadline is not None
        return time.perf_counter() >= self.deadline - 0.01


def _shrink_sides(
    scene: Scene,
    res: MinBoxResult,
    name: str,
    budget: _Budget,
    tol: float,
    max_calls: int,
    check: Callable[[Scene], Plan] | None,
    feasibility: bool,
) -> None:
    """Coordinate descent on the box found: bisect each side alone, tallest side first."""
    assert res.dims is not None
    for axis in sorted(range(3), key=lambda a: -res.dims[a]):  # type: ignore[index]
        hi = res.dims[axis]
        lo = _side_floor(scene, axis)
        vol_other = res.dims[(axis + 1) % 3] * res.dims[(axis + 2) % 3]
        lo = max(lo, sum(it.box_volume for it in scene.items) / vol_other)
        while hi - lo > tol and len(res.calls) < max_calls and not budget.spent:
            mid = (lo + hi) / 2
            d = list(res.dims)
            d[axis] = mid
            dims: Vec3 = (d[0], d[1], d[2])
            if not _fits_alone(scene, dims):
                lo = mid
                continue
            tc = time.perf_counter()
            p = _plan_box(scene, dims, name, budget.limit(), check=check, feasibility=feasibility)
            res.calls.append(
                MinBoxCall(dims=dims, status=p.status, seconds=time.perf_counter() - tc, solved=True)
            )
            if p.status.has_solution:
                hi = mid
                res.dims, res.plan = dims, p
                res.density = scene.item_volume / _volume(dims)
            else:
                lo = mid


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


def _note(res: MinBoxResult, text: str) -> None:
    """Append ``text`` to the result's message."""
    res.message = f"{res.message}; {text}" if res.message else text


def _volume(d: Vec3) -> float:
    return d[0] * d[1] * d[2]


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


#: randomised heuristic restarts before the exact solver is called on a box
LOCAL_SEARCH_TRIES = 24
#: with two cores (``threads`` != 1, not deterministic): rounds of heuristic restarts run
#: beside CP-SAT on a box the cheap checks left open (``ipack.solve.portfolio``)
RACE_ROUNDS = 64


def settle_box(
    scene: Scene, dims: Vec3, name: str, time_limit: float, hint: Solution | None = None
) -> tuple[Status, Plan | None, bool, str]:
    """Does every item fit a box of ``dims``? Cheap proofs first (``ipack.solve.bounds``), then
    the heuristic packings, then one feasibility solve of backend ``name`` seeded with ``hint``.
    Returns (status, validated plan or None, whether the solver ran, what decided). The time
    the cheap steps take counts against ``time_limit`` (unless solves are deterministic)."""
    t0 = time.perf_counter()
    boxed = scene.with_containers([Container(id="minbox", dims=dims)]).with_settings(objective="none")
    try:
        prob = build_problem(boxed)
    except ItemFitError:
        return Status.INFEASIBLE, None, False, "largest-item"
    box = prob.boxes[0]
    why = infeasible_reason(prob, box)
    if why is not None:
        return Status.INFEASIBLE, None, False, why
    sol, how = heuristic_packing(prob, box, LOCAL_SEARCH_TRIES, scene.settings.seed)
    if sol is not None:
        try:
            return Status.FEASIBLE, _validated_plan(scene, dims, prob, Status.FEASIBLE, sol, how), False, how
        except PlanInvalidError:
            pass  # a heuristic that breaks a rule proves nothing: the exact solver decides
    if not scene.settings.deterministic:
        time_limit = max(0.01, time_limit - (time.perf_counter() - t0))
    backend = get_backend(name)
    if isinstance(backend, CpSatBackend) and scene.settings.threads != 1 and not scene.settings.deterministic:
        out, found = race(prob, box, time_limit, hint, RACE_ROUNDS, scene.settings.seed + 1)
        if found is not None:
            try:
                plan = _validated_plan(scene, dims, prob, Status.FEASIBLE, found, "local-search")
                return Status.FEASIBLE, plan, True, "local-search"
            except PlanInvalidError:
                out = out or backend.solve(prob, time_limit, hint)
        assert out is not None
    else:
        out = backend.solve(prob, time_limit, hint)
    if out.solution is None:
        return out.status, None, True, name
    return out.status, _validated_plan(scene, dims, prob, out.status, out.solution, name), True, name


#: In one min-volume round every side of the box found may grow by this factor (the volume
#: may not): wide enough to turn a cube-like box into a flat or a slim one (three 10 cm cubes:
#: from 20 x 20 x 20 cm to a 30 x 10 x 10 cm row; 1.3 stopped at 20 x 20 x 10 cm).
VOLUME_CAP = 2.0


def _volume_round(
    scene: Scene,
    res: MinBoxResult,
    caps: Vec3,
    growth: float,
    budget: _Budget,
    keep_preferences: bool = False,
) -> tuple[Status, Vec3, Plan, bool] | None:
    """One CP-SAT min-volume solve (records the call): every side within ``caps`` (metres), at
    most ``growth`` times the volume of the box found, seeded with its layout. Returns the
    status, the box, its validated plan and whether a side reached its cap (None: no packing)."""
    from ipack.solve.registry import get_backend

    assert res.dims is not None and res.plan is not None
    tc = time.perf_counter()
    prob = _grid_problem(scene, caps)
    if prob is None:
        return None
    g = scene.settings.grid
    current = [to_grid_down(v, g) for v in res.dims]
    allowed = int(current[0] * current[1] * current[2] * growth)
    status, sol, sides = get_backend(res.solver).min_volume(
        prob,
        prob.boxes[0],
        budget.limit(),
        _as_hint(scene, res.plan),
        allowed,
        keep_preferences=keep_preferences,
    )
    if sol is None or sides is None:
        res.calls.append(MinBoxCall(dims=caps, status=status, seconds=time.perf_counter() - tc, solved=True))
        return None
    dims: Vec3 = (sides[0] * g, sides[1] * g, sides[2] * g)
    p = _validated_plan(scene, dims, prob, status, sol)
    res.calls.append(MinBoxCall(dims=dims, status=status, seconds=time.perf_counter() - tc, solved=True))
    return status, dims, p, any(sides[a] >= prob.boxes[0].dims[a] for a in range(3))


def _volume_caps(scene: Scene, dims: Vec3, factor: float, growth: float = 1.0) -> Vec3:
    """Caps for a min-volume round: ``factor`` times each side, but never longer than a box of
    ``growth`` times the volume allows when the other two sides are at their floors."""
    vol = _volume(dims) * growth
    floor = [_side_floor(scene, a) for a in range(3)]
    caps = [min(dims[a] * factor, vol / (floor[(a + 1) % 3] * floor[(a + 2) % 3])) for a in range(3)]
    return (max(caps[0], dims[0]), max(caps[1], dims[1]), max(caps[2], dims[2]))


def _shrink_volume(scene: Scene, res: MinBoxResult, budget: _Budget, max_calls: int, rounds: int = 4) -> None:
    """Minimise the box volume directly (CP-SAT only): every side free within ``VOLUME_CAP``
    times the box found, seeded with its layout. A round whose optimum reaches a cap starts
    another round around the new box; a proven optimum inside the caps, a round that shrinks
    nothing, or a solve that ends without proof stops the search."""
    assert res.dims is not None
    for _ in range(rounds):
        if budget.spent or len(res.calls) >= max_calls:
            return
        found = _volume_round(scene, res, _volume_caps(scene, res.dims, VOLUME_CAP), 1.0, budget)
        if found is None:
            return
        status, dims, p, at_cap = found
        if _volume(dims) >= _volume(res.dims) - 1e-12:
            return
        res.dims, res.plan = dims, p
        res.density = scene.item_volume / _volume(dims)
        if status is not Status.OPTIMAL or not at_cap:
            return


def reversed_preferences(scene: Scene, plan: Plan) -> int:
    """Weighted number of soft preferences the plan reverses (upper item below lower item
    with overlapping footprints)."""
    from ipack.metrics.consistency import overlap_pairs

    stacked = set(overlap_pairs(plan))
    return sum(c.weight for c in scene.constraints.prefer_below if (c.upper, c.lower) in stacked)


def _honour_preferences(scene: Scene, res: MinBoxResult, budget: _Budget, growth: float, free: bool) -> None:
    """If the plan reverses soft preferences, look for the smallest box of at most
    ``1 + growth`` times the volume in which none is reversed (one CP-SAT min-volume solve with
    the preferences hard; each side may grow by ``1 + growth``, or by ``VOLUME_CAP`` for the
    free shape); keep it if found."""
    assert res.dims is not None and res.plan is not None
    if growth <= 0 or budget.spent or reversed_preferences(scene, res.plan) == 0:
        return
    side = max(1 + growth, VOLUME_CAP) if free else 1 + growth
    found = _volume_round(
        scene, res, _volume_caps(scene, res.dims, side, 1 + growth), 1 + growth, budget, keep_preferences=True
    )
    if found is None:
        return
    _, dims, p, _ = found
    more = _volume(dims) / _volume(res.dims) - 1
    res.dims, res.plan = dims, p
    res.density = scene.item_volume / _volume(dims)
    change = f"volume {more:+.1%}" if abs(more) >= 5e-4 else "same volume"
    _note(res, f"box changed to honour the soft stacking preferences ({change})")


def _polish(scene: Scene, res: MinBoxResult, name: str, budget: _Budget, cap: float | None = None) -> None:
    """Re-plan the final box with the scene's own objective (items kept low), seeded with the
    layout found; the search's feasibility plan stays if this finds nothing better. With a
    ``cap`` (seconds; None: a full call's limit) only a proven optimum replaces it, so the
    outcome does not depend on how far a capped solve got under the machine's load."""
    assert res.dims is not None and res.plan is not None
    if scene.settings.objective == "none" or budget.spent:
        return
    hint = _as_hint(scene, res.plan)
    limit = budget.limit() if cap is None else min(cap, budget.limit())
    p = _plan_box(scene, res.dims, name, limit, hint, feasibility=False)
    if cap is not None and p.status is not Status.OPTIMAL:
        return
    if p.status.has_solution:
        res.plan = p


def lower_bound(scene: Scene, fam: _Family) -> float:
    """Smallest ``a`` passing the volume bound and the largest-item bound (bisection)."""
    need = sum(it.box_volume for it in scene.items)

    def ok(a: float) -> bool:
        d = fam.dims(a)
        return _volume(d) >= need and _fits_alone(scene, d)

    lo, hi = 0.0, 1.0
    while not ok(hi):
        hi *= 2
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi


#: Largest side (metres) the search tries.
MAX_SIDE = 64.0


def minbox(
    scene: Scene,
    solver: str | None = None,
    shape: BoxShape | str = BoxShape.PAPER,
    protocol: Protocol | str = Protocol.IPACK,
    tol: float = 0.002,
    ref: Vec3 | None = None,
    time_limit: float | None = None,
    max_calls: int = 80,
    check: Callable[[Scene], Plan] | None = None,
    hints: bool = True,
    prefer_growth: float = 0.0,
    budget: float | None = None,
    candidates: bool = True,
) -> MinBoxResult:
    """Search the smallest box of a family that holds every item (see module docstring).

    ``check`` replaces the planner as the feasibility oracle (e.g. an external packer); it
    gets the scene with one candidate container and returns a Plan. With ``hints`` the ipack
    protocol seeds each solve with the last feasible layout. ``prefer_growth`` > 0 (ipack
    protocol, cpsat): when the smallest box's plan reverses soft ``prefer_below``
    preferences, accept a box of up to that much more volume in which none is reversed.
    ``budget`` (seconds) bounds the whole search: each call gets at most what is left, and the
    smallest box found when it is spent is returned (``message`` says so). With ``candidates``
    the result is never larger than the smallest of the scene's own containers that holds the
    items (``against_candidates``; not with an external ``check``).
    """
    t0 = time.perf_counter()
    clock = _Budget(scene, time_limit, budget)
    shape, protocol = parse_search(shape, protocol)
    for it in scene.items:
        if max(it.dims) > MAX_SIDE:
            raise SceneError(
                f"item '{it.id}': dims {list(it.dims)} m exceed the largest box the "
                f"search considers ({MAX_SIDE:g} m per side); check the units"
            )
    if shape is BoxShape.PROPORTIONAL and ref is None:
        ref = scene.containers[0].dims
    free = shape is BoxShape.FREE
    fast = protocol is Protocol.IPACK  # feasibility-only checks, then one polishing solve
    fam = _Family(scene, BoxShape.PAPER if free else shape, ref)
    name = solver or scene.settings.solver
    lb = lower_bound(scene, fam)
    res = MinBoxResult(
        shape=shape,
        protocol=protocol,
        solver=name,
        lower_bound_dims=fam.dims(lb),
        lower_bound_volume=_volume(fam.dims(lb)),
    )
    hi: float | None = None  # smallest feasible a
    lo: float | None = None  # largest infeasible a
    lo_proven = False
    if protocol is Protocol.IPACK:
        lo = lb * (1 - 1e-9)
        lo_proven = True
    a = fam.start() if lo is None else max(fam.start(), 2 * lb) if lb >= fam.start() else fam.start()
    prev_density: float | None = None
    hint: Solution | None = None
    while len(res.calls) < max_calls:
        if clock.spent:
            break
        d = fam.dims(a)
        tc = time.perf_counter()
        if not _fits_alone(scene, d):
            status, p, solved, why = Status.INFEASIBLE, None, False, "largest-item"
        elif check is None:
            status, p, solved, why = settle_box(scene, d, name, clock.limit(), hint if hints else None)
            if p is not None:
                hint = _as_hint(scene, p)
        else:
            p = _plan_box(scene, d, name, clock.limit(), None, check, feasibility=fast)
            status, solved, why = p.status, True, "check"
        res.calls.append(
            MinBoxCall(dims=d, status=status, seconds=time.perf_counter() - tc, solved=solved, decided_by=why)
        )
        stop = False
        if status.has_solution:
            dens = scene.item_volume / _volume(d)
            if hi is None or a < hi:
                hi, res.plan, res.dims, res.density = a, p, d, dens
            if (
                protocol is Protocol.PAPER
                and prev_density is not None
                and abs(dens - prev_density) < PAPER_DENSITY_STOP
            ):
                stop = True
            prev_density = dens
        elif lo is None or a > lo:
            lo, lo_proven = a, status is Status.INFEASIBLE
        if stop:
            break
        if hi is None:
            if a > MAX_SIDE:
                res.message = f"no feasible box found up to {MAX_SIDE:g} m"
                break
            a *= 2
        elif lo is None:
            a /= 2
        else:
            dh, dl = fam.dims(hi), fam.dims(lo)
            if max(dh[k] - dl[k] for k in range(3)) <= tol:
                break
            a = (lo + hi) / 2
    else:
        res.message = f"stopped after {max_calls} calls"
    from ipack.solve.registry import capable

    volume_solves = name in capable("min_volume")  # one solve minimises the box volume
    if free and res.dims is not None:
        if protocol is Protocol.IPACK and check is None and volume_solves:
            _shrink_volume(scene, res, clock, max_calls)
        else:
            _shrink_sides(scene, res, name, clock, tol, max_calls, check, fast)
    if check is None and res.plan is not None and res.dims is not None:
        _polish(scene, res, name, clock, None if fast else PAPER_POLISH_S)
        if volume_solves and scene.constraints.prefer_below and prefer_growth > 0:
            before = res.dims
            _honour_preferences(scene, res, clock, prefer_growth, free)
            if res.dims != before:
                _polish(scene, res, name, clock)
    if clock.spent:
        _note(res, f"search budget of {budget:g} s spent")
    res.solver_calls = sum(c.solved for c in res.calls)
    res.total_s = time.perf_counter() - t0
    solve_times = [c.seconds for c in res.calls if c.solved]
    res.per_call_s = sum(solve_times) / len(solve_times) if solve_times else 0.0
    if lo is not None:
        res.infeasible_below = fam.dims(lo)
        res.infeasible_below_proven = lo_proven
    if res.dims is not None:
        res.gap = _volume(res.dims) / res.lower_bound_volume - 1
    if candidates and check is None:
        against_candidates(scene, res, clock.limit())
    _carry_container(scene, res)
    return res


#: What each family searches, in words (printed by ``ipack minbox``).
FAMILIES = {
    BoxShape.PAPER: "paper family (max(a, largest item + 5 mm + 2 x padding), a, a)",
    BoxShape.CUBE: "cube family (a, a, a)",
    BoxShape.PROPORTIONAL: "proportional family (the first candidate's proportions, scaled)",
    BoxShape.FREE: "free shape (every side on its own, from the paper family's box)",
}


def against_candidates(scene: Scene, res: MinBoxResult, time_limit: float | None = None) -> MinBoxResult:
    """Never worse than the scene's own boxes: the smallest candidate (by volume) that holds the
    items and is smaller than the box found replaces it, and the message says so."""
    found = _volume(res.dims) if res.dims is not None else float("inf")
    for c in sorted(scene.containers, key=lambda c: c.volume):
        if c.volume >= found:
            break
        tc = time.perf_counter()
        try:
            p = plan_scene(scene.with_containers([c]), res.solver, time_limit, explain=False)
        except ItemFitError:
            continue
        dt = time.perf_counter() - tc
        res.calls.append(MinBoxCall(dims=c.dims, status=p.status, seconds=dt, solved=True))
        res.solver_calls += 1
        res.total_s += dt
        res.per_call_s = sum(k.seconds for k in res.calls if k.solved) / res.solver_calls
        if p.status.has_solution:
            mm = " x ".join(f"{v * 1000:.0f}" for v in c.dims)
            was = f"{found * 1000:.1f} L" if res.dims is not None else "no box"
            res.dims, res.plan, res.density = c.dims, p, scene.item_volume / c.volume
            res.gap = c.volume / res.lower_bound_volume - 1
            _note(
                res,
                f"the scene's own candidate '{c.id}' ({mm} mm, {c.volume * 1000:.1f} L) is smaller "
                f"than the best box of the {FAMILIES[res.shape]} ({was}): returned it",
            )
            break
    return res


def _carry_container(scene: Scene, res: MinBoxResult) -> None:
    """The plan of a box the scene does not list carries that box (so ``validate`` accepts it)."""
    p = res.plan
    if p is None or p.container_id is None or p.container_dims is None or p.container is not None:
        return
    if p.container_id not in {c.id for c in scene.containers}:
        res.plan = p.model_copy(update={"container": Container(id=p.container_id, dims=p.container_dims)})
