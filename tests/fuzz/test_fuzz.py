"""Bounded fuzz suite (issue 17): random scenes planned and every plan re-checked by two
independent numpy checkers; extreme values in scene data and request bodies never give a
traceback or a 5xx. Example counts are fixed, so the suite's work is bounded."""

from __future__ import annotations

import json

import httpx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ipack.bench.robustness import check_plan
from ipack.errors import IpackError
from ipack.model import Container, Item, Scene
from ipack.model.io import demo_scene, scene_from_data
from ipack.solve import plan
from ipack.solve.problem import build_problem
from tests.conftest import independent_check

FUZZ = settings(deadline=None, database=None, derandomize=True, suppress_health_check=list(HealthCheck))

length = st.floats(0.01, 0.4, allow_nan=False)


@st.composite
def scenes(draw: st.DrawFn, most: int = 6) -> Scene:
    n = draw(st.integers(1, most))
    items = [
        Item(id=f"i{k}", dims=(draw(length), draw(length), draw(length)), mass=draw(st.floats(0.05, 5)))
        for k in range(n)
    ]
    conts = [
        Container(id=f"c{k}", dims=tuple(draw(st.floats(0.05, 0.8)) for _ in range(3)))  # type: ignore[arg-type]
        for k in range(draw(st.integers(1, 3)))
    ]
    sc = Scene(items=tuple(items), containers=tuple(conts))
    return sc.with_settings(
        padding=draw(st.sampled_from([0.0, 0.003])),
        orientation=draw(st.sampled_from(["any", "stable"])),
        support=draw(st.booleans()),
        time_limit=0.5,
        threads=1,
    )


def _checked(sc: Scene, solver: str) -> None:
    try:
        p = plan(sc, solver, explain=False)
    except IpackError as e:  # a clear refusal, e.g. an item that fits no container
        assert "\n" not in str(e)
        return
    if p.status.has_solution:
        assert p.validated
        assert independent_check(sc, p) == []
        assert check_plan(sc, p) == []


@settings(FUZZ, max_examples=40)
@given(sc=scenes())
def test_greedy_plans_pass_the_independent_checks(sc):
    _checked(sc, "greedy")


@settings(FUZZ, max_examples=8)
@given(sc=scenes(most=4))
def test_cpsat_plans_pass_the_independent_checks(sc):
    _checked(sc, "cpsat")


odd = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(2**70), 2**70),
    st.booleans(),
    st.none(),
    st.text(max_size=5),
    st.just("0.1"),
    st.lists(st.floats(), max_size=4),
)
FIELDS = [
    ("settings", "padding"),
    ("settings", "support_margin"),
    ("settings", "time_limit"),
    ("settings", "seed"),
    ("settings", "threads"),
    ("settings", "grid"),
    ("items", 0, "dims", 1),
    ("items", 1, "mass"),
    ("items", 2, "allowed_orientations"),
    ("containers", 0, "dims", 2),
    ("containers", 0, "max_mass"),
    ("containers", 0, "cost"),
]


def _with(data: dict, where: tuple, value: object) -> dict:
    out = json.loads(json.dumps(data))
    node = out
    for k in where[:-1]:
        node = node[k]
    node[where[-1]] = value
    return out


BASE = json.loads(demo_scene().model_dump_json())


@settings(FUZZ, max_examples=150)
@given(where=st.sampled_from(FIELDS), value=odd)
def test_extreme_values_are_one_line_or_a_valid_scene(where, value):
    try:
        sc = scene_from_data(_with(BASE, where, value))
    except IpackError as e:
        assert "\n" not in str(e) and len(str(e)) < 1_000
        return
    try:
        build_problem(sc)
    except IpackError as e:
        assert "\n" not in str(e)


@pytest.fixture(scope="module")
def service():
    from ipack.service import ServiceConfig
    from ipack.service.testing import running_server

    with (
        running_server(ServiceConfig(max_time_limit=0.3, workers=2)) as url,
        httpx.Client(base_url=url, timeout=60) as c,
    ):
        yield c


LITERALS = st.sampled_from(["NaN", "Infinity", "-Infinity", "1e999", "-1e999", "1" * 35, "9" * 5000])
NUMBERS = st.one_of(
    LITERALS, st.floats(-1e308, 1e308).map(repr), st.integers(-(2**80), 2**80).map(str), st.just("true")
)


@settings(FUZZ, max_examples=60)
@given(where=st.sampled_from(FIELDS), literal=NUMBERS, path=st.sampled_from(["/v1/plan", "/v1/minbox"]))
def test_request_bodies_with_odd_numbers_never_5xx(service, where, literal, path):
    text = json.dumps(_with(BASE, where, "__X__")).replace('"__X__"', literal)
    if path == "/v1/minbox":
        text = '{"scene": ' + text + ', "shape": "cube", "tol": 0.05}'
    r = service.post(path, content=text, headers={"content-type": "application/json"})
    assert r.status_code < 500, (r.status_code, r.text[:300])
    if r.status_code >= 400:
        assert r.headers["content-type"] == "application/json"
