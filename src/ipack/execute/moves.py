"""Arm motions of the task: collision-free moves (planned in the planner's copy of the world),
straight vertical approaches, moves with an item in the hand, and recovery after a failure."""

from __future__ import annotations

import logging
import math
from collections.abc import Set as AbstractSet
from typing import Any

import numpy as np

from ipack.execute.motion import MotionPlanner, densify
from ipack.execute.placing import wrap
from ipack.execute.recorder import Recorder

log = logging.getLogger("ipack.execute")


class Mover:
    """Moves the robot of ``world`` on paths of ``planner``; every step is ``recorder``'s."""

    def __init__(self, world: Any, planner: MotionPlanner, recorder: Recorder):
        self.world, self.planner, self.recorder = world, planner, recorder
        self.last_failure = ""  # why the last planned move failed
        self.constraints: list[int] = []  # debug-attach constraints holding an item to the hand

    def execute(self, path: list[np.ndarray], settle: int = 60) -> None:
        """Track ``path`` (3 steps per configuration), then let the arm settle at its end."""
        w, r, mon = self.world, self.world.robot, self.recorder.monitor
        for q in path:
            r.command(q)
            w.step(3, mon)
        for _ in range(settle):
            w.step(1, mon)
            if np.max(np.abs(r.joints() - path[-1])) < 0.005:
                break

    def move(self, goal: np.ndarray, ignore: AbstractSet[str] = frozenset()) -> bool:
        """A planned collision-free move to ``goal`` (False: no path; ``last_failure`` says why)."""
        w, pl = self.world, self.planner
        pl.sync(w.shapes())
        self.recorder.motion_plans += 1
        start = w.robot.joints()
        path = pl.plan(start, goal, ignore)
        if path is None and pl.start_invalid:
            # touching an item (e.g. after a release): it may not block leaving the contact
            contacts = pl.colliding(start)
            touching = {k for k in contacts if k in w.items}
            if touching:
                path = pl.plan(start, goal, set(ignore) | touching)
            if path is None and set(contacts) - touching:
                # jammed against a wall: back off straight up (the contact is physical), retry
                pos, _ = w.robot.ee_pose()
                self.straight(pos, pos + [0, 0, 0.06], self.hand_yaw())
                pl.sync(w.shapes())
                start = w.robot.joints()
                path = pl.plan(start, goal, set(ignore) | touching)
        if path is None:
            self.recorder.motion_failures += 1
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

    def move_holding(self, iid: str, goal: np.ndarray) -> bool:
        """``move`` with item ``iid`` held: it moves with the hand in the planning copy."""
        self.planner.sync(self.world.shapes())
        self.planner.hold(iid, self.world.robot.joints())
        try:
            return self.move(goal, ignore={iid})
        finally:
            self.planner.hold(None)

    def straight(self, a: np.ndarray, b: np.ndarray, yaw: float, n: int = 6, tol: float = 0.01) -> bool:
        """Vertical approach/retreat: IK at points on the line, executed in joint space;
        whether the hand arrived within ``tol`` (not blocked)."""
        r = self.world.robot
        way = [r.joints()]
        for t in np.linspace(0, 1, n + 1)[1:]:
            q = r.ik(a + (b - a) * t, yaw, seed=way[-1])
            if q is None:
                return False
            way.append(q)
        self.execute(densify(way, 0.005), settle=240)
        return bool(np.linalg.norm(r.ee_pose()[0] - b) < tol)

    def ik_either(self, pos: np.ndarray, low: np.ndarray, yaw: float) -> tuple[np.ndarray | None, float]:
        """IK at ``pos`` (and at ``low``, the end of the approach) for ``yaw`` or yaw + pi."""
        r = self.world.robot
        for y in (yaw, wrap(yaw + math.pi, 2 * math.pi)):
            q = r.ik(pos, y)
            if q is not None and r.ik(low, y) is not None:
                return q, y
        return None, yaw

    def hand_yaw(self) -> float:
        """The yaw of the hand's closing direction now."""
        _, q = self.world.robot.ee_pose()
        return wrap(float(self.world.p.getEulerFromQuaternion(list(q))[2]) - math.pi / 2, 2 * math.pi)

    def attach(self, iid: str) -> None:
        """DEBUG ONLY: hold item ``iid`` to the hand by a fixed constraint (not a grasp)."""
        w, r = self.world, self.world.robot
        hp, hq = r.ee_pose()
        bp, bq = w.pose(iid)
        inv = w.p.invertTransform(list(hp), list(hq))
        rp, rq = w.p.multiplyTransforms(inv[0], inv[1], list(bp), list(bq))
        c = w.p.createConstraint(
            r.body, r.ee_link, w.items[iid].body, -1, w.pb.JOINT_FIXED, [0, 0, 0], rp, [0, 0, 0], rq
        )
        self.constraints = [c]

    def detach(self) -> None:
        """Remove the debug-attach constraints."""
        for c in self.constraints:
            self.world.p.removeConstraint(c)
        self.constraints = []

    def recover(self, iid: str) -> None:
        """After a failure: let go, back off upwards and fold out of the camera's view."""
        w, r = self.world, self.world.robot
        self.detach()
        r.grip(r.max_opening)
        w.step(60, self.recorder.monitor)
        pos, _ = r.ee_pose()
        self.straight(pos, pos + [0, 0, 0.08], self.hand_yaw())
        self.planner.hold(None)
        self.move(r.VIEW, ignore={iid})

    def in_hand(self) -> list[str]:
        """Items the fingers still touch while the hand is away from them (wedged)."""
        w = self.world
        fingers = set(w.robot.finger_links())
        return [
            iid
            for iid, ib in w.items.items()
            if any(c[2] == w.robot.body and c[4] in fingers for c in w.p.getContactPoints(bodyA=ib.body))
        ]

    def clear_hand(self, spawn: dict[str, tuple[float, float]]) -> list[str]:
        """Put back an item left wedged between the fingers (e.g. a neighbour caught with the
        grasped item): carry it over the empty spot it came from (``spawn``), lower it onto the
        table, open fully and retreat. Returns the items put back."""
        w, r, mon = self.world, self.world.robot, self.recorder.monitor
        stuck = self.in_hand()
        for iid in stuck:
            if not self.in_hand():
                break
            hp, _ = r.ee_pose()
            ip, _ = w.pose(iid)
            x, y = spawn[iid]
            yaw = self.hand_yaw()
            # hand height that puts the item's bottom 5 mm above the table
            low = np.array([x, y, w.items[iid].dims[2] / 2 + 0.005 + (hp[2] - ip[2])])
            high = low + [0, 0, 0.18]
            q = r.ik(high, yaw)
            if q is None:
                continue
            if self.move_holding(iid, q):
                self.straight(high, low, yaw, tol=0.03)
            r.grip(r.max_opening)
            w.step(90, mon)
            pos, _ = r.ee_pose()
            self.straight(pos, pos + [0, 0, 0.12], yaw)
            w.step(30, mon)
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
