"""One benchmark harness for ``ipack bench paper | scale | solvers``.

A trial = (instance scene, method): the min-box protocol with the method as feasibility oracle,
then metrics of the final plan. Trials run serially, in a local process pool (default) or as
Ray tasks (``--executor ray``, extra ``ipack[ray]``; ``RAY_ADDRESS`` selects a cluster); each
CP-SAT solve uses one thread so results do not depend on the executor.
"""

from __future__ import annotations

import csv
import os
import statistics
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from enum import StrEnum
from functools import lru_cache
from pathlib import Path
from typing import Any

from pydantic import BaseModel, Field
from rich.progress import Progress

from ipack.bench.instances import check_plan_shapes, planned_shapes
from ipack.bench.methods import get_method
from ipack.errors import IpackError, MissingDependencyError
from ipack.metrics import PreferenceTable, consistency, load_preferences
from ipack.model import Scene
from ipack.pipeline import minbox
from ipack.typed import Vec3


class TrialStatus(StrEnum):
    """How a trial ended."""

    OK = "ok"
    NO_BOX = "no-box"  # the search found no box that holds the items
    ERROR = "error"  # the method failed (message in ``Trial.error``)


class Trial(BaseModel):
    """Everything measured for one (instance, method)."""

    instance: str
    method: str
    n_items: int
    status: TrialStatus = TrialStatus.OK
    density: float | None = None
    C: int | None = None
    N_o: int | None = None
    unscored: int | None = None
    time_per_box_s: float | None = Field(None, description="The whole search: the paper's time per box.")
    per_call_s: float | None = None
    max_call_s: float | None = None
    total_s: float = 0.0
    calls: int = 0
    timed_out_calls: int = 0
    validated: bool | None = None
    constraints: int = 0
    dims: Vec3 | None = None
    density_bound: float | None = Field(
        None,
        description="The items' volumes over their bounding boxes' volumes: no box that holds the "
        "bounding boxes without overlap reaches a higher density (a property of the instance).",
    )
    error: str = ""


class MethodSummary(BaseModel):
    """Means and medians over one method's successful trials; failures counted."""

    trials: int
    ok: int
    failed: int
    validated: int
    mean_density: float | None = None
    median_density: float | None = None
    mean_C: float | None = None
    median_C: float | None = None
    mean_N_o: float | None = None
    median_N_o: float | None = None
    mean_time_per_box_s: float | None = None
    median_time_per_box_s: float | None = None
    mean_per_call_s: float | None = None
    median_per_call_s: float | None = None
    mean_calls: float | None = None
    median_calls: float | None = None
    aC: float | None = Field(None, description="Mean C (the paper's aC).")
    mean_density_bound: float | None = None
    unscored: int = 0


@dataclass(frozen=True)
class TrialSpec:
    """A picklable description of one trial."""

    scene_json: str
    method: str
    protocol: str
    time_limit: float
    prefs: str | None = None
    theta: float = 0.4
    shape: str = "paper"
    prefer_growth: float = 0.0
    budget: float | None = None  # seconds for the whole box search
    #: CP-SAT solves stop on a deterministic work budget (``Settings.deterministic``)
    deterministic: bool = False
    #: supported share of a footprint (``Settings.min_support``); None: the scene's
    min_support: float | None = None
    #: the shapes the planner sees (``ipack.bench.instances.PLAN_SHAPES``; a benchmark proxy)
    plan_shapes: str = "real"


@lru_cache(maxsize=4)
def _prefs(path: str | None) -> PreferenceTable:
    """The evaluation table, read once per process."""
    return load_preferences(path)


def density_bound(scene: Scene) -> float:
    """Sum of item volumes over the sum of their bounding-box volumes: the density of a
    gap-free packing of the bounding boxes, which no plan can exceed."""
    return scene.item_volume / sum(it.box_volume for it in scene.items)


