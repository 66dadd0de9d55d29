"""A box standing on a box flush with its front face is no arm hanging above the table: the
table is looked for 3 cm above it under the box's lowest points, not at their feet, which lie
on the support's front edge (development frame 22004 at 45 degrees: a green box on an orange
one was left out as "hangs above the table")."""

from __future__ import annotations

import numpy as np

from ipack.perception.camera import Camera
from ipack.perception.pipeline import perceive
from ipack.perception.room import realistic_frame
from ipack.perception.sensor import NOISE_LEVELS, apply_noise
from ipack.perception.tracking import mask_iou


def test_a_box_on_a_box_is_kept() -> None:
    fs = 22004
    fr = realistic_frame(fs, 45.0, True)
    rng = np.random.default_rng(fs)  # the bench's own noise for this frame
    depth = apply_noise(fr.depth, NOISE_LEVELS["realistic"], rng, fr.dark, fr.shiny)
    rgb = np.clip(fr.rgb + rng.normal(0, 3.0, fr.rgb.shape), 0, 255).astype(np.uint8)
    cam = Camera(K=fr.camera.K, width=fr.camera.width, height=fr.camera.height, depth_scale=0.001)
    res = perceive(rgb, depth, cam)
    top = 3  # the 158 x 41 x 78 mm box on item 2
    assert fr.items[top].on == 2
    assert max(mask_iou(d.mask, fr.seg == top) for d in res.detections) > 0.7
    assert not any("hangs above the table" in w for w in res.warnings)
