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
from ipack.perception.depth_backend import Detection
from ipack.perception.detectors import DepthDetector, get_detector
from ipack.perception.geometry import Measured, measure_instances, occluding_edges
from ipack.perception.instances import mask_box
from ipack.perception.naming import SKIP, parse_names, size_conflict
from ipack.perception.rle import encode
from ipack.perception.support import Workspace, find_workspace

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


def _floating(
    mask: np.ndarray, depth_m: np.ndarray, camera: Camera, ws: Workspace, edge: np.ndarray | None = None
) -> str | None:
    """Why the region is no item standing on the table, if it is none: its lowest points are
    well above the table and the table is seen right below them (nothing hides a support: it
    hangs above the table, e.g. an arm), or what is below them lies outside the image (a
    structure rising beyond the image border, which cannot be measured). Pixels within 2 px
    of a depth step are left out, as when measuring: mixed pixels at a box's far edge slide
    along the ray towards the table behind it. The table is looked for through the points 3 cm
    above it under the lowest points (they are 4 cm up or more), not through their feet: an
    item flush with its support's front face has its feet on that face's bottom edge, which
    is within the table's tolerance (a box on a box left out as an arm). ``edge``: the frame's
    ``occluding_edges`` where already computed."""
    from ipack.perception.geometry import _core, occluding_edges, world_points

    T = ws.T_world_camera
    pw = world_points(depth_m, _core(mask, occluding_edges(depth_m) if edge is None else edge), camera, T)
    if len(pw) < 10 or float(np.quantile(pw[:, 2], 0.03)) < 0.04:
        return None
    rim = pw[pw[:, 2] <= np.quantile(pw[:, 2], 0.03) + 0.01].copy()
    rim[:, 2] = 0.03  # 3 cm up, not the foot itself: a support's face right under the rim
    cam = (rim - T[:3, 3]) @ T[:3, :3]  # world -> camera
    uv = np.floor(camera.project(cam[cam[:, 2] > 0])).astype(int)
    ok = (uv[:, 0] >= 0) & (uv[:, 0] < camera.width) & (uv[:, 1] >= 0) & (uv[:, 1] < camera.height)
    if not len(ok) or float(ok.mean()) < 0.5:
        return "rises from below the image border above the table's level (cannot be measured)"
    u, v = uv[ok, 0], uv[ok, 1]
    table = np.abs(np.nan_to_num(ws.height[v, u], nan=1.0)) < 0.015
    return "hangs above the table (an arm?)" if float((table & ~mask[v, u]).mean()) > 0.5 else None


def _thin_face(m: Measured) -> bool:
    """Under 3 cm deep and over 4 cm and three times as tall: a side of something (it could
    not stand on its own)."""
    return m.dims[1] < 0.03 and m.dims[2] > max(0.04, 3 * m.dims[1])


def _points(
    mask: np.ndarray, depth_m: np.ndarray, camera: Camera, ws: Workspace, edge: np.ndarray
) -> np.ndarray:
    from ipack.perception.geometry import _core, world_points

    return world_points(depth_m, _core(mask, edge), camera, ws.T_world_camera)


def on_hidden_support(
    p: np.ndarray, faces: list[np.ndarray], m: Measured, near: float = 0.03
) -> Measured | None:
    """``m`` measured from the top of a support seen only as a thin upright face (the strip of
    a box or a tin that the item in front hides; the strip itself is left out as a side of
    something): the face's top is well above the table (3 cm) and not above the item's lowest
    points (1 cm), the item's lowest points are well above the table too (its feet hidden),
    and the face lies under the item in plan (80 % of its points within ``near`` of the item's
    footprint rectangle): an item on a support hidden behind a taller one is otherwise
    measured from the table (a box on a box: 261 mm for 71). None where no face supports it."""
    from ipack.perception.geometry import measure, top_height

    if len(p) < 30:
        return None
    low = float(np.quantile(p[:, 2], 0.05))
    if low < 0.03:
        return None
    c, s = np.cos(m.yaw), np.sin(m.yaw)
    best: float | None = None
    for q in faces:
        if len(q) < 10:
            continue
        tf = top_height(q[:, 2])
        if tf < 0.03 or tf > low + 0.01 or tf > m.dims[2] - 0.02:
            continue
        loc = (q[:, :2] - np.array(m.centre)) @ np.array([[c, -s], [s, c]])
        under = (np.abs(loc[:, 0]) <= m.dims[0] / 2 + near) & (np.abs(loc[:, 1]) <= m.dims[1] / 2 + near)
        if float(under.mean()) >= 0.8 and (best is None or tf > best):
            best = tf
    if best is None:
        return None
    own = p[p[:, 2] > best + 0.01]
    mine = measure(own) if len(own) >= 10 else m
    return Measured(
        dims=(mine.dims[0], mine.dims[1], m.dims[2] - best), centre=mine.centre, yaw=mine.yaw, points=m.points
    )


