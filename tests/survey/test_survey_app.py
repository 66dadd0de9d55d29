"""The survey server over real HTTP, in real headless Chromium, and under load."""

from __future__ import annotations

import asyncio
import json
import secrets
import sqlite3
import statistics
import time
from pathlib import Path

import httpx
import pytest

from ipack.metrics import load_preferences
from ipack.service.testing import serve_app
from ipack.survey.app import create_survey_app, load_items
from tests.support.browser import browser_page

ARTIFACTS = Path(__file__).resolve().parents[2] / "test-artifacts"
ITEMS_YAML = """items:
  - {id: 100_half_egg_carton, name: Half egg carton}
  - {id: 101_bread, name: Bread loaf}
  - {id: 002_master_chef_can, name: Coffee can}
  - {id: 021_bleach_cleanser, name: Bleach}
  - {id: 011_banana, name: Banana}
  - {id: 005_tomato_soup_can, name: Tomato soup}
"""


@pytest.fixture
def items(tmp_path):
    p = tmp_path / "items.yaml"
    p.write_text(ITEMS_YAML)
    return load_items(p)


def pid() -> str:
    return secrets.token_hex(16)


def test_ranking_in_the_browser_lands_in_the_db_and_the_export(tmp_path, items):
    db = tmp_path / "survey.sqlite"
    app = create_survey_app(
        db,
        items,
        subset=5,
        consent="Anonymous; no personal data.",
        admin_token="adm",
        min_seconds=0.0,
        seed=1,
    )
    with serve_app(app) as url, browser_page() as (page, problems):
        page.goto(url + "/")
        page.click("#agree")
        page.wait_for_selector(".card")
        ids = page.eval_on_selector_all(".card", "els => els.map(e => e.dataset.id)")
        assert len(ids) == 5
        order = list(reversed(ids))
        page.click(f".card[data-id='{order[0]}']")
        page.click(f".card[data-id='{order[3]}']")  # a mistake ...
        page.click("#undo")  # ... undone
        for i in order[1:]:
            page.click(f".card[data-id='{i}']")
        assert page.inner_text(f".card[data-id='{order[2]}'] .rank") == "3"
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "survey.png"))
        page.click("#submit")
        page.wait_for_selector("#status:has-text('Thank you')")
        page.screenshot(path=str(ARTIFACTS / "survey_submitted.png"))
        page.goto(url + "/admin/")  # the login form; the token goes in a POST body, then a cookie
        page.fill("#token", "adm")
        page.click("#login")
        page.wait_for_selector("#counts")
        assert page.evaluate("document.cookie") == ""  # HttpOnly: scripts cannot read it
        assert "1 responses from 1 participants" in page.inner_text("#counts")
        assert page.locator("rect.cell").count() == 36
        assert problems == []
    rows = sqlite3.connect(db).execute("SELECT ranking FROM responses").fetchall()
    assert [json.loads(r[0]) for r in rows] == [order]
    with serve_app(app) as url:
        csv_text = httpx.get(f"{url}/admin/export.csv", headers={"x-admin-token": "adm"}).text
    (tmp_path / "prefs.csv").write_text(csv_text)
    table = load_preferences(tmp_path / "prefs.csv")
    for i, a in enumerate(order):
        for b in order[i + 1 :]:
            assert table.below(a, b) == 1.0 and table.below(b, a) == 0.0
    assert len(table.p) == 20  # 5 items -> 10 pairs, both orders


@pytest.fixture
def server(tmp_path, items):
    app = create_survey_app(
        tmp_path / "s.sqlite", items, subset=4, admin_token="adm", min_seconds=0.0, max_seconds=3600, seed=2
    )
    with serve_app(app) as url:
        yield url, app


def _session(url: str, participant: str) -> dict:
    r = httpx.post(f"{url}/api/session", json={"participant": participant})
    assert r.status_code == 200, r.text
    return r.json()


