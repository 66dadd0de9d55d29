"""Collision-free joint-space motion: OMPL RRT-Connect with PyBullet collision checks.

Planning runs in a second PyBullet client (a kinematic copy of the world: the robot, the
table, the containers and every item at its current pose), so checking states never disturbs
the physics. A held item moves rigidly with the hand in the copy and is checked too.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Set as AbstractSet
from dataclasses import dataclass
from typing import Any

import numpy as np

from ipack.errors import MissingDependencyError

log = logging.getLogger("ipack.execute")


@dataclass
class Shape:
    """A static or movable collision body for the planning copy."""

    key: str
    geom: str  # box | cylinder | sphere
    dims: tuple[float, float, float]
    position: tuple[float, float, float]
    quat: tuple[float, float, float, float]


class MotionPlanner:
    """RRT-Connect in the arm's joint space; ``plan`` returns a dense list of configurations.

    Planning and path simplification stop on a budget of collision checks (``max_checks``,
    ``simplify_checks``), not on the clock, so the same world and seed give the same path on
    any machine; ``time_limit`` is only a safety net (seconds per solve). Every OMPL solve
    re-seeds OMPL's process-wide generator from ``seed`` and the number of solves before it, so
    a planner's paths do not depend on what other planners of the process did."""

    def __init__(
        self,
        margin: float = 0.005,
        time_limit: float = 20.0,
        seed: int = 0,
        max_checks: int = 20000,
        simplify_checks: int = 3000,
    ):
        try:
            import pybullet as pb
            from ompl import base as ob
            from ompl import geometric as og
            from ompl import util as ou
        except ImportError as e:
            raise MissingDependencyError(e.name or "ompl", "sim", "motion planning") from None
        self.ob, self.og, self.ou = ob, og, ou
        ou.setLogLevel(ou.LOG_ERROR)
        self.seed = seed
        self.solves = 0  # OMPL solves so far (each seeds its own random stream)
        self.pb = pb
        self.cid = pb.connect(pb.DIRECT)
        from ipack.execute.robot import Panda

        self.robot = Panda(_Client(pb, self.cid))
        self.margin, self.time_limit = margin, time_limit
        self.max_checks, self.simplify_checks = max_checks, simplify_checks
        self.bodies: dict[str, int] = {}
        self.held: tuple[int, np.ndarray, np.ndarray] | None = None  # body, rel pos, rel quat
        self.checks = 0
        self.clock_stops = 0  # solves the time_limit safety net ended (not the check budget)
        self.start_invalid = self.goal_invalid = False  # why the last plan failed

    def close(self) -> None:
        self.pb.disconnect(self.cid)

    def sync(self, shapes: list[Shape]) -> None:
        """Put every obstacle (and item) of the real world into the copy at its pose."""
        pb, c = self.pb, self.cid
        for s in shapes:
            if s.key not in self.bodies:
                if s.geom == "box":
                    col = pb.createCollisionShape(
                        pb.GEOM_BOX, halfExtents=[d / 2 for d in s.dims], physicsClientId=c
                    )
                elif s.geom == "cylinder":
                    col = pb.createCollisionShape(
                        pb.GEOM_CYLINDER, radius=s.dims[0] / 2, height=s.dims[2], physicsClientId=c
                    )
                else:
                    col = pb.createCollisionShape(pb.GEOM_SPHERE, radius=s.dims[0] / 2, physicsClientId=c)
                self.bodies[s.key] = pb.createMultiBody(0, col, physicsClientId=c)
            pb.resetBasePositionAndOrientation(self.bodies[s.key], s.position, s.quat, physicsClientId=c)

    def hold(self, key: str | None, q: np.ndarray | None = None) -> None:
        """Attach item ``key`` to the hand in the copy (its pose relative to the hand at ``q``);
        ``None`` lets go."""
        if key is None or q is None:
            self.held = None
            return
        pb, c = self.pb, self.cid
        self.robot.set_joints(q)
        hp, hq = self.robot.ee_pose()
        body = self.bodies[key]
        bp, bq = pb.getBasePositionAndOrientation(body, physicsClientId=c)
        inv = pb.invertTransform(list(hp), list(hq))
        rp, rq = pb.multiplyTransforms(inv[0], inv[1], bp, bq)
        self.held = (body, np.array(rp), np.array(rq))

    def valid(self, q: np.ndarray, ignore: AbstractSet[str] = frozenset()) -> bool:
        """No robot link (or held item) within ``margin`` of an obstacle; no self-collision."""
        pb, c = self.pb, self.cid
        self.checks += 1
        self.robot.set_joints(q)
        skip = {self.bodies[k] for k in ignore if k in self.bodies}
        held = None
        if self.held is not None:
            held = self.held[0]
            hp, hq = self.robot.ee_pose()
            wp, wq = pb.multiplyTransforms(list(hp), list(hq), list(self.held[1]), list(self.held[2]))
            pb.resetBasePositionAndOrientation(held, wp, wq, physicsClientId=c)
        rb = self.robot.body
        table = self.bodies.get("table")
        for b in self.bodies.values():
            if b in skip or b == held:
                continue
            pts = pb.getClosestPoints(rb, b, self.margin, physicsClientId=c)
            # the robot's base and first link stand on the table by design
            if any(not (b == table and pt[3] in (-1, 0)) for pt in pts):
                return False
            if held is not None and pb.getClosestPoints(held, b, self.margin / 2, physicsClientId=c):
                return False
        # self-collision between non-adjacent links (hand vs upper arm, etc.)
        for a, b in ((8, 2), (8, 1), (8, 0), (9, 2), (10, 2), (6, 1)):
            pts = pb.getClosestPoints(rb, rb, 0.0, linkIndexA=a, linkIndexB=b, physicsClientId=c)
            if any(pt[8] < -0.002 for pt in pts):  # penetration, not mere touching
                return False
        return True

    def colliding(self, q: np.ndarray) -> dict[str, str]:
        """What ``q`` touches: {body key: description}."""
        pb, c = self.pb, self.cid
        self.robot.set_joints(q)
        self.valid(q)  # places a held item at the hand
        out = {}
        held = self.held[0] if self.held is not None else None
        for name, b in self.bodies.items():
            if b == held:
                continue
            for pt in pb.getClosestPoints(self.robot.body, b, self.margin, physicsClientId=c):
                if not (name == "table" and pt[3] in (-1, 0)):
                    out[name] = f"link {pt[3]}, d={pt[8] * 1000:.1f} mm"
                    break
            if (
                held is not None
                and name not in out
                and pb.getClosestPoints(held, b, self.margin / 2, physicsClientId=c)
            ):
                out[name] = "touches the held item"
        return out

    def segment_valid(
        self, a: np.ndarray, b: np.ndarray, step: float = 0.02, ignore: AbstractSet[str] = frozenset()
    ) -> bool:
        n = max(2, int(np.ceil(np.max(np.abs(b - a)) / step)) + 1)
        return all(self.valid(a + (b - a) * t, ignore) for t in np.linspace(0, 1, n))

    def plan(
        self, start: np.ndarray, goal: np.ndarray, ignore: AbstractSet[str] = frozenset()
    ) -> list[np.ndarray] | None:
        """A collision-free path start -> goal (straight if that is free), or None."""
        self.start_invalid = not self.valid(start, ignore)
        self.goal_invalid = not self.valid(goal, ignore)
        if self.start_invalid or self.goal_invalid:
            return None
        if self.segment_valid(start, goal, ignore=ignore):
            return densify([start, goal])
        ob, og = self.ob, self.og
        self._reseed()  # before OMPL creates this solve's random generators
        space = ob.RealVectorStateSpace(7)
        bounds = ob.RealVectorBounds(7)
        for i in range(7):
            bounds.setLow(i, float(self.robot.lower[i]))
            bounds.setHigh(i, float(self.robot.upper[i]))
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(lambda s: self.valid(np.array([s[i] for i in range(7)]), ignore))
        ss.getSpaceInformation().setStateValidityCheckingResolution(0.005)
        st, gl = space.allocState(), space.allocState()
        for i in range(7):
            st[i], gl[i] = float(start[i]), float(goal[i])
        ss.setStartAndGoalStates(st, gl)
        ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
        if not ss.solve(self._budget(self.max_checks)) or not ss.haveExactSolutionPath():
            return None
        ss.simplifySolution(self._budget(self.simplify_checks))
        path = ss.getSolutionPath()
        way = [np.array([path.getState(k)[i] for i in range(7)]) for k in range(path.getStateCount())]
        return densify(way)

    def _reseed(self) -> None:
        """Seed OMPL for the next solve from (seed, solves so far). OMPL hands every new random
        generator (planner, nearest-neighbour structure, simplifier) a seed drawn from one
        process-wide sequence; re-seeding that sequence makes what is drawn next depend on this
        planner only. OMPL logs a re-seed after its first draw as an error: silenced here."""
        ou = self.ou
        state = np.random.SeedSequence([self.seed, self.solves]).generate_state(1)[0]
        ou.setLogLevel(ou.LOG_NONE)
        ou.RNG.setSeed(int(state) % (2**31 - 1) + 1)
        ou.setLogLevel(ou.LOG_ERROR)
        self.solves += 1

    def _budget(self, checks: int) -> Any:
        """Stop after ``checks`` more collision checks, or, as a safety net, after time_limit
        seconds: a stop by the clock is counted in ``clock_stops`` and logged as a warning,
        because the path then depends on the machine."""
        start, deadline = self.checks, time.perf_counter() + self.time_limit
        fired = False

        def done() -> bool:
            nonlocal fired
            if self.checks - start >= checks or fired:
                return True
            if time.perf_counter() > deadline:
                fired = True
                self.clock_stops += 1
                log.warning(
                    "motion planning stopped by its %.0f s safety net after %d of %d collision "
                    "checks: the path depends on the machine's speed",
                    self.time_limit,
                    self.checks - start,
                    checks,
                )
            return fired

        return self.ob.PlannerTerminationCondition(done)


def densify(way: list[np.ndarray], step: float = 0.01) -> list[np.ndarray]:
    """The path through ``way`` with no joint moving more than ``step`` between states."""
    out = [way[0]]
    for a, b in zip(way, way[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        out += [a + (b - a) * t for t in np.linspace(0, 1, n + 1)[1:]]
    return out


class _Client:
    """The pybullet module bound to one physics client (so Panda works on either world)."""

    def __init__(self, pb: Any, cid: int):
        self._pb, self._cid = pb, cid

    PURE = {
        "getQuaternionFromEuler",
        "getEulerFromQuaternion",
        "multiplyTransforms",
        "invertTransform",
        "getMatrixFromQuaternion",
        "getAxisAngleFromQuaternion",
        "getQuaternionSlerp",
        "getDifferenceQuaternion",
        "computeViewMatrix",
        "computeProjectionMatrixFOV",
        "connect",
        "disconnect",
    }

    def __getattr__(self, name: str) -> Any:
        attr = getattr(self._pb, name)
        if callable(attr) and name[0].islower() and name not in self.PURE:

            def bound(*a: Any, **kw: Any) -> Any:
                kw.setdefault("physicsClientId", self._cid)
                return attr(*a, **kw)

            return bound
        return attr
