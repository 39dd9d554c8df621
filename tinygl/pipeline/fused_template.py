"""Source text of one program's compiled kernels; tinygl.pipeline.fused copies it below a generated header.

Never imported as it is: the header fused.py writes above it binds the program's shader functions
(``vertex_main``, ``fragment_main``) and the unpacking helpers generated from its declarations
(``vs_uniforms``, ``vs_attributes``, ``store_varyings``, ``fs_uniforms``, ``fs_varyings_row``,
``fs_vertex_values``, ``fs_varyings_at``, ``fs_varyings_tri``, ``fs_result``, ``fs_builtins_tri``,
``fs_builtins_row``), plus ``CACHE`` and ``UARR`` (the numba type of the kernels' uniforms, fused_calls.uniform_type). One file per program lets numba cache
its machine code on disk (numba keys its cache by source file).

Triangles are rasterized and stored by tinygl.pipeline.fused_raster, compiled once for every program; a program
compiles only its shaders, the helpers above and the fragment loop that rasterizer calls (shade_run; for a fragment
shader with samplers, fused_quad_template.shade_quads, which fused.py appends below this file).
"""
# ruff: noqa: F821 - the names above come from the generated header
import numpy as np  # noqa: F401 - used by the header's helpers too
from numba import njit

from tinygl.pipeline.fused_calls import stash, unstash
from tinygl.pipeline.fused_raster import SCRATCH, draw_rows_at, passing_pixels, run_at
from tinygl.pipeline.ops import unblended_565
from tinygl.pipeline.raster import depth_passes

# The fewest pixels of a triangle shade_span takes (fewer: shade_run's other loop, as fast there and without the
# test of every pixel first).
SPAN_PIXELS = 32


@njit(cache=CACHE, no_cfunc_wrapper=True)
def quad_weights(g, w0, w1, w2, x, y):
    """The perspective-correct weights and 1/w sum at pixel (x, y) of the triangle with weight planes g and vertex
    1/w w0..w2, exactly as the rasterizer computes them for a covered pixel (for the quad's helper pixels too)."""
    b0 = g[0] * x + (g[1] * y + g[2])
    b1 = g[3] * x + (g[4] * y + g[5])
    b2 = g[6] * x + (g[7] * y + g[8])
    p0, p1, p2 = b0 * w0, b1 * w1, b2 * w2
    sw = p0 + p1 + p2
    if sw > 0.0 and sw < np.inf:
        r = 1.0 / sw
        return p0 * r, p1 * r, p2 * r, sw
    return b0, b1, b2, sw


@njit(cache=CACHE, no_cfunc_wrapper=True)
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


@njit(cache=CACHE, _nrt=KERNEL_NRT, no_cfunc_wrapper=True)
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


# nogil: band_threads draws several bands of one draw at once, each a call of this on a thread of its own
@njit(cache=CACHE, no_cfunc_wrapper=True, nogil=True)
def draw_triangles(raster, shader, win, inv_w, table, prims, params, offsets, ops, color565, color8, depth, stencil,
                   info, uarr):
    """One draw's (clipped) triangles, from the vertex table to the stored pixels: fused_raster.draw_rows, compiled
    once for every program, called at its address ``raster`` with this program's fragment loop (shade_run, at address
    ``shader``) and a pointer to the uniforms. Returns how many kept fragments had a NaN colour."""
    return draw_rows_at(raster)(shader, stash(uarr, UARR), win, inv_w, table, prims, params, offsets, ops, color565,
                                color8, depth, stencil, info)


