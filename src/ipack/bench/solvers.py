"""``ipack bench solvers``: ipack's search against the paper's MILP on the same scenes.

Every method runs the same min-box protocol (default: the authors', 10 s per solve) on the
same seeded 9-item grocery scenes, serially and one thread per solve, so the times compare.
Pairs are matched by constraints: ``ipack`` (knowledge constraints, support) against
``paper-milp`` (the paper's MILP with the same knowledge constraints), ``vanilla`` against
``paper-milp:none``; the ratio table is scene by scene, measured in this one run. The
``decided by`` column counts how each box check of the search was settled (cheap proof,
greedy packing, CP-SAT, external solver).
"""

from __future__ import annotations

import statistics
import time
from collections import Counter
from pathlib import Path

from pydantic import BaseModel
from rich.console import Console
from rich.table import Table

from ipack.bench.instances import grocery_scenes
from ipack.bench.methods import get_method
from ipack.errors import IpackError
from ipack.model import Scene
from ipack.solve.minbox import minbox
from ipack.typed import Vec3

#: (method, its reference): knowledge constraints on, then off
DEFAULT_METHODS = ["ipack", "paper-milp", "vanilla", "paper-milp:none"]
_BACKENDS = ("cpsat", "scip", "greedy")


def _spec(name: str) -> str:
    """A bare backend name means that backend with the scene's own constraints."""
    return f"{name}:scene" if name in _BACKENDS else name


class SolverTrial(BaseModel):
    """One min-box search of one scene with one method (failures recorded, never raised)."""

    scene: str
    method: str
    status: str = "ok"  # ok, no-box or error
    error: str = ""
    time_s: float = 0.0
    density: float | None = None
    dims: Vec3 | None = None
    calls: int = 0
    solver_calls: int = 0
    max_call_s: float = 0.0
    validated: bool = False
    decided: dict[str, int] = {}  # what settled the box checks, with counts


class MethodSummary(BaseModel):
    """One method's trials: counts, medians and how the checks were decided."""

    trials: int
    ok: int
    validated: int
    median_density: float | None
    median_time_s: float | None
    max_time_s: float | None
    median_calls: int | float | None  # an int for an odd number of trials, as statistics.median gives
    decided: dict[str, int]


class SceneRatio(BaseModel):
    """One scene of a (method, reference) pair: reference time / method time, both densities."""

    scene: str
    time_ratio: float
    density: float | None
    density_ref: float | None
    not_worse: bool


class PairRatios(BaseModel):
    """A method against the paper's MILP with the same constraints, scene by scene."""

    method: str
    reference: str
    scenes: list[SceneRatio]
    median_time_ratio: float | None
    min_time_ratio: float | None
    density_not_worse: int


class SolverBenchConfig(BaseModel):
    n: int
    seed: int
    time_limit: float
    protocol: str
    shape: str
    methods: list[str]


class SolverBenchReport(BaseModel):
    """``ipack bench solvers``: every trial, per-method summaries, ratios to the paper's MILP."""

    config: SolverBenchConfig
    trials: list[SolverTrial]
    summary: dict[str, MethodSummary]
    ratios: list[PairRatios]


def run_one(scene: Scene, spec: str, protocol: str, shape: str, time_limit: float) -> SolverTrial:
    """One min-box search of ``scene`` with method ``spec``: density, time, calls, validity and
    how each check was decided. Failures are recorded, never raised."""
    method = get_method(spec)
    run = method.prepare(scene).with_settings(time_limit=time_limit, threads=1)
    t0 = time.perf_counter()
    try:
        res = minbox(
            run,
            solver=None if method.external else method.backend,
            protocol=protocol,
            shape=shape,
            check=method.check if method.external else None,
        )
    except (IpackError, ImportError) as e:
        return SolverTrial(
            scene=scene.name,
            method=spec,
            status="error",
            error=f"{type(e).__name__}: {e}",
            time_s=time.perf_counter() - t0,
        )
    return SolverTrial(
        scene=scene.name,
        method=spec,
        status="ok" if res.plan is not None else "no-box",
        time_s=time.perf_counter() - t0,
        density=res.density,
        dims=res.dims,
        calls=len(res.calls),
        solver_calls=res.solver_calls,
        max_call_s=max((c.seconds for c in res.calls), default=0.0),
        validated=bool(res.plan is not None and res.plan.validated),
        decided=dict(Counter(c.decided_by for c in res.calls)),
    )


def _summary(rows: list[SolverTrial]) -> MethodSummary:
    ok = [r for r in rows if r.status == "ok"]
    times = [r.time_s for r in ok]
    decided: Counter[str] = Counter()
    for r in ok:
        decided.update(r.decided)
    return MethodSummary(
        trials=len(rows),
        ok=len(ok),
        validated=sum(r.validated for r in ok),
        median_density=statistics.median(r.density for r in ok if r.density is not None) if ok else None,
        median_time_s=statistics.median(times) if times else None,
        max_time_s=max(times) if times else None,
        median_calls=statistics.median(r.calls for r in ok) if ok else None,
        decided=dict(decided),
    )


def _pairs(methods: list[str]) -> list[tuple[str, str]]:
    """(method, reference) pairs: every non-MILP method against the MILP with its constraints."""
    refs = {get_method(m).constraints: m for m in methods if m.split(":")[0] == "paper-milp"}
    return [
        (m, refs[get_method(m).constraints])
        for m in methods
        if m.split(":")[0] != "paper-milp" and get_method(m).constraints in refs
    ]


