"""``ipack bench semantics --split participants|classes``: the learned stacking model scored
only on people or classes its fit never saw (the model is refitted per fold on the training
part; the bundled model is never used here).

* ``participants``: the BoxED dev participants in ``folds`` groups; each fold fits on the
  others' scenes and scores C with the table of its own participants.
* ``classes``: leave-``k``-classes-out, every class held out once; each fold fits on the pairs
  among the other classes, from one half of the participants, and scores C with the other
  half's table, counting only stacked pairs that involve a held-out class (unseen people AND
  unseen classes). Its scenes hold every held-out class plus training classes.

Methods: vanilla (no constraints), rules (``knowledge:rules``), learned and both
(``knowledge:learned`` / ``knowledge`` with the fold's model). ``bound_cut`` (participants
split) adds ``train-table``: hard ``no_stack_on`` for every stacking the fold's *training*
people put the other way round (P_train(bottom below top) < cut), no rules, no upright: what
perfect knowledge of the people the model is fitted on would give, a bound for any model of
them (their disagreement with the test people is what no fit can learn). The model's ``sigma`` (how far
unseen people's P spreads around the model's, which sets the soft weights) is chosen by
cross-validation inside the fold's training part only (``fit_preferences.inner_spread``).
"""

from __future__ import annotations

import statistics
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from ipack.bench.instances import boxed_catalog, draw_scene
from ipack.bench.semantics import oracle_constraints, solve_settings
from ipack.errors import IpackError, ItemFitError
from ipack.metrics import PreferenceTable, consistency
from ipack.model import Container, NoStackOn, Plan, Scene
from ipack.semantics import KnowledgeGenerator, apply_generator
from ipack.semantics.fit_preferences import (
    BOXED_NAMES,
    PairTable,
    dev_scenes,
    fit_model,
    inner_spread,
    pair_table,
)
from ipack.semantics.learned import StackingModel
from ipack.solve.api import plan
from ipack.solve.minbox import minbox

SPLITS = ("participants", "classes")
METHODS = ("vanilla", "rules", "learned", "both")
#: the optional training-table bound (``run_split_bench(bound_cut=...)``)
BOUND = "train-table"


@dataclass
class Fold:
    """One train/test split: the model fitted on the training part, the test table, scenes."""

    name: str
    model: StackingModel
    test: PreferenceTable
    scenes: list[Scene]
    held_out: frozenset[str]  # classes scored (empty: all pairs count)
    sizes: dict[str, Any]
    train: PreferenceTable | None = None  # the training people's table (participant folds)


def _table(t: PairTable, source: str) -> PreferenceTable:
    return PreferenceTable(
        {k: c / n for k, (c, n) in t.items() if n}, {k: n for k, (_, n) in t.items()}, source
    )


def _catalog() -> tuple[Any, ...]:
    # the names the fit profiled (a BoxED strawberry is one berry, not a punnet)
    return tuple(replace(c, name=BOXED_NAMES.get(c.key, c.name)) for c in boxed_catalog())


def participant_folds(folds: int, n: int, seed: int) -> list[Fold]:
    """``folds`` disjoint participant groups; ``n`` 4 fragile + 5 other scenes per fold."""
    scenes = dev_scenes()
    rng = np.random.default_rng(seed)
    people = [int(p) for p in rng.permutation(sorted({s.participant for s in scenes}))]
    out = []
    for f in range(folds):
        test_p = set(people[f::folds])
        train = [s for s in scenes if s.participant not in test_p]
        test = [s for s in scenes if s.participant in test_p]
        tr_t, te_t = pair_table(train), pair_table(test)
        model = fit_model(tr_t, meta={"fold": f})
        sigma, tail = inner_spread(train, folds=3, seed=seed)
        model = replace(model, sigma=sigma, tail=tail)
        sizes = {
            "train participants": len(set(people) - test_p),
            "test participants": len(test_p),
            "train scenes": len(train),
            "test scenes (BoxED)": len(test),
            "train instance pairs": sum(v[1] for v in tr_t.values()) // 2,
            "test instance pairs": sum(v[1] for v in te_t.values()) // 2,
            "inner-CV sigma": round(model.sigma, 3),
        }
        planned = [draw_scene(_catalog(), 4, 5, rng, f"p{f}-{k}", constrained=False) for k in range(n)]
        test_table, train_table = _table(te_t, f"fold {f} test"), _table(tr_t, f"fold {f} train")
        out.append(Fold(f"participants {f}", model, test_table, planned, frozenset(), sizes, train_table))
    return out


