"""Shapes as polygons for the scan-line filler: strokes of polylines (joins and caps), arcs,
ellipses, flattened Bezier curves and paths. Coordinates are floats on pixel centres."""
from __future__ import annotations

import math

import numpy as np

MITER_LIMIT = 4.0          # miter length / half width beyond which a miter join becomes a bevel
MAX_SEGMENTS = 4096        # flattening bound per curve (keeps absurd inputs from exhausting memory)
JOINS = ("miter", "round", "bevel")
CAPS = ("butt", "square", "round")


def as_points(points) -> np.ndarray:
    """(N, 2) float64 points from any sequence of (x, y); a clear error for non-finite values."""
    p = np.asarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError("points must be a sequence of (x, y) pairs, got shape %s" % (p.shape,))
    if not np.isfinite(p).all():
        raise ValueError("points must be finite")
    if (np.abs(p) >= 1 << 24).any():
        raise ValueError("points outside +-%d" % (1 << 24))
    return p


def edges(contours: list[np.ndarray]) -> tuple[np.ndarray, ...]:
    """The closed contours' edges as four arrays x0, y0, x1, y1 (horizontal edges dropped)."""
    parts = [(c, np.roll(c, -1, axis=0)) for c in contours if len(c) >= 2]
    if not parts:
        z = np.zeros(0)
        return z, z, z, z
    a = np.concatenate([p for p, _ in parts])
    b = np.concatenate([q for _, q in parts])
    keep = a[:, 1] != b[:, 1]
    a, b = a[keep], b[keep]
    return (np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1]),
            np.ascontiguousarray(b[:, 0]), np.ascontiguousarray(b[:, 1]))


