"""``plan(scene)``: reduce, seed with the heuristic, solve, explain infeasibility, validate."""

from __future__ import annotations

import time
from collections.abc import Sequence

from ipack.errors import SceneError, short
from ipack.model import Constraint, Item, Objective, Placement, Plan, Scene, Shape, Status, Timings
from ipack.model.orientation import placed_dims, quat_wxyz
from ipack.solve.base import Solution, SolverBackend, SolveResult
from ipack.solve.greedy import greedy_search
from ipack.solve.problem import Problem, build_problem
from ipack.solve.registry import backend_for, get_backend
from ipack.verify import check

#: Least time (s) worth handing to a backend; with less left the heuristic layout is returned.
MIN_SOLVE_S = 0.05
#: Least time (s) the heuristic gets, however little of the limit is left: a tiny limit still
#: returns a layout for a small scene (the answer then comes this much after the limit).
MIN_HEURISTIC_S = 0.5
#: Seconds per item that turning a layout into a plan takes after the heuristic (placements,
#: poses: 0.3-0.5 s for 10,000 items on the loaded 2-core machine); a large scene's heuristic
#: stops that much before the limit.
PLAN_S_PER_ITEM = 5e-5
#: Items per scene ipack plans. Every stage counts against the time limit: the knowledge
#: constraints are stated between classes of items beyond 300 items (one per pair of distinct
#: products, not per item pair), the heuristic and the validator index items in space and
#: read classes by membership. Measured (``ipack bench robustness``): see the README.
MAX_ITEMS = 10_000
#: Items beyond which plan() skips the exact backend and returns the heuristic layout: CP-SAT
#: held a 2 s and a 5 s limit at 50 items (2.13 s, 5.15 s) but took 3.9 s for 2 s at 80 items
#: and 6.5 s for 5 s at 100, and found no packing for these scenes in any of those runs.
EXACT_MAX_ITEMS = 50


def check_time_limit(seconds: float | None) -> None:
    """Raise SceneError unless ``seconds`` (a time-limit override) is None or in (0, 10^6]."""
    if seconds is None:
        return
    if isinstance(seconds, bool) or not isinstance(seconds, int | float) or not 0 < seconds <= 1e6:
        raise SceneError(f"time limit: must be a finite number of seconds in (0, 10^6], got {short(seconds)}")


def check_size(scene: Scene) -> None:
    """Raise SceneError when ``scene`` has more items than ipack supports (``MAX_ITEMS``)."""
    n = len(scene.items)
    if n > MAX_ITEMS:
        raise SceneError(
            f"scene '{short(scene.name)}' has {n:,} items; ipack supports at most {MAX_ITEMS:,} items per "
            f"scene: the heuristic packs {MAX_ITEMS:,} within a few seconds, more would not keep a "
            "time limit; split the order over several boxes"
        )


def _r(v: float) -> float:
    return round(v, 9) + 0.0


def ordered_placements(
    scene: Scene, container_id: str, rows: Sequence[tuple[str, tuple[float, ...], tuple[float, ...], int]]
) -> tuple[Placement, ...]:
    """Placements from ``(item_id, min corner, placed dims, orientation)`` rows, in placement
    order (ascending z, then y, then x), with centre, pose, shape and cylinder axis (worked
    out once per orientation of each distinct item: copies share them)."""
    ordered = sorted(rows, key=lambda r: (r[1][2], r[1][1], r[1][0]))
    items = {it.id: it for it in scene.items}
    quats = {k: quat_wxyz(k) for k in {r[3] for r in rows}}
    pose: dict[tuple[object, ...], tuple[Shape, int | None]] = {}

    def shape_axis(it: Item, k: int) -> tuple[Shape, int | None]:
        # what Item.resolved_shape and placed_axis read (the knowledge base matches name or id)
        key = (it.shape, it.name or it.id, it.dims, it.cylinder_axis, k)
        if key not in pose:
            pose[key] = (it.resolved_shape, it.placed_axis(k))
        return pose[key]

    out = []
    for step, (iid, pos, dims, k) in enumerate(ordered):
        shape, axis = shape_axis(items[iid], k)
        out.append(
            Placement(
                item_id=iid,
                container_id=container_id,
                position=pos,
                dims=dims,
                orientation=k,
                center=tuple(_r(pos[a] + dims[a] / 2) for a in range(3)),
                quat_wxyz=quats[k],
                order=step,
                shape=shape,
                cylinder_axis=axis,
            )
        )
    return tuple(out)


