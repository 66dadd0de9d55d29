import numpy as np
import pytest

from ipack.bench.semantics_split import (
    class_folds,
    participant_folds,
    run_split_bench,
    scored_violations,
    trial,
)
from ipack.errors import IpackError
from ipack.model import Constraints, Container, Item, NoContact, NoStackOn, Scene
from ipack.semantics.fit_preferences import dev_scenes
from tests.conftest import run_cli


def test_participant_folds_never_score_people_the_fit_saw():
    folds = participant_folds(4, 1, seed=0)
    people = {s.participant for s in dev_scenes()}
    tested = [f.sizes["test participants"] for f in folds]
    assert sum(tested) == len(people) == 44
    for f in folds:
        assert f.sizes["train participants"] + f.sizes["test participants"] == 44
        assert not f.held_out and len(f.scenes) == 1 and len(f.scenes[0].items) == 9
    # four different training parts give four different models
    assert len({tuple(np.round(f.model.coef, 6)) for f in folds}) == 4
    # sigma from cross-validation inside each training part, printed with the split sizes
    assert all(
        0.05 < f.model.sigma < 0.5 and f.sizes["inner-CV sigma"] == round(f.model.sigma, 3) for f in folds
    )


def test_class_folds_hold_every_class_out_once():
    folds = class_folds(4, 2, seed=0)
    held = [c for f in folds for c in f.held_out]
    assert len(folds) == 6 and len(held) == len(set(held)) == 24
    for f in folds:
        assert f.model.meta["classes"] == 20 and f.sizes["held-out classes"] == 4
        for sc in f.scenes:
            cats = [it.category for it in sc.items]
            assert len(cats) == 9 and len(set(cats)) == 9 and f.held_out <= set(cats)
        # fit and score on different people
        assert f.sizes["train participants"] + f.sizes["test participants"] == 44


def test_class_folds_score_only_pairs_with_a_held_out_class():
    fold = class_folds(4, 1, seed=0)[0]
    sc = fold.scenes[0]
    ids = {it.category: it.id for it in sc.items}
    held = sorted(fold.held_out)[0]
    seen = [c for c in ids if c not in fold.held_out]
    violations = [(ids[held], ids[seen[0]], 0.1), (ids[seen[0]], ids[seen[1]], 0.2)]
    counted, by_class = scored_violations(fold, sc, violations)
    assert counted == [(held, seen[0])]
    assert by_class[held] == 1 and sum(by_class.values()) == 1
    pfold = participant_folds(2, 1, seed=0)[0]
    psc = pfold.scenes[0]
    a, b, c = (it.id for it in psc.items[:3])
    assert len(scored_violations(pfold, psc, [(a, b, 0.1), (b, c, 0.3)])[0]) == 2


def test_one_trial_plans_and_scores_with_the_fold_model():
    fold = class_folds(4, 1, seed=1)[2]
    sc = fold.scenes[0].with_settings(time_limit=5)
    row = trial(fold, sc, "learned", "cpsat", "paper", 0.4)
    assert row["density"] is not None and 0 < row["density"] <= 1
    # a violation between two held-out classes counts once in C and once for each class
    per_class = sum(row["by_class"].values())
    assert row["C"] is not None and row["C"] <= per_class <= 2 * row["C"]
    assert set(row["by_class"]) == set(fold.held_out) and row["constraints"] > 0
    assert len(row["violations"]) == row["C"] and len(row["box"]) == 3  # the per-scene breakdown


def test_unknown_split_is_one_clear_error():
    with pytest.raises(IpackError, match="unknown split 'people'"):
        run_split_bench("people")
    r = run_cli("bench", "semantics", "--split", "people")
    assert r.returncode == 2 and "unknown split 'people'" in r.stderr and "Traceback" not in r.stderr


def test_breakdown_names_the_scenes_knowledge_costs_or_violates():
    from rich.console import Console

    from ipack.bench.semantics_split import _breakdown

    def row(scene, method, density, violations=()):
        return {
            "fold": "f",
            "scene": scene,
            "method": method,
            "density": density,
            "box": [0.2, 0.2, 0.2],
            "C": len(violations),
            "violations": [list(v) for v in violations],
            "kept_upright": 0,
            "no_contact": 0,
        }

    trials = [
        row("same", "vanilla", 0.6),
        row("same", "both", 0.6),
        row("worse", "vanilla", 0.6),
        row("worse", "both", 0.5),
        row("bad", "vanilla", 0.6),
        row("bad", "both", 0.6, [("013_apple", "017_orange")]),
    ]
    console = Console(record=True, width=200)
    _breakdown(console, trials)
    out = console.export_text()
    assert "worse" in out and "013_apple < 017_orange" in out and "same" not in out


