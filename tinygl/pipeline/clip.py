"""Clipping in homogeneous coordinates, perspective divide and the viewport transform (GL ES 2.0 2.12-2.13).

Every primitive is clipped against the view volume -w <= x, y, z <= w exactly, as GL specifies and
as Mesa's llvmpipe (our reference) does when the framebuffer has a depth buffer: measured against
Mesa 22.3, a triangle merely reaching past the viewport edge is cut there (skipping that cut changes
the coverage of pixel centres lying on its edges — up to 53 pixels in a 160x128 test), so tinygl cuts
it too and follows Mesa's draw module (draw_pipe_clip.c) in the details that decide rounding: planes in
the order x <= w, x >= -w, y <= w, y >= -w, z >= -w, z <= w; only the planes some original vertex
violates; each new vertex interpolated from the edge end nearer the plane (the inside end on a tie),
which makes the cut of an edge shared by two triangles bit-identical (no cracks); polygons emitted as
fans (v[i-1], v[i], v[0]). More planes guard the arithmetic: w >= W_EPSILON (only the corner w = 0
needs it) and, for viewports reaching past the guard band, |window x, y| <= GUARD_BAND_PX, so the
rasterizer's fixed-point coordinates never overflow.

Arithmetic follows Mesa too: gl_Position is a float32 vec4 in WebGL, so positions are rounded to
float32 after the vertex shader, and the plane distances, the clip parameter t, the new positions and
the perspective divide and viewport transform are float32 operations in Mesa's order (the viewport's
multiply-add fused for the shader's vertices, as llvmpipe's JIT code does it, and not for the vertices
clipping creates, as Mesa's C clipper does it); the rasterizer receives float64 arrays holding those
float32 values. (With float64 arithmetic, 2 of 900 random
clipped triangles differed from llvmpipe in one pixel, where a cut vertex fell within 1e-5 pixel of
a rounding boundary of the 1/256 snap grid; with float32, none.) Varyings stay float64 and are
interpolated with the same t.

The vertex table is "clip space": positions (N, 4) and packed varyings (N, K). Clipping appends the
vertices it creates to that table and returns primitives as index rows into it, in the original
primitive order; a new vertex is ``a + t * (b - a)`` for its position and every varying with the same
t. Only primitives with a vertex outside take the slow path (one numba loop for triangles, vectorised
numpy for lines); the rest pass through untouched.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from tinygl.pipeline.fixed import GUARD_BAND_PX

# Clip-space w below which a vertex is outside the volume: only the degenerate corner w = 0 needs
# it (-w <= z <= w already forces w >= 0), so it is tiny and never visible.
W_EPSILON = 1e-30

# The view volume (Mesa's plane order, draw_context.c), as rows (a, b, c, d, e): inside is
# a x + b y + c z + d w + e >= 0.
VIEW_PLANES = np.array([
    [-1.0, 0.0, 0.0, 1.0, 0.0],    # x <= w
    [1.0, 0.0, 0.0, 1.0, 0.0],     # x >= -w
    [0.0, -1.0, 0.0, 1.0, 0.0],    # y <= w
    [0.0, 1.0, 0.0, 1.0, 0.0],     # y >= -w
    [0.0, 0.0, 1.0, 1.0, 0.0],     # z >= -w (near)
    [0.0, 0.0, -1.0, 1.0, 0.0],    # z <= w (far)
    [0.0, 0.0, 0.0, 1.0, -W_EPSILON],
])


@dataclass
class Viewport:
    """The window transform of 2.12.1: win = ndc * scale + offset, per axis x, y, z."""

    scale: tuple[float, float, float]
    offset: tuple[float, float, float]
    depth_lo: float
    depth_hi: float

    @classmethod
    def from_state(cls, viewport: tuple[int, int, int, int], depth_range: tuple[float, float]) -> "Viewport":
        """o_x = x + w/2, p_x/2 = w/2 (and likewise y); z_w = (f - n)/2 * z_d + (n + f)/2."""
        x, y, w, h = (float(v) for v in viewport)
        n, f = (float(v) for v in depth_range)
        return cls((w / 2, h / 2, (f - n) / 2), (x + w / 2, y + h / 2, (n + f) / 2), min(n, f), max(n, f))

    def kernel_params(self) -> tuple[float, ...]:
        """What project_vertex takes: (scale x, y, z, offset x, y, z, depth lo, hi, guard band, W_EPSILON)."""
        (sx, sy, sz), (ox, oy, oz) = self.scale, self.offset
        return (float(sx), float(sy), float(sz), float(ox), float(oy), float(oz), float(self.depth_lo),
                float(self.depth_hi), float(GUARD_BAND_PX), W_EPSILON)

    def clip_planes(self) -> np.ndarray:
        """The clipping planes (P, 5): VIEW_PLANES, then — only for a viewport reaching past the guard
        band, where they can cut anything — the guard band (window x >= -G, x <= G, y >= -G, y <= G)."""
        g = float(GUARD_BAND_PX)
        (sx, sy, _), (ox, oy, _) = self.scale, self.offset
        if max(abs(ox) + abs(sx), abs(oy) + abs(sy)) <= g:
            return VIEW_PLANES
        guard = np.array([
            [sx, 0.0, 0.0, ox + g, 0.0],
            [-sx, 0.0, 0.0, g - ox, 0.0],
            [0.0, sy, 0.0, oy + g, 0.0],
            [0.0, -sy, 0.0, g - oy, 0.0],
        ])
        return np.concatenate([VIEW_PLANES, guard])


def plane_distances(position: np.ndarray, planes: np.ndarray) -> np.ndarray:
    """Signed distances (..., P) of positions (..., 4) to planes (P, 5), as explicit elementwise sums."""
    p = position[..., None, :]
    return (planes[:, 0] * p[..., 0] + planes[:, 1] * p[..., 1]) + (planes[:, 2] * p[..., 2]
            + planes[:, 3] * p[..., 3]) + planes[:, 4]


@dataclass
class Clipped:
    """Primitives after clipping: index rows into the extended vertex table (position, varyings)."""

    position: np.ndarray   # (N', 4): the input vertices followed by the vertices clipping created
    varyings: np.ndarray   # (N', K)
    prims: np.ndarray      # (P', k) int64, in the original primitive order


@njit(cache=True)
def _dist(pos, i, plane):
    """Signed distance of row i of pos (..., 4) to plane (a, b, c, d, e), summed left to right as Mesa's dot4."""
    return (((plane[0] * pos[i, 0] + plane[1] * pos[i, 1]) + plane[2] * pos[i, 2]) + plane[3] * pos[i, 3]) + plane[4]


