"""Animated GIFs of recorded simulation frames (Pillow)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np


def write_gif(frames: Sequence[np.ndarray], path: str | Path, frame_ms: int = 100) -> None:
    """Write RGB ``frames`` (H x W x 3, uint8) to ``path`` as a looping GIF, ``frame_ms`` per
    frame; nothing is written without frames."""
    if not frames:
        return
    from PIL import Image

    images = [Image.fromarray(f) for f in frames]
    images[0].save(Path(path), save_all=True, append_images=images[1:], duration=frame_ms, loop=0)