def test_a_free_box_search_is_never_less_dense_than_the_box_family():
    # the free search starts from the family's box and its layout, so it can only shrink it
    fold = class_folds(4, 1, seed=1)[2]
    sc = fold.scenes[0].with_settings(time_limit=2, deterministic=True, threads=1)
    family = trial(fold, sc, "rules", "cpsat", "ipack", 0.4)
    free = trial(fold, sc, "rules", "cpsat", "ipack", 0.4, shape="free")
    assert family["density"] is not None and free["density"] is not None
    assert free["density"] >= family["density"] - 1e-9
    assert free["constraints"] == family["constraints"]


def test_split_bench_hands_deterministic_budgets_and_prefer_growth_to_every_solve(monkeypatch):
    import ipack.bench.semantics_split as split

    seen = []

    def fake_trial(fold, sc, method, solver, protocol, theta, shape="paper", prefer_growth=0.0, cut=0.5):
        seen.append((sc.settings, method, shape, prefer_growth))
        return {"fold": fold.name, "scene": sc.name, "method": method, "density": 0.5, "C": 0}

    monkeypatch.setattr(split, "trial", fake_trial)
    monkeypatch.setattr(split, "_summary", lambda trials: {})
    rep = split.run_split_bench(
        "participants", n=1, folds=2, time_limit=3, progress=False, deterministic=True, prefer_growth=0.05
    )
    assert len(seen) == 2 * len(split.METHODS)
    assert all(s.deterministic and s.threads == 1 and s.time_limit == 3 for s, *_ in seen)
    assert {g for *_, g in seen} == {0.05}
    assert rep["config"]["deterministic"] is True and rep["config"]["prefer_growth"] == 0.05
    seen.clear()
    split.run_split_bench("participants", n=1, folds=2, time_limit=3, progress=False)
    assert not any(s.deterministic for s, *_ in seen) and {g for *_, g in seen} == {0.0}
    seen.clear()
    rep = split.run_split_bench("participants", n=1, folds=2, progress=False, bound_cut=0.6)
    assert [m for _, m, *_ in seen] == [*split.METHODS, split.BOUND] * 2 and rep["config"]["bound_cut"] == 0.6


def test_split_bench_rejects_a_growth_outside_zero_to_one():
    with pytest.raises(IpackError, match="prefer_growth 1.5"):
        run_split_bench("participants", prefer_growth=1.5)
    r = run_cli("bench", "semantics", "--split", "participants", "--prefer-growth", "2")
    assert r.returncode == 2 and "--prefer-growth" in r.stderr and "Traceback" not in r.stderr


def test_a_deterministic_trial_gives_the_same_box_twice():
    fold = participant_folds(2, 1, seed=3)[0]
    sc = fold.scenes[0].with_settings(time_limit=1, deterministic=True, threads=1)
    a = trial(fold, sc, "both", "cpsat", "paper", 0.4)
    b = trial(fold, sc, "both", "cpsat", "paper", 0.4)
    assert a["box"] is not None and a["box"] == b["box"] and a["violations"] == b["violations"]


def test_summary_gives_each_aC_and_density_loss_a_bootstrap_interval():
    from ipack.bench.semantics_split import METHODS, _summary, bootstrap_interval

    trials = []
    for k in range(20):
        for m in METHODS:
            # one violation in 20 scenes for both; vanilla 0.6, both 0.57 (5 % loss) everywhere
            c = {"vanilla": 2, "both": int(k == 0)}.get(m, 0)
            d = 0.6 if m == "vanilla" else 0.57
            trials.append(
                {"fold": "f", "scene": f"s{k}", "method": m, "density": d, "C": c}
                | {"constraints": 0, "no_contact": 0, "kept_upright": 0}
            )
    s = _summary(trials)
    assert s["both"]["aC"] == pytest.approx(0.05)
    assert (s["both"]["violations"], s["both"]["scored_scenes"]) == (1, 20)
    lo, hi = s["both"]["aC_ci95"]
    assert lo == 0.0 and 0.05 < hi <= 0.2  # one violation could as well have been none or three
    assert s["vanilla"]["aC_ci95"] == (2.0, 2.0)  # no spread, no interval width
    assert s["both"]["density_loss_ci95"] == pytest.approx((0.05, 0.05))
    assert bootstrap_interval([]) is None
    assert bootstrap_interval([0, 1] * 10) == bootstrap_interval([0, 1] * 10)  # fixed seed


