"""Reading scenes and plans from JSON / YAML with errors that name the culprit."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from ipack.errors import SceneError
from ipack.model.plan import Plan
from ipack.model.scene import Scene

M = TypeVar("M", bound=BaseModel)


def read_data(path: str | Path) -> Any:
    """Parse a JSON or YAML file (by suffix; YAML also reads JSON). Errors give file and line."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SceneError(f"{p}: file not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(f"{p}: cannot read file: {e}") from None
    if p.suffix.lower() == ".json":
        try:
            return json.loads(text)
        except json.JSONDecodeError as e:
            raise SceneError(f"{p}:{e.lineno}:{e.colno}: malformed JSON: {e.msg}") from None
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"{mark.line + 1}:{mark.column + 1}" if mark is not None else "?"
        problem = getattr(e, "problem", None) or str(e)
        raise SceneError(f"{p}:{where}: malformed YAML: {problem}") from None


_LISTS = {
    "items": "item",
    "containers": "container",
    "no_stack_on": "no_stack_on constraint",
    "no_contact": "no_contact constraint",
}


def _child(node: Any, key: Any) -> Any:
    try:
        return node[key]
    except (KeyError, IndexError, TypeError):
        return None


def _describe_loc(data: Any, loc: tuple[Any, ...]) -> str:
    """Turn a pydantic error location into words naming the item / container / field."""
    parts: list[str] = []
    node = data
    i = 0
    while i < len(loc):
        key = loc[i]
        nxt = loc[i + 1] if i + 1 < len(loc) else None
        if key in _LISTS and isinstance(nxt, int):
            node = _child(_child(node, key), nxt)
            ident = node.get("id") if isinstance(node, dict) else None
            parts.append(f"{_LISTS[key]} '{ident}'" if ident else f"{_LISTS[key]} #{nxt + 1}")
            i += 2
            continue
        parts.append(f"field '{key}'" if not isinstance(key, int) else f"[{key}]")
        node = _child(node, key)
        i += 1
    return " ".join(parts)


def validation_message(err: ValidationError, data: Any, origin: str = "") -> str:
    """One line per problem, each naming the item / container / field."""
    lines = []
    for e in err.errors():
        where = _describe_loc(data, tuple(e["loc"]))
        msg = e["msg"].removeprefix("Value error, ")
        lines.append(f"{where}: {msg}" if where else msg)
    prefix = f"{origin}: " if origin else ""
    return prefix + "; ".join(lines)


def parse_model(cls: type[M], data: Any, origin: str = "") -> M:
    """Validate ``data`` into ``cls``; raise SceneError naming each bad field."""
    if not isinstance(data, dict):
        raise SceneError(f"{origin or cls.__name__}: expected a mapping at the top level")
    try:
        return cls.model_validate(data)
    except ValidationError as e:
        raise SceneError(validation_message(e, data, origin)) from None


def scene_from_data(data: Any, origin: str = "scene") -> Scene:
    """Build a Scene from parsed JSON/YAML data."""
    return parse_model(Scene, data, origin)


def load_scene(path: str | Path) -> Scene:
    """Read a scene from a JSON or YAML file."""
    return scene_from_data(read_data(path), str(path))


def load_plan(path: str | Path) -> Plan:
    """Read a plan JSON file."""
    return parse_model(Plan, read_data(path), str(path))


def demo_scene() -> Scene:
    """The embedded offline grocery example (``ipack/data/demo_scene.yaml``)."""
    from importlib import resources

    ref = resources.files("ipack.data").joinpath("demo_scene.yaml")
    with resources.as_file(ref) as path:
        return scene_from_data(read_data(path), "demo_scene.yaml")


def save_json(model: BaseModel, path: str | Path) -> None:
    """Write a model as indented JSON."""
    Path(path).write_text(model.model_dump_json(indent=2) + "\n", encoding="utf-8")
