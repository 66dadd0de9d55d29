"""A uniform grid over the container floor: placed boxes hashed by the cells their footprints
cover, so the heuristic looks at the boxes near a candidate point, not at every placed box."""

from __future__ import annotations

#: A placed box: item index, x, y, z, dx, dy, dz (grid units), whether its top is flat.
Placed = tuple[int, int, int, int, int, int, int, bool]


class FloorIndex:
    """Placed boxes by floor cell (``cell`` grid units square)."""

    def __init__(self, cell: int):
        self.cell = max(1, cell)
        self.cells: dict[tuple[int, int], list[int]] = {}
        self.boxes: list[Placed] = []

    def add(self, box: Placed) -> None:
        """Register ``box`` in every cell its footprint covers."""
        n, c = len(self.boxes), self.cell
        self.boxes.append(box)
        _, x, y, _, dx, dy, _, _ = box
        for cx in range(x // c, (x + max(dx, 1) - 1) // c + 1):
            for cy in range(y // c, (y + max(dy, 1) - 1) // c + 1):
                self.cells.setdefault((cx, cy), []).append(n)

    def near(self, x0: int, y0: int, x1: int, y1: int) -> list[Placed]:
        """Every placed box whose footprint meets the closed rectangle [x0, x1] x [y0, y1]
        (and possibly a few more), each once."""
        c, cells = self.cell, self.cells
        found: set[int] = set()
        for cx in range(x0 // c, x1 // c + 1):
            for cy in range(y0 // c, y1 // c + 1):
                hit = cells.get((cx, cy))
                if hit:
                    found.update(hit)
        boxes = self.boxes
        return [boxes[k] for k in found]

    def at(self, x: int, y: int) -> list[Placed]:
        """The placed boxes whose footprints may hold the point (x, y)."""
        hit = self.cells.get((x // self.cell, y // self.cell), [])
        return [self.boxes[k] for k in hit]
