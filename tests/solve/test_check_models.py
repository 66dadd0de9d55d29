"""One CP-SAT model for a search's box checks (``ipack.solve.cpsat.CheckModels``): the box
sides are variables fixed per check; the verdicts are those of a model built for each box."""

import numpy as np
import pytest

from ipack import Container, Item, Scene
from ipack.errors import ItemFitError
from ipack.model import Shape, Status
from ipack.solve.base import Solution
from ipack.solve.cpsat import CheckModels, CpSatBackend
from ipack.solve.minbox import minbox
from ipack.solve.minbox.checks import _validated_plan
from ipack.solve.problem import build_problem, to_grid_down
from tests.conftest import cubes, independent_check


def _items(rng: np.random.Generator, n: int) -> list[Item]:
    shapes = (Shape.BOX, Shape.CYLINDER, Shape.SPHERE)
    out = []
    for k in range(n):
        shape = shapes[int(rng.integers(0, 3))]
        a, b, c = (float(v) for v in rng.uniform(0.04, 0.1, 3))
        out.append(Item(id=f"i{k}", dims=(a, a, c) if shape is Shape.CYLINDER else (a, b, c), shape=shape))
    return out


def _boxed(sc: Scene, dims: tuple[float, float, float]) -> Scene:
    return sc.with_containers([Container(id="minbox", dims=dims)])


def test_one_shared_model_gives_every_box_the_verdict_of_its_own_model():
    """Seeded scenes (boxes, cans, balls; support and the load-path rule on), each checked in
    a run of boxes, square floors and oblong ones, shrinking as a search does: the shared
    model's verdict is the verdict of a model built for that box, its packings are valid
    plans of that box, and one model served every check of the run."""
    rng = np.random.default_rng(5)
    verdicts: set[Status] = set()
    for trial in range(6):
        items = _items(rng, int(rng.integers(3, 6)))
        top = float(rng.uniform(0.15, 0.2))
        boxes = [(top, top, top)]
        for _ in range(5):
            s = float(rng.uniform(0.1, top))
            boxes.append((s, s, float(rng.uniform(0.09, top))) if rng.random() < 0.5 else (top, s, s))
        models = CheckModels()
        models.cover(tuple(to_grid_down(top, 0.001) for _ in range(3)))  # the search's first box
        for box in boxes:
            sc = Scene(items=items, containers=[Container(id="minbox", dims=box)])
            sc = sc.with_settings(objective="none", support=True)
            try:
                prob = build_problem(sc)
            except ItemFitError:
                continue
            fresh, _ = CpSatBackend().solve_box(prob, prob.boxes[0], 60)
            shared, sol = CpSatBackend().solve_box(prob, prob.boxes[0], 60, shared=models)
            assert fresh is not Status.UNKNOWN and shared is not Status.UNKNOWN
            assert fresh.has_solution == shared.has_solution, (trial, box, fresh, shared)
            verdicts.add(Status.FEASIBLE if shared.has_solution else Status.INFEASIBLE)
            if sol is not None:
                plan = _validated_plan(sc, box, prob, shared, sol)  # raises if invalid
                assert independent_check(sc, plan) == []
        assert models.builds == 1 and models.uses >= 1
    assert verdicts == {Status.FEASIBLE, Status.INFEASIBLE}  # both kinds were compared


def test_a_larger_box_or_another_problem_builds_a_new_model():
    models = CheckModels()
    backend = CpSatBackend()

    def check(n: int, side: float) -> Status:
        sc = _boxed(cubes(n, 0.1, (1, 1, 1), objective="none"), (side, side, side))
        prob = build_problem(sc)
        return backend.solve_box(prob, prob.boxes[0], 30, shared=models)[0]

    assert check(4, 0.2).has_solution and models.builds == 1
    assert check(4, 0.15) is Status.INFEASIBLE and models.builds == 1  # within the first box
    assert check(4, 0.25).has_solution and models.builds == 2  # grew: built for 0.25
    assert check(4, 0.21).has_solution and models.builds == 2
    assert check(3, 0.2).has_solution and models.builds == 3  # other items
    models.cover((400, 400, 400))  # the search asked about a larger box: the next build holds it
    assert check(4, 0.2).has_solution and models.builds == 4
    assert check(4, 0.39).has_solution and models.builds == 4


