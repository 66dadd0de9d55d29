"""LLM providers through the real openai / anthropic SDKs against a local HTTP stand-in."""

from __future__ import annotations

import io
import json
import sqlite3

import pytest

from ipack import Container, Item, Scene
from ipack.errors import ProviderError
from ipack.semantics import apply_generator, get_generator
from ipack.semantics.llm import LLMGenerator, parse_spec, select_items

ITEMS = [
    Item(id="eggs", name="eggs", dims=(0.3, 0.1, 0.07), mass=0.4),
    Item(id="milk", name="milk 1l", dims=(0.07, 0.07, 0.2), mass=1.05),
    Item(id="bread", name="bread", dims=(0.25, 0.12, 0.1), mass=0.5),
    Item(id="peas", name="frozen peas", dims=(0.15, 0.1, 0.05), mass=0.45),
]
SCENE = Scene(items=ITEMS, containers=[Container(id="box", dims=(0.5, 0.4, 0.3))])
GOOD = {
    "no_stack_on": [{"bottom": "eggs", "top": "milk", "reason": "heavy on fragile"}],
    "no_contact": [{"a": "peas", "b": "bread", "reason": "condensation"}],
    "unstable_stacking": [],
}


def oai(server, **opts: object) -> str:
    q = "&".join(f"{k}={v}" for k, v in opts.items())
    return f"llm:openai-compatible/toy?base_url={server.url}/v1" + (f"&{q}" if q else "")


def anth(server, monkeypatch, **opts: object) -> str:
    monkeypatch.setenv("ANTHROPIC_API_KEY", "sk-ant-test-secret")
    q = "&".join(f"{k}={v}" for k, v in opts.items())
    return f"llm:anthropic/claude-test?base_url={server.url}" + (f"&{q}" if q else "")


def _pairs(d):
    return (
        {(c.bottom, c.top) for c in d.constraints.no_stack_on},
        {frozenset((c.a, c.b)) for c in d.constraints.no_contact},
    )


@pytest.mark.parametrize("proto", ["openai", "anthropic"])
def test_correct_constraints_parsed(llm_server, monkeypatch, proto):
    spec = oai(llm_server) if proto == "openai" else anth(llm_server, monkeypatch)
    llm_server.push({"json": GOOD})
    scene, d = apply_generator(SCENE, spec)
    assert _pairs(d) == ({("eggs", "milk")}, {frozenset(("peas", "bread"))})
    assert all(c.source.startswith("llm:") for c in d.constraints.all())
    assert scene.constraints.n_hard == 2
    req = llm_server.requests[-1]
    assert req["path"] == ("/v1/chat/completions" if proto == "openai" else "/v1/messages")
    body = req["body"]
    if proto == "openai":  # native structured output: strict JSON schema
        assert body["response_format"]["type"] == "json_schema"
        assert body["response_format"]["json_schema"]["strict"] is True
    else:  # a forced tool call whose input schema is the answer schema
        assert body["tool_choice"] == {"type": "tool", "name": "ConstraintAnswer"}
        h = req["headers"]  # the SDK sends the key as x-api-key or as a bearer token
        assert "sk-ant-test-secret" in h.get("x-api-key", "") + h.get("authorization", "")
    prompt = json.dumps(body)
    assert all(f'\\"id\\": \\"{it.id}\\"' in prompt for it in ITEMS)
    assert d.stats["input_tokens"] > 0 and d.stats["requests"] == 1


@pytest.mark.parametrize(
    "bad, needle",
    [
        ({"text": "Sure! Here are the constraints: {no_stack_on: ..."}, "not valid JSON"),
        (
            {"json": {**GOOD, "no_stack_on": [{"bottom": "eggs", "top": "caviar", "reason": "x"}]}},
            "unknown item id 'caviar'",
        ),
        ({"json": {**GOOD, "no_contact": [{"a": "milk", "b": "milk", "reason": "x"}]}}, "with itself"),
        ({"json": {**GOOD, "no_contact": "none"}}, "Input should be a valid list"),  # left out: []
        ({"text": json.dumps(GOOD)[:40], "finish": "length"}, "finish_reason=length"),
    ],
)
@pytest.mark.parametrize("proto", ["openai", "anthropic"])
def test_invalid_answer_is_reasked_with_the_error(llm_server, monkeypatch, proto, bad, needle):
    spec = oai(llm_server) if proto == "openai" else anth(llm_server, monkeypatch)
    llm_server.push(bad, {"json": GOOD})
    _, d = apply_generator(SCENE, spec)
    assert _pairs(d)[0] == {("eggs", "milk")}
    assert d.stats["reasks"] == 1 and len(llm_server.requests) == 2
    second = json.dumps(llm_server.requests[1]["body"])
    assert needle.replace("'", "\\'") in second or needle in second  # error fed back
    if bad.get("finish") == "length":  # the re-ask allows a longer answer
        key = "max_completion_tokens" if proto == "openai" else "max_tokens"
        assert llm_server.requests[1]["body"][key] == 2 * llm_server.requests[0]["body"][key]