def test_the_training_table_bound_forbids_what_the_training_people_reject_and_scores_on_others():
    from ipack.bench.semantics_split import BOUND, _runner

    fold = participant_folds(4, 1, seed=1)[0]
    assert fold.train is not None and fold.train.source == "fold 0 train"
    # the training people's table, not the test people's: it counts the training instance pairs
    assert sum(fold.train.n.values()) // 2 == fold.sizes["train instance pairs"]
    sc = fold.scenes[0]
    cat = {it.id: it.category for it in sc.items}
    for cut in (0.4, 0.6):
        got = {(cat[c.bottom], cat[c.top]) for c in _runner(BOUND, fold, cut)(sc).constraints.no_stack_on}
        want = {
            (a, b)
            for a in cat.values()
            for b in cat.values()
            if a != b and (p := fold.train.below(a, b)) is not None and p < cut
        }
        assert got == want and want
    assert fold.train.below("101_bread", "016_pear") != fold.test.below("101_bread", "016_pear")
    with pytest.raises(IpackError, match="participants"):
        run_split_bench("classes", bound_cut=0.5)
    with pytest.raises(IpackError, match="participant fold"):
        _runner(BOUND, class_folds(4, 1, seed=0)[0])


def _cubes(n: int, box: tuple[float, float, float], forbid: bool, upright: tuple[float, ...] = ()) -> Scene:
    """``n`` 0.1 m cubes (and upright items of the heights ``upright``), every stacking among
    the cubes forbidden where ``forbid``, planned deterministically."""
    items = [Item(id=f"c{k}", dims=(0.1, 0.1, 0.1)) for k in range(n)]
    items += [Item(id=f"u{k}", dims=(0.05, 0.05, h), upright=True) for k, h in enumerate(upright)]
    stacks = (
        tuple(
            NoStackOn(bottom=a.id, top=b.id, reason="no", source="knowledge", rule="poor_base")
            for a in items[:n]
            for b in items[:n]
            if a.id != b.id
        )
        if forbid
        else ()
    )
    return Scene(
        name="cubes",
        items=tuple(items),
        containers=(Container(id="c", dims=box),),
        constraints=Constraints(no_stack_on=stacks),
        settings={"time_limit": 5, "deterministic": True, "threads": 1},
    )


def test_box_cost_names_what_cannot_hold_in_vanillas_box():
    from ipack.bench.semantics_split import NO_FIT, SEARCH_MISSED, box_cost

    cube = (0.21, 0.21, 0.21)
    # five cubes in a box with room for four on the floor: the fifth must stack
    assert box_cost(_cubes(5, cube, forbid=True), cube) == ["poor_base"]
    assert box_cost(_cubes(5, cube, forbid=False), cube) == [SEARCH_MISSED]
    # two cubes that may not stack fit side by side once the tall box is turned
    assert box_cost(_cubes(2, (0.11, 0.11, 0.21), forbid=True), (0.11, 0.11, 0.21)) == [SEARCH_MISSED]
    # an upright item taller than the box either way up
    assert box_cost(_cubes(1, cube, forbid=False, upright=(0.3,)), (0.25, 0.2, 0.2)) == [NO_FIT]
    # a way up that holds no packing even without constraints names no cause: eight upright
    # 0.15 m items fit the 0.31 m high box only two high, which the rule forbids; turned
    # (0.21 m high) they cannot stack at all and its floor holds six
    tall = _cubes(1, (0.21, 0.21, 0.31), forbid=False)
    items = tuple(Item(id=f"u{k}", dims=(0.1, 0.1, 0.15), upright=True) for k in range(8))
    stacks = tuple(
        NoStackOn(bottom=a.id, top=b.id, reason="no", source="knowledge", rule="poor_base")
        for a in items
        for b in items
        if a.id != b.id
    )
    tall = tall.model_copy(update={"items": items}).with_constraints(Constraints(no_stack_on=stacks))
    assert box_cost(tall, (0.21, 0.21, 0.31)) == ["poor_base"]


