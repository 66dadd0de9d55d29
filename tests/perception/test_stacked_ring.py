"""A can standing on a tin seen only as a sliver: the tin's narrow ring gets a segment of its
own, and the can rests on the tin's circle (not its sliver's rectangle), also after its mask
was refined."""

from __future__ import annotations

import numpy as np

from ipack.perception.camera import Camera
from ipack.perception.geometry import measure_instances
from ipack.perception.segment import Cues, oversegment
from tests.support.frames import top_down_camera


def test_a_narrow_edge_free_strip_seeds_its_own_segment():
    H, W = 60, 60
    colour = np.zeros((H, W))
    colour[:, 30] = colour[:, 34] = 20.0  # two colour edges: a 3 px strip between them
    zeros = np.zeros((H, W))
    c = Cues(
        jump=np.zeros((H, W), bool),
        measured=np.ones((H, W), bool),
        conv_h=zeros,
        conv_v=zeros,
        colour=colour,
        lab=np.zeros((H, W, 3)),
    )
    lab = oversegment(np.ones((H, W), bool), c)
    strip = np.unique(lab[5:55, 31:34])
    assert len(strip) == 1  # one segment ...
    assert strip[0] not in set(np.unique(lab[:, :30])) | set(np.unique(lab[:, 35:]))  # ... of its own


def _scene() -> tuple[np.ndarray, Camera, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    cam, T = top_down_camera()  # looking straight down from 1 m
    v, u = np.mgrid[0:120, 0:160]
    r = np.hypot(u - 80, v - 60)  # px; 1 px is about 1.6 mm at this depth
    ang = np.degrees(np.arctan2(v - 60, -(u - 80)))  # 0 = towards the left
    depth = np.full((120, 160), 0.99)  # the table (z = 0.01)
    depth[r <= 28] = 0.95  # a tin, its top at z = 0.05
    depth[r <= 18] = 0.85  # a can on it, its top at z = 0.15
    can = r <= 18
    crescent = (r > 18) & (r <= 28) & (np.abs(ang) <= 70)  # all of the tin that is seen
    band = (u >= 110) & (u < 116) & (np.abs(v - 60) <= 6)  # table pixels the can's mask took in
    depth[band] = 0.988
    return depth, cam, T, can | band, crescent, (r > 18) & (r <= 28) & (np.abs(ang) <= 8)


def test_a_can_rests_on_a_tin_seen_as_a_crescent():
    """The can's mask took in a few table pixels beyond the tin: its lowest points and its
    footprint are not the can's; its points above the tin's top lie within the tin's circle."""
    depth, cam, T, can, crescent, _ = _scene()
    measured, on = measure_instances(depth, [crescent, can], cam, T)
    assert on == [None, 0]
    assert measured[1] is not None and abs(measured[1].dims[2] - 0.10) < 0.01


def test_a_support_found_before_the_masks_were_refined_is_kept():
    depth, cam, T, can, _, patch = _scene()  # a patch of the tin: neither its rectangle nor a circle
    _, on = measure_instances(depth, [patch, can], cam, T)
    assert on == [None, None]
    measured, on = measure_instances(depth, [patch, can], cam, T, prior={1: (0, 0.05)})
    assert on == [None, 0]
    assert measured[1] is not None and abs(measured[1].dims[2] - 0.10) < 0.01
