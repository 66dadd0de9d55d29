import pytest

from ipack import Container, Item, Scene
from ipack.solve.minbox import BoxShape, _Family, lower_bound, minbox
from tests.conftest import EXACT, cubes, independent_check


@pytest.mark.parametrize("solver", EXACT)
def test_cube_search_finds_the_tight_cube(solver):
    n = 8 if solver == "cpsat" else 2  # the MILP needs a minute for eight cubes
    sc = cubes(n, 0.1, (1, 1, 1), time_limit=10)
    res = minbox(sc, solver=solver, shape="cube")
    assert res.dims is not None and res.plan is not None and res.plan.validated
    assert 0.2 <= res.dims[0] <= 0.2 + 0.002 + 1e-9
    assert res.density == pytest.approx(n * 0.001 / res.dims[0] ** 3)
    assert res.infeasible_below is not None and res.infeasible_below[0] < 0.2
    assert res.gap is not None and 0 <= res.gap < (0.04 if n == 8 else 3.1)
    boxed = sc.with_containers([Container(id="minbox", dims=res.dims)])
    assert independent_check(boxed, res.plan) == []


def test_lower_bound_is_sound_and_tight_for_cubes():
    sc = cubes(8, 0.1, (1, 1, 1))
    fam = _Family(sc, BoxShape.CUBE, None)
    assert lower_bound(sc, fam) == pytest.approx(0.2, rel=1e-6)
    long = Scene(items=[Item(id="p", dims=(0.4, 0.01, 0.01))], containers=[Container(id="c", dims=(1, 1, 1))])
    assert lower_bound(long, _Family(long, BoxShape.CUBE, None)) == pytest.approx(0.4, rel=1e-6)


def test_paper_shape_floors_the_first_side():
    sc = cubes(2, 0.1, (1, 1, 1), padding=0.005)
    fam = _Family(sc, BoxShape.PAPER, None)
    assert fam.dims(0.01)[0] == pytest.approx(0.1 + 0.005 + 0.01)
    res = minbox(sc, shape="paper", protocol="paper")
    assert res.dims is not None and res.dims[0] >= 0.115 - 1e-12
    assert res.calls[0].dims == (0.5, 0.5, 0.5)  # the paper starts from a 0.5 m cube


def test_paper_box_stands_on_its_end_for_a_tall_upright_item():
    # a carton that must stand (0.16 m tall) and four small boxes: lying, (max(a, floor), a, a)
    # needs a >= 0.16; the same box turned up, (a, a, floor), holds the carton at any a
    tall = Item(id="eggs", dims=(0.07, 0.1, 0.16), upright=True, mass=0.4)
    small = [Item(id=f"b{k}", dims=(0.07, 0.05, 0.04), mass=0.2) for k in range(4)]
    sc = Scene(items=[tall, *small], containers=[Container(id="c", dims=(1, 1, 1))])
    fam = _Family(sc, BoxShape.PAPER, None)
    floor = 0.16 + 0.005
    assert fam.dims(0.2) == pytest.approx((0.2, 0.2, 0.2))  # a above the floor: the cube
    assert fam.dims(0.15) == pytest.approx((0.15, 0.15, floor))  # standing: the carton fits
    assert fam.dims(0.05) == pytest.approx((floor, 0.05, 0.05))  # fits neither way: lying
    res = minbox(sc, shape="paper", protocol="ipack")
    assert res.dims is not None and res.plan is not None and res.plan.validated
    assert res.dims[2] == pytest.approx(floor) and max(res.dims[:2]) < 0.16  # stood up
    boxed = sc.with_containers([Container(id="minbox", dims=res.dims)])
    assert independent_check(boxed, res.plan) == []
    # may the carton lie, the box keeps the paper's orientation at every a
    free = sc.model_copy(update={"items": (tall.model_copy(update={"upright": False}), *small)})
    lying = _Family(free, BoxShape.PAPER, None)
    assert all(lying.dims(a)[0] == pytest.approx(max(a, floor)) for a in (0.05, 0.1, 0.15, 0.3))


def test_paper_protocol_stops_early_on_density():
    sc = cubes(8, 0.1, (1, 1, 1))
    paper = minbox(sc, shape="cube", protocol="paper")
    full = minbox(sc, shape="cube", protocol="ipack")
    assert paper.density is not None and full.density is not None
    assert full.density >= paper.density - 1e-9
    # halving from 0.5 then bisection: the first calls follow the published schedule
    assert [c.dims[0] for c in paper.calls[:3]] == [0.5, 0.25, 0.125]


