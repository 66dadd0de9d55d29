"""The service's HTTP routes at module level (needs fastapi: ``ipack[service]``).

Every route reads the server's limits and resources from ``request.app.state.ipack`` (a
``Runtime``, set by ``create_app``) through dependencies, so no route is a closure."""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import AsyncIterator, Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

from fastapi import APIRouter, Depends, Header, HTTPException, Query, Request
from fastapi.responses import JSONResponse

from ipack.errors import (
    MissingDependencyError,
    PlanInvalidError,
    ProviderError,
    SceneError,
    SimulationError,
)
from ipack.model import Plan, Scene
from ipack.service.app import (
    GEN_DOC,
    ConstraintsResponse,
    ErrorBody,
    Health,
    MinboxRequest,
    Problem,
    ScoreRequest,
    ScoreResponse,
    ServiceConfig,
    StackViolation,
    Version,
)
from ipack.service.generators import GeneratorPolicy, check_operator_specs
from ipack.service.guard import tokens_equal
from ipack.solve.minbox import MinBoxResult

T = TypeVar("T")

ERRORS: dict[int | str, dict[str, Any]] = {c: {"model": ErrorBody} for c in (401, 413, 422, 502, 503, 504)}


class Runtime:
    """One server's configuration, generator policy, solver pool and request counters."""

    def __init__(self, cfg: ServiceConfig):
        check_operator_specs(cfg.generators)
        self.cfg = cfg
        self.policy = GeneratorPolicy(cfg.generators)
        self.pool = ThreadPoolExecutor(max_workers=cfg.workers, thread_name_prefix="ipack-solve")
        self.slots = asyncio.Semaphore(cfg.workers + cfg.queue)
        self.in_flight = 0
        self.prefs: Any = None  # the preference table, read once per server by /v1/score
        self.key = cfg.api_key.encode("utf-8") if cfg.api_key is not None else None

    def limit_scene(self, scene: Scene, field: str = "") -> Scene:
        """``scene`` within the item and container limits (else 422 naming the field), its
        time limit clamped and one thread per solve."""
        cfg = self.cfg
        for name, count, limit in (
            ("items", len(scene.items), cfg.max_items),
            ("containers", len(scene.containers), cfg.max_containers),
        ):
            if count > limit:
                raise HTTPException(422, [_too_long(field, name, count, limit)])
        return scene.with_settings(time_limit=min(scene.settings.time_limit, cfg.max_time_limit), threads=1)

    async def run(self, fn: Callable[..., T], *args: Any) -> T:
        """``fn(*args)`` in the solver pool: 503 when too many requests wait, 504 past the deadline."""
        if self.slots.locked():
            raise HTTPException(503, "server busy: too many requests in flight; retry later")
        async with self.slots:
            self.in_flight += 1
            try:
                fut = asyncio.get_running_loop().run_in_executor(self.pool, fn, *args)
                return await asyncio.wait_for(fut, self.cfg.request_deadline)
            except TimeoutError:
                raise HTTPException(
                    504, f"request exceeded the {self.cfg.request_deadline:.0f} s deadline"
                ) from None
            finally:
                self.in_flight -= 1


def _too_long(field: str, name: str, count: int, limit: int) -> dict[str, Any]:
    """The 422 detail entry for ``count`` items or containers over ``limit``."""
    loc = f"{field}." if field else ""
    if name == "items":
        msg = f"{loc}items: {count} items exceed the limit of {limit}"
    else:
        msg = f"{loc}containers: {count} exceed the limit of {limit}"
    return {"loc": ["body", *([field] if field else []), name], "msg": msg, "type": "too_long"}


async def runtime(request: Request) -> Runtime:
    """The server's ``Runtime`` (a dependency of every route)."""
    rt: Runtime = request.app.state.ipack
    return rt


def auth(request: Request, x_api_key: str | None = Header(None)) -> None:
    """401 unless the server has no API key or the ``X-API-Key`` header matches it."""
    key = request.app.state.ipack.key
    if key is None:
        return
    if x_api_key is None or not tokens_equal(x_api_key, key):
        raise HTTPException(401, "missing or wrong X-API-Key header")