def _fits_some(dims: tuple[float, float, float], containers: list[Container]) -> bool:
    a = sorted(dims)
    return any(all(x <= y + 0.01 for x, y in zip(a, sorted(c.dims))) for c in containers)


def _detect(
    rgb: np.ndarray,
    depth_m: np.ndarray,
    camera: Camera,
    detector: str,
    options: dict | None,
    roi: np.ndarray | None,
) -> tuple[list[Detection], Workspace]:
    det = get_detector(detector, **(options or {}))
    if isinstance(det, DepthDetector):
        return det.detect_frame(rgb, depth_m, camera, roi)
    ws = find_workspace(depth_m, camera, roi)
    dets = det.detect(rgb, depth_m, camera, ws.plane)
    if roi is not None:
        dets = [d for d in dets if (d.mask & roi).sum() > 0.5 * d.mask.sum()]
    return dets, ws


def _measured_items(
    dets: list[Detection], depth_m: np.ndarray, camera: Camera, ws: Workspace, containers: list[Container]
) -> tuple[list[Detection], list[Measured], list[int | None], list[str]]:
    """Measure the detections; drop those too small to measure, hanging above the table, thin
    upright faces or larger than any container (each with a warning). Returns the kept
    detections, measurements, supports, warnings."""
    memo: dict[bytes, Measured] = {}  # the second measurement meets the unchanged masks again
    measured, on = measure_instances(depth_m, [d.mask for d in dets], camera, ws.T_world_camera, memo=memo)
    masks = support_pixels([d.mask for d in dets], measured, on, ws.height)
    if masks is not None:
        dets = [Detection(m, mask_box(m), d.score, d.label) for m, d in zip(masks, dets)]
        prior = {
            a: (b, mb.dims[2]) for a, b in enumerate(on) if b is not None and (mb := measured[b]) is not None
        }
        measured, on = measure_instances(depth_m, masks, camera, ws.T_world_camera, prior, memo)
    keep, warnings = [], []
    edge = occluding_edges(depth_m)  # once per frame
    faces = [k for k, m in enumerate(measured) if m is not None and _thin_face(m)]
    for k, (d, m) in enumerate(zip(dets, measured)):
        why = _floating(d.mask, depth_m, camera, ws, edge) if m is not None and on[k] is None else None
        if m is not None and on[k] is None and not why and k not in faces and faces:
            lifted = on_hidden_support(
                _points(d.mask, depth_m, camera, ws, edge),
                [_points(dets[f].mask, depth_m, camera, ws, edge) for f in faces],
                m,
            )
            if lifted is not None:  # on something seen only as a thin face: measured from there
                warnings.append(
                    f"a region at pixels {d.box} stands on a support seen only as a thin upright face: "
                    f"its height ({lifted.dims[2] * 1000:.0f} mm) counts from that face's top"
                )
                measured[k], m = lifted, lifted
                on[k] = -1
        if m is None:
            warnings.append(f"a region at pixels {d.box}: too few depth points to measure; left out")
        elif why:
            warnings.append(f"a region at pixels {d.box} {why}: not an item, left out")
        elif _thin_face(m):
            dims = " x ".join(f"{v * 1000:.0f}" for v in m.dims)
            warnings.append(
                f"a region at pixels {d.box} ({dims} mm) is a thin upright face (under 3 cm deep, over "
                "three times as tall: a side of something, it could not stand): not an item, left out"
            )
        elif not _fits_some(m.dims, containers):
            dims = " x ".join(f"{v * 1000:.0f}" for v in m.dims)
            warnings.append(
                f"a region at pixels {d.box} ({dims} mm) is larger than any container: not an item, left out"
            )
        else:
            keep.append(k)
    index = {k: i for i, k in enumerate(keep)}
    sup = [index.get(on[k]) if on[k] is not None and on[k] >= 0 else None for k in keep]  # type: ignore[arg-type,operator]
    return [dets[k] for k in keep], [measured[k] for k in keep], sup, warnings  # type: ignore[misc]


def support_pixels(
    masks: list[np.ndarray],
    measured: list[Measured | None],
    on: list[int | None],
    height: np.ndarray,
    below: float = 0.01,
    min_moved: int = 30,
) -> list[np.ndarray] | None:
    """An item resting on another has no surface below that support's top: the pixels of its
    mask more than ``below`` under it (a tin's side that the segment of the can on it
    took in) go to the support; those on the table (lower than ``below``) leave the mask.
    Returns the new masks, or None where no item had ``min_moved`` such pixels."""
    out = [m.copy() for m in masks]
    changed = False
    h = np.nan_to_num(height, nan=np.inf)  # pixels without depth stay where they are
    for a, b in enumerate(on):
        if b is None or (sup := measured[b]) is None:
            continue
        low = out[a] & (h < sup.dims[2] - below)
        if int(low.sum()) < min_moved or int(low.sum()) > 0.5 * int(out[a].sum()):
            continue
        out[a] &= ~low
        out[b] |= low & (h >= below)
        changed = True
    return out if changed else None