def test_proportional_keeps_aspect():
    sc = cubes(4, 0.1, (0.4, 0.2, 0.2))  # 4 in a row: (a, a/2, a/2) needs a = 0.4
    res = minbox(sc, shape="proportional")
    assert res.dims is not None
    assert res.dims[0] / res.dims[1] == pytest.approx(2.0)
    assert res.dims[0] == pytest.approx(0.4, abs=0.0025)


def test_every_call_recorded():
    res = minbox(cubes(3, 0.1, (1, 1, 1)), shape="cube")
    assert res.solver_calls == sum(c.solved for c in res.calls)
    assert res.calls[-1].decided_by and any(c.status.has_solution for c in res.calls)
    assert res.total_s >= sum(c.seconds for c in res.calls) - 1e-6


def test_free_shape_never_worse_than_the_family():
    sc = cubes(4, 0.1, (1, 1, 1))
    fam = minbox(sc, shape="paper", protocol="paper")
    free = minbox(sc, shape="free", protocol="paper")
    assert free.density >= fam.density - 1e-12
    assert free.plan is not None and free.plan.validated
    # four 10 cm cubes fit a 20 x 20 x 10 cm box: the free search gets close to it
    assert free.density >= 0.9


def test_ipack_free_search_minimises_the_volume_by_optimisation():
    sc = cubes(4, 0.1, (1, 1, 1))
    res = minbox(sc, shape="free", protocol="ipack")
    assert res.plan is not None and res.plan.validated
    # 4 cubes of 10 cm: the best box holds exactly 0.004 m^3 (e.g. 20 x 20 x 10 cm)
    assert res.density == pytest.approx(1.0, abs=0.03)
    assert sorted(res.dims)[0] == pytest.approx(0.1, abs=1e-9)
    boxed = sc.with_containers([Container(id="minbox", dims=res.dims)])
    assert independent_check(boxed, res.plan) == []
    # the final plan is re-solved with the scene's objective: everything on the floor
    assert all(p.position[2] == 0 for p in res.plan.placements) or res.dims[2] > 0.1


def test_free_search_turns_a_cube_into_a_row():
    # three 10 cm cubes: the family gives a 20 cm cube (L-shaped packing); the smallest box is
    # a 30 x 10 x 10 cm row, a side 1.5x the family's
    res = minbox(cubes(3, 0.1, (1, 1, 1)), shape="free", protocol="ipack")
    assert res.plan is not None and res.plan.validated
    assert res.density == pytest.approx(1.0, abs=0.02)
    assert sorted(res.dims) == pytest.approx([0.1, 0.1, 0.3], abs=0.0021)


def test_min_volume_is_proven_optimal_and_reshapes_the_box():
    from ipack.solve.cpsat import CpSatBackend
    from ipack.solve.problem import build_problem

    # two 10 cm cubes and a 20 x 10 x 10 cm bar: 4 litres, e.g. a 20 x 20 x 10 cm box; in a
    # 25 cm cube of caps no side is fixed, so only a volume objective finds it
    items = [
        Item(id="a", dims=(0.1, 0.1, 0.1)),
        Item(id="b", dims=(0.1, 0.1, 0.1)),
        Item(id="bar", dims=(0.2, 0.1, 0.1)),
    ]
    sc = Scene(items=items, containers=[Container(id="c", dims=(0.25, 0.25, 0.25))])
    prob = build_problem(sc)
    status, sol, sides = CpSatBackend().min_volume(prob, prob.boxes[0], 20)
    assert status.value == "optimal" and sol is not None
    assert sides[0] * sides[1] * sides[2] == 4_000_000  # mm^3 on the 1 mm grid
    assert sorted(sides) == [100, 200, 200]
    status, sol, _ = CpSatBackend().min_volume(prob, prob.boxes[0], 20, max_volume=3_999_999)
    assert status.value == "infeasible" and sol is None


def test_grid_rounding_makes_a_box_infeasible_not_an_error():
    # 0.0728 m fits 0.0728 m as floats, but dims round up and boxes down on the grid: the
    # search must read that as "does not fit" and go on
    from ipack.solve.minbox import _fits_alone, _plan_box

    sc = Scene(
        items=[Item(id="a", dims=(0.0728, 0.0728, 0.0728))], containers=[Container(id="c", dims=(1, 1, 1))]
    )
    box = (0.0729, 0.0729, 0.0729)  # 72.9 mm: 72 grid steps, the item needs 73
    assert _fits_alone(sc, box)
    p = _plan_box(sc, box, "cpsat", 5)
    assert p.status.value == "infeasible" and "fits no container" in p.message
    res = minbox(sc, shape="free", protocol="ipack")
    assert res.plan is not None and res.plan.validated and res.dims[0] >= 0.073 - 1e-9


