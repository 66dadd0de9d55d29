"""Solver backends behind one interface, and the planning entry point."""

from ipack.solve.api import plan
from ipack.solve.base import Capabilities, Solution, SolverBackend, SolveResult
from ipack.solve.problem import Problem, build_problem
from ipack.solve.registry import available, get_backend, register, registered

__all__ = [
    "Capabilities",
    "Problem",
    "Solution",
    "SolveResult",
    "SolverBackend",
    "available",
    "build_problem",
    "get_backend",
    "plan",
    "register",
    "registered",
]
