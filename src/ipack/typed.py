"""Shared type aliases and numeric tolerances (one place for all of them)."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

#: Largest length (m) and mass (kg) a scene may state: far beyond any box a robot packs, and
#: small enough that every grid the solvers use keeps coordinates and areas in 64-bit integers.
MAX_LENGTH = 1000.0
MAX_MASS = 1e6
#: Schema numbers are strict: a JSON/YAML number only (ints count); "0.1" strings and
#: true/false are refused instead of read as 0.1 and 1.0 (see the README, scene format).
#: A length in metres (strictly positive, finite, at most MAX_LENGTH).
Length = Annotated[float, Field(gt=0, le=MAX_LENGTH, allow_inf_nan=False, strict=True)]
#: A non-negative length in metres.
NonNegLength = Annotated[float, Field(ge=0, le=MAX_LENGTH, allow_inf_nan=False, strict=True)]
#: Largest volume (m^3) a scene may state (the bound item volumes had when typed as a length).
MAX_VOLUME = 1000.0
#: A volume in cubic metres (strictly positive, finite, at most MAX_VOLUME).
Volume = Annotated[float, Field(gt=0, le=MAX_VOLUME, allow_inf_nan=False, strict=True)]
#: A mass in kilograms.
Mass = Annotated[float, Field(gt=0, le=MAX_MASS, allow_inf_nan=False, strict=True)]
#: A count, index or seed handed to a solver: an integer (not 1.0, not true) below 2^31.
Int32 = Annotated[int, Field(ge=0, lt=2**31, strict=True)]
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