def test_preference_growth_trades_a_little_volume_for_no_reversed_preference():
    from ipack.bench.instances import paper_scenes
    from ipack.semantics import apply_generator
    from ipack.solve.minbox import VOLUME_CAP, reversed_preferences

    # deterministic solves: both searches reach the same box before the preference step
    # the written rules' few preferences (the learned model weighs against nearly every stacking
    # people might reject, more than any box 10 % larger can honour)
    sc, _ = apply_generator(
        paper_scenes(1, 0)[0].with_settings(time_limit=5, threads=1, deterministic=True), "knowledge:rules"
    )
    assert sc.constraints.prefer_below
    tight = minbox(sc, shape="free", protocol="ipack")
    kept = minbox(sc, shape="free", protocol="ipack", prefer_growth=0.1)
    assert tight.plan.validated and kept.plan.validated
    assert reversed_preferences(sc, kept.plan) == 0
    if reversed_preferences(sc, tight.plan) == 0:
        # the final re-plan of the smallest box already honours every preference: kept as is
        assert kept.dims == tight.dims and "honour" not in kept.message
        return
    assert kept.density >= tight.density / 1.1 - 1e-9  # at most 10 % more volume
    assert max(k / t for k, t in zip(kept.dims, tight.dims)) <= VOLUME_CAP + 1e-9
    assert "honour the soft stacking preferences" in kept.message


def test_search_budget_bounds_the_whole_search():
    import time

    from ipack.bench.instances import random_scenes

    sc = random_scenes(20, 1, 0)[0].with_settings(time_limit=10, threads=1)
    t0 = time.perf_counter()
    res = minbox(sc, protocol="ipack", budget=3.0)
    took = time.perf_counter() - t0
    assert res.plan is not None and res.plan.validated
    assert took < 3.0 + 1.5  # the last call may overrun by its model building and validation
    assert all(c.seconds <= 3.0 + 1.0 for c in res.calls)
    # unbudgeted, the search takes ~30 s here; with the budget shared out over the checks to
    # come (each undecided one gets its share), it may converge before the budget is spent
    assert "search budget of 3 s spent" in res.message or res.infeasible_below is not None
    assert len(res.calls) > 1


def test_every_check_says_what_decided_it():
    """Cheap bounds and the heuristic settle most boxes of an easy search; the solver runs
    only on the rest, and every check names what decided it."""
    res = minbox(cubes(8, 0.1, (1, 1, 1)), shape="cube", protocol="paper")
    known = {"largest-item", "volume", "area", "pairwise", "greedy", "local-search", "compaction", "cpsat"}
    assert res.calls and all(c.decided_by in known for c in res.calls)
    by = {c.decided_by for c in res.calls}
    assert "volume" in by and "greedy" in by
    assert res.solver_calls == sum(c.decided_by == "cpsat" for c in res.calls) < len(res.calls)
    assert res.plan is not None and res.plan.validated


def test_external_check_is_recorded_as_such():
    from ipack import plan as solve

    res = minbox(cubes(2, 0.1, (1, 1, 1)), shape="cube", protocol="paper", check=lambda s: solve(s))
    assert {c.decided_by for c in res.calls} <= {"check", "largest-item"}


def test_paper_polish_is_stopped_by_work_and_keeps_the_items_low(monkeypatch: pytest.MonkeyPatch):
    """The paper protocol's final re-plan (CP-SAT) is a work budget, not a clock: two searches
    give the same plan, validated, with no item higher than the feasibility checks left it."""
    from ipack.solve.minbox import refine

    sc = cubes(5, 0.1, (1, 1, 1), threads=1)
    seen: list[float] = []
    real = refine._polish_work

    def spy(scene, res, hint, work, models=None):  # type: ignore[no-untyped-def]
        seen.append(sum(p.position[2] for p in res.plan.placements))
        real(scene, res, hint, work, models)

    monkeypatch.setattr(refine, "_polish_work", spy)
    runs = [minbox(sc, shape="cube", protocol="paper") for _ in range(2)]
    assert len(seen) == 2
    plans = [r.plan for r in runs if r.plan is not None and r.plan.validated]
    assert len(plans) == 2 and runs[0].dims == runs[1].dims
    key = [sorted((q.item_id, q.position) for q in p.placements) for p in plans]
    assert key[0] == key[1]
    assert sum(q.position[2] for q in plans[0].placements) <= seen[0] + 1e-9


