"""Robots behind one small interface; the Franka Panda from ``pybullet_data``.

World frame: table top at z = 0, z up, metres; quaternions in PyBullet order (x, y, z, w).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, Protocol

import numpy as np

DOWN_ROLL = np.pi  # roll that points the hand's z axis down


class Robot(Protocol):
    """What the task layer needs from an arm with a parallel gripper."""

    body: int
    arm_joints: list[int]
    ee_link: int
    max_opening: float

    def ik(self, position: np.ndarray, yaw: float) -> np.ndarray | None: ...
    def set_joints(self, q: np.ndarray) -> None: ...
    def joints(self) -> np.ndarray: ...
    def command(self, q: np.ndarray) -> None: ...
    def grip(self, width: float, force: float) -> None: ...
    def finger_links(self) -> list[int]: ...


FINGER_LENGTH = 0.15  # long fingers (m), like the paper's custom 3D-printed fingers
FINGER_THICKNESS = 0.006  # thin enough for the 2 x 5 mm gap between padded items


@lru_cache(maxsize=1)
def long_finger_urdf() -> str:
    """Path of a Panda URDF whose fingers are ``FINGER_LENGTH`` long boxes: with the stock
    5 cm fingers the 20 cm wide hand hits the walls of a box before a low item reaches the
    floor. The arm and hand are the stock model from ``pybullet_data``."""
    import os
    import re
    import tempfile

    import pybullet_data

    src_dir = os.path.join(pybullet_data.getDataPath(), "franka_panda")
    text = open(os.path.join(src_dir, "panda.urdf"), encoding="utf-8").read()
    text = text.replace("package://meshes", os.path.join(src_dir, "meshes"))
    half = FINGER_LENGTH / 2

    def finger(name: str, sign: str) -> str:
        box = (
            f'<origin rpy="0 0 0" xyz="0 {sign}{FINGER_THICKNESS / 2:.4f} {half:.4f}"/>'
            f'<geometry><box size="0.02 {FINGER_THICKNESS:.4f} {FINGER_LENGTH:.4f}"/>'
            "</geometry>"
        )
        return (
            f'<link name="{name}"><contact><friction_anchor/><stiffness value="30000.0"/>'
            '<damping value="1000.0"/><spinning_friction value="0.1"/><lateral_friction '
            'value="1.5"/></contact><inertial><origin rpy="0 0 0" xyz="0 0 0.05"/><mass '
            'value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" '
            f'izz="0.001"/></inertial><visual>{box}<material name="panda_white"/></visual>'
            f"<collision>{box}</collision></link>"
        )

    for name, sign in (("panda_leftfinger", ""), ("panda_rightfinger", "-")):
        text = re.sub(rf'<link name="{name}">.*?</link>', finger(name, sign), text, flags=re.S)
    tip = 0.0584 + FINGER_LENGTH - 0.01
    text = re.sub(
        r'(<joint name="panda_grasptarget_hand".*?xyz=")0 0 0.105(")',
        rf"\g<1>0 0 {tip:.4f}\g<2>",
        text,
        flags=re.S,
    )
    out = os.path.join(tempfile.gettempdir(), f"ipack_panda_long_{os.getpid()}.urdf")
    with open(out, "w", encoding="utf-8") as f:
        f.write(text)
    return out


class Panda:
    """Franka Panda (7 joints, two prismatic fingers opening 0.04 m each); ``long_fingers``
    swaps the stock fingers for ``FINGER_LENGTH`` long ones (see ``long_finger_urdf``)."""

    HOME = np.array([0.0, -0.6, 0.0, -2.3, 0.0, 1.75, 0.785])
    #: Folded back over the base, out of the camera's view of the table and boxes.
    VIEW = np.array([0.0, -1.75, 0.0, -3.0, 0.0, 1.3, 0.785])
    max_opening = 0.08

    def __init__(self, p: Any, base: tuple[float, float, float] = (0.0, 0.0, 0.0), long_fingers: bool = True):
        import pybullet_data

        self.p = p
        p.setAdditionalSearchPath(pybullet_data.getDataPath())
        urdf = long_finger_urdf() if long_fingers else "franka_panda/panda.urdf"
        self.body = p.loadURDF(
            urdf, basePosition=base, useFixedBase=True, flags=p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT
        )
        names = {p.getJointInfo(self.body, j)[12].decode(): j for j in range(p.getNumJoints(self.body))}
        self.arm_joints = list(range(7))
        self.fingers = [names["panda_leftfinger"], names["panda_rightfinger"]]
        self.ee_link = names["panda_grasptarget"]
        info = [p.getJointInfo(self.body, j) for j in self.arm_joints]
        self.lower = np.array([i[8] for i in info])
        self.upper = np.array([i[9] for i in info])
        self.max_force = np.array([i[10] for i in info])
        for f in self.fingers:
            p.changeDynamics(self.body, f, lateralFriction=1.5, spinningFriction=0.01, frictionAnchor=1)
        self.set_joints(self.HOME)
        self.open_fingers()

    def finger_links(self) -> list[int]:
        return list(self.fingers)

    def down(self, yaw: float) -> list[float]:
        """Quaternion (x, y, z, w) of a top-down hand whose fingers close along ``yaw``."""
        return list(self.p.getQuaternionFromEuler([DOWN_ROLL, 0.0, yaw + np.pi / 2]))

    def ik(
        self, position: np.ndarray, yaw: float, tol: float = 0.004, seed: np.ndarray | None = None
    ) -> np.ndarray | None:
        """Joint angles that put the grasp frame at ``position`` pointing down (None if
        unreachable within ``tol``); tried from ``seed``, the current joints and home."""
        p = self.p
        quat = self.down(yaw)
        saved = self.joints()
        best = None
        rests = [r for r in (seed, saved, self.HOME) if r is not None]
        for rest in rests:
            self.set_joints(rest)
            q = np.array(
                p.calculateInverseKinematics(
                    self.body,
                    self.ee_link,
                    list(position),
                    quat,
                    lowerLimits=list(self.lower),
                    upperLimits=list(self.upper),
                    jointRanges=list(self.upper - self.lower),
                    restPoses=list(rest),
                    maxNumIterations=400,
                    residualThreshold=1e-6,
                )
            )[:7]
            q = np.clip(q, self.lower, self.upper)
            self.set_joints(q)
            ls = p.getLinkState(self.body, self.ee_link, computeForwardKinematics=True)
            err = np.linalg.norm(np.array(ls[4]) - position)
            ang = abs(abs(float(np.dot(ls[5], quat))) - 1.0)
            if err < tol and ang < 1e-3:
                best = q
                break
        self.set_joints(saved)
        return best

    def set_joints(self, q: np.ndarray) -> None:
        for j, v in zip(self.arm_joints, q):
            self.p.resetJointState(self.body, j, float(v))

    def joints(self) -> np.ndarray:
        return np.array([s[0] for s in self.p.getJointStates(self.body, self.arm_joints)])

    def command(self, q: np.ndarray) -> None:
        self.p.setJointMotorControlArray(
            self.body,
            self.arm_joints,
            self.p.POSITION_CONTROL,
            targetPositions=list(q),
            forces=list(self.max_force),
            positionGains=[0.3] * 7,
        )

    def grip(self, width: float, force: float = 40.0) -> None:
        """Drive both fingers towards an opening of ``width`` metres with at most ``force``."""
        half = float(np.clip(width / 2, 0.0, 0.04))
        self.p.setJointMotorControlArray(
            self.body,
            self.fingers,
            self.p.POSITION_CONTROL,
            targetPositions=[half, half],
            forces=[force, force],
        )

    def open_fingers(self) -> None:
        for f in self.fingers:
            self.p.resetJointState(self.body, f, 0.04)
        self.grip(self.max_opening)

    def opening(self) -> float:
        return float(sum(s[0] for s in self.p.getJointStates(self.body, self.fingers)))

    def ee_pose(self) -> tuple[np.ndarray, np.ndarray]:
        ls = self.p.getLinkState(self.body, self.ee_link, computeForwardKinematics=True)
        return np.array(ls[4]), np.array(ls[5])
