"""The REST service over real HTTP on loopback (uvicorn in a thread)."""

from __future__ import annotations

import json
import threading
import time

import httpx
import pytest

from ipack import Plan
from ipack.service import ServiceConfig
from ipack.service.testing import running_server

FAST = ServiceConfig(max_time_limit=5.0, max_items=20, request_deadline=60.0, workers=2)


@pytest.fixture(scope="module")
def base():
    with running_server(FAST) as url:
        yield url


def demo_body(demo) -> dict:
    return json.loads(demo.model_dump_json())


def test_health_and_version(base):
    assert httpx.get(f"{base}/v1/health").json()["status"] == "ok"
    v = httpx.get(f"{base}/v1/version").json()
    assert v["ipack"] and "cpsat" in v["solvers"]


def test_plan_is_the_cli_plan(base, demo):
    r = httpx.post(f"{base}/v1/plan", json=demo_body(demo), timeout=60)
    assert r.status_code == 200, r.text
    p = Plan.model_validate(r.json())
    assert p.validated and p.status.value == "optimal" and len(p.placements) == len(demo.items)
    assert len(p.constraints) > 0  # knowledge constraints by default
    r0 = httpx.post(f"{base}/v1/plan?constraints=none", json=demo_body(demo), timeout=60)
    assert len(Plan.model_validate(r0.json()).constraints) == 0


def test_422_names_the_field(base, demo):
    body = demo_body(demo)
    body["items"][2]["dims"] = [0.1, -0.2, 0.1]
    r = httpx.post(f"{base}/v1/plan", json=body)
    assert r.status_code == 422
    locs = [e["loc"] for e in r.json()["detail"]]
    assert ["body", "items", 2, "dims", 1] in locs
    body = demo_body(demo)
    body["constraints"] = {"no_stack_on": [{"bottom": "eggs", "top": "caviar"}]}
    r = httpx.post(f"{base}/v1/plan", json=body)
    assert r.status_code == 422 and "caviar" in r.text
    r = httpx.post(f"{base}/v1/plan?constraints=oracle", json=demo_body(demo))
    assert r.status_code == 422 and "generator 'oracle' is not allowed" in r.text
    r = httpx.post(f"{base}/v1/plan", content=b"{not json", headers={"content-type": "application/json"})
    assert r.status_code == 422


def test_limits(base, demo):
    body = demo_body(demo)
    body["items"] = [dict(body["items"][0], id=f"i{k}") for k in range(25)]
    r = httpx.post(f"{base}/v1/plan", json=body)
    assert r.status_code == 422 and "25 items exceed the limit of 20" in r.text
    assert r.json()["detail"][0]["loc"] == ["body", "items"]
    big = b'{"items": [' + b" " * 1_100_000 + b"]}"
    r = httpx.post(f"{base}/v1/plan", content=big, headers={"content-type": "application/json"})
    assert r.status_code == 413

    def chunks():  # no content-length: the limit is enforced while reading
        for _ in range(30):
            yield b" " * 50_000

    r = httpx.post(f"{base}/v1/plan", content=chunks(), headers={"content-type": "application/json"})
    assert r.status_code == 413


def test_time_limit_is_clamped(base, demo):
    body = demo_body(demo)
    body["settings"]["time_limit"] = 1e6
    r = httpx.post(f"{base}/v1/plan", json=body, timeout=60)
    assert r.status_code == 200


def test_minbox_constraints_score(base, demo):
    r = httpx.post(
        f"{base}/v1/minbox", json={"scene": demo_body(demo), "shape": "free", "tol": 0.01}, timeout=120
    )
    assert r.status_code == 200, r.text
    mb = r.json()
    assert mb["dims"] and mb["plan"]["validated"] and 0 < mb["density"] <= 1
    r = httpx.post(f"{base}/v1/constraints", json=demo_body(demo))
    assert r.status_code == 200 and r.json()["source"] == "knowledge"
    assert any(c["top"] for c in r.json()["constraints"]["no_stack_on"])
    p = httpx.post(f"{base}/v1/plan", json=demo_body(demo), timeout=60).json()
    r = httpx.post(f"{base}/v1/score", json={"scene": demo_body(demo), "plan": p})
    assert r.status_code == 200, r.text
    s = r.json()
    assert s["valid"] and s["density"] > 0 and s["N_o"] >= s["C"] >= 0
    bad = dict(p, placements=p["placements"][:-1])  # a plan that leaves an item out
    r = httpx.post(f"{base}/v1/score", json={"scene": demo_body(demo), "plan": bad})
    assert r.status_code == 200 and r.json()["valid"] is False
    missing = p["placements"][-1]["item_id"]  # structured findings, not str(dataclass)
    assert any(missing in q["items"] and q["kind"] and q["message"] for q in r.json()["problems"])


