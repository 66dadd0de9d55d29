"""``ipack bench llms``: the paper's Table II (model sensitivity) for any set of generators.

Same instances for every model (the paper's set: 4 fragile + 5 other items per trial), the
paper's min-box protocol with CP-SAT. Per model: density, aC, N_o, optimisation time (the
min-box search, API latency excluded), API latency separately, token usage and failures.
``knowledge`` (offline) is always a row.
"""

from __future__ import annotations

import statistics
from typing import Any

from rich.progress import Progress

from ipack.bench.instances import grocery_set, paper_scenes
from ipack.errors import IpackError
from ipack.metrics import consistency, load_preferences
from ipack.pipeline import generator, minbox

PLAIN = ("knowledge", "knowledge-embed", "none")


def generator_spec(model: str) -> str:
    """'openai/gpt-5' -> 'llm:openai/gpt-5'; generator names are kept as they are."""
    m = model.strip()
    if m in PLAIN or m.startswith(("llm:", "vote:", "vote-union:")):
        return m
    return f"llm:{m}"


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
) -> dict[str, Any]:
    """Every model on the same seeded scenes; failures are recorded as rows, never raised."""
    specs = [generator_spec(m) for m in models]
    if "knowledge" not in specs:
        specs.insert(0, "knowledge")
    if dataset == "hope":
        scenes = paper_scenes(trials, seed)
    elif dataset == "grocery":
        scenes = grocery_set(trials, seed)
    else:
        raise IpackError(f"unknown set '{dataset}'; choose hope or grocery")
    prefs = load_preferences(prefs_path)
    rows: list[dict[str, Any]] = []
    with Progress(disable=not progress, transient=True) as bar:
        task = bar.add_task("llms", total=len(scenes) * len(specs))
        for sc in scenes:
            sc = sc.with_settings(time_limit=time_limit, threads=1)
            for spec in specs:
                bar.update(task, description=f"{sc.name} / {spec[:40]}")
                row: dict[str, Any] = {"scene": sc.name, "model": spec, "status": "ok"}
                try:
                    res = minbox(
                        sc, generator(spec, cache=cache), solver="cpsat", protocol=protocol, shape=shape
                    )
                    d = res.derivation
                    assert d is not None  # ipack.minbox records it
                    st = d.stats
                    row |= {
                        "generate_s": d.seconds,
                        "api_latency_s": st.get("latency_s", 0.0),
                        "input_tokens": st.get("input_tokens", 0),
                        "output_tokens": st.get("output_tokens", 0),
                        "cached": bool(st.get("cached", False)),
                        "source": d.source,
                        "constraints": len(sc.constraints.merged(d.generated)),
                        "opt_s": res.total_s,
                    }
                    if res.plan is None:
                        row["status"] = "no-box"
                    else:
                        rep = consistency(sc, res.plan, prefs, theta=theta, strict=False)
                        row |= {
                            "density": res.density,
                            "C": rep.c,
                            "N_o": rep.n_o,
                            "validated": res.plan.validated,
                        }
                except IpackError as e:
                    row |= {"status": "error", "error": f"{type(e).__name__}: {e}"[:400]}
                rows.append(row)
                bar.advance(task)
    summary = {s: _summary([r for r in rows if r["model"] == s]) for s in specs}
    return {
        "config": {
            "models": specs,
            "trials": trials,
            "seed": seed,
            "set": dataset,
            "time_limit": time_limit,
            "protocol": protocol,
            "shape": shape,
            "prefs": prefs.source,
            "theta": theta,
        },
        "trials": rows,
        "summary": summary,
    }


def _mean(xs: list[Any]) -> float | None:
    xs = [x for x in xs if x is not None]
    return statistics.mean(xs) if xs else None


def _summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    ok = [r for r in rows if r["status"] == "ok"]
    return {
        "trials": len(rows),
        "ok": len(ok),
        "failed": len(rows) - len(ok),
        "density": _mean([r.get("density") for r in ok]),
        "aC": _mean([r.get("C") for r in ok]),
        "N_o": _mean([r.get("N_o") for r in ok]),
        "opt_s": _mean([r.get("opt_s") for r in ok]),
        "api_latency_s": _mean([r.get("api_latency_s") for r in ok]),
        "input_tokens": sum(r.get("input_tokens", 0) for r in ok),
        "output_tokens": sum(r.get("output_tokens", 0) for r in ok),
        "cached": sum(bool(r.get("cached")) for r in ok),
        "validated": sum(bool(r.get("validated")) for r in ok),
        "errors": sorted({r["error"] for r in rows if r.get("error")})[:3],
    }


def llm_table_markdown(report: dict[str, Any]) -> str:
    """The layout of the paper's Table II, plus latency, tokens and failures."""
    f = lambda v, fmt: "-" if v is None else format(v, fmt)
    lines = [
        "| | Density | aC (↓) | N_o | Time [s] | API latency [s] | tokens in/out | cached | failed |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for m, s in report["summary"].items():
        label = m.split("?", 1)[0] if m.startswith("llm:") else m  # options (URLs) omitted
        lines.append(
            f"| {label} | {f(s['density'], '.3f')} | {f(s['aC'], '.2f')} | "
            f"{f(s['N_o'], '.1f')} | {f(s['opt_s'], '.3f')} | "
            f"{f(s['api_latency_s'], '.3f')} | {s['input_tokens']}/{s['output_tokens']}"
            f" | {s['cached']}/{s['ok']} | {s['failed']} |"
        )
    return "\n".join(lines) + "\n"
