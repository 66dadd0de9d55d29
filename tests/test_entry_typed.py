"""Typed data across stage boundaries: counts, the validated flag, bench reports."""

from __future__ import annotations

import pytest
from pydantic import ValidationError

import ipack
from ipack import Constraints, NoContact, NoStackOn, Plan, PreferBelow
from ipack.bench.harness import MethodSummary, TrialStatus, run_trials, summarize
from ipack.bench.instances import paper_scenes
from ipack.bench.llms import LLMBenchReport, run_llm_bench
from ipack.model.io import demo_scene
from ipack.verify import check


def test_constraint_counts_do_not_hide_soft_preferences() -> None:
    c = Constraints(
        no_stack_on=(NoStackOn(bottom="a", top="b"),),
        no_contact=(NoContact(a="a", b="c"),),
        prefer_below=(PreferBelow(lower="a", upper="b"), PreferBelow(lower="c", upper="b")),
    )
    assert (c.n_hard, c.n_soft, len(c)) == (2, 2, 4)
    assert len(c.all()) == 2  # all() is the hard constraints, as documented


def test_validated_is_set_by_check_only_and_survives_json() -> None:
    scene = demo_scene().with_settings(time_limit=5, threads=1)
    plan = ipack.plan(scene)
    assert plan.validated
    with pytest.raises(ValidationError):
        plan.validated = False
    again = Plan.model_validate_json(plan.model_dump_json())
    assert again.validated and again.placements == plan.placements
    unchecked = plan.model_copy(update={"validated": False})
    assert check(scene, unchecked).validated and not unchecked.validated


def test_bench_runners_return_typed_reports() -> None:
    trials = run_trials(paper_scenes(1, 0), ["greedy"], time_limit=5, executor="serial", progress=False)
    assert trials[0].status is TrialStatus.OK and trials[0].validated
    s = summarize(trials, ["greedy"])["greedy"]
    assert isinstance(s, MethodSummary) and s.ok == 1 and s.mean_density is not None
    rep = run_llm_bench(["knowledge"], trials=1, time_limit=5, progress=False)
    assert isinstance(rep, LLMBenchReport) and rep.config.models == ["knowledge"]
    assert rep.trials[0].status is TrialStatus.OK and rep.trials[0].constraints > 0
    assert rep.summary["knowledge"].ok == 1 and rep.summary["knowledge"].density
