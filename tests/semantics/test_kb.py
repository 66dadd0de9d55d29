from collections import Counter

import pytest

from ipack.errors import IpackError
from ipack.semantics.kb import default_kb, parse_kb


def test_at_least_200_classes_with_complete_properties():
    kb = default_kb()
    assert len(kb) >= 200
    for c in kb.classes.values():
        assert c.aliases, c.id
        assert all(d > 0 for d in c.dims), c.id
        assert 0 < c.mass[0] <= c.mass[1], c.id


def test_covers_the_required_groups():
    fam = Counter(c.family for c in default_kb().classes.values())
    for f in (
        "berries",
        "soft_fruit",
        "hard_fruit",
        "leafy",
        "bakery",
        "eggs",
        "dairy_cup",
        "dairy_block",
        "raw_meat",
        "frozen",
        "canned",
        "glass_jar",
        "glass_bottle",
        "plastic_bottle",
        "carton",
        "dry_box",
        "dry_bag",
        "snack_bag",
        "cleaning",
        "toiletry",
        "household",
        "fragile_ware",
    ):
        assert fam[f] >= 1, f


def test_semantics_of_key_classes():
    kb = default_kb()
    assert kb.get("strawberries").props.crush_kg == 0
    assert kb.get("egg_carton").props.upright and kb.get("egg_carton").props.breakable
    assert kb.get("frozen_spinach").props.temperature.value == "frozen"
    assert kb.get("bread").props.moisture_sensitive
    assert kb.get("bleach").props.contamination.value == "chemical"
    assert kb.get("chicken").props.contamination.value == "raw_meat"
    assert kb.get("soup_can").props.crush_kg > kb.get("banana").props.crush_kg


def test_parse_errors_name_the_class():
    with pytest.raises(IpackError, match="class 'x' names unknown family 'nope'"):
        parse_kb(
            {
                "families": {},
                "classes": [
                    {"id": "x", "family": "nope", "aliases": ["x"], "dims": [1, 1, 1], "mass": [1, 1]}
                ],
            }
        )
