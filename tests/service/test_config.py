"""The operator's service config file."""

from __future__ import annotations

import pytest

from ipack.errors import SceneError
from ipack.service import load_service_config


def test_config_file(tmp_path, monkeypatch):
    monkeypatch.setenv("IPACK_TEST_SERVICE_KEY", "k3y")
    p = tmp_path / "service.yaml"
    p.write_text(
        "generators:\n  knowledge: knowledge\n  gpt: 'llm:openai/gpt-5?timeout=30'\n"
        "max_items: 40\nmax_time_limit: 10\napi_key_env: IPACK_TEST_SERVICE_KEY\n"
    )
    cfg = load_service_config(p)
    assert cfg.generators == {"knowledge": "knowledge", "gpt": "llm:openai/gpt-5?timeout=30"}
    assert cfg.max_items == 40 and cfg.max_time_limit == 10.0 and cfg.api_key == "k3y"
    p.write_text("generators: [none, 'k=knowledge']\n")
    assert load_service_config(p).generators == {"none": "none", "k": "knowledge"}


@pytest.mark.parametrize(
    "text, match",
    [
        ("max_items: true\n", "max_items: expected an integer"),
        ("max_items: 1000000000000\n", "max_items: must be > 0 and < 2"),
        ("max_time_limit: .nan\n", "max_time_limit: nan is not a finite number"),
        ("generators: 3\n", "generators: expected a mapping"),
        ("oops: 1\n", "unknown keys \\['oops'\\]"),
        ("api_key_env: IPACK_SURELY_UNSET_VAR\n", "is not set"),
        ("- 1\n", "expected a mapping at the top level"),
    ],
)
def test_config_errors_are_one_line(tmp_path, text, match):
    p = tmp_path / "service.yaml"
    p.write_text(text)
    with pytest.raises(SceneError, match=match) as e:
        load_service_config(p)
    assert "\n" not in str(e.value)
