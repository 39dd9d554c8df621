"""Chapter 8.11: hidden-surface removal for flat-coloured planar polygons in window coordinates.

A polygon here is an (N, 3) array of (x, y, z): x, y in pixels with pixel (i, j) at the point
(i, j) (row 0 at the top, as on the panel), z the depth (smaller is nearer, as GL's LESS test).
Coverage follows polygons.scanline_fill, so every method below paints the same pixels.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from tinygl.algorithms.clipping import clip_polygon_to_plane
from tinygl.algorithms.polygons import edge_buckets, scanline_fill, signed_area

EPS = 1e-9                 # |c| below this: a polygon seen edge-on
SIDE_TOLERANCE = 1e-6      # distance (in window units) within which a vertex counts as on a plane


def book_area(polygon: Sequence[tuple[float, float]]) -> float:
    """The area sum as the book prints it (8.11.4), a = 1/2 sum (y[i+1] + y[i]) (x[i+1] - x[i]).

    It is the negated shoelace area: positive for clockwise vertices in a y-up frame, so with
    WebGL's default frontFace(CCW) a back face has a > 0, not a < 0 as the text says.
    """
    n = len(polygon)
    return 0.5 * sum((polygon[(i + 1) % n][1] + polygon[i][1]) * (polygon[(i + 1) % n][0] - polygon[i][0])
                     for i in range(n))


def is_back_facing(polygon_window: Sequence[tuple[float, float]], front_face: str = "ccw") -> bool:
    """The area test in GL window coordinates (y up): a polygon whose vertices turn against
    ``front_face`` ('ccw' or 'cw', gl.frontFace) shows its back."""
    if front_face not in ("ccw", "cw"):
        raise ValueError("front_face must be 'ccw' or 'cw', got %r" % (front_face,))
    a = signed_area(polygon_window)
    return a < 0 if front_face == "ccw" else a > 0


def faces_viewer(normal: Sequence[float], view: Sequence[float] = (0.0, 0.0, 1.0)) -> bool:
    """The normal test n . v > 0: the front face is seen when its normal points towards the viewer."""
    return float(np.dot(normal, view)) > 0


@dataclass
class Plane:
    """a x + b y + c z + d = 0 through a polygon, from Newell's method (robust for any planar polygon)."""
    a: float
    b: float
    c: float
    d: float

    @classmethod
    def of(cls, poly: np.ndarray) -> "Plane":
        nxt = np.roll(poly, -1, axis=0)
        a = float(np.sum((poly[:, 1] - nxt[:, 1]) * (poly[:, 2] + nxt[:, 2])))
        b = float(np.sum((poly[:, 2] - nxt[:, 2]) * (poly[:, 0] + nxt[:, 0])))
        c = float(np.sum((poly[:, 0] - nxt[:, 0]) * (poly[:, 1] + nxt[:, 1])))
        d = -float(np.dot([a, b, c], poly.mean(axis=0)))
        return cls(a, b, c, d)

    def depth(self, x: float, y: float) -> float:
        """z on the plane above (x, y)."""
        return -(self.a * x + self.b * y + self.d) / self.c

    def toward_viewer(self) -> "Plane":
        """The same plane with its normal pointing to the viewer (negative z), so 'in front' is > 0."""
        return self if self.c < 0 else Plane(-self.a, -self.b, -self.c, -self.d)

    def side(self, pts: np.ndarray) -> np.ndarray:
        """Signed distances of the points (N, 3) to the plane, positive on the normal's side."""
        n = np.array([self.a, self.b, self.c])
        return (pts @ n + self.d) / (float(np.linalg.norm(n)) or 1.0)


def _fill_polygon_rows(poly: np.ndarray, width: int, height: int):
    """(y, x_start, x_end) spans of the polygon's pixels, x_end exclusive (the scan-line fill's spans)."""
    for y, crossings in enumerate(edge_buckets([tuple(p[:2]) for p in poly], height)):
        for i in range(0, len(crossings) - 1, 2):
            a = max(0, math.ceil(crossings[i][0]))
            b = min(width, math.ceil(crossings[i + 1][0]))
            if a < b:
                yield y, a, b


