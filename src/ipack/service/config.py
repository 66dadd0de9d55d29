"""The operator's service configuration file (YAML or JSON).

Example::

    generators:                      # the only generators clients can ask for, by name
      none: none
      knowledge: knowledge
      gpt: "llm:openai/gpt-5?timeout=30"
      local: "llm:openai-compatible/qwen3?base_url=http://127.0.0.1:8000/v1"
    max_items: 60
    max_time_limit: 30
    api_key_env: IPACK_SERVICE_KEY   # clients must send this variable's value as X-API-Key

``generators`` may also be a list of ``NAME=SPEC`` / ``SPEC`` entries.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Any

from ipack.errors import SceneError
from ipack.service.app import ServiceConfig
from ipack.service.generators import parse_generator_entries

_NUMBERS = {
    "max_body_bytes": int,
    "max_items": int,
    "max_containers": int,
    "max_time_limit": float,
    "request_deadline": float,
    "max_minbox_calls": int,
    "workers": int,
    "queue": int,
}


def _generators(path: Path, value: Any) -> dict[str, str]:
    if isinstance(value, dict):
        bad = [k for k, v in value.items() if not isinstance(k, str) or not isinstance(v, str)]
        if bad:
            raise SceneError(f"{path}: generators: names and specs must be strings (bad: {bad[:3]})")
        return {k.strip(): v.strip() for k, v in value.items()}
    if isinstance(value, list) and all(isinstance(v, str) for v in value):
        return parse_generator_entries(value)
    raise SceneError(f"{path}: generators: expected a mapping NAME: SPEC or a list of NAME=SPEC")


def config_from_data(data: Any, path: Path, base: ServiceConfig | None = None) -> ServiceConfig:
    """A ServiceConfig from parsed YAML/JSON, on top of ``base`` (defaults if None)."""
    if not isinstance(data, dict):
        raise SceneError(f"{path}: expected a mapping at the top level")
    known = {*_NUMBERS, "generators", "api_key_env"}
    unknown = sorted(str(k) for k in data if k not in known)
    if unknown:
        raise SceneError(f"{path}: unknown keys {unknown}; known: {sorted(known)}")
    changes: dict[str, Any] = {}
    for key, typ in _NUMBERS.items():
        if key in data:
            v = data[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or (typ is int and v != int(v)):
                raise SceneError(f"{path}: {key}: expected {'an integer' if typ is int else 'a number'}")
            if not (0 < float(v) < 2**31) and not (key == "queue" and v == 0):
                raise SceneError(f"{path}: {key}: must be > 0 and < 2^31, got {v}")
            changes[key] = typ(v)
    if "generators" in data:
        changes["generators"] = _generators(path, data["generators"])
    if "api_key_env" in data:
        name = str(data["api_key_env"])
        secret = os.environ.get(name)
        if not secret:
            raise SceneError(f"{path}: api_key_env: the environment variable {name} is not set")
        changes["api_key"] = secret
    return dataclasses.replace(base or ServiceConfig(), **changes)


def load_service_config(path: str | Path, base: ServiceConfig | None = None) -> ServiceConfig:
    """Read an operator config file (see the module docstring)."""
    from ipack.model.io import read_data

    p = Path(path)
    return config_from_data(read_data(p), p, base)
