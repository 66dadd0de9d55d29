import json

import pytest

from ipack import SceneError, load_scene


def test_malformed_json_names_file_and_line(tmp_path):
    p = tmp_path / "s.json"
    p.write_text('{\n  "items": [\n    {"id": "a",, }\n  ]\n}\n')
    with pytest.raises(SceneError, match=r"s\.json:3:\d+: malformed JSON"):
        load_scene(p)


def test_malformed_yaml_names_file_and_line(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text("items:\n  - id: a\n    dims: [0.1, 0.1\n containers: []\n")
    with pytest.raises(SceneError, match=r"s\.yaml:\d+:\d+: malformed YAML"):
        load_scene(p)


def test_validation_error_names_item_and_field(tmp_path):
    p = tmp_path / "s.json"
    p.write_text(
        json.dumps(
            {
                "items": [{"id": "eggs", "dims": [0.1, -0.2, 0.1]}],
                "containers": [{"id": "c", "dims": [1, 1, 1]}],
            }
        )
    )
    with pytest.raises(SceneError) as e:
        load_scene(p)
    assert "item 'eggs'" in str(e.value) and "field 'dims'" in str(e.value)


def test_missing_file(tmp_path):
    with pytest.raises(SceneError, match="file not found"):
        load_scene(tmp_path / "nope.yaml")


def test_yaml_and_json_load_the_same(tmp_path, demo):
    p = tmp_path / "d.json"
    p.write_text(demo.model_dump_json())
    assert load_scene(p) == demo
