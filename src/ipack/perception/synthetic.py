"""Synthetic tabletop RGB-D frames with exact ground truth (numpy ray casting): boxes and
upright cylinders on a table plane z = 0 seen by a pinhole camera. For tests and benchmarks."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ipack.perception.camera import Camera


@dataclass(frozen=True)
class Solid:
    """A box (dims l, w, h along its yawed x, y and world z) or an upright cylinder
    (dims = diameter, diameter, height) resting on the table at (x, y)."""

    x: float
    y: float
    yaw: float
    dims: tuple[float, float, float]
    shape: str = "box"
    colour: tuple[int, int, int] = (200, 60, 60)


def look_down_camera(
    width: int = 640,
    height: int = 480,
    f: float = 600.0,
    z: float = 0.9,
    x: float = 0.0,
    y: float = 0.0,
    tilt_deg: float = 0.0,
) -> Camera:
    """A camera at height ``z`` above (x, y) looking down (optionally tilted about x)."""
    K = np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1.0]])
    t = np.radians(tilt_deg)
    # camera z forward = world -z; camera x = world x; camera y = world -y (then tilt)
    R = np.array([[1, 0, 0], [0, -1, 0], [0, 0, -1.0]])
    Rt = np.array([[1, 0, 0], [0, np.cos(t), -np.sin(t)], [0, np.sin(t), np.cos(t)]])
    T = np.eye(4)
    T[:3, :3] = Rt @ R
    T[:3, 3] = (x, y, z)
    return Camera(K=K, width=width, height=height, depth_scale=0.0001, T_world_camera=T)


def render(
    camera: Camera, solids: list[Solid], table_half: float = 0.6, noise_m: float = 0.0, seed: int = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rgb uint8 HxWx3, depth metres HxW, segmentation int HxW: -1 table/none, k = solid k)."""
    assert camera.T_world_camera is not None
    R, o = camera.T_world_camera[:3, :3], camera.T_world_camera[:3, 3]
    d_cam = camera.rays()
    d = d_cam @ R.T  # world directions; parameter t equals camera-frame depth
    H, W = camera.height, camera.width
    best = np.full((H, W), np.inf)
    seg = np.full((H, W), -1, dtype=int)
    rgb = np.zeros((H, W, 3), dtype=float)
    normal_shade = np.ones((H, W))
    with np.errstate(divide="ignore", invalid="ignore"):
        t_table = -o[2] / d[..., 2]
    hit = (t_table > 0) & np.isfinite(t_table)
    px, py = o[0] + t_table * d[..., 0], o[1] + t_table * d[..., 1]
    hit &= (np.abs(px) <= table_half) & (np.abs(py) <= table_half)
    best[hit] = t_table[hit]
    checker = (np.floor(px * 20) + np.floor(py * 20)) % 2 == 0
    rgb[hit] = np.where(checker[hit, None], 175.0, 160.0)
    for k, s in enumerate(solids):
        c, sn = np.cos(-s.yaw), np.sin(-s.yaw)
        ol = np.array([c * (o[0] - s.x) - sn * (o[1] - s.y), sn * (o[0] - s.x) + c * (o[1] - s.y), o[2]])
        dl = np.stack([c * d[..., 0] - sn * d[..., 1], sn * d[..., 0] + c * d[..., 1], d[..., 2]], axis=-1)
        L, Wd, Hh = s.dims
        if s.shape == "cylinder":
            r = L / 2
            a = dl[..., 0] ** 2 + dl[..., 1] ** 2
            b = 2 * (ol[0] * dl[..., 0] + ol[1] * dl[..., 1])
            cc = ol[0] ** 2 + ol[1] ** 2 - r * r
            disc = b * b - 4 * a * cc
            with np.errstate(invalid="ignore", divide="ignore"):
                t_side = (-b - np.sqrt(disc)) / (2 * a)
                t_top = (Hh - ol[2]) / dl[..., 2]
            z_side = ol[2] + t_side * dl[..., 2]
            side_ok = (disc >= 0) & (t_side > 0) & (z_side >= 0) & (z_side <= Hh)
            tx, ty = ol[0] + t_top * dl[..., 0], ol[1] + t_top * dl[..., 1]
            top_ok = (t_top > 0) & (tx**2 + ty**2 <= r * r)
            t = np.where(top_ok, t_top, np.where(side_ok, t_side, np.inf))
            shade = np.where(top_ok, 1.0, 0.75)
        else:
            lo, hi = np.array([-L / 2, -Wd / 2, 0.0]), np.array([L / 2, Wd / 2, Hh])
            with np.errstate(divide="ignore", invalid="ignore"):
                t1 = (lo - ol) / dl
                t2 = (hi - ol) / dl
            tmin = np.nanmax(np.minimum(t1, t2), axis=-1)
            tmax = np.nanmin(np.maximum(t1, t2), axis=-1)
            ok = (tmax >= tmin) & (tmin > 0)
            t = np.where(ok, tmin, np.inf)
            zhit = ol[2] + t * dl[..., 2]
            shade = np.where(np.abs(zhit - Hh) < 1e-6, 1.0, 0.75)
        closer = t < best
        best[closer] = t[closer]
        seg[closer] = k
        rgb[closer] = np.array(s.colour, dtype=float)
        normal_shade[closer] = shade[closer]
    rgb = np.clip(rgb * normal_shade[..., None], 0, 255).astype(np.uint8)
    depth = np.where(np.isfinite(best), best, 0.0)
    if noise_m > 0:
        rng = np.random.default_rng(seed)
        depth = np.where(depth > 0, depth + rng.normal(0, noise_m, depth.shape), 0.0)
    return rgb, depth, seg