def _dims_and_mass(
    m: Measured,
    label: str,
    named: bool,
    v: object | None,
    size_lookup: SizeLookup | None,
    sources: dict[str, list[float] | float | str],
) -> tuple[tuple[float, float, float], float, str | None]:
    """Fused dims and mass of one item (sources recorded in ``sources``) and a size conflict
    between the measurement and the named class, if any."""
    dims = m.dims
    kb_dims, kb_mass, family = _kb_estimate(label) if named else (None, None, "")
    conflict = size_conflict(m.dims, kb_dims, label) if kb_dims is not None else None
    if conflict:
        sources["size_conflict"] = conflict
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
    return dims, mass, conflict


@dataclass
class _Frame:
    """What every item of one frame shares."""

    camera: Camera
    detector: str
    vlm: bool
    size_lookup: SizeLookup | None


def _item(
    k: int, d: Detection, m: Measured, on: int | None, v: object | None, user: str, f: _Frame
) -> tuple[Item, list[str]]:
    """Item ``k`` (1-based label number) and its warnings."""
    label = getattr(v, "name", "") or user or f"object {k}"
    named = v is not None or bool(user)
    sources: dict[str, list[float] | float | str] = {"depth_dims": [round(x, 4) for x in m.dims]}
    if on is not None:
        sources["rests_on"] = f"item{on + 1}"
    dims, mass, conflict = _dims_and_mass(m, label, named, v, f.size_lookup, sources)
    warnings = [f"item{k} ({label}): {conflict}"] if conflict else []
    conf = float(getattr(v, "confidence", 0.5 if not f.vlm else 1.0)) * (0.5 if conflict else 1.0)
    cam = f.camera
    if d.box[0] <= 0 or d.box[1] <= 0 or d.box[2] >= cam.width or d.box[3] >= cam.height:
        conf *= 0.5
        warnings.append(f"item{k} ({label}) touches the image border: it may be cut off")
    obs = Observation(
        detector=f.detector,
        pose=(m.centre[0], m.centre[1], m.yaw),
        box=d.box,
        mask_rle=encode(d.mask),
        image_size=(cam.width, cam.height),
        label_number=k,
        sources=sources,
        confidence=min(1.0, conf),
    )
    item = Item(
        id=f"item{k}",
        name=label if named else "",
        dims=tuple(round(max(x, 0.005), 4) for x in dims),
        mass=max(round(mass, 4), 0.001),
        observed=obs,
    )
    return item, warnings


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
    roi: np.ndarray | None = None,
    names: str | list[str] | None = None,
) -> Perception:
    """Detect and measure the items of one frame; returns a plannable Scene. ``names`` name the
    items in the order of the annotated image's numbers ('-' = not an item)."""
    if rgb.shape[:2] != depth_m.shape:
        raise IpackError(
            f"colour image is {rgb.shape[1]}x{rgb.shape[0]} but depth is "
            f"{depth_m.shape[1]}x{depth_m.shape[0]}"
        )
    if vlm and names is not None:
        raise IpackError("give either --vlm or --names, not both")
    if containers is None:
        from ipack.model.io import demo_scene

        containers = list(demo_scene().containers)
    dets, ws = _detect(rgb, depth_m, camera, detector, detector_options, roi)
    depth = ws.depth if ws.depth is not None else depth_m
    dets, measured, resting_on, warnings = _measured_items(dets, depth, camera, ws, containers)
    warnings = ws.warnings + warnings
    numbers = list(range(1, len(dets) + 1))
    given = parse_names(names, len(dets))
    png = annotate(rgb, [d.box for d in dets], [d.mask for d in dets], numbers, given)
    chosen: dict[int, object] = {}
    stats: dict = {}
    if vlm:
        from ipack.semantics.llm import select_items

        seen, stats = select_items(png, numbers, vlm)
        chosen = {s.number: s for s in seen}
    frame = _Frame(camera=camera, detector=detector, vlm=bool(vlm), size_lookup=size_lookup)
    items = []
    for k, (d, m) in enumerate(zip(dets, measured), start=1):
        user = given[k - 1] if given else ""
        if (vlm and k not in chosen) or user.lower() in SKIP:
            continue
        item, item_warnings = _item(k, d, m, resting_on[k - 1], chosen.get(k), user, frame)
        items.append(item)
        warnings += item_warnings
    if not items:
        raise IpackError("no items found in the frame" + (" (the VLM selected none)" if vlm else ""))
    scene = Scene(name=name, items=items, containers=containers).with_settings(
        padding=padding, orientation="stable"
    )
    return Perception(scene=scene, detections=dets, annotated_png=png, warnings=warnings, vlm_stats=stats)
