"""Triangle coverage: hand-computed pixel sets, the fill rule (exactly once over a closed mesh), culling, clamping.

Expected pixel sets are derived by hand from the rule in tinygl.pipeline.fixed: a pixel (i, j) is covered when
its centre (i + 1/2, j + 1/2) is strictly inside the triangle, or lies on a left edge or on a lower horizontal
edge (llvmpipe's convention, checked against Mesa 22.3 llvmpipe). Vertices are snapped to 1/256 pixel.
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tinygl.core import enums as E
from tinygl.pipeline.fixed import GUARD_BAND_PX
from tinygl.pipeline import raster
from tinygl.pipeline.raster import rasterize_triangles
from tinygl.core.state import RenderState

W = H = 16


def state(**kw) -> RenderState:
    kw.setdefault("viewport", (0, 0, W, H))
    return RenderState(**kw)


def tris(*triangles, z=0.5) -> np.ndarray:
    """(T, 3, 3) window coordinates from triangles of (x, y) pairs, all at depth z."""
    return np.array([[[x, y, z] for x, y in t] for t in triangles], np.float64)


def covered(win, st=None, width=W, height=H, inv_w=None) -> set:
    win = np.asarray(win, np.float64)
    iw = np.ones(win.shape[:2]) if inv_w is None else inv_w
    f = rasterize_triangles(win, iw, st or state(), width, height)
    return set(zip(f.x.tolist(), f.y.tolist()))


def test_right_triangle_covers_centres_strictly_inside_only():
    # (0,0),(4,0),(0,4): centres (i+.5, j+.5) are inside iff i + j < 3; those with i + j == 3 lie on the
    # hypotenuse, a right edge, so they are not covered. No centre lies on the bottom or left edge.
    expected = {(i, j) for i in range(4) for j in range(4) if i + j < 3}
    assert covered(tris([(0, 0), (4, 0), (0, 4)])) == expected
    assert covered(tris([(0, 0), (0, 4), (4, 0)])) == expected  # winding does not matter without culling


def test_centres_on_left_and_lower_edges_are_covered_upper_and_right_are_not():
    # Vertices on pixel centres: (2.5,2.5),(10.5,2.5),(2.5,10.5). Row 2 lies on the lower edge (covered),
    # column 2 on the left edge (covered), centres with x + y == 12 on the hypotenuse (right edge, not).
    expected = {(i, j) for i in range(2, 11) for j in range(2, 11) if i + j < 12}
    assert covered(tris([(2.5, 2.5), (10.5, 2.5), (2.5, 10.5)])) == expected
    # Point reflection: the vertical edge is now a right edge (column 10 not covered), the horizontal edge the
    # upper edge (row 10 not covered), and the hypotenuse a left edge (centres with x + y == 12 covered).
    mirrored = {(i, j) for i in range(2, 11) for j in range(2, 11) if i + j >= 12 and i < 10 and j < 10}
    assert covered(tris([(10.5, 10.5), (2.5, 10.5), (10.5, 2.5)])) == mirrored


def test_two_triangles_of_a_square_share_their_diagonal_exactly_once():
    a = tris([(2.5, 2.5), (10.5, 2.5), (10.5, 10.5)], [(2.5, 2.5), (10.5, 10.5), (2.5, 10.5)])
    f = rasterize_triangles(a, np.ones((2, 3)), state(), W, H)
    pix = list(zip(f.x.tolist(), f.y.tolist()))
    assert len(pix) == len(set(pix)) == 64  # columns 2..9 x rows 2..9
    assert set(pix) == {(i, j) for i in range(2, 10) for j in range(2, 10)}


def test_vertex_snapping_rounds_to_nearest_256th_ties_to_even():
    # x = 2.5 + 1/512 is (x - 1/2) * 256 = 512.5 -> 512 (even): the left edge passes through column 2's centres.
    e = 1 / 512
    assert {i for i, _ in covered(tris([(2.5 + e, 2.5), (10.5, 2.5), (2.5 + e, 10.5)]))} >= {2}
    # x = 3.5 + 1/512 -> 768.5 -> 768 (even): column 3 covered; 3.5 + 3/512 -> 769.5 -> 770: column 3 not.
    assert min(i for i, _ in covered(tris([(3.5 + e, 2.5), (10.5, 2.5), (3.5 + e, 10.5)]))) == 3
    assert min(i for i, _ in covered(tris([(3.5 + 3 * e, 2.5), (10.5, 2.5), (3.5 + 3 * e, 10.5)]))) == 4


def test_sub_snap_triangles_and_degenerate_triangles_draw_nothing():
    cases = tris(
        [(1, 1), (5, 5), (9, 9)],  # collinear
        [(3, 3), (3, 3), (8, 1)],  # repeated vertex
        [(4.5, 4.5), (4.5 + 1e-4, 4.5), (4.5, 4.5 + 1e-4)],  # collapses to one grid point when snapped
    )
    f = rasterize_triangles(cases, np.ones((3, 3)), state(), W, H)
    assert len(f) == 0


def _jittered_mesh(n: int, seed: int, grid: int) -> np.ndarray:
    """A closed n x n mesh over [0, W] x [0, H]: interior vertices jittered (snapped to 1/grid), random diagonals
    and random winding per triangle."""
    rng = np.random.default_rng(seed)
    step = W / n
    gx, gy = np.meshgrid(np.arange(n + 1) * step, np.arange(n + 1) * step, indexing="ij")
    jitter = rng.uniform(-0.25 * step, 0.25 * step, size=(2, n + 1, n + 1))  # small enough never to fold
    jitter[:, [0, -1], :] = 0.0
    jitter[:, :, [0, -1]] = 0.0
    gx = np.round((gx + jitter[0]) * grid) / grid
    gy = np.round((gy + jitter[1]) * grid) / grid
    out = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = (gx[i, j], gy[i, j]), (gx[i + 1, j], gy[i + 1, j]), (gx[i + 1, j + 1], gy[i + 1, j + 1]), \
                (gx[i, j + 1], gy[i, j + 1])
            pair = [(a, b, c), (a, c, d)] if rng.random() < 0.5 else [(a, b, d), (b, c, d)]
            for t in pair:
                out.append(t if rng.random() < 0.5 else t[::-1])
    return tris(*out)


@given(n=st.integers(2, 6), seed=st.integers(0, 2**31), grid=st.sampled_from([2, 4, 256, 4096]))
def test_closed_mesh_covers_every_pixel_exactly_once(n, seed, grid):
    # grid 2 puts many vertices and edges exactly through pixel centres, where the fill rule decides.
    mesh = _jittered_mesh(n, seed, grid)
    f = rasterize_triangles(mesh, np.ones(mesh.shape[:2]), state(), W, H)
    counts = np.zeros((H, W), np.int64)
    np.add.at(counts, (f.y, f.x), 1)
    assert (counts == 1).all(), np.argwhere(counts != 1)[:5]


def test_fan_around_a_pixel_centre_covers_each_pixel_once():
    # 12 triangles sharing the vertex (8.5, 8.5), a pixel centre, with rim vertices on a circle.
    ang = np.arange(13) * 2 * np.pi / 12
    rim = np.round(np.stack([8.5 + 6 * np.cos(ang), 8.5 + 6 * np.sin(ang)], 1) * 256) / 256
    fan = tris(*[[(8.5, 8.5), tuple(rim[k]), tuple(rim[k + 1])] for k in range(12)])
    f = rasterize_triangles(fan, np.ones((12, 3)), state(), W, H)
    pix = list(zip(f.x.tolist(), f.y.tolist()))
    assert len(pix) == len(set(pix))
    assert (8, 8) in set(pix)


CCW_TRI = [(1, 1), (9, 1), (1, 9)]
CW_TRI = [(1, 1), (1, 9), (9, 1)]


@pytest.mark.parametrize("front_face, mode, drawn_ccw, drawn_cw", [
    (E.CCW, E.BACK, True, False),
    (E.CCW, E.FRONT, False, True),
    (E.CCW, E.FRONT_AND_BACK, False, False),
    (E.CW, E.BACK, False, True),
    (E.CW, E.FRONT, True, False),
])
def test_culling_by_signed_area_and_front_face(front_face, mode, drawn_ccw, drawn_cw):
    s = state(cull_face=True, cull_face_mode=mode, front_face=front_face)
    assert bool(covered(tris(CCW_TRI), s)) == drawn_ccw
    assert bool(covered(tris(CW_TRI), s)) == drawn_cw


@pytest.mark.parametrize("front_face", [E.CCW, E.CW])
def test_front_facing_flag_per_fragment(front_face):
    f = rasterize_triangles(tris(CCW_TRI, CW_TRI), np.ones((2, 3)), state(front_face=front_face), W, H)
    ccw_front = front_face == E.CCW
    assert f.front_facing[f.prim == 0].all() == ccw_front
    assert f.front_facing[f.prim == 1].all() != ccw_front
    assert f.front_facing[f.prim == 0].any() == ccw_front


def test_fragments_come_in_primitive_order_and_carry_the_primitive_index():
    mesh = _jittered_mesh(4, 7, 256)
    f = rasterize_triangles(mesh, np.ones(mesh.shape[:2]), state(), W, H)
    assert (np.diff(f.prim) >= 0).all()
    assert set(f.prim.tolist()) <= set(range(mesh.shape[0]))
    assert f.x.dtype == np.int32 and f.y.dtype == np.int32 and f.prim.dtype == np.int32


def test_bbox_limited_to_viewport_framebuffer_and_scissor():
    big = tris([(-100, -100), (300, -100), (-100, 300)])
    # viewport partly outside the framebuffer: covered = viewport ∩ framebuffer
    assert covered(big, state(viewport=(-4, 5, 10, 40))) == {(i, j) for i in range(0, 6) for j in range(5, H)}
    s = state(scissor_test=True, scissor_box=(3, 2, 4, 5))
    assert covered(big, s) == {(i, j) for i in range(3, 7) for j in range(2, 7)}
    assert covered(big, state(scissor_test=True, scissor_box=(3, 2, 0, 5))) == set()
    assert covered(big, state(viewport=(0, 0, 0, 0))) == set()


def test_large_triangles_fill_the_framebuffer_with_buffer_growth(monkeypatch):
    # Capacity capped far below the 3 x 64 KiB fragments: the kernel fills up mid-triangle, rolls that triangle
    # back, and resumes after the buffers doubled; the result must not show it.
    monkeypatch.setattr(raster, "_INITIAL_CAP_LIMIT", 1000)
    big = tris(*[[(-1000, -1000), (3000, -1000), (-1000, 3000)]] * 3)
    f = rasterize_triangles(big, np.ones((3, 3)), state(viewport=(0, 0, 256, 256)), 256, 256)
    assert len(f) == 3 * 256 * 256
    assert (np.bincount(f.prim) == 256 * 256).all()
    expected_y, expected_x = np.divmod(np.arange(256 * 256), 256)  # each triangle row by row, bottom first
    assert (f.x[:65536] == expected_x).all() and (f.y[2 * 65536:] == expected_y).all()


def test_nan_inf_and_out_of_guard_band_triangles_are_dropped_not_crashing():
    bad = tris([(np.nan, 1), (5, 1), (1, 5)], [(np.inf, 1), (5, 1), (1, 5)],
               [(1e30, 1), (5, 1), (1, 5)], [(4 * GUARD_BAND_PX, 1), (5, 1), (1, 5)],
               [(1, 1), (5, 1), (1, 5)])
    iw = np.ones((5, 3))
    f = rasterize_triangles(bad, iw, state(), W, H)
    assert set(f.prim.tolist()) == {4}
    iw[4, 0] = np.nan
    assert len(rasterize_triangles(bad, iw, state(), W, H)) == 0
    # Within the guard band but far off screen: clipped to nothing, quickly.
    g = GUARD_BAND_PX
    far = tris([(-g, -g), (g, -g), (-g, -g + 1)])
    assert len(rasterize_triangles(far, np.ones((1, 3)), state(), W, H)) == 0


def test_empty_input():
    f = rasterize_triangles(np.zeros((0, 3, 3)), np.zeros((0, 3)), state(), W, H)
    assert len(f) == 0 and f.bary.shape == (0, 3) and f.point_coord is None


def test_mismatched_shapes_raise_instead_of_reading_out_of_bounds():
    win = tris([(1, 1), (5, 1), (1, 5)], [(1, 1), (5, 1), (1, 5)])
    with pytest.raises(ValueError):
        rasterize_triangles(win, np.ones((1, 3)), state(), W, H)
    with pytest.raises(ValueError):
        rasterize_triangles(win[:, :2], np.ones((2, 2)), state(), W, H)
    with pytest.raises(ValueError):
        rasterize_triangles(win, np.ones((2, 3)), state(depth_test=True), W, H, np.zeros((H, W + 1), np.uint16))


def test_fragments_stay_valid_while_later_draws_reuse_buffers():
    a_win = tris([(0, 0), (16, 0), (0, 16)])
    a = rasterize_triangles(a_win, np.ones((1, 3)), state(), W, H)
    a_x, a_bary = a.x.copy(), a.bary.copy()
    for k in range(3):  # later draws must not overwrite fragments someone still holds
        b = rasterize_triangles(tris([(16, 16), (k, 16), (16, k)]), np.full((1, 3), 2.0), state(), W, H)
        np.testing.assert_array_equal(a.x, a_x)
        np.testing.assert_array_equal(a.bary, a_bary)
        del b
    batch = a.bary[10:20]  # a view keeps the buffers alive too
    del a
    c = rasterize_triangles(tris([(16, 16), (0, 16), (16, 0)]), np.full((1, 3), 3.0), state(), W, H)
    np.testing.assert_array_equal(batch, a_bary[10:20])
    assert len(c) > 0
