"""Chapter 8.12: antialiasing by area sampling: each pixel takes the fraction of its square that
the primitive covers (Figure 8.59's ideal one-pixel-wide line, polygons sharing a pixel)."""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from tinygl.algorithms.clipping import sutherland_hodgman
from tinygl.algorithms.polygons import signed_area


def area_coverage(polygon: Sequence[tuple[float, float]], width: int, height: int) -> np.ndarray:
    """(height, width) float: the exact area of each pixel square [x - 1/2, x + 1/2] x [y - 1/2, y + 1/2]
    inside the polygon, by clipping the polygon to the square (Sutherland-Hodgman) and taking the
    shoelace area of what is left. Exact for convex polygons; a concave one clipped to a square keeps
    its area too (the clipper's extra edges along the square enclose nothing)."""
    poly = [(float(x), float(y)) for x, y in polygon]
    xs, ys = [p[0] for p in poly], [p[1] for p in poly]
    cov = np.zeros((height, width))
    for py in range(max(0, math.floor(min(ys) + 0.5)), min(height, math.ceil(max(ys) + 0.5))):
        for px in range(max(0, math.floor(min(xs) + 0.5)), min(width, math.ceil(max(xs) + 0.5))):
            piece = sutherland_hodgman(poly, (px - 0.5, py - 0.5, px + 0.5, py + 0.5))
            if len(piece) >= 3:
                cov[py, px] = abs(signed_area(piece))
    return cov


def ideal_line(x0: float, y0: float, x1: float, y1: float, width: float = 1.0) -> list[tuple[float, float]]:
    """The ideal line of Figure 8.59 as a polygon: the segment thickened to ``width``, ends cut square."""
    dx, dy = x1 - x0, y1 - y0
    length = math.hypot(dx, dy)
    if length == 0:
        raise ValueError("a line needs two distinct end points")
    nx, ny = -dy / length * width / 2, dx / length * width / 2
    return [(x0 + nx, y0 + ny), (x1 + nx, y1 + ny), (x1 - nx, y1 - ny), (x0 - nx, y0 - ny)]


def antialiased_line(x0: float, y0: float, x1: float, y1: float, width: int, height: int,
                     line_width: float = 1.0) -> np.ndarray:
    """Coverage (0..1) of every pixel by the ideal line: the intensity an area-sampled line gives it."""
    return area_coverage(ideal_line(x0, y0, x1, y1, line_width), width, height)
