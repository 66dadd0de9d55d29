"""The simulated world (PyBullet, headless DIRECT by default): a table whose top is z = 0, the
robot, items as rigid primitives with mass and friction, open containers with walls, and an
RGB-D camera above the table (CPU renderer). Scene and robot are kept apart from the task."""

from __future__ import annotations

import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from ipack.errors import MissingDependencyError
from ipack.execute.motion import Shape, _Client
from ipack.execute.robot import Panda
from ipack.model import Container, Item
from ipack.perception.camera import Camera

WALL = 0.005  # container wall thickness (m)


@dataclass
class ItemBody:
    item: Item
    body: int
    geom: str
    dims: tuple[float, float, float]  # as simulated: l, w along yaw; h vertical


@dataclass
class ContainerBody:
    container: Container
    origin: np.ndarray  # world position of the container frame (inner floor min corner)
    bodies: list[int]


class SimWorld:
    """One PyBullet world; ``p`` is the pybullet API bound to its client."""

    def __init__(self, gui: bool = False, timestep: float = 1 / 240):
        try:
            import pybullet as pb
        except ImportError:
            raise MissingDependencyError("pybullet", "sim", "the simulation") from None
        self.pb = pb
        self.cid = pb.connect(pb.GUI if gui else pb.DIRECT)
        self.p = _Client(pb, self.cid)
        self.p.setGravity(0, 0, -9.81)
        self.p.setTimeStep(timestep)
        self.timestep = timestep
        col = self.p.createCollisionShape(pb.GEOM_BOX, halfExtents=[0.6, 0.8, 0.02])
        vis = self.p.createVisualShape(
            pb.GEOM_BOX, halfExtents=[0.6, 0.8, 0.02], rgbaColor=[0.75, 0.7, 0.6, 1]
        )
        self.table = self.p.createMultiBody(0, col, vis, basePosition=[0.45, 0.0, -0.02])
        self.p.changeDynamics(self.table, -1, lateralFriction=0.8)
        self.robot = Panda(self.p, base=(-0.05, 0.0, 0.0))
        self.items: dict[str, ItemBody] = {}
        self.containers: dict[str, ContainerBody] = {}
        self.walls: dict[str, list] = {}  # container id -> [(centre, half extents)]
        self.time = 0.0
        self._cam: tuple | None = None  # (width, height, fov, eye, target, up) of ``camera``

    def close(self) -> None:
        self.pb.disconnect(self.cid)

    def add_item(
        self, item: Item, geom: str, x: float, y: float, yaw: float, friction: float = 1.0
    ) -> ItemBody:
        """An item resting on the table at (x, y) with its long side along ``yaw``."""
        pb, p = self.pb, self.p
        L, W, H = item.dims
        h = zlib.crc32(item.id.encode())  # stable across processes, unlike hash()
        colour = [0.3 + 0.6 * ((h >> s) % 97) / 97 for s in (0, 7, 14)] + [1]
        if geom == "cylinder":
            col = p.createCollisionShape(pb.GEOM_CYLINDER, radius=L / 2, height=H)
            vis = p.createVisualShape(pb.GEOM_CYLINDER, radius=L / 2, length=H, rgbaColor=colour)
        elif geom == "sphere":
            col = p.createCollisionShape(pb.GEOM_SPHERE, radius=L / 2)
            vis = p.createVisualShape(pb.GEOM_SPHERE, radius=L / 2, rgbaColor=colour)
        else:
            col = p.createCollisionShape(pb.GEOM_BOX, halfExtents=[L / 2, W / 2, H / 2])
            vis = p.createVisualShape(pb.GEOM_BOX, halfExtents=[L / 2, W / 2, H / 2], rgbaColor=colour)
        body = p.createMultiBody(
            item.mass or 0.2,
            col,
            vis,
            basePosition=[x, y, H / 2 + 1e-4],
            baseOrientation=p.getQuaternionFromEuler([0, 0, yaw]),
        )
        p.changeDynamics(
            body,
            -1,
            lateralFriction=friction,
            spinningFriction=0.002,
            rollingFriction=0.0005 if geom == "sphere" else 0.0,
        )
        ib = ItemBody(item, body, geom, (L, W, H))
        self.items[item.id] = ib
        return ib

    def add_container(self, c: Container, centre: tuple[float, float]) -> ContainerBody:
        """An open box whose inner floor is at z = 0 (walls sit on the table)."""
        pb, p = self.pb, self.p
        L, W, H = c.dims
        ox, oy = centre[0] - L / 2, centre[1] - W / 2
        t = WALL / 2
        parts = [
            ((centre[0], centre[1], -t), (L / 2 + WALL, W / 2 + WALL, t)),
            ((ox - t, centre[1], H / 2), (t, W / 2 + WALL, H / 2)),
            ((ox + L + t, centre[1], H / 2), (t, W / 2 + WALL, H / 2)),
            ((centre[0], oy - t, H / 2), (L / 2, t, H / 2)),
            ((centre[0], oy + W + t, H / 2), (L / 2, t, H / 2)),
        ]
        bodies = []
        for pos, half in parts[1:]:
            col = p.createCollisionShape(pb.GEOM_BOX, halfExtents=half)
            vis = p.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=[0.6, 0.45, 0.3, 1])
            b = p.createMultiBody(0, col, vis, basePosition=pos)
            p.changeDynamics(b, -1, lateralFriction=0.6)
            bodies.append(b)
        cb = ContainerBody(c, np.array([ox, oy, 0.0]), bodies)
        self.containers[c.id] = cb
        self.walls[c.id] = parts[1:]
        return cb

    def step(self, n: int = 1, monitor: Any = None) -> None:
        for _ in range(n):
            self.p.stepSimulation()
            self.time += self.timestep
            if monitor is not None:
                monitor(self)

    def body_name(self, body: int) -> str:
        """The item id or container id (or 'table', or the number) of a PyBullet body."""
        for iid, ib in self.items.items():
            if ib.body == body:
                return iid
        for cid, cb in self.containers.items():
            if body in cb.bodies:
                return cid
        return "table" if body == getattr(self, "table", None) else str(body)

    def pose(self, item_id: str) -> tuple[np.ndarray, np.ndarray]:
        pos, quat = self.p.getBasePositionAndOrientation(self.items[item_id].body)
        return np.array(pos), np.array(quat)

    def shapes(self) -> list[Shape]:
        """Every obstacle and item as a collision shape for the planner's copy."""
        out = [Shape("table", "box", (1.2, 1.6, 0.04), (0.45, 0.0, -0.02), (0, 0, 0, 1))]
        for cid, parts in self.walls.items():
            for k, (pos, half) in enumerate(parts):
                out.append(Shape(f"{cid}:wall{k}", "box", tuple(2 * h for h in half), pos, (0, 0, 0, 1)))
        for iid, ib in self.items.items():
            pos, quat = self.pose(iid)
            out.append(Shape(iid, ib.geom, ib.dims, tuple(pos), tuple(quat)))
        return out

    # -- camera -------------------------------------------------------------------------
    def camera(
        self,
        width: int = 640,
        height: int = 480,
        fov_deg: float = 60.0,
        eye: tuple[float, float, float] = (0.45, 0.0, 1.05),
        target: tuple[float, float, float] = (0.45, 0.0, 0.0),
    ) -> Camera:
        """A pinhole camera looking down at the table (OpenCV frame; T_world_camera set)."""
        f = height / 2 / np.tan(np.radians(fov_deg) / 2)
        K = np.array([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1.0]])
        z = np.array(target) - np.array(eye)
        z /= np.linalg.norm(z)
        up = np.array([1.0, 0.0, 0.0])  # image up = world +x (away from the robot)
        x = np.cross(z, up)
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        T = np.eye(4)
        T[:3, 0], T[:3, 1], T[:3, 2], T[:3, 3] = x, y, z, eye
        self._cam = (width, height, fov_deg, eye, target, -y)
        return Camera(K=K, width=width, height=height, depth_scale=0.0001, T_world_camera=T)

    def render(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rgb uint8, depth metres along the optical axis, segmentation body ids) of the
        camera set up last by ``camera``."""
        if self._cam is None:
            raise RuntimeError("no camera: call SimWorld.camera() before rendering")
        width, height, fov, eye, target, up = self._cam
        near, far = 0.05, 3.0
        view = self.p.computeViewMatrix(eye, target, list(up))
        proj = self.p.computeProjectionMatrixFOV(fov, width / height, near, far)
        _, _, rgba, zbuf, seg = self.p.getCameraImage(
            width, height, view, proj, renderer=self.pb.ER_TINY_RENDERER
        )
        rgba = np.reshape(rgba, (height, width, 4)).astype(np.uint8)
        zbuf = np.reshape(zbuf, (height, width))
        depth = far * near / (far - (far - near) * zbuf)
        return rgba[..., :3].copy(), depth, np.reshape(seg, (height, width))
