"""Shared type aliases and numeric tolerances (one place for all of them)."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

#: A length in metres (strictly positive, finite).
Length = Annotated[float, Field(gt=0, allow_inf_nan=False)]
#: A non-negative length in metres.
NonNegLength = Annotated[float, Field(ge=0, allow_inf_nan=False)]
#: A mass in kilograms.
Mass = Annotated[float, Field(gt=0, allow_inf_nan=False)]
#: (3,) float vector, metres: [x, y, z] or [length, width, height].
Vec3 = tuple[float, float, float]
#: Unit quaternion in (w, x, y, z) order.
QuatWXYZ = tuple[float, float, float, float]

#: Geometric tolerance of the validator, metres (well below any grid a solver uses).
GEOM_TOL = 1e-6
#: Default resolution of the integer grid the CP-SAT backend solves on, metres.
DEFAULT_GRID = 1e-3
#: Default minimum gap for ``no_contact`` pairs, metres.
DEFAULT_CONTACT_GAP = 0.01
