"""Schema bounds (issue 17.4/8): every number a backend cannot take is one clear line."""

from __future__ import annotations

import json

import pytest

from ipack.errors import ItemFitError, SceneError
from ipack.model.io import load_scene, scene_from_data
from ipack.solve.problem import build_problem


def _data(**settings: object) -> dict:
    return {
        "items": [{"id": "a", "dims": [0.1, 0.1, 0.1], "mass": 1.0}],
        "containers": [{"id": "c", "dims": [0.3, 0.3, 0.3]}],
        "settings": settings,
    }


@pytest.mark.parametrize(
    "field, value, words",
    [
        ("seed", 2**31, "less than 2147483648"),
        ("seed", -1, "greater than or equal to 0"),
        ("threads", 2**31, "less than or equal to 1024"),
        ("threads", 1e9, "valid integer"),
        ("threads", True, "valid integer"),
        ("threads", "2", "valid integer"),
        ("support_margin", 1e300, "less than or equal to 1000"),
        ("padding", "0.1", "valid number"),
        ("padding", True, "valid number"),
        ("time_limit", 0, "greater than 0"),
        ("time_limit", -1, "greater than 0"),
        ("time_limit", float("nan"), "finite"),
        ("time_limit", float("inf"), "finite"),
        ("time_limit", 1e7, "less than or equal to 1000000"),
        ("grid", 1e-9, "greater than or equal to 0.00001"),
    ],
)
def test_settings_out_of_range_is_one_line(field, value, words):
    with pytest.raises(SceneError) as e:
        scene_from_data(_data(**{field: value}))
    msg = str(e.value)
    assert "\n" not in msg and field in msg and words in msg, msg


@pytest.mark.parametrize(
    "where, value, words",
    [
        (("items", 0, "dims", 0), "0.1", "valid number"),
        (("items", 0, "dims", 1), True, "valid number"),
        (("items", 0, "dims", 2), 1e4, "less than or equal to 1000"),
        (("items", 0, "mass"), 1e9, "less than or equal to 1000000"),
        (("items", 0, "allowed_orientations"), [True], "valid integer"),
        (("containers", 0, "cost"), 1e300, "less than or equal to 1000000000000"),
        (("containers", 0, "max_mass"), "5", "valid number"),
    ],
)
def test_item_and_container_numbers_are_strict_and_bounded(where, value, words):
    data = _data()
    node = data
    for k in where[:-1]:
        node = node[k]
    node[where[-1]] = value
    with pytest.raises(SceneError) as e:
        scene_from_data(data)
    assert words in str(e.value) and "\n" not in str(e.value), str(e.value)


def test_largest_accepted_values_reach_the_solver():
    from ipack.solve import plan

    sc = scene_from_data(_data(seed=2**31 - 1, threads=1, time_limit=5))
    p = plan(sc)
    assert p.validated and p.status.has_solution


def test_bom_json_file_is_read(tmp_path):
    p = tmp_path / "s.json"
    p.write_bytes(b"\xef\xbb\xbf" + json.dumps(_data()).encode())
    assert load_scene(p).items[0].id == "a"


@pytest.mark.parametrize("suffix", [".json", ".yaml"])
def test_deep_nesting_is_one_line(tmp_path, suffix):
    p = tmp_path / f"deep{suffix}"
    p.write_text("[" * 50_000 + "]" * 50_000)
    with pytest.raises(SceneError, match="nested deeper than 64 levels") as e:
        load_scene(p)
    assert "\n" not in str(e.value)


def test_non_finite_in_a_file_names_the_place(tmp_path):
    p = tmp_path / "s.json"
    p.write_text(json.dumps(_data()).replace("0.3, 0.3, 0.3", "0.3, NaN, 0.3"))
    with pytest.raises(SceneError, match=r"containers\[0\]\.dims\[1\]: nan is not a finite number"):
        load_scene(p)


def test_long_names_are_truncated_in_messages():
    data = _data()
    data["items"] *= 2
    data["items"][1] = dict(data["items"][1])
    long_id = "x" * 1_000_000
    data["items"][0] = dict(data["items"][0], id=long_id)
    data["items"][1]["id"] = long_id
    with pytest.raises(SceneError) as e:
        scene_from_data(data)
    assert "duplicate" in str(e.value) and len(str(e.value)) < 400


def test_item_fit_error_names_the_mass_limit():
    data = _data()
    data["items"][0]["dims"] = [0.5, 0.5, 0.5]
    data["containers"] = [
        {"id": "small", "dims": [0.3, 0.3, 0.3]},
        {"id": "big", "dims": [1, 1, 1], "max_mass": 2.0},
        {"id": "bigger", "dims": [2, 2, 2], "max_mass": 100.0},
    ]
    data["items"].append({"id": "b", "dims": [0.1, 0.1, 0.1], "mass": 1.5})
    assert [b.id for b in build_problem(scene_from_data(data)).boxes] == ["small", "bigger"]
    data["containers"].pop()
    with pytest.raises(
        ItemFitError, match=r"fits only containers that max_mass excludes: 'big' \(max_mass 2.0 kg\)"
    ):
        build_problem(scene_from_data(data))
