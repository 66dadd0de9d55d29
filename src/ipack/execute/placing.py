"""Grasp and place geometry (pure numpy): which grasp a measured item gets, where the hand goes
so that the item lands at its planned pose, and how the settled item compares with the plan.

Frames: world z up, table top at z = 0 (metres); a container's frame has its origin at the
inner floor's min corner, axes parallel to the world's.
"""

from __future__ import annotations

import math

import numpy as np

from ipack.execute.items import MAX_GRASP_WIDTH
from ipack.perception.geometry import Measured
from ipack.perception.grasp import Grasp

#: Lowest grasp height (m): fingers closing lower would scrape the table.
MIN_GRASP_Z = 0.012
#: A footprint whose short side is above this share of its long side counts as round.
ROUND_FOOTPRINT = 0.87


def wrap(a: float, period: float) -> float:
    """``a`` wrapped into [-period / 2, period / 2)."""
    return (a + period / 2) % period - period / 2


def grasp_problem(g: Grasp, n_points: int) -> str | None:
    """Why the grasp cannot be tried (None: it can)."""
    if g.width > MAX_GRASP_WIDTH:
        return f"too wide for the gripper ({g.width * 1000:.0f} mm)"
    if g.width < 0.01 or n_points < 30:
        return "its mask is too small to compute a grasp (occluded or mis-tracked)"
    return None


def adjusted_grasp(g: Grasp, meas: Measured) -> Grasp:
    """A round (or square) footprint can be held from any side: close along x, so that no
    finger reaches towards the boxes, which stand at +-y."""
    if meas.dims[1] > ROUND_FOOTPRINT * meas.dims[0]:
        return Grasp(position=g.position, yaw=0.0, width=meas.dims[1])
    return g


def grasp_point(g: Grasp) -> np.ndarray:
    """Where the hand closes (world), never lower than ``MIN_GRASP_Z``."""
    return np.array([g.position[0], g.position[1], max(g.position[2], MIN_GRASP_Z)])


def planned_yaw(orientation: int) -> float:
    """World yaw of an item's long side in a container for a plan orientation (0 or 1)."""
    return 0.0 if orientation == 0 else math.pi / 2


def _rotate(v: np.ndarray, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def hand_over_target(
    target_xy: np.ndarray, g: Grasp, hand_yaw: float, meas: Measured, orientation: int
) -> tuple[np.ndarray, float, np.ndarray]:
    """Hand position (x, y) and yaw that put the held item's centre over ``target_xy`` with
    its long side as planned, and the grasp's offset from the item centre in the item frame.
    ``hand_yaw`` is the yaw the item was grasped with."""
    yaw_item = meas.yaw
    yaw_target = planned_yaw(orientation)
    yaw = wrap(yaw_target + (hand_yaw - yaw_item), 2 * math.pi)
    c, s = math.cos(yaw_item), math.sin(yaw_item)
    off = np.array(g.position[:2]) - np.array(meas.centre)
    local = np.array([c * off[0] + s * off[1], -s * off[0] + c * off[1]])
    return target_xy + _rotate(local, yaw_target), yaw, local


def turned_hand(
    target_xy: np.ndarray, yaw: float, local: np.ndarray, orientation: int
) -> tuple[np.ndarray, float, np.ndarray]:
    """The same placement with the hand turned by 180 degrees (it holds the item the same way)."""
    local = -local
    return target_xy + _rotate(local, planned_yaw(orientation)), wrap(yaw + math.pi, 2 * math.pi), local


def inside_container(local: np.ndarray, dims: tuple[float, float, float], height: float) -> bool:
    """Whether an item centre ``local`` (container frame) of an item ``height`` tall lies in
    the container of ``dims`` (1 cm tolerance at the walls and floor, 3 cm above the rim)."""
    L, W, H = dims
    return bool(
        -0.01 <= local[0] <= L + 0.01
        and -0.01 <= local[1] <= W + 0.01
        and -0.01 <= local[2] - height / 2
        and local[2] <= H + 0.03
    )


def yaw_error_deg(yaw: float, orientation: int) -> float:
    """How far (degrees, modulo 180) a box's yaw is from its planned yaw."""
    return abs(math.degrees(wrap(yaw - planned_yaw(orientation), math.pi)))


def turned_quarter(yaw: float) -> bool:
    """Whether a settled yaw is nearer 90 than 0 degrees (modulo 180)."""
    return abs(wrap(yaw, math.pi)) > math.pi / 4
