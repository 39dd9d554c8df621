"""Building models interactively (book 3.10): rubber-band lines while a finger is down, and
polygons that taps extend and a button closes, kept as the book's start[] / numIndices[] arrays."""
from __future__ import annotations

import numpy as np


class RubberBand:
    """The line (or rectangle) from where the finger went down to where it is now, until it lifts;
    ``done`` collects the finished (start, end) pairs in clip coordinates."""

    def __init__(self) -> None:
        self.anchor: tuple[float, float] | None = None
        self.current: tuple[float, float] | None = None
        self.done: list[tuple[tuple[float, float], tuple[float, float]]] = []

    def attach(self, target) -> "RubberBand":
        target.addEventListener("touchstart", lambda e: self.begin(e.clipX, e.clipY))
        target.addEventListener("touchmove", lambda e: self.stretch(e.clipX, e.clipY))
        target.addEventListener("touchend", lambda e: self.finish(e.clipX, e.clipY))
        return self

    def begin(self, x: float, y: float) -> None:
        self.anchor = self.current = (x, y)

    def stretch(self, x: float, y: float) -> None:
        if self.anchor is not None:
            self.current = (x, y)

    def finish(self, x: float, y: float) -> None:
        if self.anchor is not None:
            self.done.append((self.anchor, (x, y)))
        self.anchor = self.current = None

    @property
    def active(self) -> tuple[tuple[float, float], tuple[float, float]] | None:
        return (self.anchor, self.current) if self.anchor is not None else None


class PolygonBuilder:
    """cad2's arrays: ``points``/``colors`` of every vertex, polygon i is start[i] .. start[i] + count[i];
    ``add`` appends a vertex to the open polygon, ``close`` ends it (polygons of < 3 vertices are dropped)."""

    def __init__(self, capacity: int = 1024) -> None:
        self.capacity = capacity
        self.points = np.zeros((capacity, 2), dtype=np.float32)
        self.colors = np.zeros((capacity, 4), dtype=np.float32)
        self.index = 0
        self.start = [0]
        self.count = [0]

    def add(self, x: float, y: float, color) -> None:
        if self.index >= self.capacity:
            raise ValueError("PolygonBuilder is full (%d vertices)" % self.capacity)
        self.points[self.index] = (x, y)
        self.colors[self.index] = color
        self.index += 1
        self.count[-1] += 1

    def close(self) -> None:
        if self.count[-1] < 3:             # not a polygon yet: forget its points
            self.index -= self.count[-1]
            self.count[-1] = 0
            return
        self.start.append(self.index)
        self.count.append(0)

    def polygons(self) -> list[tuple[int, int]]:
        """(first, count) of every closed polygon, then the open one if it has vertices."""
        out = list(zip(self.start[:-1], self.count[:-1]))
        return out + ([(self.start[-1], self.count[-1])] if self.count[-1] else [])
