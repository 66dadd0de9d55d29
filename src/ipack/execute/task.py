"""The pick-and-place task: items start lying flat on the table, are picked with top-down
friction grasps computed from their masks and depth, carried on collision-free paths and
placed at their planned poses, lowest first; everything is measured from the simulation.

Frames: world z up with the table top at z = 0 (metres); a container's frame has its origin at
the inner floor's min corner, axes parallel to the world's.
"""

from __future__ import annotations

import logging
import math
import time
from collections import deque
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ipack.errors import IpackError
from ipack.model import Item, Placement, Plan, Scene, Shape, Status
from ipack.model.orientation import UPRIGHT_ORIENTATIONS
from ipack.perception.depth_backend import detect, fit_plane
from ipack.perception.geometry import measure, world_points
from ipack.perception.grasp import top_down_grasp
from ipack.perception.tracking import left_its_place, match

log = logging.getLogger("ipack.execute")
G = 9.81
#: Where the candidate containers stand (centre x, y), in order of the scene's list.
CONTAINER_SPOTS = ((0.36, 0.41), (0.36, -0.41), (0.72, 0.41), (0.72, -0.41))
TABLE_REGION = ((0.22, 0.70), (-0.265, 0.265))  # x and y range where items start
MAX_GRASP_WIDTH = 0.075


def sim_geometry(item: Item) -> tuple[str, tuple[float, float, float]]:
    """Primitive and (l, w, h) as simulated. Items lie flat (shortest side up, as the paper
    assumes): round-section items whose axis is their shortest side (tins, tubs) become
    upright cylinders, near-round items spheres, everything else boxes (e.g. a bottle lying
    on its side is simulated by its bounding box, which cannot roll)."""
    shape = item.shape
    if shape is None:
        from ipack.semantics import match_name
        from ipack.semantics.kb import default_kb

        m = match_name(item.name or item.id)
        if m.class_id is not None:
            shape = default_kb().get(m.class_id).props.shape  # type: ignore[assignment]
    d = sorted(item.dims, reverse=True)
    if shape is not None and shape.value == "sphere" and d[2] >= 0.8 * d[0]:
        s = float(np.mean(d))
        return "sphere", (s, s, s)
    if shape is not None and shape.value == "cylinder":
        a, b, c = item.dims
        diffs = [abs(a - (b + c) / 2), abs(b - (a + c) / 2), abs(c - (a + b) / 2)]
        ax = int(np.argmax(diffs))
        others = [v for k, v in enumerate(item.dims) if k != ax]
        # round cross-section, and standing on its end keeps it low enough to lie flat
        if abs(others[0] - others[1]) <= 0.15 * max(others) and item.dims[ax] <= max(others):
            dia = float(np.mean(others))
            return "cylinder", (dia, dia, item.dims[ax])
    return "box", (d[0], d[1], d[2])


def sim_scene(scene: Scene) -> Scene:
    """The scene as the robot can execute it: items in their simulated dims, only yaw
    rotations allowed (they stay as they lie), hardware settings (5 mm padding, stable)."""
    items = []
    for it in scene.items:
        geom, dims = sim_geometry(it)
        shape = {"box": Shape.BOX, "cylinder": Shape.CYLINDER, "sphere": Shape.SPHERE}[geom]
        items.append(
            it.model_copy(
                update={
                    "dims": dims,
                    "shape": shape,
                    "allowed_orientations": UPRIGHT_ORIENTATIONS,
                    "upright": False,
                }
            )
        )
    s = scene.settings
    return scene.model_copy(update={"items": tuple(items)}).with_settings(
        padding=max(s.padding, 0.005), orientation="stable"
    )


@dataclass
class ItemResult:
    item_id: str
    picked: bool = False
    placed: bool = False
    success: bool = False
    cause: str = ""
    position_error_m: float | None = None
    yaw_error_deg: float | None = None
    peak_load_n: float = 0.0  # from other items (and the arm) pressing on it, not supports
    peak_grip_n: float = 0.0  # from the fingers
    grip_force_n: float | None = None  # commanded per finger
    crush_limit_n: float | None = None  # load on top it survives (knowledge base)
    damaged: bool = False  # peak_load_n > crush_limit_n
    attempts: int = 0  # picks tried (a failed grasp is retried once by default)


