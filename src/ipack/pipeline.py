"""One way to plan: generate constraints, then solve.

``ipack.plan`` and ``ipack.minbox`` are the entry points that the command line, the REST
service and the benchmarks all call, so that one scene gives one plan wherever it is
planned. Both derive product-integrity constraints first (the offline ``knowledge``
generator by default, as ``ipack plan`` and ``/v1/plan`` do), merge them into the scene's
own, and record what was generated on the result (``derivation``). ``ipack.solve.plan`` is
the low-level solve of a scene as given.
"""

from __future__ import annotations

import contextlib
import gc
import time
from collections.abc import Callable, Iterator
from dataclasses import replace

from ipack.errors import SceneError, short
from ipack.model import ConstraintDerivation, Plan, Scene
from ipack.semantics import ConstraintGenerator, NoConstraints, apply_generator, get_generator
from ipack.semantics.generators import PAIRWISE_MAX_ITEMS, KnowledgeGenerator
from ipack.solve.minbox import BoxShape, MinBoxResult, Protocol
from ipack.typed import Vec3

#: What generates the constraints: a generator spec ("knowledge", "llm:openai/gpt-5",
#: "a,b" fallback chain, "vote:a,b,c"), a generator object, or None (the scene's own only).
GeneratorSpec = str | ConstraintGenerator | None


def generator(spec: GeneratorSpec = "knowledge", *, cache: bool = True) -> ConstraintGenerator:
    """The constraint generator named by ``spec`` (``None`` = no generated constraints).

    ``cache=False`` turns the LLM answer cache off for every LLM member of the generator
    (the spec option ``cache=0`` on each), without touching the process environment."""
    if spec is None:
        gen: ConstraintGenerator = NoConstraints()
    elif isinstance(spec, str):
        gen = get_generator(spec)
    else:
        gen = spec
    if not cache:
        _disable_cache(gen)
    _pairs_in_votes(gen)
    return gen


def _disable_cache(gen: object) -> None:
    from ipack.semantics.llm.spec import LLMSpec

    spec = getattr(gen, "spec", None)
    if isinstance(spec, LLMSpec):
        gen.spec = replace(spec, cache=False)  # type: ignore[attr-defined]  # LLMGenerator
    for member in [*getattr(gen, "members", ()), *getattr(gen, "chain", ())]:  # vote / fallback chain
        _disable_cache(member)


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """Cyclic garbage collection paused: the constraints are many small acyclic objects (63,000
    at 300 items) and the collector's passes over them took 40 % of the rules at 1,000 items."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _check_scales(gen: ConstraintGenerator, scene: Scene) -> None:
    """Beyond ``PAIRWISE_MAX_ITEMS`` items only generators that state constraints between
    classes of items run (``knowledge``, ``none``): the others (LLMs, votes, chains) state one
    per item pair."""
    n = len(scene.items)
    if n > PAIRWISE_MAX_ITEMS and not isinstance(gen, KnowledgeGenerator | NoConstraints):
        raise SceneError(
            f"constraint generator '{short(gen.name)}' states constraints per item pair, which does not "
            f"scale to {n:,} items (at most {PAIRWISE_MAX_ITEMS}); use 'knowledge' (constraints between "
            "classes of items) or 'none'"
        )


def _pairs_in_votes(gen: object) -> None:
    """A vote counts item pairs: its knowledge members state pairs at any size (a class
    constraint would not be counted, so it would be lost)."""
    for member in getattr(gen, "members", ()):
        if isinstance(member, KnowledgeGenerator) and member.classes is None:
            member.classes = False
        _pairs_in_votes(member)
    for member in getattr(gen, "chain", ()):
        _pairs_in_votes(member)


def derive(
    scene: Scene, constraints: GeneratorSpec = "knowledge", *, cache: bool = True
) -> tuple[Scene, ConstraintDerivation]:
    """The scene with generated constraints merged into its own (and upright set where the
    generator says so), and the record of what was generated. A scene beyond the supported
    size (``ipack.solve.api.MAX_ITEMS``: the constraints are pairwise) is refused before any
    rule runs; deriving them cannot stop early, so a short limit can pass here already."""
    from ipack.solve.api import check_size

    check_size(scene)
    gen = generator(constraints, cache=cache)
    _check_scales(gen, scene)
    t0 = time.perf_counter()
    with _collector_paused():
        out, d = apply_generator(scene, gen)
    record = ConstraintDerivation(
        generator=gen.name,
        source=d.source,
        generated=d.constraints,
        upright=tuple(sorted(d.upright)),
        warnings=tuple(d.warnings),
        seconds=time.perf_counter() - t0,
        stats=d.stats,
    )
    return out, record


def plan(
    scene: Scene,
    constraints: GeneratorSpec = "knowledge",
    *,
    solver: str | None = None,
    time_limit: float | None = None,
    cache: bool = True,
    explain: bool = True,
) -> Plan:
    """Derive constraints for ``scene``, then pack it into its cheapest feasible container.

    ``constraints``: a generator spec (default ``knowledge``, offline), a generator, or None
    to plan with the scene's own constraints only. ``solver`` and ``time_limit`` override the
    scene's settings. Every plan with a solution has passed ``ipack.verify``; the plan's
    ``derivation`` says which constraints were generated and by which generator.
    """
    from ipack.solve import plan as solve
    from ipack.solve.api import check_time_limit

    check_time_limit(time_limit)
    run, record = derive(scene, constraints, cache=cache)
    full = time_limit if time_limit is not None else run.settings.time_limit
    limit = full
    if not run.settings.deterministic:  # generating the constraints counts against the limit
        limit = max(1e-6, full - record.seconds)
    out = solve(run, solver, limit, explain=explain)
    out.derivation = record
    if not run.settings.deterministic and record.seconds >= full:
        note = f"deriving the constraints took {record.seconds:.2f} s of the {full:g} s time limit"
        out.message = f"{note}; {out.message}" if out.message else note
    return out


def minbox(
    scene: Scene,
    constraints: GeneratorSpec = "knowledge",
    *,
    solver: str | None = None,
    shape: BoxShape | str = BoxShape.PAPER,
    protocol: Protocol | str = Protocol.IPACK,
    tol: float = 0.002,
    ref: Vec3 | None = None,
    time_limit: float | None = None,
    max_calls: int = 80,
    check: Callable[[Scene], Plan] | None = None,
    hints: bool = True,
    prefer_growth: float = 0.0,
    budget: float | None = None,
    candidates: bool = True,
    cache: bool = True,
) -> MinBoxResult:
    """Derive constraints for ``scene`` (as ``plan``), then search the smallest box of a
    family that holds every item (``ipack.solve.minbox.minbox`` documents the search)."""
    from ipack.solve.minbox import minbox as search

    if len(scene.items) > PAIRWISE_MAX_ITEMS:
        raise SceneError(
            f"scene '{short(scene.name)}' has {len(scene.items):,} items; the box search supports at most "
            f"{PAIRWISE_MAX_ITEMS} (it solves the scene many times over): split the order or use 'ipack plan'"
        )
    run, record = derive(scene, constraints, cache=cache)
    # the search's backends read item pairs: class constraints become the pairs they stand for
    run = run.with_constraints(run.constraints.expanded())
    res = search(
        run,
        solver=solver,
        shape=shape,
        protocol=protocol,
        tol=tol,
        ref=ref,
        time_limit=time_limit,
        max_calls=max_calls,
        check=check,
        hints=hints,
        prefer_growth=prefer_growth,
        budget=budget,
        candidates=candidates,
    )
    res.derivation = record
    if res.plan is not None:
        res.plan.derivation = record
    return res
