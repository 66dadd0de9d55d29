"""Refused requests always get JSON: non-finite numbers, huge and deep bodies, odd headers."""

from __future__ import annotations

import json

import httpx
import pytest

from ipack.service import ServiceConfig
from ipack.service.testing import running_server

CFG = ServiceConfig(max_time_limit=1.0, max_items=20, api_key="k\u00e9y", max_body_bytes=200_000)
H = {"x-api-key": "k\u00e9y".encode(), "content-type": b"application/json"}


@pytest.fixture(scope="module")
def base():
    with running_server(CFG) as url:
        yield url


@pytest.fixture(scope="module")
def http():
    with httpx.Client(timeout=30) as c:  # one client: no TLS-context set-up per request
        yield c


@pytest.fixture(scope="module")
def bodies(demo_module):
    scene = json.loads(demo_module.model_dump_json())
    plan = {"status": "feasible", "solver": "x", "placements": []}
    return {
        "/v1/plan": (scene, "{S}"),
        "/v1/constraints": (scene, "{S}"),
        "/v1/minbox": ({"scene": scene}, '{"scene": {S}}'),
        "/v1/score": ({"scene": scene, "plan": plan}, '{"scene": {S}, "plan": ' + json.dumps(plan) + "}"),
    }


@pytest.fixture(scope="module")
def demo_module():
    from ipack.model.io import demo_scene

    return demo_scene()


def _json_error(r: httpx.Response, code: int) -> dict:
    assert r.status_code == code, (r.status_code, r.text[:300])
    assert r.headers["content-type"] == "application/json", r.headers
    return r.json()


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1e999", "-1e999", "1" * 40, "9" * 5000])
@pytest.mark.parametrize("where", ["settings.padding", "items.0.dims.1", "containers.0.max_mass"])
def test_non_finite_numbers_are_422_json_on_every_post(base, http, bodies, literal, where):
    for path, (obj, _) in bodies.items():
        scene = json.loads(json.dumps(obj.get("scene", obj)))
        node = scene
        keys = [int(k) if k.isdigit() else k for k in where.split(".")]
        for k in keys[:-1]:
            node = node[k]
        node[keys[-1]] = "__X__"
        text = json.dumps(scene).replace('"__X__"', literal)
        raw = text if path in ("/v1/plan", "/v1/constraints") else _wrap(path, text, obj)
        err = _json_error(http.post(base + path, content=raw, headers=H), 422)
        row = err["detail"][0]
        assert row["loc"][-1] == keys[-1], row
        assert "finite" in row["msg"] or "30 digits" in row["msg"], row


def _wrap(path: str, scene_text: str, obj: dict) -> str:
    rest = {k: v for k, v in obj.items() if k != "scene"}
    return '{"scene": ' + scene_text + "".join(f', "{k}": {json.dumps(v)}' for k, v in rest.items()) + "}"


def test_non_finite_outside_the_scene(base, http, bodies):
    scene = bodies["/v1/minbox"][0]["scene"]
    r = http.post(base + "/v1/minbox", content='{"scene": ' + json.dumps(scene) + ', "tol": NaN}', headers=H)
    assert _json_error(r, 422)["detail"][0]["loc"] == ["body", "tol"]
    plan = {"status": "feasible", "solver": "x", "placements": [], "timings": {"total_s": "__X__"}}
    text = json.dumps({"scene": scene, "plan": plan}).replace('"__X__"', "Infinity")
    r = http.post(base + "/v1/score", content=text, headers=H)
    assert _json_error(r, 422)["detail"][0]["loc"] == ["body", "plan", "timings", "total_s"]


@pytest.mark.parametrize("depth", [100, 50_000])
def test_deep_nesting_is_one_json_error(base, http, depth):
    for path in ("/v1/plan", "/v1/score"):
        r = http.post(base + path, content="[" * depth + "]" * depth, headers=H)
        assert "nested deeper than" in _json_error(r, 422)["detail"][0]["msg"]


def test_413_is_json(base, http):
    big = b'{"items": [' + b" " * 300_000 + b"]}"
    r = http.post(base + "/v1/plan", content=big, headers=H)
    assert "larger than the limit of 200000 bytes" in _json_error(r, 413)["detail"]

    def chunks():  # no content-length: the limit holds while reading
        for _ in range(30):
            yield b" " * 50_000

    r = http.post(base + "/v1/plan", content=chunks(), headers=H)
    assert _json_error(r, 413)["detail"]


def test_validation_errors_render_and_are_truncated(base, http, bodies):
    scene = json.loads(json.dumps(bodies["/v1/plan"][0]))
    scene["items"][0]["name"] = 5
    scene["items"][1]["id"] = "x" * 1_000  # a long bad value is not echoed in full
    scene["items"][1]["dims"] = "x" * 100_000
    r = http.post(base + "/v1/plan", json=scene, headers=H)
    err = _json_error(r, 422)
    assert len(r.text) < 5_000 and all(len(json.dumps(e)) < 1_000 for e in err["detail"])


def test_non_ascii_api_keys_are_401_not_500(base, http):
    for key in ("\u00e9", "\u00c3\u00a9", "nope", ""):
        r = http.get(base + "/v1/version", headers={"x-api-key": key.encode()})
        assert _json_error(r, 401)["detail"]
    r = http.get(base + "/v1/version", headers=H)  # a non-ASCII key, sent as its UTF-8 bytes
    assert r.status_code == 200