def test_submission_validation(server):
    url, _ = server
    p = pid()
    s = _session(url, p)
    ids = [it["id"] for it in s["items"]]
    post = lambda body: httpx.post(f"{url}/api/submit", json=body)
    base = {"session_id": s["session_id"], "participant": p}
    others = {
        "100_half_egg_carton",
        "101_bread",
        "002_master_chef_can",
        "021_bleach_cleanser",
        "011_banana",
        "005_tomato_soup_can",
    } - set(ids)
    r = post(base | {"order": [*ids[:3], sorted(others)[0]]})
    assert r.status_code == 422 and "were not shown" in r.json()["detail"]
    r = post(base | {"order": [ids[0], *ids[:3]]})
    assert r.status_code == 422 and "more than once" in r.json()["detail"]
    r = post(base | {"order": ids[:3]})
    assert r.status_code == 422 and "missing" in r.json()["detail"]
    r = post(base | {"participant": pid(), "order": ids})
    assert r.status_code == 403
    r = post(base | {"session_id": pid(), "order": ids})
    assert r.status_code == 404
    r = post({"session_id": "x", "participant": p, "order": ids})
    assert r.status_code == 422 and r.json()["detail"][0]["loc"] == ["body", "session_id"]
    r = httpx.post(f"{url}/api/submit", content=b"[" * 70_000, headers={"content-type": "application/json"})
    assert r.status_code == 413 and r.headers["content-type"] == "application/json"
    for bad in ("NaN", "1e999", "[" * 5_000):
        r = httpx.post(
            f"{url}/api/submit",
            content='{"session_id": "a", "participant": "b", "order": [' + bad + "]}",
            headers={"content-type": "application/json"},
        )
        assert r.status_code == 422 and r.headers["content-type"] == "application/json", r.text
    first = post(base | {"order": ids})
    assert first.status_code == 200 and first.json()["stored"] is True
    again = post(base | {"order": ids})  # the same submission twice: idempotent
    assert again.status_code == 200 and again.json() == {**first.json(), "stored": False, "duplicate": True}
    other = post(base | {"order": list(reversed(ids))})
    assert other.status_code == 409
    assert httpx.get(f"{url}/admin/stats").status_code == 401
    st = httpx.get(f"{url}/admin/stats", headers={"x-admin-token": "adm"}).json()
    assert st["responses"] == 1


def test_time_window(tmp_path, items):
    app = create_survey_app(tmp_path / "w.sqlite", items, subset=3, min_seconds=30.0)
    with serve_app(app) as url:
        p = pid()
        s = _session(url, p)
        r = httpx.post(
            f"{url}/api/submit",
            json={"session_id": s["session_id"], "participant": p, "order": [i["id"] for i in s["items"]]},
        )
        assert r.status_code == 422 and "at least 30 s" in r.json()["detail"]
    app = create_survey_app(tmp_path / "w2.sqlite", items, subset=3, min_seconds=0.0, max_seconds=0.2)
    with serve_app(app) as url:
        p = pid()
        s = _session(url, p)
        time.sleep(0.4)
        r = httpx.post(
            f"{url}/api/submit",
            json={"session_id": s["session_id"], "participant": p, "order": [i["id"] for i in s["items"]]},
        )
        assert r.status_code == 422 and "expired" in r.json()["detail"]


def test_subsets_are_balanced(server):
    url, app = server
    for _ in range(60):
        _session(url, pid())
    shown = app.state.store.stats()["pairs_shown"]
    assert len(shown) == 15  # every pair of the 6 items was shown
    # 60 sessions x 6 pairs each = 360 pair showings over 15 pairs: 24 each if perfect
    assert max(shown.values()) - min(shown.values()) <= 4, shown


