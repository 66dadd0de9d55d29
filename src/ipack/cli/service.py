"""``ipack serve``: the planner over HTTP."""

from __future__ import annotations

import os
from typing import Any, Optional

import typer

from ipack.errors import IpackError, MissingDependencyError

app = typer.Typer()


@app.command()
def serve(
    host: str = typer.Option("127.0.0.1", "--host"),
    port: int = typer.Option(8080, "--port"),
    workers: int = typer.Option(0, "--workers", help="Solver threads (0 = min(4, cores))."),
    max_items: int = typer.Option(60, "--max-items"),
    max_time_limit: float = typer.Option(
        30.0, "--max-time-limit", help="Seconds per solve (scenes asking more are clamped)."
    ),
    api_key_env: Optional[str] = typer.Option(
        None, "--api-key-env", help="Require X-API-Key equal to this environment variable's value."
    ),
) -> None:
    """Serve the planner over HTTP (FastAPI + uvicorn); OpenAPI at /docs and /openapi.json."""
    try:
        import uvicorn
    except ImportError:
        raise MissingDependencyError("uvicorn", "service", "ipack serve") from None
    from ipack.service import ServiceConfig, create_app

    key = None
    if api_key_env:
        key = os.environ.get(api_key_env)
        if not key:
            raise IpackError(f"--api-key-env {api_key_env}: the variable is not set")
    kw: dict[str, Any] = {"max_items": max_items, "max_time_limit": max_time_limit, "api_key": key}
    if workers:
        kw["workers"] = workers
    uvicorn.run(create_app(ServiceConfig(**kw)), host=host, port=port, log_level="info")
