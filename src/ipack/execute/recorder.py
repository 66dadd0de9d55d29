"""Measurements of an episode: peak loads and grip forces while the simulation runs, frames for
an animation, motion-planning counts, and the final poses compared with the plan."""

from __future__ import annotations

from collections import deque
from typing import Any

import numpy as np

from ipack.execute.items import crush_limit
from ipack.execute.placing import inside_container, turned_quarter, yaw_error_deg
from ipack.execute.results import EpisodeResult, ItemResult
from ipack.model import Placement, Plan, Scene, Status

#: Loads are sampled every this many simulation steps ...
SAMPLE_EVERY = 4
#: ... and their peaks taken over a moving average of this many samples (0.1 s): single-step
#: solver impulses are not forces.
AVERAGE_OVER = 6


def yaw_of(quat: np.ndarray, p: Any) -> float:
    """World yaw of a PyBullet quaternion (x, y, z, w)."""
    return float(p.getEulerFromQuaternion(list(quat))[2])


class Recorder:
    """Everything an episode measures; ``monitor`` is the per-step callback of the world."""

    def __init__(self, scene: Scene, gif_every: int = 0):
        self.scene = scene
        self.results = {it.id: ItemResult(it.id, crush_limit_n=crush_limit(it)) for it in scene.items}
        self.motion_plans = self.motion_failures = 0
        self.frames: list[np.ndarray] = []
        self.gif_every = gif_every
        self.steps = 0
        self._hist: dict[str, deque] = {}

    def monitor(self, w: Any) -> None:
        """Per simulation step: sample loads on and grip forces at every item; grab a frame."""
        self.steps += 1
        if self.steps % SAMPLE_EVERY:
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
            hist = self._hist.setdefault(iid, deque(maxlen=AVERAGE_OVER))
            hist.append((load, grip))
            r = self.results[iid]
            r.peak_load_n = max(r.peak_load_n, sum(h[0] for h in hist) / len(hist))
            r.peak_grip_n = max(r.peak_grip_n, sum(h[1] for h in hist) / len(hist))
        if self.gif_every and self.steps % self.gif_every == 0:
            rgb, _, _ = w.render()
            self.frames.append(rgb)

    def measure_final(self, w: Any, plan: Plan) -> None:
        """Per item: in the container or not, distance and yaw from its planned pose, damage."""
        cb = w.containers[plan.container_id]
        for iid, res in self.results.items():
            pos, quat = w.pose(iid)
            local = pos - cb.origin
            ib = w.items[iid]
            res.placed = inside_container(local, cb.container.dims, ib.dims[2])
            pl = plan.placement(iid)
            res.position_error_m = float(np.linalg.norm(local - np.array(pl.center)))
            if ib.geom == "box":  # yaw is meaningless for cylinders and spheres
                res.yaw_error_deg = yaw_error_deg(yaw_of(quat, w.p), pl.orientation)
            res.success = bool(res.picked and res.placed)
            if res.picked and not res.placed and not res.cause:
                res.cause = "fell or was pushed out of the container"
            res.damaged = bool(res.crush_limit_n is not None and res.peak_load_n > res.crush_limit_n)

    def settled_plan(self, w: Any, plan: Plan) -> Plan:
        """The plan as it physically ended up: each item's settled box in the container frame
        (yaw rounded to 90 degrees); unvalidated by design."""
        cb = w.containers[plan.container_id]
        pls = []
        for k, iid in enumerate(sorted(self.results, key=lambda i: w.pose(i)[0][2])):
            pos, quat = w.pose(iid)
            ib = w.items[iid]
            turned = turned_quarter(yaw_of(quat, w.p))
            dims = (ib.dims[1], ib.dims[0], ib.dims[2]) if turned else ib.dims
            cx, cy, cz = (float(v) for v in pos - cb.origin)
            centre = (cx, cy, cz)
            pls.append(
                Placement(
                    item_id=iid,
                    container_id=cb.container.id,
                    position=(cx - dims[0] / 2, cy - dims[1] / 2, cz - dims[2] / 2),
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
            constraints=plan.constraints,
            message="settled poses after execution (measured, not validated)",
        )

    def result(self, w: Any, plan: Plan, planner: Any, wall_s: float, debug_attach: bool) -> EpisodeResult:
        """The episode's report, after ``measure_final``: success, consistency and density of
        the plan and of what settled in the container."""
        from ipack.metrics import consistency, density

        scene = self.scene
        settled = self.settled_plan(w, plan)
        inside = [iid for iid, r in self.results.items() if r.placed]
        rep_plan = consistency(scene, plan, strict=False)
        sub = settled.model_copy(
            update={"placements": tuple(p for p in settled.placements if p.item_id in inside)}
        )
        rep_set = consistency(scene, sub, strict=False)
        vol = sum(scene.item(i).box_volume for i in inside)
        L, W, H = plan.container_dims  # type: ignore[misc]
        items = list(self.results.values())
        return EpisodeResult(
            scene=scene.name,
            container_id=plan.container_id,
            success_rate=sum(r.success for r in items) / len(items),
            items=items,
            C_plan=rep_plan.c,
            C_settled=rep_set.c,
            N_o_plan=rep_plan.n_o,
            N_o_settled=rep_set.n_o,
            density_plan=density(scene, plan),
            density_settled=vol / (L * W * H),
            wall_s=wall_s,
            sim_s=w.time,
            motion_plans=self.motion_plans,
            motion_failures=self.motion_failures,
            collision_checks=planner.checks,
            motion_clock_stops=planner.clock_stops,
            debug_attach=debug_attach,
            note=(
                "DEBUG: objects attached to the gripper by a constraint; not a manipulation result"
                if debug_attach
                else "friction grasps"
            ),
            settled_plan=settled.model_dump(mode="json"),
        )