def test_200_concurrent_submissions_none_lost_or_duplicated(server, capsys):
    url, app = server
    people = [pid() for _ in range(200)]
    sessions = [_session(url, p) for p in people]
    orders = [list(reversed([i["id"] for i in s["items"]])) for s in sessions]

    async def run() -> list[tuple[int, float]]:
        # one connection per request: no keep-alive reuse racing the server's idle timeout
        limits = httpx.Limits(max_connections=250, max_keepalive_connections=0)
        async with httpx.AsyncClient(timeout=120, limits=limits) as c:

            async def one(k: int) -> tuple[int, float]:
                t0 = time.perf_counter()
                r = await c.post(
                    f"{url}/api/submit",
                    json={
                        "session_id": sessions[k]["session_id"],
                        "participant": people[k],
                        "order": orders[k],
                    },
                )
                return r.status_code, time.perf_counter() - t0

            # every submission once, plus 50 of them sent a second time concurrently
            return await asyncio.gather(*[one(k) for k in [*range(200), *range(50)]])

    t0 = time.perf_counter()
    res = asyncio.run(run())
    wall = time.perf_counter() - t0
    lat = sorted(t for _, t in res)
    p95 = lat[int(0.95 * len(lat)) - 1]
    with capsys.disabled():
        print(
            f"\nsurvey load test: {len(res)} concurrent submissions (200 + 50 repeats) in "
            f"{wall:.2f} s, p50 {statistics.median(lat) * 1000:.0f} ms, "
            f"p95 {p95 * 1000:.0f} ms"
        )
    assert all(code == 200 for code, _ in res)
    stored = app.state.store.rankings()
    assert len(stored) == 200
    assert sorted(map(tuple, stored)) == sorted(map(tuple, orders))


def test_items_file_errors(tmp_path):
    from ipack.errors import SceneError

    p = tmp_path / "bad.yaml"
    p.write_text("items:\n  - {id: a, name: A}\n  - {id: a, name: B}\n")
    with pytest.raises(SceneError, match=r"items\[1\].id: duplicate id 'a'"):
        load_items(p)
    p.write_text("items:\n  - {id: 'a b', name: A}\n  - {id: c, name: C}\n")
    with pytest.raises(SceneError, match=r"items\[0\].id"):
        load_items(p)
    p.write_text("items:\n  - {id: a, name: A, image: nope.png}\n  - {id: c, name: C}\n")
    with pytest.raises(SceneError, match="no file"):
        load_items(p)


def test_admin_auth_header_cookie_never_the_url(server):
    url, _ = server
    with httpx.Client(base_url=url) as c:
        for tok in ("\u00e9", "adm\u00e9", "", "nope"):
            r = c.get("/admin/stats", headers={"x-admin-token": tok.encode()})
            assert r.status_code == 401 and r.headers["content-type"] == "application/json"
        r = c.get("/admin/", params={"token": "\u00e9"})
        assert r.status_code == 400 and "access logs" in r.json()["detail"]
        assert c.get("/admin/", params={"token": "adm"}).status_code == 400  # even the right one
        r = c.get("/admin/")
        assert r.status_code == 200 and 'name="token"' in r.text  # the login form, a page of its own
        r = c.get("/admin/", headers={"x-admin-token": "nope"})
        assert r.status_code == 401 and 'name="token"' in r.text  # a wrong token is refused
        r = c.post("/admin/login", data={"token": "wrong\u00e9"})
        assert r.status_code == 401 and "Wrong token" in r.text and "ipack_admin" not in c.cookies
        r = c.post("/admin/login", data={"token": "adm"})
        assert r.status_code == 303 and "adm" not in c.cookies["ipack_admin"]
        assert "httponly" in r.headers["set-cookie"].lower()
        assert c.get("/admin/stats").status_code == 200
        assert c.get("/admin/export.csv").text.startswith("class_a,class_b,")
        assert 'href="export.csv"' in c.get("/admin/").text
        c.post("/admin/logout")
        assert c.get("/admin/stats").status_code == 401


def test_openapi_and_docs_render(server):
    url, _ = server
    spec = httpx.get(f"{url}/openapi.json")
    assert spec.status_code == 200 and "/api/submit" in spec.json()["paths"]
    params = spec.json()["paths"]["/admin/stats"]["get"]["parameters"]
    assert {(p["name"], p["in"]) for p in params} == {("x-admin-token", "header"), ("ipack_admin", "cookie")}
    assert httpx.get(f"{url}/docs").status_code == 200
