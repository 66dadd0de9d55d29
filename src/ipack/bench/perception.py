"""``ipack bench perception``: item recall/precision and dims error of the ``depth`` detector
over seeded synthetic tabletop scenes, against depth noise."""

from __future__ import annotations

import statistics
from typing import Any

import numpy as np

from ipack.perception.camera import Camera
from ipack.perception.depth_backend import detect, fit_plane, table_frame
from ipack.perception.geometry import measure, world_points
from ipack.perception.synthetic import Solid, look_down_camera, render
from ipack.perception.tracking import mask_iou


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
            col = tuple(int(c) for c in rng.integers(30, 230, 3))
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
) -> dict[str, Any]:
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
            {
                "noise_m": noise,
                "recall": tp / tot if tot else None,
                "precision": tp / det if det else None,
                "median_dims_error_m": statistics.median(errs) if errs else None,
                "p95_dims_error_m": float(np.quantile(errs, 0.95)) if errs else None,
                "max_dims_error_m": max(errs) if errs else None,
                "items": tot,
            }
        )
    return {
        "config": {
            "scenes": scenes,
            "items": items,
            "seed": seed,
            "camera": "640x480, f=600 px, 0.9 m above the table, looking down",
        },
        "rows": rows,
    }


def perception_markdown(rep: dict[str, Any], scenes: int, items: int) -> str:
    """The perception report as a markdown table (dims in mm)."""

    def mm(v: float | None) -> str:
        return "-" if v is None else f"{v * 1000:.1f}"

    lines = [
        "| depth noise [mm] | recall | precision | median dims error [mm] | p95 [mm] | max [mm] |",
        "|---|---|---|---|---|---|",
    ]
    for r in rep["rows"]:
        lines.append(
            f"| {r['noise_m'] * 1000:.1f} | {r['recall']:.3f} | {r['precision']:.3f} | "
            f"{mm(r['median_dims_error_m'])} | {mm(r['p95_dims_error_m'])} | "
            f"{mm(r['max_dims_error_m'])} |"
        )
    return f"{scenes} scenes x {items} items ({rep['config']['camera']})\n" + "\n".join(lines) + "\n"
