"""Refinements of the box the family search found: every side on its own (bisection or one
CP-SAT min-volume solve), a box that honours the soft preferences, and the final polish."""

from __future__ import annotations

import time
from collections.abc import Callable

from ipack.errors import ItemFitError
from ipack.model import Container, Plan, Scene, Status
from ipack.solve.api import EXACT_MAX_ITEMS
from ipack.solve.base import Solution
from ipack.solve.cpsat import CheckModels
from ipack.solve.minbox.checks import _as_hint, _grid_problem, _plan_box, _validated_plan
from ipack.solve.minbox.family import _Budget, _fits_alone, _side_floor, _volume
from ipack.solve.minbox.result import MinBoxCall, MinBoxResult, _note
from ipack.solve.problem import Problem, rebox, to_grid_down
from ipack.typed import Vec3

#: In one min-volume round every side of the box found may grow by this factor (the volume
#: may not): wide enough to turn a cube-like box into a flat or a slim one (three 10 cm cubes:
#: from 20 x 20 x 20 cm to a 30 x 10 x 10 cm row; 1.3 stopped at 20 x 20 x 10 cm).
VOLUME_CAP = 2.0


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


def _polish_work(
    scene: Scene, res: MinBoxResult, hint: Solution, work: float, models: CheckModels | None = None
) -> None:
    """The final re-plan as one CP-SAT solve of ``work`` deterministic seconds (one worker,
    no presolve, no LP: ``CpSatBackend.light``) seeded with the search's plan; its best
    packing, validated, replaces that plan unless it is worse by the scene's objective (a
    solve stopped early need not have reached the seed). With ``models`` (the search's shared
    check model) the solve runs on that model, with the objective set for it, instead of a
    model built for the box (bench-solvers seed 0: the build was about a quarter of the
    polish's CPU)."""
    from ipack.solve.cpsat import CpSatBackend

    assert res.dims is not None and res.plan is not None
    det = scene.with_settings(deterministic=True, threads=1)
    backend = CpSatBackend()
    backend.light = True
    out: tuple[Status, Solution | None] | None = None
    if models is not None and models.problem is not None and models.problem_of is scene:
        try:
            prob: Problem | None = rebox(
                models.problem, det.with_containers([Container(id="minbox", dims=res.dims)])
            )
        except ItemFitError:
            return
        assert prob is not None
        out = models.polish(backend, prob, hint, work)
    if out is None:
        prob = _grid_problem(det, res.dims)
        if prob is None:
            return
        got = backend.solve(prob, work, hint)
        out = got.status, got.solution
    if out[1] is not None:
        assert prob is not None
        p = _validated_plan(scene, res.dims, prob, out[0], out[1])
        if _plan_objective(scene, p) <= _plan_objective(scene, res.plan):
            res.plan = p


def _plan_objective(scene: Scene, plan: Plan) -> tuple[float, float]:
    """The scene's objective for a plan: weighted reversed preferences, then the summed heights."""
    return float(reversed_preferences(scene, plan)), sum(q.position[2] for q in plan.placements)


def _polish(
    scene: Scene,
    res: MinBoxResult,
    name: str,
    budget: _Budget,
    cap: float | None = None,
    work: float | None = None,
    models: CheckModels | None = None,
) -> None:
    """Re-plan the final box with the scene's own objective (items kept low), seeded with the
    layout found; the search's feasibility plan stays if this finds nothing better. With
    ``work`` (CP-SAT: deterministic seconds) the solve is stopped by its work, not the clock,
    and its best plan replaces the feasibility plan, proven optimal or not: the same on any
    machine under any load. With a ``cap`` (seconds, other backends) only a proven optimum
    replaces it, so the outcome does not depend on how far a capped solve got. Neither: a full
    call's limit, and any better plan replaces it."""
    assert res.dims is not None and res.plan is not None
    if scene.settings.objective == "none" or budget.spent:
        return
    if _plan_objective(scene, res.plan) == (0.0, 0.0):
        return  # every item on the floor, no preference reversed: no plan is better
    hint = _as_hint(scene, res.plan)
    if work is not None and name == "cpsat":
        # beyond EXACT_MAX_ITEMS the checks ran no CP-SAT (``settle_box``): neither does this
        if len(scene.items) <= EXACT_MAX_ITEMS:
            _polish_work(scene, res, hint, work, models)
        return
    limit = budget.limit() if cap is None else min(cap, budget.limit())
    p = _plan_box(scene, res.dims, name, limit, hint, feasibility=False)
    if cap is not None and p.status is not Status.OPTIMAL:
        return
    if p.status.has_solution:
        res.plan = p
