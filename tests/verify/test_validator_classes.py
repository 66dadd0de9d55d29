"""The validator and the heuristic read class constraints as the item pairs they stand for
(issue 17.6): same verdicts, same layouts, at any size."""

from __future__ import annotations

from ipack.bench.time_limits import scale_scene
from ipack.model import Plan, Status
from ipack.semantics.generators import KnowledgeGenerator, apply_generator
from ipack.solve import plan
from ipack.solve.greedy import greedy_search
from ipack.solve.problem import build_problem
from ipack.verify import validate


def _scenes(n: int, seed: int = 0, padding: float = 0.0):
    sc = scale_scene(n, seed).with_settings(padding=padding, time_limit=30.0)
    by_class, _ = apply_generator(sc, KnowledgeGenerator(classes=True))
    return by_class, by_class.with_constraints(by_class.constraints.expanded())


def test_the_heuristic_packs_class_constraints_as_their_pairs():
    for n, pad in ((40, 0.0), (90, 0.005)):
        by_class, pairs = _scenes(n, 1, pad)
        assert by_class.constraints.class_constraints and not pairs.constraints.class_constraints
        a, b = greedy_search(build_problem(by_class)), greedy_search(build_problem(pairs))
        assert a.solution is not None and a.solution == b.solution


def _stacked_on_forbidden(sc) -> Plan:
    """A valid greedy plan with one item moved onto an item it may not rest on."""
    p = plan(sc, "greedy")
    assert p.status is Status.FEASIBLE
    bottom_of = {c.bottom: c.top for c in sc.constraints.expanded().no_stack_on}
    pls = {q.item_id: q for q in p.placements}
    b = next(q for q in p.placements if q.item_id in bottom_of and q.position[2] == 0)
    t = pls[bottom_of[b.item_id]]
    pos = (b.position[0], b.position[1], b.position[2] + b.dims[2])
    moved = t.model_copy(update={"position": pos, "center": tuple(pos[a] + t.dims[a] / 2 for a in range(3))})
    return p.model_copy(update={"placements": tuple(moved if q is t else q for q in p.placements)})


def _broken(rep) -> set[tuple[str, tuple[str, ...]]]:
    return {(v.kind, v.items) for v in rep.violations if v.kind in ("no_stack_on", "no_contact")}


def test_the_validator_finds_what_the_pairs_find():
    by_class, pairs = _scenes(60)
    p = plan(by_class, "greedy")
    assert p.validated and p.constraints == by_class.constraints
    assert validate(pairs, p.model_copy(update={"constraints": pairs.constraints})).ok
    bad = _stacked_on_forbidden(by_class)
    got = validate(by_class, bad)
    want = validate(pairs, bad.model_copy(update={"constraints": pairs.constraints}))
    assert _broken(got) and _broken(got) == _broken(want)
    assert any("must not rest on" in v.message for v in got.violations if v.kind == "no_stack_on")


def test_a_plan_that_drops_a_class_constraint_is_invalid():
    by_class, _ = _scenes(30)
    p = plan(by_class, "greedy")
    cons = by_class.constraints
    dropped = cons.model_copy(update={"class_constraints": cons.class_constraints[1:]})
    rep = validate(by_class, p.model_copy(update={"constraints": dropped}))
    assert any(v.kind == "constraint_dropped" for v in rep.violations)


def test_exact_backends_solve_the_pairs_and_the_plan_keeps_the_classes():
    by_class, _ = _scenes(8)
    p = plan(by_class.with_settings(time_limit=5.0, threads=1), "cpsat")
    assert p.validated and p.status.has_solution
    assert p.constraints.class_constraints == by_class.constraints.class_constraints


def test_a_plan_that_redefines_a_class_is_invalid_not_an_error():
    by_class, _ = _scenes(120)
    p = plan(by_class, "greedy")
    cons = by_class.constraints
    k = max(range(len(cons.classes)), key=lambda j: len(cons.classes[j].items))
    cut = cons.classes[k].model_copy(update={"items": cons.classes[k].items[:1]})
    changed = cons.model_copy(update={"classes": (*cons.classes[:k], cut, *cons.classes[k + 1 :])})
    rep = validate(by_class, p.model_copy(update={"constraints": changed}))
    assert any(v.kind == "constraint_dropped" and "class" in v.message for v in rep.violations)


def test_a_plan_with_class_constraints_round_trips_and_stays_valid(tmp_path):
    from ipack.model import load_plan, save_json

    by_class, _ = _scenes(80)
    p = plan(by_class, "greedy")
    save_json(p, tmp_path / "plan.json")
    back = load_plan(tmp_path / "plan.json")
    assert back.constraints == p.constraints and back.constraints.class_constraints
    assert all(c.reason and c.source == "knowledge" and c.rule for c in back.constraints.class_constraints)
    assert validate(by_class, back).ok