@dataclass
class EpisodeResult:
    scene: str
    container_id: str | None
    success_rate: float
    items: list[ItemResult]
    C_plan: int | None = None
    C_settled: int | None = None
    N_o_plan: int | None = None
    N_o_settled: int | None = None
    density_plan: float | None = None
    density_settled: float | None = None
    wall_s: float = 0.0
    sim_s: float = 0.0
    motion_plans: int = 0
    motion_failures: int = 0
    collision_checks: int = 0
    debug_attach: bool = False
    note: str = ""
    settled_plan: dict = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return asdict(self)


def _crush_limit(item: Item) -> float:
    from ipack.semantics.profile import profile

    return max(profile(item).props.crush_kg, 0.05) * G


def grip_force(item: Item, friction: float = 1.5) -> float:
    """Per-finger force: six times what holds the weight by friction, 8..30 N."""
    return float(np.clip(6 * (item.mass or 0.3) * G / (2 * friction), 8.0, 30.0))


def _yaw_of(quat: np.ndarray, p: Any) -> float:
    return float(p.getEulerFromQuaternion(list(quat))[2])


def _rect(x: float, y: float, yaw: float, length: float, width: float) -> np.ndarray:
    """Corners (4 x 2) of a rectangle centred at (x, y) with its length along ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    u, v = np.array([c, s]) * length / 2, np.array([-s, c]) * width / 2
    return np.array([[x, y]]) + np.array([u + v, u - v, -u - v, -u + v])


def _overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test for two convex quadrilaterals."""
    for poly in (a, b):
        for k in range(4):
            e = poly[(k + 1) % 4] - poly[k]
            n = np.array([-e[1], e[0]])
            pa, pb = a @ n, b @ n
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def _wrap(a: float, period: float) -> float:
    return (a + period / 2) % period - period / 2


