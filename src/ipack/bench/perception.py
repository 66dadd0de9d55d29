"""``ipack bench perception``: item recall/precision and dims error of the ``depth`` detector
over seeded synthetic tabletop scenes, against depth noise."""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np
from pydantic import BaseModel

from ipack.perception.camera import Camera
from ipack.perception.depth_backend import detect, fit_plane, table_frame
from ipack.perception.geometry import measure, world_points
from ipack.perception.synthetic import Solid, look_down_camera, render
from ipack.perception.tracking import mask_iou


class SyntheticRow(BaseModel):
    """One noise level of the synthetic bench (dims errors in metres)."""

    noise_m: float
    recall: float | None
    precision: float | None
    median_dims_error_m: float | None
    p95_dims_error_m: float | None
    max_dims_error_m: float | None
    items: int


class SyntheticReport(BaseModel):
    config: dict[str, Any]
    rows: list[SyntheticRow]


class ItemOutcome(BaseModel):
    """One true item or phantom of a realistic frame (``--per-item``); dims in metres,
    footprint length >= width, then height."""

    frame_seed: int
    outcome: str  # "found", "missed", "not required" (cut by the image border or < 200 px), "phantom"
    kind: str | None = None
    item: int | None = None  # index of the true item in the frame
    detection: int | None = None  # index of the detection
    rests_on: int | None = None  # true support item, if stacked
    visible: float | None = None  # share of the item's silhouette seen
    true_dims_m: tuple[float, float, float] | None = None
    measured_dims_m: tuple[float, float, float] | None = None
    error_m: float | None = None  # largest of the three dims' errors
    mask_iou: float | None = None
    overlaps: dict[int, float] = {}  # phantom: share of its mask on each true item (>= 5 %)


class FrameResult(BaseModel):
    """One realistic frame against its ground truth."""

    tp: int
    required: int
    detections: int
    phantoms: int
    ious: list[float]
    errors: list[float]
    errors_visible: list[float]
    seconds: float
    cpu_seconds: float
    frame_seed: int | None = None
    outcomes: list[ItemOutcome] = []


class RealisticRow(BaseModel):
    """One row of the realistic bench (a condition over ``frames`` frames)."""

    row: str
    frames: int
    items: int
    recall: float | None
    precision: float | None
    phantoms_per_10_frames: float | None
    mean_mask_iou: float | None
    median_dims_error_m: float | None
    p90_dims_error_m: float | None
    visible_items: int
    median_dims_error_visible_m: float | None
    p90_dims_error_visible_m: float | None
    median_seconds: float | None
    median_cpu_seconds: float | None


class RealisticReport(BaseModel):
    config: dict[str, Any]
    rows: list[RealisticRow]
    frames_detail: list[FrameResult] = []


def random_tabletop(n: int, rng: np.random.Generator, region: float = 0.26, gap: float = 0.03) -> list[Solid]:
    """``n`` boxes / upright cylinders, separated by at least ``gap``, in a square region."""
    out: list[Solid] = []
    tries = 0
    while len(out) < n and tries < 5000:
        tries += 1
        cyl = rng.random() < 0.25
        if cyl:
            d = rng.uniform(0.05, 0.09)
            dims = (d, d, rng.uniform(0.06, 0.2))
        else:
            a, b = sorted(rng.uniform(0.05, 0.22, 2), reverse=True)
            dims = (a, b, rng.uniform(0.03, 0.16))
        x, y, yaw = rng.uniform(-region, region), rng.uniform(-region, region), rng.uniform(-1.5, 1.5)
        r = np.hypot(dims[0], dims[1]) / 2
        if all(np.hypot(x - s.x, y - s.y) > r + np.hypot(s.dims[0], s.dims[1]) / 2 + gap for s in out):
            red, green, blue = (int(c) for c in rng.integers(30, 230, 3))
            col = (red, green, blue)
            out.append(Solid(x, y, 0.0 if cyl else yaw, dims, "cylinder" if cyl else "box", col))
    return out


