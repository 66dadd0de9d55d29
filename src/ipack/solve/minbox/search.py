"""The smallest-box search itself: bracket and bisect ``a`` along a family, refine the box
found, and never return a box larger than the scene's own candidates."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from ipack.errors import SceneError
from ipack.model import Container, Plan, Scene, Status
from ipack.solve.base import Solution
from ipack.solve.cpsat import CheckModels
from ipack.solve.minbox.checks import _as_hint, _plan_box, settle_box
from ipack.solve.minbox.family import _Budget, _Family, _fits_alone, _volume, lower_bound
from ipack.solve.minbox.refine import _honour_preferences, _polish, _shrink_sides, _shrink_volume
from ipack.solve.minbox.result import (
    FAMILIES,
    BoxShape,
    MinBoxCall,
    MinBoxResult,
    Protocol,
    _note,
    parse_search,
)
from ipack.solve.problem import to_grid_down
from ipack.typed import Vec3
from ipack.verify import check as check_plan

PAPER_DENSITY_STOP = 0.01
#: seconds the paper protocol's final re-plan with the scene's objective may take (its checks
#: only ask whether the items fit); only a proven optimum replaces the feasibility plan
PAPER_POLISH_S = 1.0
#: with CP-SAT, the paper protocol's final re-plan is stopped by work instead: this many
#: deterministic seconds (about 0.1 to 0.4 s on the shared 2-core machine), and its best plan
#: is kept, proven optimal or not (the same plan on any machine). The 1 s cap above ran to its
#: end on about half the bench scenes, whose plan was then discarded.
PAPER_POLISH_WORK = 0.05
#: A search under a budget (``--budget``) of at least this many items checks its boxes as a
#: race against the clock: every CP-SAT check starts with ``BUDGET_FIRST_STAGE`` deterministic
#: seconds without presolve, and a check that needed presolve does not make the later ones start
#: with it (``CheckModels.stay_staged``). At 30 items presolve alone takes about 0.45 s of a
#: 0.7-1 s feasible check near the smallest box; without it the same checks took 0.15-0.6 s.
BUDGET_FAST_ITEMS = 20
BUDGET_FIRST_STAGE = 0.3
#: first step of the descent below the smallest box with what a budget has left
#: (``_Search.descend``), as a share of ``a``
DESCENT_STEP = 0.01
#: seconds of a budget the descent leaves for the final re-plan (at 30 items about 0.3 s)
DESCENT_RESERVE = 0.35
#: Largest side (metres) the search tries.
MAX_SIDE = 64.0


@dataclass
class _Search:
    """The fixed settings of one search and its bracket on ``a`` as it narrows."""

    scene: Scene
    res: MinBoxResult
    fam: _Family
    name: str
    clock: _Budget
    protocol: Protocol
    tol: float
    max_calls: int
    check: Callable[[Scene], Plan] | None
    hints: bool
    hi: float | None = None  # smallest feasible a
    lo: float | None = None  # largest infeasible a
    lo_proven: bool = False
    prev_density: float | None = None
    hint: Solution | None = None
    #: one CP-SAT model for every box check of this search (``CheckModels``)
    models: CheckModels = field(default_factory=CheckModels)

    @property
    def fast(self) -> bool:
        """Feasibility-only checks, then one polishing solve (the ipack protocol)."""
        return self.protocol is Protocol.IPACK

    def calls_left(self, a: float) -> int:
        """About how many box checks the search still makes from ``a``: each check halves the
        bracket on ``a`` until its boxes differ by ``tol`` (before there is a bracket: as
        many as bisecting from nothing to the box at ``a``). A search budget is shared out
        over them (``_Budget.limit``)."""
        if self.hi is not None and self.lo is not None:
            dh, dl = sorted(self.fam.dims(self.hi)), sorted(self.fam.dims(self.lo))
            span = max(dh[k] - dl[k] for k in range(3))
        else:
            span = max(self.fam.dims(a))
        return max(1, math.ceil(math.log2(max(span, self.tol) / self.tol)))

    def settle(self, d: Vec3, share: int = 1) -> tuple[Status, Plan | None, bool, str]:
        """Does every item fit a box of ``d``? (status, plan, whether a solver ran, what
        decided). ``share``: the calls left to pay for from a search budget (``calls_left``)."""
        if not _fits_alone(self.scene, d):
            return Status.INFEASIBLE, None, False, "largest-item"
        if self.check is None:
            g = self.scene.settings.grid
            self.models.cover((to_grid_down(d[0], g), to_grid_down(d[1], g), to_grid_down(d[2], g)))
            hint = self.hint if self.hints else None
            status, p, solved, why = settle_box(
                self.scene, d, self.name, self.clock.limit(share), hint, self.models
            )
            if p is not None:
                self.hint = _as_hint(self.scene, p)
            return status, p, solved, why
        limit = self.clock.limit(share)
        p = _plan_box(self.scene, d, self.name, limit, None, self.check, feasibility=self.fast)
        return p.status, p, True, "check"

    def ask(self, d: Vec3, share: int = 1) -> tuple[Status, Plan | None]:
        """``settle`` a box of ``d`` and record the call (its time, whether a solver ran and
        what decided) in the result; returns (status, plan)."""
        tc = time.perf_counter()
        status, p, solved, why = self.settle(d, share)
        dt = time.perf_counter() - tc
        self.res.calls.append(MinBoxCall(dims=d, status=status, seconds=dt, solved=solved, decided_by=why))
        return status, p

    def record(self, a: float, d: Vec3, status: Status, p: Plan | None) -> bool:
        """Narrow the bracket with the outcome at ``a``; True: the paper protocol's density stop."""
        if not status.has_solution:
            if self.lo is None or a > self.lo:
                self.lo, self.lo_proven = a, status is Status.INFEASIBLE
            return False
        dens = self.scene.item_volume / _volume(d)
        if self.hi is None or a < self.hi:
            self.hi = a
            self.res.plan, self.res.dims, self.res.density = p, d, dens
        stop = (
            self.protocol is Protocol.PAPER
            and self.prev_density is not None
            and abs(dens - self.prev_density) < PAPER_DENSITY_STOP
        )
        self.prev_density = dens
        return stop

    def next_a(self, a: float) -> float | None:
        """The next ``a`` to try: double until feasible, halve until infeasible, then bisect
        (None: converged to ``tol``, or no feasible box up to ``MAX_SIDE``)."""
        if self.hi is None:
            return a * 2  # ``run`` stops once a side would exceed MAX_SIDE
        if self.lo is None:
            return a / 2
        # sorted: a paper-family box may stand on its end at one a and lie at the other
        dh, dl = sorted(self.fam.dims(self.hi)), sorted(self.fam.dims(self.lo))
        if max(dh[k] - dl[k] for k in range(3)) <= self.tol:
            return None
        return (self.lo + self.hi) / 2

    def run(self, a: float) -> None:
        """Check boxes along the family from ``a`` until the bracket converges or a limit stops it."""
        res = self.res
        while len(res.calls) < self.max_calls:
            if self.clock.spent:
                return
            d = self.fam.dims(a)
            if max(d) > MAX_SIDE:
                side = " x ".join(f"{v:.3g}" for v in d)
                self.res.message = (
                    f"no feasible box found up to {MAX_SIDE:g} m per side (the next box of this "
                    f"shape would be {side} m)"
                )
                return
            share = self.calls_left(a) if self.clock.total is not None else 1
            status, p = self.ask(d, share)
            up = None if status.has_solution else self.fam.turned(a, d)
            if up is not None and len(res.calls) < self.max_calls and not self.clock.spent:
                s2, p2 = self.ask(up, share)
                if s2.has_solution or s2 is not Status.INFEASIBLE:
                    d, status, p = up, s2, p2
            if self.record(a, d, status, p):
                return
            nxt = self.next_a(a)
            if nxt is None:
                return
            a = nxt
        res.message = f"stopped after {self.max_calls} calls"

    def descend(self) -> bool:
        """A search budget that is not spent when the bracket closed, or when the paper
        protocol's density stop ended the search, goes on boxes below the smallest found: steps
        of ``DESCENT_STEP`` of ``a``, doubled after a packing and halved after none, never at or
        below a box proven empty, each check seeded with the last plan (the final re-plan, kept
        low, before the first) and given half of what is left, until ``DESCENT_RESERVE`` seconds
        are left for the final re-plan of the new box. True: a smaller box was found."""
        res, clock = self.res, self.clock
        if clock.total is None or self.check is not None or self.hi is None or res.plan is None:
            return False
        self.hint = _as_hint(self.scene, res.plan)
        step, found = DESCENT_STEP * self.hi, False
        while len(res.calls) < self.max_calls and clock.left() > DESCENT_RESERVE and step >= self.tol / 2:
            a = self.hi - step
            if self.lo is not None and self.lo_proven and a <= self.lo:
                step /= 2
                continue
            d = self.fam.dims(a)
            status, p = self.ask(d, 2)
            if status.has_solution:
                self.hi, found = a, True
                res.plan, res.dims, res.density = p, d, self.scene.item_volume / _volume(d)
                step *= 2
            else:
                if status is Status.INFEASIBLE and (self.lo is None or a > self.lo):
                    self.lo, self.lo_proven = a, True
                step /= 2
        return found

    def refine(self, free: bool, prefer_growth: float) -> None:
        """Shrink every side of a free box on its own, polish the final box with the scene's
        objective and (CP-SAT) look for a box that honours the soft preferences."""
        from ipack.solve.registry import capable

        scene, res, name, clock = self.scene, self.res, self.name, self.clock
        volume_solves = name in capable("min_volume")  # one solve minimises the box volume
        if free and res.dims is not None:
            if self.fast and self.check is None and volume_solves:
                _shrink_volume(scene, res, clock, self.max_calls)
            else:
                _shrink_sides(scene, res, name, clock, self.tol, self.max_calls, self.check, self.fast)
        if self.check is None and res.plan is not None and res.dims is not None:
            self.polish()
            # the ipack protocol's step only: its min-volume solve leaves the box family, so
            # under the paper protocol it would return a box that is not the authors'
            if prefer_growth > 0 and not self.fast:
                _note(
                    res,
                    "preference growth applies to the ipack protocol only: "
                    "the paper protocol keeps its box family",
                )
            elif volume_solves and scene.constraints.prefer_below and prefer_growth > 0:
                before = res.dims
                _honour_preferences(scene, res, clock, prefer_growth, free)
                if res.dims != before:
                    _polish(scene, res, name, clock)

    def polish(self) -> None:
        """Re-plan the box found with the scene's objective, as this protocol does it."""
        if self.fast:
            _polish(self.scene, self.res, self.name, self.clock)
        else:
            _polish(
                self.scene,
                self.res,
                self.name,
                self.clock,
                PAPER_POLISH_S,
                PAPER_POLISH_WORK,
                self.models if self.check is None else None,
            )

    def summarise(self, t0: float) -> None:
        """Call counts, times, the proven infeasible box below and the gap to the lower bound."""
        res = self.res
        res.solver_calls = sum(c.solved for c in res.calls)
        res.total_s = time.perf_counter() - t0
        solve_times = [c.seconds for c in res.calls if c.solved]
        res.per_call_s = sum(solve_times) / len(solve_times) if solve_times else 0.0
        if self.lo is not None:
            res.infeasible_below = self.fam.dims(self.lo)
            res.infeasible_below_proven = self.lo_proven
        if res.dims is not None:
            res.gap = _volume(res.dims) / res.lower_bound_volume - 1


