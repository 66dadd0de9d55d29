"""Evaluation metrics of plans."""

from ipack.metrics.density import density

__all__ = ["density"]
