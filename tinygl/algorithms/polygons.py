"""Chapter 8.10-8.11.3: inside-outside tests, scan-line fill with the y-x bucket algorithm,
ear-clipping triangulation and flood fill.

Pixel (x, y) is the point (x, y) (its centre); a polygon is a sequence of (x, y) vertices. Edge
crossings are counted half-open in y (a scan line through a vertex counts the edges leaving it
upwards or downwards once each), which settles the singularities of 8.10.5.
"""
from __future__ import annotations

import bisect
import math
from typing import Sequence

import numpy as np

Point = tuple[float, float]


def crossing_edges(px: float, py: float, polygon: Sequence[Point]):
    """The edges a ray from (px, py) towards -x crosses: +1 for an edge going down (y increasing), -1 up."""
    n = len(polygon)
    for i in range(n):
        (x0, y0), (x1, y1) = polygon[i], polygon[(i + 1) % n]
        if (y0 <= py < y1) or (y1 <= py < y0):
            if x0 + (py - y0) * (x1 - x0) / (y1 - y0) <= px:
                yield 1 if y1 > y0 else -1


def inside_even_odd(px: float, py: float, polygon: Sequence[Point]) -> bool:
    """The crossing (odd-even) test: inside when a ray to infinity crosses an odd number of edges."""
    return sum(1 for _ in crossing_edges(px, py, polygon)) % 2 == 1


def winding_number(px: float, py: float, polygon: Sequence[Point]) -> int:
    """How many times the polygon's boundary winds around the point (signed crossings)."""
    return sum(crossing_edges(px, py, polygon))


def inside_winding(px: float, py: float, polygon: Sequence[Point]) -> bool:
    """The winding test: inside when the winding number is not zero (Figure 8.35)."""
    return winding_number(px, py, polygon) != 0


def edge_buckets(polygon: Sequence[Point], height: int) -> list[list[tuple[float, int]]]:
    """The y-x algorithm's data structure (Figure 8.46): one bucket per scan line 0..height-1, each
    holding the (x, direction) crossings of that line with the edges, kept sorted by insertion."""
    buckets: list[list[tuple[float, int]]] = [[] for _ in range(height)]
    n = len(polygon)
    for i in range(n):
        (x0, y0), (x1, y1) = polygon[i], polygon[(i + 1) % n]
        if y0 == y1:
            continue                                   # horizontal edges cross no scan line
        direction = 1 if y1 > y0 else -1
        if y1 < y0:                                    # from the lower end, so a shared edge gives equal x
            x0, y0, x1, y1 = x1, y1, x0, y0
        for y in range(max(0, math.ceil(y0)), min(height, math.ceil(y1))):   # y0 <= y < y1
            x = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
            bisect.insort(buckets[y], (x, direction))  # insertion sort within the bucket
    return buckets


def scanline_fill(polygon: Sequence[Point], width: int, height: int, rule: str = "evenodd") -> np.ndarray:
    """(height, width) bool mask of the pixels whose centres are inside, by the y-x algorithm:
    per scan line, the sorted crossings pair up into spans (even-odd) or open and close spans as
    the running winding number leaves and returns to zero (nonzero)."""
    if rule not in ("evenodd", "nonzero"):
        raise ValueError("rule must be 'evenodd' or 'nonzero', got %r" % (rule,))
    mask = np.zeros((height, width), bool)
    for y, crossings in enumerate(edge_buckets(polygon, height)):
        wind = 0
        for i in range(len(crossings) - 1):
            wind += crossings[i][1]
            inside = (i % 2 == 0) if rule == "evenodd" else wind != 0
            if inside:
                a = max(0, math.ceil(crossings[i][0]))
                b = min(width, math.ceil(crossings[i + 1][0]))     # span [a, b): half-open in x
                if a < b:
                    mask[y, a:b] = True
    return mask


def _cross(o: Point, a: Point, b: Point) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def signed_area(polygon: Sequence[Point]) -> float:
    """The shoelace area: positive when the vertices turn counter-clockwise in a y-up frame."""
    n = len(polygon)
    return 0.5 * sum(polygon[i][0] * polygon[(i + 1) % n][1] - polygon[(i + 1) % n][0] * polygon[i][1]
                     for i in range(n))


def ear_clip(polygon: Sequence[Point]) -> list[tuple[int, int, int]]:
    """Triangulate a simple polygon by cutting off ears: a convex corner whose triangle holds no
    other vertex. Returns n - 2 triangles as vertex-index triples, in the polygon's orientation."""
    n = len(polygon)
    if n < 3:
        raise ValueError("a polygon needs at least 3 vertices, got %d" % n)
    orient = 1.0 if signed_area(polygon) >= 0 else -1.0
    idx = list(range(n))
    tris = []
    while len(idx) > 3:
        for k in range(len(idx)):
            i, j, l = idx[k - 1], idx[k], idx[(k + 1) % len(idx)]
            a, b, c = polygon[i], polygon[j], polygon[l]
            if orient * _cross(a, b, c) <= 0:
                continue                               # reflex or collinear corner: not an ear
            if any(_in_triangle(polygon[m], a, b, c, orient) for m in idx if m not in (i, j, l)):
                continue
            break
        else:
            collinear = [k for k in range(len(idx))
                         if _cross(polygon[idx[k - 1]], polygon[idx[k]], polygon[idx[(k + 1) % len(idx)]]) == 0]
            if not collinear:
                raise ValueError("polygon is not simple: no ear left to cut")
            k = collinear[0]                           # a zero-area triangle keeps the count at n - 2
        tris.append((idx[k - 1], idx[k], idx[(k + 1) % len(idx)]))
        del idx[k]
    tris.append(tuple(idx))
    return tris


def _in_triangle(p: Point, a: Point, b: Point, c: Point, orient: float) -> bool:
    return orient * _cross(a, b, p) >= 0 and orient * _cross(b, c, p) >= 0 and orient * _cross(c, a, p) >= 0


def flood_fill(grid: np.ndarray, x: int, y: int, new, connectivity: int = 4) -> int:
    """Recolour the region of (x, y)'s colour connected to it (4 or 8 neighbours) with ``new``, by
    the book's flood fill with its recursion replaced by an explicit stack. Returns pixels changed."""
    if connectivity not in (4, 8):
        raise ValueError("connectivity must be 4 or 8, got %r" % (connectivity,))
    h, w = grid.shape
    if not (0 <= x < w and 0 <= y < h):
        return 0
    old = grid[y, x]
    if old == new:
        return 0
    steps = [(-1, 0), (1, 0), (0, -1), (0, 1)]
    if connectivity == 8:
        steps += [(-1, -1), (1, -1), (-1, 1), (1, 1)]
    stack = [(x, y)]
    changed = 0
    while stack:
        cx, cy = stack.pop()
        if grid[cy, cx] != old:
            continue
        grid[cy, cx] = new
        changed += 1
        for sx, sy in steps:
            nx, ny = cx + sx, cy + sy
            if 0 <= nx < w and 0 <= ny < h and grid[ny, nx] == old:
                stack.append((nx, ny))
    return changed