# a fragment shader without samplers (fused_quad_template.shade_quads is a textured one's loop)
@njit(cache=CACHE, no_cfunc_wrapper=True)
def shade_run(uniforms, scratch, v0, v1, v2, g, w0, w1, w2, front, count):
    """The fragment loop over the ``count`` row runs of one triangle (fused_raster.SHADE_RUN, its arrays behind
    ``scratch``: fused_raster.SCRATCH): run r covers
    window row runs[r, 0], pixels runs[r, 1] + j for j < runs[r, 2], whose weights, z, 1/w and 16-bit depths are
    wr[:, runs[r, 3] + j] and wd[...]. Each pixel gets the early depth test against ``depth``, then its varyings
    (rows v0, v1, v2 of the varying table) and the fragment shader; a kept fragment is stored into the panel planes
    at once when ``ctl`` says direct, else appended to sx, sy, sd, rgba for ops.store_fragments. ``ctl``
    (fused_raster.row_loop): early depth test, depth func, direct, depth write, dither, colour mask 565, height, flip.
    A direct store of at least SPAN_PIXELS pixels that all pass the depth test goes through shade_span instead (a
    fragment shader without samplers). Returns (kept fragments with a NaN colour, fragments appended)."""
    u = fs_uniforms(unstash(uniforms, UARR))
    table, runs, wr, wd, depth, color565, sx, sy, sd, rgba, ctl = unstash(scratch, SCRATCH)
    early, func, direct, depth_write, dither, mask565, height, flip = ctl
    vertex_values = fs_vertex_values(table, v0, v1, v2)
    keep565 = 0xFFFF & ~mask565
    nan_colors = 0
    n = 0
    span = False
    # the span loop: a direct store, every pixel passing the depth test (a textured fragment shader takes
    # fused_quad_template.shade_quads instead of this loop)
    pixels = runs[count - 1, 3] + runs[count - 1, 2]
    if direct and pixels >= SPAN_PIXELS and (not early or passing_pixels(runs, count, wd, depth, func, height,
                                                                          flip) == pixels):
        span = True
        nan_colors = shade_span(u, vertex_values, table, runs, wr, wd, depth, color565, v0, v1, v2, g, w0, w1, w2,
                                front, count, ctl)
    # one return, the scalar loop below (with two, numba kept the reference counts of the arrays above)
    if not span:
        for r in range(count):
            # the planes' and scratch's indices unsigned (all are >= 0): no negative-index wrap-around per pixel
            iy, lo, width, start, row = run_at(runs, r, height, flip)
            for j in range(width):
                k = np.uint64(start + j)
                x = np.uint64(lo + j)
                d = wd[k]
                if early and not depth_passes(func, d, depth[row, x]):
                    continue
                ix = lo + j
                cr, cg, cb, ca, kill = shade_pixel(u, vertex_values, table, wr, k, ix, iy, v0, v1, v2, g, w0, w1, w2,
                                                   front)
                if kill:
                    continue
                nan_colors += (cr != cr) | (cg != cg) | (cb != cb) | (ca != ca)   # no branch (it waits on the shader)
                if direct:   # what ops.store_fragments does after the early depth test (ops.direct_565)
                    if depth_write:
                        depth[row, x] = d
                    if keep565 == 0:
                        color565[row, x] = unblended_565(cr, cg, cb, ix, iy, dither)
                    elif mask565 != 0:
                        color565[row, x] = ((np.int64(color565[row, x]) & keep565)
                                            | (unblended_565(cr, cg, cb, ix, iy, dither) & mask565))
                    continue
                sx[n] = ix
                sy[n] = iy
                sd[n] = d
                rgba[n, 0] = cr
                rgba[n, 1] = cg
                rgba[n, 2] = cb
                rgba[n, 3] = ca
                n += 1
    return nan_colors, n


@njit(cache=CACHE, inline="always")
def shade_pixel(u, vertex_values, table, wr, k, ix, iy, v0, v1, v2, g, w0, w1, w2, front):
    """The fragment shader at window pixel (ix, iy), scratch column k of wr (its weights, z and 1/w): its colour and
    whether it discards, (r, g, b, a, kill)."""
    v = fs_varyings_at(vertex_values, wr[0, k], wr[1, k], wr[2, k])
    b = fs_builtins_tri((ix + 0.5, iy + 0.5, wr[3, k], wr[4, k]), front, table, v0, v1, v2, g, w0, w1, w2, ix, iy)
    return fs_result(fragment_main(v, u, b))


@njit(cache=CACHE, inline="always")
def shade_span(u, vertex_values, table, runs, wr, wd, depth, color565, v0, v1, v2, g, w0, w1, w2, front, count, ctl):
    """shade_run's loop when its store is direct and every pixel passes the early depth test (passing_pixels counted them):
    the fragment shader over each run in a loop without branches, which the compiler vectorises, and stores by
    select (a discarded pixel gets its old depth and colour back: a triangle's pixels are distinct, so no pixel
    sees another's store). The same operations per pixel as shade_run's other loop. Returns the NaN colour count."""
    _, _, _, depth_write, dither, mask565, height, flip = ctl
    keep565 = 0xFFFF & ~mask565
    write = depth_write != 0
    nan_colors = 0
    for r in range(count):
        iy, lo, width, start, row = run_at(runs, r, height, flip)
        for j in range(width):
            k = np.uint64(start + j)
            x = np.uint64(lo + j)
            ix = lo + j
            cr, cg, cb, ca, kill = shade_pixel(u, vertex_values, table, wr, k, ix, iy, v0, v1, v2, g, w0, w1, w2, front)
            kept = not kill
            nan_colors += ((cr != cr) | (cg != cg) | (cb != cb) | (ca != ca)) & kept
            old_depth = np.int64(depth[row, x])
            depth[row, x] = wd[k] if kept & write else old_depth
            old_color = np.int64(color565[row, x])
            color565[row, x] = (((old_color & keep565) | (unblended_565(cr, cg, cb, ix, iy, dither) & mask565))
                                if kept else old_color)
    return nan_colors
