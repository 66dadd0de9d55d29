"""An LLM answer that leaves out an empty list is read as empty, with a warning (issue 17.8)."""

from __future__ import annotations

import json

import pytest

from ipack.semantics.llm.answers import AnswerInvalid, parse_constraints

IDS = ["eggs", "milk"]


def test_missing_list_is_an_empty_list_with_a_warning():
    text = json.dumps({"no_stack_on": [{"bottom": "eggs", "top": "milk", "reason": "heavy"}]})
    p = parse_constraints(text, IDS, "llm:x/y", hardware=False, gap=0.01)
    assert [(c.bottom, c.top) for c in p.constraints.no_stack_on] == [("eggs", "milk")]
    assert p.constraints.no_contact == ()
    assert sorted(w.split("'")[1] for w in p.warnings if "leaves out" in w) == [
        "no_contact",
        "unstable_stacking",
    ]


def test_wrong_types_are_still_rejected():
    with pytest.raises(AnswerInvalid, match="no_contact"):
        parse_constraints(json.dumps({"no_contact": {}}), IDS, "s", hardware=False, gap=0.01)
    with pytest.raises(AnswerInvalid):
        parse_constraints(json.dumps([1, 2]), IDS, "s", hardware=False, gap=0.01)
