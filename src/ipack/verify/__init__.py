"""Independent validation of plans (no solver code involved)."""

from ipack.verify.validator import Report, Violation, check, validate

__all__ = ["Report", "Violation", "check", "validate"]