@pytest.mark.parametrize("ref", [(1.0, 1.0, 1e-4), (1e-3, 1.0, 1.0), (1.0, 1e-6, 1e-6)])
def test_a_family_that_outgrows_the_largest_side_says_so(ref):
    """A flat or thin reference box makes the proportional family's boxes huge before they hold
    a 0.5 m cube: the search stops at MAX_SIDE with a message (it used to build a Container
    beyond the model's 1000 m bound and crash the service with a 500)."""
    scene = Scene(
        items=[Item(id="cube", dims=(0.5, 0.5, 0.5), mass=1.0)], containers=[Container(id="ref", dims=ref)]
    )
    r = minbox(scene, shape="proportional", time_limit=1)
    assert r.dims is None and r.plan is None
    assert "no feasible box found up to 64 m" in r.message
    assert all(max(c.dims) <= 64.0 for c in r.calls)


def test_a_heuristic_only_backend_gets_the_longer_restart_search(monkeypatch):
    # greedy never proves a box empty: its restarts are its whole search, so they stay at
    # HEURISTIC_ONLY_TRIES while the exact backends, which decide the box anyway, get fewer
    from ipack.solve.minbox import checks

    seen: list[int] = []
    real = checks.heuristic_packing

    def spy(prob, box, tries=0, seed=0, greedy_first=True):
        seen.append(tries)
        return real(prob, box, tries, seed, greedy_first)

    monkeypatch.setattr(checks, "heuristic_packing", spy)
    sc = cubes(3, 0.1, (1, 1, 1))
    for name in ("greedy", "cpsat"):
        checks.settle_box(sc, (0.3, 0.1, 0.1), name, 5.0)
    assert seen == [checks.HEURISTIC_ONLY_TRIES, checks.LOCAL_SEARCH_TRIES]
    assert checks.HEURISTIC_ONLY_TRIES > checks.LOCAL_SEARCH_TRIES


@pytest.mark.parametrize("protocol", ["ipack", "paper"])
def test_a_candidate_is_decided_without_the_soft_objective_and_then_polished(protocol):
    """A smaller candidate of the scene's own is decided as the search decides a box, so soft
    preferences never change which box comes back; its plan then gets the scene's objective:
    each preferred order is kept in a candidate that only holds the two items stacked."""
    from ipack.model import Constraints, PreferBelow
    from ipack.verify import validate

    items = [Item(id="a", dims=(0.1, 0.1, 0.1), mass=0.3), Item(id="b", dims=(0.1, 0.1, 0.1), mass=0.3)]
    tall = Container(id="tall", dims=(0.12, 0.12, 0.21))
    boxes = set()
    for lower, upper in (("a", "b"), ("b", "a")):
        sc = Scene(
            items=items,
            containers=[tall],
            constraints=Constraints(prefer_below=(PreferBelow(lower=lower, upper=upper, weight=5),)),
        ).with_settings(time_limit=5, deterministic=True, threads=1)
        res = minbox(sc, shape="cube", protocol=protocol)
        assert res.plan is not None and res.dims == tall.dims and "candidate 'tall'" in res.message
        assert res.plan.container_id == "tall" and {q.container_id for q in res.plan.placements} == {"tall"}
        assert res.plan.validated and validate(sc, res.plan).ok
        z = {q.item_id: q.position[2] for q in res.plan.placements}
        assert z[lower] < z[upper]  # the polished plan keeps the preferred order
        boxes.add(res.dims)
        bare = minbox(sc.with_constraints(Constraints()), shape="cube", protocol=protocol)
        assert bare.dims == res.dims
    assert boxes == {tall.dims}


def test_preference_growth_is_the_ipack_protocols_the_paper_protocol_keeps_its_family():
    """Under the paper protocol the box is one of the authors' family whatever the growth asked:
    the growth step's min-volume solve would leave the family (a HOPE trial came back as a
    208 x 203 x 125 mm box instead of a cube)."""
    from ipack.bench.instances import paper_scenes
    from ipack.pipeline import minbox as plan_minbox

    sc = paper_scenes(10, 0)[3].with_settings(time_limit=5, threads=1, deterministic=True)
    plain = plan_minbox(sc, "knowledge", protocol="paper", shape="paper")
    grown = plan_minbox(sc, "knowledge", protocol="paper", shape="paper", prefer_growth=0.1)
    assert grown.dims == plain.dims and grown.plan is not None and grown.plan.validated
    a, b, c = sorted(grown.dims)
    assert a == b or b == c  # (max(a, floor), a, a) or the same box standing on its end
    assert "ipack protocol only" in grown.message and "ipack protocol only" not in plain.message
