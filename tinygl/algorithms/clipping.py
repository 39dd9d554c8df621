"""Chapter 8.3-8.7: line-segment clipping (Cohen-Sutherland, Liang-Barsky) and polygon clipping
(Sutherland-Hodgman) against a rectangle in 2D and against the view volume in homogeneous 3D.

The clip rectangle is (xmin, ymin, xmax, ymax), closed; points are (x, y) tuples of floats.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

from tinygl.pipeline.clip import VIEW_PLANES

Point = tuple[float, float]
Segment = tuple[Point, Point]

# The outcode bits b0 b1 b2 b3 of Figure 8.6: above, below, right, left.
ABOVE, BELOW, RIGHT, LEFT = 8, 4, 2, 1


def outcode(x: float, y: float, rect: Sequence[float]) -> int:
    """The 4-bit outcode of (x, y): which of the window's extended sides it lies outside of."""
    xmin, ymin, xmax, ymax = rect
    code = 0
    if y > ymax:
        code |= ABOVE
    elif y < ymin:
        code |= BELOW
    if x > xmax:
        code |= RIGHT
    elif x < xmin:
        code |= LEFT
    return code


def cohen_sutherland(p1: Point, p2: Point, rect: Sequence[float]) -> Segment | None:
    """Clip segment p1-p2 to the rectangle: the visible segment, or None when nothing is inside.

    The four cases of 8.4.1: both codes zero (accept), codes sharing a bit (reject), otherwise
    shorten against one side the outside end violates and re-examine.
    """
    xmin, ymin, xmax, ymax = rect
    (x1, y1), (x2, y2) = p1, p2
    o1, o2 = outcode(x1, y1, rect), outcode(x2, y2, rect)
    while True:
        if o1 == 0 and o2 == 0:
            return (x1, y1), (x2, y2)
        if o1 & o2:
            return None
        out = o1 or o2                       # an endpoint outside: move it to the side it violates
        if out & ABOVE:
            x, y = x1 + (x2 - x1) * (ymax - y1) / (y2 - y1), ymax
        elif out & BELOW:
            x, y = x1 + (x2 - x1) * (ymin - y1) / (y2 - y1), ymin
        elif out & RIGHT:
            x, y = xmax, y1 + (y2 - y1) * (xmax - x1) / (x2 - x1)
        else:
            x, y = xmin, y1 + (y2 - y1) * (xmin - x1) / (x2 - x1)
        if out == o1:
            x1, y1, o1 = x, y, outcode(x, y, rect)
        else:
            x2, y2, o2 = x, y, outcode(x, y, rect)


def liang_barsky(p1: Point, p2: Point, rect: Sequence[float]) -> Segment | None:
    """Clip segment p1-p2 parametrically, p(a) = (1 - a) p1 + a p2 (8.4.2).

    Each side gives a * p <= q; sides with p < 0 are entered (raise a_enter), p > 0 left (lower
    a_leave); the segment is empty once a_enter > a_leave. Divisions happen only for sides crossed.
    """
    xmin, ymin, xmax, ymax = rect
    (x1, y1), (x2, y2) = p1, p2
    dx, dy = x2 - x1, y2 - y1
    a_enter, a_leave = 0.0, 1.0
    for p, q in ((-dx, x1 - xmin), (dx, xmax - x1), (-dy, y1 - ymin), (dy, ymax - y1)):
        if p == 0:
            if q < 0:
                return None                  # parallel to this side and outside it
            continue
        a = q / p
        if p < 0:
            a_enter = max(a_enter, a)
        else:
            a_leave = min(a_leave, a)
        if a_enter > a_leave:
            return None
    return (x1 + a_enter * dx, y1 + a_enter * dy), (x1 + a_leave * dx, y1 + a_leave * dy)


def clip_polygon_to_plane(poly: np.ndarray, plane: np.ndarray) -> np.ndarray:
    """One stage of the Sutherland-Hodgman pipeline: keep the part of polygon (N, D) where
    dot(plane[:D], v) + plane[D:].sum() >= 0, inserting the crossing points of the edges."""
    poly = np.asarray(poly, dtype=np.float64)
    d = poly.shape[1]
    dist = poly @ plane[:d] + plane[d:].sum()
    out = []
    for i in range(len(poly)):
        a, b = poly[i - 1], poly[i]
        da, db = dist[i - 1], dist[i]
        if db >= 0:
            if da < 0:
                out.append(a + (da / (da - db)) * (b - a))
            out.append(b)
        elif da >= 0:
            out.append(a + (da / (da - db)) * (b - a))
    return np.array(out).reshape(-1, d)


def rect_planes(rect: Sequence[float]) -> np.ndarray:
    """The window's four sides as planes (a, b, c): a x + b y + c >= 0 inside (top, bottom, right, left)."""
    xmin, ymin, xmax, ymax = rect
    return np.array([[0.0, -1.0, ymax], [0.0, 1.0, -ymin], [-1.0, 0.0, xmax], [1.0, 0.0, -xmin]])


def sutherland_hodgman(polygon: Sequence[Point], rect: Sequence[float]) -> list[Point]:
    """Clip a polygon to the rectangle by four clippers in a pipeline (Figure 8.16), one per side.

    A concave polygon may come out as one polygon with edges running along the window (Figure 8.11).
    """
    poly = np.asarray(polygon, dtype=np.float64).reshape(-1, 2)
    for plane in rect_planes(rect):
        if len(poly) == 0:
            break
        poly = clip_polygon_to_plane(poly, plane)
    return [(float(x), float(y)) for x, y in poly]


def sutherland_hodgman_homogeneous(polygon: np.ndarray, planes: np.ndarray | None = None) -> np.ndarray:
    """Clip a polygon of homogeneous vertices (N, 4) against the view volume -w <= x, y, z <= w
    (8.7), before the perspective division: the same pipeline with six plane clippers (the
    pipeline's own VIEW_PLANES rows a x + b y + c z + d w >= 0 unless ``planes`` is given)."""
    poly = np.asarray(polygon, dtype=np.float64).reshape(-1, 4)
    planes = VIEW_PLANES[:6, :4] if planes is None else np.asarray(planes, dtype=np.float64)
    for plane in planes:
        if len(poly) == 0:
            break
        poly = clip_polygon_to_plane(poly, plane)
    return poly
