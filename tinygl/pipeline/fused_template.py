"""Source text of one program's compiled kernels; tinygl.pipeline.fused copies it below a generated header.

Never imported as it is: the header fused.py writes above it binds the program's shader functions
(``vertex_main``, ``fragment_main``) and the unpacking helpers generated from its declarations
(``vs_uniforms``, ``vs_attributes``, ``store_varyings``, ``fs_uniforms``, ``fs_varyings_row``,
``fs_varyings_tri``, ``fs_result``, ``fs_builtins_tri``, ``fs_builtins_row``), plus ``CACHE``. One file per program lets numba cache
its machine code on disk (numba keys its cache by source file).

The triangle loop follows tinygl.pipeline.raster._tri_kernel step for step (same setup, fill rule, row runs,
depth and weight formulas), so its fragments, their order and their interpolated values are the batch
path's bit for bit; it then shades each fragment and stores it (ops.store_fragments, or directly: see draw_triangles).
"""
# ruff: noqa: F821 - the names above come from the generated header
import numpy as np  # noqa: F401 - used by the header's helpers too
from numba import njit

from tinygl.core.targets import INFO_FLIP_Y, INFO_HEIGHT, INFO_WIDTH
from tinygl.pipeline.fixed import DEPTH_MAX
from tinygl.pipeline.ops import (OP_DEPTH_FUNC, OP_DEPTH_MASK, OP_DEPTH_TEST, OP_DITHER, OP_STENCIL_TEST,
                                 color_mask_565, direct_565, store_fragments, unblended_565)
from tinygl.pipeline.raster import _row_run, _tri_prelude, _tri_setup, depth_passes


@njit(cache=CACHE)
def quad_weights(g, w0, w1, w2, x, y):
    """The perspective-correct weights at pixel (x, y) of the triangle with weight planes g and vertex 1/w w0..w2,
    exactly as the rasterizer computes them for a covered pixel (for the quad's helper pixels too)."""
    b0 = g[0] * x + (g[1] * y + g[2])
    b1 = g[3] * x + (g[4] * y + g[5])
    b2 = g[6] * x + (g[7] * y + g[8])
    p0, p1, p2 = b0 * w0, b1 * w1, b2 * w2
    sw = p0 + p1 + p2
    if sw > 0.0 and sw < np.inf:
        r = 1.0 / sw
        return p0 * r, p1 * r, p2 * r
    return b0, b1, b2


@njit(cache=CACHE)
def run_vertices(table, uarr, position, varyings):
    """The vertex shader over rows of table (N, A) (attributes in declaration order): clip positions (N, 4)
    and the packed varyings (N, K) of the program's layout."""
    u = vs_uniforms(uarr)
    for i in range(position.shape[0]):
        p, out = vertex_main(vs_attributes(table, i), u)
        position[i, 0] = p[0]
        position[i, 1] = p[1]
        position[i, 2] = p[2]
        position[i, 3] = p[3]
        store_varyings(varyings, i, out)


@njit(cache=CACHE, _nrt=KERNEL_NRT)
def shade_rows(values, coord, front, point_coord, uarr, colors, discard):
    """The fragment shader over rows of packed varyings (M, K) and built-ins: colours (M, 4) and discard (M,)."""
    u = fs_uniforms(uarr)
    for m in range(values.shape[0]):
        b = fs_builtins_row((coord[m, 0], coord[m, 1], coord[m, 2], coord[m, 3]), front[m],
                            (point_coord[m, 0], point_coord[m, 1]))
        r, g, bl, a, kill = fs_result(fragment_main(fs_varyings_row(values, m), u, b))
        colors[m, 0] = r
        colors[m, 1] = g
        colors[m, 2] = bl
        colors[m, 3] = a
        discard[m] = kill


@njit(cache=CACHE)
def draw_triangles(win, inv_w, table, prims, params, offsets, ops, color565, color8, depth, stencil, info, uarr):
    """One draw's (clipped) triangles, from the vertex table to the stored pixels, in one call: each triangle's
    window coordinates gathered from win (N, 3) and inv_w (N,) by its vertex rows prims (T, 3), raster._tri_setup,
    then triangle_loop. ``params`` (fused.triangle_params): int64 [clip rectangle (4), cull front, cull back, front
    is CCW, lower-edge rule, polygon offset on]; ``offsets`` [factor, units]; the target's planes as
    core.targets.kernel_args gives them. Returns how many kept fragments had a NaN colour."""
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
    w = max(info[INFO_WIDTH], 1)
    return triangle_loop(X, Y, live, tri_win, tri_inv_w, prims, table, clip, front_ccw, params[7] != 0,
                         params[8] != 0, offsets[0], offsets[1], (color565, color8, depth, stencil, info), ops, uarr,
                         np.empty(w, np.int32), np.empty(w, np.int32), np.empty(w, np.uint16), np.empty(w, np.bool_),
                         np.empty((w, 4), np.float64), np.ones(1, np.bool_), np.empty((5, w), np.float64),
                         np.empty(w, np.int64))