def evaluate_frame(camera: Camera, solids: list[Solid], noise: float, seed: int) -> dict[str, Any]:
    _, depth, seg = render(camera, solids, noise_m=noise, seed=seed)
    plane = fit_plane(camera.backproject(depth).reshape(-1, 3))
    dets, _ = detect(depth, camera, plane=plane)
    T = camera.T_world_camera if camera.T_world_camera is not None else table_frame(plane)
    matched, errors = set(), []
    tp = 0
    for d in dets:
        best, k_best = 0.0, -1
        for k in range(len(solids)):
            iou = mask_iou(d.mask, seg == k)
            if iou > best:
                best, k_best = iou, k
        if best >= 0.5 and k_best not in matched:
            matched.add(k_best)
            tp += 1
            m = measure(world_points(depth, d.mask, camera, T))
            true = solids[k_best].dims
            errors.append(
                max(abs(m.dims[0] - max(true[:2])), abs(m.dims[1] - min(true[:2])), abs(m.dims[2] - true[2]))
            )
    return {"tp": tp, "detections": len(dets), "items": len(solids), "errors": errors}


def run_perception_bench(
    scenes: int = 20,
    items: int = 6,
    noises: tuple[float, ...] = (0.0, 0.001, 0.002, 0.005, 0.01),
    seed: int = 0,
) -> SyntheticReport:
    """Recall, precision and dims error of the depth detector per white-noise level."""
    cam = look_down_camera()
    rng = np.random.default_rng(seed)
    sets = [random_tabletop(items, rng) for _ in range(scenes)]
    rows = []
    for noise in noises:
        tp = det = tot = 0
        errs: list[float] = []
        for k, s in enumerate(sets):
            r = evaluate_frame(cam, s, noise, seed * 1000 + k)
            tp, det, tot = tp + r["tp"], det + r["detections"], tot + r["items"]
            errs += r["errors"]
        rows.append(
            SyntheticRow(
                noise_m=noise,
                recall=tp / tot if tot else None,
                precision=tp / det if det else None,
                median_dims_error_m=statistics.median(errs) if errs else None,
                p95_dims_error_m=float(np.quantile(errs, 0.95)) if errs else None,
                max_dims_error_m=max(errs) if errs else None,
                items=tot,
            )
        )
    camera = "640x480, f=600 px, 0.9 m above the table, looking down"
    return SyntheticReport(
        config={"scenes": scenes, "items": items, "seed": seed, "camera": camera}, rows=rows
    )


def _num(v: float | None) -> str:
    return "-" if v is None else f"{v:.3f}"


def perception_markdown(rep: SyntheticReport, scenes: int, items: int) -> str:
    """The perception report as a markdown table (dims in mm)."""

    def mm(v: float | None) -> str:
        return "-" if v is None else f"{v * 1000:.1f}"

    lines = [
        "| depth noise [mm] | recall | precision | median dims error [mm] | p95 [mm] | max [mm] |",
        "|---|---|---|---|---|---|",
    ]
    for r in rep.rows:
        lines.append(
            f"| {r.noise_m * 1000:.1f} | {_num(r.recall)} | {_num(r.precision)} | "
            f"{mm(r.median_dims_error_m)} | {mm(r.p95_dims_error_m)} | {mm(r.max_dims_error_m)} |"
        )
    return f"{scenes} scenes x {items} items ({rep.config['camera']})\n" + "\n".join(lines) + "\n"


REALISTIC_TILTS = (0.0, 15.0, 30.0, 45.0, 60.0)
REALISTIC_NOISES = ("clean", "low", "realistic", "high")


