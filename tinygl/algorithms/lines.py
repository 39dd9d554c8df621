"""Chapter 8.8-8.9: the DDA and Bresenham's line algorithms, every octant, as lists of pixels."""
from __future__ import annotations

import math

Pixel = tuple[int, int]


def dda(x1: int, y1: int, x2: int, y2: int) -> list[Pixel]:
    """The DDA: step the major axis by one, add the slope to the other, round (half up) each time.

    For |m| > 1 the roles of x and y swap (Figure 8.30), so no line has gaps.
    """
    dx, dy = x2 - x1, y2 - y1
    n = max(abs(dx), abs(dy))
    if n == 0:
        return [(x1, y1)]
    x_inc, y_inc = dx / n, dy / n              # one of them is +-1
    x, y = float(x1), float(y1)
    out = []
    for _ in range(n + 1):
        out.append((math.floor(x + 0.5), math.floor(y + 0.5)))
        x += x_inc
        y += y_inc
    return out


def bresenham(x1: int, y1: int, x2: int, y2: int) -> list[Pixel]:
    """Bresenham's algorithm with the book's decision variable d = dx (a - b) (8.9), all octants.

    For 0 <= slope <= 1: d0 = dx - 2 dy (the book's derivation garbles it); if d > 0 the line is
    nearer the lower pixel (y stays) and d -= 2 dy, else y steps and d -= 2 (dy - dx). Other octants
    are reflections: step along the major axis, signs applied afterwards. Integers only.
    """
    dx, dy = abs(x2 - x1), abs(y2 - y1)
    sx = 1 if x2 >= x1 else -1
    sy = 1 if y2 >= y1 else -1
    steep = dy > dx
    if steep:                                   # swap roles: x is the minor axis
        dx, dy = dy, dx
    d = dx - 2 * dy
    major, minor = 0, 0
    out = []
    for _ in range(dx + 1):
        out.append((x1 + sx * minor, y1 + sy * major) if steep else (x1 + sx * major, y1 + sy * minor))
        if d > 0:
            d -= 2 * dy
        else:
            minor += 1
            d -= 2 * (dy - dx)
        major += 1
    return out
