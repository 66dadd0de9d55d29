"""LLM constraint generator and the shared ask / validate / re-ask / cache loop."""

from __future__ import annotations

import hashlib
import json
import logging
import time
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from string import Template
from typing import Any

import yaml

from ipack.errors import ProviderError
from ipack.model import Scene
from ipack.semantics.generators import Derivation
from ipack.semantics.llm.answers import (
    AnswerInvalid,
    ConstraintAnswer,
    Parsed,
    parse_constraints,
)
from ipack.semantics.llm.cache import AnswerCache, cache_enabled, cache_key
from ipack.semantics.llm.providers import ChatProvider, ChatResult, Message, make_provider
from ipack.semantics.llm.spec import LLMSpec, parse_spec
from ipack.typed import DEFAULT_CONTACT_GAP

log = logging.getLogger("ipack.llm")

PROMPTS = Path(__file__).parent / "prompts"
MAX_TOKENS_CAP = 32768


@lru_cache(maxsize=8)
def prompt(name: str) -> dict[str, str]:
    """A prompt template from package data (``prompts/<name>.yaml``)."""
    return yaml.safe_load((PROMPTS / f"{name}.yaml").read_text(encoding="utf-8"))


def schema_of(model: type) -> dict[str, Any]:
    """JSON schema of an answer model (strict-mode compatible: all keys required)."""
    return model.model_json_schema()  # type: ignore[attr-defined]  # a pydantic model class


def _answer_key(
    provider: ChatProvider, template: dict[str, str], schema: dict[str, Any], key_parts: dict[str, Any]
) -> str:
    """The cache key of a question: what was asked, of which model, under which prompt and schema."""
    spec = provider.spec
    return cache_key(
        {
            **key_parts,
            "provider": spec.provider,
            "model": spec.model,
            "base_url": spec.base_url,
            "version": template["version"],
            "schema": schema,
            "temperature": spec.temperature,
            "json": spec.json_mode,
        }
    )


def _cached(
    cache: AnswerCache,
    key: str,
    parse: Callable[[str], Parsed],
    provider: ChatProvider,
    stats: dict[str, Any],
) -> Parsed | None:
    """A cached answer that still validates (its token counts go into ``stats``), else None."""
    hit = cache.get(key, provider.spec.ttl)
    if hit is None:
        return None
    try:
        parsed = parse(hit[0])
    except AnswerInvalid:
        log.warning("llm:%s: ignoring a cached answer that no longer validates", provider.spec.label)
        return None
    stats |= {"cached": True, **{k: hit[1].get(k, 0) for k in ("input_tokens", "output_tokens")}}
    return parsed


def _count(stats: dict[str, Any], res: ChatResult) -> None:
    """Add one chat result's requests, latency and tokens to ``stats``."""
    stats["requests"] += res.http_attempts
    stats["latency_s"] += res.latency_s
    stats["input_tokens"] += res.input_tokens
    stats["output_tokens"] += res.output_tokens


def ask(
    provider: ChatProvider,
    template: dict[str, str],
    system: str,
    first: Message,
    answer_model: type,
    parse: Callable[[str], Parsed],
    key_parts: dict[str, Any],
) -> tuple[Parsed, dict[str, Any]]:
    """Ask, validate, re-ask with the validation errors (at most ``spec.reasks`` times).

    Returns the parsed answer and stats (latency, tokens, requests, cached). Raises
    ProviderError on refusal, on transport failure, or when no valid answer came back."""
    spec = provider.spec
    schema = schema_of(answer_model)
    stats: dict[str, Any] = {
        "model": spec.label,
        "latency_s": 0.0,
        "input_tokens": 0,
        "output_tokens": 0,
        "requests": 0,
        "reasks": 0,
        "cached": False,
    }
    use_cache = spec.cache and cache_enabled()
    key = _answer_key(provider, template, schema, key_parts)
    cache = AnswerCache() if use_cache else None
    if cache is not None:
        parsed = _cached(cache, key, parse, provider, stats)
        if parsed is not None:
            return parsed, stats
    deadline = time.monotonic() + spec.deadline
    messages = [first]
    max_tokens = spec.max_tokens
    errors: list[str] = []
    for attempt in range(spec.reasks + 1):
        res = provider.chat(system, messages, schema, answer_model.__name__, max_tokens, deadline)
        _count(stats, res)
        if res.finish == "refusal":
            raise ProviderError(f"llm:{spec.label} refused to answer: {(res.refusal or res.text)[:300]!r}")
        if res.finish == "length":
            errors = [
                f"the answer was cut off at {max_tokens} tokens (finish_reason=length); answer more briefly"
            ]
            max_tokens = min(2 * max_tokens, MAX_TOKENS_CAP)
        else:
            try:
                parsed = parse(res.text)
            except AnswerInvalid as e:
                errors = e.errors
            else:
                if cache is not None:
                    cache.put(
                        key,
                        spec.label,
                        res.text,
                        {"input_tokens": stats["input_tokens"], "output_tokens": stats["output_tokens"]},
                    )
                return parsed, stats
        log.warning("llm:%s: invalid answer (attempt %d): %s", spec.label, attempt + 1, "; ".join(errors))
        if attempt < spec.reasks:
            stats["reasks"] += 1
            messages = [
                *messages,
                Message("assistant", res.text or "(empty)"),
                Message(
                    "user",
                    Template(template["reask"]).safe_substitute(errors="\n".join(f"- {e}" for e in errors)),
                ),
            ]
    raise ProviderError(
        f"llm:{spec.label}: no valid answer after {spec.reasks + 1} attempt(s): {'; '.join(errors)[:600]}"
    )


def items_payload(scene: Scene) -> list[dict[str, Any]]:
    """What the model is told about each item (no preference data, no constraints)."""
    return [
        {
            "id": it.id,
            "name": it.name or it.id,
            "dims": [round(d, 4) for d in it.dims],
            "mass": None if it.mass is None else round(it.mass, 3),
            **({"category": it.category} if it.category else {}),
        }
        for it in scene.items
    ]


class LLMGenerator:
    """``llm:provider/model``: constraints from a hosted or local model."""

    def __init__(
        self, spec: LLMSpec | str, hardware: bool | None = None, provider: ChatProvider | None = None
    ):
        self.spec = parse_spec(spec) if isinstance(spec, str) else spec
        self.hardware = hardware
        self.name = f"llm:{self.spec.label}"
        self._provider = provider

    @property
    def provider(self) -> ChatProvider:
        if self._provider is None:
            self._provider = make_provider(self.spec)
        return self._provider

    def generate(self, scene: Scene) -> Derivation:
        tpl = prompt("constraints")
        hardware = self.hardware if self.hardware is not None else scene.settings.padding > 0
        payload = items_payload(scene)
        user = Template(tpl["user"]).safe_substitute(
            items="\n".join(json.dumps(p) for p in payload),
            hardware_note=tpl["hardware_on" if hardware else "hardware_off"],
        )
        ids = [it.id for it in scene.items]
        parsed, stats = ask(
            self.provider,
            tpl,
            tpl["system"],
            Message("user", user),
            ConstraintAnswer,
            lambda text: parse_constraints(text, ids, self.name, hardware, DEFAULT_CONTACT_GAP),
            {"task": "constraints", "items": payload, "hardware": hardware},
        )
        for w in parsed.warnings:
            log.warning(w)
        return Derivation(parsed.constraints, warnings=parsed.warnings, source=self.name, stats=stats)


def image_digest(png: bytes) -> str:
    return hashlib.sha256(png).hexdigest()
