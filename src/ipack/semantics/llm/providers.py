"""Chat endpoints behind one small interface: OpenAI (and every OpenAI-compatible server)
through the official ``openai`` SDK, Anthropic through the official ``anthropic`` SDK.

Retries are ipack's own (the SDKs' are switched off) so that one total deadline bounds
everything: 429 / 5xx / timeouts / connection errors are retried with exponential backoff
(honouring ``Retry-After``), at most ``spec.retries`` times and never past ``spec.deadline``.
API keys come only from environment variables and are never logged or cached.
"""

from __future__ import annotations

import base64
import logging
import os
import random
import time
from dataclasses import dataclass, field
from typing import Any, Protocol

from ipack.errors import MissingDependencyError, ProviderError
from ipack.semantics.llm.spec import LLMSpec

log = logging.getLogger("ipack.llm")


@dataclass
class Message:
    """One chat turn. ``images`` are PNG bytes (user turns only)."""

    role: str  # user | assistant
    text: str
    images: list[bytes] = field(default_factory=list)


@dataclass
class ChatResult:
    """What one successful HTTP exchange returned."""

    text: str
    finish: str  # stop | length | refusal
    refusal: str = ""
    input_tokens: int = 0
    output_tokens: int = 0
    latency_s: float = 0.0
    http_attempts: int = 1


class ChatProvider(Protocol):
    """Sends one conversation, returns the model's text (JSON expected)."""

    spec: LLMSpec

    def chat(
        self,
        system: str,
        messages: list[Message],
        schema: dict[str, Any],
        schema_name: str,
        max_tokens: int,
        deadline: float,
    ) -> ChatResult: ...


class _Retryable(Exception):
    def __init__(self, message: str, retry_after: float | None = None):
        super().__init__(message)
        self.retry_after = retry_after


def _api_key(spec: LLMSpec) -> str:
    for name in spec.api_key_env:
        v = os.environ.get(name)
        if v:
            return v
    if spec.key_required:
        raise ProviderError(
            f"llm:{spec.label} needs an API key in the environment variable "
            f"{' or '.join(spec.api_key_env)}; or use the offline generator "
            "'--constraints knowledge' (or a fallback chain 'llm:...,knowledge')"
        )
    return "not-needed"


def _retry_after(headers: Any) -> float | None:
    try:
        v = headers.get("retry-after") if headers is not None else None
        return float(v) if v is not None else None
    except (TypeError, ValueError):
        return None


def with_retries(spec: LLMSpec, deadline: float, send: Any, classify: Any) -> ChatResult:
    """Call ``send(timeout)`` until it succeeds, retrying what ``classify`` marks retryable."""
    attempt = 0
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            raise ProviderError(
                f"llm:{spec.label}: total deadline of {spec.deadline:.0f} s "
                f"exceeded after {attempt} attempt(s)"
            )
        t0 = time.monotonic()
        try:
            res: ChatResult = send(min(spec.timeout, left))
            res.latency_s = time.monotonic() - t0
            res.http_attempts = attempt + 1
            return res
        except Exception as e:
            err = classify(e)
            if not isinstance(err, _Retryable):
                raise err from None
            attempt += 1
            if attempt > spec.retries:
                raise ProviderError(f"llm:{spec.label}: gave up after {attempt} attempt(s): {err}") from None
            wait = err.retry_after if err.retry_after is not None else 0.5 * 2 ** (attempt - 1)
            wait = min(wait, 20.0) * (1 + 0.1 * random.random())
            if time.monotonic() + wait >= deadline:
                raise ProviderError(
                    f"llm:{spec.label}: {err}; no time left to retry within "
                    f"the {spec.deadline:.0f} s deadline"
                ) from None
            log.info("llm:%s: %s; retry %d in %.2f s", spec.label, err, attempt, wait)
            time.sleep(wait)


def _status_error(spec: LLMSpec, status: int, body: str, headers: Any) -> Exception:
    if status == 429 or status >= 500:
        return _Retryable(f"HTTP {status}", _retry_after(headers))
    hint = {
        401: f" (check {' or '.join(spec.api_key_env)})",
        403: " (the key lacks access to this model)",
        404: f" (is '{spec.model}' served at {spec.base_url or 'the default URL'}?)",
    }
    return ProviderError(f"llm:{spec.label}: HTTP {status}{hint.get(status, '')}: {body[:300]}")


def classify_sdk_error(spec: LLMSpec, sdk: Any, base: type, host: str, e: Exception) -> Exception:
    """Map an SDK exception (both SDKs share the error names) to retryable or ProviderError."""
    if isinstance(e, sdk.APIStatusError):
        return _status_error(spec, e.status_code, e.response.text, e.response.headers)
    if isinstance(e, sdk.APITimeoutError):
        return _Retryable("request timed out")
    if isinstance(e, sdk.APIConnectionError):
        return _Retryable(f"cannot connect to {spec.base_url or host}")
    if isinstance(e, ProviderError):
        return e
    if isinstance(e, base):
        return ProviderError(f"llm:{spec.label}: {type(e).__name__}: {e}")
    return ProviderError(f"llm:{spec.label}: unexpected {type(e).__name__}: {e}")


