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


class DirtyRegion:
    """The rectangles drawn into since the last take(): overlapping ones are merged while the union
    costs no more pixels than the two apart, and the list stays at most MAX_DIRTY_RECTS long."""

    def __init__(self) -> None:
        self._rects: list[Rect] = []

    def add(self, r: Rect) -> None:
        if r.empty:
            return
        merged = True
        while merged:
            merged = False
            for i, q in enumerate(self._rects):
                u = q.union(r)
                if u.area <= q.area + r.area - q.intersect(r).area:
                    r = u
                    del self._rects[i]
                    merged = True
                    break
        self._rects.append(r)
        while len(self._rects) > MAX_DIRTY_RECTS:
            self._merge_cheapest_pair()

    def _merge_cheapest_pair(self) -> None:
        rs = self._rects
        best = None
        for i in range(len(rs)):
            for j in range(i + 1, len(rs)):
                waste = rs[i].union(rs[j]).area - rs[i].area - rs[j].area
                if best is None or waste < best[0]:
                    best = (waste, i, j)
        _, i, j = best
        u = rs[i].union(rs[j])
        del rs[j], rs[i]
        self.add(u)

    def extend(self, rects: Iterable[Rect]) -> None:
        for r in rects:
            self.add(Rect(*r))

    @property
    def rects(self) -> list[Rect]:
        """The current dirty rectangles (a copy), in the order they were first touched."""
        return list(self._rects)

    @property
    def bbox(self) -> Rect:
        """One rectangle around all of them (empty when nothing is dirty)."""
        out = Rect(0, 0, 0, 0)
        for r in self._rects:
            out = out.union(r)
        return out

    def take(self) -> list[Rect]:
        """The dirty rectangles, and forget them (call once per frame sent)."""
        rects, self._rects = self._rects, []
        return rects

    def __bool__(self) -> bool:
        return bool(self._rects)

    def __len__(self) -> int:
        return len(self._rects)
