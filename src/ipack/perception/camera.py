"""Pinhole camera model, frames and RGB-D file input.

Camera frame (OpenCV): x right, y down, z forward (metres). ``T_world_camera`` maps camera
coordinates to world coordinates (4x4, world z up). Depth images hold z in camera units;
``depth_scale`` converts them to metres; 0 means no measurement.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from ipack.errors import SceneError


@dataclass(frozen=True)
class Camera:
    """Intrinsics ``K`` (3x3), image size, depth scale, optional world pose."""

    K: np.ndarray
    width: int
    height: int
    depth_scale: float = 0.001
    T_world_camera: np.ndarray | None = None

    @classmethod
    def from_json(cls, path: str | Path) -> Camera:
        """Read ``{"K": 3x3, "depth_scale": m per unit, "width", "height",
        "T_world_camera"?: 4x4}``; every problem names the field."""
        p = Path(path)
        try:
            data = json.loads(p.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as e:
            raise SceneError(f"{p}: cannot read intrinsics: {e}") from None
        if not isinstance(data, dict):
            raise SceneError(f"{p}: expected an object with K, depth_scale, width, height")
        return cls.from_dict(data, str(p))

    @classmethod
    def from_dict(cls, data: dict, origin: str = "intrinsics") -> Camera:
        for key in ("K", "depth_scale", "width", "height"):
            if key not in data:
                raise SceneError(f"{origin}: missing field '{key}'")
        K = np.asarray(data["K"], dtype=float)
        if K.shape != (3, 3) or not np.isfinite(K).all() or K[0, 0] <= 0 or K[1, 1] <= 0:
            raise SceneError(f"{origin}: field 'K' must be a 3x3 pinhole matrix with fx, fy > 0")
        try:
            w, h, s = int(data["width"]), int(data["height"]), float(data["depth_scale"])
        except (TypeError, ValueError):
            raise SceneError(f"{origin}: width/height must be integers and depth_scale a number") from None
        if w <= 0 or h <= 0 or not s > 0:
            raise SceneError(f"{origin}: width, height and depth_scale must be positive")
        T = data.get("T_world_camera")
        if T is not None:
            T = np.asarray(T, dtype=float)
            if (
                T.shape != (4, 4)
                or not np.isfinite(T).all()
                or not np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-4)
            ):
                raise SceneError(f"{origin}: field 'T_world_camera' must be a 4x4 rigid transform")
        return cls(K=K, width=w, height=h, depth_scale=s, T_world_camera=T)

    def to_dict(self) -> dict:
        out = {
            "K": self.K.tolist(),
            "width": self.width,
            "height": self.height,
            "depth_scale": self.depth_scale,
        }
        if self.T_world_camera is not None:
            out["T_world_camera"] = self.T_world_camera.tolist()
        return out

    def rays(self) -> np.ndarray:
        """(H, W, 3) camera-frame directions with z = 1 through pixel centres (read-only)."""
        return _rays(self.width, self.height, *(float(v) for v in self.K[:2].ravel()))

    def backproject(self, depth_m: np.ndarray) -> np.ndarray:
        """(H, W, 3) camera-frame points; NaN where depth is 0 or not finite."""
        pts = self.rays() * depth_m[..., None]
        bad = ~(np.isfinite(depth_m) & (depth_m > 0))
        pts[bad] = np.nan
        return pts

    def project(self, points_cam: np.ndarray) -> np.ndarray:
        """(N, 2) pixel coordinates of camera-frame points."""
        p = points_cam @ self.K.T
        return p[:, :2] / p[:, 2:3]


@lru_cache(maxsize=8)
def _rays(width: int, height: int, fx: float, s: float, cx: float, _: float, fy: float, cy: float) -> Any:
    u, v = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    r = np.stack([(u - cx - s * (v - cy) / fy) / fx, (v - cy) / fy, np.ones_like(u)], axis=-1)
    r.flags.writeable = False
    return r


def read_rgb(path: str | Path) -> np.ndarray:
    """(H, W, 3) uint8 colour image from PNG/JPEG."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            return np.asarray(im.convert("RGB"))
    except (OSError, ValueError) as e:
        raise SceneError(f"{path}: cannot read colour image: {e}") from None


def read_depth(path: str | Path, camera: Camera) -> np.ndarray:
    """Depth in metres from a 16-bit PNG (raw units x ``camera.depth_scale``)."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            raw = np.asarray(im)
    except (OSError, ValueError) as e:
        raise SceneError(f"{path}: cannot read depth image: {e}") from None
    if raw.ndim != 2 or raw.dtype not in (np.uint16, np.int32, np.uint8):
        raise SceneError(
            f"{path}: depth must be a single-channel 16-bit PNG, got {raw.dtype} with shape {raw.shape}"
        )
    if raw.shape != (camera.height, camera.width):
        raise SceneError(
            f"{path}: depth is {raw.shape[1]}x{raw.shape[0]} but the intrinsics "
            f"say {camera.width}x{camera.height}"
        )
    return raw.astype(float) * camera.depth_scale


def write_depth(path: str | Path, depth_m: np.ndarray, depth_scale: float = 0.001) -> Path:
    """Write metres as a 16-bit PNG in units of ``depth_scale`` (0 = no measurement)."""
    from PIL import Image

    raw = np.where(np.isfinite(depth_m) & (depth_m > 0), np.round(depth_m / depth_scale), 0)
    Image.fromarray(np.clip(raw, 0, 65535).astype(np.uint16)).save(path)
    return Path(path)
