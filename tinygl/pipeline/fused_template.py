"""Source text of one program's compiled kernels; tinygl.pipeline.fused copies it below a generated header.

Never imported as it is: the header fused.py writes above it binds the program's shader functions
(``vertex_main``, ``fragment_main``) and the unpacking helpers generated from its declarations
(``vs_uniforms``, ``vs_attributes``, ``store_varyings``, ``fs_uniforms``, ``fs_varyings_row``,
``fs_vertex_values``, ``fs_varyings_at``, ``fs_varyings_tri``, ``fs_result``, ``fs_builtins_tri``,
``fs_builtins_row``), plus ``CACHE``, ``UARR`` (the numba type of the kernels' uniforms, fused_calls.uniform_type) and ``SHADE_AND_STORE`` (shade_run). One file per program lets numba cache
its machine code on disk (numba keys its cache by source file).

Triangles are rasterized and stored by tinygl.pipeline.fused_raster, compiled once for every program; a program
compiles only its shaders, the helpers above and the fragment loop that rasterizer calls (shade_run; for a fragment
shader with samplers, fused_quad_template.shade_quads, which fused.py appends below this file).
"""
# ruff: noqa: F821 - the names above come from the generated header
import numpy as np  # noqa: F401 - used by the header's helpers too
from numba import njit

from tinygl.pipeline.fused_calls import stash, unstash
from tinygl.pipeline.fused_raster import (RUN_STORE, SCRATCH, draw_rows_at, early_fragments, hand_back,
                                          pixel_row, store_direct, store_pixel, store_runs)
from tinygl.pipeline.ops import unblended_565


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


# A fragment shader without samplers (fused_quad_template.shade_quads is a textured one's loop). Compiled without
# reference counting (it allocates nothing; its arrays are row_loop's): with it, numba kept about ten atomic
# increments and decrements of the arrays per triangle around the loops.
@njit(cache=CACHE, _nrt=False, no_cfunc_wrapper=True)
def shade_run(uniforms, scratch, v0, v1, v2, g, w0, w1, w2, front, count):
    """The fragment loop over the ``count`` row runs of one triangle (fused_raster.SHADE_RUN, its arrays behind
    ``scratch``: fused_raster.SCRATCH): run r covers window row runs[r, 0], pixels runs[r, 1] + j for j < runs[r, 2],
    whose weights, z, 1/w and 16-bit depths are wr[:, runs[r, 3] + j] and wd[...]. ``ctl`` (fused_raster.row_loop):
    early depth test, depth func, direct, depth write, dither, colour mask 565, height, flip.

    The pixels passing the early depth test are moved to the front first (fused_raster.early_fragments), so no
    failing fragment is shaded. For a direct store (ops.direct_565) one loop without branches then shades them all,
    whatever the triangle's size or rows. In it each fragment keeps only its RGB565 value and its depth (-1 if it
    discards), so that the compiler vectorises it where the shader allows (the Gouraud sphere's: four fragments per
    iteration), and fused_raster.store_runs / store_direct write them into the panel planes after it; or, when the
    header's SHADE_AND_STORE says the shader calls libm (fused.calls_libm: per-fragment Phong's pow), which keeps the
    loop scalar, each fragment is stored in the loop (fused_raster.store_pixel), as that separate pass only cost
    time there (about 10 % of Phong's loop). Otherwise the kept ones go in order into sx, sy, sd, rgba for
    ops.store_fragments. Returns (kept fragments with a NaN colour, fragments handed back)."""
    u = fs_uniforms(unstash(uniforms, UARR))
    table, runs, wr, wd, depth, color565, sx, sy, sd, rgba, ctl = unstash(scratch, SCRATCH)
    early, func, direct, depth_write, dither, mask565, height, flip = ctl
    vertex_values = fs_vertex_values(table, v0, v1, v2)
    pixels = runs[count - 1, 3] + runs[count - 1, 2]
    m = early_fragments(runs, count, pixels, wr, wd, depth, early, func, height, flip)
    nan_colors = 0
    n = 0
    if direct:
        keep565 = 0xFFFF & ~mask565
        write = depth_write != 0
        for i in range(m):
            k = np.uint64(i)
            ix, iy, cr, cg, cb, ca, kill = shade_pixel(u, vertex_values, table, wr, k, v0, v1, v2, g, w0, w1, w2, front)
            kept = not kill
            nan_colors += ((cr != cr) | (cg != cg) | (cb != cb) | (ca != ca)) & kept
            c = unblended_565(cr, cg, cb, ix, iy, dither)
            d = wd[k] if kept else -1
            if SHADE_AND_STORE:   # the module's constant: one of the two is compiled
                store_pixel(depth, color565, pixel_row(wr, k, height, flip), np.uint64(ix), d, c, write, keep565,
                            mask565)
            else:
                sd[k] = c
                wd[k] = d
        if not SHADE_AND_STORE:
            if m == pixels and pixels >= RUN_STORE * count:   # still in runs, and long ones
                store_runs(runs, count, wd, sd, depth, color565, depth_write, mask565, height, flip)
            else:
                store_direct(m, wr, wd, sd, depth, color565, depth_write, mask565, height, flip)
    else:
        for i in range(m):
            k = np.uint64(i)
            ix, iy, cr, cg, cb, ca, kill = shade_pixel(u, vertex_values, table, wr, k, v0, v1, v2, g, w0, w1, w2, front)
            if kill:
                continue
            nan_colors += (cr != cr) | (cg != cg) | (cb != cb) | (ca != ca)
            hand_back(sx, sy, sd, rgba, n, ix, iy, wd[k], cr, cg, cb, ca)
            n += 1
    return nan_colors, n


@njit(cache=CACHE, inline="always")
def shade_pixel(u, vertex_values, table, wr, k, v0, v1, v2, g, w0, w1, w2, front):
    """The fragment shader at the pixel in scratch column k of wr (its weights, z, 1/w and window x, y: row_loop):
    its window x and y, its colour and whether it discards, (x, y, r, g, b, a, kill)."""
    ix = np.int64(wr[5, k])
    iy = np.int64(wr[6, k])
    v = fs_varyings_at(vertex_values, wr[0, k], wr[1, k], wr[2, k])
    b = fs_builtins_tri((ix + 0.5, iy + 0.5, wr[3, k], wr[4, k]), front, table, v0, v1, v2, g, w0, w1, w2, ix, iy)
    return (ix, iy, *fs_result(fragment_main(v, u, b)))