@njit(cache=True)
def _clip_triangles_kernel(position, varyings, tris, need, planes):
    """Triangles in order: unclipped ones copied, the others clipped (Sutherland-Hodgman, as in Mesa's
    do_clip_tri) and emitted as fans over new vertices numbered from N. Positions and planes are float32
    and so is all position arithmetic; a non-finite distance drops the triangle (as Mesa does).
    Returns (new positions (R, 4) float32, new varyings (R, K) float64, triangles (T', 3))."""
    n = position.shape[0]
    k = varyings.shape[1]
    n_planes = planes.shape[0]
    max_verts = 3 + n_planes
    n_need = 0
    for t in range(tris.shape[0]):
        if need[t]:
            n_need += 1
    new_pos = np.empty((n_need * max_verts, 4), np.float32)
    new_var = np.empty((n_need * max_verts, k))
    out = np.empty((tris.shape[0] + n_need * (max_verts - 3), 3), np.int64)
    pa = np.empty((max_verts + 1, 4), np.float32)
    va = np.empty((max_verts + 1, k))
    pb = np.empty((max_verts + 1, 4), np.float32)
    vb = np.empty((max_verts + 1, k))
    w_min = np.float32(W_EPSILON)
    active = np.empty(n_planes, np.bool_)
    rows = 0
    emitted = 0
    for t in range(tris.shape[0]):
        if not need[t]:
            out[emitted, 0], out[emitted, 1], out[emitted, 2] = tris[t, 0], tris[t, 1], tris[t, 2]
            emitted += 1
            continue
        # Planes some corner violates; a plane all three violate makes the triangle invisible.
        gone = False
        for p in range(n_planes):
            outside = 0
            for j in range(3):
                if not _dist(position, tris[t, j], planes[p]) >= 0.0:
                    outside += 1
            active[p] = outside > 0
            gone = gone or outside == 3
        if gone:
            continue
        for j in range(3):
            pa[j, :] = position[tris[t, j]]
            va[j, :] = varyings[tris[t, j]]
        count = 3
        for p in range(n_planes):
            if not active[p] or count < 3:
                continue
            m = 0
            for i in range(count):
                nx = i + 1 if i + 1 < count else 0
                dc = _dist(pa, i, planes[p])
                dn = _dist(pa, nx, planes[p])
                if not (np.isfinite(dc) and np.isfinite(dn)):
                    count = 0
                    break
                cur_in = dc >= 0.0
                if cur_in:
                    pb[m, :] = pa[i]
                    vb[m, :] = va[i]
                    m += 1
                if cur_in != (dn >= 0.0):
                    d_in, d_out = (dc, dn) if cur_in else (dn, dc)
                    # From the end nearer the plane (the inside end on a tie), whatever the edge's direction.
                    a, b = (i, nx) if cur_in == (d_in <= -d_out) else (nx, i)
                    da, db = (dc, dn) if a == i else (dn, dc)
                    s = da / (da - db)
                    for c in range(4):
                        pb[m, c] = pa[a, c] + s * (pa[b, c] - pa[a, c])
                    s64 = np.float64(s)
                    for c in range(k):
                        vb[m, c] = va[a, c] + s64 * (va[b, c] - va[a, c])
                    m += 1
            else:
                pa, pb = pb, pa
                va, vb = vb, va
                count = m
        if count < 3:
            continue
        for i in range(count):
            new_pos[rows + i, :] = pa[i]
            new_pos[rows + i, 3] = max(pa[i, 3], w_min)        # rounding must not undo the w plane
            new_var[rows + i, :] = va[i]
        for i in range(2, count):                            # Mesa's fan: (v[i-1], v[i], v[0])
            out[emitted, 0], out[emitted, 1], out[emitted, 2] = n + rows + i - 1, n + rows + i, n + rows
            emitted += 1
        rows += count
    return new_pos[:rows], new_var[:rows], out[:emitted]


