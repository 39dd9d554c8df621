"""The triangle kernel's per-row spans against the per-pixel edge tests they replaced: identical fragments.

raster._tri_kernel first finds each row's covered run [x_start, x_end) from the three integer edge functions
(where each one crosses the row: raster._edge_span, also checked alone below against testing every pixel),
then visits only its pixels. The reference below is
the previous kernel, which shaded each pixel as its E_k + c_k > 0 test passed and left the row at the first
failure after the run (kept here only as the independent reference); every output array must match it bit
for bit on random triangles: degenerate, slivers, huge ones reaching the guard band, vertices on pixel centres (fill-rule
ties), with culling, scissor, polygon offset and each early-depth mode.
"""
from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from numba import njit

from tinygl.core import enums as E
from tinygl.pipeline import raster
from tinygl.pipeline.fixed import DEPTH_RESOLUTION, FIXED_ONE, GUARD_BAND_PX, INCLUDE_LOWER_HORIZONTAL_EDGES, SUBPIXEL_BITS
from tinygl.core.state import RenderState

W, H = 37, 29


@njit(cache=True)
def _per_pixel_kernel(X, Y, live, win, IW, clip, front_ccw, lower, offset_on, factor, units, early, func, write, dbuf,
                t0, n, ox, oy, od, op, ob, oz, ow, off, oh):
    """raster._tri_kernel before the span computation: every pixel of a row tested until the covered run ends."""
    T = X.shape[0]
    cap = ox.shape[0]
    height = dbuf.shape[0]
    for t in range(t0, T):
        if not live[t]:
            continue
        x0, x1, x2 = X[t, 0], X[t, 1], X[t, 2]
        y0, y1, y2 = Y[t, 0], Y[t, 1], Y[t, 2]
        area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
        front = (area > 0) == front_ccw
        ix0, ix1, iy0, iy1 = raster._bbox(min(x0, x1, x2), max(x0, x1, x2), min(y0, y1, y2), max(y0, y1, y2), clip)
        s = 1 if area > 0 else -1
        # Edge k is opposite vertex k, oriented so the interior is on its left: E_k(v_k) = |area|.
        dx0, dy0 = (x2 - x1) * s, (y2 - y1) * s
        dx1, dy1 = (x0 - x2) * s, (y0 - y2) * s
        dx2, dy2 = (x1 - x0) * s, (y1 - y0) * s
        # Coverage test E_k + c_k > 0, with c_k = 1 on edges whose centres belong to the triangle.
        c0 = raster._covers_on_edge(dx0, dy0, lower)
        c1 = raster._covers_on_edge(dx1, dy1, lower)
        c2 = raster._covers_on_edge(dx2, dy2, lower)
        px = ix0 << SUBPIXEL_BITS
        g = raster._weight_planes(win, t, x0, x1, x2, y0, y1, y2)
        z0, z1, z2 = win[t, 0, 2], win[t, 1, 2], win[t, 2, 2]
        w0, w1, w2 = IW[t, 0], IW[t, 1], IW[t, 2]
        offset = 0.0
        if offset_on:
            dzdx = g[0] * z0 + g[3] * z1 + g[6] * z2
            dzdy = g[1] * z0 + g[4] * z1 + g[7] * z2
            offset = factor * max(abs(dzdx), abs(dzdy)) + units * DEPTH_RESOLUTION
        sx0, sx1, sx2 = dy0 * FIXED_ONE, dy1 * FIXED_ONE, dy2 * FIXED_ONE
        n_start = n
        for iy in range(iy0, iy1):
            py = iy << SUBPIXEL_BITS
            e0 = dx0 * (py - y1) - dy0 * (px - x1) + c0
            e1 = dx1 * (py - y2) - dy1 * (px - x2) + c1
            e2 = dx2 * (py - y0) - dy2 * (px - x0) + c2
            r0 = g[1] * iy + g[2]
            r1 = g[4] * iy + g[5]
            r2 = g[7] * iy + g[8]
            row = height - 1 - iy
            inside = False
            for ix in range(ix0, ix1):
                if ((e0 - 1) | (e1 - 1) | (e2 - 1)) >= 0:  # all three > 0, one branch
                    inside = True
                    b0 = g[0] * ix + r0
                    b1 = g[3] * ix + r1
                    b2 = g[6] * ix + r2
                    z = b0 * z0 + b1 * z1 + b2 * z2 + offset
                    if z < 0.0:
                        z = 0.0
                    elif z > 1.0:
                        z = 1.0
                    d = raster._quantize_depth(z)
                    if early == 0 or raster.depth_passes(func, d, dbuf[row, ix]):
                        if n >= cap:
                            return t, n_start
                        if write:
                            dbuf[row, ix] = d
                        p0 = b0 * w0
                        p1 = b1 * w1
                        p2 = b2 * w2
                        sw = p0 + p1 + p2
                        if sw > 0.0 and sw < np.inf:
                            r = 1.0 / sw
                            ob[n, 0] = p0 * r
                            ob[n, 1] = p1 * r
                            ob[n, 2] = p2 * r
                        else:
                            ob[n, 0] = b0
                            ob[n, 1] = b1
                            ob[n, 2] = b2
                        ox[n] = ix
                        oy[n] = iy
                        od[n] = d
                        op[n] = t
                        oz[n] = z
                        ow[n] = sw
                        off[n] = front
                        n += 1
                elif inside:
                    break
                e0 -= sx0
                e1 -= sx1
                e2 -= sx2
    return T, n


