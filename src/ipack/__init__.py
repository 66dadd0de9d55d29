"""ipack: intuitive, constraint-aware bin packing of groceries and household items.

Flat public API::

    import ipack
    scene = ipack.load_scene("scene.yaml")
    plan = ipack.plan(scene)          # knowledge-base constraints, then a validated Plan
    plan.derivation.generated         # what the generator added
    ipack.validate(scene, plan).ok    # (ipack.plan(scene, None): the scene's own constraints only)
"""

from ipack.errors import (
    InfeasibleError,
    IpackError,
    ItemFitError,
    MissingDependencyError,
    PlanInvalidError,
    SceneError,
    SimulationError,
    SolverError,
)
from ipack.model import (
    ConstraintDerivation,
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
from ipack.pipeline import derive, minbox, plan
from ipack.solve import available
from ipack.solve.minbox import MinBoxResult
from ipack.verify import validate

__version__ = "0.1.0"

__all__ = [
    "ConstraintDerivation",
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
    "SimulationError",
    "SolverError",
    "Settings",
    "Status",
    "__version__",
    "available",
    "derive",
    "load_plan",
    "load_scene",
    "minbox",
    "plan",
    "save_json",
    "scene_from_data",
    "validate",
]