def clip_triangles(position: np.ndarray, varyings: np.ndarray, tris: np.ndarray, viewport: Viewport,
                   inside: np.ndarray) -> Clipped:
    """Clip triangles (T, 3) against the clip volume; crossing ones become fans of triangles.

    ``position`` holds float32 values (see :func:`clip_and_project`); ``inside`` (N,) flags the vertices
    inside every clip plane (from :func:`project`).
    """
    need = ~(inside[tris[:, 0]] & inside[tris[:, 1]] & inside[tris[:, 2]])
    if not need.any():
        return Clipped(position, varyings, tris)
    with np.errstate(over="ignore", invalid="ignore"):    # float32 overflow drops the triangle, as in Mesa
        new_pos, new_var, out = _clip_triangles_kernel(
            position.astype(np.float32), np.ascontiguousarray(varyings), np.ascontiguousarray(tris), need,
            viewport.clip_planes().astype(np.float32))
    return Clipped(np.concatenate([position, new_pos]), np.concatenate([varyings, new_var]), out)


@njit(cache=True)
def clip_project_triangles(position, varyings, tris, inside, win, inv_w, planes, view):
    """clip_triangles and the projection of the vertices it creates (project(fused=False)) in one compiled call,
    for the fused path: (win (N', 3), inv_w (N',), varyings (N', K), triangles (T', 3)) over the input vertices
    followed by the new ones; the inputs themselves when every triangle is inside. ``win``, ``inv_w``: the input
    vertices' projection; ``planes``: Viewport.clip_planes() as float32; ``view``: Viewport.kernel_params()."""
    need = np.empty(tris.shape[0], np.bool_)
    crossing = False
    for t in range(tris.shape[0]):
        need[t] = not (inside[tris[t, 0]] and inside[tris[t, 1]] and inside[tris[t, 2]])
        crossing = crossing or need[t]
    if not crossing:
        return win, inv_w, varyings, tris
    new_pos, new_var, out = _clip_triangles_kernel(position.astype(np.float32), varyings, tris, need, planes)
    new_win, new_inv_w, _ = _project(new_pos.astype(np.float64), view, False)
    return (np.concatenate((win, new_win)), np.concatenate((inv_w, new_inv_w)), np.concatenate((varyings, new_var)),
            np.ascontiguousarray(out))


