"""The fused draw's vertex projection, rasterizer and fragment stores, compiled once for every program of compiled
shaders.

``project_vertices`` finishes a program's vertex shader run (fused_template.run_vertices) as the batch path does.
A program's module (tinygl.pipeline.fused, fused_template.py) compiles only its shaders and its fragment loop over a
triangle's gathered row runs (early depth test, shading, the direct store into the panel); ``draw_rows`` does
everything else (set-up, row runs, each pixel's weights and depth, the stores of blending and stencil) and calls the
fragment loop through its address (tinygl.pipeline.fused_calls), with the program's uniforms behind an untyped pointer. Its
own signature is fixed (DRAW_ROWS), so numba caches one machine code for all programs: a program used to compile this
code, and optimize it again as part of its kernel, in each of its modules.

The loop follows tinygl.pipeline.raster._tri_kernel step for step (same set-up, fill rule, row runs, depth and weight
formulas), so the fragments, their order and their interpolated values are the batch path's bit for bit.
"""
from __future__ import annotations

import numpy as np
from numba import njit, types

from tinygl.core.targets import INFO_FLIP_Y, INFO_HEIGHT, INFO_WIDTH
from tinygl.pipeline.clip import project_vertex
from tinygl.pipeline.fixed import DEPTH_MAX, SUBPIXEL_BITS
from tinygl.pipeline.fused_calls import function_at, stash
from tinygl.pipeline.ops import (OP_DEPTH_FUNC, OP_DEPTH_MASK, OP_DEPTH_TEST, OP_DITHER, OP_STENCIL_TEST,
                                 color_mask_565, direct_565, store_fragments)
from tinygl.pipeline.raster import _row_run, _tri_prelude, _tri_setup, depth_passes

_F64_2D = types.float64[:, ::1]
_I64 = types.int64[::1]
# Inputs are read-only: a writable array converts to one where draw_rows is called.
_IN_2D = types.Array(types.float64, 2, "C", readonly=True)
_IN_1D = types.Array(types.float64, 1, "C", readonly=True)
# What the fragment loop works in, the same for a whole draw (row_loop hands it over behind one pointer: passed as
# arguments, their fields cost a hundred stack words per call, per triangle): vertex varying table (N, K), the
# triangle's row runs (R, 4), their weights, z and 1/w (5, S) and depths (S,), the depth and RGB565 planes, gathered
# x, y, depth and colour out, row_loop's ctl.
SCRATCH = types.Tuple((_IN_2D, types.int64[:, ::1], _F64_2D, _I64, types.uint16[:, ::1], types.uint16[:, ::1],
                       types.int32[::1], types.int32[::1], types.uint16[::1], _F64_2D, types.UniTuple(types.int64, 8)))
# A program's fragment loop (fused_template.shade_run): (uniforms pointer, SCRATCH pointer, the triangle's vertex
# rows v0, v1, v2 of the varying table, weight planes g, vertex 1/w w0, w1, w2, front facing, how many row runs)
# -> (kept fragments with a NaN colour, fragments gathered for ops.store_fragments).
SHADE_RUN = types.UniTuple(types.int64, 2)(
    types.voidptr, types.voidptr, types.int64, types.int64, types.int64, types.UniTuple(types.float64, 9),
    types.float64, types.float64, types.float64, types.boolean, types.int64)
# draw_rows: (fragment loop's address, uniforms pointer, win (N, 3), inv_w (N,), varying table (N, K), prims (T, 3),
# params, offsets, ops, the target's planes as core.targets.kernel_args gives them) -> NaN colour count.
DRAW_ROWS = types.int64(types.int64, types.voidptr, _IN_2D, _IN_1D, _IN_2D,
                        types.Array(types.int64, 2, "C", readonly=True), _I64, types.float64[::1], _I64,
                        types.uint16[:, ::1], types.uint8[:, :, ::1], types.uint16[:, ::1], types.uint8[:, ::1], _I64)
_shader_at = function_at(SHADE_RUN)
# Rows of the pixel scratch wr: weights, z, 1/w (row_loop), window x, y (early_fragments)
WR_ROWS = 7
# The largest clipped box (pixels) of a triangle row_loop scans whole (box_pixels) rather than row by row; at most SPAN
SMALL_BOX = 128
# The fewest pixels per run, on average, for which shade_run stores run by run (store_runs) rather than pixel by
# pixel (store_direct)
RUN_STORE = 8
# Pixels row_loop gathers before the fragment loop takes them, at least a target row: one call for several rows of
# a small triangle, the scratch rows small enough to stay in the L1 cache.
SPAN = 256
# draw_rows_at(address)(...): draw_rows called through its address (a program's module calls it so)
draw_rows_at = function_at(DRAW_ROWS)


