"""The bench's realistic frames as perceive sees them, for tests that pin one frame's outcome."""

from __future__ import annotations

from ipack.bench.perception import noisy_frame
from ipack.perception.pipeline import Perception, perceive
from ipack.perception.room import Frame, realistic_frame


def perceived(fs: int, tilt: float = 45.0) -> tuple[Frame, Perception]:
    """Frame ``fs`` of the realistic bench (cluttered, at ``tilt`` degrees) with the bench's own
    realistic sensor noise (seeded with ``fs``, as ``evaluate_realistic`` does), and what
    ``perceive`` finds in it."""
    fr = realistic_frame(fs, tilt, True)
    rgb, depth, cam = noisy_frame(fr, "realistic", fs)
    return fr, perceive(rgb, depth, cam)
