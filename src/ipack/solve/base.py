"""The solver-backend interface: one small base class, capabilities, one status enum."""

from __future__ import annotations

import importlib.util
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import ClassVar

from ipack.errors import MissingDependencyError
from ipack.model import Status
from ipack.solve.problem import Problem

#: item index -> (orientation index, (x, y, z) min corner in grid units)
Layout = dict[int, tuple[int, tuple[float, float, float]]]


@dataclass(frozen=True)
class Solution:
    """A packing on the grid in one container."""

    box_id: str
    layout: Layout

    def sum_z(self) -> float:
        return sum(p[2] for _, p in self.layout.values())


@dataclass
class SolveResult:
    """What a backend returns. ``per_box`` records each container's own outcome."""

    status: Status
    solution: Solution | None = None
    message: str = ""
    per_box: dict[str, Status] = field(default_factory=dict)
    calls: int = 1


@dataclass(frozen=True)
class Capabilities:
    """What a backend supports."""

    rotations: bool = True
    multi_container: bool = True
    time_limit: bool = True
    proves_infeasibility: bool = True
    support: bool = True
    hints: bool = True
    #: support may bridge several flat tops by area share (False: a stricter linear rule, one
    #: top per item covering sqrt(min_support) of each side)
    bridging: bool = True


class SolverBackend(ABC):
    """Base class of solver backends; subclasses register themselves by ``name``."""

    name: ClassVar[str]
    description: ClassVar[str] = ""
    capabilities: ClassVar[Capabilities] = Capabilities()
    #: importable module the backend needs, and the extra that installs it
    requires: ClassVar[str | None] = None
    extra: ClassVar[str | None] = None

    @classmethod
    def is_installed(cls) -> bool:
        """Probe for the dependency without importing it."""
        return cls.requires is None or importlib.util.find_spec(cls.requires) is not None

    @classmethod
    def import_solver(cls):  # type: ignore[no-untyped-def]
        """Import and return the backend's module, or raise MissingDependencyError."""
        if cls.requires is None:
            return None
        try:
            return importlib.import_module(cls.requires)
        except ImportError:
            raise MissingDependencyError(
                cls.requires, cls.extra or cls.name, f"solver backend '{cls.name}'"
            ) from None

    @abstractmethod
    def solve(self, prob: Problem, time_limit: float, hint: Solution | None = None) -> SolveResult:
        """Pack all items into the cheapest feasible container of ``prob.boxes``.

        Objectives, lexicographic: container cost rank, then the sum of bottom z.
        """