@njit(cache=True)
def project_vertices(position, view, max_coord, win, inv_w, inside, valid):
    """The vertex shader's clip positions (N, 4) tested, rounded to float32 in place and projected for the viewport
    ``view`` (Viewport.kernel_params()): window xyz (N, 3), 1/w (N,), inside (N,) and valid (N,: every |coordinate|
    <= max_coord, before rounding). Returns how many vertices are outside some clip plane and how many are invalid."""
    outside = 0
    invalid = 0
    for i in range(position.shape[0]):
        x, y, z, w = position[i, 0], position[i, 1], position[i, 2], position[i, 3]
        ok = abs(x) <= max_coord and abs(y) <= max_coord and abs(z) <= max_coord and abs(w) <= max_coord
        valid[i] = ok
        if not ok:
            invalid += 1
        x, y = np.float64(np.float32(x)), np.float64(np.float32(y))
        z, w = np.float64(np.float32(z)), np.float64(np.float32(w))
        position[i, 0], position[i, 1], position[i, 2], position[i, 3] = x, y, z, w
        win[i, 0], win[i, 1], win[i, 2], inv_w[i], ins = project_vertex(x, y, z, w, view, True)
        inside[i] = ins
        if not ins:
            outside += 1
    return outside, invalid


@njit(cache=True)
def draw_rows(shader, uniforms, win, inv_w, table, prims, params, offsets, ops, color565, color8, depth, stencil, info):
    """One draw's (clipped) triangles, from the vertex table to the stored pixels: each triangle's window coordinates
    gathered from win (N, 3) and inv_w (N,) by its vertex rows prims (T, 3), raster._tri_setup, then row_loop.
    ``params`` (fused.triangle_params): int64 [clip rectangle (4), cull front, cull back, front is CCW, lower-edge
    rule, polygon offset on]; ``offsets`` [factor, units]. Returns how many kept fragments had a NaN colour."""
    count = prims.shape[0]
    tri_win = np.empty((count, 3, 3))
    tri_inv_w = np.empty((count, 3))
    for t in range(count):
        for k in range(3):
            v = prims[t, k]
            tri_win[t, k, 0], tri_win[t, k, 1], tri_win[t, k, 2] = win[v, 0], win[v, 1], win[v, 2]
            tri_inv_w[t, k] = inv_w[v]
    clip = params[0:4]
    front_ccw = params[6] != 0
    X, Y, live, _ = _tri_setup(tri_win, tri_inv_w, clip, params[4] != 0, params[5] != 0, front_ccw)
    w = max(info[INFO_WIDTH], SPAN)
    return row_loop(_shader_at(shader), uniforms, X, Y, live, tri_win, tri_inv_w, prims, table, clip, front_ccw,
                    params[7] != 0, params[8] != 0, offsets[0], offsets[1], (color565, color8, depth, stencil, info),
                    ops, np.empty((w, 4), np.int64), np.empty((WR_ROWS, w), np.float64), np.empty(w, np.int64),
                    np.empty(w, np.int32), np.empty(w, np.int32), np.empty(w, np.uint16), np.empty(w, np.bool_),
                    np.empty((w, 4), np.float64))


