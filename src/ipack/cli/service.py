"""``ipack serve``: the planner over HTTP."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any, Optional

import typer

from ipack.errors import IpackError, MissingDependencyError

app = typer.Typer()


@app.command()
def serve(
    host: str = typer.Option("127.0.0.1", "--host"),
    port: int = typer.Option(8080, "--port"),
    workers: int = typer.Option(0, "--workers", help="Solver threads (0 = min(4, cores))."),
    max_items: Optional[int] = typer.Option(
        None, "--max-items", help="Items per scene (default 60: the exact model grows with the pairs)."
    ),
    max_time_limit: Optional[float] = typer.Option(
        None, "--max-time-limit", help="Seconds per solve, default 30 (scenes asking more are clamped)."
    ),
    api_key_env: Optional[str] = typer.Option(
        None, "--api-key-env", help="Require X-API-Key equal to this environment variable's value."
    ),
    generators: Optional[list[str]] = typer.Option(
        None,
        "--generators",
        help="A constraint generator clients may use, NAME=SPEC or SPEC (repeat for more; default: "
        "none and knowledge). Clients pick names only: they never set base_url or api_key_env.",
    ),
    config: Optional[Path] = typer.Option(
        None, "--config", help="Operator config file (YAML/JSON: generators, limits; see README)."
    ),
) -> None:
    """Serve the planner over HTTP (FastAPI + uvicorn); OpenAPI at /docs and /openapi.json."""
    try:
        import uvicorn
    except ImportError:
        raise MissingDependencyError("uvicorn", "service", "ipack serve") from None
    from ipack.service import ServiceConfig, create_app, load_service_config, parse_generator_entries

    cfg = load_service_config(config) if config else ServiceConfig()
    kw: dict[str, Any] = {}
    if api_key_env:
        key = os.environ.get(api_key_env)
        if not key:
            raise IpackError(f"--api-key-env {api_key_env}: the variable is not set")
        kw["api_key"] = key
    for name, value in (("max_items", max_items), ("max_time_limit", max_time_limit)):
        if value is not None:
            if not 0 < value < 2**31:
                raise IpackError(f"--{name.replace('_', '-')}: must be > 0, got {value}")
            kw[name] = value
    if workers:
        kw["workers"] = workers
    if generators:
        kw["generators"] = parse_generator_entries(generators)
    cfg = dataclasses.replace(cfg, **kw)
    app_ = create_app(cfg)
    typer.echo(f"constraint generators clients may use: {', '.join(sorted(cfg.generators))}", err=True)
    uvicorn.run(app_, host=host, port=port, log_level="info")
