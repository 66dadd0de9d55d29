"""Fuzz: corrupted model answers never crash the parser and never reach the solver with an
id that is not in the scene."""

from __future__ import annotations

import json
import random

from hypothesis import given, settings
from hypothesis import strategies as st

from ipack.errors import ProviderError
from ipack.semantics import apply_generator
from ipack.semantics.llm import AnswerInvalid, parse_constraints, parse_selection
from tests.semantics.test_llm import GOOD, SCENE

IDS = [it.id for it in SCENE.items]
RICH = {
    "no_stack_on": [{"bottom": a, "top": b, "reason": "r"} for a in IDS for b in IDS if a != b][:6],
    "no_contact": [{"a": "peas", "b": "bread", "reason": "cold"}],
    "unstable_stacking": [{"bottom": "milk", "top": "eggs", "reason": "round"}],
}
JUNK = [
    "",
    "null",
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    '"',
    "\\",
    "caviar",
    "eggs",
    "milk",
    "1e999",
    "NaN",
    "-1",
    "true",
    "{}",
    "[]",
    '"bottom"',
    '"top"',
    "\x00",
    "\ud800",
    "é",
    "```",
]


def _mutate(text: str, rng: random.Random) -> str:
    s = list(text)
    for _ in range(rng.randint(1, 6)):
        op = rng.randrange(5)
        pos = rng.randrange(len(s) + 1)
        if op == 0 and s:  # delete a run
            del s[pos : pos + rng.randint(1, 8)]
        elif op == 1:  # insert junk
            s[pos:pos] = list(rng.choice(JUNK))
        elif op == 2 and s:  # flip a character
            s[min(pos, len(s) - 1)] = chr(rng.randrange(32, 127))
        elif op == 3:  # truncate
            s = s[:pos]
        else:  # duplicate a slice
            a = rng.randrange(len(s) + 1)
            s[pos:pos] = s[a : a + rng.randint(1, 30)]
    return "".join(s)


def _structural(rng: random.Random) -> object:
    obj = json.loads(json.dumps(RICH))
    key = rng.choice(list(obj))
    choice = rng.randrange(6)
    if choice == 0 and obj[key]:
        row = rng.choice(obj[key])
        row[rng.choice(list(row))] = rng.choice(["caviar", "", None, 3, [], {}, IDS[0]])
    elif choice == 1:
        obj[key] = rng.choice([None, "x", 5, {}, [1, 2], [[]]])
    elif choice == 2:
        del obj[key]
    elif choice == 3:
        obj["extra"] = 1
    elif choice == 4 and obj[key]:
        obj[key].append(dict(obj[key][0]))  # repeat
    else:
        obj = rng.choice([[], "text", 1, None, [obj]])
    return obj


def _check(text: str) -> None:
    try:
        parsed = parse_constraints(text, IDS, "llm:fuzz", hardware=True, gap=0.01)
    except AnswerInvalid as e:
        assert e.errors and all(isinstance(m, str) and m for m in e.errors)
        return
    ids = set(IDS)
    pairs = set()
    for c in parsed.constraints.no_stack_on:
        assert c.bottom in ids and c.top in ids and c.bottom != c.top
        assert ("s", c.bottom, c.top) not in pairs
        pairs.add(("s", c.bottom, c.top))
    for c in parsed.constraints.no_contact:
        assert c.a in ids and c.b in ids and c.a != c.b
        assert ("c", frozenset((c.a, c.b))) not in pairs
        pairs.add(("c", frozenset((c.a, c.b))))


def test_1500_corrupted_answers_through_the_parser():
    rng = random.Random(7)
    base = json.dumps(RICH)
    outcomes = {"valid": 0, "invalid": 0}
    for k in range(1500):
        text = _mutate(base, rng) if k % 2 else json.dumps(_structural(rng))
        if k % 7 == 0:
            text = f"```json\n{text}\n```"
        try:
            parse_constraints(text, IDS, "llm:fuzz", hardware=True, gap=0.01)
            outcomes["valid"] += 1
        except AnswerInvalid:
            outcomes["invalid"] += 1
        _check(text)
    # both branches are exercised: some corruptions stay valid, most are rejected
    assert outcomes["valid"] > 20 and outcomes["invalid"] > 700


json_values = st.recursive(
    st.none()
    | st.booleans()
    | st.floats(allow_nan=True)
    | st.integers()
    | st.text(max_size=8)
    | st.sampled_from(IDS),
    lambda inner: (
        st.lists(inner, max_size=4)
        | st.dictionaries(
            st.sampled_from(
                [
                    "no_stack_on",
                    "no_contact",
                    "unstable_stacking",
                    "bottom",
                    "top",
                    "a",
                    "b",
                    "reason",
                    "items",
                    "number",
                ]
            )
            | st.text(max_size=5),
            inner,
            max_size=5,
        )
    ),
    max_leaves=25,
)


@settings(max_examples=300, deadline=None)
@given(json_values)
def test_arbitrary_json_values(v):
    _check(json.dumps(v))
    try:
        parse_selection(json.dumps(v), [1, 2, 3])
    except AnswerInvalid:
        pass


def test_corrupted_answers_over_http_only_raise_provider_errors(llm_server):
    rng = random.Random(11)
    spec = f"llm:openai-compatible/fuzz?base_url={llm_server.url}/v1&reasks=0&cache=0"
    base = json.dumps(GOOD)
    for _ in range(40):
        llm_server.push({"text": _mutate(base, rng)})
        try:
            scene, _ = apply_generator(SCENE, spec)
        except ProviderError:
            continue
        for c in scene.constraints.all():
            ids = (c.bottom, c.top) if c.kind == "no_stack_on" else (c.a, c.b)
            assert set(ids) <= set(IDS)