def clip_lines(position: np.ndarray, varyings: np.ndarray, lines: np.ndarray, viewport: Viewport,
               inside: np.ndarray) -> Clipped:
    """Clip segments (L, 2) against the clip volume (Liang-Barsky as Mesa's do_clip_line does it).

    Each end moves toward the other by the largest fraction any violated plane asks for; the segment
    is gone when the two fractions meet. Position and varyings of an end use the same fraction.
    """
    need = ~(inside[lines[:, 0]] & inside[lines[:, 1]])
    if not need.any():
        return Clipped(position, varyings, lines)
    planes = viewport.clip_planes().astype(np.float32)
    idx = np.nonzero(need)[0]
    sub = lines[idx]
    p0, p1 = position[sub[:, 0]].astype(np.float32), position[sub[:, 1]].astype(np.float32)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):   # overflow drops the line, as in Mesa
        d0, d1 = plane_distances(p0, planes), plane_distances(p1, planes)
        t0 = np.where(d0 < 0, d0 / (d0 - d1), np.float32(0)).max(axis=1)
        t1 = np.where(d1 < 0, d1 / (d1 - d0), np.float32(0)).max(axis=1)
        alive = (~((d0 < 0) & (d1 < 0)).any(axis=1) & (t0 + t1 < 1) & np.isfinite(d0).all(axis=1)
                 & np.isfinite(d1).all(axis=1))
        e0 = p0 + t0[:, None] * (p1 - p0)
        e1 = p1 + t1[:, None] * (p0 - p1)
        v0, v1 = varyings[sub[:, 0]], varyings[sub[:, 1]]     # a dropped line's t may be NaN: its ends are unused
        t0_64, t1_64 = t0.astype(np.float64)[:, None], t1.astype(np.float64)[:, None]
        f0 = v0 + t0_64 * (v1 - v0)
        f1 = v1 + t1_64 * (v0 - v1)
    n = position.shape[0]
    m = idx.shape[0]
    new_ids = n + np.arange(2 * m, dtype=np.int64).reshape(m, 2)
    # An end inside every plane keeps its original vertex (bit for bit); one outside is replaced even
    # when its t underflows to 0 (its w is then raised to W_EPSILON below).
    moved = np.stack([(d0 < 0).any(axis=1), (d1 < 0).any(axis=1)], axis=1)
    ends = np.where(moved, new_ids, sub)
    keep_rows = np.ones(lines.shape[0], dtype=bool)
    keep_rows[idx] = alive
    merged = lines.copy()
    merged[idx] = ends
    new_pos = np.stack([e0, e1], axis=1).reshape(2 * m, 4)
    np.maximum(new_pos[:, 3], np.float32(W_EPSILON), out=new_pos[:, 3])
    new_var = np.stack([f0, f1], axis=1).reshape(2 * m, -1)
    return Clipped(np.concatenate([position, new_pos.astype(np.float64)]),
                   np.concatenate([varyings, new_var]), merged[keep_rows])


@njit(cache=True, inline="always")
def project_vertex(x, y, z, w, view, fused):
    """One vertex: (window x, y, z (clamped), 1/w, inside every plane of Viewport.clip_planes).

    ``view`` is Viewport.kernel_params(). float32 as Mesa: oow = 1/w, then x * oow, then * scale + offset —
    as one fused multiply-add when ``fused`` (llvmpipe's JIT-compiled viewport for shaded vertices uses
    llvm.fmuladd; emulated exactly enough by the float64 product, exact for two float32 factors, plus the
    offset, rounded to float32), as two roundings when not (Mesa's C clipper for the vertices it creates).
    """
    sx, sy, sz, ox, oy, oz, depth_lo, depth_hi, guard, eps = view
    inside = (w - x >= 0.0 and x + w >= 0.0 and w - y >= 0.0 and y + w >= 0.0
              and z + w >= 0.0 and w - z >= 0.0 and w - eps >= 0.0
              and sx * x + (ox + guard) * w >= 0.0 and (guard - ox) * w - sx * x >= 0.0
              and sy * y + (oy + guard) * w >= 0.0 and (guard - oy) * w - sy * y >= 0.0)
    if not w >= eps:            # outside (or NaN): never drawn, only replaced by clipping
        return 0.0, 0.0, 0.0, 0.0, inside
    iw = np.float32(1.0) / np.float32(w)
    vx, vy, vz = np.float32(x) * iw, np.float32(y) * iw, np.float32(z) * iw
    if fused:
        wx = np.float64(np.float32(np.float64(vx) * np.float64(np.float32(sx)) + np.float64(np.float32(ox))))
        wy = np.float64(np.float32(np.float64(vy) * np.float64(np.float32(sy)) + np.float64(np.float32(oy))))
        wz = np.float64(np.float32(np.float64(vz) * np.float64(np.float32(sz)) + np.float64(np.float32(oz))))
    else:
        wx = np.float64(np.float32(vx * np.float32(sx)) + np.float32(ox))
        wy = np.float64(np.float32(vy * np.float32(sy)) + np.float32(oy))
        wz = np.float64(np.float32(vz * np.float32(sz)) + np.float32(oz))
    return (min(max(wx, -guard), guard), min(max(wy, -guard), guard), min(max(wz, depth_lo), depth_hi),
            np.float64(iw), inside)


