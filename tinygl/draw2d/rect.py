"""Integer rectangles and the dirty region a canvas accumulates (what changed since the last take)."""
from __future__ import annotations

from typing import Iterable, NamedTuple

MAX_DIRTY_RECTS = 16   # past this many, the two rectangles whose union wastes least are merged


class Rect(NamedTuple):
    """A pixel rectangle: columns x..x+w-1, rows y..y+h-1 (row 0 at the top). Empty when w or h <= 0."""
    x: int
    y: int
    w: int
    h: int

    @property
    def empty(self) -> bool:
        return self.w <= 0 or self.h <= 0

    @property
    def right(self) -> int:
        """One past the last column."""
        return self.x + self.w

    @property
    def bottom(self) -> int:
        """One past the last row."""
        return self.y + self.h

    @property
    def area(self) -> int:
        return 0 if self.empty else self.w * self.h

    def intersect(self, other: "Rect") -> "Rect":
        x0, y0 = max(self.x, other.x), max(self.y, other.y)
        x1, y1 = min(self.right, other.right), min(self.bottom, other.bottom)
        return Rect(x0, y0, max(0, x1 - x0), max(0, y1 - y0))

    def union(self, other: "Rect") -> "Rect":
        """The smallest rectangle holding both (an empty one counts as nothing)."""
        if self.empty:
            return other
        if other.empty:
            return self
        x0, y0 = min(self.x, other.x), min(self.y, other.y)
        return Rect(x0, y0, max(self.right, other.right) - x0, max(self.bottom, other.bottom) - y0)

    def contains(self, x: int, y: int) -> bool:
        return self.x <= x < self.right and self.y <= y < self.bottom


def bounds(x0: int, y0: int, x1: int, y1: int) -> Rect:
    """The rectangle of inclusive corners (x0, y0)-(x1, y1), either order."""
    if x1 < x0:
        x0, x1 = x1, x0
    if y1 < y0:
        y0, y1 = y1, y0
    return Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)


def _area(b: tuple[int, int, int, int]) -> int:
    return (b[2] - b[0]) * (b[3] - b[1])


def _join(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> tuple[int, int, int, int]:
    return min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3])


def _overlap_area(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> int:
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return w * h if w > 0 and h > 0 else 0


class DirtyRegion:
    """The rectangles drawn into since the last take(): overlapping ones are merged while the union
    costs no more pixels than the two apart, and the list stays at most MAX_DIRTY_RECTS long.
    (Kept as (x0, y0, x1, y1) tuples, ends exclusive: add() runs once per drawing call.)"""

    def __init__(self) -> None:
        self._boxes: list[tuple[int, int, int, int]] = []

    def add(self, r) -> None:
        x, y, w, h = r
        if w <= 0 or h <= 0:
            return
        box = (x, y, x + w, y + h)
        for q in self._boxes:                      # the common case: inside what is dirty already
            if q[0] <= box[0] and q[1] <= box[1] and box[2] <= q[2] and box[3] <= q[3]:
                return
        merged = True
        while merged:
            merged = False
            for i, q in enumerate(self._boxes):
                u = _join(q, box)
                if _area(u) <= _area(q) + _area(box) - _overlap_area(q, box):
                    box = u
                    del self._boxes[i]
                    merged = True
                    break
        self._boxes.append(box)
        while len(self._boxes) > MAX_DIRTY_RECTS:
            self._merge_cheapest_pair()

    def _merge_cheapest_pair(self) -> None:
        bs = self._boxes
        best = None
        for i in range(len(bs)):
            for j in range(i + 1, len(bs)):
                waste = _area(_join(bs[i], bs[j])) - _area(bs[i]) - _area(bs[j])
                if best is None or waste < best[0]:
                    best = (waste, i, j)
        _, i, j = best
        u = _join(bs[i], bs[j])
        del bs[j], bs[i]
        self.add(Rect(u[0], u[1], u[2] - u[0], u[3] - u[1]))

    def extend(self, rects: Iterable[Rect]) -> None:
        for r in rects:
            self.add(r)

    @property
    def rects(self) -> list[Rect]:
        """The current dirty rectangles (a copy), in the order they were first touched."""
        return [Rect(b[0], b[1], b[2] - b[0], b[3] - b[1]) for b in self._boxes]

    @property
    def bbox(self) -> Rect:
        """One rectangle around all of them (empty when nothing is dirty)."""
        if not self._boxes:
            return Rect(0, 0, 0, 0)
        x0, y0 = min(b[0] for b in self._boxes), min(b[1] for b in self._boxes)
        return Rect(x0, y0, max(b[2] for b in self._boxes) - x0, max(b[3] for b in self._boxes) - y0)

    def take(self) -> list[Rect]:
        """The dirty rectangles, and forget them (call once per frame sent)."""
        rects = self.rects
        self._boxes = []
        return rects

    def __bool__(self) -> bool:
        return bool(self._boxes)

    def __len__(self) -> int:
        return len(self._boxes)
