"""The solver-backend interface: one small base class, capabilities, one status enum."""

from __future__ import annotations

import importlib.util
from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any, ClassVar

from ipack.errors import MissingDependencyError, SolverError
from ipack.model import Status
from ipack.solve.problem import GridBox, Problem

#: item index -> (orientation index, (x, y, z) min corner in grid units)
Layout = dict[int, tuple[int, tuple[float, float, float]]]
#: a problem-level constraint key: ("stack", index into no_stack) or ("contact", index)
ConstraintKey = tuple[str, int]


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
    """What a backend does; code reads these instead of checking backend names, and the
    capability tests (tests/solve/test_capabilities.py) check every backend does what it
    declares."""

    rotations: bool = True
    multi_container: bool = True
    #: ``solve`` stops within its time limit
    time_limit: bool = True
    #: an ``infeasible`` status is a proof (an incomplete method reports ``unknown``)
    proves_infeasibility: bool = True
    support: bool = True
    #: ``solve`` starts from a given layout (``hint``)
    hints: bool = True
    #: ``solve`` weighs soft ``prefer_below`` preferences (fewest reversed, then items low)
    soft_preferences: bool = False
    #: ``min_volume``: the smallest box inside a container in one solve
    min_volume: bool = False
    #: ``conflict``: a small set of constraints that cannot hold together
    explain_conflicts: bool = False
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
    def import_solver(cls) -> Any:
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

    def min_volume(
        self,
        prob: Problem,
        box: GridBox,
        seconds: float,
        hint: Solution | None = None,
        max_volume: int | None = None,
        keep_preferences: bool = False,
    ) -> tuple[Status, Solution | None, tuple[int, int, int] | None]:
        """Smallest-volume box inside ``box`` that holds every item: (status, a packing, its
        sides in grid units). Only backends whose capabilities declare ``min_volume``."""
        raise SolverError(f"solver '{self.name}' cannot minimise a box's volume; {_who('min_volume')}")

    def conflict(self, prob: Problem, box: GridBox, seconds: float) -> list[ConstraintKey] | None:
        """A small set of constraints infeasible in ``box`` ([]: infeasible without any; None:
        undecided). Only backends whose capabilities declare ``explain_conflicts``."""
        raise SolverError(f"solver '{self.name}' cannot explain conflicts; {_who('explain_conflicts')}")


def _who(capability: str) -> str:
    from ipack.solve.registry import capable

    names = capable(capability, installed=False)
    return f"solvers that can: {', '.join(names)}" if names else "no solver can"