def _check_item_sides(scene: Scene) -> None:
    """An item longer than ``MAX_SIDE`` is an error naming it (most likely wrong units)."""
    for it in scene.items:
        if max(it.dims) > MAX_SIDE:
            raise SceneError(
                f"item '{it.id}': dims {list(it.dims)} m exceed the largest box the "
                f"search considers ({MAX_SIDE:g} m per side); check the units"
            )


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
    """Search the smallest box of a family that holds every item (see ``ipack.solve.minbox``).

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
    _check_item_sides(scene)
    if shape is BoxShape.PROPORTIONAL and ref is None:
        ref = scene.containers[0].dims
    free = shape is BoxShape.FREE
    fam = _Family(scene, BoxShape.PAPER if free else shape, ref)
    name = solver or scene.settings.solver
    lb = lower_bound(scene, fam)
    lb_dims = fam.dims(lb)
    res = MinBoxResult(
        shape=shape,
        protocol=protocol,
        solver=name,
        lower_bound_dims=lb_dims,
        lower_bound_volume=_volume(lb_dims),
    )
    s = _Search(scene, res, fam, name, clock, protocol, tol, max_calls, check, hints)
    s.models.build_by = clock.deadline
    if budget and len(scene.items) >= BUDGET_FAST_ITEMS:
        s.models.first_stage, s.models.stay_staged = BUDGET_FIRST_STAGE, True
    if protocol is Protocol.IPACK:
        s.lo, s.lo_proven = lb * (1 - 1e-9), True
    a = fam.start() if s.lo is None else max(fam.start(), 2 * lb) if lb >= fam.start() else fam.start()
    s.run(a)
    s.refine(free, prefer_growth)
    if not free and s.descend():
        s.polish()
    if clock.spent:
        _note(res, f"search budget of {budget:g} s spent")
    s.summarise(t0)
    if candidates and check is None:
        against_candidates(scene, res, clock.limit(), s.polish)
    _carry_container(scene, res)
    return res


def against_candidates(
    scene: Scene,
    res: MinBoxResult,
    time_limit: float | None = None,
    polish: Callable[[], None] | None = None,
) -> MinBoxResult:
    """Never worse than the scene's own boxes: the smallest candidate (by volume) that holds the
    items and is smaller than the box found replaces it, and the message says so. A candidate
    is decided as the search decides a box (``settle_box``: cheap proofs, heuristics, one
    feasibility solve), so soft preferences never change which box is returned; ``polish``
    (the search's own final re-plan of ``res``) then gives the winner's plan the scene's
    objective."""
    found = _volume(res.dims) if res.dims is not None else float("inf")
    limit = time_limit if time_limit is not None else scene.settings.time_limit
    for c in sorted(scene.containers, key=lambda c: c.volume):
        if c.volume >= found:
            break
        if not _fits_alone(scene, c.dims):
            continue
        tc = time.perf_counter()
        status, p, solved, why = settle_box(scene, c.dims, res.solver, limit)
        dt = time.perf_counter() - tc
        res.calls.append(MinBoxCall(dims=c.dims, status=status, seconds=dt, solved=solved, decided_by=why))
        res.solver_calls += solved
        res.total_s += dt
        if res.solver_calls:
            res.per_call_s = sum(k.seconds for k in res.calls if k.solved) / res.solver_calls
        if p is None:
            continue
        mm = " x ".join(f"{v * 1000:.0f}" for v in c.dims)
        was = f"{found * 1000:.1f} L" if res.dims is not None else "no box"
        res.dims, res.plan, res.density = c.dims, p, scene.item_volume / c.volume
        res.gap = c.volume / res.lower_bound_volume - 1
        if polish is not None:
            polish()
        assert res.plan is not None
        # the plan of the search's box, in the candidate itself (its id), checked again
        moved = tuple(q.model_copy(update={"container_id": c.id}) for q in res.plan.placements)
        own = res.plan.model_copy(
            update={"container_id": c.id, "container_dims": c.dims, "container": None, "placements": moved}
        )
        res.plan = check_plan(scene.with_containers([c]), own)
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
