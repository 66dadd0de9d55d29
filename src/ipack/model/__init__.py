"""The typed data model every pipeline stage speaks (pydantic v2, SI units)."""

from ipack.model.constraints import Constraint, Constraints, NoContact, NoStackOn, PreferBelow
from ipack.model.io import load_plan, load_scene, save_json, scene_from_data
from ipack.model.item import Container, Item, Observation, Shape
from ipack.model.plan import FRAME_DOC, ConstraintDerivation, Objective, Placement, Plan, Status, Timings
from ipack.model.scene import OrientationPolicy, Scene, Settings

__all__ = [
    "FRAME_DOC",
    "Constraint",
    "ConstraintDerivation",
    "Constraints",
    "Container",
    "Item",
    "Observation",
    "NoContact",
    "PreferBelow",
    "NoStackOn",
    "Objective",
    "OrientationPolicy",
    "Placement",
    "Plan",
    "Scene",
    "Settings",
    "Shape",
    "Status",
    "Timings",
    "load_plan",
    "load_scene",
    "save_json",
    "scene_from_data",
]