def reference(win, inv_w, state, width, height, early_depth):
    """rasterize_triangles with the per-pixel kernel, in buffers of its own."""
    win, inv_w = raster._checked(win, inv_w, 3)
    clip = raster._clip_rect(state, width, height)
    cull = bool(state.cull_face)
    cull_front = cull and state.cull_face_mode in (E.FRONT, E.FRONT_AND_BACK)
    cull_back = cull and state.cull_face_mode in (E.BACK, E.FRONT_AND_BACK)
    front_ccw = state.front_face == E.CCW
    X, Y, live, total = raster._tri_setup(win, inv_w, clip, cull_front, cull_back, front_ccw)
    early, func, write, dbuf, cap = raster._early_depth(state, early_depth, width, height, total)
    out = raster._Out(cap, False)
    n = raster._run(_per_pixel_kernel, win.shape[0], out, X, Y, live, win, inv_w, clip, front_ccw,
                    INCLUDE_LOWER_HORIZONTAL_EDGES, bool(state.polygon_offset_fill),
                    float(state.polygon_offset_factor), float(state.polygon_offset_units), early, func, write, dbuf)
    return out.fragments(n, False)


def _coord(kind: str, lo: float, hi: float):
    """Window coordinates: on the 1/256 grid, on pixel centres (fill-rule ties), or arbitrary floats."""
    if kind == "grid":
        return st.integers(int(lo * FIXED_ONE), int(hi * FIXED_ONE)).map(lambda v: v / FIXED_ONE)
    if kind == "centre":
        return st.integers(int(lo), int(hi) - 1).map(lambda v: v + 0.5)
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def triangles(draw):
    """A (T, 3, 3) batch mixing ordinary, degenerate, sliver and huge triangles."""
    out = []
    for _ in range(draw(st.integers(1, 6))):
        shape = draw(st.sampled_from(["small", "small", "huge", "guard", "degenerate", "sliver"]))
        kind = draw(st.sampled_from(["grid", "centre", "float"]))
        if shape == "small":
            c = _coord(kind, -4.0, max(W, H) + 4.0)
            v = [(draw(c), draw(c)) for _ in range(3)]
        elif shape == "huge":
            c = _coord(kind, -GUARD_BAND_PX, GUARD_BAND_PX)
            v = [(draw(c), draw(c)) for _ in range(3)]
        elif shape == "guard":  # vertices exactly on the guard band's corners and edges
            g = st.sampled_from([-GUARD_BAND_PX, GUARD_BAND_PX, -GUARD_BAND_PX + 0.5, 0.0, W / 2])
            v = [(draw(g), draw(g)) for _ in range(3)]
        elif shape == "degenerate":  # collinear: a repeated vertex or a point on the line through two
            c = _coord("grid", -4.0, W + 4.0)
            p, q = (draw(c), draw(c)), (draw(c), draw(c))
            k = draw(st.integers(-2, 3))
            v = [p, q, (p[0] + k * (q[0] - p[0]), p[1] + k * (q[1] - p[1]))]
        else:  # sliver: a long edge and a third vertex a few subpixels off it
            c = _coord(kind, -40.0, W + 40.0)
            p, q = (draw(c), draw(c)), (draw(c), draw(c))
            d = st.integers(-3, 3).map(lambda v: v / FIXED_ONE)
            f = draw(st.floats(0.0, 1.0))
            v = [p, q, (p[0] + f * (q[0] - p[0]) + draw(d), p[1] + f * (q[1] - p[1]) + draw(d))]
        out.append([(x, y, draw(st.floats(-0.2, 1.2))) for x, y in v])
    return np.array(out, np.float64)


