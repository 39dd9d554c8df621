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
    """The closed contours' edges as four arrays x0, y0, x1, y1 (horizontal edges dropped). Each item
    is one contour (N, 2) or a stack of equal-length contours (K, N, 2)."""
    a_parts, b_parts = [], []
    for c in contours:
        c = np.asarray(c, dtype=np.float64)
        if c.shape[-2] < 2:
            continue
        a_parts.append(c.reshape(-1, 2))
        b_parts.append(np.roll(c, -1, axis=-2).reshape(-1, 2))
    if not a_parts:
        z = np.zeros(0)
        return z, z, z, z
    a, b = np.concatenate(a_parts), np.concatenate(b_parts)
    keep = a[:, 1] != b[:, 1]
    a, b = a[keep], b[keep]
    return (np.ascontiguousarray(a[:, 0]), np.ascontiguousarray(a[:, 1]),
            np.ascontiguousarray(b[:, 0]), np.ascontiguousarray(b[:, 1]))


def signed_area(c: np.ndarray) -> np.ndarray:
    """Shoelace area of a contour (N, 2) or of each of a stack (K, N, 2): positive for counter-clockwise
    on screen (y down; clockwise as seen in y-up maths)."""
    x, y = c[..., 0], c[..., 1]
    return 0.5 * (x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y).sum(axis=-1)


def _oriented(pieces: np.ndarray) -> np.ndarray:
    """The stack (K, N, 2) with every contour of positive area, so overlaps add up under the nonzero rule."""
    flip = signed_area(pieces) < 0
    pieces = pieces.copy()
    pieces[flip] = pieces[flip, ::-1]
    return pieces


def circles(centres: np.ndarray, r: float) -> np.ndarray:
    """(K, n, 2) circles of radius r around the (K, 2) centres (n from the radius)."""
    n = int(min(MAX_SEGMENTS, max(8, math.ceil(2 * math.pi * max(r, 1.0) / 1.5))))
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    ring = np.stack([np.cos(t), np.sin(t)], axis=1) * r
    return centres[:, None, :] + ring[None, :, :]


def ellipse_polygon(cx: float, cy: float, rx: float, ry: float) -> np.ndarray:
    """Points around the ellipse of semi-axes rx, ry, chords about 1.5 pixels long."""
    n = int(min(MAX_SEGMENTS, max(8, math.ceil(2 * math.pi * max(rx, ry, 1.0) / 1.5))))
    t = np.linspace(0, 2 * math.pi, n, endpoint=False)
    return np.stack([cx + rx * np.cos(t), cy + ry * np.sin(t)], axis=1)


def stroke(points: np.ndarray, width: float, join: str = "miter", cap: str = "butt",
           closed: bool = False) -> list[np.ndarray]:
    """Contours whose nonzero union is the polyline stroked ``width`` wide: a quad per segment,
    a join piece on the outer side of each corner, caps at open ends (all built as arrays)."""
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
            return [circles(p, hw)]
        return [p[:, None, :] + np.array([[-hw, -hw], [hw, -hw], [hw, hw], [-hw, hw]])[None]]
    a = p if closed else p[:-1]
    b = np.roll(p, -1, axis=0) if closed else p[1:]
    d = (b - a) / np.hypot(*(b - a).T)[:, None]
    n = np.stack([-d[:, 1], d[:, 0]], axis=1) * hw
    if not closed and cap == "square":
        a, b = a.copy(), b.copy()
        a[0] -= d[0] * hw
        b[-1] += d[-1] * hw
    out = [_oriented(np.stack([a + n, b + n, b - n, a - n], axis=1))]
    k = np.arange(len(a)) if closed else np.arange(1, len(a))
    if len(k):
        v, n0, n1 = p[k], n[k - 1], n[k]
        if join == "round":
            out.append(circles(v, hw))
        else:
            turn = n0[:, 0] * n1[:, 1] - n0[:, 1] * n1[:, 0]
            side = np.where(turn > 0, -1.0, 1.0)[:, None]        # the outer side of each corner
            e0, e1 = v + side * n0, v + side * n1
            tip = (e0 + e1) / 2                                   # bevel: a flat quad
            if join == "miter":
                m = n0 + n1                                       # |m| = 2 hw cos(half the turn)
                mm = (m * m).sum(axis=1)
                ok = (mm > 1e-12) & (2 * hw * hw <= MITER_LIMIT * hw * np.sqrt(mm))
                scale = np.where(ok, 2 * hw * hw / np.where(mm > 1e-12, mm, 1.0), 0.0)[:, None]
                tip = np.where(ok[:, None], v + side * m * scale, tip)   # the tip, 2 hw^2 / |m| from v
            out.append(_oriented(np.stack([v, e0, tip, e1], axis=1)))
    if not closed and cap == "round":
        out.append(circles(p[[0, -1]], hw))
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
