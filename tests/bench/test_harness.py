"""Benchmark harness: instance sets, methods, plug-ins, executors, outputs."""

import pytest

from ipack.bench.harness import run_trials, summarize, table_markdown, write_outputs
from ipack.bench.instances import grocery_set, paper_scenes, random_scenes
from ipack.bench.methods import get_method, register_packer
from ipack.errors import IpackError


def test_paper_set_is_seeded_and_balanced():
    a, b = paper_scenes(3, seed=7), paper_scenes(3, seed=7)
    assert a == b and paper_scenes(3, seed=8) != a
    for sc in a:
        names = [it.id.split("_", 1)[1] for it in sc.items]
        assert len(names) == 9
        assert sum(n in ("Apple", "Avocado", "Eggs", "Orange", "Yogurt_Cup") for n in names) == 4
        assert all(it.volume is not None for it in sc.items)  # hull volumes for density


def test_grocery_and_random_sets():
    g = grocery_set(2, 0)[0]
    assert len(g.items) == 9 and all(it.category for it in g.items)
    assert len(random_scenes(30, 1, 0)[0].items) == 30


def row_packer(items, dims):
    """Places items side by side along x, lying as given; None if they do not fit."""
    x, out = 0.0, []
    for it in items:
        l, w, h = it.dims
        if x + l > dims[0] or w > dims[1] or h > dims[2]:
            return None
        out.append((it.id, (x, 0.0, 0.0), (l, w, h)))
        x += l
    return out


def broken_packer(items, dims):
    raise IpackError("this packer always fails")


register_packer("row", row_packer)
register_packer("broken", broken_packer)


def test_plugged_in_packer_is_measured_and_failures_recorded():
    scenes = paper_scenes(1, 0)
    trials = run_trials(scenes, ["row", "broken", "greedy"], time_limit=5, executor="serial", progress=False)
    by = {t.method: t for t in trials}
    assert by["row"].status == "ok" and by["row"].density > 0 and by["row"].validated
    assert by["broken"].status == "error" and "always fails" in by["broken"].error
    assert by["greedy"].status == "ok" and by["greedy"].validated


def test_py3dbp_baseline_is_validated_not_trusted():
    pytest.importorskip("py3dbp")
    from ipack import Container
    from ipack.bench.methods import external_plan, py3dbp_packer
    from ipack.verify import validate

    trials = run_trials(paper_scenes(1, 0), ["py3dbp"], time_limit=5, executor="serial", progress=False)
    assert trials[0].status == "ok" and trials[0].density > 0 and trials[0].validated
    # the validator decides, whatever py3dbp claims: a floating layout is no packing
    sc0 = paper_scenes(1, 0)[0]
    roomy = sc0.with_containers([Container(id="b", dims=(0.3, 0.3, 0.3))])
    plan = external_plan(roomy, "py3dbp", py3dbp_packer)
    assert plan.status.has_solution and plan.validated and validate(roomy, plan).ok
    tight = sc0.with_containers([Container(id="b", dims=(0.2, 0.2, 0.2))])
    plan = external_plan(tight, "py3dbp", py3dbp_packer)
    assert plan.status.value == "unknown" and not plan.placements
    assert "failed validation" in plan.message and "floats" in plan.message


def test_unknown_method_is_a_clear_error():
    with pytest.raises(IpackError, match="unknown method 'nope'"):
        get_method("nope")
    with pytest.raises(IpackError, match="taken"):
        register_packer("ipack", row_packer)


def test_executors_agree():
    scenes = paper_scenes(2, 3)
    methods = ["ipack", "greedy", "row"]
    # deterministic: on the wall clock the final re-plan's 1 s cap decides under load (same box,
    # other placements), so only work budgets make two executors comparable
    kw = dict(time_limit=10, progress=False, deterministic=True)
    a = run_trials(scenes, methods, executor="serial", **kw)
    b = run_trials(scenes, methods, executor="process", workers=2, **kw)
    key = [(t.instance, t.method, t.density, t.C, t.N_o, t.dims) for t in a]
    assert key == [(t.instance, t.method, t.density, t.C, t.N_o, t.dims) for t in b]


def test_outputs(tmp_path):
    trials = run_trials(
        paper_scenes(1, 0), ["greedy", "row"], time_limit=5, executor="serial", progress=False
    )
    md, files = write_outputs(trials, ["greedy", "row"], tmp_path, "t", scaling=True)
    assert "| greedy |" in md and "| row |" in md and "aC" in md
    for f in files:
        assert f.exists() and f.stat().st_size > 0
    s = summarize(trials, ["greedy", "row"])
    assert s["greedy"].ok == 1 and s["row"].mean_density is not None
    table = table_markdown(s)
    assert table.count("\n") == 6  # header, rule, two rows, blank, density bound (no ipack)
    bound = sum(it.volume for it in paper_scenes(1, 0)[0].items) / sum(
        it.dims[0] * it.dims[1] * it.dims[2] for it in paper_scenes(1, 0)[0].items
    )
    assert f"Density bound {bound:.3f}" in table
    assert all(t.density_bound == pytest.approx(bound) and t.density <= bound for t in trials)