# row_loop and flush count no references (they allocate nothing, and every array they touch is draw_rows'): with
# the program's fragment loop an opaque call between, numba could not drop the increments and decrements of each
# array argument around it, about 40 atomic operations per triangle (most of the lit sphere's lost time).
@njit(cache=True, _nrt=False)
def row_loop(shade, uniforms, X, Y, live, win, IW, prims, table, clip, front_ccw, lower, offset_on, factor, units,
             target, ops, runs, wr, wd, sx, sy, sd, sf, srgba):
    """Rasterize, shade and store the live triangles in order (raster._tri_setup's X, Y, live; win (T, 3, 3),
    IW (T, 3); prims (T, 3) rows of the vertex varying table); returns how many kept fragments had a NaN colour.

    A triangle's covered row runs are gathered, row after row (a triangle with a box of at most SMALL_BOX pixels:
    the box scanned whole, box_pixels), until the triangle ends or the next run might not fit the scratch (at least
    a target row): each run's pixels' weights, z, 1/w and window x, y (wr (WR_ROWS, S)) and 16-bit depths (wd (S,))
    are computed here, in a loop without branches that the compiler vectorises (fragment_at), and the run noted in
    ``runs`` (row, first pixel, pixels, first scratch column). Then ``shade``, the program's fragment loop,
    takes them: early depth test, shading, and the store into the panel (ops.direct_565: a 565 panel, no
    stencil, no blending), or else the kept fragments back in sx, sy, sd, srgba for ops.store_fragments, in
    order. A triangle's pixels are distinct, so none of them can see another's store, and the next triangle is
    tested against a depth buffer holding this one's.

    Early depth: with the depth test on and the stencil test off, a fragment failing the depth test against
    the real depth buffer is not shaded. That is exact with or without discard: nothing between this test and
    its store changes the buffer, and a failing fragment changes nothing else.
    """
    color565 = target[0]
    depth = target[2]
    info = target[4]
    ctl = (np.int64(ops[OP_DEPTH_TEST] != 0 and ops[OP_STENCIL_TEST] == 0), ops[OP_DEPTH_FUNC],
           np.int64(direct_565(info, ops)), np.int64(ops[OP_DEPTH_TEST] != 0 and ops[OP_DEPTH_MASK] != 0),
           np.int64(ops[OP_DITHER] != 0), np.int64(color_mask_565(ops)), info[INFO_HEIGHT],
           np.int64(info[INFO_FLIP_Y] != 0))
    scratch = stash((table, runs, wr, wd, depth, color565, sx, sy, sd, srgba, ctl), SCRATCH)
    size = wd.shape[0]
    nan_colors = 0
    for t in range(X.shape[0]):
        if not live[t]:
            continue
        front, iy0, iy1, edges, g, z0, z1, z2, w0, w1, w2, offset = _tri_prelude(
            X, Y, win, IW, t, clip, front_ccw, lower, offset_on, factor, units)
        v0, v1, v2 = prims[t, 0], prims[t, 1], prims[t, 2]
        g0, g3, g6 = g[0], g[3], g[6]
        n = 0
        count = 0
        if (iy1 - iy0) * edges[3] <= SMALL_BOX:
            # a small triangle: its box scanned (box_pixels), then every pixel's weights in one loop
            n, count = box_pixels(edges, wr, runs)
            for j in range(n):
                k = np.uint64(j)
                fy = wr[6, k]
                fragment_at(wr, wd, k, wr[5, k], g0, g3, g6, g[1] * fy + g[2], g[4] * fy + g[5], g[7] * fy + g[8],
                            z0, z1, z2, w0, w1, w2, offset)
            iy1 = iy0   # no rows left for the loop below
        for iy in range(iy0, iy1):
            lo, hi = _row_run(iy, edges)
            if lo >= hi:
                continue
            if n + (hi - lo) > size:
                nan_colors += flush(shade, uniforms, scratch, v0, v1, v2, g, w0, w1, w2, front, count, target, ops,
                                    sx, sy, sd, sf, srgba)
                n = 0
                count = 0
            r0 = g[1] * iy + g[2]
            r1 = g[4] * iy + g[5]
            r2 = g[7] * iy + g[8]
            fy = float(iy)
            # raster._tri_fragment's arithmetic in a loop without branches (selects only), which the compiler
            # vectorises; the columns are unsigned (no negative-index wrap-around per pixel, which stops that).
            base = np.uint64(n)
            for j in range(hi - lo):
                k = base + np.uint64(j)
                wr[6, k] = fy
                fragment_at(wr, wd, k, float(lo + j), g0, g3, g6, r0, r1, r2, z0, z1, z2, w0, w1, w2, offset)
            runs[count, 0] = iy
            runs[count, 1] = lo
            runs[count, 2] = hi - lo
            runs[count, 3] = n
            count += 1
            n += hi - lo
        if count:
            nan_colors += flush(shade, uniforms, scratch, v0, v1, v2, g, w0, w1, w2, front, count, target, ops, sx, sy,
                                sd, sf, srgba)
    return nan_colors