def signed_area(c: np.ndarray) -> float:
    """Shoelace area, positive for counter-clockwise on screen (y down: clockwise as seen in y-up maths)."""
    x, y = c[:, 0], c[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _oriented(c: np.ndarray) -> np.ndarray:
    """The contour with positive signed area, so overlapping pieces add up under the nonzero rule."""
    return c[::-1] if signed_area(c) < 0 else c


def circle_polygon(cx: float, cy: float, r: float, a0: float = 0.0, a1: float = 2 * math.pi) -> np.ndarray:
    """Points of a circle (or of the arc from angle a0 to a1, radians, clockwise on screen from 3 o'clock)."""
    n = int(min(MAX_SEGMENTS, max(8, math.ceil(abs(a1 - a0) * max(r, 1.0) / 1.5))))
    t = np.linspace(a0, a1, n + 1)
    if abs(a1 - a0) >= 2 * math.pi:
        t = t[:-1]
    return np.stack([cx + r * np.cos(t), cy + r * np.sin(t)], axis=1)


def ellipse_polygon(cx: float, cy: float, rx: float, ry: float) -> np.ndarray:
    n = int(min(MAX_SEGMENTS, max(8, math.ceil(2 * math.pi * max(rx, ry, 1.0) / 1.5))))
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return np.stack([cx + rx * np.cos(t), cy + ry * np.sin(t)], axis=1)


def stroke(points: np.ndarray, width: float, join: str = "miter", cap: str = "butt",
           closed: bool = False) -> list[np.ndarray]:
    """Contours whose nonzero union is the polyline stroked ``width`` wide: a quad per segment,
    a join piece on the outer side of each corner, caps at open ends."""
    if join not in JOINS:
        raise ValueError("join must be one of %s, got %r" % (JOINS, join))
    if cap not in CAPS:
        raise ValueError("cap must be one of %s, got %r" % (CAPS, cap))
    if not (math.isfinite(width) and width > 0):
        raise ValueError("stroke width must be > 0, got %r" % (width,))
    p = points[np.r_[True, np.any(np.diff(points, axis=0) != 0, axis=1)]]   # drop repeated points
    if closed and len(p) > 2 and np.array_equal(p[0], p[-1]):
        p = p[:-1]
    hw = width / 2.0
    if len(p) == 1:
        if cap == "round":
            return [circle_polygon(p[0, 0], p[0, 1], hw)]
        x, y = p[0]
        return [np.array([[x - hw, y - hw], [x + hw, y - hw], [x + hw, y + hw], [x - hw, y + hw]])]
    segs = [(p[i], p[(i + 1) % len(p)]) for i in range(len(p) if closed else len(p) - 1)]
    out = []
    normals = []
    for k, (a, b) in enumerate(segs):
        d = (b - a) / np.hypot(*(b - a))
        n = np.array([-d[1], d[0]]) * hw
        normals.append(n)
        if not closed and cap == "square":
            a = a - d * hw if k == 0 else a
            b = b + d * hw if k == len(segs) - 1 else b
        out.append(_oriented(np.array([a + n, b + n, b - n, a - n])))
    corners = range(len(segs)) if closed else range(1, len(segs))
    for k in corners:
        v = segs[k][0]
        n0, n1 = normals[k - 1], normals[k]
        turn = n0[0] * n1[1] - n0[1] * n1[0]
        if join == "round":
            out.append(circle_polygon(v[0], v[1], hw))
            continue
        if abs(turn) < 1e-12:
            continue
        side = -1.0 if turn > 0 else 1.0          # the outer side of the corner
        e0, e1 = v + side * n0, v + side * n1
        piece = [v, e0, e1]
        if join == "miter":
            m = n0 + n1                       # |m| = 2 hw cos(half the turn)
            mm = float(np.dot(m, m))
            if mm > 1e-12 and 2 * hw * hw / math.sqrt(mm) <= MITER_LIMIT * hw:
                piece = [v, e0, v + side * m * (2 * hw * hw / mm), e1]    # the tip, 2 hw^2 / |m| from v
        out.append(_oriented(np.array(piece)))
    if not closed and cap == "round":
        out += [circle_polygon(p[0, 0], p[0, 1], hw), circle_polygon(p[-1, 0], p[-1, 1], hw)]
    return out


def bezier_points(ctrl: np.ndarray) -> np.ndarray:
    """A quadratic (3 points) or cubic (4 points) Bezier curve flattened by de Casteljau evaluation at
    enough parameter steps that no chord is longer than about 2 pixels."""
    if len(ctrl) not in (3, 4):
        raise ValueError("a Bezier curve needs 3 (quadratic) or 4 (cubic) control points, got %d" % len(ctrl))
    length = float(np.hypot(*np.diff(ctrl, axis=0).T).sum())
    n = int(min(MAX_SEGMENTS, max(2, math.ceil(length / 2))))
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    pts = [ctrl[i][None, :] * np.ones_like(t) for i in range(len(ctrl))]
    while len(pts) > 1:                     # de Casteljau: repeated linear interpolation
        pts = [(1 - t) * pts[i] + t * pts[i + 1] for i in range(len(pts) - 1)]
    return pts[0]


class Path:
    """A 2D path of subpaths: move_to, line_to, quad_to, cubic_to, close (the canvas fills or strokes it)."""

    def __init__(self) -> None:
        self.subpaths: list[tuple[list[np.ndarray], bool]] = []

    def _current(self) -> list[np.ndarray]:
        if not self.subpaths or self.subpaths[-1][1]:
            raise ValueError("path: move_to first")
        return self.subpaths[-1][0]

    def move_to(self, x: float, y: float) -> "Path":
        self.subpaths.append(([as_points([(x, y)])], False))
        return self

    def line_to(self, x: float, y: float) -> "Path":
        self._current().append(as_points([(x, y)]))
        return self

    def quad_to(self, cx: float, cy: float, x: float, y: float) -> "Path":
        cur = self._current()
        cur.append(bezier_points(as_points([cur[-1][-1], (cx, cy), (x, y)]))[1:])
        return self

    def cubic_to(self, c1x: float, c1y: float, c2x: float, c2y: float, x: float, y: float) -> "Path":
        cur = self._current()
        cur.append(bezier_points(as_points([cur[-1][-1], (c1x, c1y), (c2x, c2y), (x, y)]))[1:])
        return self

    def close(self) -> "Path":
        pieces = self._current()
        self.subpaths[-1] = (pieces, True)
        return self

    def polylines(self) -> list[tuple[np.ndarray, bool]]:
        """Each subpath flattened to (N, 2) points, with whether it is closed."""
        return [(np.concatenate(pieces), closed) for pieces, closed in self.subpaths]
