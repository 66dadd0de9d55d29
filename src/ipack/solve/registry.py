"""Backends by name, in order of preference."""

from __future__ import annotations

from ipack.errors import SolverError
from ipack.solve.base import SolverBackend

_REGISTRY: dict[str, type[SolverBackend]] = {}


def register(cls: type[SolverBackend]) -> type[SolverBackend]:
    """Class decorator: make a backend available by its ``name``."""
    _REGISTRY[cls.name] = cls
    return cls


def available() -> list[str]:
    """Names of registered backends whose dependencies are installed, by preference."""
    _load_builtin()
    return [n for n, c in _REGISTRY.items() if c.is_installed()]


def registered() -> list[str]:
    """Names of all registered backends, installed or not."""
    _load_builtin()
    return list(_REGISTRY)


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
