"""``ipack bench ...`` for the stages around packing: semantics, LLMs, perception, the full
system in simulation, the service and the robustness campaign (merged into ``ipack bench``)."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Optional

import typer

from ipack.cli.common import (
    DeterministicOpt,
    JsonOpt,
    NoCacheOpt,
    PreferGrowthOpt,
    console,
    emit_json,
    err_console,
)
from ipack.errors import IpackError

app = typer.Typer()


@app.command("semantics")
def bench_semantics(
    n: int = typer.Option(10, "--n", help="Number of seeded BoxED scenes."),
    seed: int = typer.Option(0),
    solver: str = typer.Option("cpsat", "--solver"),
    time_limit: float = typer.Option(30.0, "--time-limit"),
    protocol: str = typer.Option("paper"),
    theta: float = typer.Option(0.4),
    prefs: Optional[str] = typer.Option(None, "--prefs", help="Evaluation preference CSV."),
    split: Optional[str] = typer.Option(
        None,
        "--split",
        help="participants | classes: refit the learned model per fold and score only unseen "
        "participants (or unseen classes and participants); --n is then scenes per fold.",
    ),
    k: int = typer.Option(4, "--k", help="Classes held out per fold (--split classes)."),
    folds: int = typer.Option(4, "--folds", help="Participant folds (--split participants)."),
    shape: str = typer.Option("paper", "--shape", help="paper (the authors' box family) or free (--split)."),
    deterministic: bool = DeterministicOpt,
    prefer_growth: float = PreferGrowthOpt,
    bound: Optional[float] = typer.Option(
        None,
        "--bound",
        help="Also run the training-table bound with this cut (--split participants): hard "
        "no-stack for every stacking the fold's training people put the other way round "
        "(P_train < cut).",
    ),
    explain: bool = typer.Option(
        False,
        "--explain",
        help="With --split: for each scene where knowledge needs a larger box than vanilla, the "
        "rules that cannot hold in vanilla's box (either way up), and whether each violated "
        "scene's box forces its violations.",
    ),
    as_json: bool = JsonOpt,
) -> None:
    """Vanilla vs knowledge-base vs oracle constraints: median density and aC; with --split,
    vanilla vs rules vs learned vs both on held-out participants or classes."""
    from ipack.bench.semantics import print_semantics, run_semantics_bench

    if bound is not None and split is None:
        raise IpackError("--bound needs --split participants")
    if explain and split is None:
        raise IpackError("--explain needs --split participants or --split classes")
    if split is not None:
        from ipack.bench.semantics_split import print_split, run_split_bench

        rep = run_split_bench(
            split,
            n=n,
            seed=seed,
            k=k,
            folds=folds,
            solver=solver,
            time_limit=time_limit,
            protocol=protocol,
            theta=theta,
            progress=not as_json,
            shape=shape,
            prefer_growth=prefer_growth,
            deterministic=deterministic,
            bound_cut=bound,
            explain=explain,
        )
        if as_json:
            emit_json(rep)
        else:
            print_split(console, rep)
        return
    report = run_semantics_bench(
        n=n,
        seed=seed,
        solver=solver,
        time_limit=time_limit,
        protocol=protocol,
        theta=theta,
        prefs_path=prefs,
        progress=not as_json,
        deterministic=deterministic,
        prefer_growth=prefer_growth,
    )
    if as_json:
        emit_json(report)
    else:
        print_semantics(console, report)


@app.command("service")
def bench_service(
    requests_: int = typer.Option(100, "--requests", help="Concurrent plan requests."),
    items: int = typer.Option(6, "--items", help="Items per scene."),
    time_limit: float = typer.Option(5.0, "--time-limit"),
    workers: int = typer.Option(0, "--workers"),
    seed: int = typer.Option(0, "--seed"),
    as_json: bool = JsonOpt,
) -> None:
    """Start the service on loopback and send N plan requests at once; report p95."""
    from ipack.bench.instances import random_scenes
    from ipack.service import ServiceConfig
    from ipack.service.loadtest import load_test
    from ipack.service.testing import running_server

    scenes = [sc.with_settings(time_limit=time_limit) for sc in random_scenes(items, requests_, seed)]
    cfg = ServiceConfig(workers=workers) if workers else ServiceConfig()
    with running_server(cfg) as base:
        report = load_test(base, scenes)
    report["workers"] = cfg.workers
    if as_json:
        emit_json(report)
        return
    console.print(
        f"{report['requests']} concurrent plan requests ({items} items each, {cfg.workers} "
        f"solver threads): {report['ok']} ok, {report['errors']} errors, "
        f"{report['validated']} validated; throughput {report['throughput_rps']:.1f} req/s; "
        f"latency p50 {report['p50_s']:.2f} s, p95 {report['p95_s']:.2f} s, "
        f"max {report['max_s']:.2f} s",
        highlight=False,
    )


@app.command("perception")
def bench_perception(
    scenes: int = typer.Option(20, "--scenes"),
    items: int = typer.Option(6, "--items"),
    noise: str = typer.Option(
        "0,0.001,0.002,0.005,0.01", "--noise", help="Depth noise levels (std, metres)."
    ),
    seed: int = typer.Option(0, "--seed"),
    as_json: bool = JsonOpt,
    realistic: bool = typer.Option(
        False, "--realistic", help="PyBullet-rendered rooms with sensor noise, by tilt, noise and clutter."
    ),
    frames: int = typer.Option(10, "--frames", min=1, help="--realistic: frames per row."),
    seeds: str | None = typer.Option(
        None,
        "--seeds",
        help="--realistic: comma-separated bench seeds (frame seeds seed*1000...); only the "
        "45-degree / realistic noise / cluttered cell, a row per seed and one over all.",
    ),
    per_item: bool = typer.Option(
        False,
        "--per-item",
        help="--realistic --seeds: also list every found item's true and measured dims, every "
        "miss and every phantom (with the true items it overlaps), worst first.",
    ),
) -> None:
    """Recall, precision and dims error of the depth detector against depth noise."""
    from ipack.bench.perception import perception_markdown, realistic_markdown, run_perception_bench

    if (seeds is not None or per_item) and not realistic:
        raise IpackError("--seeds and --per-item apply to --realistic only")
    if per_item and seeds is None:
        raise IpackError("--per-item needs --seeds (the per-item list is of the default cell's frames)")
    if realistic:
        from ipack.bench.perception import outcomes_markdown, run_realistic_bench, run_realistic_seeds

        if seeds is not None:
            try:
                seed_list = [int(v) for v in seeds.split(",") if v.strip()]
            except ValueError:
                raise IpackError(f"--seeds: {seeds!r} is not a comma-separated list of integers") from None
            if not seed_list:
                raise IpackError("--seeds: no seed given")
            real = run_realistic_seeds(frames, seed_list, per_item)
        else:
            real = run_realistic_bench(frames, seed)
        if as_json:
            emit_json(real.model_dump(mode="json"))
        else:
            sys.stdout.write(realistic_markdown(real))
            if per_item:
                sys.stdout.write("\n" + outcomes_markdown(real))
        return
    levels = tuple(float(v) for v in noise.split(","))
    rep = run_perception_bench(scenes, items, levels, seed)
    if as_json:
        emit_json(rep.model_dump(mode="json"))
        return
    sys.stdout.write(perception_markdown(rep, scenes, items))


@app.command("system")
def bench_system(
    sizes: str = typer.Option("6,8,10,12", "--sizes"),
    trials: int = typer.Option(5, "--trials"),
    containers: int = typer.Option(2, "--containers", help="Candidate boxes (1 or 2)."),
    seed: int = typer.Option(0, "--seed"),
    constraints: str = typer.Option("knowledge", "--constraints"),
    out: Optional[Path] = typer.Option(None, "--out", help="Write results.json here."),
    as_json: bool = JsonOpt,
) -> None:
    """The paper's full-system evaluation in simulation: success rate and C per size."""
    from ipack.bench.system import run_system_bench, system_markdown

    rep = run_system_bench(tuple(int(v) for v in sizes.split(",")), trials, seed, containers, constraints)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(
            json.dumps(rep.model_dump(mode="json"), indent=2, default=str), encoding="utf-8"
        )
    if as_json:
        emit_json(rep.model_dump(mode="json"))
        return
    sys.stdout.write(system_markdown(rep))