def test_api_key(demo):
    with running_server(ServiceConfig(api_key="s3cret", max_time_limit=2.0)) as url:
        assert httpx.get(f"{url}/v1/health").status_code == 200
        assert httpx.get(f"{url}/v1/version").status_code == 401
        assert httpx.get(f"{url}/v1/version", headers={"x-api-key": "nope"}).status_code == 401
        assert httpx.get(f"{url}/v1/version", headers={"x-api-key": "s3cret"}).status_code == 200
        r = httpx.post(f"{url}/v1/plan", json=demo_body(demo))
        assert r.status_code == 401 and "X-API-Key" in r.text


def test_busy_deadline_provider_errors_and_responsive_loop(demo, llm_server):
    bad = f"llm:openai-compatible/x?base_url={llm_server.url}/v1&cache=0&retries=0"
    with running_server(ServiceConfig(max_time_limit=2.0, generators={"x": bad})) as url:
        llm_server.push({"status": 400})
        r = httpx.post(f"{url}/v1/plan", params={"constraints": "x"}, json=demo_body(demo), timeout=30)
        assert r.status_code == 502 and "HTTP 400" in r.text, r.text
    slow = f"llm:openai-compatible/slow?base_url={llm_server.url}/v1&cache=0&retries=0"
    gens = {"knowledge": "knowledge", "slow": slow}
    cfg = ServiceConfig(workers=1, queue=0, request_deadline=3.0, max_time_limit=2.0, generators=gens)
    with running_server(cfg) as url:
        llm_server.push({"sleep": 6.0})
        out: dict = {}

        def first() -> None:
            out["r"] = httpx.post(
                f"{url}/v1/constraints", params={"generator": "slow"}, json=demo_body(demo), timeout=30
            )

        t = threading.Thread(target=first)
        t.start()
        for _ in range(200):  # answered while the slow request is in flight: the loop is not blocked
            h = httpx.get(f"{url}/v1/health", timeout=5)
            if h.json()["in_flight"] == 1:
                break
            time.sleep(0.01)
        assert h.status_code == 200 and h.json()["in_flight"] == 1
        r2 = httpx.post(f"{url}/v1/plan", json=demo_body(demo), timeout=30)
        assert r2.status_code == 503 and "busy" in r2.text
        t.join()
        assert out["r"].status_code == 504 and "deadline" in out["r"].text


def test_openapi_is_generated_from_the_models(base):
    spec = httpx.get(f"{base}/openapi.json").json()
    assert {"/v1/plan", "/v1/minbox", "/v1/constraints", "/v1/score", "/v1/health", "/v1/version"} <= set(
        spec["paths"]
    )
    assert "Scene" in spec["components"]["schemas"] and "Plan" in spec["components"]["schemas"]


def test_load_100_concurrent_plan_requests(capsys):
    from ipack.bench.instances import random_scenes
    from ipack.service.loadtest import load_test

    scenes = [s.with_settings(time_limit=5.0) for s in random_scenes(6, 100, seed=3)]
    with running_server(ServiceConfig(workers=2)) as url:
        rep = load_test(url, scenes)
    with capsys.disabled():
        print(
            f"\nload test: {rep['requests']} concurrent plan requests, {rep['ok']} ok, "
            f"throughput {rep['throughput_rps']:.1f} req/s, p50 {rep['p50_s']:.2f} s, "
            f"p95 {rep['p95_s']:.2f} s"
        )
    assert rep["ok"] == 100 and rep["errors"] == 0 and rep["validated"] == 100
    assert rep["answered_each_once"]


def test_minbox_beyond_the_largest_box_is_an_answer_not_a_500(base):
    """A proportional search along a flat reference box: the boxes that could hold the item are
    larger than any the search tries. The service answers 200 with no box and the reason."""
    scene = {
        "items": [{"id": "cube", "dims": [0.5, 0.5, 0.5], "mass": 1.0}],
        "containers": [{"id": "flat", "dims": [1.0, 1.0, 0.0001]}],
    }
    r = httpx.post(f"{base}/v1/minbox", json={"scene": scene, "shape": "proportional"}, timeout=60)
    assert r.status_code == 200, r.text
    assert r.json()["dims"] is None and "no feasible box found up to 64 m" in r.json()["message"]
