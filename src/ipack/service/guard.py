"""ASGI guard in front of the FastAPI apps: every refused body gets a JSON answer.

* bodies over the limit: 413 JSON, from the Content-Length header or while reading a chunked
  body (at most the limit is buffered);
* JSON bodies with NaN, Infinity, 1e999, integers of more than 30 digits or nesting deeper
  than ``ipack.model.io.MAX_DEPTH``: 422 JSON naming the place (``["body", "settings",
  "time_limit"]``), before FastAPI sees them (its own validation error could not even be
  rendered for a non-finite value: that was a 500 text/plain).

FastAPI then parses the same bytes again; the guard only ever refuses.
"""

from __future__ import annotations

import hmac
import json
import logging
import math
from collections.abc import Awaitable, Callable, MutableMapping, Sequence
from typing import Any

from ipack.errors import SceneError, short
from ipack.model.io import bad_number, format_path, parse_json_text

log = logging.getLogger("ipack.service")

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


async def send_json(send: Send, status: int, content: Any) -> None:
    """A complete JSON response on a raw ASGI ``send``."""
    body = json.dumps(content).encode()
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())],
        }
    )
    await send({"type": "http.response.body", "body": body})


def _too_large(limit: int) -> dict[str, Any]:
    return {"detail": f"request body larger than the limit of {limit} bytes"}


class BodyGuard:
    """Size limit (413) and number / depth check (422) of request bodies, both JSON."""

    def __init__(self, app: ASGIApp, max_body_size: int):
        self.app = app
        self.max_body_size = max_body_size

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http" or scope.get("method") in ("GET", "HEAD", "OPTIONS"):
            await self.app(scope, receive, send)
            return
        headers = {k.lower(): v for k, v in scope.get("headers", [])}
        try:
            declared = int(headers.get(b"content-length", b"-1"))
        except ValueError:
            declared = -1
        if declared > self.max_body_size:
            await send_json(send, 413, _too_large(self.max_body_size))
            return
        chunks: list[bytes] = []
        size, more = 0, True
        while more:
            msg = await receive()
            if msg["type"] == "http.disconnect":
                return
            chunk = msg.get("body", b"")
            size += len(chunk)
            if size > self.max_body_size:
                await send_json(send, 413, _too_large(self.max_body_size))
                return
            chunks.append(chunk)
            more = bool(msg.get("more_body", False))
        body = b"".join(chunks)
        if b"json" in headers.get(b"content-type", b"") and body.strip():
            problem = self._check_json(body)
            if problem is not None:
                await send_json(send, 422, {"detail": [problem]})
                return
        sent = False

        async def replay() -> Message:
            nonlocal sent
            if sent:
                return await receive()
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}

        await self.app(scope, replay, send)

    @staticmethod
    def _check_json(body: bytes) -> dict[str, Any] | None:
        try:
            data = parse_json_text(body, "body")
        except SceneError as e:
            if "malformed JSON: nested" in str(e) or "integer" in str(e):
                return {"loc": ["body"], "msg": str(e), "type": "value_error"}
            return None  # malformed JSON: FastAPI answers it (422 json_invalid)
        bad = bad_number(data)
        if bad is None:
            return None
        path, what = bad
        return {
            "loc": ["body", *path],
            "msg": f"{format_path(['body', *path])}: {what}",
            "type": "finite_number",
        }


def _safe(value: Any, depth: int = 0) -> Any:
    """A JSON-safe, short rendering of an offending input value."""
    if isinstance(value, bool) or value is None or isinstance(value, int):
        return value if not isinstance(value, int) or abs(value) < 10**15 else short(value, 40)
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, str):
        return short(value, 100)
    return short(type(value).__name__, 40)


def clean_errors(errors: Sequence[Any], limit: int = 20) -> list[dict[str, Any]]:
    """Validation errors as JSON-safe rows (loc, msg, type, a short input), at most ``limit``."""
    out = []
    for e in list(errors)[:limit]:
        row = {
            "loc": [p if isinstance(p, int) else short(p, 60) for p in e.get("loc", ())],
            "msg": short(e.get("msg", ""), 300),
            "type": str(e.get("type", "")),
        }
        if "input" in e and not isinstance(e["input"], dict | list | tuple):
            row["input"] = _safe(e["input"])
        out.append(row)
    if len(errors) > limit:
        out.append({"loc": [], "msg": f"... and {len(errors) - limit} more problems", "type": "truncated"})
    return out


def tokens_equal(given: str, expected: bytes) -> bool:
    """Constant-time comparison of a header value with a secret, as bytes: a non-ASCII header
    (which Starlette decodes as latin-1) is a mismatch, never a TypeError."""
    return hmac.compare_digest(given.encode("latin-1", "replace"), expected)


def install_guards(app: Any, max_body_bytes: int) -> None:
    """The body guard and JSON-safe handlers for validation errors and HTTP errors."""
    from fastapi.exceptions import RequestValidationError
    from fastapi.responses import JSONResponse

    app.add_middleware(BodyGuard, max_body_size=max_body_bytes)

    @app.exception_handler(RequestValidationError)
    async def _invalid(request: Any, exc: RequestValidationError) -> JSONResponse:
        return JSONResponse({"detail": clean_errors(exc.errors())}, status_code=422)

    @app.exception_handler(Exception)
    async def _bug(request: Any, exc: Exception) -> JSONResponse:
        log.error("unhandled error on %s %s", request.method, request.url.path, exc_info=exc)
        return JSONResponse({"detail": f"internal error ({type(exc).__name__}); logged on the server"}, 500)