def test_reasks_are_bounded_then_clear_failure(llm_server):
    llm_server.push(*[{"text": "not json"}] * 5)
    with pytest.raises(ProviderError, match=r"no valid answer after 3 attempt\(s\).*not valid"):
        apply_generator(SCENE, oai(llm_server, reasks=2))
    assert len(llm_server.requests) == 3


def test_fallback_chain_uses_knowledge_when_the_model_fails(llm_server, caplog):
    llm_server.push(*[{"text": "garbage"}] * 3)
    _, d = apply_generator(SCENE, oai(llm_server, reasks=1) + ",knowledge")
    assert d.source == "knowledge" and len(d.constraints) > 0
    assert "trying the next" in caplog.text


@pytest.mark.parametrize("proto", ["openai", "anthropic"])
def test_refusal_is_not_reasked(llm_server, monkeypatch, proto):
    spec = oai(llm_server) if proto == "openai" else anth(llm_server, monkeypatch)
    llm_server.push({"refusal": "I cannot help with that."})
    with pytest.raises(ProviderError, match="refused.*cannot help"):
        apply_generator(SCENE, spec)
    assert len(llm_server.requests) == 1


@pytest.mark.parametrize("proto", ["openai", "anthropic"])
@pytest.mark.parametrize("status", [429, 500, 503])
def test_retry_on_rate_limit_and_server_errors(llm_server, monkeypatch, proto, status):
    spec = oai(llm_server) if proto == "openai" else anth(llm_server, monkeypatch)
    llm_server.push({"status": status, "headers": {"retry-after": "0.05"}}, {"json": GOOD})
    _, d = apply_generator(SCENE, spec)
    assert d.stats["requests"] == 2 and _pairs(d)[0] == {("eggs", "milk")}


def test_retries_are_bounded(llm_server):
    llm_server.push(*[{"status": 503, "headers": {"retry-after": "0"}}] * 10)
    with pytest.raises(ProviderError, match=r"gave up after 3 attempt\(s\): HTTP 503"):
        apply_generator(SCENE, oai(llm_server, retries=2))
    assert len(llm_server.requests) == 3


def test_timeout_is_retried_then_succeeds(llm_server):
    llm_server.push({"sleep": 1.5, "json": GOOD}, {"json": GOOD})
    _, d = apply_generator(SCENE, oai(llm_server, timeout=0.4))
    assert d.stats["requests"] == 2


def test_total_deadline_bounds_everything(llm_server):
    import time

    llm_server.push(*[{"sleep": 1.0, "json": GOOD}] * 10)
    t0 = time.monotonic()
    with pytest.raises(ProviderError, match="deadline|gave up"):
        apply_generator(SCENE, oai(llm_server, timeout=0.3, deadline=1.0, retries=10))
    assert time.monotonic() - t0 < 3.0


@pytest.mark.parametrize(
    "status, needle", [(401, "check OPENAI_API_KEY"), (404, "is 'toy' served"), (400, "HTTP 400")]
)
def test_client_errors_fail_at_once(llm_server, status, needle):
    llm_server.push({"status": status})
    with pytest.raises(ProviderError, match=needle):
        apply_generator(SCENE, oai(llm_server))
    assert len(llm_server.requests) == 1


def test_missing_key_names_the_variable_and_the_offline_generator():
    with pytest.raises(ProviderError, match="OPENAI_API_KEY.*knowledge"):
        apply_generator(SCENE, "llm:openai/gpt-5")
    with pytest.raises(ProviderError, match="ANTHROPIC_API_KEY"):
        apply_generator(SCENE, "llm:anthropic/claude-sonnet-4-5")


def test_connection_refused_is_a_clear_error():
    with pytest.raises(ProviderError, match="cannot connect"):
        apply_generator(SCENE, "llm:openai-compatible/x?base_url=http://127.0.0.1:9/v1&retries=1&timeout=1")


