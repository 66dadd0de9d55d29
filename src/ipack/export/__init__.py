"""Exporters for robotics users: MJCF (MuJoCo, also ``pybullet.loadMJCF``), PyBullet
primitive lists and ROS 2 ``moveit_msgs/CollisionObject`` JSON.

Frames: every pose is given in the container frame of ipack (origin at the inner floor's min
corner, x along L, y along W, z up, metres) shifted by ``origin`` (the container frame's
position in the target frame). Quaternion order is stated per format: MJCF ``w x y z``,
PyBullet and ROS ``x y z w``.
"""

from ipack.export.collision_objects import (
    from_collision_objects,
    to_collision_objects,
    to_pybullet_primitives,
)
from ipack.export.mjcf import to_mjcf

__all__ = ["from_collision_objects", "to_collision_objects", "to_mjcf", "to_pybullet_primitives"]
