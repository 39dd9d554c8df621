"""Fixed-point rasterization of triangles, lines and points into fragments (OpenGL ES 2.0 sections 3.3-3.5).

Window x, y are snapped to 1/256 pixel relative to the pixel centre (tinygl.pipeline.fixed); coverage is
decided by int64 edge functions over the primitive's bounding box clipped to viewport ∩ framebuffer ∩ scissor
(a triangle's covered run of each row from where its three edges cross the row, exactly). Fill rule (fixed.INCLUDE_LOWER_HORIZONTAL_EDGES, as llvmpipe): a pixel centre
exactly on an edge is covered on left edges and on lower horizontal edges in window coordinates (y up), i.e. the
left and bottom edges on the panel, never on right or upper ones -- llvmpipe's top-left rule applied in its y-down
memory order, whose row 0 is window y = 0 when it renders into a framebuffer object. Barycentric weights,
depth and 1/w are float64, evaluated from the vertices' planes at each pixel centre (never accumulated), so
every run gives the same fragments bit for bit. Fragments come out in primitive order, each primitive's rows bottom to top.
With ``quads=True`` (what draws use) they come as 2x2 quads aligned to even window x, y, in the order (x0, y0),
(x0+1, y0), (x0, y0+1), (x0+1, y0+1), so fragment shaders get screen-space derivatives; pixels a quad holds only to
complete itself (not covered, or certain to fail the early depth test) are flagged in ``Fragments.helper``. A
primitive's quads are its own (never shared with another primitive); a line gives one quad per pixel it covers.
"""
from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np
from numba import njit

from tinygl.core import enums as E
from tinygl.pipeline.fixed import (
    DEPTH_MAX,
    DEPTH_RESOLUTION,
    FIXED_ONE,
    GUARD_BAND_PX,
    INCLUDE_LOWER_HORIZONTAL_EDGES,
    LINE_FIXED_ONE,
    LINE_SUBPIXEL_BITS,
    PIXEL_CENTER,
    POINT_SIZE_MAX,
    POINT_SIZE_MIN,
    SUBPIXEL_BITS,
    snap_away,
    snap_even,
)
from tinygl.core.state import RenderState
from tinygl.core.targets import RenderTarget

# Coordinates beyond this (a broken guard band upstream, or garbage) drop the primitive instead of overflowing.
_COORD_LIMIT = 2.0 * GUARD_BAND_PX
# Depth functions (ES 2.0 section 4.1.5) as the small codes depth_passes takes (ops.py uses them too).
DEPTH_FUNC_CODES = {E.NEVER: 0, E.LESS: 1, E.EQUAL: 2, E.LEQUAL: 3, E.GREATER: 4, E.NOTEQUAL: 5, E.GEQUAL: 6,
                    E.ALWAYS: 7}
# Early depth modes (see _early_depth): off; reject against the buffer as it was before the draw; or run the
# whole depth test on a private copy of the buffer.
_EARLY_OFF, _EARLY_REJECT, _EARLY_SIMULATE = 0, 1, 2
# Funcs under which the stored depth only moves one way during a draw (or not at all).
_MONOTONE_FUNCS = (E.NEVER, E.LESS, E.LEQUAL, E.GREATER, E.GEQUAL, E.EQUAL)
# Largest fragment capacity the simulate mode allocates up front (it must never run out mid-draw).
_SIMULATE_CAP_LIMIT = 1 << 22
# Largest buffer allocated up front; bigger draws grow the buffers as they fill.
_INITIAL_CAP_LIMIT = 1 << 20


@dataclass
class Fragments:
    """Fragments of one draw, in primitive order; window coordinates have a bottom-left origin."""

    x: np.ndarray  # (M,) int32 window pixel column
    y: np.ndarray  # (M,) int32 window pixel row (0 = bottom)
    depth: np.ndarray  # (M,) uint16 quantized window depth (after polygon offset)
    prim: np.ndarray  # (M,) int32 index of the primitive the fragment came from
    bary: np.ndarray  # (M, 3) float64 perspective-correct weights of the primitive's vertices
    frag_z: np.ndarray  # (M,) float64 gl_FragCoord.z
    frag_w: np.ndarray  # (M,) float64 gl_FragCoord.w (interpolated 1 / w_clip)
    front_facing: np.ndarray  # (M,) bool
    point_coord: np.ndarray | None = None  # (M, 2) float64 gl_PointCoord for points, else None
    # (M,) bool: rows that only complete a 2x2 quad (shaded for derivatives, never written); None: no quads
    helper: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.x.shape[0])


