"""Domain errors. Every message names the culprit and, where possible, the fix."""

from __future__ import annotations

#: Longest user-given text (a name, an id, a spec) echoed into a message, characters.
MAX_ECHO = 80


def short(text: object, n: int = MAX_ECHO) -> str:
    """``text`` for a message: cut to ``n`` characters, saying how long it was."""
    s = str(text)
    return s if len(s) <= n else f"{s[:n]}... ({len(s)} characters)"


class IpackError(Exception):
    """Base class of all errors ipack raises on purpose."""


class SceneError(IpackError, ValueError):
    """The scene (items, containers, constraints, settings) is malformed."""


class ItemFitError(SceneError):
    """An item fits no candidate container in any allowed orientation."""


class InfeasibleError(IpackError):
    """No valid plan exists (or none was found within the time limit)."""

    def __init__(self, message: str, conflict: list | None = None):
        super().__init__(message)
        self.conflict = conflict or []


class SolverError(IpackError):
    """A solver backend failed or is not usable."""


class MissingDependencyError(SolverError, ImportError):
    """An optional dependency is not installed; the message names the extra."""

    def __init__(self, package: str, extra: str, feature: str):
        super().__init__(f"{feature} needs the optional package '{package}': pip install \"ipack[{extra}]\"")
        self.package = package
        self.extra = extra


class PlanInvalidError(IpackError):
    """A plan failed independent validation. From a solver this is a bug."""

    def __init__(self, message: str, violations: list | None = None):
        super().__init__(message)
        self.violations = violations or []


class SimulationError(IpackError):
    """The simulator or the robot failed (not the input's fault: CLI exit 1, REST 500)."""


class ProviderError(IpackError):
    """A constraint generator / LLM provider failed."""