def noisy_frame(frame: Any, noise: str, seed: int) -> tuple[np.ndarray, np.ndarray, Camera]:
    """The RGB image, depth image (metres) and camera a sensor with noise level ``noise`` gives
    of a realistic frame, as the bench sees it (the same ``seed``, the same pixels)."""
    from ipack.perception.sensor import NOISE_LEVELS, apply_noise

    rng = np.random.default_rng(seed)
    level = NOISE_LEVELS[noise]
    depth = apply_noise(frame.depth, level, rng, frame.dark, frame.shiny)
    rgb = frame.rgb
    if level.k > 0:
        rgb = np.clip(rgb + rng.normal(0, 3.0, rgb.shape), 0, 255).astype(np.uint8)
    cam = Camera(K=frame.camera.K, width=frame.camera.width, height=frame.camera.height, depth_scale=0.001)
    return rgb, depth, cam


#: what every realistic frame shares (the reports' config)
_REALISTIC_SETUP = {
    "camera": "640x480, f = 615 px, 0.8-1.0 m from the table centre, no pose given",
    "default": "tilt 45 deg, realistic noise, cluttered (8-12 items, a touching pair, stacks)",
}


def _dims_error(got: tuple[float, ...], true: tuple[float, ...]) -> float:
    """The largest of the three side errors of a matched item (metres)."""
    return float(max(abs(g - t) for g, t in zip(got, true, strict=True)))


def evaluate_realistic(frame: Any, noise: str, seed: int, per_item: bool = False) -> FrameResult:
    """Run ``perceive`` (no camera pose given: it must find the table itself) on one realistic
    frame with sensor noise; match detections to the true items by mask IoU >= 0.5.
    ``per_item`` also lists each true item's and each phantom's outcome."""
    import time

    from ipack.errors import IpackError
    from ipack.perception.pipeline import perceive

    rgb, depth, cam = noisy_frame(frame, noise, seed)
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        res = perceive(rgb, depth, cam)
        dets, items = res.detections, res.scene.items
    except IpackError:
        dets, items = [], ()
    seconds, cpu = time.perf_counter() - t0, time.process_time() - c0
    from ipack.perception.room import silhouettes

    truth = [frame.seg == k for k in range(len(frame.items))]
    seen = [t.sum() / max(int(s.sum()), 1) for t, s in zip(truth, silhouettes(frame))]
    required = {
        k
        for k, m in enumerate(truth)
        if m.sum() >= 200 and not (m[0].any() or m[-1].any() or m[:, 0].any() or m[:, -1].any())
    }
    pairs = sorted(
        ((mask_iou(d.mask, t), i, k) for i, d in enumerate(dets) for k, t in enumerate(truth) if t.any()),
        reverse=True,
    )
    used_d: set[int] = set()
    used_t: set[int] = set()
    matched: dict[int, tuple[int, float]] = {}
    ious, errors, errors_visible = [], [], []
    for iou, i, k in pairs:
        if iou < 0.5 or i in used_d or k in used_t:
            continue
        used_d.add(i)
        used_t.add(k)
        matched[k] = (i, iou)
        if k in required:
            ious.append(iou)
            got, true = items[i].dims, frame.items[k].dims
            errors.append(_dims_error(got, true))
            if seen[k] >= 0.9:
                errors_visible.append(errors[-1])
    outcomes = _outcomes(frame, seed, dets, items, truth, seen, required, matched) if per_item else []
    return FrameResult(
        tp=len(used_t & required),
        required=len(required),
        detections=len(dets),
        phantoms=len(dets) - len(used_d),
        ious=ious,
        errors=errors,
        errors_visible=errors_visible,
        seconds=seconds,
        cpu_seconds=cpu,
        frame_seed=seed,
        outcomes=outcomes,
    )


