"""Shared fixtures and helpers, including an independent numpy plan checker."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ipack import Container, Item, Plan, Scene
from ipack.model.io import demo_scene
from ipack.solve import available

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data"
EXACT = [s for s in ("cpsat", "scip") if s in available()]
ALL = [s for s in ("greedy", "cpsat", "scip") if s in available()]


@pytest.fixture(autouse=True)
def _private_cache(tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch) -> None:
    """Every test gets its own LLM answer cache and no provider keys from the environment."""
    monkeypatch.setenv("IPACK_CACHE_DIR", str(tmp_path_factory.mktemp("cache")))
    for k in ("OPENAI_API_KEY", "ANTHROPIC_API_KEY", "GEMINI_API_KEY", "GOOGLE_API_KEY"):
        monkeypatch.delenv(k, raising=False)


@pytest.fixture
def llm_server():
    """A local stand-in speaking the OpenAI and Anthropic HTTP protocols."""
    from tests.support.llm_server import StandIn

    s = StandIn().start()
    yield s
    s.stop()


@pytest.fixture
def demo() -> Scene:
    return demo_scene()


def cubes(n: int, side: float, box: tuple[float, float, float], **settings: object) -> Scene:
    """``n`` equal cubes and one container."""
    items = [Item(id=f"c{i}", dims=(side, side, side), mass=0.1) for i in range(n)]
    sc = Scene(items=items, containers=[Container(id="box", dims=box)])
    return sc.with_settings(**settings) if settings else sc


def independent_check(scene: Scene, plan: Plan) -> list[str]:
    """A second, differently written validity check (numpy, volumes and probe points)."""
    errs: list[str] = []
    if not plan.status.has_solution:
        return errs
    ids = [it.id for it in scene.items]
    pl = {p.item_id: p for p in plan.placements}
    if sorted(pl) != sorted(ids):
        return ["placed ids differ from scene ids"]
    lo = np.array([pl[i].position for i in ids])
    hi = lo + np.array([pl[i].dims for i in ids])
    box = np.array(plan.container_dims)
    pad = scene.settings.padding
    eps = 1e-7
    # sizes are a permutation of the item's dims
    for k, i in enumerate(ids):
        if not np.allclose(sorted(hi[k] - lo[k]), sorted(scene.item(i).dims)):
            errs.append(f"{i}: size is not a permutation of dims")
    if (lo[:, :2] < pad - eps).any() or (hi[:, :2] > box[:2] - pad + eps).any():
        errs.append("item outside container (x/y)")
    if (lo[:, 2] < -eps).any() or (hi[:, 2] > box[2] + eps).any():
        errs.append("item outside container (z)")
    # intersection volume of boxes grown by `pad` horizontally must be zero
    grow = np.array([pad, pad, 0.0])
    glo, ghi = lo - grow + eps, hi + grow - eps
    inter = np.clip(np.minimum(ghi[:, None], ghi[None]) - np.maximum(glo[:, None], glo[None]), 0, None).prod(
        axis=2
    )
    np.fill_diagonal(inter, 0)
    for a, b in zip(*np.nonzero(np.triu(inter))):
        errs.append(f"{ids[a]} and {ids[b]} intersect")
    idx = {i: k for k, i in enumerate(ids)}
    area = np.clip(
        np.minimum(hi[:, None, :2], hi[None, :, :2]) - np.maximum(lo[:, None, :2], lo[None, :, :2]), 0, None
    ).prod(axis=2)
    for c in scene.constraints.no_stack_on:
        b, t = idx[c.bottom], idx[c.top]
        if area[b, t] > 1e-9 and lo[t, 2] + hi[t, 2] > lo[b, 2] + hi[b, 2]:
            errs.append(f"{c.top} above {c.bottom}")
    for c in scene.constraints.no_contact:
        a, b = idx[c.a], idx[c.b]
        g = np.array([max(c.gap, 2 * pad)] * 2 + [c.gap]) / 2
        ov = (np.minimum(hi[a] + g, hi[b] + g) - np.maximum(lo[a] - g, lo[b] - g)) > 1e-7
        if ov.all():
            errs.append(f"{c.a} touches {c.b}")
    if scene.settings.support:
        grid = scene.settings.grid
        flat = np.array([scene.item(i).flat_top(pl[i].orientation) for i in ids])
        for k in range(len(ids)):
            if lo[k, 2] <= grid + eps:
                continue
            touching = flat & (np.abs(lo[k, 2] - hi[:, 2]) <= grid + eps)
            touching[k] = False
            share = area[k, touching].sum() / np.prod(hi[k, :2] - lo[k, :2])
            if share < scene.settings.min_support - 1e-6:
                errs.append(f"{ids[k]} rests {share:.2f} of its footprint on flat tops")
    return errs


def run_cli(*args: str, cwd: Path | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run ``python -m ipack ARGS`` as a user would."""
    return subprocess.run(
        [sys.executable, "-m", "ipack", *args], capture_output=True, text=True, cwd=cwd, timeout=timeout
    )