# KERNEL_NRT (header): False for a textured fragment shader, whose per-fragment values hold arrays; the loop
# allocates nothing, and store_fragments counts the references it takes itself
@njit(cache=CACHE, _nrt=KERNEL_NRT)
def triangle_loop(X, Y, live, win, IW, prims, table, clip, front_ccw, lower, offset_on, factor, units, target, ops,
                  uarr, sx, sy, sd, sf, srgba, skeep, wq, wd):
    """Rasterize, shade and store the live triangles in order (raster._tri_setup's X, Y, live; win (T, 3, 3),
    IW (T, 3); prims (T, 3) rows of the vertex varying table); returns how many kept fragments had a NaN colour.

    Each row's covered run is computed in two passes over scratch rows one target row long: wq (5, W) and
    wd (W,) get its pixels' weights, z, 1/w and 16-bit depths; then each pixel is tested, shaded and stored.
    Unless stored directly (below), the shaded fragments of a run go to ops.store_fragments together, through
    the span buffers sx, sy, sd, sf, srgba, skeep: the pixels of a run are distinct, so none of them can see
    another's store, and the order of the stores is the fragments' order.

    Early depth: with the depth test on and the stencil test off, a fragment failing the depth test against
    the real depth buffer is not shaded. That is exact with or without discard: nothing between this test and
    its store changes the buffer, and a failing fragment changes nothing else.

    Direct stores (ops.direct_565: a 565 panel, no stencil, no blending): all store_fragments would do after
    the early depth test is the depth write and the colour store, so the loop does them itself, with
    store_fragments' own helpers, and the span buffers stay unused.
    """
    u = fs_uniforms(uarr)
    color565 = target[0]
    depth = target[2]
    info = target[4]
    height = info[INFO_HEIGHT]
    flip = info[INFO_FLIP_Y] != 0
    early = ops[OP_DEPTH_TEST] != 0 and ops[OP_STENCIL_TEST] == 0
    func = ops[OP_DEPTH_FUNC]
    direct = direct_565(info, ops)
    depth_write = ops[OP_DEPTH_TEST] != 0 and ops[OP_DEPTH_MASK] != 0
    dither = ops[OP_DITHER] != 0
    mask565 = color_mask_565(ops)
    keep565 = 0xFFFF & ~mask565
    nan_colors = 0
    for t in range(X.shape[0]):
        if not live[t]:
            continue
        front, iy0, iy1, edges, g, z0, z1, z2, w0, w1, w2, offset = _tri_prelude(
            X, Y, win, IW, t, clip, front_ccw, lower, offset_on, factor, units)
        v0, v1, v2 = prims[t, 0], prims[t, 1], prims[t, 2]
        g0, g3, g6 = g[0], g[3], g[6]
        for iy in range(iy0, iy1):
            lo, hi = _row_run(iy, *edges)
            if lo >= hi:
                continue
            r0 = g[1] * iy + g[2]
            r1 = g[4] * iy + g[5]
            r2 = g[7] * iy + g[8]
            row = height - 1 - iy if flip else iy
            n = 0
            # The run's weights and depths first, with raster._tri_fragment's arithmetic in a loop without
            # branches (selects only), which the compiler vectorises; then each fragment in turn.
            for j in range(hi - lo):
                fx = float(lo + j)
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
                wq[0, j] = p0 * rw if ok else b0
                wq[1, j] = p1 * rw if ok else b1
                wq[2, j] = p2 * rw if ok else b2
                wq[3, j] = z
                wq[4, j] = sw
                wd[j] = int((z if z >= 0.0 else 0.0) * DEPTH_MAX + 0.5)  # raster._quantize_depth
            for j in range(hi - lo):
                ix = lo + j
                d = wd[j]
                if early and not depth_passes(func, d, depth[row, ix]):
                    continue
                q0, q1, q2, z, sw = wq[0, j], wq[1, j], wq[2, j], wq[3, j], wq[4, j]
                v = fs_varyings_tri(table, v0, v1, v2, q0, q1, q2)
                b = fs_builtins_tri((ix + 0.5, iy + 0.5, z, sw), front, table, v0, v1, v2, g, w0, w1, w2, ix, iy)
                r, gr, bl, al, kill = fs_result(fragment_main(v, u, b))
                if kill:
                    continue
                if r != r or gr != gr or bl != bl or al != al:
                    nan_colors += 1
                if direct:
                    if depth_write:
                        depth[row, ix] = d
                    if keep565 == 0:
                        color565[row, ix] = unblended_565(r, gr, bl, ix, iy, dither)
                    elif mask565 != 0:
                        color565[row, ix] = ((np.int64(color565[row, ix]) & keep565)
                                             | (unblended_565(r, gr, bl, ix, iy, dither) & mask565))
                    continue
                sx[n] = ix
                sy[n] = iy
                sd[n] = d
                sf[n] = front
                srgba[n, 0] = r
                srgba[n, 1] = gr
                srgba[n, 2] = bl
                srgba[n, 3] = al
                n += 1
            if n:
                store_fragments(target, ops, sx, sy, sd, sf, srgba, skeep, False, 0, n)
    return nan_colors
