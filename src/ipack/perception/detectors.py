"""Detector backends behind one small interface, chosen by name."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from ipack.errors import IpackError
from ipack.perception.camera import Camera
from ipack.perception.depth_backend import Detection, Plane, detect
from ipack.perception.support import Workspace


class Detector(Protocol):
    name: str

    def detect(
        self, rgb: np.ndarray, depth_m: np.ndarray, camera: Camera, plane: Plane | None
    ) -> list[Detection]: ...


class DepthDetector:
    """Support plane + watershed instances standing on it; needs no weights."""

    name = "depth"

    def __init__(self, min_height: float = 0.008, min_pixels: int = 150):
        self.min_height, self.min_pixels = min_height, min_pixels

    def detect(
        self, rgb: np.ndarray, depth_m: np.ndarray, camera: Camera, plane: Plane | None
    ) -> list[Detection]:
        dets, _ = detect(depth_m, camera, self.min_height, self.min_pixels, plane, rgb=rgb)
        return dets

    def detect_frame(
        self, rgb: np.ndarray, depth_m: np.ndarray, camera: Camera, roi: np.ndarray | None = None
    ) -> tuple[list[Detection], Workspace]:
        """Instances and the workspace they were found in (support plane, warnings)."""
        from ipack.perception.instances import segment_frame

        return segment_frame(depth_m, camera, rgb, roi, self.min_height, self.min_pixels)


def _grounding_dino(**kw: Any) -> Detector:
    from ipack.perception.transformers_backends import GroundedSegmenter

    return GroundedSegmenter(**kw)


_DETECTORS: dict[str, Callable[..., Detector]] = {"depth": DepthDetector, "grounding-dino": _grounding_dino}


def register_detector(name: str, factory: Callable[..., Detector]) -> None:
    """Make a detector available by name (e.g. a product-specific model)."""
    _DETECTORS[name] = factory


def get_detector(name: str, **options: Any) -> Detector:
    """A detector by name; ``options`` go to its constructor (e.g. model folders)."""
    if name not in _DETECTORS:
        raise IpackError(f"unknown detector '{name}'; choose one of {sorted(_DETECTORS)}")
    return _DETECTORS[name](**options)