def zbuffer(polygons: Sequence[np.ndarray], colors: Sequence[int], width: int, height: int,
            background: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """The z-buffer algorithm (8.11.5) with incremental depth: along a scan line z changes by
    dz = -a / c per pixel, computed once per polygon. Returns (colour (H, W) uint16, depth (H, W))."""
    color = np.full((height, width), background, np.uint16)
    depth = np.full((height, width), np.inf)
    for poly, col in zip(polygons, colors):
        poly = np.asarray(poly, dtype=np.float64)
        pl = Plane.of(poly)
        if abs(pl.c) < EPS:
            continue                                   # seen edge-on: covers no pixel centre's ray in area
        dz = -pl.a / pl.c
        for y, x0, x1 in _fill_polygon_rows(poly, width, height):
            z = pl.depth(x0, y)
            for x in range(x0, x1):
                if z < depth[y, x]:
                    depth[y, x] = z
                    color[y, x] = col
                z += dz
    return color, depth


def _extent(poly: np.ndarray, k: int) -> tuple[float, float]:
    return float(poly[:, k].min()), float(poly[:, k].max())


def _overlap(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return a[0] < b[1] and b[0] < a[1]


def can_paint_before(p: np.ndarray, q: np.ndarray) -> bool:
    """The depth sort's tests (8.11.7), cheapest first: painting P and then Q is safe if the x or y
    extents are apart, if every vertex of P is behind Q's plane, or every vertex of Q is in front of P's."""
    if not _overlap(_extent(p, 0), _extent(q, 0)) or not _overlap(_extent(p, 1), _extent(q, 1)):
        return True
    if np.all(Plane.of(q).toward_viewer().side(p) <= SIDE_TOLERANCE):
        return True
    return bool(np.all(Plane.of(p).toward_viewer().side(q) >= -SIDE_TOLERANCE))


def _cut(p: np.ndarray, plane: np.ndarray) -> list[np.ndarray]:
    """Polygon p cut in two by the plane (a, b, c, d); [p] when all of p is on one side of it."""
    dist = (p @ plane[:3] + plane[3]) / (float(np.linalg.norm(plane[:3])) or 1.0)
    if dist.min() >= -SIDE_TOLERANCE or dist.max() <= SIDE_TOLERANCE:
        return [p]
    return [piece for piece in (clip_polygon_to_plane(p, plane), clip_polygon_to_plane(p, -plane)) if len(piece) >= 3]


def _plane_of(poly: np.ndarray) -> np.ndarray:
    pl = Plane.of(poly)
    return np.array([pl.a, pl.b, pl.c, pl.d])


def _split_pair(p: np.ndarray, q: np.ndarray, q_first: bool) -> tuple[int, list[np.ndarray]]:
    """Which of the pair to replace (0: p, 1: q) and its pieces: the polygon in the way is cut by
    the other's plane; a cycle through a third polygon may leave both planes uncut, and then the
    larger of the two is halved across x, which shrinks the overlaps until an order exists."""
    tries = [(1, q, p), (0, p, q)] if q_first else [(0, p, q), (1, q, p)]
    for which, poly, other in tries:
        pieces = _cut(poly, _plane_of(other))
        if len(pieces) == 2:
            return which, pieces
    which, poly = (0, p) if np.ptp(p[:, 0]) >= np.ptp(q[:, 0]) else (1, q)
    mid = 0.5 * (poly[:, 0].min() + poly[:, 0].max())
    return which, _cut(poly, np.array([1.0, 0.0, 0.0, -mid]))


def depth_sort(polygons: Sequence[np.ndarray], max_splits: int = 1000) -> list[tuple[np.ndarray, int]]:
    """The painter's algorithm's order, back to front: sort by farthest z, then for each polygon P
    at the back check every Q whose z extent overlaps P's; if P cannot go first, Q moves in front
    of it when Q can go first; otherwise, or when Q was moved already while the same polygon waits
    at the back (a cycle), one of them is split. Returns (polygon, index of the input polygon it came
    from) pairs."""
    items = sorted(((np.asarray(p, dtype=np.float64), i) for i, p in enumerate(polygons)),
                   key=lambda t: -float(t[0][:, 2].max()))
    out = []
    moved: set[int] = set()
    splits = 0
    while items:
        p, pi = items[0]
        p_near = float(p[:, 2].min())
        for k in range(1, len(items)):
            q, qi = items[k]
            if float(q[:, 2].max()) <= p_near or can_paint_before(p, q):   # Q wholly nearer, or tests pass
                continue
            q_first = can_paint_before(q, p)
            if q_first and id(q) not in moved:
                moved.add(id(q))
                items.insert(0, items.pop(k))
                break
            splits += 1
            if splits > max_splits:
                raise RuntimeError("depth sort: more than %d splits" % max_splits)
            which, pieces = _split_pair(p, q, q_first)
            at, src = (0, pi) if which == 0 else (k, qi)
            items[at:at + 1] = [(piece, src) for piece in pieces]
            items.sort(key=lambda t: -float(t[0][:, 2].max()))
            moved.clear()                    # a split changes the situation: cycles are looked for afresh
            break
        else:
            out.append(items.pop(0))
            moved.clear()
    return out


def painter(polygons: Sequence[np.ndarray], colors: Sequence[int], width: int, height: int,
            background: int = 0) -> np.ndarray:
    """Paint the depth-sorted polygons back to front, each filled over what is there (no depth buffer)."""
    frame = np.full((height, width), background, np.uint16)
    for poly, i in depth_sort(polygons):
        frame[scanline_fill([tuple(v[:2]) for v in poly], width, height)] = colors[i]
    return frame


def scanline_hsr(polygons: Sequence[np.ndarray], colors: Sequence[int], width: int, height: int,
                 background: int = 0) -> np.ndarray:
    """The scan-line algorithm (8.11.3): per scan line, the sorted span boundaries of all polygons
    divide it into runs over which the set of polygons present is constant; a run with one
    polygon is painted without any depth computation, a run with several takes the nearest per pixel."""
    polys = [np.asarray(p, dtype=np.float64) for p in polygons]
    planes = [Plane.of(p) for p in polys]
    buckets = [edge_buckets([tuple(v[:2]) for v in p], height) for p in polys]
    frame = np.full((height, width), background, np.uint16)
    for y in range(height):
        events = sorted((x, i) for i, b in enumerate(buckets) for x, _ in b[y])
        active: set[int] = set()
        for k in range(len(events) - 1):
            active ^= {events[k][1]}                   # even-odd: each crossing toggles its polygon
            a = max(0, math.ceil(events[k][0]))
            b = min(width, math.ceil(events[k + 1][0]))
            if a >= b or not active:
                continue
            live = [i for i in active if abs(planes[i].c) >= EPS]
            if len(live) == 1:
                frame[y, a:b] = colors[live[0]]
                continue
            for x in range(a, b):
                frame[y, x] = colors[min(live, key=lambda i: planes[i].depth(x, y))]
    return frame
