"""The room around the table for realistic frames, the camera, and rendering in PyBullet
(TinyRenderer, headless) with per-pixel ground truth."""

from __future__ import annotations

from typing import Any

import numpy as np

from ipack.errors import MissingDependencyError
from ipack.perception.camera import Camera
from ipack.perception.realistic import TABLE_TOP, Frame, Part, TrueItem, _yaw_q, tabletop_items

FLOOR, WOOD, GREY, DARK = (120, 100, 80), (170, 130, 90), (150, 150, 155), (40, 40, 45)


def _box(x: float, y: float, z: float, l: float, w: float, h: float, yaw: float = 0.0) -> Part:
    return Part("box", (l / 2, w / 2, h / 2), (x, y, z + h / 2), _yaw_q(yaw))


def room(rng: np.random.Generator, half: tuple[float, float]) -> list[tuple[Part, tuple[int, int, int]]]:
    """Floor, the table (top at TABLE_TOP, legs), a second table, a chair, a cabinet, a robot
    base on a pedestal and an open container on a stand."""
    hx, hy = half
    out = [(_box(0, 0, -0.01, 8, 8, 0.01), FLOOR), (_box(0, 0, TABLE_TOP - 0.03, 2 * hx, 2 * hy, 0.03), WOOD)]
    for sx in (-1, 1):
        for sy in (-1, 1):
            out.append((_box(sx * (hx - 0.04), sy * (hy - 0.04), 0, 0.04, 0.04, TABLE_TOP - 0.03), WOOD))
    d2 = rng.uniform(0.3, 0.7)  # a second table beyond, about as high
    h2 = TABLE_TOP + rng.uniform(-0.05, 0.05)
    out.append((_box(hx + d2 + 0.5, rng.uniform(-0.3, 0.3), h2 - 0.03, 1.0, 1.4, 0.03), GREY))
    out.append((_box(hx + d2 + 0.5, 0, 0, 0.9, 0.06, h2 - 0.03), GREY))
    cx = rng.uniform(-hx, hx)  # a chair at the far side
    out += [
        (_box(cx, hy + 0.35, 0.43, 0.42, 0.42, 0.04), DARK),
        (_box(cx, hy + 0.54, 0.47, 0.42, 0.04, 0.45), DARK),
    ]
    out.append((_box(cx, hy + 0.35, 0, 0.06, 0.06, 0.43), DARK))
    out.append((_box(-hx - 0.6, rng.uniform(-0.5, 0.5), 0, 0.45, 0.9, 1.1), (200, 200, 195)))  # cabinet
    ry = rng.choice([-1, 1]) * (hy + 0.12)  # robot base beside the table, rising from the floor
    out.append((Part("cylinder", (0.1, 0.95), (rng.uniform(-0.2, 0.2), ry, 0.475)), (230, 230, 230)))
    out.append((_box(0, ry - np.sign(ry) * 0.05, 0.95, 0.12, 0.12, 0.25), (230, 230, 230)))
    out.append((_box(hx + 0.3, -np.sign(ry) * (hy - 0.1), 0, 0.3, 0.3, 0.55), GREY))  # stand
    w, L, W, H = 0.008, 0.42, 0.32, 0.22
    cx, cy, z = hx + 0.3, -np.sign(ry) * (hy - 0.1), 0.55
    out += [
        (_box(cx, cy, z, L, W, w), (170, 140, 90)),
        (_box(cx - L / 2, cy, z, w, W, H), (170, 140, 90)),
        (_box(cx + L / 2, cy, z, w, W, H), (170, 140, 90)),
        (_box(cx, cy - W / 2, z, L, w, H), (170, 140, 90)),
        (_box(cx, cy + W / 2, z, L, w, H), (170, 140, 90)),
    ]
    return out


def tilted_camera(rng: np.random.Generator, tilt_deg: float, width: int = 640, height: int = 480) -> Camera:
    """A D435-like colour-aligned camera (f = 615 px) about 0.8-1.0 m from the table centre,
    tilted ``tilt_deg`` from looking straight down, from a random azimuth."""
    f = 615.0
    K = np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1.0]])
    dist, az, t = rng.uniform(0.8, 1.0), rng.uniform(-np.pi, np.pi), np.radians(tilt_deg)
    target = np.array([rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), TABLE_TOP])
    eye = target + dist * np.array([np.sin(t) * np.cos(az), np.sin(t) * np.sin(az), np.cos(t)])
    z = (target - eye) / np.linalg.norm(target - eye)
    hint = np.array([np.cos(az + np.pi), np.sin(az + np.pi), 0.0]) if t > 1e-3 else np.array([1.0, 0, 0])
    x = np.cross(z, hint)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    if y @ np.array([0, 0, 1.0]) > 0 and t > 1e-3:  # image down = world down
        x, y = -x, -y
    T = np.eye(4)
    T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, eye
    return Camera(K=K, width=width, height=height, depth_scale=0.001, T_world_camera=T)


def _body(p: Any, part: Part, colour: tuple[int, int, int]) -> int:
    rgba = [c / 255 for c in colour] + [1.0]
    if part.shape == "box":
        vs = p.createVisualShape(p.GEOM_BOX, halfExtents=list(part.size), rgbaColor=rgba)
    elif part.shape == "cylinder":
        vs = p.createVisualShape(p.GEOM_CYLINDER, radius=part.size[0], length=part.size[1], rgbaColor=rgba)
    else:
        vs = p.createVisualShape(p.GEOM_SPHERE, radius=part.size[0], rgbaColor=rgba)
    return p.createMultiBody(
        baseMass=0, baseVisualShapeIndex=vs, basePosition=part.pos, baseOrientation=part.quat
    )