class _Out:
    """Growable output buffers shared by the three kernels (capacity doubles when a kernel runs out)."""

    NAMES = ("x", "y", "depth", "prim", "bary", "z", "w", "ff", "hl", "pc")  # pc (point coordinates) last

    def __init__(self, cap: int, with_point_coord: bool) -> None:
        cap = max(int(cap), 64)
        self.x = np.empty(cap, np.int32)
        self.y = np.empty(cap, np.int32)
        self.depth = np.empty(cap, np.uint16)
        self.prim = np.empty(cap, np.int32)
        self.bary = np.empty((cap, 3), np.float64)
        self.z = np.empty(cap, np.float64)
        self.w = np.empty(cap, np.float64)
        self.ff = np.empty(cap, np.bool_)
        self.hl = np.empty(cap, np.bool_)
        self.pc = np.empty((cap if with_point_coord else 1, 2), np.float64)
        self.with_pc = with_point_coord

    def arrays(self) -> tuple:
        """The buffers in kernel argument order (without pc unless this set has point coordinates)."""
        return tuple(getattr(self, name) for name in self.NAMES[:10 if self.with_pc else 9])

    def grow(self, n: int) -> None:
        """Double the capacity, keeping the first n fragments."""
        cap = 2 * self.x.shape[0]
        for name in self.NAMES[:10 if self.with_pc else 9]:
            old = getattr(self, name)
            new = np.empty((cap,) + old.shape[1:], old.dtype)
            new[:n] = old[:n]
            setattr(self, name, new)

    def fragments(self, n: int, quads: bool) -> Fragments:
        """The first n fragments, as views of these buffers (with the helper flags if they form quads)."""
        return Fragments(self.x[:n], self.y[:n], self.depth[:n], self.prim[:n], self.bary[:n], self.z[:n],
                         self.w[:n], self.ff[:n], self.pc[:n] if self.with_pc else None,
                         self.hl[:n] if quads else None)

    def unused(self) -> bool:
        """No Fragments (or other view) refers to these buffers any more: only this object holds them."""
        return all(sys.getrefcount(getattr(self, name)) <= 2 for name in self.NAMES)  # attribute + argument


# One set of buffers per kind (with/without point coordinates), reused by the next draw once nothing refers to
# the previous draw's Fragments: fresh buffers cost a page fault per 4 KiB written, as much as the rasterizing.
_POOL: dict[bool, _Out] = {}


def _buffers(cap: int, with_point_coord: bool) -> _Out:
    """Output buffers for at least cap fragments: the pooled set if it is free and big enough, else a new one.

    New sets have exactly cap entries. Rounding cap up to a power of two (or by 1/8) saved the few
    reallocations of an animation (5 in 40 sphere frames) but made bench/raster.py's frames slower, tinygl's
    by 0.8 ms and llvmpipe's in the same process by 0.85 ms (median, A/B; tinygl alone: no difference). The
    cause is not established; the C allocator's treatment of large blocks that are never freed is the suspect.
    """
    out = _POOL.get(with_point_coord)
    if out is None or out.x.shape[0] < cap or not out.unused():
        out = _Out(cap, with_point_coord)
        _POOL[with_point_coord] = out
    return out


def _clip_rect(state: RenderState, width: int, height: int) -> np.ndarray:
    """Half-open pixel rectangle [x0, x1) x [y0, y1) = viewport ∩ framebuffer ∩ scissor (if enabled)."""
    vx, vy, vw, vh = (int(v) for v in state.viewport)
    x0, y0, x1, y1 = max(vx, 0), max(vy, 0), min(vx + max(vw, 0), int(width)), min(vy + max(vh, 0), int(height))
    if state.scissor_test:
        sx, sy, sw, sh = (int(v) for v in state.scissor_box)
        x0, y0, x1, y1 = max(x0, sx), max(y0, sy), min(x1, sx + max(sw, 0)), min(y1, sy + max(sh, 0))
    return np.array([x0, y0, max(x1, x0), max(y1, y0)], np.int64)


# Estimated fragments per chunk of primitives a draw rasterizes and shades at once (draw.py): bounds the
# fragment arrays (about 60 bytes per fragment) whatever the draw's size; one primitive larger than this
# is a chunk of its own, itself bounded by the target's area.
FRAGMENT_BUDGET = 1 << 18


