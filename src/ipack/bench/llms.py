"""``ipack bench llms``: the paper's Table II (model sensitivity) for any set of generators.

Same instances for every model (the paper's set: 4 fragile + 5 other items per trial), the
paper's min-box protocol with CP-SAT. Per model: density, aC, N_o, optimisation time (the
min-box search, API latency excluded), API latency separately, token usage and failures.
``knowledge`` (offline) is always a row.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence

from pydantic import BaseModel
from rich.progress import Progress

from ipack.bench.harness import TrialStatus
from ipack.bench.instances import grocery_set, paper_scenes
from ipack.errors import IpackError
from ipack.metrics import PreferenceTable, consistency, load_preferences
from ipack.model import Scene
from ipack.pipeline import generator, minbox

PLAIN = ("knowledge", "knowledge-embed", "none")


class LLMTrial(BaseModel):
    """One (scene, model): generation figures, then the min-box search's result."""

    scene: str
    model: str
    status: TrialStatus = TrialStatus.OK
    generate_s: float | None = None
    api_latency_s: float = 0.0
    input_tokens: int = 0
    output_tokens: int = 0
    cached: bool = False
    source: str = ""
    constraints: int = 0
    opt_s: float | None = None
    density: float | None = None
    C: int | None = None
    N_o: int | None = None
    validated: bool | None = None
    error: str = ""


class LLMSummary(BaseModel):
    """One model's row of Table II (means over its successful trials)."""

    trials: int
    ok: int
    failed: int
    density: float | None = None
    aC: float | None = None
    N_o: float | None = None
    opt_s: float | None = None
    api_latency_s: float | None = None
    input_tokens: int = 0
    output_tokens: int = 0
    cached: int = 0
    validated: int = 0
    errors: list[str] = []


class LLMBenchConfig(BaseModel):
    """What was run."""

    models: list[str]
    trials: int
    seed: int
    set: str
    time_limit: float
    protocol: str
    shape: str
    prefs: str
    theta: float


class LLMBenchReport(BaseModel):
    """Every trial and the per-model summary, in the order of ``config.models``."""

    config: LLMBenchConfig
    trials: list[LLMTrial]
    summary: dict[str, LLMSummary]


def generator_spec(model: str) -> str:
    """'openai/gpt-5' -> 'llm:openai/gpt-5'; generator names are kept as they are."""
    m = model.strip()
    if m in PLAIN or m.startswith(("llm:", "vote:", "vote-union:")):
        return m
    return f"llm:{m}"


def _scenes(dataset: str, trials: int, seed: int) -> list[Scene]:
    if dataset == "hope":
        return paper_scenes(trials, seed)
    if dataset == "grocery":
        return grocery_set(trials, seed)
    raise IpackError(f"unknown set '{dataset}'; choose hope or grocery")


def run_llm_trial(
    sc: Scene,
    spec: str,
    prefs: PreferenceTable,
    protocol: str = "paper",
    shape: str = "paper",
    theta: float = 0.4,
    cache: bool = True,
) -> LLMTrial:
    """One model on one scene; a failure is recorded on the row, never raised."""
    row = LLMTrial(scene=sc.name, model=spec)
    try:
        res = minbox(sc, generator(spec, cache=cache), solver="cpsat", protocol=protocol, shape=shape)
        d = res.derivation
        assert d is not None  # ipack.minbox records it
        row.generate_s, row.source, row.opt_s = d.seconds, d.source, res.total_s
        row.api_latency_s = float(d.stats.get("latency_s", 0.0))
        row.input_tokens = int(d.stats.get("input_tokens", 0))
        row.output_tokens = int(d.stats.get("output_tokens", 0))
        row.cached = bool(d.stats.get("cached", False))
        row.constraints = sc.constraints.merged(d.generated).n_hard
        if res.plan is None:
            row.status = TrialStatus.NO_BOX
            return row
        rep = consistency(sc, res.plan, prefs, theta=theta, strict=False)
        row.density, row.C, row.N_o, row.validated = res.density, rep.c, rep.n_o, res.plan.validated
    except IpackError as e:
        row.status, row.error = TrialStatus.ERROR, f"{type(e).__name__}: {e}"[:400]
    return row


def run_llm_bench(
    models: list[str],
    trials: int = 10,
    seed: int = 0,
    dataset: str = "hope",
    time_limit: float = 30.0,
    protocol: str = "paper",
    shape: str = "paper",
    prefs_path: str | None = None,
    theta: float = 0.4,
    progress: bool = True,
    cache: bool = True,
) -> LLMBenchReport:
    """Every model on the same seeded scenes; failures are recorded as rows, never raised."""
    specs = [generator_spec(m) for m in models]
    if "knowledge" not in specs:
        specs.insert(0, "knowledge")
    scenes = _scenes(dataset, trials, seed)
    prefs = load_preferences(prefs_path)
    rows: list[LLMTrial] = []
    with Progress(disable=not progress, transient=True) as bar:
        task = bar.add_task("llms", total=len(scenes) * len(specs))
        for sc in scenes:
            sc = sc.with_settings(time_limit=time_limit, threads=1)
            for spec in specs:
                bar.update(task, description=f"{sc.name} / {spec[:40]}")
                rows.append(run_llm_trial(sc, spec, prefs, protocol, shape, theta, cache))
                bar.advance(task)
    config = LLMBenchConfig(
        models=specs,
        trials=trials,
        seed=seed,
        set=dataset,
        time_limit=time_limit,
        protocol=protocol,
        shape=shape,
        prefs=prefs.source,
        theta=theta,
    )
    summary = {s: _summary([r for r in rows if r.model == s]) for s in specs}
    return LLMBenchReport(config=config, trials=rows, summary=summary)


def _mean(values: Sequence[float | None]) -> float | None:
    xs = [x for x in values if x is not None]
    return statistics.mean(xs) if xs else None


def _summary(rows: list[LLMTrial]) -> LLMSummary:
    ok = [r for r in rows if r.status is TrialStatus.OK]
    return LLMSummary(
        trials=len(rows),
        ok=len(ok),
        failed=len(rows) - len(ok),
        density=_mean([r.density for r in ok]),
        aC=_mean([r.C for r in ok]),
        N_o=_mean([r.N_o for r in ok]),
        opt_s=_mean([r.opt_s for r in ok]),
        api_latency_s=_mean([r.api_latency_s for r in ok]),
        input_tokens=sum(r.input_tokens for r in ok),
        output_tokens=sum(r.output_tokens for r in ok),
        cached=sum(r.cached for r in ok),
        validated=sum(bool(r.validated) for r in ok),
        errors=sorted({r.error for r in rows if r.error})[:3],
    )


def llm_table_markdown(report: LLMBenchReport) -> str:
    """The layout of the paper's Table II, plus latency, tokens and failures."""

    def f(v: float | None, fmt: str) -> str:
        return "-" if v is None else format(v, fmt)

    lines = [
        "| | Density | aC (↓) | N_o | Time [s] | API latency [s] | tokens in/out | cached | failed |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for m, s in report.summary.items():
        label = m.split("?", 1)[0] if m.startswith("llm:") else m  # options (URLs) omitted
        lines.append(
            f"| {label} | {f(s.density, '.3f')} | {f(s.aC, '.2f')} | "
            f"{f(s.N_o, '.1f')} | {f(s.opt_s, '.3f')} | "
            f"{f(s.api_latency_s, '.3f')} | {s.input_tokens}/{s.output_tokens}"
            f" | {s.cached}/{s.ok} | {s.failed} |"
        )
    return "\n".join(lines) + "\n"