def run_trial(spec: TrialSpec) -> Trial:
    """Run one trial; failures are recorded, never raised."""
    extra = {} if spec.min_support is None else {"min_support": spec.min_support}
    scene = Scene.model_validate_json(spec.scene_json).with_settings(
        time_limit=spec.time_limit, threads=1, deterministic=spec.deterministic, **extra
    )
    scene = planned_shapes(scene, spec.plan_shapes)
    t0 = time.perf_counter()
    trial = Trial(
        instance=scene.name,
        method=spec.method,
        n_items=len(scene.items),
        density_bound=density_bound(scene),
    )
    try:
        method = get_method(spec.method)
        run = method.base(scene)
        res = minbox(
            run,
            method.generator,
            solver=None if method.external else method.backend,
            protocol=spec.protocol,
            shape=spec.shape,
            check=method.check if method.external else None,
            prefer_growth=spec.prefer_growth,
            budget=spec.budget,
        )
        if res.derivation is not None:
            trial.constraints = run.constraints.merged(res.derivation.generated).n_hard
        trial.calls = res.solver_calls
        trial.per_call_s = res.per_call_s
        trial.max_call_s = max((c.seconds for c in res.calls if c.solved), default=None)
        trial.timed_out_calls = sum(c.status.value == "unknown" for c in res.calls)
        if res.plan is None:
            trial.status = TrialStatus.NO_BOX
        else:
            trial.density, trial.dims = res.density, res.dims
            trial.validated = res.plan.validated
            rep = consistency(run, res.plan, _prefs(spec.prefs), theta=spec.theta, strict=False)
            trial.C, trial.N_o, trial.unscored = rep.c, rep.n_o, len(rep.unscored)
    except (IpackError, ImportError) as e:
        trial.status, trial.error = TrialStatus.ERROR, f"{type(e).__name__}: {e}"
    trial.total_s = time.perf_counter() - t0
    trial.time_per_box_s = trial.total_s
    return trial


def run_trials(
    scenes: Sequence[Scene],
    methods: Sequence[str],
    protocol: str = "paper",
    time_limit: float = 30.0,
    executor: str = "process",
    workers: int | None = None,
    prefs: str | None = None,
    theta: float = 0.4,
    progress: bool = True,
    shape: str = "paper",
    prefer_growth: float = 0.0,
    budget: float | None = None,
    deterministic: bool = False,
    min_support: float | None = None,
    plan_shapes: str = "real",
) -> list[Trial]:
    """Every method on every scene; results in (scene, method) order whatever the executor.
    With ``deterministic`` every CP-SAT solve stops on a work budget instead of the clock, so
    the results do not depend on machine load or executor (SCIP and packers keep the clock).
    ``min_support`` overrides every scene's supported share of a footprint; ``plan_shapes``
    plans with the proxy shapes ``ipack.bench.instances.PLAN_SHAPES`` names."""
    specs = [
        TrialSpec(
            sc.model_dump_json(),
            m,
            protocol,
            time_limit,
            prefs,
            theta,
            shape,
            prefer_growth,
            budget,
            deterministic,
            min_support,
            plan_shapes,
        )
        for sc in scenes
        for m in methods
    ]
    check_plan_shapes(plan_shapes)  # a bad mode fails before any work starts
    for m in methods:
        get_method(m)  # unknown names fail before any work starts
    results: list[Trial] = []
    with Progress(disable=not progress, transient=True) as bar:
        task = bar.add_task(f"{len(specs)} trials", total=len(specs))
        if executor == "serial":
            for s in specs:
                results.append(run_trial(s))
                bar.advance(task)
        elif executor == "process":
            n = workers or max(1, min(len(specs), os.cpu_count() or 1))
            with ProcessPoolExecutor(max_workers=n) as pool:
                for t in pool.map(run_trial, specs):
                    results.append(t)
                    bar.advance(task)
        elif executor == "ray":
            results = _ray_map(specs, workers, lambda: bar.advance(task))
        else:
            raise IpackError(f"unknown executor '{executor}'; choose serial, process or ray")
    return results


def _ray_map(
    specs: list[TrialSpec], workers: int | None, done: Callable[[], None] = lambda: None
) -> list[Trial]:
    """Run the trials as Ray tasks (one CPU each) on the cluster at ``RAY_ADDRESS``, or on a
    local Ray instance started here; results come back in the order of ``specs``."""
    try:
        import ray
    except ImportError:
        raise MissingDependencyError("ray", "ray", "--executor ray") from None
    started = False
    if not ray.is_initialized():
        address = os.environ.get("RAY_ADDRESS")
        kw: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        if address:
            kw["address"] = address
        else:
            kw["num_cpus"] = workers or os.cpu_count() or 1
        ray.init(**kw)
        started = True
    try:
        task = ray.remote(num_cpus=1)(run_trial)
        refs = [task.remote(s) for s in specs]
        pending = list(refs)
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for _ in ready:
                done()
        return list(ray.get(refs))
    finally:
        if started:
            ray.shutdown()


def _stats(values: Sequence[float | None]) -> tuple[float | None, float | None]:
    xs = [x for x in values if x is not None]
    return (statistics.mean(xs), statistics.median(xs)) if xs else (None, None)


def summarize(trials: Sequence[Trial], methods: Sequence[str]) -> dict[str, MethodSummary]:
    """Mean and median of every metric per method; failures counted."""
    out: dict[str, MethodSummary] = {}
    for m in methods:
        rows = [t for t in trials if t.method == m]
        ok = [t for t in rows if t.status is TrialStatus.OK]
        s: dict[str, float | None] = {
            "trials": len(rows),
            "ok": len(ok),
            "failed": len(rows) - len(ok),
            "validated": sum(bool(t.validated) for t in ok),
            "mean_density_bound": _stats([t.density_bound for t in rows])[0],
            "unscored": sum(t.unscored or 0 for t in ok),
        }
        for key in ("density", "C", "N_o", "time_per_box_s", "per_call_s", "calls"):
            s[f"mean_{key}"], s[f"median_{key}"] = _stats([getattr(t, key) for t in ok])
        out[m] = MethodSummary.model_validate(s | {"aC": s["mean_C"]})
    return out