def primitive_chunks(kind: str, win: np.ndarray, prims: np.ndarray, point_size: np.ndarray | None, width: int,
                     height: int, budget: int = FRAGMENT_BUDGET) -> list[tuple[int, int]]:
    """Split primitives 0..P-1 into consecutive ranges [lo, hi) of at most ``budget`` estimated fragments each
    (or one primitive): triangles by their window bounding box clipped to the target, lines by their longer
    axis, points by their size squared."""
    count = prims.shape[0]
    if count == 0:
        return []
    xy = win[prims][..., :2]  # (P, k, 2)
    if kind == "points":
        size = np.ones(count) if point_size is None else np.nan_to_num(point_size[prims[:, 0]], nan=1.0)
        estimate = (np.minimum(size, POINT_SIZE_MAX) + 2.0) ** 2
    else:
        lo = np.clip(np.nan_to_num(xy.min(axis=1), nan=0.0), 0.0, [width, height])
        hi = np.clip(np.nan_to_num(xy.max(axis=1), nan=0.0), 0.0, [width, height])
        extent = hi - lo + 2.0
        estimate = extent.max(axis=1) if kind == "lines" else extent[:, 0] * extent[:, 1]
    ends = np.searchsorted(np.cumsum(estimate), np.arange(1, int(estimate.sum() // budget) + 1) * float(budget))
    cuts = sorted({0, count, *(int(e) + 1 for e in ends if e + 1 < count)})
    return list(zip(cuts[:-1], cuts[1:]))


def early_depth_plane(state: RenderState, target: RenderTarget) -> np.ndarray | None:
    """The depth plane a draw into ``target`` lets the rasterizer test early (rows top-down, as the kernels
    index it), or None when early depth must not drop anything: no depth test or depth plane, or an active
    stencil test (a fragment failing the depth test still runs its stencil op)."""
    if not state.depth_test or not target.has_depth or (state.stencil_test and target.has_stencil):
        return None
    return target.depth if target.flip_y else target.depth[::-1]


def _early_depth(state: RenderState, early_depth: np.ndarray | None, width: int, height: int, total: int):
    """How the rasterizer may drop fragments that write_fragments would drop anyway: (mode, func, write, buffer, cap).

    Without a hint, only under funcs where the stored depth changes monotonically during a draw (LESS/LEQUAL:
    it only decreases; GREATER/GEQUAL: only increases; EQUAL: never changes; NEVER): a fragment failing against
    the buffer as it was before the draw fails later too, with or without discard, blending or masks. With
    state.fragment_never_discards every fragment the rasterizer emits reaches the depth test in order, so the
    rasterizer can run that very test, writes included, on a private copy of fb.depth: exact for every func.
    Simulation needs capacity for every fragment up front (a resumed draw would see its own writes).
    """
    dummy = np.zeros((int(height), 1), np.uint16)  # only its height is used
    if early_depth is not None and (early_depth.shape != (int(height), int(width)) or early_depth.dtype != np.uint16):
        raise ValueError("early_depth must be the framebuffer's (height, width) uint16 depth plane")
    if early_depth is None or not state.depth_test or state.depth_func not in DEPTH_FUNC_CODES:
        return _EARLY_OFF, 0, False, dummy, min(total, _INITIAL_CAP_LIMIT)
    func = DEPTH_FUNC_CODES[state.depth_func]
    if state.fragment_never_discards and total <= _SIMULATE_CAP_LIMIT:
        return _EARLY_SIMULATE, func, bool(state.depth_mask), early_depth.copy(), total
    if state.depth_func in _MONOTONE_FUNCS:
        return _EARLY_REJECT, func, False, early_depth, min(total, _INITIAL_CAP_LIMIT)
    return _EARLY_OFF, 0, False, dummy, min(total, _INITIAL_CAP_LIMIT)


@njit(cache=True)
def _covers_on_edge(dx: int, dy: int, lower: bool) -> int:
    """1 if pixel centres exactly on this edge belong to the primitive (edge oriented with interior on its left)."""
    if dy < 0:
        return 1  # left edge (traversed downwards in a counter-clockwise polygon, y up)
    if dy == 0:
        if lower:
            return 1 if dx > 0 else 0  # horizontal edge with the interior above it
        return 1 if dx < 0 else 0
    return 0


@njit(cache=True)
def _quantize_depth(z: float) -> int:
    """Clamp window z to [0, 1] and round it to DEPTH_COMPONENT16."""
    if not z >= 0.0:  # also catches NaN
        z = 0.0
    elif z > 1.0:
        z = 1.0
    return int(z * DEPTH_MAX + 0.5)  # truncation is floor here (z >= 0), and much cheaper than np.floor


@njit(cache=True)
def depth_passes(func: int, d: int, stored: int) -> bool:
    """4.1.5 depth comparison of an incoming depth d with the stored value (func from DEPTH_FUNC_CODES). A code's
    bits are the outcomes that pass (1: d < stored, 2: equal, 4: greater; GL's enums in that order), so the test is
    one shift by the outcome, without a branch or jump table (the fused loop runs it per fragment)."""
    return ((func >> (1 + int(d > stored) - int(d < stored))) & 1) != 0


@njit(cache=True)
def _finite_within(v: float) -> bool:
    """v is a number (not NaN/inf) within the coordinate limit."""
    return abs(v) <= _COORD_LIMIT


@njit(cache=True)
def _bbox(xmin, xmax, ymin, ymax, clip):
    """Pixel range [ix0, ix1) x [iy0, iy1) whose centres lie in the fixed-point box, clipped to clip."""
    ix0 = max(-((-xmin) >> SUBPIXEL_BITS), clip[0])
    ix1 = min((xmax >> SUBPIXEL_BITS) + 1, clip[2])
    iy0 = max(-((-ymin) >> SUBPIXEL_BITS), clip[1])
    iy1 = min((ymax >> SUBPIXEL_BITS) + 1, clip[3])
    return ix0, ix1, iy0, iy1


@njit(cache=True)
def _tri_setup(win, inv_w, clip, cull_front, cull_back, front_ccw):
    """Snap, validate and cull every triangle; returns snapped X, Y (T, 3), the surviving mask and the sum of
    their clipped bounding-box areas (an upper bound on the fragment count)."""
    T = win.shape[0]
    X = np.zeros((T, 3), np.int64)
    Y = np.zeros((T, 3), np.int64)
    live = np.zeros(T, np.bool_)
    total = 0
    for t in range(T):
        ok = True
        for k in range(3):
            ok = ok and _finite_within(win[t, k, 0]) and _finite_within(win[t, k, 1])
            ok = ok and np.isfinite(win[t, k, 2]) and np.isfinite(inv_w[t, k])
        if not ok:
            continue
        for k in range(3):
            X[t, k] = snap_even(win[t, k, 0])
            Y[t, k] = snap_even(win[t, k, 1])
        area = (X[t, 1] - X[t, 0]) * (Y[t, 2] - Y[t, 0]) - (X[t, 2] - X[t, 0]) * (Y[t, 1] - Y[t, 0])
        if area == 0:
            continue
        front = (area > 0) == front_ccw
        if (front and cull_front) or ((not front) and cull_back):
            continue
        ix0, ix1, iy0, iy1 = _bbox(min(X[t, 0], X[t, 1], X[t, 2]), max(X[t, 0], X[t, 1], X[t, 2]),
                                   min(Y[t, 0], Y[t, 1], Y[t, 2]), max(Y[t, 0], Y[t, 1], Y[t, 2]), clip)
        if ix0 < ix1 and iy0 < iy1:
            live[t] = True
            total += (ix1 - ix0 + 2) * (iy1 - iy0 + 2)  # room for the quads around the box
    return X, Y, live, total


@njit(cache=True)
def _weight_planes(win, t, x0, x1, x2, y0, y1, y2):
    """Screen-space barycentric planes of triangle t: weight k at pixel (ix, iy) is g[3k] ix + g[3k+1] iy + g[3k+2]
    for the 9-tuple g returned.

    Like llvmpipe's attribute planes they come from the unsnapped float vertices (snapping a thin triangle can
    move its plane a lot), relative to pixel centres; if snapping flipped or collapsed the float triangle,
    the snapped vertices (x*, y* in fixed point) are used instead.
    """
    fx0, fy0 = win[t, 0, 0] - PIXEL_CENTER, win[t, 0, 1] - PIXEL_CENTER
    fx1, fy1 = win[t, 1, 0] - PIXEL_CENTER, win[t, 1, 1] - PIXEL_CENTER
    fx2, fy2 = win[t, 2, 0] - PIXEL_CENTER, win[t, 2, 1] - PIXEL_CENTER
    area = (fx1 - fx0) * (fy2 - fy0) - (fx2 - fx0) * (fy1 - fy0)
    snapped = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if not ((area > 0.0 and snapped > 0) or (area < 0.0 and snapped < 0)):
        fx0, fy0, fx1, fy1 = x0 / FIXED_ONE, y0 / FIXED_ONE, x1 / FIXED_ONE, y1 / FIXED_ONE
        fx2, fy2 = x2 / FIXED_ONE, y2 / FIXED_ONE
        area = (fx1 - fx0) * (fy2 - fy0) - (fx2 - fx0) * (fy1 - fy0)
    ia = 1.0 / area
    # weight 0 = cross(v2 - v1, p - v1) / area, and cyclically.
    return (-(fy2 - fy1) * ia, (fx2 - fx1) * ia, ((fy2 - fy1) * fx1 - (fx2 - fx1) * fy1) * ia,
            -(fy0 - fy2) * ia, (fx0 - fx2) * ia, ((fy0 - fy2) * fx2 - (fx0 - fx2) * fy2) * ia,
            -(fy1 - fy0) * ia, (fx1 - fx0) * ia, ((fy1 - fy0) * fx0 - (fx1 - fx0) * fy0) * ia)


@njit(cache=True, inline="always")   # once per triangle, in both loops; inlined so it costs what the code did inline
def _tri_prelude(X, Y, win, IW, t, clip, front_ccw, lower, offset_on, factor, units):
    """Triangle t's per-triangle set-up, shared by _tri_kernel and the fused loop (fused_template.py):
    (front, iy0, iy1, edges, g, z0, z1, z2, w0, w1, w2, offset). Its rows are [iy0, iy1) of its bounding box
    clipped to clip; ``edges`` are what _row_run takes after the row (``_row_run(iy, edges)``); g its weight
    planes (_weight_planes); z, 1/w of its vertices and its polygon offset (0.0 unless ``offset_on``)."""
    x0, x1, x2 = X[t, 0], X[t, 1], X[t, 2]
    y0, y1, y2 = Y[t, 0], Y[t, 1], Y[t, 2]
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    front = (area > 0) == front_ccw
    ix0, ix1, iy0, iy1 = _bbox(min(x0, x1, x2), max(x0, x1, x2), min(y0, y1, y2), max(y0, y1, y2), clip)
    s = 1 if area > 0 else -1
    # Edge k is opposite vertex k, oriented so the interior is on its left: E_k(v_k) = |area|.
    dx0, dy0 = (x2 - x1) * s, (y2 - y1) * s
    dx1, dy1 = (x0 - x2) * s, (y0 - y2) * s
    dx2, dy2 = (x1 - x0) * s, (y1 - y0) * s
    # Coverage test E_k + c_k > 0, with c_k = 1 on edges whose centres belong to the triangle.
    c0 = _covers_on_edge(dx0, dy0, lower)
    c1 = _covers_on_edge(dx1, dy1, lower)
    c2 = _covers_on_edge(dx2, dy2, lower)
    g = _weight_planes(win, t, x0, x1, x2, y0, y1, y2)
    z0, z1, z2 = win[t, 0, 2], win[t, 1, 2], win[t, 2, 2]
    w0, w1, w2 = IW[t, 0], IW[t, 1], IW[t, 2]
    offset = 0.0
    if offset_on:
        dzdx = g[0] * z0 + g[3] * z1 + g[6] * z2
        dzdy = g[1] * z0 + g[4] * z1 + g[7] * z2
        offset = factor * max(abs(dzdx), abs(dzdy)) + units * DEPTH_RESOLUTION
    sx0, sx1, sx2 = dy0 * FIXED_ONE, dy1 * FIXED_ONE, dy2 * FIXED_ONE
    edges = (iy0, iy1, ix0, ix1 - ix0, ix0 << SUBPIXEL_BITS, dx0, dy0, dx1, dy1, dx2, dy2, x0, y0, x1, y1, x2, y2,
             c0, c1, c2, sx0, sx1, sx2, _steps_inverse(sx0, sx1, sx2))
    return front, iy0, iy1, edges, g, z0, z1, z2, w0, w1, w2, offset


@njit(cache=True)
def _tri_kernel(X, Y, live, win, IW, clip, front_ccw, lower, offset_on, factor, units, early, func, write, dbuf,
                q, t0, n, ox, oy, od, op, ob, oz, ow, off, oh):
    """Rasterize live triangles t0.. into the buffers from index n; returns (next triangle, count).

    If the buffers fill up, the partial triangle is rolled back and its index returned so the caller can grow
    the buffers and resume. Each row's covered run is found first from the three integer edge functions, then
    only its pixels are visited, left to right; with q = 2 the pixels come as 2x2 quads (TL, TR, BL, BR in window
    x, y), each of a band of two rows, helper pixels flagged in oh.
    """
    T = X.shape[0]
    cap = ox.shape[0]
    height = dbuf.shape[0]
    for t in range(t0, T):
        if not live[t]:
            continue
        front, iy0, iy1, edges, g, z0, z1, z2, w0, w1, w2, offset = _tri_prelude(
            X, Y, win, IW, t, clip, front_ccw, lower, offset_on, factor, units)
        n_start = n
        # Bands of q rows (q = 2: 2x2 quads at even window x, y; q = 1: single pixels). A block is emitted when
        # one of its covered pixels may pass the early depth test; its other pixels are helpers.
        for by in range(iy0 - (iy0 & (q - 1)), iy1, q):
            lo0, hi0 = _row_run(by, edges)
            lo1, hi1 = lo0, lo0
            if q == 2:
                lo1, hi1 = _row_run(by + 1, edges)
            if hi0 <= lo0:
                lo, hi = lo1, hi1
            elif hi1 <= lo1:
                lo, hi = lo0, hi0
            else:
                lo, hi = min(lo0, lo1), max(hi0, hi1)
            for bx in range(lo - (lo & (q - 1)), hi, q):
                if n + q * q > cap:
                    return t, n_start
                alive = False
                for k in range(q * q):
                    ix = bx + (k & 1)
                    iy = by + (k >> 1)
                    covered = (lo0 <= ix < hi0) if k < 2 else (lo1 <= ix < hi1)
                    m = n + k
                    d = _tri_fragment(g, ix, iy, z0, z1, z2, w0, w1, w2, offset, m, ob, oz, ow)
                    if covered and early != 0:
                        row = height - 1 - iy
                        covered = depth_passes(func, d, dbuf[row, ix])
                        if covered and write:
                            dbuf[row, ix] = d
                    alive = alive or covered
                    ox[m] = ix
                    oy[m] = iy
                    od[m] = d
                    op[m] = t
                    off[m] = front
                    oh[m] = not covered
                if alive:
                    n += q * q
    return T, n


@njit(cache=True, inline="always")   # per row of every triangle: a call passed its 25 arguments on the stack
def _row_run(iy, edges):
    """The covered pixels [lo, hi) of window row iy of a triangle (empty outside its box rows [iy0, iy1)); ``edges``
    from _tri_prelude (a tuple, not star-arguments: numba inlines no call with those).

    Pixel ix0 + j is covered where every edge function E_k + c_k - sx_k j is at least 1; each edge bounds j
    on one side (_edge_span), so a row of a convex triangle is one run, found without visiting its pixels.
    rs = _steps_inverse(sx0, sx1, sx2), once per triangle.
    """
    iy0, iy1, ix0, nx, px, dx0, dy0, dx1, dy1, dx2, dy2, x0, y0, x1, y1, x2, y2, c0, c1, c2, sx0, sx1, sx2, rs = edges
    if iy < iy0 or iy >= iy1:
        return ix0, ix0
    py = iy << SUBPIXEL_BITS
    # E_k + c_k at ix0.
    a0 = dx0 * (py - y1) - dy0 * (px - x1) + c0
    a1 = dx1 * (py - y2) - dy1 * (px - x2) + c1
    a2 = dx2 * (py - y0) - dy2 * (px - x0) + c2
    j0, j1 = _edge_span(a0, sx0, rs[0], 0, nx)
    j0, j1 = _edge_span(a1, sx1, rs[1], j0, j1)
    j0, j1 = _edge_span(a2, sx2, rs[2], j0, j1)
    if j0 >= j1:
        return ix0, ix0
    return ix0 + j0, ix0 + j1


@njit(cache=True)
def _steps_inverse(sx0, sx1, sx2):
    """1 / sx_k of a triangle's three edge steps (0.0 for a zero step): _edge_span's estimates."""
    return (1.0 / sx0 if sx0 != 0 else 0.0, 1.0 / sx1 if sx1 != 0 else 0.0, 1.0 / sx2 if sx2 != 0 else 0.0)


@njit(cache=True)
def _edge_span(a, s, inv_s, j0, j1):
    """[j0, j1) narrowed to the integers j where a - s j >= 1 (an edge function stepping by -s per pixel).

    Exact integer answer: a float estimate of the crossing ((a - 1) * inv_s, inv_s ~ 1 / s; |a| < 2**53), moved
    by integer tests until it is the last (s > 0) or first (s < 0) j that passes. An integer divide per edge
    and row cost more than this; visiting every pixel of the box row cost more on large triangles.
    """
    if s > 0:
        e = int(np.floor((a - 1) * inv_s))
        while a - s * (e + 1) >= 1:
            e += 1
        while a - s * e < 1:
            e -= 1
        return j0, min(j1, e + 1)
    if s < 0:
        e = int(np.ceil((a - 1) * inv_s))
        while a - s * (e - 1) >= 1:
            e -= 1
        while a - s * e < 1:
            e += 1
        return max(j0, e), j1
    return (j0, j1) if a >= 1 else (j0, j0)


@njit(cache=True)
def _tri_fragment(g, ix, iy, z0, z1, z2, w0, w1, w2, offset, m, ob, oz, ow) -> int:
    """Perspective-correct weights, z and 1/w of pixel (ix, iy) of a triangle into row m; returns its 16-bit depth."""
    b0 = g[0] * ix + (g[1] * iy + g[2])
    b1 = g[3] * ix + (g[4] * iy + g[5])
    b2 = g[6] * ix + (g[7] * iy + g[8])
    z = b0 * z0 + b1 * z1 + b2 * z2 + offset
    if z < 0.0:
        z = 0.0
    elif z > 1.0:
        z = 1.0
    p0 = b0 * w0
    p1 = b1 * w1
    p2 = b2 * w2
    sw = p0 + p1 + p2
    if sw > 0.0 and sw < np.inf:
        r = 1.0 / sw
        ob[m, 0] = p0 * r
        ob[m, 1] = p1 * r
        ob[m, 2] = p2 * r
    else:
        ob[m, 0] = b0
        ob[m, 1] = b1
        ob[m, 2] = b2
    oz[m] = z
    ow[m] = sw
    return _quantize_depth(z)


def _checked(win, inv_w, k: int) -> tuple[np.ndarray, np.ndarray]:
    """win as a C-contiguous (P, k, 3) float64 array and inv_w as (P, k), or ValueError (the kernels index them
    without bounds checks)."""
    win = np.ascontiguousarray(win, np.float64)
    inv_w = np.ascontiguousarray(inv_w, np.float64)
    p = win.shape[0] if win.ndim else 0
    if win.shape != ((p, 3) if k == 1 else (p, k, 3)) or inv_w.shape != ((p,) if k == 1 else (p, k)):
        raise ValueError(f"window coordinates {win.shape} and 1/w {inv_w.shape} do not describe the same "
                         f"{p} primitives of {k} vertices")
    return win.reshape(p, k, 3), inv_w.reshape(p, k)


def _run(kernel, count: int, out: _Out, *args) -> int:
    """Call a resumable kernel until all primitives are done, growing the buffers when they fill."""
    t, n = 0, 0
    while True:
        t, n = kernel(*args, t, n, *out.arrays())
        if t >= count:
            return n
        out.grow(n)


def rasterize_triangles(win: np.ndarray, inv_w: np.ndarray, state: RenderState, width: int, height: int,
                        early_depth: np.ndarray | None = None, quads: bool = False) -> Fragments:
    """Fragments of triangles given as window xyz (T, 3, 3) with per-vertex 1/w_clip (T, 3).

    Culling uses the signed area of the snapped vertices with state.front_face / cull_face_mode; zero-area
    triangles draw nothing; polygon offset (ES 2.0 section 3.5.2) is added to depth when
    state.polygon_offset_fill. early_depth (optional, fb.depth before the draw; never written) lets the
    rasterizer drop fragments whose depth test is certain to fail in write_fragments (see _early_depth).
    """
    win, inv_w = _checked(win, inv_w, 3)
    clip = _clip_rect(state, width, height)
    cull = bool(state.cull_face)
    cull_front = cull and state.cull_face_mode in (E.FRONT, E.FRONT_AND_BACK)
    cull_back = cull and state.cull_face_mode in (E.BACK, E.FRONT_AND_BACK)
    front_ccw = state.front_face == E.CCW
    X, Y, live, total = _tri_setup(win, inv_w, clip, cull_front, cull_back, front_ccw)
    early, func, write, dbuf, cap = _early_depth(state, early_depth, width, height, total)
    out = _buffers(cap, False)
    n = _run(_tri_kernel, win.shape[0], out, X, Y, live, win, inv_w, clip, front_ccw,
             INCLUDE_LOWER_HORIZONTAL_EDGES, bool(state.polygon_offset_fill), float(state.polygon_offset_factor),
             float(state.polygon_offset_units), early, func, write, dbuf, 2 if quads else 1)
    return out.fragments(n, quads)


@njit(cache=True)
def _line_snap(v: float) -> int:
    """Line endpoint coordinate on the LINE_SUBPIXEL_BITS grid, relative to the pixel centre (ties to even)."""
    return int(np.rint((v - PIXEL_CENTER) * LINE_FIXED_ONE))


@njit(cache=True)
def _diamond_hit(ua, va, ub, vb, nx, ny) -> bool:
    """Diamond-exit test (ES 2.0 section 3.4.1) of one pixel, exactly, in fixed point relative to its centre.

    (ua, va), (ub, vb): the segment's ends minus the pixel centre; (nx, ny): the segment's normal. The pixel is
    produced when the segment meets the open diamond |x| + |y| < 1/2 and does not end inside it. Ties on the
    diamond's boundary are broken as the spec says, by moving both ends by -(eps, eps**2) for an infinitesimal
    eps; that is worked out symbolically below, so the test is exact integer arithmetic.
    """
    half = LINE_FIXED_ONE // 2
    # The end inside the diamond: |ub - eps| + |vb - eps^2| < half; on the boundary the eps term decides.
    s_b = abs(ub) + abs(vb)
    if s_b < half or (s_b == half and ub > 0):
        return False
    # Separating axes of the diamond, (1, 1) and (1, -1): both ends shift by a positive infinitesimal
    # (eps + eps^2, resp. eps - eps^2) towards -infinity, so touching the open diamond is no contact.
    p, q = ua + va, ub + vb
    if max(p, q) + half <= 0 or min(p, q) - half > 0:
        return False
    p, q = ua - va, ub - vb
    if max(p, q) + half <= 0 or min(p, q) - half > 0:
        return False
    # The segment's own normal: |n . (centre - a')| < max(|nx|, |ny|) * half, with a' = a - (eps, eps^2).
    k = -(nx * ua + ny * va)
    m = max(abs(nx), abs(ny)) * half
    if abs(k) != m:
        return abs(k) < m
    if k > 0:
        return nx < 0 or (nx == 0 and ny < 0)
    return nx > 0 or (nx == 0 and ny > 0)


@njit(cache=True)
def _line_setup(win, inv_w):
    """Valid segments (finite, within the coordinate limit) and an upper bound on their fragment count."""
    L = win.shape[0]
    valid = np.zeros(L, np.bool_)
    total = 0
    for t in range(L):
        ok = True
        for k in range(2):
            ok = ok and _finite_within(win[t, k, 0]) and _finite_within(win[t, k, 1])
            ok = ok and np.isfinite(win[t, k, 2]) and np.isfinite(inv_w[t, k])
        if ok:
            valid[t] = True
            total += 4 * (int(max(abs(win[t, 1, 0] - win[t, 0, 0]), abs(win[t, 1, 1] - win[t, 0, 1]))) + 3)
    return valid, total


@njit(cache=True)
def _line_kernel(win, IW, valid, clip, early, func, write, dbuf, q, t0, n, ox, oy, od, op, ob, oz, ow, off, oh):
    """Rasterize valid segments t0.. (window xyz endpoints (L, 2, 3)) into the buffers; resumable like _tri_kernel.

    Endpoints are snapped to the 1/4096 grid (LINE_SUBPIXEL_BITS). Along the major axis every pixel centre
    line within a pixel of the segment is visited, and the few rows (columns) near the segment there are put
    to the exact diamond-exit test, in increasing x (y) order.
    """
    L = win.shape[0]
    cap = ox.shape[0]
    height = dbuf.shape[0]
    for t in range(t0, L):
        if not valid[t]:
            continue
        XA, YA = _line_snap(win[t, 0, 0]), _line_snap(win[t, 0, 1])
        XB, YB = _line_snap(win[t, 1, 0]), _line_snap(win[t, 1, 1])
        dx, dy = XB - XA, YB - YA
        if dx == 0 and dy == 0:
            continue
        nx, ny = -dy, dx
        x_major = abs(dx) >= abs(dy)
        # Major axis a (x or y), minor axis b; pixel i along a has its centre at fixed point i * LINE_FIXED_ONE.
        if x_major:
            a0, a1, b0, da, db = XA, XB, YA, dx, dy
            lo_a, hi_a, lo_b, hi_b = clip[0], clip[2], clip[1], clip[3]
        else:
            a0, a1, b0, da, db = YA, YB, XA, dy, dx
            lo_a, hi_a, lo_b, hi_b = clip[1], clip[3], clip[0], clip[2]
        i0 = max(-((LINE_FIXED_ONE - min(a0, a1)) >> LINE_SUBPIXEL_BITS), lo_a)
        i1 = min(((max(a0, a1) + LINE_FIXED_ONE) >> LINE_SUBPIXEL_BITS) + 1, hi_a)
        slope = db / da
        inv_len = 1.0 / da
        za, zb, wa, wb = win[t, 0, 2], win[t, 1, 2], IW[t, 0], IW[t, 1]
        n_start = n
        for i in range(i0, i1):
            ca = i << LINE_SUBPIXEL_BITS
            # Where the segment's line crosses this centre line, in pixels along the minor axis (floor by
            # truncating a value made positive: |coordinates| < 2**15 px; np.floor is a slow library call).
            jb = int((b0 + (ca - a0) * slope) / LINE_FIXED_ONE + 65536.0) - 65536
            # With |slope| <= 1 a diamond the segment meets has its centre within 1/2 of that crossing.
            for j in range(max(jb, lo_b), min(jb + 2, hi_b)):
                cb = j << LINE_SUBPIXEL_BITS
                if x_major:
                    ix, iy, cx, cy = i, j, ca, cb
                else:
                    ix, iy, cx, cy = j, i, cb, ca
                if not _diamond_hit(XA - cx, YA - cy, XB - cx, YB - cy, nx, ny):
                    continue
                # Attributes vary along the major axis only, as in llvmpipe ("preferred wide-lines formula"),
                # and extrapolate (unclamped, as llvmpipe) at end pixels whose centres lie beyond an endpoint.
                f = (ca - a0) * inv_len
                d = _quantize_depth(min(max((1.0 - f) * za + f * zb, 0.0), 1.0))
                if early != 0 and not depth_passes(func, d, dbuf[height - 1 - iy, ix]):
                    continue
                if n + q * q > cap:
                    return t, n_start
                if write:
                    dbuf[height - 1 - iy, ix] = d
                # q = 2: the 2x2 quad holding the pixel, the other three as helpers (a quad per line pixel).
                bx, by = ix - (ix & (q - 1)), iy - (iy & (q - 1))
                for k in range(q * q):
                    px, py = bx + (k & 1), by + (k >> 1)
                    m = n + k
                    major = (px if x_major else py) << LINE_SUBPIXEL_BITS  # ca for the pixel itself
                    od[m] = _line_fragment(major, a0, inv_len, za, zb, wa, wb, m, ob, oz, ow)
                    ox[m] = px
                    oy[m] = py
                    op[m] = t
                    off[m] = True
                    oh[m] = not (px == ix and py == iy)
                n += q * q
    return L, n


@njit(cache=True)
def _line_fragment(ca, a0, inv_len, za, zb, wa, wb, m, ob, oz, ow) -> int:
    """Weights, z and 1/w into row m of the line pixel whose major-axis centre is ca; returns its 16-bit depth."""
    f = (ca - a0) * inv_len
    z = min(max((1.0 - f) * za + f * zb, 0.0), 1.0)
    p0 = (1.0 - f) * wa
    p1 = f * wb
    sw = p0 + p1
    if sw > 0.0 and sw < np.inf:
        r = 1.0 / sw
        ob[m, 0] = p0 * r
        ob[m, 1] = p1 * r
    else:
        ob[m, 0] = 1.0 - f
        ob[m, 1] = f
    ob[m, 2] = 0.0
    oz[m] = z
    ow[m] = sw
    return _quantize_depth(z)


def rasterize_lines(win: np.ndarray, inv_w: np.ndarray, state: RenderState, width: int, height: int,
                    early_depth: np.ndarray | None = None, quads: bool = False) -> Fragments:
    """Fragments of width-1 segments given as window xyz endpoints (L, 2, 3) with 1/w_clip (L, 2).

    GL's diamond-exit rule exactly (ties broken by the spec's -(eps, eps^2) perturbation); bary holds
    (w_a, w_b, 0), interpolated along the major axis as llvmpipe does.
    """
    win, inv_w = _checked(win, inv_w, 2)
    valid, total = _line_setup(win, inv_w)
    early, func, write, dbuf, cap = _early_depth(state, early_depth, width, height, total)
    out = _buffers(cap, False)
    n = _run(_line_kernel, win.shape[0], out, win, inv_w, valid, _clip_rect(state, width, height), early, func,
             write, dbuf, 2 if quads else 1)
    return out.fragments(n, quads)


@njit(cache=True)
def _point_kernel(win, IW, S, clip, lower, early, func, write, dbuf, q, t0, n, ox, oy, od, op, ob, oz, ow, off, oh,
                  opc):
    """Rasterize points t0.. as size x size squares (ES 2.0 section 3.3) into the buffers; resumable.

    Points with a non-finite or out-of-limit position or 1/w are skipped.
    """
    count = win.shape[0]
    cap = ox.shape[0]
    height = dbuf.shape[0]
    cx0, cy0, cx1, cy1 = clip[0], clip[1], clip[2], clip[3]
    for t in range(t0, count):
        x, y, size = win[t, 0], win[t, 1], S[t]
        if not (_finite_within(x) and _finite_within(y) and np.isfinite(win[t, 2]) and np.isfinite(IW[t])):
            continue
        # llvmpipe: the square's side in fixed point, corners snapped; left and lower sides are inclusive.
        fw = max(FIXED_ONE, snap_away(size))
        qx0 = snap_away(x - PIXEL_CENTER) - fw // 2
        qy0 = snap_away(y - PIXEL_CENTER) - fw // 2
        qx1 = qx0 + fw
        qy1 = qy0 + fw
        c_lo = 0 if lower else 1  # lower side inclusive unless the other vertical convention is chosen
        ix0 = max(-((-qx0) >> SUBPIXEL_BITS), cx0)
        ix1 = min(-((-qx1) >> SUBPIXEL_BITS), cx1)
        iy0 = max(-((-(qy0 + c_lo)) >> SUBPIXEL_BITS), cy0)
        iy1 = min(-((-(qy1 + c_lo)) >> SUBPIXEL_BITS), cy1)
        z = min(max(win[t, 2], 0.0), 1.0)
        d = _quantize_depth(z)
        n_start = n
        for by in range(iy0 - (iy0 & (q - 1)), iy1, q):
            for bx in range(ix0 - (ix0 & (q - 1)), ix1, q):
                if n + q * q > cap:
                    return t, n_start
                alive = False
                for k in range(q * q):
                    ix, iy = bx + (k & 1), by + (k >> 1)
                    covered = ix0 <= ix < ix1 and iy0 <= iy < iy1
                    if covered and early != 0:
                        covered = depth_passes(func, d, dbuf[height - 1 - iy, ix])
                        if covered and write:
                            dbuf[height - 1 - iy, ix] = d
                    alive = alive or covered
                    m = n + k
                    ox[m] = ix
                    oy[m] = iy
                    od[m] = d
                    op[m] = t
                    ob[m, 0] = 1.0
                    ob[m, 1] = 0.0
                    ob[m, 2] = 0.0
                    oz[m] = z
                    ow[m] = IW[t]
                    off[m] = True
                    oh[m] = not covered
                    # gl_PointCoord: s to the right, t downwards (origin at the upper left, ES 2.0 3.3).
                    opc[m, 0] = 0.5 + (ix + PIXEL_CENTER - x) / size
                    opc[m, 1] = 0.5 - (iy + PIXEL_CENTER - y) / size
                if alive:
                    n += q * q
    return count, n


def rasterize_points(win: np.ndarray, inv_w: np.ndarray, size: np.ndarray, state: RenderState, width: int,
                     height: int, early_depth: np.ndarray | None = None, quads: bool = False) -> Fragments:
    """Fragments of points: squares of side size (clamped to ALIASED_POINT_SIZE_RANGE) centred at each vertex.

    Covers the pixels whose centres fall inside (left/lower sides inclusive); point_coord is gl_PointCoord.
    """
    win, inv_w = _checked(win, inv_w, 1)
    win, inv_w = win[:, 0], inv_w[:, 0]
    size = np.broadcast_to(np.asarray(size, np.float64), (win.shape[0],))
    size = np.clip(np.nan_to_num(size, nan=POINT_SIZE_MIN), POINT_SIZE_MIN, POINT_SIZE_MAX)  # +inf -> max
    total = int(((np.ceil(size) + 3) ** 2).sum())  # (ceil(size) + 1)^2 centres, widened to whole quads
    early, func, write, dbuf, cap = _early_depth(state, early_depth, width, height, total)
    out = _buffers(cap, True)
    n = _run(_point_kernel, win.shape[0], out, win, inv_w, size, _clip_rect(state, width, height),
             INCLUDE_LOWER_HORIZONTAL_EDGES, early, func, write, dbuf, 2 if quads else 1)
    return out.fragments(n, quads)