def solution_to_plan(scene: Scene, prob: Problem, res: SolveResult, solver: str) -> Plan:
    """Turn a grid solution into metric placements with poses and a placement order."""
    sol = res.solution
    assert sol is not None
    box = scene.container(sol.box_id)
    g = prob.grid
    rows = []
    for i, it in enumerate(scene.items):
        k, (gx, gy, gz) = sol.layout[i]
        pos = (_r(gx * g), _r(gy * g), _r(gz * g))
        dims = placed_dims(it.dims, k)
        rows.append((it.id, pos, dims, k))
    placements = ordered_placements(scene, box.id, rows)
    return Plan(
        scene_name=scene.name,
        status=res.status,
        solver=solver,
        container_id=box.id,
        container_dims=box.dims,
        placements=placements,
        objective=Objective(
            container_cost=box.effective_cost, sum_z=_r(sum(p.position[2] for p in placements))
        ),
        constraints=scene.constraints,
        message=res.message,
    )


def explain_infeasible(
    scene: Scene, prob: Problem, seconds: float, solver: str | None = None
) -> tuple[list[Constraint], str]:
    """A small set of scene constraints that cannot hold together in the largest container,
    found by a backend that explains conflicts (``solver`` if it does; CP-SAT: assumption
    cores shrunk by deletion filtering)."""
    explainer = backend_for("explain_conflicts", solver)
    if explainer is None or not prob.boxes:
        return [], "no conflict analysis available (no installed solver explains conflicts)"
    box = max(prob.boxes, key=lambda b: b.dims[0] * b.dims[1] * b.dims[2])
    keys = explainer.conflict(prob, box, seconds)
    if keys is None:
        return [], "conflict analysis did not finish within the time limit"
    if not keys:
        return [], (
            f"the items do not fit into '{box.id}' even without constraints"
            if scene.constraints.n_hard
            else "the items do not fit together"
        )
    stack_pairs = {prob.no_stack[k] for kind, k in keys if kind == "stack"}
    contact_pairs = {prob.no_contact[k][:2] for kind, k in keys if kind == "contact"}
    idx = {it.id: n for n, it in enumerate(prob.items)}
    found: list[Constraint] = [
        c for c in scene.constraints.no_stack_on if (idx[c.bottom], idx[c.top]) in stack_pairs
    ]
    found += [
        c
        for c in scene.constraints.no_contact
        if (min(idx[c.a], idx[c.b]), max(idx[c.a], idx[c.b])) in contact_pairs
    ]
    return found, f"these constraints cannot all hold in '{box.id}' (the largest container)"


def _exact(
    backend: SolverBackend, prob: Problem, limit: float, t0: float, hint: Solution | None
) -> SolveResult:
    """The backend's solve with what is left of ``limit`` once every earlier stage (reduction,
    heuristic) is counted; nothing left: ``unknown`` at once (deterministic runs use the whole
    budget: their limit is work, not the clock)."""
    if prob.scene.settings.deterministic:
        return backend.solve(prob, limit, hint)
    spent = time.perf_counter() - t0
    left = limit - spent
    if left < MIN_SOLVE_S:
        return SolveResult(
            Status.UNKNOWN,
            message=f"the {limit:g} s time limit was spent before the solve "
            f"(reduction and heuristic took {spent:.2f} s)",
        )
    return backend.solve(prob, left, hint)