def test_box_cost_names_the_class_kept_upright_that_does_not_fit():
    from ipack.bench.semantics_split import NO_FIT, box_cost

    box = (0.25, 0.21, 0.21)  # turned: (0.21, 0.21, 0.25)
    # a 0.24 m bottle the method stands up fits only the turned box; a tray the scene itself
    # keeps lying along its 0.24 m length fits only the box lying: neither way up holds both
    own = _cubes(1, box, forbid=False)
    bottle = Item(id="b", dims=(0.05, 0.05, 0.24), category="bottle")
    tray = Item(id="t", dims=(0.24, 0.05, 0.05), upright=True, category="tray")
    scene = own.model_copy(update={"items": (bottle, tray)})
    run = scene.model_copy(update={"items": (bottle.model_copy(update={"upright": True}), tray)})
    assert box_cost(run, box, scene) == [f"{NO_FIT}:bottle"]
    # set free, the bottle lies beside the tray, which a rule then forbids
    apart = NoContact(a="b", b="t", gap=0.2, reason="no", source="knowledge", rule="chemical_near_food")
    fenced = run.with_constraints(Constraints(no_contact=(apart,)))
    assert box_cost(fenced, box, scene) == ["chemical_near_food", f"{NO_FIT}:bottle"]
    assert box_cost(run, box) == [NO_FIT]  # without the scene: which class is not known
    assert box_cost(run, box, run) == [NO_FIT]  # the scene's own uprights name no class


def test_forced_violations_tells_layout_from_box():
    from ipack.bench.semantics_split import FORCED, LAYOUT, TURNED, forced_violations

    tall = (0.11, 0.11, 0.21)
    free = _cubes(2, tall, forbid=False)
    # c1 on c0 rejected: c0 on c1 is left in the same box
    assert forced_violations(free, tall, [("c0", "c1")]) == LAYOUT
    one_way = free.with_constraints(
        Constraints(no_stack_on=(NoStackOn(bottom="c1", top="c0", reason="no", source="knowledge"),))
    )
    # neither order may stack: only the box turned on its side holds them
    assert forced_violations(one_way, tall, [("c0", "c1")]) == TURNED
    five = _cubes(5, (0.21, 0.21, 0.21), forbid=False)
    pairs = [(f"c{a}", f"c{b}") for a in range(5) for b in range(5) if a != b]
    assert forced_violations(five, (0.21, 0.21, 0.21), pairs) == FORCED


def test_explain_counts_why_knowledge_needs_a_larger_box(monkeypatch):
    import ipack.bench.semantics_split as split

    def fake_trial(fold, sc, method, solver, protocol, theta, shape="paper", prefer_growth=0.0, cut=0.5):
        worse = method == "both" and sc.name.endswith("0")
        cats = [it.category for it in sc.items]
        return {
            "fold": fold.name,
            "scene": sc.name,
            "method": method,
            "density": 0.4 if worse else 0.5,
            "box": [0.3, 0.2, 0.2],
            "C": int(worse),
            "violations": [[cats[0], cats[1]]] if worse else [],
            "by_class": {},
            "kept_upright": 0,
            "no_contact": 0,
        }

    asked = []
    monkeypatch.setattr(split, "trial", fake_trial)
    monkeypatch.setattr(split, "_summary", lambda trials: {})
    monkeypatch.setattr(
        split, "box_cost", lambda run, box, scene=None: asked.append(tuple(box)) or ["heavy_on_fragile"]
    )
    monkeypatch.setattr(split, "forced_violations", lambda run, box, pairs: split.TURNED)
    rep = split.run_split_bench("participants", n=2, folds=2, progress=False, explain=True)
    both = [t for t in rep["trials"] if t["method"] == "both"]
    # scene 0 of each fold is less dense than vanilla and violated; scene 1 is neither
    assert [("box_cost" in t, t.get("forced")) for t in both] == [(True, "turned"), (False, None)] * 2
    assert asked == [(0.3, 0.2, 0.2)] * 2
    assert rep["explained"] == {
        "larger_box_scenes": 2,
        "box_cost": {"heavy_on_fragile": 2},
        "violated_scenes": {"turned": 2},
    }
    assert "explained" not in split.run_split_bench("participants", n=1, folds=2, progress=False)
    from rich.console import Console

    console = Console(record=True, width=250)
    split._breakdown(console, rep["trials"])
    out = console.export_text()
    assert "fails in vanilla's box" in out and "heavy_on_fragile" in out and "turned" in out
