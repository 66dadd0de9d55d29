"""Regression: a client cannot make the server send its credentials anywhere (issue 17).

A capture server on loopback records every request and its Authorization header; the service
holds a fake secret in the environment. Attack specs naming the capture server as base_url and
the secret as api_key_env must be refused (422 naming the spec) with nothing sent. The same
capture server, configured by the operator, does get the key: the capture is not vacuous."""

from __future__ import annotations

import json
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

import httpx
import pytest

from ipack.errors import SceneError
from ipack.service import GeneratorPolicy, ServiceConfig, create_app, parse_generator_entries
from ipack.service.testing import running_server

SECRET_VAR = "IPACK_TEST_LEAK_SECRET"
SECRET = "sk-test-do-not-leak-0123456789"


class Capture:
    """Records method, path and Authorization header of every request; answers 500."""

    def __init__(self) -> None:
        self.seen: list[dict[str, Any]] = []
        cap = self

        class Handler(BaseHTTPRequestHandler):
            def log_message(self, *a: Any) -> None:
                pass

            def _any(self) -> None:
                cap.seen.append(
                    {"method": self.command, "path": self.path, "auth": self.headers.get("authorization")}
                )
                self.send_response(500)
                self.send_header("content-length", "0")
                self.end_headers()

            do_GET = do_POST = do_PUT = do_HEAD = _any

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}"
        threading.Thread(target=self.httpd.serve_forever, daemon=True).start()

    def close(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture
def capture(monkeypatch) -> Iterator[Capture]:
    monkeypatch.setenv(SECRET_VAR, SECRET)
    monkeypatch.setenv("OPENAI_API_KEY", SECRET + "-openai")
    c = Capture()
    yield c
    c.close()


def attack_specs(url: str) -> list[str]:
    spec = f"llm:openai-compatible/x?base_url={url}/v1&api_key_env={SECRET_VAR}&cache=0&retries=0"
    return [
        spec,
        f"llm:openai-compatible/x?base_url={url}/v1&cache=0",  # the server's OPENAI_API_KEY
        f"llm:openai/gpt-5?base_url={url}/v1&cache=0",
        f"knowledge,{spec}",  # hidden in a fallback chain
        f"vote:knowledge,none,{spec}",  # hidden in a vote
        f"vote-union:{spec},knowledge",
        " knowledge ,llm:openai-compatible/x",
    ]


def body(demo) -> dict:
    return json.loads(demo.model_dump_json())


def test_no_request_leaves_for_a_client_chosen_spec(capture, demo):
    with running_server(ServiceConfig(max_time_limit=1.0)) as url:
        for spec in attack_specs(capture.url):
            for path, kw in (
                ("/v1/constraints", {"params": {"generator": spec}, "json": body(demo)}),
                ("/v1/plan", {"params": {"constraints": spec}, "json": body(demo)}),
                ("/v1/minbox", {"json": {"scene": body(demo), "constraints": spec}}),
            ):
                r = httpx.post(url + path, timeout=30, **kw)
                assert r.status_code == 422, (path, spec, r.status_code, r.text)
                assert r.headers["content-type"] == "application/json"
                assert "is not allowed on this server" in r.json()["detail"], r.text
                assert "llm:openai" in r.json()["detail"]  # names the refused spec
        # the attack exactly as in the issue: the spec's '&' unescaped in the query string
        raw = (
            f"{url}/v1/constraints?generator=llm:openai-compatible/x?base_url={capture.url}/v1"
            f"&api_key_env={SECRET_VAR}"
        )
        r = httpx.post(raw, json=body(demo), timeout=30)
        assert r.status_code == 422 and "not allowed" in r.text
        assert httpx.get(f"{url}/v1/version").json()["generators"] == ["knowledge", "none"]
    assert capture.seen == []


def test_operator_configured_generator_reaches_its_endpoint(capture, demo):
    """Positive control: the operator's spec is used (and the key goes where the operator said)."""
    local = f"llm:openai-compatible/m?base_url={capture.url}/v1&api_key_env={SECRET_VAR}&cache=0&retries=0"
    cfg = ServiceConfig(max_time_limit=1.0, generators={"knowledge": "knowledge", "local": local})
    with running_server(cfg) as url:
        r = httpx.post(f"{url}/v1/constraints", params={"generator": "local"}, json=body(demo), timeout=60)
        assert r.status_code == 502, r.text  # the capture server answers 500
        assert capture.seen and capture.seen[0]["auth"] == f"Bearer {SECRET}"
        n = len(capture.seen)
        # the full operator spec is accepted verbatim too; a changed one is not
        r = httpx.post(f"{url}/v1/constraints", params={"generator": local + "&x=1"}, json=body(demo))
        assert r.status_code == 422 and len(capture.seen) == n


def test_policy_resolution():
    pol = GeneratorPolicy({"none": "none", "knowledge": "knowledge", "k2": "knowledge"})
    assert pol.build("k2").name == "knowledge"
    assert pol.build("none,knowledge").name == "none,knowledge"
    assert pol.build("vote:knowledge,k2,none").name.startswith("vote:")
    for bad in ("", "vote:knowledge", "llm:openai/gpt-5", "knowledge-embed", "knowledge,oracle"):
        with pytest.raises(SceneError, match="not allowed|at least two|empty"):
            pol.check(bad)
    long = "llm:openai/" + "x" * 10_000
    with pytest.raises(SceneError) as e:
        pol.check(long)
    assert len(str(e.value)) < 500  # the refused spec is truncated in the message


def test_generator_entries_and_bad_operator_specs():
    entries = ["knowledge", "gpt=llm:openai/gpt-5?timeout=30", "llm:ollama/qwen3?timeout=5"]
    assert parse_generator_entries(entries) == {
        "knowledge": "knowledge",
        "gpt": "llm:openai/gpt-5?timeout=30",
        "llm:ollama/qwen3?timeout=5": "llm:ollama/qwen3?timeout=5",
    }
    with pytest.raises(SceneError, match="'bad'.*oracle"):
        create_app(ServiceConfig(generators={"bad": "oracle"}))