def class_folds(k: int, n: int, seed: int) -> list[Fold]:
    """Leave-``k``-classes-out (every class held out once), people split in halves."""
    scenes = dev_scenes()
    rng = np.random.default_rng(seed)
    cat = _catalog()
    classes = [str(c) for c in rng.permutation(sorted(c.key for c in cat))]
    people = [int(p) for p in rng.permutation(sorted({s.participant for s in scenes}))]
    half = set(people[::2])
    n_folds = -(-len(classes) // k)
    out = []
    for f in range(n_folds):
        held = frozenset(classes[f::n_folds])
        fit_half = half if f % 2 == 0 else set(people) - half
        train = [s for s in scenes if s.participant in fit_half]
        test = [s for s in scenes if s.participant not in fit_half]
        tr_t, te_t = pair_table(train), pair_table(test)
        model = fit_model(tr_t, classes=set(classes) - held, meta={"fold": f})
        sigma, tail = inner_spread(train, set(classes) - held, hold_classes=k, folds=2, seed=seed)
        model = replace(model, sigma=sigma, tail=tail)
        seen = [c for c in cat if c.key not in held]
        planned = []
        for j in range(n):
            picks = [c for c in cat if c.key in held]
            picks += [seen[i] for i in rng.choice(len(seen), 9 - len(picks), replace=False)]
            nf = sum(c.fragile for c in picks)  # draw_scene takes each pool whole
            planned.append(draw_scene(tuple(picks), nf, len(picks) - nf, rng, f"c{f}-{j}", constrained=False))
        sizes = {
            "held-out classes": len(held),
            "train classes": len(classes) - len(held),
            "train participants": len(fit_half),
            "test participants": len(set(people) - fit_half),
            "train class pairs": model.meta["pairs"] // 2,
            "train instance pairs": sum(v[1] for (a, b), v in tr_t.items() if a not in held and b not in held)
            // 2,
            "inner-CV sigma": round(model.sigma, 3),
        }
        out.append(
            Fold(
                f"classes {f}: {', '.join(sorted(held))}",
                model,
                _table(te_t, f"fold {f} test"),
                planned,
                held,
                sizes,
            )
        )
    return out


def _runner(method: str, fold: Fold, bound_cut: float = 0.5) -> Callable[[Scene], Scene]:
    if method == "vanilla":
        return lambda sc: sc
    if method == BOUND:
        if fold.train is None:
            raise IpackError(f"{BOUND} needs a participant fold (class folds never saw the held-out classes)")
        train = fold.train
        return lambda sc: sc.model_copy(update={"constraints": oracle_constraints(sc, train, bound_cut)})
    gen = KnowledgeGenerator(mode="rules" if method == "rules" else method, model=fold.model)
    return lambda sc: apply_generator(sc, gen)[0]


def trial(
    fold: Fold,
    sc: Scene,
    method: str,
    solver: str,
    protocol: str,
    theta: float,
    shape: str = "paper",
    prefer_growth: float = 0.0,
    bound_cut: float = 0.5,
) -> dict[str, Any]:
    """Constraints of ``method`` (with the fold's model), min-box, density and the fold's C.
    ``prefer_growth``: the min-box search may grow the box by up to this share of its volume
    where that honours more soft preferences (ipack protocol, CP-SAT). ``bound_cut``: the
    training-table bound's cut (method ``BOUND``)."""
    run = _runner(method, fold, bound_cut)(sc)
    res = minbox(run, solver=solver, protocol=protocol, shape=shape, prefer_growth=prefer_growth)
    row: dict[str, Any] = {
        "fold": fold.name,
        "scene": sc.name,
        "method": method,
        "density": res.density,
        "constraints": run.constraints.n_hard,
        "no_contact": len(run.constraints.no_contact),
        "kept_upright": sum(it.upright and not o.upright for it, o in zip(run.items, sc.items)),
        "box": list(res.dims) if res.dims is not None else None,
        "C": None,
        "by_class": {},
        "violations": [],
    }
    if res.plan is None:
        return row
    rep = consistency(run, res.plan, fold.test, theta=theta)
    viol, row["by_class"] = scored_violations(fold, sc, rep.violations)
    row |= {"C": len(viol), "N_o": rep.n_o, "unscored": len(rep.unscored), "violations": viol}
    return row


def scored_violations(
    fold: Fold, sc: Scene, violations: list[tuple[str, str, float]]
) -> tuple[list[tuple[str, str]], dict[str, int]]:
    """The violations (lower, upper class) that count on this fold: all of them on a
    participant fold; on a class fold only those involving a held-out class (pairs of
    training classes were seen by the fit), also counted per held-out class."""
    cls = {it.id: it.category or "" for it in sc.items}
    viol = [(cls[lo], cls[up]) for lo, up, _ in violations]
    if not fold.held_out:
        return viol, {}
    viol = [v for v in viol if v[0] in fold.held_out or v[1] in fold.held_out]
    return viol, {c: sum(c in v for v in viol) for c in fold.held_out}


#: ``box_cost``: the knowledge scene fits vanilla's box after all (the search missed it)
SEARCH_MISSED = "search"
#: ``box_cost``: its items do not fit vanilla's box either way up even without constraints
#: (items kept upright, e.g. a standing bleach bottle taller than vanilla's box)
NO_FIT = "upright"
#: ``box_cost``: a solve in vanilla's box ended undecided
UNDECIDED = "undecided"
#: ``forced_violations``: the box, as returned, holds the plan without the violated stackings
LAYOUT = "layout"
#: ``forced_violations``: only the same box turned on another face does
TURNED = "turned"
#: ``forced_violations``: neither way up does
FORCED = "forced"


def turned(dims: tuple[float, ...]) -> tuple[float, float, float]:
    """The same box turned on another face: its first side becomes its height."""
    return (dims[1], dims[2], dims[0])


def _plan_in(scene: Scene, dims: tuple[float, ...]) -> Plan | None:
    """``scene`` planned in one box of ``dims``; None where an item fits it in no allowed
    orientation."""
    try:
        return plan(scene.with_containers([Container(id="box", dims=(dims[0], dims[1], dims[2]))]))
    except ItemFitError:
        return None


def box_cost(run: Scene, box: tuple[float, ...], scene: Scene | None = None) -> list[str]:
    """Why ``run`` (a scene with a method's constraints) needs a larger box than ``box``
    (vanilla's), either way up (``turned``): ``SEARCH_MISSED`` where it fits after all, else the
    rules of the constraints that cannot all hold in it (CP-SAT's conflict core, per way up it
    fits; a way up that holds no packing even without constraints names none), ``NO_FIT`` where
    neither way up names any (its items, kept upright, do not fit), ``UNDECIDED`` where a solve
    or the conflict analysis ended without a verdict. With ``scene`` (the scene before the
    method, whose items ``run`` may keep upright), a ``NO_FIT`` says which class it keeps
    upright does not fit (``upright_cause``)."""
    causes = _in_box(run, box)
    if not causes and scene is not None:
        return upright_cause(run, box, scene)
    return sorted(causes or {NO_FIT})


def _in_box(run: Scene, box: tuple[float, ...]) -> set[str]:
    """``box_cost``'s verdict before ``NO_FIT``: {``SEARCH_MISSED``}, the rules of the conflict
    cores (and ``UNDECIDED``), or nothing where no way up holds the items even unconstrained."""
    cons = run.constraints.expanded()
    rule_of = {c.describe(): c.rule or c.source for c in cons.no_stack_on}
    rule_of |= {c.describe(): c.rule or c.source for c in cons.no_contact}
    causes: set[str] = set()
    for dims in dict.fromkeys((tuple(box), turned(box))):
        p = _plan_in(run, dims)
        if p is None:
            continue
        if p.status.has_solution:
            return {SEARCH_MISSED}
        if p.status.value != "infeasible" or "did not finish" in p.message:
            causes.add(UNDECIDED)
            continue
        causes |= {rule_of.get(c, "?") for c in p.conflict}
    return causes


def upright_cause(run: Scene, box: tuple[float, ...], scene: Scene) -> list[str]:
    """Which class ``run`` keeps upright (and ``scene`` does not) keeps its items out of
    ``box`` either way up: for each class whose items, set free again as in ``scene`` (the
    others kept upright), let them fit, ``NO_FIT:<class>``, with the rules that then still
    cannot all hold (``_in_box``: none where they fit with every constraint); ``NO_FIT`` where
    no single class does (several together, or only the uprights the scene asks for)."""
    kept: dict[str, list[int]] = {}
    for k, (it, own) in enumerate(zip(run.items, scene.items, strict=True)):
        if it.upright and not own.upright:
            kept.setdefault(it.category or it.id, []).append(k)
    out: set[str] = set()
    for cls, idx in kept.items():
        freed = run.model_copy(
            update={"items": tuple(scene.items[k] if k in idx else it for k, it in enumerate(run.items))}
        )
        causes = _in_box(freed, box)
        if causes:
            out |= {f"{NO_FIT}:{cls}"} | (causes - {SEARCH_MISSED})
    return sorted(out) or [NO_FIT]


def forced_violations(run: Scene, box: tuple[float, ...], violations: list[tuple[str, str]]) -> str:
    """Whether ``box`` forces the stackings people reject (``violations``: (lower, upper)
    item ids): ``LAYOUT`` where it holds ``run`` with each of them forbidden, ``TURNED`` where
    only the same box turned (same volume) does, ``FORCED`` where neither does."""
    extra = tuple(
        NoStackOn(bottom=lo, top=up, reason="a stacking the test people reject", source="bench")
        for lo, up in violations
    )
    cons = run.constraints.expanded()
    strict = run.with_constraints(cons.model_copy(update={"no_stack_on": (*cons.no_stack_on, *extra)}))
    for dims, verdict in ((tuple(box), LAYOUT), (turned(box), TURNED)):
        p = _plan_in(strict, dims)
        if p is not None and p.status.has_solution:
            return verdict
    return FORCED


def explain_scene(fold: Fold, sc: Scene, rows: dict[str, dict[str, Any]]) -> None:
    """Adds to ``both``'s row of ``sc`` why it needs a larger box than vanilla (``box_cost``)
    and whether its violations are forced by its box (``forced_violations``)."""
    van, both = rows.get("vanilla"), rows.get("both")
    if van is None or both is None or both["density"] is None or van["density"] is None:
        return
    run = _runner("both", fold)(sc)
    if both["density"] < van["density"] - 1e-9:
        both["box_cost"] = box_cost(run, tuple(van["box"]), sc)
    if both["C"]:
        ids: dict[str, list[str]] = {}
        for it in sc.items:
            ids.setdefault(it.category or "", []).append(it.id)
        pairs = [(a, b) for lo, up in both["violations"] for a in ids[lo] for b in ids[up]]
        both["forced"] = forced_violations(run, tuple(both["box"]), pairs)


def _explained(trials: list[dict[str, Any]]) -> dict[str, Any]:
    """``explain``'s counts: per cause, the scenes where it makes ``both``'s box larger than
    vanilla's; per verdict, the scenes whose violations it describes."""
    rows = [t for t in trials if t["method"] == "both"]
    causes: dict[str, int] = {}
    for t in rows:
        for c in t.get("box_cost", ()):
            causes[c] = causes.get(c, 0) + 1
    verdicts: dict[str, int] = {}
    for t in rows:
        if "forced" in t:
            verdicts[t["forced"]] = verdicts.get(t["forced"], 0) + 1
    return {
        "larger_box_scenes": sum("box_cost" in t for t in rows),
        "box_cost": dict(sorted(causes.items(), key=lambda kv: -kv[1])),
        "violated_scenes": verdicts,
    }


def run_split_bench(
    split: str,
    n: int = 3,
    seed: int = 0,
    k: int = 4,
    folds: int = 4,
    solver: str = "cpsat",
    time_limit: float = 30.0,
    protocol: str = "paper",
    theta: float = 0.4,
    progress: bool = True,
    shape: str = "paper",
    prefer_growth: float = 0.0,
    deterministic: bool = False,
    bound_cut: float | None = None,
    explain: bool = False,
) -> dict[str, Any]:
    """Min-box ``n`` scenes per fold under each method; aC and density on unseen data only.
    ``shape`` is the box search (``paper``: the authors' box family; ``free``: any box).
    ``deterministic``: every CP-SAT solve stops on a work budget of ``time_limit``
    deterministic seconds on one worker (``Settings.deterministic``), so a run gives the same
    boxes under any load. ``prefer_growth``: see ``trial``. ``bound_cut``: also run the
    training-table bound ``BOUND`` with this cut (participants split only). ``explain``: for
    each scene where ``both`` needs a larger box than vanilla, the rules that cannot hold in
    vanilla's box (``box_cost``), and for each scene it violates, whether its box forces the
    violations (``forced_violations``); counted in the report's ``explained``."""
    if split not in SPLITS:
        raise IpackError(f"unknown split '{split}'; choose one of {list(SPLITS)}")
    if bound_cut is not None and split != "participants":
        raise IpackError(f"the {BOUND} bound needs --split participants (the fit never saw held-out classes)")
    methods = METHODS if bound_cut is None else (*METHODS, BOUND)
    if not 0.0 <= prefer_growth <= 1.0:
        raise IpackError(f"prefer_growth {prefer_growth:g} must lie in [0, 1] (a share of the box volume)")
    settings = solve_settings(time_limit, deterministic)
    fs = participant_folds(folds, n, seed) if split == "participants" else class_folds(k, n, seed)
    trials = []
    with Progress(disable=not progress, transient=True) as bar:
        task = bar.add_task("semantics", total=sum(len(f.scenes) for f in fs) * len(methods))
        for fold in fs:
            for sc in fold.scenes:
                sc = sc.with_settings(**settings)
                rows = {}
                for m in methods:
                    bar.update(task, description=f"{fold.name} / {sc.name} / {m}")
                    row = trial(fold, sc, m, solver, protocol, theta, shape, prefer_growth, bound_cut or 0.5)
                    trials.append(row)
                    rows[m] = row
                    bar.advance(task)
                if explain:
                    explain_scene(fold, sc, rows)
    return {
        "config": {
            "split": split,
            "n": n,
            "seed": seed,
            "k": k,
            "folds": len(fs),
            "solver": solver,
            "time_limit": time_limit,
            "protocol": protocol,
            "shape": shape,
            "prefer_growth": prefer_growth,
            "deterministic": deterministic,
            "theta": theta,
            "bound_cut": bound_cut,
            "explain": explain,
        },
        "folds": [{"name": f.name, "sizes": f.sizes, "scenes": len(f.scenes)} for f in fs],
        "trials": trials,
        "summary": _summary(trials),
        "by_class": _by_class(trials) if split == "classes" else {},
        **({"explained": _explained(trials)} if explain else {}),
    }


#: Bootstrap resamples of the scenes for the printed 95 % intervals (fixed seed: the same
#: trials give the same interval).
BOOTSTRAP = 2000


def bootstrap_interval(
    values: list[Any], stat: Callable[[np.ndarray], float] | None = None, level: float = 0.95
) -> tuple[float, float] | None:
    """Percentile bootstrap interval of ``stat`` (default: the mean) over the rows of
    ``values`` (one per scene; a row may hold several numbers, e.g. vanilla's and a method's
    density), resampled ``BOOTSTRAP`` times with a fixed seed. With one violation worth
    1 / scenes of aC, this says how far a run's aC could move on other scenes of the same
    kind."""
    if not values:
        return None
    arr = np.asarray(values, dtype=float)
    fn = stat or (lambda a: float(a.mean()))
    rng = np.random.default_rng(0)
    idx = rng.integers(0, len(arr), size=(BOOTSTRAP, len(arr)))
    stats = np.sort([fn(arr[i]) for i in idx])
    lo, hi = np.quantile(stats, [(1 - level) / 2, (1 + level) / 2])
    return float(lo), float(hi)


def _summary(trials: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    out: dict[str, dict[str, Any]] = {}
    methods = [m for m in (*METHODS, BOUND) if m in METHODS or any(t["method"] == m for t in trials)]
    for m in methods:
        rows = [t for t in trials if t["method"] == m]
        dens = [t["density"] for t in rows if t["density"] is not None]
        cs = [t["C"] for t in rows if t["C"] is not None]
        out[m] = {
            "aC": statistics.mean(cs) if cs else None,
            "aC_ci95": bootstrap_interval(cs),
            "violations": sum(cs),
            "scored_scenes": len(cs),
            "median_density": statistics.median(dens) if dens else None,
            "mean_density": statistics.mean(dens) if dens else None,
            "mean_constraints": statistics.mean(t["constraints"] for t in rows) if rows else None,
            "failed": sum(t["density"] is None for t in rows),
        }
    # scenes where no method keeps items apart (chemical, wet) or upright (a tall bottle may not
    # lie down): what the stacking constraints alone cost
    apart = {(t["fold"], t["scene"]) for t in trials if t["no_contact"] or t["kept_upright"]}
    for m in methods:
        out[m]["density_loss"] = _loss(trials, m, set())
        out[m]["density_loss_ci95"] = _loss_interval(trials, m)
        out[m]["density_loss_no_contact_free"] = _loss(trials, m, apart)
    out["vanilla"]["scenes_without_no_contact"] = len({(t["fold"], t["scene"]) for t in trials} - apart)
    return out


def _loss(trials: list[dict[str, Any]], method: str, skip: set[tuple[str, str]]) -> float | None:
    """1 - mean density of ``method`` / mean density of vanilla, over the scenes not in ``skip``
    where both found a plan."""
    dens: dict[str, dict[tuple[str, str], float]] = {"vanilla": {}, method: {}}
    for t in trials:
        key = (t["fold"], t["scene"])
        if t["method"] in dens and t["density"] is not None and key not in skip:
            dens[t["method"]][key] = t["density"]
    common = set(dens["vanilla"]) & set(dens[method])
    if not common:
        return None
    v = statistics.mean(dens["vanilla"][k] for k in common)
    return 1 - statistics.mean(dens[method][k] for k in common) / v


def _loss_interval(trials: list[dict[str, Any]], method: str) -> tuple[float, float] | None:
    """Bootstrap interval of ``_loss`` (no scene skipped): the scenes resampled in pairs
    (vanilla's density and the method's on the same scene)."""
    dens: dict[str, dict[tuple[str, str], float]] = {"vanilla": {}, method: {}}
    for t in trials:
        if t["method"] in dens and t["density"] is not None:
            dens[t["method"]][(t["fold"], t["scene"])] = t["density"]
    pairs = [[dens["vanilla"][k], dens[method][k]] for k in sorted(set(dens["vanilla"]) & set(dens[method]))]
    return bootstrap_interval(pairs, lambda a: float(1 - a[:, 1].mean() / a[:, 0].mean()))


def _by_class(trials: list[dict[str, Any]]) -> dict[str, dict[str, float]]:
    """Per held-out class: mean violations involving it per scene, per method."""
    out: dict[str, dict[str, float]] = {}
    classes = sorted({c for t in trials for c in t["by_class"]})
    for c in classes:
        out[c] = {}
        for m in METHODS:
            vals = [t["by_class"][c] for t in trials if t["method"] == m and c in t["by_class"]]
            out[c][m] = statistics.mean(vals) if vals else float("nan")
    return out


def print_split(console: Console, report: dict[str, Any]) -> None:
    """Split sizes, the method table and (classes split) per-class aC against vanilla."""
    cfg = report["config"]
    for f in report["folds"]:
        sizes = ", ".join(f"{k} {v}" for k, v in f["sizes"].items())
        console.print(f"{f['name']}: {sizes}; {f['scenes']} planned scenes", highlight=False)
    t = Table(
        title=f"bench semantics --split {cfg['split']}: {cfg['folds']} folds x {cfg['n']} scenes, seed "
        f"{cfg['seed']}, {cfg['solver']}, protocol {cfg['protocol']}, shape {cfg.get('shape', 'paper')}, "
        f"prefer-growth {cfg.get('prefer_growth', 0.0):g}, "
        + ("deterministic, " if cfg.get("deterministic") else "")
        + f"theta {cfg['theta']} (scores on unseen "
        + ("participants" if cfg["split"] == "participants" else "classes and participants")
        + " only)",
        title_justify="left",
    )
    for col in (
        "method",
        "aC",
        "aC 95 % interval (violations / scenes)",
        "mean density",
        "median density",
        "density loss vs vanilla",
        "loss 95 % interval",
        "... scenes without apart/upright",
        "mean #hard constraints",
        "failed",
    ):
        t.add_column(col)
    f = lambda v, fmt: "-" if v is None else format(v, fmt)
    ci = lambda v, fmt: "-" if not v else f"{format(v[0], fmt)} - {format(v[1], fmt)}"
    for m, s in report["summary"].items():
        t.add_row(
            m,
            f(s["aC"], ".2f"),
            ci(s.get("aC_ci95"), ".2f") + f" ({s.get('violations', '-')} / {s.get('scored_scenes', '-')})",
            f(s["mean_density"], ".3f"),
            f(s["median_density"], ".3f"),
            f(s["density_loss"], ".1%"),
            ci(s.get("density_loss_ci95"), ".1%"),
            f(s["density_loss_no_contact_free"], ".1%"),
            f(s["mean_constraints"], ".1f"),
            str(s["failed"]),
        )
    console.print(t)
    n_free = report["summary"]["vanilla"]["scenes_without_no_contact"]
    console.print(
        f"density loss = 1 - mean density / vanilla's on the same scenes; '... without apart/upright': "
        f"the {n_free} scenes where no method keeps items apart (chemical, wet, raw meat) or upright; "
        f"intervals: percentile bootstrap over the scenes ({BOOTSTRAP} resamples; one violation is "
        f"1 / scenes of aC)"
    )
    _breakdown(console, report["trials"])
    if "explained" in report:
        ex = report["explained"]
        causes = ", ".join(f"{c} {k}" for c, k in ex["box_cost"].items()) or "-"
        verdicts = ", ".join(f"{v} {k}" for v, k in ex["violated_scenes"].items()) or "-"
        console.print(
            f"knowledge's box larger than vanilla's on {ex['larger_box_scenes']} scenes; what cannot hold "
            f"in vanilla's box (scenes): {causes}. Scenes with violations, by what their box allows "
            f"({LAYOUT}: the box holds the plan without them; {TURNED}: only the box turned does; "
            f"{FORCED}: neither): {verdicts}",
            highlight=False,
        )
    if report["by_class"]:
        bc = Table(title="per held-out class: violations involving it per scene", title_justify="left")
        for col in ("class", *METHODS, "worse than vanilla"):
            bc.add_column(col)
        for c, row in report["by_class"].items():
            worse = [m for m in METHODS[1:] if row[m] > row["vanilla"]]
            bc.add_row(c, *(format(row[m], ".2f") for m in METHODS), ", ".join(worse) or "-")
        console.print(bc)


def _breakdown(console: Console, trials: list[dict[str, Any]]) -> None:
    """The scenes where ``both`` (knowledge) is violated or needs a larger box than vanilla:
    both boxes, what it keeps upright or apart, and the pairs people reject (lower, upper);
    with ``explain``, what cannot hold in vanilla's box and whether the box forces the violations."""
    rows = {(t["fold"], t["scene"], t["method"]): t for t in trials}
    explained = any("box_cost" in t or "forced" in t for t in trials)
    t = Table(title="scenes where knowledge (both) costs density or is violated", title_justify="left")
    for col in (
        "scene",
        "vanilla box / density",
        "both box / density",
        "upright, apart",
        "violated (lower < upper)",
        *(("fails in vanilla's box", "violations") if explained else ()),
    ):
        t.add_column(col)
    box = lambda r: (
        "-" if r["box"] is None else " x ".join(f"{v:.3f}" for v in r["box"]) + f" / {r['density']:.3f}"
    )
    for (fold, scene, m), b in rows.items():
        v = rows.get((fold, scene, "vanilla"))
        if m != "both" or v is None or b["density"] is None or v["density"] is None:
            continue
        if not b["C"] and b["density"] >= v["density"] - 1e-9:
            continue
        viol = ", ".join(f"{lo} < {up}" for lo, up in b["violations"]) or "-"
        why = (", ".join(b.get("box_cost", ())) or "-", b.get("forced", "-")) if explained else ()
        t.add_row(scene, box(v), box(b), f"{b['kept_upright']}, {b['no_contact']}", viol, *why)
    if t.row_count:
        console.print(t)