def test_cache_prevents_a_second_request_and_keeps_no_secret(llm_server, monkeypatch, tmp_path):
    monkeypatch.setenv("IPACK_CACHE_DIR", str(tmp_path))
    spec = anth(llm_server, monkeypatch)
    llm_server.push({"json": GOOD})
    _, d1 = apply_generator(SCENE, spec)
    _, d2 = apply_generator(SCENE, spec)
    assert len(llm_server.requests) == 1 and d2.stats["cached"] is True
    assert d1.constraints == d2.constraints
    db = sqlite3.connect(tmp_path / "llm.sqlite")
    dump = "\n".join(db.iterdump())
    assert "sk-ant-test-secret" not in dump and "eggs" in dump
    # different items -> different key -> a new request
    other = SCENE.model_copy(update={"items": SCENE.items[:3]})
    apply_generator(other, spec)
    assert len(llm_server.requests) == 2


def test_no_cache_and_ttl(llm_server, monkeypatch):
    apply_generator(SCENE, oai(llm_server, cache=0))
    apply_generator(SCENE, oai(llm_server, cache=0))
    assert len(llm_server.requests) == 2
    monkeypatch.setenv("IPACK_LLM_CACHE", "0")
    apply_generator(SCENE, oai(llm_server))
    apply_generator(SCENE, oai(llm_server))
    assert len(llm_server.requests) == 4
    monkeypatch.delenv("IPACK_LLM_CACHE")
    apply_generator(SCENE, oai(llm_server, ttl=0.000001))
    apply_generator(SCENE, oai(llm_server, ttl=0.000001))  # expired at once -> asks again
    assert len(llm_server.requests) == 6


def test_duplicates_kept_once_with_a_warning(llm_server):
    dup = {**GOOD, "no_stack_on": GOOD["no_stack_on"] * 2}
    llm_server.push({"json": dup})
    _, d = apply_generator(SCENE, oai(llm_server))
    assert len(d.constraints.no_stack_on) == 1
    assert any("repeats" in w for w in d.warnings)


def test_unstable_stacking_only_in_hardware_mode(llm_server):
    ans = {**GOOD, "unstable_stacking": [{"bottom": "milk", "top": "eggs", "reason": "round"}]}
    llm_server.push({"json": ans}, {"json": ans})
    _, soft = apply_generator(SCENE, oai(llm_server))
    assert ("milk", "eggs") not in _pairs(soft)[0]
    assert any("not in hardware mode" in w for w in soft.warnings)
    _, hard = apply_generator(SCENE.with_settings(padding=0.005), oai(llm_server))
    assert ("milk", "eggs") in _pairs(hard)[0]
    assert "robot packs" in json.dumps(llm_server.requests[-1]["body"])


def test_vote_majority_and_union_record_agreement(llm_server):
    a = {
        **GOOD,
        "no_stack_on": [
            {"bottom": "eggs", "top": "milk", "reason": "r"},
            {"bottom": "bread", "top": "milk", "reason": "r"},
        ],
    }
    b = {**GOOD, "no_stack_on": [{"bottom": "eggs", "top": "milk", "reason": "r"}]}
    u1, u2 = oai(llm_server), f"llm:openai-compatible/other?base_url={llm_server.url}/v1"
    llm_server.push({"json": a}, {"json": b})
    gen = get_generator(f"vote:{u1},{u2},none")
    d = gen.generate(SCENE)
    stacks = {(c.bottom, c.top): c for c in d.constraints.no_stack_on}
    assert set(stacks) == {("eggs", "milk")}  # 2 of 3 agree; bread/milk had 1 of 3
    assert stacks[("eggs", "milk")].source.startswith("vote 2/3: llm:openai-compatible/toy+")
    gen_u = get_generator(f"vote-union:{u1},{u2}")
    d_u = gen_u.generate(SCENE)  # answers now come from the cache
    assert {(c.bottom, c.top) for c in d_u.constraints.no_stack_on} == {("eggs", "milk"), ("bread", "milk")}


def test_vote_member_failure_abstains(llm_server):
    llm_server.push({"status": 400})
    d = get_generator(f"vote:{oai(llm_server)},knowledge,knowledge").generate(SCENE)
    assert d.stats["answered"] == 2 and any("abstains" in w for w in d.warnings)