def _outcomes(
    frame: Any,
    seed: int,
    dets: Any,
    items: Any,
    truth: list[np.ndarray],
    seen: list[Any],
    required: set[int],
    matched: dict[int, tuple[int, float]],
) -> list[ItemOutcome]:
    """Each true item's outcome (found with its measured dims, missed, not required) and
    each detection matched to no true item (a phantom, with what it overlaps)."""
    out = []
    for k, t in enumerate(frame.items):
        o = ItemOutcome(
            frame_seed=seed,
            outcome="not required" if k not in required else ("found" if k in matched else "missed"),
            kind=t.kind,
            item=k,
            rests_on=t.on,
            visible=round(float(seen[k]), 3),
            true_dims_m=tuple(float(v) for v in t.dims),
        )
        if k in matched:
            i, iou = matched[k]
            got = items[i].dims
            o.detection = i
            o.mask_iou = round(float(iou), 3)
            o.measured_dims_m = (float(got[0]), float(got[1]), float(got[2]))
            o.error_m = _dims_error(got, t.dims)
        out.append(o)
    hit = {i for i, _ in matched.values()}
    for i, d in enumerate(dets):
        if i in hit:
            continue
        area = max(int(d.mask.sum()), 1)
        overlaps = {
            k: round(float((d.mask & m).sum()) / area, 3)
            for k, m in enumerate(truth)
            if (d.mask & m).sum() > 0.05 * area
        }
        got = items[i].dims
        out.append(
            ItemOutcome(
                frame_seed=seed,
                outcome="phantom",
                detection=i,
                measured_dims_m=(float(got[0]), float(got[1]), float(got[2])),
                overlaps=overlaps,
            )
        )
    return out


def _row(label: str, results: list[FrameResult]) -> RealisticRow:
    tp = sum(r.tp for r in results)
    req = sum(r.required for r in results)
    det = sum(r.detections for r in results)
    ph = sum(r.phantoms for r in results)
    errs = [e for r in results for e in r.errors]
    vis = [e for r in results for e in r.errors_visible]
    ious = [e for r in results for e in r.ious]
    return RealisticRow(
        row=label,
        frames=len(results),
        items=req,
        recall=tp / req if req else None,
        precision=(det - ph) / det if det else None,
        phantoms_per_10_frames=10 * ph / len(results) if results else None,
        mean_mask_iou=float(np.mean(ious)) if ious else None,
        median_dims_error_m=statistics.median(errs) if errs else None,
        p90_dims_error_m=float(np.quantile(errs, 0.9)) if errs else None,
        visible_items=len(vis),
        median_dims_error_visible_m=statistics.median(vis) if vis else None,
        p90_dims_error_visible_m=float(np.quantile(vis, 0.9)) if vis else None,
        median_seconds=statistics.median(r.seconds for r in results) if results else None,
        median_cpu_seconds=statistics.median(r.cpu_seconds for r in results) if results else None,
    )


def run_realistic_bench(frames: int = 10, seed: int = 0) -> RealisticReport:
    """Recall, phantoms, mask IoU, dims error and time per frame on PyBullet-rendered rooms,
    one factor at a time around 45 degrees / realistic noise / clutter: by tilt, by noise
    level, by clutter."""
    from ipack.perception.room import realistic_frame

    cache: dict[tuple[float, bool, str], list[FrameResult]] = {}

    def cell(tilt: float, clutter: bool, noise: str) -> list[FrameResult]:
        key = (tilt, clutter, noise)
        if key not in cache:
            out = []
            for i in range(frames):
                fr = rendered.get((tilt, clutter, i)) or realistic_frame(seed * 1000 + i, tilt, clutter)
                rendered[(tilt, clutter, i)] = fr
                out.append(evaluate_realistic(fr, noise, seed * 1000 + i))
            cache[key] = out
        return cache[key]

    rendered: dict[tuple[float, bool, int], Any] = {}
    rows = [_row(f"tilt {t:.0f} deg", cell(t, True, "realistic")) for t in REALISTIC_TILTS]
    rows += [_row(f"noise {n}", cell(45.0, True, n)) for n in REALISTIC_NOISES]
    rows += [_row(f"clutter {c}", cell(45.0, c == "cluttered", "realistic")) for c in ("sparse", "cluttered")]
    config = {
        "frames": frames,
        "seed": seed,
        "frame_seeds": f"{seed * 1000}..{seed * 1000 + frames - 1}",
        **_REALISTIC_SETUP,
    }
    return RealisticReport(config=config, rows=rows)