def _ratios(rows: list[SolverTrial], pair: tuple[str, str]) -> PairRatios:
    by = {(r.scene, r.method): r for r in rows}
    scenes = list(dict.fromkeys(r.scene for r in rows))
    out = []
    for s in scenes:
        a, b = by.get((s, pair[0])), by.get((s, pair[1]))
        if not a or not b or a.status != "ok" or b.status != "ok":
            continue
        assert a.density is not None and b.density is not None  # an ok search found a box
        out.append(
            SceneRatio(
                scene=s,
                time_ratio=b.time_s / max(a.time_s, 1e-9),
                density=a.density,
                density_ref=b.density,
                not_worse=a.density >= b.density - 1e-9,
            )
        )
    rs = [r.time_ratio for r in out]
    return PairRatios(
        method=pair[0],
        reference=pair[1],
        scenes=out,
        median_time_ratio=statistics.median(rs) if rs else None,
        min_time_ratio=min(rs) if rs else None,
        density_not_worse=sum(r.not_worse for r in out),
    )


def run_solver_bench(
    n: int = 5,
    seed: int = 0,
    solvers: list[str] | None = None,
    time_limit: float = 10.0,
    protocol: str = "paper",
    shape: str = "paper",
    csv_path: Path | None = None,
    progress: bool = True,
    executor: str = "serial",
) -> SolverBenchReport:
    """Run min-box on ``n`` seeded scenes with each method (``solvers``: method names or
    backends; default ipack, paper-milp, vanilla, paper-milp:none), serially; return every
    trial, per-method summaries and the scene-by-scene ratios to the paper's MILP."""
    if executor != "serial":
        raise IpackError("bench solvers runs serially (times compare only then)")
    methods = [_spec(s) for s in (solvers or DEFAULT_METHODS)]
    for m in methods:
        get_method(m)  # unknown names fail before any work starts
    _load_solvers()
    rows: list[SolverTrial] = []
    scenes = grocery_scenes(n, seed)
    for k, sc in enumerate(scenes):
        for m in methods:
            rows.append(run_one(sc, m, protocol, shape, time_limit))
        if progress:
            print(f"scene {k + 1}/{len(scenes)} done", flush=True)
    if csv_path:
        _write_csv(rows, csv_path)
    return SolverBenchReport(
        config=SolverBenchConfig(
            n=n, seed=seed, time_limit=time_limit, protocol=protocol, shape=shape, methods=methods
        ),
        trials=rows,
        summary={m: _summary([r for r in rows if r.method == m]) for m in methods},
        ratios=[_ratios(rows, p) for p in _pairs(methods)],
    )


def _load_solvers() -> None:
    """Import the solver libraries before any search is timed: loading them (OR-Tools' CP-SAT
    about 0.5 s, most of it pandas, which its module imports unconditionally) is a cost of the
    process, not of the first scene's search, and would otherwise land on whichever method
    happens to run first."""
    import importlib

    for mod in ("ortools.sat.python.cp_model", "pyscipopt"):
        try:
            importlib.import_module(mod)
        except ImportError:
            pass  # a method that needs it reports the error in its own trial


def _write_csv(rows: list[SolverTrial], path: Path) -> None:
    import csv

    dicts = [r.model_dump() for r in rows]
    keys = list(dict.fromkeys(k for r in dicts for k in r))
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(dicts)


def _f(v: float | None, fmt: str) -> str:
    return "-" if v is None else format(v, fmt)


def print_report(console: Console, report: SolverBenchReport) -> None:
    """Per-method medians, how the checks were decided, and the ratios to the paper's MILP."""
    cfg = report.config
    t = Table(
        title=f"bench solvers: {cfg.n} scenes, seed {cfg.seed}, protocol {cfg.protocol}, "
        f"shape {cfg.shape}, {cfg.time_limit:g} s per solve, one thread",
        title_justify="left",
    )
    for col in (
        "method",
        "median density",
        "median search [s]",
        "max search [s]",
        "median checks",
        "valid plans",
        "decided by (all checks)",
    ):
        t.add_column(col)
    for name, s in report.summary.items():
        t.add_row(
            name,
            _f(s.median_density, ".3f"),
            _f(s.median_time_s, ".3f"),
            _f(s.max_time_s, ".2f"),
            _f(s.median_calls, ".0f"),
            f"{s.validated}/{s.trials}",
            ", ".join(f"{k} {v}" for k, v in sorted(s.decided.items(), key=lambda kv: -kv[1])),
        )
    console.print(t)
    for rep in report.ratios:
        r = Table(title=f"{rep.reference} / {rep.method}, scene by scene", title_justify="left")
        for col in ("scene", "time ratio", f"density {rep.method}", f"density {rep.reference}"):
            r.add_column(col)
        for row in rep.scenes:
            r.add_row(
                row.scene,
                f"{row.time_ratio:.3g}x",
                _f(row.density, ".3f"),
                _f(row.density_ref, ".3f") + ("" if row.not_worse else " (higher)"),
            )
        console.print(r)
        console.print(
            f"{rep.reference} / {rep.method}: median time ratio "
            f"{_f(rep.median_time_ratio, '.3g')}x, "
            f"smallest {_f(rep.min_time_ratio, '.3g')}x; density equal or better on "
            f"{rep.density_not_worse}/{len(rep.scenes)} scenes",
            highlight=False,
        )
