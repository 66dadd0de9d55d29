"""Reading scenes and plans from JSON / YAML with errors that name the culprit."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, TypeVar

import yaml
from pydantic import BaseModel, ValidationError

from ipack.errors import SceneError, short
from ipack.model.plan import Plan
from ipack.model.scene import Scene

M = TypeVar("M", bound=BaseModel)


#: Deepest nesting accepted in a scene or plan file or request body (a scene needs about 6).
MAX_DEPTH = 64
_TOO_DEEP = f"nested deeper than {MAX_DEPTH} levels (a scene needs about 6)"


def read_data(path: str | Path) -> Any:
    """Parse a JSON or YAML file (by suffix; YAML also reads JSON). Errors give file and line.

    A UTF-8 byte-order mark is skipped. Non-finite numbers (NaN, Infinity, 1e999), integers
    of more than 30 digits and nesting deeper than ``MAX_DEPTH`` are one clear error."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise SceneError(f"{p}: file not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(f"{p}: cannot read file: {e}") from None
    if p.suffix.lower() == ".json":
        data = parse_json_text(text, str(p))
    else:
        try:
            data = yaml.safe_load(text)
        except RecursionError:
            raise SceneError(f"{p}: malformed YAML: {_TOO_DEEP}") from None
        except ValueError as e:  # e.g. an integer of more than 4300 digits
            raise SceneError(f"{p}: malformed YAML: {short(e, 200)}") from None
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            where = f"{mark.line + 1}:{mark.column + 1}" if mark is not None else "?"
            problem = getattr(e, "problem", None) or str(e)
            raise SceneError(f"{p}:{where}: malformed YAML: {short(problem, 200)}") from None
    check_numbers(data, str(p))
    return data


class _Huge(int):
    """Stand-in for an integer literal too long to be a quantity (kept out of int())."""


def _parse_int(text: str) -> int:
    return _Huge(0) if len(text.lstrip("-")) > 30 else int(text)


def parse_json_text(text: str | bytes, origin: str) -> Any:
    """``json.loads`` with one-line errors: malformed, too deep, huge integers (then checked
    by ``check_numbers``)."""
    try:
        return json.loads(text, parse_int=_parse_int)
    except json.JSONDecodeError as e:
        raise SceneError(f"{origin}:{e.lineno}:{e.colno}: malformed JSON: {e.msg}") from None
    except RecursionError:
        raise SceneError(f"{origin}: malformed JSON: {_TOO_DEEP}") from None
    except ValueError as e:  # e.g. undecodable bytes
        raise SceneError(f"{origin}: malformed JSON: {short(e, 200)}") from None


def bad_number(data: Any) -> tuple[list[str | int], str] | None:
    """The first problem among the numbers of parsed data (path, what), or None: NaN,
    +-Infinity (also what 1e999 parses to), integer literals of more than 30 digits, or
    nesting deeper than ``MAX_DEPTH``. Iterative: any depth is safe."""
    stack: list[tuple[Any, list[str | int]]] = [(data, [])]
    while stack:
        node, path = stack.pop()
        if len(path) > MAX_DEPTH:
            return path[:8], _TOO_DEEP
        if isinstance(node, dict):
            stack.extend((v, [*path, str(k)]) for k, v in node.items())
        elif isinstance(node, list | tuple):
            stack.extend((v, [*path, i]) for i, v in enumerate(node))
        elif isinstance(node, _Huge) or (
            isinstance(node, int) and not isinstance(node, bool) and abs(node) >= 10**30
        ):
            return path, "an integer of more than 30 digits is not a usable number"
        elif isinstance(node, float) and not math.isfinite(node):
            return path, f"{node} is not a finite number (NaN, Infinity and 1e999 are refused)"
    return None


def format_path(path: list[str | int]) -> str:
    """``items[2].dims[0]`` from ['items', 2, 'dims', 0]."""
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{short(p, 40)}" if out else short(p, 40))
    return out or "(top level)"


def check_numbers(data: Any, origin: str) -> None:
    """Raise SceneError naming the place of a non-finite / huge number or too deep nesting."""
    bad = bad_number(data)
    if bad is not None:
        raise SceneError(f"{origin}: {format_path(bad[0])}: {bad[1]}")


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
            parts.append(f"{_LISTS[key]} '{short(ident)}'" if ident else f"{_LISTS[key]} #{nxt + 1}")
            i += 2
            continue
        parts.append(f"field '{short(key, 40)}'" if not isinstance(key, int) else f"[{key}]")
        node = _child(node, key)
        i += 1
    return " ".join(parts)


def validation_message(err: ValidationError, data: Any, origin: str = "") -> str:
    """One line per problem, each naming the item / container / field."""
    lines = []
    errors = err.errors()
    for e in errors[:10]:
        where = _describe_loc(data, tuple(e["loc"]))
        msg = short(e["msg"].removeprefix("Value error, "), 300)
        lines.append(f"{where}: {msg}" if where else msg)
    if len(errors) > 10:
        lines.append(f"... and {len(errors) - 10} more problems")
    prefix = f"{origin}: " if origin else ""
    return prefix + "; ".join(lines)


def parse_model(cls: type[M], data: Any, origin: str = "") -> M:
    """Validate ``data`` into ``cls``; raise SceneError naming each bad field."""
    if not isinstance(data, dict):
        raise SceneError(f"{origin or cls.__name__}: expected a mapping at the top level")
    check_numbers(data, origin or cls.__name__)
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
