"""Independent validation of plans (no solver code involved)."""

from ipack.verify.validator import Report, Violation, ViolationKind, check, validate

__all__ = ["Report", "Violation", "ViolationKind", "check", "validate"]
