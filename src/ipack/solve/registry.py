"""Backends by name, in order of preference."""

from __future__ import annotations

from dataclasses import fields

from ipack.errors import SolverError
from ipack.solve.base import Capabilities, SolverBackend

_REGISTRY: dict[str, type[SolverBackend]] = {}
#: Order of preference of the built-in backends (exact and fastest first, the heuristic last);
#: other registered backends follow in registration order.
PREFERENCE = ("cpsat", "scip", "greedy")


def register(cls: type[SolverBackend]) -> type[SolverBackend]:
    """Class decorator: make a backend available by its ``name``."""
    _REGISTRY[cls.name] = cls
    return cls


def _by_preference(names: list[str]) -> list[str]:
    return sorted(names, key=lambda n: PREFERENCE.index(n) if n in PREFERENCE else len(PREFERENCE))


def available() -> list[str]:
    """Names of registered backends whose dependencies are installed, by preference."""
    _load_builtin()
    return _by_preference([n for n, c in _REGISTRY.items() if c.is_installed()])


def registered() -> list[str]:
    """Names of all registered backends, installed or not, by preference."""
    _load_builtin()
    return _by_preference(list(_REGISTRY))


def capable(capability: str, installed: bool = True) -> list[str]:
    """Backends (installed ones, unless ``installed`` is False) whose capabilities declare
    ``capability``, by preference; an unknown capability is an error naming the known ones."""
    known = [f.name for f in fields(Capabilities)]
    if capability not in known:
        raise SolverError(f"unknown solver capability '{capability}'; choose one of {known}")
    names = available() if installed else registered()
    return [n for n in names if getattr(_REGISTRY[n].capabilities, capability)]


def backend_for(capability: str, preferred: str | None = None) -> SolverBackend | None:
    """An installed backend that declares ``capability``: ``preferred`` if it does, else the
    first by preference (None: no installed backend does)."""
    names = capable(capability)
    if preferred is not None and preferred in names:
        return get_backend(preferred)
    return get_backend(names[0]) if names else None


def backend_class(name: str) -> type[SolverBackend]:
    """The registered backend class ``name`` (installed or not); raises SolverError."""
    _load_builtin()
    try:
        return _REGISTRY[name]
    except KeyError:
        raise SolverError(f"unknown solver '{name}'; choose one of {registered()}") from None


def get_backend(name: str) -> SolverBackend:
    """Instantiate the backend ``name``; raises SolverError / MissingDependencyError."""
    _load_builtin()
    try:
        cls = _REGISTRY[name]
    except KeyError:
        raise SolverError(f"unknown solver '{name}'; choose one of {registered()}") from None
    cls.import_solver()
    return cls()


def _load_builtin() -> None:
    # importing registers them; the heavy solver libraries are imported lazily inside
    from ipack.solve import cpsat, greedy, scip  # noqa: F401