@njit(cache=True, _nrt=False, inline="always")
def fragment_at(wr, wd, k, fx, g0, g3, g6, r0, r1, r2, z0, z1, z2, w0, w1, w2, offset):
    """raster._tri_fragment's arithmetic for the pixel at window x ``fx`` of a row whose weight planes there are
    g0 fx + r0, g3 fx + r1, g6 fx + r2, without branches (selects only): its perspective-correct weights, z, 1/w
    and x into scratch column k of wr and its 16-bit depth into wd[k]."""
    b0 = g0 * fx + r0
    b1 = g3 * fx + r1
    b2 = g6 * fx + r2
    z = b0 * z0 + b1 * z1 + b2 * z2 + offset
    z = 0.0 if z < 0.0 else (1.0 if z > 1.0 else z)
    p0 = b0 * w0
    p1 = b1 * w1
    p2 = b2 * w2
    sw = p0 + p1 + p2
    ok = (sw > 0.0) & (sw < np.inf)
    rw = 1.0 / (sw if ok else 1.0)
    wr[0, k] = p0 * rw if ok else b0
    wr[1, k] = p1 * rw if ok else b1
    wr[2, k] = p2 * rw if ok else b2
    wr[3, k] = z
    wr[4, k] = sw
    wr[5, k] = fx
    wd[k] = int((z if z >= 0.0 else 0.0) * DEPTH_MAX + 0.5)  # raster._quantize_depth


@njit(cache=True, _nrt=False, inline="always")
def box_pixels(edges, wr, runs):
    """The covered pixels of a triangle (raster._tri_prelude's ``edges``), found by testing every pixel of its
    clipped box against the three edge functions (in a loop without branches: the covered ones are kept by
    advancing the count) rather than by finding each row's run (raster._row_run: the same integer tests, so the
    same pixels). Pixel k's window x, y go to wr[5, k], wr[6, k], in row order; each row's run to ``runs`` as
    row_loop notes them. Returns (pixels, runs)."""
    iy0, iy1, ix0, nx, px, dx0, dy0, dx1, dy1, dx2, dy2, x0, y0, x1, y1, x2, y2, c0, c1, c2, sx0, sx1, sx2, _ = edges
    m = 0
    count = 0
    for iy in range(iy0, iy1):
        py = iy << SUBPIXEL_BITS
        a0 = dx0 * (py - y1) - dy0 * (px - x1) + c0   # E_k + c_k at ix0, as _row_run
        a1 = dx1 * (py - y2) - dy1 * (px - x2) + c1
        a2 = dx2 * (py - y0) - dy2 * (px - x0) + c2
        start = m
        fy = float(iy)
        for j in range(nx):
            q = np.uint64(m)
            wr[5, q] = float(ix0 + j)
            wr[6, q] = fy
            m += (a0 - sx0 * j >= 1) & (a1 - sx1 * j >= 1) & (a2 - sx2 * j >= 1)
        if m > start:
            runs[count, 0] = iy
            runs[count, 1] = np.int64(wr[5, np.uint64(start)])
            runs[count, 2] = m - start
            runs[count, 3] = start
            count += 1
    return m, count


@njit(cache=True, _nrt=False, inline="always")
def flush(shade, uniforms, scratch, v0, v1, v2, g, w0, w1, w2, front, count, target, ops, sx, sy, sd, sf, srgba):
    """The program's fragment loop over the gathered runs of one triangle (row_loop), then ops.store_fragments for
    the fragments it handed back (none when it stored them itself); their NaN colour count."""
    nan_colors, n = shade(uniforms, scratch, v0, v1, v2, g, w0, w1, w2, front, count)
    if n:
        for k in range(n):
            sf[k] = front
        store_fragments(target, ops, sx, sy, sd, sf, srgba, sf, False, 0, n)
    return nan_colors


