"""FastAPI app: the CLI's planning, min-box, constraint and scoring functions over HTTP.

Requests and responses are the same pydantic models the CLI reads and writes, so the
OpenAPI schema is generated from them. Solver work runs in a bounded thread pool off the
event loop; requests beyond ``workers + queue`` get 503 at once. Limits: request body size
(413, FastAPI's own limit), item and container counts (422 naming the field), per-solve
time limit (clamped) and a per-request deadline (504). Optional API-key auth via the ``X-API-Key`` header.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, TypeVar

from pydantic import BaseModel, ConfigDict, Field

from ipack.errors import (
    IpackError,
    MissingDependencyError,
    PlanInvalidError,
    ProviderError,
    SceneError,
    SimulationError,
)
from ipack.model import Constraints, Plan, Scene
from ipack.service.generators import DEFAULT_GENERATORS, GeneratorPolicy, check_operator_specs
from ipack.service.guard import install_guards, tokens_equal
from ipack.solve.minbox import BoxShape, MinBoxResult, Protocol
from ipack.verify import ViolationKind

T = TypeVar("T")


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
        from fastapi import Depends, FastAPI, Header, HTTPException, Query
        from fastapi.responses import JSONResponse
    except ImportError:
        raise MissingDependencyError("fastapi", "service", "ipack serve") from None
    from ipack import __version__
    from ipack.solve import available

    cfg = config or ServiceConfig()
    check_operator_specs(cfg.generators)
    policy = GeneratorPolicy(cfg.generators)
    pool = ThreadPoolExecutor(max_workers=cfg.workers, thread_name_prefix="ipack-solve")
    slots = asyncio.Semaphore(cfg.workers + cfg.queue)
    state: dict[str, Any] = {"in_flight": 0}
    errors: dict[int | str, dict[str, Any]] = {
        c: {"model": ErrorBody} for c in (401, 413, 422, 502, 503, 504)
    }

    @contextlib.asynccontextmanager
    async def lifespan(_: Any) -> Any:
        yield
        pool.shutdown(wait=False, cancel_futures=True)

    app = FastAPI(
        title="ipack",
        lifespan=lifespan,
        version=__version__,
        description="Constraint-aware packing of groceries into boxes. Units: metres,"
        " kilograms; container frame: origin at the inner floor's min "
        "corner, z up; quaternions (w, x, y, z).",
    )

    install_guards(app, cfg.max_body_bytes)
    key = cfg.api_key.encode("utf-8") if cfg.api_key is not None else None

    def auth(x_api_key: str | None = Header(None)) -> None:
        if key is None:
            return
        if x_api_key is None or not tokens_equal(x_api_key, key):
            raise HTTPException(401, "missing or wrong X-API-Key header")

    def limit_scene(scene: Scene, field: str = "") -> Scene:
        loc = f"{field}." if field else ""
        if len(scene.items) > cfg.max_items:
            raise HTTPException(
                422,
                [
                    {
                        "loc": ["body", *([field] if field else []), "items"],
                        "msg": f"{loc}items: {len(scene.items)} items exceed the limit of {cfg.max_items}",
                        "type": "too_long",
                    }
                ],
            )
        if len(scene.containers) > cfg.max_containers:
            raise HTTPException(
                422,
                [
                    {
                        "loc": ["body", *([field] if field else []), "containers"],
                        "msg": f"{loc}containers: {len(scene.containers)} "
                        f"exceed the limit of {cfg.max_containers}",
                        "type": "too_long",
                    }
                ],
            )
        return scene.with_settings(time_limit=min(scene.settings.time_limit, cfg.max_time_limit), threads=1)

    async def run(fn: Callable[..., T], *args: Any) -> T:
        if slots.locked():
            raise HTTPException(503, "server busy: too many requests in flight; retry later")
        async with slots:
            state["in_flight"] += 1
            try:
                fut = asyncio.get_running_loop().run_in_executor(pool, fn, *args)
                return await asyncio.wait_for(fut, cfg.request_deadline)
            except TimeoutError:
                raise HTTPException(
                    504, f"request exceeded the {cfg.request_deadline:.0f} s deadline"
                ) from None
            finally:
                state["in_flight"] -= 1

    @app.exception_handler(IpackError)
    async def _ipack_error(request: Any, exc: IpackError) -> JSONResponse:
        if isinstance(exc, ProviderError):
            code = 502
        elif isinstance(exc, MissingDependencyError):
            code = 501
        elif isinstance(exc, (PlanInvalidError, SimulationError)):  # ipack's fault, not the client's
            code = 500
        else:
            code = 422
        return JSONResponse({"detail": str(exc)}, status_code=code)

    def _plan(scene: Scene, spec: str) -> Plan:
        from ipack.pipeline import plan

        return plan(scene, policy.build(spec))

    def _minbox(req: MinboxRequest, scene: Scene) -> MinBoxResult:
        from ipack.pipeline import minbox

        return minbox(
            scene,
            policy.build(req.constraints),
            shape=req.shape,
            protocol=req.protocol,
            tol=req.tol,
            max_calls=cfg.max_minbox_calls,
        )

    @app.get("/v1/health", response_model=Health)
    async def health() -> Health:
        return Health(status="ok", workers=cfg.workers, in_flight=state["in_flight"])

    @app.get(
        "/v1/version", response_model=Version, dependencies=[Depends(auth)], responses={401: errors[401]}
    )
    async def version() -> Version:
        return Version(ipack=__version__, solvers=available(), generators=policy.names)

    @app.post("/v1/plan", response_model=Plan, dependencies=[Depends(auth)], responses=errors)
    async def plan_endpoint(
        scene: Scene,
        constraints: str = Query(
            "knowledge",
            max_length=500,
            description=GEN_DOC,
        ),
    ) -> Plan:
        """Pack the scene into its cheapest feasible container; the plan is validated."""
        policy.check(constraints)
        return await run(_plan, limit_scene(scene), constraints)

    @app.post("/v1/minbox", response_model=MinBoxResult, dependencies=[Depends(auth)], responses=errors)
    async def minbox_endpoint(req: MinboxRequest) -> MinBoxResult:
        """Search the smallest box of a family that holds every item."""
        policy.check(req.constraints)
        return await run(_minbox, req, limit_scene(req.scene, "scene"))

    @app.post(
        "/v1/constraints", response_model=ConstraintsResponse, dependencies=[Depends(auth)], responses=errors
    )
    async def constraints_endpoint(
        scene: Scene, generator: str = Query("knowledge", max_length=500, description=GEN_DOC)
    ) -> ConstraintsResponse:
        """The constraints a generator derives, each with its reason and source."""
        policy.check(generator)
        limit_scene(scene)
        d = await run(lambda: policy.build(generator).generate(scene))
        return ConstraintsResponse(
            constraints=d.constraints, upright=sorted(d.upright), warnings=d.warnings, source=d.source
        )

    @app.post("/v1/score", response_model=ScoreResponse, dependencies=[Depends(auth)], responses=errors)
    async def score_endpoint(req: ScoreRequest) -> ScoreResponse:
        """C and N_o of a plan (BoxED preference table) and the validator's verdict."""
        from ipack.metrics import consistency, density, load_preferences
        from ipack.verify import validate

        limit_scene(req.scene, "scene")
        if len(req.plan.placements) > cfg.max_items:
            raise HTTPException(422, "plan.placements: too many placements")

        def work() -> ScoreResponse:
            rep = validate(req.scene, req.plan)
            if "prefs" not in state:  # the table is read once per server
                state["prefs"] = load_preferences()
            try:
                c = consistency(req.scene, req.plan, state["prefs"], theta=req.theta, strict=False)
            except (KeyError, ValueError) as e:
                raise SceneError(f"plan does not match the scene: {e}") from None
            dens = density(req.scene, req.plan) if req.plan.container_dims else None
            return ScoreResponse(
                C=c.c,
                N_o=c.n_o,
                density=dens,
                violations=[StackViolation(lower=a, upper=b, p=v) for a, b, v in c.violations],
                unscored=c.unscored,
                valid=rep.ok,
                problems=[
                    Problem(kind=v.kind, items=list(v.items), message=v.message) for v in rep.violations[:100]
                ],
            )

        return await run(work)

    return app