class Episode:
    """One pick-and-place episode of ``plan`` (for ``scene``) in a fresh world."""

    def __init__(
        self,
        scene: Scene,
        plan: Plan,
        seed: int = 0,
        gui: bool = False,
        debug_attach: bool = False,
        grasp_z_offset: float = -0.012,
        planner_time: float = 20.0,
        gif_every: int = 0,
        retries: int = 1,
    ):
        from ipack.execute.motion import MotionPlanner
        from ipack.execute.world import SimWorld

        if not plan.status.has_solution or plan.container_id is None:
            raise IpackError(f"the plan has no solution to execute ({plan.status.value})")
        self.scene, self.plan = scene, plan
        self.rng = np.random.default_rng(seed)
        self.world = SimWorld(gui=gui)
        self.planner = MotionPlanner(time_limit=planner_time, seed=seed)
        self.debug_attach = debug_attach
        self.retries = retries
        self.z_offset = grasp_z_offset
        self.results = {it.id: ItemResult(it.id, crush_limit_n=_crush_limit(it)) for it in scene.items}
        self.motion_plans = self.motion_failures = 0
        self.frames: list[np.ndarray] = []
        self.gif_every = gif_every
        self._steps = 0
        self._hist: dict[str, deque] = {}

    # -- set-up -------------------------------------------------------------------------
    def setup(self) -> None:
        w = self.world
        for k, c in enumerate(self.scene.containers[: len(CONTAINER_SPOTS)]):
            w.add_container(c, CONTAINER_SPOTS[k])
        if self.plan.container_id not in w.containers:
            raise IpackError(
                f"container '{self.plan.container_id}' has no place on the table "
                f"(at most {len(CONTAINER_SPOTS)} containers)"
            )
        if not self._random_layout():
            self._shelf_layout()
        self.camera = w.camera()
        w.robot.set_joints(w.robot.VIEW)
        w.robot.command(w.robot.VIEW)
        w.step(120)

    def _random_layout(self) -> bool:
        w = self.world
        self.spawn: dict[str, tuple[float, float]] = {}
        placed: list[np.ndarray] = []
        (x0, x1), (y0, y1) = TABLE_REGION
        for it in sorted(self.scene.items, key=lambda i: -i.dims[0] * i.dims[1]):
            geom = it.shape.value if it.shape is not None else "box"
            for _ in range(3000):
                yaw = float(self.rng.uniform(-1.2, 1.2))
                rect = _rect(
                    float(self.rng.uniform(x0, x1)),
                    float(self.rng.uniform(y0, y1)),
                    yaw,
                    it.dims[0] + 0.03,
                    it.dims[1] + 0.03,
                )
                inside = (
                    rect[:, 0].min() >= x0
                    and rect[:, 0].max() <= x1
                    and rect[:, 1].min() >= y0
                    and rect[:, 1].max() <= y1
                )
                if inside and not any(_overlap(rect, q) for q in placed):
                    break
            else:
                return False
            placed.append(rect)
            cx, cy = rect.mean(axis=0)
            w.add_item(it, geom, float(cx), float(cy), yaw)
            self.spawn[it.id] = (float(cx), float(cy))
        return True

    def _shelf_layout(self) -> None:
        """Dense fallback when random poses do not fit: rows across the start region, each
        item turned by a small random yaw."""
        w = self.world
        self.spawn = {}
        for iid in list(w.items):
            w.p.removeBody(w.items.pop(iid).body)
        (x0, x1), (y0, y1) = TABLE_REGION
        gap = 0.03
        x, y, row_depth = x0, y0, 0.0
        for it in sorted(self.scene.items, key=lambda i: -i.dims[1]):
            L, W = it.dims[0], it.dims[1]  # the long side runs along y in a row
            if y + L > y1:
                x, y, row_depth = x + row_depth + gap, y0, 0.0
            if x + W > x1:
                raise IpackError(
                    f"no room on the table for item '{it.id}' (the start region "
                    f"is {x1 - x0:.2f} x {y1 - y0:.2f} m)"
                )
            yaw = math.pi / 2 + float(self.rng.uniform(-0.15, 0.15))
            geom = it.shape.value if it.shape is not None else "box"
            w.add_item(it, geom, x + W / 2, y + L / 2, yaw)
            self.spawn[it.id] = (x + W / 2, y + L / 2)
            y += L + gap
            row_depth = max(row_depth, W)

    # -- sensing ------------------------------------------------------------------------
    def observe(self, max_height: float | None = None) -> tuple[list[np.ndarray], np.ndarray, np.ndarray]:
        rgb, depth, seg = self.world.render()
        if not hasattr(self, "plane"):
            self.plane = fit_plane(self.camera.backproject(depth).reshape(-1, 3))
        # the robot knows where its boxes stand: their footprints are not table items
        T = self.camera.T_world_camera
        pts = self.camera.backproject(depth) @ T[:3, :3].T + T[:3, 3]
        depth = depth.copy()
        for cb in self.world.containers.values():
            L, W, _ = cb.container.dims
            x0, y0 = cb.origin[0] - 0.015, cb.origin[1] - 0.015
            inside = (
                (pts[..., 0] >= x0)
                & (pts[..., 0] <= x0 + L + 0.03)
                & (pts[..., 1] >= y0)
                & (pts[..., 1] <= y0 + W + 0.03)
            )
            depth[inside] = 0.0
        dets, _ = detect(depth, self.camera, plane=self.plane, min_pixels=40, max_height=max_height)
        # only what lies in the start region of the table (not in the containers)
        T = self.camera.T_world_camera
        keep = []
        for d in dets:
            pts = world_points(depth, d.mask, self.camera, T)
            if len(pts) < 10:
                continue
            c = pts[:, :2].mean(axis=0)
            (x0, x1), (y0, y1) = TABLE_REGION
            if x0 - 0.05 <= c[0] <= x1 + 0.05 and y0 - 0.05 <= c[1] <= y1 + 0.05:
                keep.append(d.mask)
        return keep, depth, seg

    def identify(self) -> None:
        """Name the initial table masks once (here from the renderer's segmentation, standing
        in for the VLM's labels); afterwards identities come from Hungarian tracking."""
        masks, _, seg = self.observe()
        self.tracked: dict[str, np.ndarray] = {}
        for m in masks:
            ids, counts = np.unique(seg[m], return_counts=True)
            body = int(ids[np.argmax(counts)])
            for iid, ib in self.world.items.items():
                if ib.body == body:
                    self.tracked[iid] = m

    def track(self) -> tuple[list[np.ndarray], np.ndarray]:
        masks, depth, _ = self.observe()
        prev_ids = list(self.tracked)
        m = match([self.tracked[i] for i in prev_ids], masks)
        self.tracked = {prev_ids[j]: masks[i] for i, j in m.items()}
        return masks, depth

    # -- motion -------------------------------------------------------------------------
    def monitor(self, w: Any) -> None:
        self._steps += 1
        if self._steps % 4:
            return
        p = w.p
        skip = {w.table, *[b for c in w.containers.values() for b in c.bodies]}
        fingers = set(w.robot.finger_links())
        for iid, ib in w.items.items():
            load = grip = 0.0
            for c in p.getContactPoints(bodyA=ib.body):
                if c[2] in skip:
                    continue
                if c[2] == w.robot.body and c[4] in fingers:
                    grip += c[9]
                    continue
                if c[7][2] > 0.7:
                    continue  # B's normal points up into A: A rests on B (a support)
                load += c[9]
            # peaks of a 0.1 s moving average: single-step solver impulses are not forces
            hist = self._hist.setdefault(iid, deque(maxlen=6))
            hist.append((load, grip))
            r = self.results[iid]
            r.peak_load_n = max(r.peak_load_n, sum(h[0] for h in hist) / len(hist))
            r.peak_grip_n = max(r.peak_grip_n, sum(h[1] for h in hist) / len(hist))
        if self.gif_every and self._steps % self.gif_every == 0:
            rgb, _, _ = w.render()
            self.frames.append(rgb)

    def execute(self, path: list[np.ndarray], settle: int = 60) -> None:
        w, r = self.world, self.world.robot
        for q in path:
            r.command(q)
            w.step(3, self.monitor)
        for _ in range(settle):
            w.step(1, self.monitor)
            if np.max(np.abs(r.joints() - path[-1])) < 0.005:
                break

    def move(self, goal: np.ndarray, ignore: set[str] = frozenset()) -> bool:  # type: ignore[assignment]
        self.planner.sync(self.world.shapes())
        self.motion_plans += 1
        start = self.world.robot.joints()
        path = self.planner.plan(start, goal, ignore)
        if path is None and self.planner.start_invalid:
            # touching an item (e.g. after a release): it may not block leaving the contact
            contacts = self.planner.colliding(start)
            touching = {k for k in contacts if k in self.world.items}
            if touching:
                path = self.planner.plan(start, goal, set(ignore) | touching)
            if path is None and set(contacts) - touching:
                # jammed against a wall: back off straight up (the contact is physical), retry
                pos, _ = self.world.robot.ee_pose()
                self.straight(pos, pos + [0, 0, 0.06], self._hand_yaw())
                self.planner.sync(self.world.shapes())
                start = self.world.robot.joints()
                path = self.planner.plan(start, goal, set(ignore) | touching)
        if path is None:
            self.motion_failures += 1
            pl = self.planner
            if log.isEnabledFor(logging.DEBUG):
                log.debug("motion plan failed; start touches %s", pl.colliding(start))
            self.last_failure = (
                "start in collision"
                if pl.start_invalid
                else "goal in collision"
                if pl.goal_invalid
                else "no path found"
            )
            return False
        self.execute(path)
        return True

    def _ik_either(self, pos: np.ndarray, low: np.ndarray, yaw: float) -> tuple[np.ndarray | None, float]:
        """IK at ``pos`` (and at ``low``, the end of the approach) for ``yaw`` or yaw + pi."""
        r = self.world.robot
        for y in (yaw, _wrap(yaw + math.pi, 2 * math.pi)):
            q = r.ik(pos, y)
            if q is not None and r.ik(low, y) is not None:
                return q, y
        return None, yaw

    def recover(self, iid: str) -> None:
        """After a failure: let go, back off upwards and fold out of the camera's view."""
        w, r = self.world, self.world.robot
        for c in list(getattr(self, "_constraints", [])):
            w.p.removeConstraint(c)
        self._constraints = []
        r.grip(r.max_opening)
        w.step(60, self.monitor)
        pos, _ = r.ee_pose()
        self.straight(pos, pos + [0, 0, 0.08], self._hand_yaw())
        self.planner.hold(None)
        self.move(r.VIEW, ignore={iid})

    def move_holding(self, iid: str, goal: np.ndarray) -> bool:
        """``move`` with item ``iid`` held: it moves with the hand in the planning copy."""
        self.planner.sync(self.world.shapes())
        self.planner.hold(iid, self.world.robot.joints())
        try:
            return self.move(goal, ignore={iid})
        finally:
            self.planner.hold(None)

    def in_hand(self) -> list[str]:
        """Items the fingers still touch while the hand is away from them (wedged)."""
        w = self.world
        fingers = set(w.robot.finger_links())
        out = []
        for iid, ib in w.items.items():
            if any(c[2] == w.robot.body and c[4] in fingers for c in w.p.getContactPoints(bodyA=ib.body)):
                out.append(iid)
        return out

    def clear_hand(self) -> list[str]:
        """Put back an item left wedged between the fingers (e.g. a neighbour caught with the
        grasped item): carry it over the empty spot it came from, lower it onto the table,
        open fully and retreat. Returns the items put back."""
        w, r = self.world, self.world.robot
        stuck = self.in_hand()
        for iid in stuck:
            if not self.in_hand():
                break
            hp, _ = r.ee_pose()
            ip, _ = w.pose(iid)
            x, y = self.spawn[iid]
            yaw = self._hand_yaw()
            # hand height that puts the item's bottom 5 mm above the table
            low = np.array([x, y, w.items[iid].dims[2] / 2 + 0.005 + (hp[2] - ip[2])])
            high = low + [0, 0, 0.18]
            q = r.ik(high, yaw)
            if q is None:
                continue
            if self.move_holding(iid, q):
                self.straight(high, low, yaw, tol=0.03)
            r.grip(r.max_opening)
            w.step(90, self.monitor)
            pos, _ = r.ee_pose()
            self.straight(pos, pos + [0, 0, 0.12], yaw)
            w.step(30, self.monitor)
            log.debug(
                "%s was wedged in the hand: put back at (%.3f, %.3f), now in hand: %s",
                iid,
                x,
                y,
                self.in_hand(),
            )
        if stuck:
            self.move(r.VIEW)
        return stuck

    def _hand_yaw(self) -> float:
        _, q = self.world.robot.ee_pose()
        return _wrap(float(self.world.p.getEulerFromQuaternion(list(q))[2]) - math.pi / 2, 2 * math.pi)

    def straight(self, a: np.ndarray, b: np.ndarray, yaw: float, n: int = 6, tol: float = 0.01) -> bool:
        """Vertical approach/retreat: IK at points on the line, executed in joint space."""
        r = self.world.robot
        way = [r.joints()]
        for t in np.linspace(0, 1, n + 1)[1:]:
            q = r.ik(a + (b - a) * t, yaw, seed=way[-1])
            if q is None:
                return False
            way.append(q)
        from ipack.execute.motion import _densify

        self.execute(_densify(way, 0.005), settle=240)
        return bool(np.linalg.norm(r.ee_pose()[0] - b) < tol)  # arrived (not blocked)

    # -- the task -----------------------------------------------------------------------
    def pick_and_place(self, pl: Placement) -> None:
        w, r, res = self.world, self.world.robot, self.results[pl.item_id]
        iid = pl.item_id
        masks, depth = self.track()
        mask = self.tracked.get(iid)
        if mask is None:
            res.cause = "not seen on the table"
            return
        pts = world_points(depth, mask, self.camera, self.camera.T_world_camera)
        g = top_down_grasp(pts, z_offset=self.z_offset)
        meas = measure(pts)
        if g.width > MAX_GRASP_WIDTH:
            res.cause = f"too wide for the gripper ({g.width * 1000:.0f} mm)"
            return
        if g.width < 0.01 or len(pts) < 30:
            res.cause = "its mask is too small to compute a grasp (occluded or mis-tracked)"
            return
        if meas.dims[1] > 0.87 * meas.dims[0]:
            # round (or square) footprint: any closing direction holds it; close along x so
            # that no finger reaches towards the boxes, which stand at +-y
            g = type(g)(position=g.position, yaw=0.0, width=meas.dims[1])
        gz = max(g.position[2], 0.012)
        grasp = np.array([g.position[0], g.position[1], gz])
        above = grasp + [0, 0, 0.20]
        q_above, gyaw = self._ik_either(above, grasp, g.yaw)
        if q_above is None:
            res.cause = "pre-grasp unreachable"
            return
        if not self.move(q_above):
            res.cause = f"no collision-free path to the pre-grasp ({self.last_failure})"
            return
        r.grip(min(r.max_opening, g.width + 0.025))  # pre-shaped: clear of the neighbours
        w.step(30, self.monitor)
        # fingers resting on an edge within 2.5 cm still close on the item: the mask check
        # after the lift tells whether the grasp held
        if not self.straight(above, grasp, gyaw, tol=0.025):
            res.cause = "grasp pose not reached (unreachable or blocked)"
            log.debug(
                "%s: grasp not reached: hand %s, target %s, robot touches %s",
                iid,
                np.round(r.ee_pose()[0], 3),
                np.round(grasp, 3),
                {(c[2], c[3]) for c in w.p.getContactPoints(bodyA=r.body)},
            )
            self.recover(iid)
            return
        before = mask.copy()
        res.grip_force_n = grip_force(self.scene.item(iid))
        r.grip(0.0, force=res.grip_force_n)
        w.step(90, self.monitor)
        constraint = None
        if self.debug_attach:
            hp, hq = r.ee_pose()
            bp, bq = w.pose(iid)
            inv = w.p.invertTransform(list(hp), list(hq))
            rp, rq = w.p.multiplyTransforms(inv[0], inv[1], list(bp), list(bq))
            constraint = w.p.createConstraint(
                r.body, r.ee_link, w.items[iid].body, -1, w.pb.JOINT_FIXED, [0, 0, 0], rp, [0, 0, 0], rq
            )
            self._constraints = [constraint]
        self.straight(grasp, above, gyaw)  # a heavy item may sag a little: checked below
        # the item left its table position: nothing at table level overlaps its old mask
        low, _, _ = self.observe(max_height=w.items[iid].dims[2] + 0.02)
        z = w.pose(iid)[0][2]
        res.picked = bool(left_its_place(before, low) and z > w.items[iid].dims[2] / 2 + 0.03)
        if not res.picked:
            if log.isEnabledFor(logging.DEBUG):
                log.debug(
                    "%s: grasp failed: item at %s (z %.3f), hand %s, grasp %s yaw %.2f "
                    "width %.3f, robot touches %s",
                    iid,
                    np.round(w.pose(iid)[0], 3),
                    z,
                    np.round(r.ee_pose()[0], 3),
                    np.round(grasp, 3),
                    gyaw,
                    g.width,
                    {(w.body_name(c[2]), c[3]) for c in w.p.getContactPoints(bodyA=r.body)},
                )
            res.cause = "grasp failed (item left on the table)"
            self.recover(iid)
            return
        # where to put the hand: the item's planned centre, its long side along the plan
        cb = w.containers[pl.container_id]
        target = cb.origin + np.array(pl.center)
        yaw_item = meas.yaw
        yaw_target = 0.0 if pl.orientation == 0 else math.pi / 2
        rel = gyaw - yaw_item
        hand_yaw = _wrap(yaw_target + rel, 2 * math.pi)
        c, s = math.cos(yaw_item), math.sin(yaw_item)
        off = np.array(g.position[:2]) - np.array(meas.centre)
        local = np.array([c * off[0] + s * off[1], -s * off[0] + c * off[1]])
        ct, st = math.cos(yaw_target), math.sin(yaw_target)
        hand_xy = target[:2] + np.array([ct * local[0] - st * local[1], st * local[0] + ct * local[1]])
        place = np.array([hand_xy[0], hand_xy[1], pl.position[2] + gz + 0.006])
        over = place + [0, 0, max(0.12, cb.container.dims[2] + 0.05)]
        q_over = r.ik(over, hand_yaw)
        if q_over is None or r.ik(place, hand_yaw) is None:
            # turning the hand by 180 degrees holds the item the same way
            hand_yaw = _wrap(hand_yaw + math.pi, 2 * math.pi)
            local = -local
            hand_xy = target[:2] + np.array([ct * local[0] - st * local[1], st * local[0] + ct * local[1]])
            place = np.array([hand_xy[0], hand_xy[1], place[2]])
            over = np.array([hand_xy[0], hand_xy[1], over[2]])
            q_over = r.ik(over, hand_yaw)
        if q_over is None:
            res.cause = "pre-place unreachable"
            self.recover(iid)
            return
        if not self.move_holding(iid, q_over):
            res.cause = f"no collision-free path to the pre-place ({self.last_failure})"
            self.recover(iid)
            return
        if not self.straight(over, place, hand_yaw):
            res.cause = "place pose not reached (unreachable or blocked)"
            self.recover(iid)
            return
        log.debug(
            "%s: before release, item at %s, planned centre %s; hand %s, wanted %s",
            iid,
            np.round(w.pose(iid)[0] - cb.origin, 4),
            np.round(pl.center, 4),
            np.round(r.ee_pose()[0], 4),
            np.round(place, 4),
        )
        if constraint is not None:
            w.p.removeConstraint(constraint)
            self._constraints = []
        r.grip(min(r.max_opening, g.width + 0.01), force=20.0)
        w.step(90, self.monitor)
        self.straight(place, over, hand_yaw)
        w.step(60, self.monitor)
        self.move(r.VIEW)  # out of the camera's way before the next observation

    def measure_final(self) -> None:
        w = self.world
        cb = w.containers[self.plan.container_id]
        L, W, H = cb.container.dims
        for iid, res in self.results.items():
            pos, quat = w.pose(iid)
            local = pos - cb.origin
            ib = w.items[iid]
            inside = (
                -0.01 <= local[0] <= L + 0.01
                and -0.01 <= local[1] <= W + 0.01
                and -0.01 <= local[2] - ib.dims[2] / 2
                and local[2] <= H + 0.03
            )
            res.placed = bool(inside)
            pl = self.plan.placement(iid)
            res.position_error_m = float(np.linalg.norm(local - np.array(pl.center)))
            want = 0.0 if pl.orientation == 0 else math.pi / 2
            if ib.geom == "box":  # yaw is meaningless for cylinders and spheres
                res.yaw_error_deg = abs(math.degrees(_wrap(_yaw_of(quat, w.p) - want, math.pi)))
            res.success = bool(res.picked and res.placed)
            if res.picked and not res.placed and not res.cause:
                res.cause = "fell or was pushed out of the container"
            res.damaged = bool(res.crush_limit_n is not None and res.peak_load_n > res.crush_limit_n)

    def settled_plan(self) -> Plan:
        """The plan as it physically ended up: each item's settled box in the container frame
        (yaw rounded to 90 degrees); unvalidated by design."""
        w = self.world
        cb = w.containers[self.plan.container_id]
        pls = []
        for k, iid in enumerate(sorted(self.results, key=lambda i: w.pose(i)[0][2])):
            pos, quat = w.pose(iid)
            ib = w.items[iid]
            turned = abs(_wrap(_yaw_of(quat, w.p), math.pi)) > math.pi / 4
            dims = (ib.dims[1], ib.dims[0], ib.dims[2]) if turned else ib.dims
            centre = tuple(float(v) for v in pos - cb.origin)
            pls.append(
                Placement(
                    item_id=iid,
                    container_id=cb.container.id,
                    position=tuple(c - d / 2 for c, d in zip(centre, dims)),
                    dims=dims,
                    orientation=1 if turned else 0,
                    center=centre,
                    quat_wxyz=(float(quat[3]), float(quat[0]), float(quat[1]), float(quat[2])),
                    order=k,
                )
            )
        return Plan(
            scene_name=self.scene.name,
            status=Status.FEASIBLE,
            solver="sim-settled",
            container_id=cb.container.id,
            container_dims=cb.container.dims,
            placements=tuple(pls),
            constraints=self.plan.constraints,
            message="settled poses after execution (measured, not validated)",
        )

    def run(self) -> EpisodeResult:
        from ipack.metrics import consistency, density

        t0 = time.perf_counter()
        self.setup()
        self.identify()
        order = sorted(self.plan.placements, key=lambda q: (round(q.position[2], 4), q.order))
        for pl in order:
            res = self.results[pl.item_id]
            for attempt in range(1 + self.retries):
                res.attempts = attempt + 1
                self.pick_and_place(pl)
                self.clear_hand()
                if res.picked or attempt == self.retries:
                    break
                log.debug("%s: attempt %d failed (%s); trying again", pl.item_id, attempt + 1, res.cause)
                res.cause = ""
        self.world.step(240, self.monitor)
        self.measure_final()
        settled = self.settled_plan()
        inside = [iid for iid, r in self.results.items() if r.placed]
        rep_plan = consistency(self.scene, self.plan, strict=False)
        sub = settled.model_copy(
            update={"placements": tuple(p for p in settled.placements if p.item_id in inside)}
        )
        rep_set = consistency(self.scene, sub, strict=False)
        vol = sum(self.scene.item(i).box_volume for i in inside)
        L, W, H = self.plan.container_dims  # type: ignore[misc]
        items = list(self.results.values())
        out = EpisodeResult(
            scene=self.scene.name,
            container_id=self.plan.container_id,
            success_rate=sum(r.success for r in items) / len(items),
            items=items,
            C_plan=rep_plan.c,
            C_settled=rep_set.c,
            N_o_plan=rep_plan.n_o,
            N_o_settled=rep_set.n_o,
            density_plan=density(self.scene, self.plan),
            density_settled=vol / (L * W * H),
            wall_s=time.perf_counter() - t0,
            sim_s=self.world.time,
            motion_plans=self.motion_plans,
            motion_failures=self.motion_failures,
            collision_checks=self.planner.checks,
            debug_attach=self.debug_attach,
            note=(
                "DEBUG: objects attached to the gripper by a constraint; not a manipulation result"
                if self.debug_attach
                else "friction grasps"
            ),
            settled_plan=settled.model_dump(mode="json"),
        )
        return out

    def snapshot(self, path: str) -> None:
        """PNG of the chosen container seen from above."""
        from PIL import Image

        w = self.world
        cb = w.containers[self.plan.container_id]
        L, W, _ = cb.container.dims
        cx, cy = cb.origin[0] + L / 2, cb.origin[1] + W / 2
        w.camera(width=480, height=360, fov_deg=45, eye=(cx - 0.25, cy, 0.75), target=(cx, cy, 0))
        rgb, _, _ = w.render()
        Image.fromarray(rgb).save(path)

    def close(self) -> None:
        self.planner.close()
        self.world.close()


def run_episode(
    scene: Scene, plan: Plan | None = None, seed: int = 0, **kw: Any
) -> tuple[EpisodeResult, Episode]:
    """Plan (if needed) the robot-executable version of ``scene`` and execute it."""
    from ipack.solve import plan as solve_plan

    run_scene = sim_scene(scene)
    if plan is None:
        plan = solve_plan(run_scene)
        if not plan.status.has_solution:
            raise IpackError(f"no plan to execute: {plan.message}")
    ep = Episode(run_scene, plan, seed=seed, **kw)
    return ep.run(), ep


__all__ = ["EpisodeResult", "ItemResult", "run_episode", "sim_scene"]
