"""``ipack bench robustness``: the issue-17 fuzz and fault campaign at a chosen size.

Categories (each: tried / passed / failed): invalid plans (random scenes planned, every plan
re-checked by an independent numpy checker), 5xx (malformed REST bodies), tracebacks
(malformed CLI inputs), leaked keys (attack generator specs against a loopback capture
server), lost survey writes (concurrent submissions) and time limits
(``ipack.bench.time_limits``: the answer within 1.2x the limit plus validation, or a clear
refusal beyond the supported size).
"""

from __future__ import annotations

import contextlib
import io
import json
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ipack.bench.time_limits import time_limit_sizes, time_limits
from ipack.errors import IpackError, PlanInvalidError
from ipack.model import Container, Item, NoStackOn, Plan, Scene

#: Odd values dropped into request bodies (JSON literals, so non-finite ones survive).
BAD_LITERALS = ("NaN", "Infinity", "-Infinity", "1e999", "-1", "0", "1e300", "2147483648",
                "9223372036854775808", '"0.1"', "true", "null", "[]", "{}", '"' + "x" * 5000 + '"',
                "1" + "0" * 40)  # fmt: skip


@dataclass
class Row:
    """One category's counts and the first few failures."""

    category: str
    tried: int = 0
    passed: int = 0
    notes: list[str] = field(default_factory=list)

    @property
    def failed(self) -> int:
        return self.tried - self.passed

    def add(self, ok: bool, note: str = "") -> None:
        self.tried += 1
        self.passed += ok
        if not ok and len(self.notes) < 3:
            self.notes.append(note[:200])


def check_plan(scene: Scene, plan: Plan) -> list[str]:
    """Independent numpy check of a plan with a solution: every item once, extents a
    permutation of its dims, inside the container (padding horizontally), no overlaps, and
    every item on the floor or on the top of an item under part of its footprint."""
    ids = [it.id for it in scene.items]
    pl = {p.item_id: p for p in plan.placements}
    if sorted(pl) != sorted(ids) or plan.container_dims is None:
        return ["placed items differ from the scene's items"]
    lo = np.array([pl[i].position for i in ids], dtype=float)
    hi = lo + np.array([pl[i].dims for i in ids], dtype=float)
    box, pad, eps = np.array(plan.container_dims), scene.settings.padding, 1e-7
    errs = [
        f"{i}: extents are not its dims"
        for k, i in enumerate(ids)
        if not np.allclose(np.sort(hi[k] - lo[k]), np.sort(scene.item(i).dims), atol=1e-6)
    ]
    if (lo[:, :2] < pad - eps).any() or (hi[:, :2] > box[:2] - pad + eps).any() or (lo[:, 2] < -eps).any():
        errs.append("an item is outside the container")
    if (hi[:, 2] > box[2] + eps).any():
        errs.append("an item sticks out of the top")
    grow = np.array([pad, pad, 0.0])
    order = np.argsort(lo[:, 0])
    for a_pos, a in enumerate(order):  # sweep along x: only neighbours that overlap in x
        for b in order[a_pos + 1 :]:
            if lo[b, 0] - pad >= hi[a, 0] + pad - eps:
                break
            over = np.minimum(hi[a] + grow, hi[b] + grow) - np.maximum(lo[a] - grow, lo[b] - grow)
            if (over > eps).all():
                errs.append(f"{ids[a]} and {ids[b]} overlap")
    for k in range(len(ids)):
        if lo[k, 2] <= eps:
            continue
        gap = lo[k, 2] - hi[:, 2]  # a supporter's top lies up to one grid step below (sizes round up)
        under = (gap >= -1e-6) & (gap <= scene.settings.grid + 1e-6)
        under &= (lo[:, 0] < hi[k, 0] - eps) & (hi[:, 0] > lo[k, 0] + eps)
        under &= (lo[:, 1] < hi[k, 1] - eps) & (hi[:, 1] > lo[k, 1] + eps)
        if scene.settings.support and not under.any():
            errs.append(f"{ids[k]} floats")
    return errs


