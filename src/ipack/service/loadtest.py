"""A bounded load test of a running service: N concurrent plan requests over loopback."""

from __future__ import annotations

import asyncio
import statistics
import time
from typing import Any

from ipack.model import Plan, Scene


async def _one(client: Any, url: str, body: str, headers: dict[str, str]) -> tuple[float, int, str]:
    t0 = time.perf_counter()
    r = await client.post(url, content=body, headers=headers)
    return time.perf_counter() - t0, r.status_code, r.text


async def _run(
    base: str, scenes: list[Scene], concurrency: int, constraints: str, api_key: str | None, timeout: float
) -> dict[str, Any]:
    import httpx

    headers = {"content-type": "application/json"}
    if api_key:
        headers["x-api-key"] = api_key
    limits = httpx.Limits(max_connections=concurrency, max_keepalive_connections=concurrency)
    async with httpx.AsyncClient(timeout=timeout, limits=limits) as client:
        t0 = time.perf_counter()
        res = await asyncio.gather(
            *[
                _one(client, f"{base}/v1/plan?constraints={constraints}", sc.model_dump_json(), headers)
                for sc in scenes
            ]
        )
        wall = time.perf_counter() - t0
    lat = sorted(r[0] for r in res)
    ok = [r for r in res if r[1] == 200]
    plans = [Plan.model_validate_json(r[2]) for r in ok]
    names = [p.scene_name for p in plans]
    return {
        "requests": len(scenes),
        "concurrency": concurrency,
        "ok": len(ok),
        "errors": len(res) - len(ok),
        "status_codes": sorted({r[1] for r in res}),
        "validated": sum(p.validated for p in plans),
        "answered_each_once": sorted(names) == sorted(sc.name for sc in scenes),
        "wall_s": wall,
        "throughput_rps": len(scenes) / wall,
        "p50_s": statistics.median(lat),
        "p95_s": lat[max(0, int(0.95 * len(lat)) - 1)],
        "max_s": lat[-1],
    }


def load_test(
    base: str,
    scenes: list[Scene],
    concurrency: int | None = None,
    constraints: str = "knowledge",
    api_key: str | None = None,
    timeout: float = 300.0,
) -> dict[str, Any]:
    """Send every scene at once (``concurrency`` connections) and measure latency."""
    return asyncio.run(_run(base, scenes, concurrency or len(scenes), constraints, api_key, timeout))