@njit(cache=True, _nrt=False, inline="always")
def early_fragments(runs, count, pixels, wr, wd, depth, early, func, height, flip):
    """How many of the ``pixels`` gathered pixels of the ``count`` runs (row_loop: pixel k at window (wr[5, k],
    wr[6, k]), weights, z and 1/w in wr[0:5, k], depth wd[k]) pass the early depth test ``func`` against ``depth``
    (all of them when ``early`` is 0). They are counted first in a loop without branches (run by run when the runs
    are long: consecutive addresses, which the compiler vectorises); when some fail, the passing ones are moved to
    the front in their order (fused_template.shade_run then shades columns 0.. of that many, and no failing one)."""
    passes = pixels
    if early:
        passes = 0
        if pixels >= RUN_STORE * count:
            for r in range(count):
                iy, lo, width, start, row = run_at(runs, r, height, flip)
                for j in range(width):
                    passes += depth_passes(func, wd[np.uint64(start + j)], depth[row, np.uint64(lo + j)])
        else:
            for k in range(pixels):
                passes += depth_passes(func, wd[k], depth[pixel_row(wr, k, height, flip),
                                                          np.uint64(np.int64(wr[5, k]))])
    if passes == pixels:
        return pixels
    m = 0
    for k in range(pixels):
        q = np.uint64(m)   # <= k: each column is read before it is overwritten
        d = wd[k]
        m += depth_passes(func, d, depth[pixel_row(wr, k, height, flip), np.uint64(np.int64(wr[5, k]))])
        wd[q] = d
        for c in range(WR_ROWS):
            wr[c, q] = wr[c, k]
    return m


@njit(cache=True, _nrt=False, inline="always")
def pixel_row(wr, k, height, flip):
    """The planes' row index of gathered pixel k (window row wr[6, k]), unsigned: no negative-index wrap-around."""
    iy = np.int64(wr[6, k])
    return np.uint64(height - 1 - iy if flip else iy)


@njit(cache=True, _nrt=False, inline="always")
def store_direct(m, wr, wd, sd, depth, color565, depth_write, mask565, height, flip):
    """The direct stores (ops.direct_565) of fragments 0..m-1 as fused_template.shade_run leaves them: window pixel
    (wr[5, i], wr[6, i]), depth wd[i] (-1: discarded, nothing stored), RGB565 colour sd[i] through the colour mask
    (store_pixel)."""
    keep565 = 0xFFFF & ~mask565
    write = depth_write != 0
    for i in range(m):
        k = np.uint64(i)
        store_pixel(depth, color565, pixel_row(wr, k, height, flip), np.uint64(np.int64(wr[5, k])), wd[k], sd[k],
                    write, keep565, mask565)


@njit(cache=True, _nrt=False, inline="always")
def store_runs(runs, count, wd, sd, depth, color565, depth_write, mask565, height, flip):
    """store_direct for fragments still in row_loop's runs (none failed the early depth test), run by run: along a
    run the planes' addresses are consecutive, and the compiler vectorises the stores of a long one."""
    keep565 = 0xFFFF & ~mask565
    write = depth_write != 0
    for r in range(count):
        iy, lo, width, start, row = run_at(runs, r, height, flip)
        for j in range(width):
            k = np.uint64(start + j)
            store_pixel(depth, color565, row, np.uint64(lo + j), wd[k], sd[k], write, keep565, mask565)


@njit(cache=True, _nrt=False, inline="always")
def hand_back(sx, sy, sd, rgba, n, x, y, d, r, g, b, a):
    """Put a kept fragment at entry n of the arrays ops.store_fragments takes (a store that is not direct_565's:
    blending, stencil, or another target): window x, y, depth d, colour r, g, b, a."""
    sx[n] = x
    sy[n] = y
    sd[n] = d
    rgba[n, 0] = r
    rgba[n, 1] = g
    rgba[n, 2] = b
    rgba[n, 3] = a


@njit(cache=True, _nrt=False, inline="always")
def store_pixel(depth, color565, row, x, d, c, write, keep565, mask565):
    """What ops.store_fragments does with a fragment after the early depth test, by selects: depth d (-1: discarded,
    nothing stored) when ``write``, RGB565 colour c through the colour mask (a discarded pixel gets its old depth and
    colour back: a triangle's pixels are distinct, so none sees another's store)."""
    kept = d >= 0
    old_depth = np.int64(depth[row, x])
    depth[row, x] = d if kept & write else old_depth
    old_color = np.int64(color565[row, x])
    color565[row, x] = ((old_color & keep565) | (np.int64(c) & mask565)) if kept else old_color


@njit(cache=True, _nrt=False, inline="always")
def run_at(runs, r, height, flip):
    """Gathered run r of row_loop's ``runs``: (window row, first pixel, pixels, first scratch column, the planes' row
    index). The row index is unsigned (>= 0): indexing with it has no negative-index wrap-around per pixel."""
    iy = runs[r, 0]
    return iy, runs[r, 1], runs[r, 2], runs[r, 3], np.uint64(height - 1 - iy if flip else iy)