def keep_heuristic(res: SolveResult, hint: Solution, name: str, stage: str) -> tuple[SolveResult, str]:
    """When the backend returns no packing but the heuristic (or a given hint) has one, keep
    that layout as ``feasible`` (it is validated like any plan) and say which stage found it."""
    why = res.message or (
        "found no packing within the time limit"
        if res.status is not Status.INFEASIBLE
        else "reported infeasible, contradicted by the heuristic layout"
    )
    msg = f"{name} {why}; returning the {stage} layout"
    return SolveResult(Status.FEASIBLE, hint, msg, res.per_box, res.calls), stage


def plan(
    scene: Scene,
    solver: str | None = None,
    time_limit: float | None = None,
    hint: Solution | None = None,
    explain: bool = True,
) -> Plan:
    """Plan ``scene`` with backend ``solver`` (default: the scene's setting).

    Every returned plan with a solution has passed ``ipack.verify``; infeasible plans list a
    small conflicting set of constraints when one exists.
    """
    t0 = time.perf_counter()
    check_size(scene)
    check_time_limit(time_limit)
    name = solver or scene.settings.solver
    limit = time_limit if time_limit is not None else scene.settings.time_limit
    backend = get_backend(name)
    large = name != "greedy" and len(scene.items) > EXACT_MAX_ITEMS
    # the exact backends read item pairs: class constraints become the pairs they stand for
    # (small scenes only); the heuristic and the validator read classes as they are
    solved = scene if name == "greedy" or large else scene.with_constraints(scene.constraints.expanded())
    prob = build_problem(solved)
    th = time.perf_counter()
    given_hint = hint is not None
    stopped = ""
    if hint is None and (backend.capabilities.hints or large):
        now = time.perf_counter()
        end = t0 + limit - (PLAN_S_PER_ITEM * prob.n if large else 0.0)  # leave time to write the plan
        deadline = None if scene.settings.deterministic else max(end, now + MIN_HEURISTIC_S)
        found = greedy_search(prob, deadline)
        hint, stopped = found.solution, found.stopped
    heuristic_s = time.perf_counter() - th
    ts = time.perf_counter()
    if large:
        res = SolveResult(
            Status.UNKNOWN,
            message=f"skipped: {prob.n:,} items are more than the {EXACT_MAX_ITEMS} for which its model "
            "is built and solved within a time limit (heuristic only)",
        )
    else:
        res = _exact(backend, prob, limit, t0, hint)
    if stopped:
        res.message = f"{res.message}; {stopped}" if res.message else stopped
    solve_s = time.perf_counter() - ts
    found_by = name
    if res.solution is None and hint is not None:
        res, found_by = keep_heuristic(res, hint, name, "hint" if given_hint else "greedy")
    if res.solution is not None:
        out = solution_to_plan(scene, prob, res, name)
        if prob.prefer and not backend.capabilities.soft_preferences:
            note = f"solver '{name}' ignores soft preferences ({len(prob.prefer)} prefer_below)"
            out.message = f"{out.message}; {note}" if out.message else note
    else:
        conflict: list[Constraint] = []
        msg = res.message or (
            "no packing exists"
            if res.status is Status.INFEASIBLE
            else "no packing found within the time limit"
        )
        if res.status is Status.INFEASIBLE and explain:
            conflict, why = explain_infeasible(solved, prob, max(1.0, limit), name)
            msg = f"{msg}; {why}"
        out = Plan(
            scene_name=scene.name,
            status=res.status,
            solver=name,
            constraints=scene.constraints,
            message=msg,
            conflict=tuple(c.describe() for c in conflict),
        )
    tv = time.perf_counter()
    out.found_by = found_by if out.status.has_solution else ""
    out = check(scene, out)
    validate_s = time.perf_counter() - tv
    out.timings = Timings(
        total_s=time.perf_counter() - t0, heuristic_s=heuristic_s, solve_s=solve_s, validate_s=validate_s
    )
    return out
