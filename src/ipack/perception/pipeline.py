"""From an RGB-D frame to a Scene: detect, (optionally) let a VLM pick and name the items,
measure each from depth, fuse with the VLM's and the knowledge base's estimates."""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ipack.errors import IpackError
from ipack.model import Container, Item, Observation, Scene
from ipack.perception.annotate import annotate
from ipack.perception.camera import Camera
from ipack.perception.depth_backend import Detection, fit_plane, table_frame
from ipack.perception.detectors import get_detector
from ipack.perception.geometry import Measured, measure, world_points
from ipack.perception.rle import encode

log = logging.getLogger("ipack.perception")

#: ``size_lookup(name, measured_dims) -> dims | None``: a product database hook.
SizeLookup = Callable[[str, tuple[float, float, float]], tuple[float, float, float] | None]

#: Knowledge-base families whose typical dims are standard package sizes.
STANDARD_FAMILIES = {
    "canned",
    "drink_can",
    "carton",
    "chilled_carton",
    "glass_bottle",
    "glass_jar",
    "plastic_bottle",
    "dairy_cup",
    "dairy_block",
    "eggs",
    "dry_box",
    "cleaning_box",
}
STANDARD_TOLERANCE = 0.15  # relative per-side difference to snap to a standard size
DEFAULT_DENSITY = 400.0  # kg/m^3, the last resort for a mass estimate


@dataclass
class Perception:
    """The scene, the detections behind it, and the annotated image (PNG bytes)."""

    scene: Scene
    detections: list[Detection]
    annotated_png: bytes
    warnings: list[str] = field(default_factory=list)
    vlm_stats: dict = field(default_factory=dict)


def _kb_estimate(name: str) -> tuple[tuple[float, float, float] | None, float | None, str]:
    from ipack.semantics import match_name
    from ipack.semantics.kb import default_kb

    m = match_name(name)
    if m.class_id is None:
        return None, None, ""
    try:
        cls = default_kb().get(m.class_id)
    except IpackError:
        return None, None, ""
    return tuple(cls.dims), cls.typical_mass, cls.family  # type: ignore[return-value]


def _snap(measured: tuple[float, float, float], standard: tuple[float, float, float]) -> bool:
    a = sorted(measured[:2], reverse=True) + [measured[2]]
    b = sorted(standard[:2], reverse=True) + [standard[2]]
    return all(abs(x - y) <= STANDARD_TOLERANCE * y for x, y in zip(a, b))


def perceive(
    rgb: np.ndarray,
    depth_m: np.ndarray,
    camera: Camera,
    detector: str = "depth",
    vlm: str | None = None,
    containers: list[Container] | None = None,
    size_lookup: SizeLookup | None = None,
    padding: float = 0.005,
    name: str = "perceived",
    detector_options: dict | None = None,
) -> Perception:
    """Detect and measure the items of one frame; returns a plannable Scene."""
    if rgb.shape[:2] != depth_m.shape:
        raise IpackError(
            f"colour image is {rgb.shape[1]}x{rgb.shape[0]} but depth is "
            f"{depth_m.shape[1]}x{depth_m.shape[0]}"
        )
    plane = fit_plane(camera.backproject(depth_m).reshape(-1, 3))
    T = camera.T_world_camera if camera.T_world_camera is not None else table_frame(plane)
    dets = get_detector(detector, **(detector_options or {})).detect(rgb, depth_m, camera, plane)
    warnings: list[str] = []
    measured: list[Measured | None] = []
    for k, d in enumerate(dets):
        try:
            measured.append(measure(world_points(depth_m, d.mask, camera, T)))
        except ValueError:
            measured.append(None)
            warnings.append(f"region {k + 1}: too few depth points to measure; skipped")
    numbers = list(range(1, len(dets) + 1))
    png = annotate(rgb, [d.box for d in dets], [d.mask for d in dets], numbers)
    chosen: dict[int, object] = {}
    stats: dict = {}
    if vlm:
        from ipack.semantics.llm import select_items

        seen, stats = select_items(png, numbers, vlm)
        chosen = {s.number: s for s in seen}
    items = []
    for k, (d, m) in enumerate(zip(dets, measured), start=1):
        if m is None or (vlm and k not in chosen):
            continue
        v = chosen.get(k)
        label = getattr(v, "name", "") or f"object {k}"
        sources: dict[str, list[float] | float | str] = {"depth_dims": [round(x, 4) for x in m.dims]}
        dims = m.dims
        kb_dims, kb_mass, family = _kb_estimate(label) if v is not None else (None, None, "")
        if v is not None:
            sources["vlm_dims"] = list(v.dims)  # type: ignore[attr-defined]
            sources["vlm_mass"] = v.mass  # type: ignore[attr-defined]
        if kb_dims is not None:
            sources["kb_dims"] = list(kb_dims)
            sources["kb_mass"] = round(kb_mass or 0.0, 4)
        used = "depth"
        if size_lookup is not None and (looked := size_lookup(label, dims)) is not None:
            dims, used = tuple(looked), "size_lookup"  # type: ignore[assignment]
        elif kb_dims is not None and family in STANDARD_FAMILIES and _snap(dims, kb_dims):
            dims, used = (max(kb_dims[:2]), min(kb_dims[:2]), kb_dims[2]), "kb_standard"
        sources["dims_used"] = used
        if v is not None:
            mass, msrc = float(v.mass), "vlm"  # type: ignore[attr-defined]
        elif kb_mass is not None:
            mass, msrc = kb_mass, "kb"
        else:
            mass, msrc = float(np.prod(dims)) * DEFAULT_DENSITY, "volume_estimate"
        sources["mass_used"] = msrc
        conf = float(getattr(v, "confidence", 0.5 if not vlm else 1.0))
        touches = d.box[0] <= 0 or d.box[1] <= 0 or d.box[2] >= camera.width or d.box[3] >= camera.height
        if touches:
            conf *= 0.5
            warnings.append(f"item{k} ({label}) touches the image border: it may be cut off")
        obs = Observation(
            detector=detector,
            pose=(m.centre[0], m.centre[1], m.yaw),
            box=d.box,
            mask_rle=encode(d.mask),
            image_size=(camera.width, camera.height),
            label_number=k,
            sources=sources,
            confidence=min(1.0, conf),
        )
        items.append(
            Item(
                id=f"item{k}",
                name=label if v is not None else "",
                dims=tuple(round(max(x, 0.005), 4) for x in dims),  # type: ignore[arg-type]
                mass=max(round(mass, 4), 0.001),
                observed=obs,
            )
        )
    if not items:
        raise IpackError("no items found in the frame" + (" (the VLM selected none)" if vlm else ""))
    if containers is None:
        from ipack.model.io import demo_scene

        containers = list(demo_scene().containers)
    scene = Scene(name=name, items=items, containers=containers).with_settings(
        padding=padding, orientation="stable"
    )
    return Perception(scene=scene, detections=dets, annotated_png=png, warnings=warnings, vlm_stats=stats)
