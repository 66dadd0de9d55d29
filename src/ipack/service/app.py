"""FastAPI app: the CLI's planning, min-box, constraint and scoring functions over HTTP.

Requests and responses are the same pydantic models the CLI reads and writes, so the
OpenAPI schema is generated from them. Solver work runs in a bounded thread pool off the
event loop; requests beyond ``workers + queue`` get 503 at once. Limits: request body size
(413, FastAPI's own limit), item and container counts (422 naming the field), per-solve
time limit (clamped) and a per-request deadline (504). Optional API-key auth via the ``X-API-Key`` header.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from ipack.errors import IpackError, MissingDependencyError
from ipack.model import Constraints, Plan, Scene
from ipack.service.generators import DEFAULT_GENERATORS
from ipack.service.guard import install_guards
from ipack.solve.minbox import BoxShape, Protocol
from ipack.verify import ViolationKind


@dataclass(frozen=True)
class ServiceConfig:
    """Limits and resources of one server."""

    max_body_bytes: int = 1_000_000
    max_items: int = 60
    max_containers: int = 16
    max_time_limit: float = 30.0  # seconds per solve; a scene asking for more is clamped
    request_deadline: float = 120.0  # seconds per request, then 504
    max_minbox_calls: int = 60
    workers: int = max(1, min(4, os.cpu_count() or 1))
    queue: int = 256
    api_key: str | None = None  # when set, every /v1 route except health needs X-API-Key
    #: name -> generator spec the operator allows; clients pick names (see service.generators)
    generators: dict[str, str] = field(default_factory=lambda: dict(DEFAULT_GENERATORS))


class ErrorBody(BaseModel):
    """Every error response: a message that names the culprit."""

    detail: str | list[Any]


class MinboxRequest(BaseModel):
    """A scene and how to search its smallest box."""

    model_config = ConfigDict(extra="forbid")
    scene: Scene
    shape: BoxShape = BoxShape.PAPER
    protocol: Protocol = Protocol.IPACK
    tol: float = Field(0.002, ge=0.0005, le=0.1, description="Bracket per side, metres.")
    constraints: str = Field("knowledge", max_length=500)


class ConstraintsResponse(BaseModel):
    constraints: Constraints
    upright: list[str]
    warnings: list[str]
    source: str


class ScoreRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    scene: Scene
    plan: Plan
    theta: float = Field(0.4, ge=0.0, le=1.0)


class StackViolation(BaseModel):
    """A stacked pair the preference table says people avoid: ``upper`` above ``lower``."""

    lower: str
    upper: str
    p: float = Field(description="P(lower below upper) in the table, under the threshold theta.")


class Problem(BaseModel):
    """One validator finding: its kind, the items involved and a readable message."""

    kind: ViolationKind
    items: list[str]
    message: str


class ScoreResponse(BaseModel):
    C: int
    N_o: int
    density: float | None
    violations: list[StackViolation]
    unscored: list[tuple[str, str]]
    valid: bool
    problems: list[Problem]


class Health(BaseModel):
    status: str
    workers: int
    in_flight: int


class Version(BaseModel):
    ipack: str
    solvers: list[str]
    generators: list[str] = Field(description="Constraint generator names this server allows.")


GEN_DOC = (
    "Constraint generator: a name the operator allowed (GET /v1/version lists them), or a "
    "fallback chain 'a,b' / vote 'vote:a,b' of such names. Specs with options are refused."
)


def create_app(config: ServiceConfig | None = None) -> Any:
    """The FastAPI application (``uvicorn`` serves it; ``ipack serve`` starts both)."""
    try:
        from fastapi import FastAPI

        from ipack.service import routes
    except ImportError:
        raise MissingDependencyError("fastapi", "service", "ipack serve") from None
    from ipack import __version__

    runtime = routes.Runtime(config or ServiceConfig())
    app = FastAPI(
        title="ipack",
        lifespan=routes.lifespan,
        version=__version__,
        description="Constraint-aware packing of groceries into boxes. Units: metres,"
        " kilograms; container frame: origin at the inner floor's min "
        "corner, z up; quaternions (w, x, y, z).",
    )
    app.state.ipack = runtime
    install_guards(app, runtime.cfg.max_body_bytes)
    app.add_exception_handler(IpackError, routes.ipack_error)
    app.include_router(routes.router)
    return app