def _png_data_url(png: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(png).decode()


class OpenAIChat:
    """OpenAI chat completions (also Ollama, vLLM, LM Studio, Gemini's OpenAI endpoint)."""

    def __init__(self, spec: LLMSpec):
        try:
            import openai
        except ImportError:
            raise MissingDependencyError("openai", "llm", f"llm:{spec.label}") from None
        self.spec, self._openai = spec, openai
        self.client = openai.OpenAI(
            api_key=_api_key(spec), base_url=spec.base_url, max_retries=0, timeout=spec.timeout
        )

    def chat(
        self,
        system: str,
        messages: list[Message],
        schema: dict[str, Any],
        schema_name: str,
        max_tokens: int,
        deadline: float,
    ) -> ChatResult:
        msgs: list[dict[str, Any]] = [{"role": "system", "content": system}]
        for m in messages:
            if m.images:
                parts: list[dict[str, Any]] = [{"type": "text", "text": m.text}]
                parts += [{"type": "image_url", "image_url": {"url": _png_data_url(p)}} for p in m.images]
                msgs.append({"role": m.role, "content": parts})
            else:
                msgs.append({"role": m.role, "content": m.text})
        kw: dict[str, Any] = {"model": self.spec.model, "messages": msgs, "max_completion_tokens": max_tokens}
        if self.spec.temperature is not None:
            kw["temperature"] = self.spec.temperature
        if self.spec.json_mode == "schema":
            kw["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": schema_name, "schema": schema, "strict": True},
            }
        elif self.spec.json_mode == "object":
            kw["response_format"] = {"type": "json_object"}

        def send(timeout: float) -> ChatResult:
            r = self.client.chat.completions.create(timeout=timeout, **kw)
            if not r.choices:
                raise ProviderError(f"llm:{self.spec.label}: the response has no choices")
            ch = r.choices[0]
            refusal = getattr(ch.message, "refusal", None) or ""
            finish = {"length": "length", "content_filter": "refusal"}.get(ch.finish_reason or "stop", "stop")
            if refusal:
                finish = "refusal"
            u = r.usage
            return ChatResult(
                text=ch.message.content or "",
                finish=finish,
                refusal=refusal,
                input_tokens=getattr(u, "prompt_tokens", 0) or 0,
                output_tokens=getattr(u, "completion_tokens", 0) or 0,
            )

        return with_retries(self.spec, deadline, send, self._classify)

    def _classify(self, e: Exception) -> Exception:
        return classify_sdk_error(self.spec, self._openai, self._openai.OpenAIError, "api.openai.com", e)


class AnthropicChat:
    """Anthropic messages API; structured output through one forced tool call."""

    def __init__(self, spec: LLMSpec):
        try:
            import anthropic
        except ImportError:
            raise MissingDependencyError("anthropic", "llm", f"llm:{spec.label}") from None
        self.spec, self._anthropic = spec, anthropic
        self.client = anthropic.Anthropic(
            api_key=_api_key(spec), base_url=spec.base_url, max_retries=0, timeout=spec.timeout
        )

    def chat(
        self,
        system: str,
        messages: list[Message],
        schema: dict[str, Any],
        schema_name: str,
        max_tokens: int,
        deadline: float,
    ) -> ChatResult:
        msgs: list[dict[str, Any]] = []
        for m in messages:
            parts: list[dict[str, Any]] = [
                {
                    "type": "image",
                    "source": {
                        "type": "base64",
                        "media_type": "image/png",
                        "data": base64.b64encode(p).decode(),
                    },
                }
                for p in m.images
            ]
            parts.append({"type": "text", "text": m.text})
            msgs.append({"role": m.role, "content": parts})
        kw: dict[str, Any] = {
            "model": self.spec.model,
            "system": system,
            "messages": msgs,
            "max_tokens": max_tokens,
        }
        if self.spec.temperature is not None:
            kw["temperature"] = self.spec.temperature
        if self.spec.json_mode != "none":
            kw["tools"] = [{"name": schema_name, "description": "Report the answer.", "input_schema": schema}]
            kw["tool_choice"] = {"type": "tool", "name": schema_name}

        def send(timeout: float) -> ChatResult:
            import json

            r = self.client.messages.create(timeout=timeout, **kw)
            text = ""
            for block in r.content:
                if block.type == "tool_use":
                    text = json.dumps(block.input)
                    break
                if block.type == "text":
                    text += block.text
            finish = {"max_tokens": "length", "refusal": "refusal"}.get(r.stop_reason or "", "stop")
            return ChatResult(
                text=text,
                finish=finish,
                refusal=text if finish == "refusal" else "",
                input_tokens=r.usage.input_tokens or 0,
                output_tokens=r.usage.output_tokens or 0,
            )

        return with_retries(self.spec, deadline, send, self._classify)

    def _classify(self, e: Exception) -> Exception:
        return classify_sdk_error(
            self.spec, self._anthropic, self._anthropic.AnthropicError, "api.anthropic.com", e
        )


def make_provider(spec: LLMSpec) -> ChatProvider:
    """The provider client for ``spec`` (raises a clear error when the SDK or key is missing)."""
    return AnthropicChat(spec) if spec.protocol == "anthropic" else OpenAIChat(spec)
