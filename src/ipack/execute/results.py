"""What an episode reports: per item and for the whole episode (all measured in simulation)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any


@dataclass
class ItemResult:
    item_id: str
    picked: bool = False
    placed: bool = False
    success: bool = False
    cause: str = ""
    position_error_m: float | None = None
    yaw_error_deg: float | None = None
    peak_load_n: float = 0.0  # from other items (and the arm) pressing on it, not supports
    peak_grip_n: float = 0.0  # from the fingers
    grip_force_n: float | None = None  # commanded per finger
    crush_limit_n: float | None = None  # load on top it survives (knowledge base)
    damaged: bool = False  # peak_load_n > crush_limit_n
    attempts: int = 0  # picks tried (a failed grasp is retried once by default)


@dataclass
class EpisodeResult:
    scene: str
    container_id: str | None
    success_rate: float
    items: list[ItemResult]
    C_plan: int | None = None
    C_settled: int | None = None
    N_o_plan: int | None = None
    N_o_settled: int | None = None
    density_plan: float | None = None
    density_settled: float | None = None
    wall_s: float = 0.0
    sim_s: float = 0.0
    motion_plans: int = 0
    motion_failures: int = 0
    collision_checks: int = 0
    #: motion solves that the planner's wall-clock safety net ended instead of its check budget
    #: (0 on a run that is reproducible on any machine)
    motion_clock_stops: int = 0
    debug_attach: bool = False
    note: str = ""
    settled_plan: dict = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return asdict(self)
