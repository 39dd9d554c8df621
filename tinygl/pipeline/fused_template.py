"""Source text of one program's compiled kernels; tinygl.pipeline.fused copies it below a generated header.

Never imported as it is: the header fused.py writes above it binds the program's shader functions
(``vertex_main``, ``fragment_main``) and the unpacking helpers generated from its declarations
(``vs_uniforms``, ``vs_attributes``, ``store_varyings``, ``fs_uniforms``, ``fs_varyings_row``,
``fs_varyings_tri``, ``fs_result``, ``fs_builtins_tri``, ``fs_builtins_row``), plus ``CACHE`` and ``UARR`` (the
numba type of the kernels' uniforms, fused_calls.uniform_type). One file per program lets numba cache
its machine code on disk (numba keys its cache by source file).

Triangles are rasterized and stored by tinygl.pipeline.fused_raster, compiled once for every program; a program
compiles only its shaders, the helpers above and the row shader that rasterizer calls (shade_run).
"""
# ruff: noqa: F821 - the names above come from the generated header
import numpy as np  # noqa: F401 - used by the header's helpers too
from numba import njit

from tinygl.pipeline.fused_calls import stash, unstash
from tinygl.pipeline.fused_raster import draw_rows_at


@njit(cache=CACHE, no_cfunc_wrapper=True)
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
    once for every program, called at its address ``raster`` with this program's row shader (shade_run, at address
    ``shader``) and a pointer to the uniforms. Returns how many kept fragments had a NaN colour."""
    return draw_rows_at(raster)(shader, stash(uarr, UARR), win, inv_w, table, prims, params, offsets, ops, color565,
                                color8, depth, stencil, info)


# KERNEL_NRT (header): False for a textured fragment shader, whose per-fragment values hold arrays
@njit(cache=CACHE, _nrt=KERNEL_NRT, no_cfunc_wrapper=True)
def shade_run(uniforms, table, v0, v1, v2, g, w0, w1, w2, front, n, xs, ys, wq, rgba, keep):
    """The fragment shader over n fragments of one triangle (fused_raster.SHADE_RUN): window x, y xs[k], ys[k],
    weights, z and 1/w wq[:, k], interpolated from the rows v0, v1, v2 of the varying table; colours into rgba
    (n, 4), keep[k] False where discarded. Returns how many kept fragments had a NaN colour."""
    u = fs_uniforms(unstash(uniforms, UARR))
    nan_colors = 0
    for k in range(n):
        ix, iy = np.int64(xs[k]), np.int64(ys[k])
        q0, q1, q2, z, sw = wq[0, k], wq[1, k], wq[2, k], wq[3, k], wq[4, k]
        v = fs_varyings_tri(table, v0, v1, v2, q0, q1, q2)
        b = fs_builtins_tri((ix + 0.5, iy + 0.5, z, sw), front, table, v0, v1, v2, g, w0, w1, w2, ix, iy)
        r, gr, bl, al, kill = fs_result(fragment_main(v, u, b))
        keep[k] = not kill
        if kill:
            continue
        if r != r or gr != gr or bl != bl or al != al:
            nan_colors += 1
        rgba[k, 0] = r
        rgba[k, 1] = gr
        rgba[k, 2] = bl
        rgba[k, 3] = al
    return nan_colors