def _fmt(v: Any, spec: str) -> str:
    return "-" if v is None else format(v, spec)


def table_markdown(summary: dict[str, MethodSummary], title: str = "") -> str:
    """The layout of the paper's Table I (means over trials; medians in brackets)."""
    lines = [f"**{title}**", ""] if title else []
    lines += [
        "| | Density | aC (↓) | N_o | Time [s] | valid plans | failed |",
        "|---|---|---|---|---|---|---|",
    ]
    for m, s in summary.items():
        lines.append(
            f"| {m} | {_fmt(s.mean_density, '.3f')} ({_fmt(s.median_density, '.3f')}) "
            f"| {_fmt(s.aC, '.2f')} | {_fmt(s.mean_N_o, '.1f')} "
            f"| {_fmt(s.mean_time_per_box_s, '.3f')} ({_fmt(s.median_time_per_box_s, '.3f')})"
            f" | {s.validated}/{s.ok} | {s.failed} |"
        )
    ref = summary.get("ipack")
    if ref and ref.mean_density and ref.mean_time_per_box_s:
        parts = []
        for m, s in summary.items():
            if m == "ipack" or not s.mean_density or not s.mean_time_per_box_s:
                continue
            parts.append(
                f"{m}: density x{ref.mean_density / s.mean_density:.2f}, "
                f"time x{s.mean_time_per_box_s / ref.mean_time_per_box_s:.3g}"
            )
        if parts:
            lines += [
                "",
                "ipack against each method (ipack's mean density over the method's; the "
                "method's mean time over ipack's): " + "; ".join(parts) + ".",
            ]
    bounds = {round(s.mean_density_bound, 3) for s in summary.values() if s.mean_density_bound is not None}
    if len(bounds) == 1:
        lines += [
            "",
            f"Density bound {bounds.pop():.3f}: the items' volumes over their bounding "
            "boxes' volumes (mean over trials); no packing exceeds it.",
        ]
    return "\n".join(lines) + "\n"


def write_csv(trials: Sequence[Trial], path: Path) -> None:
    """Every trial, one row each."""
    rows = [t.model_dump() for t in trials]
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]) if rows else ["instance"])
        w.writeheader()
        w.writerows(rows)


def write_outputs(
    trials: Sequence[Trial], methods: Sequence[str], out: Path, title: str, scaling: bool = False
) -> tuple[str, list[Path]]:
    """Markdown table, CSV of every trial and the figures, all under ``out``."""
    from ipack.bench import plots

    out.mkdir(parents=True, exist_ok=True)
    summary = summarize(trials, methods)
    md = table_markdown(summary, title)
    files = [out / "table.md", out / "trials.csv"]
    files[0].write_text(md, encoding="utf-8")
    write_csv(trials, files[1])
    files.append(plots.density_vs_ac(trials, methods, out / "density_vs_aC.png"))
    files.append(plots.time_per_method(trials, methods, out / "time_per_method.png"))
    if scaling:
        md += "\n" + scaling_markdown(trials, methods)
        files[0].write_text(md, encoding="utf-8")
        files.append(plots.scaling(trials, methods, out / "scaling.png"))
    return md, files


def scaling_markdown(trials: Sequence[Trial], methods: Sequence[str]) -> str:
    """Per method and item count: density, aC, search time, time per solver call, validity."""
    lines = [
        "| method | n | density | aC | time per box [s] | per call [s] | max per call [s] | valid |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for m in methods:
        for n in sorted({t.n_items for t in trials if t.method == m}):
            ok = [t for t in trials if t.method == m and t.n_items == n and t.status is TrialStatus.OK]
            rows = [t for t in trials if t.method == m and t.n_items == n]
            dens, _ = _stats([t.density for t in ok])
            ac, _ = _stats([t.C for t in ok])
            tb, _ = _stats([t.time_per_box_s for t in ok])
            pc, _ = _stats([t.per_call_s for t in ok])
            mx = max((t.max_call_s or 0 for t in ok), default=None)
            lines.append(
                f"| {m} | {n} | {_fmt(dens, '.3f')} | {_fmt(ac, '.2f')} | "
                f"{_fmt(tb, '.2f')} | {_fmt(pc, '.3f')} | {_fmt(mx, '.2f')} | "
                f"{sum(bool(t.validated) for t in ok)}/{len(rows)} |"
            )
    return "\n".join(lines) + "\n"