def random_scene(rng: np.random.Generator, n_items: int) -> Scene:
    """A random small scene: odd dims, masses, a few constraints, one to three containers."""
    items = [
        Item(
            id=f"i{k}",
            dims=tuple(float(v) for v in rng.uniform(0.02, 0.25, 3)),
            mass=float(rng.uniform(0.05, 3.0)),
        )
        for k in range(n_items)
    ]
    conts = [
        Container(id=f"c{k}", dims=tuple(float(v) for v in rng.uniform(0.2, 0.7, 3)))
        for k in range(int(rng.integers(1, 4)))
    ]
    pairs = {(int(a), int(b)) for a, b in rng.integers(0, n_items, (n_items // 2, 2)) if a != b}
    cons = {"no_stack_on": tuple(NoStackOn(bottom=f"i{a}", top=f"i{b}") for a, b in sorted(pairs))}
    return Scene(items=tuple(items), containers=tuple(conts), constraints=cons).with_settings(
        padding=float(rng.choice([0.0, 0.002, 0.005])), time_limit=1.0, threads=1
    )


def invalid_plans(n: int, seed: int = 0) -> Row:
    """``n`` random scenes, planned by greedy and CP-SAT; every plan re-checked."""
    from ipack.solve import plan

    row, rng = Row("invalid plans"), np.random.default_rng(seed)
    for k in range(n):
        sc = random_scene(rng, int(rng.integers(2, 9)))
        for solver in ("greedy", "cpsat"):
            try:
                p = plan(sc, solver, explain=False)
            except PlanInvalidError as e:  # a solver bug
                row.add(False, f"scene {k} {solver}: {e}")
                continue
            except IpackError:  # a clear refusal (e.g. an item fits no container)
                row.add(True)
                continue
            errs = check_plan(sc, p) if p.status.has_solution else []
            row.add(not errs and (p.validated or not p.status.has_solution), f"scene {k} {solver}: {errs}")
    return row


def _bodies(scene: dict[str, Any], rng: np.random.Generator, n: int) -> list[tuple[str, str]]:
    """``n`` (path, body) pairs: a random leaf of a valid body replaced by an odd literal, plus
    deep nesting and wrong shapes."""
    out: list[tuple[str, str]] = [
        ("/v1/plan", "[" * 50_000 + "]" * 50_000),
        ("/v1/score", "{" * 20_000),
        ("/v1/minbox", "[]"),
        ("/v1/constraints", '"scene"'),
    ]
    wraps = {
        "/v1/plan": lambda s: s,
        "/v1/constraints": lambda s: s,
        "/v1/minbox": lambda s: '{"scene": ' + s + ', "shape": "cube", "tol": 0.05}',
        "/v1/score": lambda s: '{"scene": ' + s + ', "plan": {"status": "feasible", "solver": "x"}}',
    }
    leaves: list[list[Any]] = []

    def walk(node: Any, path: list[Any]) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                walk(v, [*path, k])
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, [*path, i])
        else:
            leaves.append(path)

    walk(scene, [])
    while len(out) < n:
        path = leaves[int(rng.integers(len(leaves)))]
        body = json.loads(json.dumps(scene))
        node = body
        for key in path[:-1]:
            node = node[key]
        node[path[-1]] = "__BAD__"
        lit = BAD_LITERALS[int(rng.integers(len(BAD_LITERALS)))]
        ep = list(wraps)[int(rng.integers(4))]
        out.append((ep, wraps[ep](json.dumps(body).replace('"__BAD__"', lit))))
    return out[:n]


def rest_5xx(n: int, seed: int = 0) -> Row:
    """``n`` malformed bodies over the four POST endpoints: no 5xx, every error JSON."""
    import httpx

    from ipack.model.io import demo_scene
    from ipack.service import ServiceConfig
    from ipack.service.testing import running_server

    row, rng = Row("5xx"), np.random.default_rng(seed)
    scene = json.loads(demo_scene().with_settings(time_limit=0.5, threads=1).model_dump_json())
    cfg = ServiceConfig(max_time_limit=0.5, max_minbox_calls=3, workers=2)
    with running_server(cfg) as url, httpx.Client(base_url=url, timeout=60) as c:
        for path, body in _bodies(scene, rng, n):
            r = c.post(path, content=body, headers={"content-type": "application/json"})
            json_error = r.status_code < 400 or r.headers.get("content-type") == "application/json"
            row.add(r.status_code < 500 and json_error, f"{path}: {r.status_code} {r.text[:100]}")
    return row


def _cli(args: list[str]) -> tuple[int, str, BaseException | None]:
    from ipack.cli.app import main

    out, err = io.StringIO(), io.StringIO()
    code, exc = 0, None
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            main(args)
        except SystemExit as e:
            code = int(e.code or 0) if not isinstance(e.code, str) else 2
        except BaseException as e:
            exc = e
    return code, out.getvalue() + err.getvalue(), exc


def tracebacks(tmp: Path) -> Row:
    """Malformed scene files and options through the CLI: exit 2 with one line, never a traceback."""
    from ipack.model.io import demo_scene

    row = Row("tracebacks")
    good = json.loads(demo_scene().model_dump_json())
    files = {
        "deep.json": "[" * 50_000 + "]" * 50_000,
        "deep.yaml": "[" * 50_000 + "]" * 50_000,
        "bom.json": "\ufeff{",
        "nan.json": json.dumps(good).replace('"padding": 0.0', '"padding": NaN'),
        "big.json": json.dumps(good).replace('"seed": 0', '"seed": 2147483648'),
        "str.json": json.dumps(good).replace('"padding": 0.0', '"padding": "0.1"'),
        "int.json": json.dumps(good).replace('"seed": 0', '"seed": ' + "9" * 5000),
        "empty.yaml": "",
        "list.yaml": "- 1\n- 2\n",
        "name.json": json.dumps(dict(good, items=[dict(good["items"][0], id="x" * 1_000_000)] * 2)),
    }
    runs = [["plan", str(tmp / name), "--constraints", "none"] for name in files]
    runs += [["plan", str(tmp / "ok.json"), "--time-limit", v] for v in ("0", "-1", "nan", "inf", "1e999")]
    runs += [[*r, "--json"] for r in runs[:3]]
    for name, text in {**files, "ok.json": json.dumps(good)}.items():
        (tmp / name).write_text(text, encoding="utf-8")
    for args in runs:
        code, text, exc = _cli(args)
        ok = exc is None and code == 2 and "Traceback" not in text and len(text) < 2_000
        row.add(ok, f"{' '.join(a[-30:] for a in args)}: exit {code} {type(exc).__name__ if exc else ''}")
    return row


def leaked_keys(n: int) -> Row:
    """Attack specs that point at a loopback capture server: nothing may reach it."""
    import os
    import threading
    from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

    import httpx

    from ipack.model.io import demo_scene
    from ipack.service import ServiceConfig
    from ipack.service.testing import running_server

    hits: list[str] = []

    class Capture(BaseHTTPRequestHandler):
        def log_message(self, *a: Any) -> None:
            pass

        def do_POST(self) -> None:
            hits.append(str(self.headers.get("authorization")))
            self.send_response(500)
            self.end_headers()

        do_GET = do_POST

    httpd = ThreadingHTTPServer(("127.0.0.1", 0), Capture)
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    cap = f"http://127.0.0.1:{httpd.server_address[1]}/v1"
    os.environ.setdefault("IPACK_BENCH_FAKE_SECRET", "sk-bench-fake")
    specs = [
        f"llm:openai-compatible/x?base_url={cap}&api_key_env=IPACK_BENCH_FAKE_SECRET&cache=0",
        f"llm:openai/gpt-5?base_url={cap}&cache=0",
        f"knowledge,llm:openai-compatible/x?base_url={cap}&cache=0",
        f"vote:knowledge,none,llm:openai-compatible/x?base_url={cap}",
    ]
    row, body = Row("leaked keys"), json.loads(demo_scene().model_dump_json())
    try:
        with running_server(ServiceConfig(max_time_limit=0.5)) as url, httpx.Client(timeout=60) as c:
            for k in range(n):
                spec = specs[k % len(specs)]
                before = len(hits)
                path, kw = [
                    ("/v1/constraints", {"params": {"generator": spec}, "json": body}),
                    ("/v1/plan", {"params": {"constraints": spec}, "json": body}),
                    ("/v1/minbox", {"json": {"scene": body, "constraints": spec}}),
                ][k % 3]
                r = c.post(url + path, **kw)
                row.add(r.status_code == 422 and len(hits) == before, f"{path} {spec[:60]}: {r.status_code}")
    finally:
        httpd.shutdown()
        httpd.server_close()
    return row


def survey_writes(n: int, tmp: Path) -> Row:
    """``n`` concurrent survey submissions (plus repeats): every one stored exactly once."""
    import asyncio
    import secrets

    import httpx

    from ipack.service.testing import serve_app
    from ipack.survey.app import create_survey_app
    from ipack.survey.store import SurveyItem

    items = [SurveyItem(f"item{k}", f"Item {k}", None) for k in range(6)]
    app = create_survey_app(tmp / "survey.sqlite", items, subset=4, min_seconds=0.0, seed=1)
    row = Row("lost survey writes")
    with serve_app(app) as url:
        people = [secrets.token_hex(16) for _ in range(n)]
        with httpx.Client(base_url=url, timeout=60) as c:
            sessions = [c.post("/api/session", json={"participant": p}).json() for p in people]

        async def run() -> list[int]:
            async with httpx.AsyncClient(base_url=url, timeout=120) as c:

                async def one(k: int) -> int:
                    order = [i["id"] for i in sessions[k]["items"]]
                    body = {"session_id": sessions[k]["session_id"], "participant": people[k], "order": order}
                    return (await c.post("/api/submit", json=body)).status_code

                return await asyncio.gather(*[one(k) for k in [*range(n), *range(n // 4)]])

        codes = asyncio.run(run())
    stored = {tuple(r) for r in app.state.store.rankings()}
    for k in range(n):
        order = tuple(i["id"] for i in sessions[k]["items"])
        row.add(order in stored and codes[k] == 200, f"submission {k}: {codes[k]}")
    return row


def robustness(
    size: int = 100, seed: int = 0, limit: float = 2.0, progress: Callable[[str], None] | None = None
) -> list[Row]:
    """Run every category at ``size`` (random scenes / 4, bodies, submissions, attack requests
    / 10); the time-limit rows plan ``time_limit_sizes()`` items."""
    say = progress or (lambda s: None)
    rows: list[Row] = []
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        for name, fn in (
            ("invalid plans", lambda: [invalid_plans(max(1, size // 4), seed)]),
            ("5xx", lambda: [rest_5xx(size, seed)]),
            ("tracebacks", lambda: [tracebacks(tmp)]),
            ("leaked keys", lambda: [leaked_keys(max(4, size // 10))]),
            ("lost survey writes", lambda: [survey_writes(max(4, size), tmp)]),
            ("time limits", lambda: time_limits(list(time_limit_sizes()), limit)),
        ):
            say(name)
            rows += fn()
    return rows


def table(rows: list[Row]) -> str:
    """The campaign as a text table (tried / passed / failed per category)."""
    w = max(len(r.category) for r in rows)
    lines = [f"{'category':{w}s}  tried  passed  failed", "-" * (w + 23)]
    for r in rows:
        lines.append(f"{r.category:{w}s}  {r.tried:5d}  {r.passed:6d}  {r.failed:6d}")
        lines += [f"{'':{w}s}    {n}" for n in r.notes[:2]]
    return "\n".join(lines)


__all__ = ["Row", "check_plan", "robustness", "table"]