def test_a_hint_for_the_shared_model_is_used_for_the_box_checked():
    """A hint is given for the box being checked (cleared for the next): a feasible hint in a
    tight box is a packing at once, and the model's solution is valid in that box."""
    sc = _boxed(cubes(8, 0.1, (1, 1, 1), objective="none"), (0.2, 0.2, 0.2))
    prob = build_problem(sc)
    layout = {k: (0, (100.0 * (k % 2), 100.0 * (k // 2 % 2), 100.0 * (k // 4))) for k in range(8)}
    models = CheckModels()
    models.cover((300, 300, 300))
    status, sol = CpSatBackend().solve_box(prob, prob.boxes[0], 30, Solution("minbox", layout), models)
    assert status.has_solution and sol is not None and models.builds == 1
    assert models.model is not None and models.model.box.dims == (300, 300, 300)
    plan = _validated_plan(sc, (0.2, 0.2, 0.2), prob, status, sol)
    assert independent_check(sc, plan) == []


@pytest.mark.parametrize("protocol", ["paper", "ipack"])
def test_a_search_builds_one_model_for_its_checks(protocol, monkeypatch):
    """Six mixed items (support on, one thread): every CP-SAT check of the search uses the one
    model built for the first box the search asked about (no later box is larger)."""
    from ipack.solve import cpsat

    made: list[CheckModels] = []
    real = cpsat.CheckModels.__init__

    def init(self):
        real(self)
        made.append(self)

    monkeypatch.setattr(cpsat.CheckModels, "__init__", init)
    items = _items(np.random.default_rng(4), 6)
    sc = Scene(items=items, containers=[Container(id="c", dims=(1, 1, 1))])
    res = minbox(sc.with_settings(support=True, time_limit=10, threads=1), solver="cpsat", protocol=protocol)
    assert res.plan is not None and res.plan.validated and res.dims is not None
    assert independent_check(_boxed(sc, res.dims), res.plan) == []
    solved = [c for c in res.calls if c.decided_by == "cpsat"]
    assert len(solved) >= 3 and len(made) == 1
    assert made[0].uses == len(solved) and made[0].builds == 1


def test_the_polish_is_skipped_where_the_plan_cannot_improve(monkeypatch):
    """A plan with every item on the floor and no reversed preference is optimal for the
    scene's objective: the final polish solves nothing."""
    from ipack.solve.minbox import refine

    calls: list[object] = []
    monkeypatch.setattr(refine, "_polish_work", lambda *a, **k: calls.append(a))
    sc = cubes(4, 0.1, (1, 1, 1), time_limit=10)
    res = minbox(sc, solver="cpsat", shape="paper", protocol="paper")
    assert res.plan is not None and all(q.position[2] == 0 for q in res.plan.placements)
    assert calls == []
    tall = cubes(8, 0.1, (1, 1, 1), time_limit=10)  # a 0.2 m cube holds them only in two layers
    res = minbox(tall, solver="cpsat", shape="cube", protocol="paper")
    assert res.plan is not None and any(q.position[2] > 0 for q in res.plan.placements)
    assert len(calls) == 1


def test_a_reboxed_problem_is_the_problem_built_for_that_box():
    """A search reduces its items once and re-boxes the problem for each check: the result
    equals ``build_problem`` of the boxed scene (constraints, padding and all), and an item
    that fits the new box in no orientation is the same error."""
    from ipack.errors import ItemFitError
    from ipack.model import Constraints, NoContact, NoStackOn
    from ipack.solve.problem import rebox

    items = _items(np.random.default_rng(2), 5)
    cons = Constraints(
        no_stack_on=(NoStackOn(bottom="i0", top="i1"),), no_contact=(NoContact(a="i2", b="i3", gap=0.01),)
    )
    sc = Scene(items=items, containers=[Container(id="c", dims=(1, 1, 1))], constraints=cons)
    sc = sc.with_settings(padding=0.002, support=True)
    base = build_problem(_boxed(sc, (0.3, 0.3, 0.3)))
    for dims in ((0.2, 0.25, 0.15), (0.31, 0.12, 0.4)):
        assert rebox(base, _boxed(sc, dims)) == build_problem(_boxed(sc, dims))
    with pytest.raises(ItemFitError):
        rebox(base, _boxed(sc, (0.03, 0.03, 0.03)))


@pytest.mark.parametrize("deterministic", [False, True])
def test_a_check_left_undecided_without_presolve_is_solved_with_it(monkeypatch, deterministic):
    """A shared-model check stops without presolve after ``PRESOLVE_AFTER`` deterministic
    seconds and, undecided, is solved again with presolve: with no work allowed before the
    second stage, every check reaches it and still gets the verdict of its own model."""
    from ipack.solve import cpsat

    monkeypatch.setattr(cpsat, "PRESOLVE_AFTER", 0.0)
    rng = np.random.default_rng(5)
    items = _items(rng, 5)
    backend, models = CpSatBackend(), CheckModels()
    models.cover((200, 200, 200))
    verdicts = []
    for side in (0.2, 0.16, 0.13, 0.11, 0.09):
        sc = _boxed(Scene(items=items, containers=[Container(id="c", dims=(1, 1, 1))]), (side, side, side))
        sc = sc.with_settings(objective="none", support=True, deterministic=deterministic, threads=1)
        try:
            prob = build_problem(sc)
        except ItemFitError:
            continue
        if not prob.plausible(prob.boxes[0]):
            continue
        fresh, _ = CpSatBackend().solve_box(prob, prob.boxes[0], 60)
        shared, sol = backend.solve_box(prob, prob.boxes[0], 60, shared=models)
        assert fresh.has_solution == shared.has_solution and shared is not Status.UNKNOWN
        if sol is not None:
            _validated_plan(sc, (side, side, side), prob, shared, sol)
        verdicts.append(shared.has_solution)
    assert backend.staged == len(verdicts) and True in verdicts and False in verdicts


def test_after_a_check_that_needed_presolve_the_search_checks_with_presolve_at_once(monkeypatch):
    """Once a check of a search needed the presolve stage, its later checks skip the stage
    without presolve (they are near that box, where the proofs are hard): the first check
    (forced there with no work allowed before presolve) solves without, then with presolve;
    the next ones, easy as they are, solve with presolve only, with the verdicts of a model
    built for each box. A second search (its own ``CheckModels``) starts without presolve."""
    from ipack.solve import cpsat

    presolve: list[bool] = []
    real = CpSatBackend._solve

    def spy(self, cp, prob, solver, model):  # type: ignore[no-untyped-def]
        presolve.append(bool(solver.parameters.cp_model_presolve))
        return real(self, cp, prob, solver, model)

    items = cubes(4, 0.05, (1, 1, 1)).items
    backend, models = CpSatBackend(), CheckModels()
    models.cover((200, 200, 200))

    def check(side: float, shared: CheckModels) -> Status:
        sc = _boxed(Scene(items=items, containers=[Container(id="c", dims=(1, 1, 1))]), (side, side, side))
        prob = build_problem(sc.with_settings(objective="none", support=True, deterministic=True, threads=1))
        fresh, _ = CpSatBackend().solve_box(prob, prob.boxes[0], 60)
        monkeypatch.setattr(CpSatBackend, "_solve", spy)
        status, sol = backend.solve_box(prob, prob.boxes[0], 60, shared=shared)
        monkeypatch.setattr(CpSatBackend, "_solve", real)
        assert status.has_solution == fresh.has_solution and status is not Status.UNKNOWN
        if sol is not None:
            _validated_plan(sc, (side, side, side), prob, status, sol)
        return status

    monkeypatch.setattr(cpsat, "PRESOLVE_AFTER", 0.0)
    check(0.2, models)
    assert presolve == [False, True]
    monkeypatch.setattr(cpsat, "PRESOLVE_AFTER", 0.1)
    verdicts = [check(side, models).has_solution for side in (0.12, 0.09, 0.15, 0.104)]
    assert verdicts == [True, False, True, True]
    assert presolve == [False, True, True, True, True, True]
    check(0.15, CheckModels())
    assert presolve[-1:] == [False]
    assert backend.staged == 5


def test_the_final_polish_runs_on_the_search_model_and_leaves_it_for_checks():
    """The paper protocol's final re-plan on the search's shared model: a hint with a cube
    stacked where the floor has room comes back with every cube on the floor (the objective,
    sum z), valid in the box; no model is built for it, and the model is a feasibility model
    again afterwards (no objective, no hints)."""
    from ipack.solve.minbox.refine import _polish_work
    from ipack.solve.minbox.result import MinBoxResult

    sc = cubes(4, 0.1, (1, 1, 1), objective="none")
    models = CheckModels()
    models.cover((300, 300, 300))
    boxed = _boxed(sc, (0.2, 0.2, 0.2))
    prob = build_problem(boxed)
    models.problem, models.problem_of = prob, sc
    assert CpSatBackend().solve_box(prob, prob.boxes[0], 30, shared=models)[0].has_solution
    stacked = {
        0: (0, (0.0, 0.0, 0.0)),
        1: (0, (100.0, 0.0, 0.0)),
        2: (0, (0.0, 100.0, 0.0)),
        3: (0, (0.0, 0.0, 100.0)),
    }
    feasibility = _validated_plan(boxed, (0.2, 0.2, 0.2), prob, Status.FEASIBLE, Solution("minbox", stacked))
    res = MinBoxResult(
        shape="paper",
        protocol="paper",
        solver="cpsat",
        lower_bound_dims=(0.2, 0.2, 0.2),
        lower_bound_volume=0.008,
    )
    res.dims, res.plan = (0.2, 0.2, 0.2), feasibility
    scene = sc.with_settings(objective="sum_z")
    models.problem_of = scene
    _polish_work(scene, res, Solution("minbox", stacked), 0.05, models)
    assert models.builds == 1 and models.uses == 1 and models.polishes == 1
    assert res.plan is not feasibility and res.plan.validated
    assert all(q.position[2] == 0 for q in res.plan.placements)
    assert independent_check(_boxed(scene, (0.2, 0.2, 0.2)), res.plan) == []
    proto = models.model.m.Proto() if models.model is not None else None
    assert proto is not None and not proto.has_objective() and not proto.has_solution_hint()
