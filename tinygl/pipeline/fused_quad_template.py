"""Source text of the fragment loop of a program whose fragment shader has samplers; tinygl.pipeline.fused copies it
below fused_template.py for such programs.

Never imported as it is: the names it uses come from the generated header (``shader_fragment``, the program's
fragment shader; ``quad_context``, its samplers' quad_lod arrays; the unpacking helpers) and fused_template.py.
``shade_quads`` takes a triangle's row runs as fused_template.shade_run does (fused_raster.SHADE_RUN) and gives the
same fragments, tests and stores, but walks them a 2x2 quad at a time, two rows at once, as llvmpipe does: a quad's
texture lookups take their level of detail from the lookups at its TL, TR and BL pixels (tinygl.pipeline.quad_lod),
so the quad's recording runs come first, then its fragments' final runs, with no per-fragment search for what is
recorded. The rasterizer hands a large triangle's rows over in several calls, which can part a quad's two rows: the
recordings stay in the quad's column of the context, keyed by triangle and quad row, for the call with its other row.
"""
# ruff: noqa: F821 - the names above come from the generated header and fused_template.py
import numpy as np
from numba import njit

from tinygl.pipeline import quad_lod as Q
from tinygl.pipeline.fused_calls import unstash
from tinygl.pipeline.fused_raster import SCRATCH, hand_back
from tinygl.pipeline.ops import unblended_565
from tinygl.pipeline.raster import depth_passes


@njit(cache=CACHE, inline="always")
def run_column(runs, run, x):
    """The scratch column of pixel x of row run ``run`` (-1: no run, or x outside it)."""
    if run < 0:
        return -1
    lo = runs[run, 1]
    if x < lo or x >= lo + runs[run, 2]:
        return -1
    return runs[run, 3] + x - lo


@njit(cache=CACHE, inline="always")
def first_pixel(mask):
    """The lowest set bit's number of a nonzero mask of a quad's pixels (bit p: pixel p, 0 TL, 1 TR, 2 BL, 3 BR)."""
    return 0 if mask & 1 else (1 if mask & 2 else (2 if mask & 4 else 3))


@njit(cache=CACHE, inline="always")
def plane_row(y, height, flip):
    """The panel planes' row of window row y (unsigned: no negative-index wrap-around per pixel)."""
    return np.uint64(height - 1 - y if flip else y)


@njit(cache=CACHE, _nrt=KERNEL_NRT, no_cfunc_wrapper=True)
def shade_quads(uniforms, scratch, v0, v1, v2, g, w0, w1, w2, front, count):
    """fused_template.shade_run (its arguments and result) for a textured fragment shader, quad by quad: a run at
    an even row pairs with the next run when that is the row below; per quad, the early depth test of its covered
    pixels, then (when no earlier call recorded the quad) the recording runs at TL, TR and BL with the quad's first
    kept fragment's gl_FragCoord.z (TL's own final run records when TL is that fragment), then the final runs and
    stores of the kept fragments, TL, TR, BL, BR. A triangle's pixels are distinct, so that order stores what the
    row order does."""
    u, recording = fs_uniforms(unstash(uniforms, UARR))
    ctx = quad_context(u)
    table, runs, wr, wd, depth, color565, sx, sy, sd, rgba, ctl = unstash(scratch, SCRATCH)
    early, func, direct, depth_write, dither, mask565, height, flip = ctl
    keep565 = 0xFFFF & ~mask565
    vertex_values = fs_vertex_values(table, v0, v1, v2)
    serial = Q.begin_triangle(ctx, v0, v1, v2, g, w0, w1, w2)
    nan_colors = 0
    n = 0
    r = 0
    while r < count:
        iy = runs[r, 0]
        qy = iy - (iy & 1)
        top, bottom = (r, -1) if iy == qy else (-1, r)
        if top >= 0 and r + 1 < count and runs[r + 1, 0] == iy + 1:
            bottom = r + 1
        r = max(top, bottom) + 1
        lo, hi = runs[r - 1, 1], runs[r - 1, 1] + runs[r - 1, 2]
        if top >= 0:
            lo, hi = min(lo, runs[top, 1]), max(hi, runs[top, 1] + runs[top, 2])
        for qx in range(lo - (lo & 1), hi, 2):
            covered = (run_column(runs, top, qx), run_column(runs, top, qx + 1), run_column(runs, bottom, qx),
                       run_column(runs, bottom, qx + 1))
            kept = 0   # bit p: pixel p (0 TL, 1 TR, 2 BL, 3 BR) is covered and passes the early depth test
            for p in range(4):
                k, y = covered[p], qy + (p >> 1)
                if k >= 0 and (not early or depth_passes(func, wd[np.uint64(k)], depth[plane_row(y, height, flip),
                                                                                       np.uint64(qx + (p & 1))])):
                    kept |= 1 << p
            if kept == 0:
                continue
            column = qx >> 1
            own = False   # TL's final run records its own coordinates
            if not Q.quad_is_recorded(ctx, column, serial, qy):
                z = wr[3, np.uint64(covered[first_pixel(kept)])]
                own = (kept & 1) != 0
                todo = 6 if own else 7   # the pixels to record: TR and BL, and TL unless its final run records
                while todo:
                    p = first_pixel(todo)
                    todo &= todo - 1
                    x, y = qx + (p & 1), qy + (p >> 1)
                    if covered[p] >= 0:   # row_loop computed its weights
                        k = np.uint64(covered[p])
                        a0, a1, a2, sw = wr[0, k], wr[1, k], wr[2, k], wr[4, k]
                    else:
                        a0, a1, a2, sw = quad_weights(g, w0, w1, w2, x, y)
                    Q.begin_record(ctx, Q.SLOTS * column + p)
                    shader_fragment(fs_varyings_at(vertex_values, a0, a1, a2), recording,
                                    fs_builtins_tri((x + 0.5, y + 0.5, z, sw), front, table, v0, v1, v2, g, w0, w1,
                                                    w2, x, y))
            while kept:   # over the mask's bits, not an unrolled loop of four: the shader compiles once
                p = first_pixel(kept)
                kept &= kept - 1
                k = np.uint64(covered[p])
                ix, y = qx + (p & 1), qy + (p >> 1)
                row, x = plane_row(y, height, flip), np.uint64(ix)
                d = wd[k]
                v = fs_varyings_at(vertex_values, wr[0, k], wr[1, k], wr[2, k])
                b = fs_builtins_tri((ix + 0.5, y + 0.5, wr[3, k], wr[4, k]), front, table, v0, v1, v2, g, w0, w1, w2,
                                    ix, y)
                Q.begin_final(ctx, column, p, own and p == 0)
                cr, cg, cb, ca, kill = fs_result(shader_fragment(v, u, b))
                if kill:
                    continue
                nan_colors += (cr != cr) | (cg != cg) | (cb != cb) | (ca != ca)
                # ops.direct_565's store with branches: this loop is scalar (fused_raster.store_pixel is the same
                # store by selects, for the untextured loop's vectorised shading)
                if direct:
                    if depth_write:
                        depth[row, x] = d
                    if keep565 == 0:
                        color565[row, x] = unblended_565(cr, cg, cb, ix, y, dither)
                    elif mask565 != 0:
                        color565[row, x] = ((np.int64(color565[row, x]) & keep565)
                                            | (unblended_565(cr, cg, cb, ix, y, dither) & mask565))
                    continue
                hand_back(sx, sy, sd, rgba, n, ix, y, d, cr, cg, cb, ca)
                n += 1
    return nan_colors, n
