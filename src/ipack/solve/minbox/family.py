"""Box families of one side ``a``, the geometric floors of a box, and the search's budget."""

from __future__ import annotations

import time

from ipack.model import Scene
from ipack.model.orientation import placed_dims
from ipack.solve.minbox.result import BoxShape
from ipack.typed import Vec3

PAPER_START = 0.5
PAPER_MARGIN = 0.005


class _Family:
    """The boxes of one search, a function of one side ``a`` (see ``ipack.solve.minbox``).

    A box of the paper family, ``(max(a, floor), a, a)``, stands on its end, as
    ``(a, a, max(a, floor))``, where an item does not fit it lying but fits it standing: an item
    that must stay upright and is taller than ``a`` (an egg carton, a bleach bottle). The box is
    the same, turned up, with the same volume; lying is kept wherever both fit (the paper's
    orientation), and the search tries the box turned up (``turned``) only where lying holds no
    packing: under gravity a packing can need the height that only the turned box has."""

    def __init__(self, scene: Scene, shape: BoxShape, ref: Vec3 | None):
        self.scene = scene
        self.shape = shape
        pad = scene.settings.padding
        self.floor = max(max(it.dims) for it in scene.items) + PAPER_MARGIN + 2 * pad
        self.ref = ref

    def dims(self, a: float) -> Vec3:
        if self.shape is BoxShape.PAPER:
            lying = (max(a, self.floor), a, a)
            if a < self.floor and not _fits_alone(self.scene, lying):
                standing = (a, a, self.floor)
                if _fits_alone(self.scene, standing):
                    return standing
            return lying
        if self.shape is BoxShape.CUBE:
            return (a, a, a)
        assert self.ref is not None
        return (a, a * self.ref[1] / self.ref[0], a * self.ref[2] / self.ref[0])

    def turned(self, a: float, d: Vec3) -> Vec3 | None:
        """The paper-family box ``d`` at ``a`` stood on its end, ``(a, a, floor)``, where ``d``
        lies and every item fits the standing box alone (None otherwise): the same box turned up,
        the same volume. Packings with upright items can fit one way up and not the other."""
        if self.shape is not BoxShape.PAPER or a >= self.floor or d[2] == self.floor:
            return None
        standing = (a, a, self.floor)
        return standing if _fits_alone(self.scene, standing) else None

    def start(self) -> float:
        return self.ref[0] if self.shape is BoxShape.PROPORTIONAL and self.ref else PAPER_START


def _volume(d: Vec3) -> float:
    return d[0] * d[1] * d[2]


def _fits_alone(scene: Scene, dims: Vec3) -> bool:
    """Does every item fit a box of ``dims`` on its own, in one of its allowed orientations?"""
    pad = scene.settings.padding
    kinds = {(it.dims, scene.allowed_orientations(it)) for it in scene.items}
    return all(
        any(
            d[0] + 2 * pad <= dims[0] and d[1] + 2 * pad <= dims[1] and d[2] <= dims[2]
            for d in (placed_dims(item_dims, k) for k in allowed)
        )
        for item_dims, allowed in kinds
    )


def _side_floor(scene: Scene, axis: int) -> float:
    """No box side can be shorter than what every item needs along ``axis`` alone."""
    pad = 2 * scene.settings.padding if axis < 2 else 0.0
    return (
        max(min(placed_dims(it.dims, k)[axis] for k in scene.allowed_orientations(it)) for it in scene.items)
        + pad
    )


def lower_bound(scene: Scene, fam: _Family) -> float:
    """Smallest ``a`` passing the volume bound and the largest-item bound (bisection)."""
    need = sum(it.box_volume for it in scene.items)

    def ok(a: float) -> bool:
        d = fam.dims(a)
        return _volume(d) >= need and _fits_alone(scene, d)

    lo, hi = 0.0, 1.0
    while not ok(hi):
        hi *= 2
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if ok(mid) else (mid, hi)
    return hi


class _Budget:
    """Seconds per solver call, capped by what is left of an optional whole-search budget.

    With deterministic solves the budget counts work, not the clock: every call is charged
    the full limit it is granted (deterministic seconds), so the same calls run on any machine."""

    def __init__(self, scene: Scene, time_limit: float | None, total: float | None):
        self.base = time_limit if time_limit is not None else scene.settings.time_limit
        self.total = total or None
        self.work = scene.settings.deterministic
        self.granted = 0.0
        self.deadline = time.perf_counter() + total if total and not self.work else None

    def limit(self, share: int = 1) -> float:
        """The limit of the next solver call (granting it, in deterministic mode): at most
        ``1 / share`` of what is left of the budget, where ``share`` is the number of calls the
        rest of the budget is still to pay for (``_Search.calls_left``): a call that cannot
        decide its box then leaves time for the others instead of spending the whole budget."""
        if self.total is None:
            return self.base
        share = max(1, share)
        if self.work:
            give = max(0.01, min(self.base, (self.total - self.granted) / share))
            self.granted += give
            return give
        assert self.deadline is not None
        return max(0.01, min(self.base, (self.deadline - time.perf_counter()) / share))

    def left(self) -> float:
        """Seconds (deterministic: granted work) left of the budget (infinite without one)."""
        if self.total is None:
            return float("inf")
        if self.work:
            return self.total - self.granted
        assert self.deadline is not None
        return self.deadline - time.perf_counter()

    @property
    def spent(self) -> bool:
        if self.total is None:
            return False
        if self.work:
            return self.granted >= self.total - 0.01
        assert self.deadline is not None
        return time.perf_counter() >= self.deadline - 0.01
