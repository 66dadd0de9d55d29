"""Physics check: rebuild a plan in PyBullet with the items' real shapes and masses inside the
container walls, let it settle, and report every item that moves or tips.

Shapes (``Item.resolved_shape``, as placed): boxes, irregular items and bags are boxes of their
placed extents; cylinders are (elliptic) cylinders along their recorded axis; round items are
ellipsoids inside their box. Each item starts where the plan puts it (bottom on its support),
the container is a static floor with four walls. Needs the ``sim`` extra (pybullet).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ipack.errors import MissingDependencyError
from ipack.model import Item, Placement, Plan, Scene, Shape

#: an item that moves further (metres) or tips more (degrees) than this does not stand
MOVE_TOL = 0.02
TILT_TOL_DEG = 20.0
SETTLE_S = 2.0
STEP_HZ = 240
#: mass of items without one: their volume at this density (kg/m^3), within the bounds (kg)
DEFAULT_DENSITY = 400.0
MASS_BOUNDS = (0.02, 5.0)
FRICTION = 0.5  # cardboard, plastic and fruit skin on cardboard
ROLLING_FRICTION = 0.0005  # metres: rolling resistance of fruit skin or a can on cardboard
WALL = 0.02  # wall thickness, metres
#: Bullet's collision margin around a convex mesh (metres): the contact surface lies this far
#: outside the vertices, so meshes are built this much smaller than the item (boxes keep
#: their margin inside). Without it every can and fruit starts 1 mm into the floor and into a
#: neighbour 1 mm away (the grid's rounding gap), and the first contacts push it.
MESH_MARGIN = 0.001
_SEGMENTS = 24


@dataclass(frozen=True)
class Mover:
    """One item that did not stand: how far its centre moved and how far it tipped."""

    item_id: str
    moved_m: float
    tilt_deg: float

    def describe(self) -> str:
        return f"item '{self.item_id}' moved {100 * self.moved_m:.1f} cm and tipped {self.tilt_deg:.0f} deg"


@dataclass
class PhysicsReport:
    """Result of a settle: ``ok`` when no item moved or tipped beyond the tolerances."""

    items: int
    movers: list[Mover] = field(default_factory=list)
    seconds: float = SETTLE_S
    moved: dict[str, tuple[float, float]] = field(default_factory=dict)  # id -> (m, deg)

    @property
    def ok(self) -> bool:
        return not self.movers

    def summary(self) -> str:
        """One line: 'stands' or the movers."""
        if self.ok:
            return f"all {self.items} items stand after {self.seconds:g} s"
        return "; ".join(m.describe() for m in self.movers)


def _pybullet() -> Any:
    try:
        import pybullet
    except ImportError:
        raise MissingDependencyError("pybullet", "sim", "the physics check") from None
    return pybullet


def item_mass(item: Item) -> float:
    """The item's mass, else its volume at DEFAULT_DENSITY (kg, within MASS_BOUNDS)."""
    if item.mass is not None and item.mass > 0:
        return item.mass
    return float(np.clip(item.effective_volume * DEFAULT_DENSITY, *MASS_BOUNDS))


def cylinder_vertices(dims: tuple[float, float, float], axis: int) -> list[tuple[float, float, float]]:
    """Vertices of a cylinder with elliptic cross-section filling ``dims`` along ``axis``."""
    others = [a for a in range(3) if a != axis]
    out = []
    for k in range(_SEGMENTS):
        t = 2 * math.pi * k / _SEGMENTS
        for end in (-0.5, 0.5):
            v = [0.0, 0.0, 0.0]
            v[axis] = end * dims[axis]
            v[others[0]] = 0.5 * dims[others[0]] * math.cos(t)
            v[others[1]] = 0.5 * dims[others[1]] * math.sin(t)
            out.append((v[0], v[1], v[2]))
    return out


def ellipsoid_vertices(dims: tuple[float, float, float]) -> list[tuple[float, float, float]]:
    """Vertices of an ellipsoid filling the box ``dims``; rings only (no pole vertex, so it rests
    on a small flat ring at the bottom as fruit does, instead of balancing on a point)."""
    out = []
    rings = _SEGMENTS // 2
    for i in range(rings):
        phi = math.pi * (i + 0.5) / rings - math.pi / 2
        for k in range(_SEGMENTS):
            t = 2 * math.pi * k / _SEGMENTS
            out.append(
                (
                    0.5 * dims[0] * math.cos(phi) * math.cos(t),
                    0.5 * dims[1] * math.cos(phi) * math.sin(t),
                    0.5 * dims[2] * math.sin(phi),
                )
            )
    return out


def collision_shape(pb: Any, cid: int, item: Item, p: Placement) -> int:
    """A PyBullet collision shape of ``item`` as placed (container frame, centred)."""
    dims = tuple(float(v) for v in p.dims)
    shape = item.resolved_shape
    inner = tuple(max(v - 2 * MESH_MARGIN, v / 2) for v in dims)  # the mesh inside its margin
    if shape is Shape.CYLINDER:
        axis = item.placed_axis(p.orientation)
        verts = cylinder_vertices(inner, 2 if axis is None else axis)  # type: ignore[arg-type]
        return int(pb.createCollisionShape(pb.GEOM_MESH, vertices=verts, physicsClientId=cid))
    if shape is Shape.SPHERE:
        verts = ellipsoid_vertices(inner)  # type: ignore[arg-type]
        return int(pb.createCollisionShape(pb.GEOM_MESH, vertices=verts, physicsClientId=cid))
    half = [d / 2 for d in dims]
    return int(pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=cid))


