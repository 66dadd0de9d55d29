"""``provider/model?key=value`` strings that name an LLM endpoint.

Examples: ``openai/gpt-5``, ``anthropic/claude-sonnet-4-5``, ``gemini/gemini-3-flash``,
``ollama/qwen3``, ``openai-compatible/my-model?base_url=http://127.0.0.1:8000/v1``.
Options: ``base_url``, ``timeout`` (s per request), ``deadline`` (s in all), ``retries``,
``reasks``, ``max_tokens``, ``temperature``, ``cache`` (0/1), ``ttl`` (s), ``json``
(``schema`` | ``object`` | ``none``: how structured output is requested from OpenAI-style
servers), ``api_key_env`` (name of the environment variable holding the key).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from urllib.parse import parse_qsl

from ipack.errors import ProviderError

#: provider -> (default base_url or None for the SDK's own, env var(s) with the key, key needed)
PROVIDERS: dict[str, tuple[str | None, tuple[str, ...], bool]] = {
    "openai": (None, ("OPENAI_API_KEY",), True),
    "anthropic": (None, ("ANTHROPIC_API_KEY",), True),
    "gemini": (
        "https://generativelanguage.googleapis.com/v1beta/openai/",
        ("GEMINI_API_KEY", "GOOGLE_API_KEY"),
        True,
    ),
    "ollama": ("http://localhost:11434/v1", ("OLLAMA_API_KEY",), False),
    "vllm": ("http://localhost:8000/v1", ("VLLM_API_KEY",), False),
    "lmstudio": ("http://localhost:1234/v1", ("LMSTUDIO_API_KEY",), False),
    "openai-compatible": (None, ("OPENAI_API_KEY",), False),
}

_NUMERIC = {
    "timeout": float,
    "deadline": float,
    "retries": int,
    "reasks": int,
    "max_tokens": int,
    "temperature": float,
    "ttl": float,
    "cache": int,
}
_TEXT = {"base_url", "json", "api_key_env"}


@dataclass(frozen=True)
class LLMSpec:
    """A parsed endpoint spec. ``protocol`` is ``openai`` or ``anthropic``."""

    provider: str
    model: str
    base_url: str | None = None
    timeout: float = 60.0
    deadline: float = 180.0
    retries: int = 3
    reasks: int = 2
    max_tokens: int = 4096
    temperature: float | None = None
    cache: bool = True
    ttl: float = 30 * 24 * 3600.0
    json_mode: str = "schema"
    api_key_env: tuple[str, ...] = field(default_factory=tuple)

    @property
    def protocol(self) -> str:
        return "anthropic" if self.provider == "anthropic" else "openai"

    @property
    def key_required(self) -> bool:
        return PROVIDERS[self.provider][2]

    @property
    def label(self) -> str:
        """``provider/model`` (no options, never a key)."""
        return f"{self.provider}/{self.model}"


def parse_spec(text: str) -> LLMSpec:
    """Parse ``provider/model?opt=v&...`` (a leading ``llm:`` is accepted)."""
    s = text.strip()
    if s.startswith("llm:"):
        s = s[4:]
    head, _, query = s.partition("?")
    provider, sep, model = head.partition("/")
    if not sep or not model:
        raise ProviderError(
            f"LLM spec '{text}': expected 'provider/model', e.g. 'openai/gpt-5' "
            f"(providers: {', '.join(PROVIDERS)})"
        )
    if provider not in PROVIDERS:
        raise ProviderError(
            f"LLM spec '{text}': unknown provider '{provider}'; choose one of {', '.join(PROVIDERS)}"
        )
    opts: dict[str, object] = {}
    for k, v in parse_qsl(query, keep_blank_values=True):
        if k in _NUMERIC:
            try:
                opts[k] = _NUMERIC[k](v)
            except ValueError:
                raise ProviderError(f"LLM spec '{text}': option '{k}' must be a number, got '{v}'") from None
        elif k in _TEXT:
            opts[k] = v
        else:
            raise ProviderError(
                f"LLM spec '{text}': unknown option '{k}'; known: {', '.join(sorted([*_NUMERIC, *_TEXT]))}"
            )
    base_url = opts.pop("base_url", None) or PROVIDERS[provider][0]
    if provider == "openai-compatible" and not base_url:
        raise ProviderError(f"LLM spec '{text}': openai-compatible needs ?base_url=http://host:port/v1")
    json_mode = str(opts.pop("json", "schema"))
    if json_mode not in ("schema", "object", "none"):
        raise ProviderError(f"LLM spec '{text}': json must be schema, object or none")
    env = opts.pop("api_key_env", None)
    for k in ("timeout", "deadline"):
        if k in opts and not float(opts[k]) > 0:  # type: ignore[arg-type]
            raise ProviderError(f"LLM spec '{text}': {k} must be > 0")
    for k in ("retries", "reasks"):
        if k in opts and int(opts[k]) < 0:  # type: ignore[call-overload]
            raise ProviderError(f"LLM spec '{text}': {k} must be >= 0")
    cache = bool(opts.pop("cache", 1))
    return LLMSpec(
        provider=provider,
        model=model,
        base_url=str(base_url) if base_url else None,
        json_mode=json_mode,
        cache=cache,
        api_key_env=(str(env),) if env else PROVIDERS[provider][1],
        **opts,  # type: ignore[arg-type]  # only LLMSpec's numeric fields, parsed above
    )