@st.composite
def states(draw):
    return RenderState(
        viewport=draw(st.sampled_from([(0, 0, W, H), (3, 2, 20, 30), (-5, -5, 100, 100)])),
        scissor_test=draw(st.booleans()), scissor_box=(draw(st.integers(-2, W)), draw(st.integers(-2, H)),
                                                       draw(st.integers(0, W)), draw(st.integers(0, H))),
        depth_test=draw(st.booleans()), depth_func=draw(st.sampled_from(sorted(raster.DEPTH_FUNC_CODES))),
        depth_mask=draw(st.booleans()), cull_face=draw(st.booleans()),
        cull_face_mode=draw(st.sampled_from([E.BACK, E.FRONT, E.FRONT_AND_BACK])),
        front_face=draw(st.sampled_from([E.CCW, E.CW])), polygon_offset_fill=draw(st.booleans()),
        polygon_offset_factor=draw(st.floats(-4, 4)), polygon_offset_units=draw(st.floats(-4, 4)),
        fragment_never_discards=draw(st.booleans()))


@settings(max_examples=300, deadline=None)
@given(triangles(), st.data(), states(), st.integers(0, 2**32 - 1))
def test_spans_give_the_per_pixel_kernels_fragments_bit_for_bit(win, data, state, seed):
    rng = np.random.default_rng(seed)
    inv_w = rng.uniform(0.05, 4.0, win.shape[:2])
    depth = rng.integers(0, 65536, (H, W)).astype(np.uint16) if data.draw(st.booleans()) else None
    new = raster.rasterize_triangles(win, inv_w, state, W, H, early_depth=depth)
    got = {name: np.array(getattr(new, name)) for name in ("x", "y", "depth", "prim", "bary", "frag_z", "frag_w",
                                                           "front_facing")}
    ref = reference(win, inv_w, state, W, H, depth)
    for name, arr in got.items():
        exp = getattr(ref, name)
        assert arr.dtype == exp.dtype and arr.shape == exp.shape, name
        assert arr.tobytes() == exp.tobytes(), name


def test_reference_can_tell_a_difference():
    # The comparison is not vacuous: a triangle with covered pixels, and a shifted one differing from it.
    win = np.array([[[1.3, 2.0, 0.5], [30.7, 5.1, 0.5], [12.0, 27.9, 0.5]]])
    ref = reference(win, np.ones((1, 3)), RenderState(viewport=(0, 0, W, H)), W, H, None)
    assert 250 < len(ref) < 400
    moved = raster.rasterize_triangles(win + [0.5, 0.0, 0.0], np.ones((1, 3)), RenderState(viewport=(0, 0, W, H)),
                                       W, H)
    assert moved.x.tobytes() != ref.x.tobytes()


@settings(max_examples=500, deadline=None)
@given(st.integers(-2**47, 2**47), st.integers(-2**24, 2**24), st.integers(0, 300), st.integers(0, 300))
def test_edge_span_is_where_the_edge_function_passes(a, s, j0, width):
    # Every j of [j0, j0 + width) with a - s j >= 1, by testing each: the span is exactly those (an interval).
    j1 = j0 + width
    inv = 1.0 / s if s != 0 else 0.0
    lo, hi = raster._edge_span(a, s, inv, j0, j1)
    passing = [j for j in range(j0, j1) if a - s * j >= 1]
    assert (list(range(lo, hi)) if lo < hi else []) == passing
    if passing:
        assert (lo, hi) == (passing[0], passing[-1] + 1)


def test_edge_span_at_the_crossing():
    # Crossings exactly on a pixel, and just either side of one (the float estimate's near ties).
    for s in (256, -256, 3 * 256 + 1, -(2**20 + 7)):
        for a in (1 + 5 * s, 5 * s, 2 + 5 * s, 1 - 5 * s, -5 * s):
            lo, hi = raster._edge_span(a, s, 1.0 / s, -50, 50)
            assert [j for j in range(lo, hi)] == [j for j in range(-50, 50) if a - s * j >= 1], (a, s)
