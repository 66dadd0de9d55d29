"""Benchmark figures (matplotlib, Agg)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ipack.bench.harness import Trial, TrialStatus


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(plt: Any, fig: Any, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def density_vs_ac(trials: Sequence[Trial], methods: Sequence[str], path: Path) -> Path:
    """Scatter of density against C per trial, one colour per method."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=120)
    for m in methods:
        pts = [(t.density, t.C) for t in trials if t.method == m and t.density is not None]
        if pts:
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], label=m, alpha=0.7)
    bounds = {t.instance: t.density_bound for t in trials if t.density_bound is not None}
    if bounds:
        ax.axvline(sum(bounds.values()) / len(bounds), color="grey", ls="--", label="density bound (mean)")
    ax.set_xlabel("density")
    ax.set_ylabel("C (violations per box, lower is better)")
    ax.legend()
    ax.grid(alpha=0.3)
    return _save(plt, fig, path)


def time_per_method(trials: Sequence[Trial], methods: Sequence[str], path: Path) -> Path:
    """Box plot of the time per box per method on a log scale."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 4.5), dpi=120)
    data = [
        [t.time_per_box_s for t in trials if t.method == m and t.status is TrialStatus.OK] for m in methods
    ]
    ax.boxplot([d or [float("nan")] for d in data], tick_labels=list(methods))
    ax.set_yscale("log")
    ax.set_ylabel("time per box [s] (log)")
    ax.grid(alpha=0.3, axis="y")
    return _save(plt, fig, path)


def scaling(trials: Sequence[Trial], methods: Sequence[str], path: Path) -> Path:
    """Density, aC and time against the number of items."""
    import statistics

    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), dpi=120)
    for m in methods:
        ns = sorted({t.n_items for t in trials if t.method == m})
        for ax, key in zip(axes, ("density", "C", "time_per_box_s")):
            ys = []
            for n in ns:
                v = [
                    getattr(t, key)
                    for t in trials
                    if t.method == m and t.n_items == n and getattr(t, key) is not None
                ]
                ys.append(statistics.mean(v) if v else float("nan"))
            ax.plot(ns, ys, marker="o", label=m)
    for ax, lab in zip(axes, ("density", "aC", "time per box [s]")):
        ax.set_xlabel("items n")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[2].set_yscale("log")
    axes[0].legend()
    return _save(plt, fig, path)
