"""Small synthetic camera set-ups for perception tests."""

from __future__ import annotations

import numpy as np

from ipack.perception.camera import Camera


def top_down_camera() -> tuple[Camera, np.ndarray]:
    """A 160 x 120 px camera (f = 600 px, depth in mm) looking straight down from 1 m, and its
    T_world_camera (world z up, the table plane at z = 0; 1 px is about 1.6 mm there)."""
    f = 600.0
    cam = Camera(K=np.array([[f, 0, 80], [0, f, 60], [0, 0, 1.0]]), width=160, height=120, depth_scale=0.001)
    T = np.diag([1.0, -1.0, -1.0, 1.0])
    T[2, 3] = 1.0
    return cam, T