def _quiet_client(factory: Any, mode: int) -> Any:
    """A PyBullet client, without the 'argv[0]=' line it prints on stdout when connecting."""
    import os
    import sys

    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            return factory(connection_mode=mode)
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def render_frame(
    camera: Camera, items: list[TrueItem], scenery: list[tuple[Part, tuple[int, int, int]]]
) -> Frame:
    """Render colour, exact depth and item segmentation with PyBullet's TinyRenderer."""
    try:
        import pybullet as pb
        from pybullet_utils.bullet_client import BulletClient
    except ImportError:
        raise MissingDependencyError("pybullet", "sim", "realistic perception frames") from None
    p = _quiet_client(BulletClient, pb.DIRECT)
    try:
        owner: dict[int, int] = {}
        for part, col in scenery:
            owner[_body(p, part, col)] = -1
        for k, it in enumerate(items):
            for part in it.parts:
                owner[_body(p, part, it.colour)] = k
        T, K = camera.T_world_camera, camera.K
        assert T is not None
        eye, fwd, down = T[:3, 3], T[:3, 2], T[:3, 1]
        near, far = 0.05, 4.0
        view = p.computeViewMatrix(list(eye), list(eye + fwd), list(-down))
        fov = float(np.degrees(2 * np.arctan(camera.height / 2 / K[1, 1])))
        proj = p.computeProjectionMatrixFOV(fov, camera.width / camera.height, near, far)
        _, _, rgba, zbuf, seg = p.getCameraImage(
            camera.width, camera.height, view, proj, renderer=pb.ER_TINY_RENDERER
        )
    finally:
        p.disconnect()
    H, W = camera.height, camera.width
    rgb = np.reshape(np.asarray(rgba, np.uint8), (H, W, 4))[..., :3].copy()
    zb = np.reshape(np.asarray(zbuf, float), (H, W))
    depth = far * near / (far - (far - near) * zb)
    depth[zb >= 0.9999] = 0.0
    seg = np.reshape(np.asarray(seg), (H, W))
    lut = np.full(max(owner) + 2, -1)
    for body, k in owner.items():
        lut[body] = k
    seg_items = np.where(seg >= 0, lut[np.clip(seg, 0, len(lut) - 1)], -1)
    dark_cols = np.array([sum(it.colour) < 200 for it in items] + [False])
    shiny_cols = np.array([it.shiny for it in items] + [False])
    idx = np.where(seg_items >= 0, seg_items, len(items))
    dark = dark_cols[idx] | (rgb.sum(axis=-1) < 120)
    return Frame(
        rgb=rgb, depth=depth, seg=seg_items, items=items, camera=camera, dark=dark, shiny=shiny_cols[idx]
    )


def realistic_frame(seed: int, tilt_deg: float, clutter: bool) -> Frame:
    """One seeded frame: a room, 4-6 separate items (or 8-12 with clusters), a tilted camera."""
    rng = np.random.default_rng(seed)
    half = (rng.uniform(0.4, 0.6), rng.uniform(0.3, 0.4))
    n = int(rng.integers(8, 13)) if clutter else int(rng.integers(4, 7))
    items = tabletop_items(rng, n, clutter, half)
    cam = tilted_camera(rng, tilt_deg)
    fr = render_frame(cam, items, room(rng, half))
    fr.meta = {"seed": seed, "tilt_deg": tilt_deg, "clutter": clutter}
    return fr


def _quat_matrix(q: tuple[float, ...]) -> np.ndarray:
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _surface_samples(part: Part) -> np.ndarray:
    """Points whose convex hull is the part (box corners, cylinder rims, a sphere's points)."""
    if part.shape == "box":
        h = np.array(part.size)
        local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    elif part.shape == "cylinder":
        r, length = part.size
        a = np.linspace(0, 2 * np.pi, 48, endpoint=False)
        ring = np.stack([r * np.cos(a), r * np.sin(a)], 1)
        local = np.concatenate([np.c_[ring, np.full(48, -length / 2)], np.c_[ring, np.full(48, length / 2)]])
    else:
        k = np.arange(200) + 0.5
        phi, th = np.arccos(1 - 2 * k / 200), np.pi * (1 + 5**0.5) * k
        local = part.size[0] * np.stack([np.cos(th) * np.sin(phi), np.sin(th) * np.sin(phi), np.cos(phi)], 1)
    return local @ _quat_matrix(part.quat).T + np.array(part.pos)


def silhouettes(frame: Frame) -> list[np.ndarray]:
    """Each item's unoccluded image silhouette (projected convex hulls of its parts)."""
    from PIL import Image, ImageDraw
    from scipy.spatial import ConvexHull

    cam, T = frame.camera, frame.camera.T_world_camera
    assert T is not None
    out = []
    for it in frame.items:
        canvas = Image.new("L", (cam.width, cam.height), 0)
        draw = ImageDraw.Draw(canvas)
        for part in it.parts:
            pc = (_surface_samples(part) - T[:3, 3]) @ T[:3, :3]
            if (pc[:, 2] <= 0.01).any():
                continue
            uv = cam.project(pc)
            hull = uv[ConvexHull(uv).vertices]
            draw.polygon([(float(u), float(v)) for u, v in hull], fill=1)
        out.append(np.asarray(canvas) > 0)
    return out