def run_realistic_seeds(frames: int, seeds: list[int], per_item: bool = False) -> RealisticReport:
    """The default cell only (45 degrees, realistic noise, cluttered), a row per bench seed
    (frame seeds ``seed * 1000 ...``) and one over all of them; ``per_item`` keeps every
    frame's item outcomes in ``frames_detail``."""
    from ipack.perception.room import realistic_frame

    per_seed: list[tuple[int, list[FrameResult]]] = []
    for seed in seeds:
        results = []
        for i in range(frames):
            fs = seed * 1000 + i
            results.append(evaluate_realistic(realistic_frame(fs, 45.0, True), "realistic", fs, per_item))
        per_seed.append((seed, results))
    rows = [_row(f"seed {seed}", results) for seed, results in per_seed]
    if len(per_seed) > 1:
        rows.append(_row("all seeds", [r for _, results in per_seed for r in results]))
    config = {
        "frames": frames,
        "seeds": seeds,
        **_REALISTIC_SETUP,
    }
    detail = [r for _, results in per_seed for r in results] if per_item else []
    return RealisticReport(config=config, rows=rows, frames_detail=detail)


def outcomes_markdown(rep: RealisticReport) -> str:
    """Every found item's error, every miss and every phantom of a ``--per-item`` run (mm),
    worst errors first."""

    def mm(d: tuple[float, float, float] | None) -> str:
        return "-" if d is None else " x ".join(f"{1000 * v:.0f}" for v in d)

    rows = [o for r in rep.frames_detail for o in r.outcomes if o.outcome != "not required"]
    rows.sort(key=lambda o: (o.outcome != "phantom", o.outcome != "missed", -(o.error_m or 0.0)))
    lines = [
        "| frame | outcome | item | kind | visible | true dims [mm] | measured [mm] | error [mm] | "
        "on / overlaps |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for o in rows:
        where = (
            ", ".join(f"item {k}: {v:.0%}" for k, v in o.overlaps.items())
            if o.outcome == "phantom"
            else ("-" if o.rests_on is None else f"on item {o.rests_on}")
        )
        lines.append(
            f"| {o.frame_seed} | {o.outcome} | {'-' if o.item is None else o.item} | {o.kind or '-'} | "
            f"{'-' if o.visible is None else f'{o.visible:.0%}'} | {mm(o.true_dims_m)} | "
            f"{mm(o.measured_dims_m)} | {'-' if o.error_m is None else f'{1000 * o.error_m:.1f}'} | {where} |"
        )
    return "\n".join(lines) + "\n"


def realistic_markdown(rep: RealisticReport) -> str:
    """The realistic bench as a markdown table (dims error and times in mm and s)."""

    def f(v: float | None, k: float = 1.0, d: int = 1) -> str:
        return "-" if v is None else f"{v * k:.{d}f}"

    lines = [
        "| row | frames | items | recall | precision | phantoms / 10 frames | mask IoU | "
        "dims error median / p90 [mm] | same, items >= 90 % visible [mm] | s / frame (wall) | "
        "s / frame (CPU) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rep.rows:
        lines.append(
            f"| {r.row} | {r.frames} | {r.items} | {f(r.recall, d=3)} | {f(r.precision, d=3)} | "
            f"{f(r.phantoms_per_10_frames)} | {f(r.mean_mask_iou, d=3)} | "
            f"{f(r.median_dims_error_m, 1000)} / {f(r.p90_dims_error_m, 1000)} | "
            f"{f(r.median_dims_error_visible_m, 1000)} / {f(r.p90_dims_error_visible_m, 1000)} "
            f"({r.visible_items}) | {f(r.median_seconds, d=2)} | {f(r.median_cpu_seconds, d=2)} |"
        )
    c = rep.config
    head = (
        f"{c['camera']}; {c['default']} only, a row per seed"
        if "seeds" in c
        else f"{c['camera']}; rows vary one factor around: {c['default']}"
    )
    return head + "\n" + "\n".join(lines) + "\n"
