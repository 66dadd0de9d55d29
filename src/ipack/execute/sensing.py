"""What the robot sees: the table items as masks from the overhead depth camera, named once
and tracked afterwards. The geometry is pure (numpy); ``Sensor`` binds it to a world's camera
and renderer."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np

from ipack.execute.layout import TABLE_REGION
from ipack.perception.camera import Camera
from ipack.perception.depth_backend import Plane, detect, fit_plane
from ipack.perception.geometry import world_points
from ipack.perception.tracking import match

#: (x0, y0, length, width) of a container's inner floor in the world (m).
Footprint = tuple[float, float, float, float]


def blank_footprints(
    depth: np.ndarray, points: np.ndarray, footprints: Iterable[Footprint], clearance: float = 0.015
) -> np.ndarray:
    """``depth`` with every pixel whose world point (``points``, H x W x 3) lies over a
    footprint, or within ``clearance`` of it, set to 0 (no data): the robot knows where its
    boxes stand, so their contents are not table items."""
    out = depth.copy()
    for fx, fy, L, W in footprints:
        x0, y0 = fx - clearance, fy - clearance
        inside = (
            (points[..., 0] >= x0)
            & (points[..., 0] <= x0 + L + 2 * clearance)
            & (points[..., 1] >= y0)
            & (points[..., 1] <= y0 + W + 2 * clearance)
        )
        out[inside] = 0.0
    return out


def in_region(centre: np.ndarray, region: tuple = TABLE_REGION, margin: float = 0.05) -> bool:
    """Whether a point (x, y) lies in ``region`` grown by ``margin``."""
    (x0, x1), (y0, y1) = region
    return bool(x0 - margin <= centre[0] <= x1 + margin and y0 - margin <= centre[1] <= y1 + margin)


def name_masks(
    masks: Sequence[np.ndarray], seg: np.ndarray, bodies: Mapping[str, int]
) -> dict[str, np.ndarray]:
    """Item id -> mask, each mask named by the body most of its pixels show in the
    segmentation image ``seg`` (standing in for a VLM's labels)."""
    named: dict[str, np.ndarray] = {}
    for m in masks:
        ids, counts = np.unique(seg[m], return_counts=True)
        body = int(ids[np.argmax(counts)])
        for iid, b in bodies.items():
            if b == body:
                named[iid] = m
    return named


def track(tracked: Mapping[str, np.ndarray], masks: Sequence[np.ndarray]) -> dict[str, np.ndarray]:
    """The identities of ``tracked`` carried over to the new ``masks`` (Hungarian matching);
    an item matched to no mask drops out."""
    prev_ids = list(tracked)
    m = match([tracked[i] for i in prev_ids], list(masks))
    return {prev_ids[j]: masks[i] for i, j in m.items()}


class Sensor:
    """The overhead depth camera of a world: table masks, with the table plane fitted once."""

    def __init__(self, world: Any, camera: Camera, min_pixels: int = 40):
        if camera.T_world_camera is None:
            raise ValueError("the sensor's camera needs its pose (T_world_camera)")
        self.world, self.camera, self.min_pixels = world, camera, min_pixels
        self.T: np.ndarray = camera.T_world_camera
        self.plane: Plane | None = None  # fitted on the first image

    def footprints(self) -> list[Footprint]:
        """The inner floors of the world's containers."""
        return [
            (float(cb.origin[0]), float(cb.origin[1]), cb.container.dims[0], cb.container.dims[1])
            for cb in self.world.containers.values()
        ]

    def points(self, depth: np.ndarray, mask: np.ndarray) -> np.ndarray:
        """World points (N x 3) of a mask's valid depth pixels."""
        return world_points(depth, mask, self.camera, self.T)

    def observe(self, max_height: float | None = None) -> tuple[list[np.ndarray], np.ndarray, np.ndarray]:
        """(masks of what lies in the start region, depth with the boxes blanked, segmentation)."""
        _, depth, seg = self.world.render()
        cam, T = self.camera, self.T
        if self.plane is None:
            self.plane = fit_plane(cam.backproject(depth).reshape(-1, 3))
        pts = cam.backproject(depth) @ T[:3, :3].T + T[:3, 3]
        depth = blank_footprints(depth, pts, self.footprints())
        dets, _ = detect(depth, cam, plane=self.plane, min_pixels=self.min_pixels, max_height=max_height)
        keep = []
        for d in dets:
            item_pts = world_points(depth, d.mask, cam, T)
            if len(item_pts) >= 10 and in_region(item_pts[:, :2].mean(axis=0)):
                keep.append(d.mask)
        return keep, depth, seg
