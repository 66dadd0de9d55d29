"""Perception: from an RGB-D frame to a Scene (detectors, geometry, tracking, grasps).

The default ``depth`` detector needs no weights: it fits the table plane (RANSAC) and splits
what stands above it into instances. A VLM (``--vlm provider:model``) can pick and name the
items from an image with numbered labels. Frames: see ``ipack.perception.camera``.
"""

from ipack.perception.camera import Camera, read_depth, read_rgb, write_depth
from ipack.perception.detectors import get_detector, register_detector
from ipack.perception.grasp import Grasp, top_down_grasp
from ipack.perception.pipeline import Perception, perceive
from ipack.perception.tracking import left_its_place, mask_iou, match

__all__ = [
    "Camera",
    "Grasp",
    "Perception",
    "get_detector",
    "left_its_place",
    "mask_iou",
    "match",
    "perceive",
    "read_depth",
    "read_rgb",
    "register_detector",
    "top_down_grasp",
    "write_depth",
]