@njit(cache=True)
def _project(pos, view, fused):
    """project_vertex over the rows of pos (N, 4): window xyz (N, 3), 1/w (N,), inside (N,)."""
    n = pos.shape[0]
    win = np.empty((n, 3))
    inv_w = np.empty(n)
    inside = np.empty(n, np.bool_)
    for i in range(n):
        win[i, 0], win[i, 1], win[i, 2], inv_w[i], inside[i] = project_vertex(
            pos[i, 0], pos[i, 1], pos[i, 2], pos[i, 3], view, fused)
    return win, inv_w, inside


def project(position: np.ndarray, viewport: Viewport, fused: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Perspective divide and viewport/depth-range transform: (win (N, 3) float64, inv_w (N,), inside (N,) bool).

    The divide and transform are float32 operations in Mesa's order (see project_vertex; ``fused`` for the
    shader's vertices, not for those clipping creates); the inside test is exact for the view planes
    (it only needs signs). Results are clamped to the guard band in x, y and to the depth range in z:
    clipping put every used vertex on the right side of those planes, so the clamp only removes
    rounding, and it guarantees the rasterizer its coordinate bounds. Vertices outside some clip plane
    (inside False) get meaningless window coordinates (zeros when w < W_EPSILON); clipping replaces them.
    """
    position = np.ascontiguousarray(position, dtype=np.float64)
    with np.errstate(over="ignore", invalid="ignore"):    # only vertices outside overflow; they are unused
        return _project(position, viewport.kernel_params(), fused)


@dataclass
class Projection:
    """:func:`project`'s results for a vertex table, when the compiled vertex stage computed them with the shader."""

    win: np.ndarray        # (N, 3) window x, y, z
    inv_w: np.ndarray      # (N,) 1 / w_clip
    inside: np.ndarray     # (N,) bool: inside every clip plane
    all_inside: bool       # inside.all(): no primitive needs clipping


@dataclass
class Geometry:
    """Primitives ready for the rasterizer: per-vertex window data and varyings, primitives as vertex ids."""

    win: np.ndarray        # (N', 3) window x, y, z
    inv_w: np.ndarray      # (N',) 1 / w_clip
    varyings: np.ndarray   # (N', K)
    prims: np.ndarray      # (P, k) int64 vertex ids, in primitive order


def clip_and_project(kind: str, position: np.ndarray, varyings: np.ndarray, prims: np.ndarray,
                     viewport: Viewport, projected: Projection | None = None) -> Geometry:
    """Clip primitives of ``kind`` ("points", "lines", "triangles") and map all their vertices to the window.

    Positions are first rounded to float32 (gl_Position's precision), unless ``projected`` holds the
    window coordinates already (then ``position`` must hold float32 values). Points are kept or dropped
    whole, by whether their vertex is inside the clip volume (2.13). When every vertex is inside, the
    primitives pass as they are, with no per-primitive work.
    """
    if projected is None:
        with np.errstate(over="ignore", invalid="ignore"):     # invalid vertices may not fit; they are unused
            position = position.astype(np.float32).astype(np.float64)
        win, inv_w, inside = project(position, viewport)
        all_inside = bool(inside.all())
    else:
        win, inv_w, inside, all_inside = projected.win, projected.inv_w, projected.inside, projected.all_inside
    if all_inside:
        return Geometry(win, inv_w, varyings, prims)
    if kind == "points":
        return Geometry(win, inv_w, varyings, prims[inside[prims[:, 0]]])
    clipper = clip_triangles if kind == "triangles" else clip_lines
    out = clipper(position, varyings, prims, viewport, inside)
    n = position.shape[0]
    if out.position.shape[0] > n:
        win_new, inv_w_new, _ = project(out.position[n:], viewport, fused=False)
        win = np.concatenate([win, win_new])
        inv_w = np.concatenate([inv_w, inv_w_new])
    return Geometry(win, inv_w, out.varyings, out.prims)
