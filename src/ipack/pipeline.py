"""One way to plan: generate constraints, then solve (see ``plan`` and ``minbox``)."""

from __future__ import annotations

from dataclasses import replace

from ipack.semantics import ConstraintGenerator, NoConstraints, get_generator


def generator(
    spec: str | ConstraintGenerator | None = "knowledge", *, cache: bool = True
) -> ConstraintGenerator:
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
    return gen


def _disable_cache(gen: object) -> None:
    from ipack.semantics.llm.spec import LLMSpec

    spec = getattr(gen, "spec", None)
    if isinstance(spec, LLMSpec):
        gen.spec = replace(spec, cache=False)  # type: ignore[attr-defined]  # LLMGenerator
    for member in [*getattr(gen, "members", ()), *getattr(gen, "chain", ())]:  # vote / fallback chain
        _disable_cache(member)