@app.command("llms")
def bench_llms(
    models: str = typer.Option(
        "knowledge",
        "--models",
        help="Comma-separated: knowledge, "
        "provider/model specs (openai/gpt-5, anthropic/claude-sonnet-4-5, "
        "openai-compatible/<m>?base_url=...), vote:... ensembles.",
    ),
    trials: int = typer.Option(10, "--trials"),
    seed: int = typer.Option(0, "--seed"),
    dataset: str = typer.Option("hope", "--set", help="hope (the paper's set) or grocery."),
    time_limit: float = typer.Option(30.0, "--time-limit"),
    protocol: str = typer.Option("paper"),
    prefs: Optional[str] = typer.Option(None, "--prefs", help="Preference CSV for aC."),
    no_cache: bool = NoCacheOpt,
    out: Optional[Path] = typer.Option(None, "--out", help="Write table.md and trials.json."),
    as_json: bool = JsonOpt,
) -> None:
    """The paper's Table II: density, aC, N_o and time per constraint generator / model."""
    from ipack.bench.llms import llm_table_markdown, run_llm_bench
    from ipack.semantics.generators import split_specs

    report = run_llm_bench(
        split_specs(models),
        trials=trials,
        seed=seed,
        dataset=dataset,
        time_limit=time_limit,
        protocol=protocol,
        prefs_path=prefs,
        progress=not as_json,
        cache=not no_cache,
    )
    md = llm_table_markdown(report)
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "table.md").write_text(md, encoding="utf-8")
        (out / "trials.json").write_text(report.model_dump_json(indent=2), encoding="utf-8")
    if as_json:
        emit_json(report.model_dump(mode="json"))
        return
    console.print(
        f"[bold]bench llms[/]: {trials} trials, set {dataset}, seed {seed}; "
        "Time = min-box optimisation without API latency",
        highlight=False,
    )
    sys.stdout.write(md)
    for m, s in report.summary.items():
        for e in s.errors:
            err_console.print(f"{m}: {e}", highlight=False, markup=False, soft_wrap=True)


@app.command("robustness")
def bench_robustness(
    size: int = typer.Option(
        100,
        "--size",
        help="Scenes, bodies and submissions per category (the time-limit rows always plan "
        "10, 100, the supported size, 1,000 and 10,000 items).",
    ),
    seed: int = typer.Option(0, "--seed"),
    time_limit: float = typer.Option(2.0, "--time-limit", help="Seconds per plan in the time-limit rows."),
    as_json: bool = JsonOpt,
) -> None:
    """The issue-17 fuzz and fault campaign: tried / passed / failed per category."""
    from ipack.bench.robustness import robustness, table

    if not 1 <= size <= 100_000 or not 0 < time_limit <= 600:
        raise IpackError("--size must be 1..100000 and --time-limit in (0, 600] s")
    rows = robustness(size, seed, time_limit, progress=lambda s: err_console.print(f"running: {s}"))
    if as_json:
        emit_json(
            [
                {
                    "category": r.category,
                    "tried": r.tried,
                    "passed": r.passed,
                    "failed": r.failed,
                    "notes": r.notes,
                }
                for r in rows
            ]
        )
        return
    console.print(table(rows), markup=False, highlight=False)