def _container(pb: Any, cid: int, dims: tuple[float, float, float]) -> None:
    L, W, H = dims
    h = H + 0.05
    parts = (
        ((L / 2 + WALL, W / 2 + WALL, WALL / 2), (L / 2, W / 2, -WALL / 2)),  # floor
        ((WALL / 2, W / 2 + WALL, h / 2), (-WALL / 2, W / 2, h / 2)),
        ((WALL / 2, W / 2 + WALL, h / 2), (L + WALL / 2, W / 2, h / 2)),
        ((L / 2 + WALL, WALL / 2, h / 2), (L / 2, -WALL / 2, h / 2)),
        ((L / 2 + WALL, WALL / 2, h / 2), (L / 2, W + WALL / 2, h / 2)),
    )
    for half, pos in parts:
        col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=cid)
        body = pb.createMultiBody(0, col, basePosition=pos, physicsClientId=cid)
        pb.changeDynamics(body, -1, lateralFriction=FRICTION, physicsClientId=cid)


def _tilt_deg(item: Item, p: Placement, quat_xyzw: tuple[float, ...]) -> float:
    """How far the item tipped from its planned pose (degrees): the full rotation for boxes,
    the axis direction for cylinders (rolling about the axis is no tipping), 0 for round
    items (they only roll, which the displacement shows)."""
    shape = item.resolved_shape
    if shape is Shape.SPHERE:
        return 0.0
    r = np.array(_matrix(quat_xyzw))
    if shape is Shape.CYLINDER:
        axis = item.placed_axis(p.orientation)
        e = np.eye(3)[2 if axis is None else axis]
        return math.degrees(math.acos(float(np.clip(abs(e @ r @ e), -1.0, 1.0))))
    return math.degrees(math.acos(float(np.clip((np.trace(r) - 1) / 2, -1.0, 1.0))))


def _matrix(q: tuple[float, ...]) -> list[list[float]]:
    x, y, z, w = q
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]


def build_world(pb: Any, cid: int, scene: Scene, plan: Plan) -> dict[str, tuple[int, Item, Placement]]:
    """Fill PyBullet client ``cid`` with ``plan``: gravity (-z), the container's walls and one
    body per placement (the item's real shape and mass, centre at the planned centre, world
    frame = container frame). Returns {item id: (body id, item, placement)}."""
    pb.setGravity(0, 0, -9.81, physicsClientId=cid)
    pb.setPhysicsEngineParameter(fixedTimeStep=1.0 / STEP_HZ, numSolverIterations=50, physicsClientId=cid)
    ids = {c.id for c in scene.containers}
    box = plan.container_dims if plan.container_id not in ids else scene.container(plan.container_id).dims
    _container(pb, cid, tuple(box))  # type: ignore[arg-type]
    bodies: dict[str, tuple[int, Item, Placement]] = {}
    for p in plan.placements:
        it = scene.item(p.item_id)
        col = collision_shape(pb, cid, it, p)
        body = pb.createMultiBody(item_mass(it), col, basePosition=p.center, physicsClientId=cid)
        pb.changeDynamics(
            body,
            -1,
            lateralFriction=FRICTION,
            rollingFriction=ROLLING_FRICTION,
            spinningFriction=ROLLING_FRICTION,
            restitution=0.0,
            physicsClientId=cid,
        )
        bodies[p.item_id] = (body, it, p)
    return bodies


def pose_change(pb: Any, cid: int, body: int, item: Item, p: Placement) -> tuple[float, float]:
    """How far body ``body`` is from placement ``p``: (centre displacement in metres, tilt of
    its planned up axis in degrees)."""
    pos, quat = pb.getBasePositionAndOrientation(body, physicsClientId=cid)
    return float(np.linalg.norm(np.asarray(pos) - np.asarray(p.center))), _tilt_deg(item, p, quat)


def settle(
    scene: Scene,
    plan: Plan,
    seconds: float = SETTLE_S,
    move_tol: float = MOVE_TOL,
    tilt_tol_deg: float = TILT_TOL_DEG,
) -> PhysicsReport:
    """Rebuild ``plan`` in PyBullet (real shapes and masses, container walls), simulate
    ``seconds`` and report every item whose centre moved more than ``move_tol`` metres or
    that tipped more than ``tilt_tol_deg`` degrees."""
    pb = _pybullet()
    if not plan.status.has_solution or plan.container_id is None:
        return PhysicsReport(items=0, seconds=seconds)
    cid = pb.connect(pb.DIRECT)
    try:
        bodies = build_world(pb, cid, scene, plan)
        for _ in range(int(round(seconds * STEP_HZ))):
            pb.stepSimulation(physicsClientId=cid)
        rep = PhysicsReport(items=len(bodies), seconds=seconds)
        for iid, (body, it, p) in bodies.items():
            moved, tilt = pose_change(pb, cid, body, it, p)
            rep.moved[iid] = (moved, tilt)
            if moved > move_tol or tilt > tilt_tol_deg:
                rep.movers.append(Mover(iid, moved, tilt))
        return rep
    finally:
        pb.disconnect(physicsClientId=cid)
