"""The pick-and-place task: items start lying flat on the table, are picked with top-down
friction grasps computed from their masks and depth, carried on collision-free paths and
placed at their planned poses, lowest first; everything is measured from the simulation.

An ``Episode`` is composed the dm_control way: it is given its world, its motion planner and
its random generator (``make_episode`` builds them from a seed); sensing (``sensing``), grasp
and place geometry (``placing``), start poses (``layout``), arm motions (``moves``) and
measurements (``recorder``) live in their own modules.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ipack.errors import IpackError
from ipack.execute.items import MAX_GRASP_WIDTH, grip_force, sim_geometry, sim_scene
from ipack.execute.layout import start_layout
from ipack.execute.motion import MotionPlanner
from ipack.execute.moves import Mover
from ipack.execute.placing import adjusted_grasp, grasp_point, grasp_problem, hand_over_target, turned_hand
from ipack.execute.recorder import Recorder
from ipack.execute.results import EpisodeResult, ItemResult
from ipack.execute.sensing import Sensor, name_masks, track
from ipack.model import Placement, Plan, Scene
from ipack.perception.geometry import Measured, measure
from ipack.perception.grasp import Grasp, top_down_grasp
from ipack.perception.tracking import left_its_place

log = logging.getLogger("ipack.execute")
#: Where the candidate containers stand (centre x, y), in order of the scene's list.
CONTAINER_SPOTS = ((0.36, 0.41), (0.36, -0.41), (0.72, 0.41), (0.72, -0.41))


@dataclass(frozen=True)
class EpisodeOptions:
    """How the robot works: grasp depth below the measured top, retries after a failed grasp,
    a GIF frame every ``gif_every`` steps (0: none), and the DEBUG-only attach mode."""

    grasp_z_offset: float = -0.012
    retries: int = 1
    gif_every: int = 0
    debug_attach: bool = False


@dataclass
class _Held:
    """An item in the hand after a successful pick: its grasp, measured footprint, hand yaw."""

    grasp: Grasp
    meas: Measured
    yaw: float


class Episode:
    """One pick-and-place episode of ``plan`` (for ``scene``) in ``world``, moving on paths of
    ``planner``; ``rng`` draws the start poses. ``close`` closes world and planner."""

    def __init__(
        self,
        world: Any,
        planner: MotionPlanner,
        rng: np.random.Generator,
        scene: Scene,
        plan: Plan,
        options: EpisodeOptions | None = None,
    ):
        if not plan.status.has_solution or plan.container_id is None:
            raise IpackError(f"the plan has no solution to execute ({plan.status.value})")
        self.world, self.planner, self.rng = world, planner, rng
        self.scene, self.plan = scene, plan
        self.options = options or EpisodeOptions()
        self.recorder = Recorder(scene, gif_every=self.options.gif_every)
        self.mover = Mover(world, planner, self.recorder)
        self.sensor: Sensor | None = None  # set up with the camera
        self.spawn: dict[str, tuple[float, float]] = {}  # where each item started (x, y)
        self.tracked: dict[str, np.ndarray] = {}  # item id -> its current table mask

    @property
    def results(self) -> dict[str, ItemResult]:
        return self.recorder.results

    @property
    def frames(self) -> list[np.ndarray]:
        return self.recorder.frames

    # -- set-up -------------------------------------------------------------------------
    def setup(self) -> None:
        """Containers at their spots, items at their start poses, the camera, the arm folded."""
        w = self.world
        for k, c in enumerate(self.scene.containers[: len(CONTAINER_SPOTS)]):
            w.add_container(c, CONTAINER_SPOTS[k])
        if self.plan.container_id not in w.containers:
            raise IpackError(
                f"container '{self.plan.container_id}' has no place on the table "
                f"(at most {len(CONTAINER_SPOTS)} containers)"
            )
        for s in start_layout(self.scene.items, self.rng):
            w.add_item(s.item, s.geom, s.x, s.y, s.yaw)
            self.spawn[s.item.id] = (s.x, s.y)
        self.sensor = Sensor(w, w.camera())
        w.robot.set_joints(w.robot.VIEW)
        w.robot.command(w.robot.VIEW)
        w.step(120)

    def _sense(self) -> Sensor:
        if self.sensor is None:
            raise IpackError("the episode is not set up (call setup first)")
        return self.sensor

    def identify(self) -> None:
        """Name the initial table masks once (here from the renderer's segmentation, standing
        in for the VLM's labels); afterwards identities come from Hungarian tracking."""
        masks, _, seg = self._sense().observe()
        self.tracked = name_masks(masks, seg, {iid: ib.body for iid, ib in self.world.items.items()})

    # -- the task -----------------------------------------------------------------------
    def pick(self, iid: str) -> _Held | None:
        """Grasp item ``iid`` from the table and lift it; None (with the cause) on failure."""
        w, r, mv, res = self.world, self.world.robot, self.mover, self.results[iid]
        sensor = self._sense()
        masks, depth, _ = sensor.observe()
        self.tracked = track(self.tracked, masks)
        mask = self.tracked.get(iid)
        if mask is None:
            res.cause = "not seen on the table"
            return None
        pts = sensor.points(depth, mask)
        g = top_down_grasp(pts, z_offset=self.options.grasp_z_offset)
        meas = measure(pts)
        problem = grasp_problem(g, len(pts))
        if problem is not None:
            res.cause = problem
            return None
        g = adjusted_grasp(g, meas)
        grasp = grasp_point(g)
        above = grasp + [0, 0, 0.20]
        q_above, gyaw = mv.ik_either(above, grasp, g.yaw)
        if q_above is None:
            res.cause = "pre-grasp unreachable"
            return None
        if not mv.move(q_above):
            res.cause = f"no collision-free path to the pre-grasp ({mv.last_failure})"
            return None
        r.grip(min(r.max_opening, g.width + 0.025))  # pre-shaped: clear of the neighbours
        w.step(30, self.recorder.monitor)
        # fingers resting on an edge within 2.5 cm still close on the item: the mask check
        # after the lift tells whether the grasp held
        if not mv.straight(above, grasp, gyaw, tol=0.025):
            res.cause = "grasp pose not reached (unreachable or blocked)"
            log.debug("%s: grasp not reached: hand %s, target %s", iid, np.round(r.ee_pose()[0], 3), grasp)
            mv.recover(iid)
            return None
        res.grip_force_n = grip_force(self.scene.item(iid))
        r.grip(0.0, force=res.grip_force_n)
        w.step(90, self.recorder.monitor)
        if self.options.debug_attach:
            mv.attach(iid)
        mv.straight(grasp, above, gyaw)  # a heavy item may sag a little: checked below
        # the item left its table position: nothing at table level overlaps its old mask
        low, _, _ = sensor.observe(max_height=w.items[iid].dims[2] + 0.02)
        z = w.pose(iid)[0][2]
        res.picked = bool(left_its_place(mask, low) and z > w.items[iid].dims[2] / 2 + 0.03)
        if not res.picked:
            log.debug(
                "%s: grasp failed: item at z %.3f, grasp %s yaw %.2f width %.3f", iid, z, grasp, gyaw, g.width
            )
            res.cause = "grasp failed (item left on the table)"
            mv.recover(iid)
            return None
        return _Held(g, meas, gyaw)

    def place(self, pl: Placement, held: _Held) -> None:
        """Carry the held item over its planned pose, lower it, release it and retreat."""
        w, r, mv, res = self.world, self.world.robot, self.mover, self.results[pl.item_id]
        iid = pl.item_id
        cb = w.containers[pl.container_id]
        target = (cb.origin + np.array(pl.center))[:2]
        hand_xy, hand_yaw, local = hand_over_target(target, held.grasp, held.yaw, held.meas, pl.orientation)
        gz = grasp_point(held.grasp)[2]
        place = np.array([hand_xy[0], hand_xy[1], pl.position[2] + gz + 0.006])
        over = place + [0, 0, max(0.12, cb.container.dims[2] + 0.05)]
        q_over = r.ik(over, hand_yaw)
        if q_over is None or r.ik(place, hand_yaw) is None:
            hand_xy, hand_yaw, local = turned_hand(target, hand_yaw, local, pl.orientation)
            place = np.array([hand_xy[0], hand_xy[1], place[2]])
            over = np.array([hand_xy[0], hand_xy[1], over[2]])
            q_over = r.ik(over, hand_yaw)
        cause = ""
        if q_over is None:
            cause = "pre-place unreachable"
        elif not mv.move_holding(iid, q_over):
            cause = f"no collision-free path to the pre-place ({mv.last_failure})"
        elif not mv.straight(over, place, hand_yaw):
            cause = "place pose not reached (unreachable or blocked)"
        if cause:
            res.cause = cause
            mv.recover(iid)
            return
        log.debug(
            "%s: before release at %s, planned centre %s",
            iid,
            np.round(w.pose(iid)[0] - cb.origin, 4),
            pl.center,
        )
        mv.detach()
        r.grip(min(r.max_opening, held.grasp.width + 0.01), force=20.0)
        w.step(90, self.recorder.monitor)
        mv.straight(place, over, hand_yaw)
        w.step(60, self.recorder.monitor)
        mv.move(r.VIEW)  # out of the camera's way before the next observation

    def pick_and_place(self, pl: Placement) -> None:
        """One attempt at item ``pl.item_id``: pick it, then place it as planned."""
        held = self.pick(pl.item_id)
        if held is not None:
            self.place(pl, held)

    def run(self) -> EpisodeResult:
        """Set up, pack every item lowest first (a failed grasp retried), measure the result."""
        t0 = time.perf_counter()
        self.setup()
        self.identify()
        order = sorted(self.plan.placements, key=lambda q: (round(q.position[2], 4), q.order))
        retries = self.options.retries
        for pl in order:
            res = self.results[pl.item_id]
            for attempt in range(1 + retries):
                res.attempts = attempt + 1
                self.pick_and_place(pl)
                self.mover.clear_hand(self.spawn)
                if res.picked or attempt == retries:
                    break
                log.debug("%s: attempt %d failed (%s); trying again", pl.item_id, attempt + 1, res.cause)
                res.cause = ""
        self.world.step(240, self.recorder.monitor)
        self.recorder.measure_final(self.world, self.plan)
        return self.recorder.result(
            self.world, self.plan, self.planner, time.perf_counter() - t0, self.options.debug_attach
        )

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


def make_episode(
    scene: Scene,
    plan: Plan,
    seed: int = 0,
    gui: bool = False,
    planner_time: float = 20.0,
    **options: Any,
) -> Episode:
    """An episode in a fresh world (headless unless ``gui``) with a planner and a generator
    seeded by ``seed``; ``options`` are ``EpisodeOptions`` fields."""
    from ipack.execute.world import SimWorld

    if not plan.status.has_solution or plan.container_id is None:
        raise IpackError(f"the plan has no solution to execute ({plan.status.value})")
    world = SimWorld(gui=gui)
    planner = MotionPlanner(time_limit=planner_time, seed=seed)
    return Episode(world, planner, np.random.default_rng(seed), scene, plan, EpisodeOptions(**options))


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
    ep = make_episode(run_scene, plan, seed=seed, **kw)
    return ep.run(), ep


__all__ = [
    "MAX_GRASP_WIDTH",
    "Episode",
    "EpisodeOptions",
    "EpisodeResult",
    "ItemResult",
    "make_episode",
    "run_episode",
    "sim_geometry",
    "sim_scene",
]