async def ipack_error(request: Any, exc: Exception) -> JSONResponse:
    """An ipack error as one JSON line: the client's fault 422, ipack's 500, a provider's 502."""
    if isinstance(exc, ProviderError):
        code = 502
    elif isinstance(exc, MissingDependencyError):
        code = 501
    elif isinstance(exc, (PlanInvalidError, SimulationError)):  # ipack's fault, not the client's
        code = 500
    else:
        code = 422
    return JSONResponse({"detail": str(exc)}, status_code=code)


@contextlib.asynccontextmanager
async def lifespan(app: Any) -> AsyncIterator[None]:
    """Shut the solver pool down with the server."""
    yield
    app.state.ipack.pool.shutdown(wait=False, cancel_futures=True)


router = APIRouter()


@router.get("/v1/health", response_model=Health)
async def health(rt: Runtime = Depends(runtime)) -> Health:
    return Health(status="ok", workers=rt.cfg.workers, in_flight=rt.in_flight)


@router.get("/v1/version", response_model=Version, dependencies=[Depends(auth)], responses={401: ERRORS[401]})
async def version(rt: Runtime = Depends(runtime)) -> Version:
    from ipack import __version__
    from ipack.solve import available

    return Version(ipack=__version__, solvers=available(), generators=rt.policy.names)


@router.post("/v1/plan", response_model=Plan, dependencies=[Depends(auth)], responses=ERRORS)
async def plan_endpoint(
    scene: Scene,
    constraints: str = Query(
        "knowledge",
        max_length=500,
        description=GEN_DOC,
    ),
    rt: Runtime = Depends(runtime),
) -> Plan:
    """Pack the scene into its cheapest feasible container; the plan is validated."""
    rt.policy.check(constraints)
    return await rt.run(_plan, rt, rt.limit_scene(scene), constraints)


def _plan(rt: Runtime, scene: Scene, spec: str) -> Plan:
    from ipack.pipeline import plan

    return plan(scene, rt.policy.build(spec))


@router.post("/v1/minbox", response_model=MinBoxResult, dependencies=[Depends(auth)], responses=ERRORS)
async def minbox_endpoint(req: MinboxRequest, rt: Runtime = Depends(runtime)) -> MinBoxResult:
    """Search the smallest box of a family that holds every item."""
    rt.policy.check(req.constraints)
    return await rt.run(_minbox, rt, req, rt.limit_scene(req.scene, "scene"))


def _minbox(rt: Runtime, req: MinboxRequest, scene: Scene) -> MinBoxResult:
    from ipack.pipeline import minbox

    return minbox(
        scene,
        rt.policy.build(req.constraints),
        shape=req.shape,
        protocol=req.protocol,
        tol=req.tol,
        max_calls=rt.cfg.max_minbox_calls,
    )


@router.post(
    "/v1/constraints", response_model=ConstraintsResponse, dependencies=[Depends(auth)], responses=ERRORS
)
async def constraints_endpoint(
    scene: Scene,
    generator: str = Query("knowledge", max_length=500, description=GEN_DOC),
    rt: Runtime = Depends(runtime),
) -> ConstraintsResponse:
    """The constraints a generator derives, each with its reason and source."""
    rt.policy.check(generator)
    rt.limit_scene(scene)
    d = await rt.run(lambda: rt.policy.build(generator).generate(scene))
    return ConstraintsResponse(
        constraints=d.constraints, upright=sorted(d.upright), warnings=d.warnings, source=d.source
    )


@router.post("/v1/score", response_model=ScoreResponse, dependencies=[Depends(auth)], responses=ERRORS)
async def score_endpoint(req: ScoreRequest, rt: Runtime = Depends(runtime)) -> ScoreResponse:
    """C and N_o of a plan (BoxED preference table) and the validator's verdict."""
    rt.limit_scene(req.scene, "scene")
    if len(req.plan.placements) > rt.cfg.max_items:
        raise HTTPException(422, "plan.placements: too many placements")
    return await rt.run(_score, rt, req)


def _score(rt: Runtime, req: ScoreRequest) -> ScoreResponse:
    from ipack.metrics import consistency, density, load_preferences
    from ipack.verify import validate

    rep = validate(req.scene, req.plan)
    if rt.prefs is None:  # the table is read once per server
        rt.prefs = load_preferences()
    try:
        c = consistency(req.scene, req.plan, rt.prefs, theta=req.theta, strict=False)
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
        problems=[Problem(kind=v.kind, items=list(v.items), message=v.message) for v in rep.violations[:100]],
    )