def test_spec_parsing_and_errors():
    s = parse_spec("llm:gemini/gemini-3-flash?timeout=5&reasks=1")
    assert (s.provider, s.model, s.timeout, s.reasks) == ("gemini", "gemini-3-flash", 5, 1)
    assert "generativelanguage" in (s.base_url or "")
    assert parse_spec("ollama/qwen3").base_url == "http://localhost:11434/v1"
    for bad, msg in [
        ("llm:gpt5", "provider/model"),
        ("llm:foo/bar", "unknown provider"),
        ("llm:openai/x?colour=red", "unknown option 'colour'"),
        ("llm:openai/x?timeout=abc", "must be a number"),
        ("llm:openai-compatible/x", "needs \\?base_url"),
    ]:
        with pytest.raises(ProviderError, match=msg):
            parse_spec(bad)


def test_plan_json_never_contains_the_key(llm_server, monkeypatch):
    from ipack import plan

    spec = anth(llm_server, monkeypatch)
    p = plan(SCENE, spec)  # the plan records its derivation: generator name, never the key
    assert p.derivation is not None and p.derivation.generator.startswith("llm:anthropic/")
    assert "sk-ant-test-secret" not in p.model_dump_json()


def _annotated_png(n: int) -> bytes:
    from PIL import Image, ImageDraw

    img = Image.new("RGB", (320, 240), "white")
    dr = ImageDraw.Draw(img)
    for k in range(n):
        x, y = 20 + 70 * k, 60 + 30 * (k % 2)
        dr.rectangle([x, y, x + 50, y + 50], outline="red", width=2)
        dr.text((x + 20, y + 20), str(k + 1), fill="black")
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


@pytest.mark.parametrize("proto", ["openai", "anthropic"])
def test_vlm_selection_path(llm_server, monkeypatch, proto):
    from PIL import Image

    png = _annotated_png(4)
    spec = oai(llm_server) if proto == "openai" else anth(llm_server, monkeypatch)
    ans = {
        "items": [
            {"number": 1, "name": "milk", "dims": [0.07, 0.07, 0.2], "mass": 1.0, "confidence": 0.9},
            {"number": 3, "name": "eggs", "dims": [0.3, 0.1, 0.07], "mass": 0.4, "confidence": 0.8},
        ]
    }
    bad = {"items": [{"number": 7, "name": "robot", "dims": [0.1, 0.1, 0.1], "mass": 1.0, "confidence": 0.5}]}
    llm_server.push({"json": bad}, {"json": ans})
    items, stats = select_items(png, [1, 2, 3, 4], spec)
    assert [(i.number, i.name) for i in items] == [(1, "milk"), (3, "eggs")]
    assert stats["reasks"] == 1
    first = llm_server.requests[0]["body"]
    import base64

    if proto == "openai":
        url = first["messages"][1]["content"][1]["image_url"]["url"]
        raw = base64.b64decode(url.split(",", 1)[1])
    else:
        raw = base64.b64decode(first["messages"][0]["content"][0]["source"]["data"])
    assert raw == png and Image.open(io.BytesIO(raw)).size == (320, 240)
    assert "7 is not a label" in json.dumps(llm_server.requests[1]["body"])
    select_items(png, [1, 2, 3, 4], spec)  # cached by image hash
    assert len(llm_server.requests) == 2


def test_generator_name_and_lazy_provider():
    g = LLMGenerator("llm:openai/gpt-5")
    assert g.name == "llm:openai/gpt-5"  # no key needed until it is used


def test_bench_llms_end_to_end_table_ii(llm_server, tmp_path):
    from tests.conftest import run_cli

    model = f"openai-compatible/toy?base_url={llm_server.url}/v1"
    r = run_cli(
        "bench",
        "llms",
        "--models",
        f"knowledge,{model}",
        "--trials",
        "1",
        "--time-limit",
        "5",
        "--out",
        str(tmp_path),
    )
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stdout.splitlines() if ln.startswith("|")]
    assert lines[0].startswith("| | Density | aC (↓) | N_o | Time [s] | API latency [s]")
    rows = {ln.split("|")[1].strip(): ln.split("|")[2:] for ln in lines[2:]}
    assert set(rows) == {"knowledge", "llm:openai-compatible/toy"}
    for cells in rows.values():
        assert float(cells[0]) > 0.2  # a real density came out for both rows
        assert cells[7].strip() == "0"  # no failures
    report = json.loads((tmp_path / "trials.json").read_text())
    llm_rows = [t for t in report["trials"] if t["model"].startswith("llm:")]
    assert len(llm_rows) == 1 and all(t["input_tokens"] > 0 for t in llm_rows)
    assert len(llm_server.requests) == 1  # one request per scene; the solver never calls it