def test_ray_executor_matches_serial():
    """A local Ray instance with 2 CPUs gives the same results as the serial executor."""
    scenes = paper_scenes(2, 3)
    methods = ["ipack", "greedy"]  # built-ins: Ray workers do not see packers registered here
    kw = dict(time_limit=10, progress=False, deterministic=True)  # the clock must not decide
    a = run_trials(scenes, methods, executor="serial", **kw)
    b = run_trials(scenes, methods, executor="ray", workers=2, **kw)
    key = [(t.instance, t.method, t.status, t.density, t.C, t.N_o, t.dims, t.calls) for t in a]
    assert key == [(t.instance, t.method, t.status, t.density, t.C, t.N_o, t.dims, t.calls) for t in b]
    assert all(t.status == "ok" and t.validated for t in b)


def test_table_prints_ratios_to_ipack_from_the_same_run():
    from ipack.bench.harness import Trial

    def t(method, inst, dens, secs):
        return Trial(
            instance=inst,
            method=method,
            n_items=9,
            status="ok",
            density=dens,
            C=0,
            N_o=0,
            time_per_box_s=secs,
            validated=True,
            density_bound=0.7,
        )

    trials = [
        t("ipack", "a", 0.6, 2.0),
        t("ipack", "b", 0.5, 4.0),
        t("slow", "a", 0.55, 30.0),
        t("slow", "b", 0.55, 60.0),
    ]
    table = table_markdown(summarize(trials, ["ipack", "slow"]))
    assert "slow: density x1.00, time x15" in table  # 0.55 / 0.55, 45 s / 3 s
    assert "Density bound 0.700" in table


def test_deterministic_free_search_is_identical_across_executors():
    """Work budgets instead of the clock: a search whose solves stop on their limit gives the
    same boxes in another process."""
    from ipack.semantics import apply_generator
    from ipack.solve.minbox import minbox

    scene = paper_scenes(1, 0)[0]
    sc, _ = apply_generator(scene.with_settings(time_limit=0.5, threads=1, deterministic=True), "knowledge")
    r1 = minbox(sc, shape="free", protocol="ipack", prefer_growth=0.1)
    r2 = minbox(sc, shape="free", protocol="ipack", prefer_growth=0.1)
    assert any(c.status.value == "feasible" for c in r1.calls)  # a limit, not a proof, ended one
    assert [(c.dims, c.status) for c in r1.calls] == [(c.dims, c.status) for c in r2.calls]
    kw = dict(
        protocol="ipack", shape="free", time_limit=0.5, prefer_growth=0.1, deterministic=True, progress=False
    )
    a = run_trials([scene], ["ipack"], executor="serial", **kw)
    b = run_trials([scene], ["ipack"], executor="process", workers=1, **kw)
    assert a[0].status == "ok" and a[0].validated and a[0].dims == r1.dims
    assert [(t.density, t.C, t.dims, t.calls) for t in a] == [(t.density, t.C, t.dims, t.calls) for t in b]


def test_min_support_and_plan_shapes_reach_the_search(monkeypatch):
    """``--min-support`` and ``--plan-shapes`` change the scene the box search gets."""
    import ipack.bench.harness as harness
    from ipack.model.item import Shape

    seen = []

    def fake_minbox(scene, *args, **kwargs):
        seen.append(scene)
        raise IpackError("stop here")

    monkeypatch.setattr(harness, "minbox", fake_minbox)
    sc = paper_scenes(1, 0)
    kw = dict(time_limit=1, executor="serial", progress=False)
    t = run_trials(sc, ["ipack"], min_support=0.45, plan_shapes="box-base", **kw)[0]
    assert t.status == "error" and "stop here" in t.error
    assert seen[0].settings.min_support == 0.45
    assert all(it.shape is Shape.BOX and it.stack_base for it in seen[0].items)
    run_trials(sc, ["ipack"], **kw)
    assert seen[1].settings.min_support == sc[0].settings.min_support
    assert [it.resolved_shape for it in seen[1].items] == [it.resolved_shape for it in sc[0].items]
    with pytest.raises(IpackError, match="unknown plan shapes 'cubes'"):
        run_trials(sc, ["ipack"], plan_shapes="cubes", **kw)
