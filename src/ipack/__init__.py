"""ipack: intuitive, constraint-aware bin packing of groceries and household items.

Flat public API::

    import ipack
    scene = ipack.load_scene("scene.yaml")
    plan = ipack.plan(scene)          # validated Plan
    ipack.validate(scene, plan).ok
"""

from ipack.errors import (
    InfeasibleError,
    IpackError,
    ItemFitError,
    MissingDependencyError,
    PlanInvalidError,
    SceneError,
    SolverError,
)
from ipack.model import (
    Constraints,
    Container,
    Item,
    NoContact,
    NoStackOn,
    Placement,
    Plan,
    PreferBelow,
    Scene,
    Settings,
    Status,
    load_plan,
    load_scene,
    save_json,
    scene_from_data,
)
from ipack.solve import available, plan
from ipack.solve.minbox import MinBoxResult, minbox
from ipack.verify import validate

__version__ = "0.1.0"

__all__ = [
    "Constraints",
    "Container",
    "InfeasibleError",
    "IpackError",
    "Item",
    "ItemFitError",
    "MinBoxResult",
    "MissingDependencyError",
    "NoContact",
    "NoStackOn",
    "Placement",
    "Plan",
    "PlanInvalidError",
    "PreferBelow",
    "Scene",
    "SceneError",
    "SolverError",
    "Settings",
    "Status",
    "__version__",
    "available",
    "load_plan",
    "load_scene",
    "minbox",
    "plan",
    "save_json",
    "scene_from_data",
    "validate",
]
