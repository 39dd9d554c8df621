"""Lines (diamond-exit rule, ES 2.0 section 3.4.1) and points (squares, section 3.3) against hand-derived pixels.

Line expectations follow the diamond-exit rule: pixel (i, j) is drawn when the segment meets its open
diamond |x - (i + 1/2)| + |y - (j + 1/2)| < 1/2 and does not end inside it. An endpoint or a segment exactly on
a diamond's boundary is decided by the spec's perturbation of both endpoints by -(eps, eps^2): a boundary point
on a diamond's right (upper) side counts as inside it. Points cover the pixels whose centres lie in the
half-open square [x - s/2, x + s/2) x [y - s/2, y + s/2) (left and lower sides inclusive, as llvmpipe).
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from reference.diamond_exit import diamond_exit

from tinygl.pipeline.fixed import POINT_SIZE_MAX
from tinygl.pipeline.raster import rasterize_lines, rasterize_points
from tinygl.core.state import RenderState

W = H = 16
ST = RenderState(viewport=(0, 0, W, H))


def line_pixels(a, b, st=ST) -> list:
    win = np.array([[[a[0], a[1], 0.5], [b[0], b[1], 0.5]]])
    f = rasterize_lines(win, np.ones((1, 2)), st, W, H)
    return sorted(zip(f.x.tolist(), f.y.tolist()))


@pytest.mark.parametrize("a, b, expected", [
    # Horizontal through pixel centres: the start is inside pixel 0's diamond (drawn), the end inside pixel 5's
    # (not drawn).
    ((0.5, 2.5), (5.5, 2.5), [(i, 2) for i in range(0, 5)]),
    # The same segment reversed: now pixel 5 starts (drawn) and pixel 0 ends (not drawn).
    ((5.5, 2.5), (0.5, 2.5), [(i, 2) for i in range(1, 6)]),
    # Endpoints on pixel boundaries: moved by -eps, (0, 2.5) lies in pixel -1's diamond and (5, 2.5) in pixel 4's,
    # so the segment crosses pixels 0..3 and ends inside 4 (llvmpipe also draws 4, which GL's relaxed rules
    # for line rasterization allow).
    ((0.0, 2.5), (5.0, 2.5), [(i, 2) for i in range(0, 4)]),
    # Vertical through centres.
    ((3.5, 1.5), (3.5, 6.5), [(3, j) for j in range(1, 6)]),
    # Diagonal through centres: each diamond is entered at its lower-left side and left at its upper right.
    ((0.5, 0.5), (5.5, 5.5), [(k, k) for k in range(0, 5)]),
    # Shallow line, slope 2.8/8.5: at each column centre x = i + 1/2 (i = 1..9) the segment is at
    # y = 1.3 + (x - 1.2) * 0.3294 = 1.40, 1.73, 2.06, 2.39, 2.72, 3.05, 3.38, 3.70, 4.03 (inside that row's
    # diamond); the start (1.2, 1.3) lies on pixel (1, 1)'s diamond boundary and the segment then crosses it;
    # the end (9.7, 4.1) is outside pixel (9, 4)'s diamond (0.2 + 0.4 > 1/2), which the segment has left.
    ((1.2, 1.3), (9.7, 4.1), [(1, 1), (2, 1), (3, 2), (4, 2), (5, 2), (6, 3), (7, 3), (8, 3), (9, 4)]),
    # Steep line, the same reasoning with x and y swapped: x at row centres y = 1.5..8.5 is
    # 2.27, 2.59, 2.92, 3.25, 3.57, 3.90, 4.22, 4.55; the end (4.9, 9.6) is on pixel (4, 9)'s diamond boundary
    # (0.4 + 0.1 = 1/2, on its upper right side), so it ends inside that diamond and (4, 9) is not drawn.
    ((2.2, 1.3), (4.9, 9.6), [(2, 1), (2, 2), (2, 3), (3, 4), (3, 5), (3, 6), (4, 7), (4, 8)]),
])
def test_diamond_exit_hand_examples(a, b, expected):
    assert line_pixels(a, b) == expected


def test_tie_through_diamond_corners_takes_the_lower_row_and_left_column():
    # y = 2.0 passes exactly through the corners shared by rows 1 and 2; perturbed by -eps^2 it runs through
    # row 1's diamonds (llvmpipe draws the same). x = 3.0, perturbed by -eps, runs through column 2's.
    assert line_pixels((0.5, 2.0), (5.5, 2.0)) == [(i, 1) for i in range(0, 5)]
    assert line_pixels((3.0, 1.5), (3.0, 6.5)) == [(2, j) for j in range(1, 6)]


_coord = st.one_of(st.integers(4, 4 * (W - 1)).map(lambda k: k / 4.0),  # centres, boundaries, corners
                   st.integers(256, 256 * (W - 1)).map(lambda k: k / 256.0))  # anywhere on the snapping grid


@settings(max_examples=300)
@given(ax=_coord, ay=_coord, bx=_coord, by=_coord)
def test_lines_equal_the_exact_rational_diamond_exit_reference(ax, ay, bx, by):
    # tests/reference/diamond_exit.py evaluates the rule with exact fractions and a tiny explicit eps.
    expected = sorted(p for p in diamond_exit((ax, ay), (bx, by)) if 0 <= p[0] < W and 0 <= p[1] < H)
    assert line_pixels((ax, ay), (bx, by)) == expected


def test_x_major_lines_draw_one_pixel_per_column_and_y_major_one_per_row():
    rng = np.random.default_rng(3)
    for _ in range(50):
        a, b = rng.uniform(0.5, 15.5, 2), rng.uniform(0.5, 15.5, 2)
        px = line_pixels(a, b)
        if abs(b[0] - a[0]) >= abs(b[1] - a[1]):
            cols = [x for x, _ in px]
            assert len(cols) == len(set(cols))
            assert len(cols) in (int(round(abs(b[0] - a[0]))) + d for d in (-1, 0, 1))
        else:
            rows = [y for _, y in px]
            assert len(rows) == len(set(rows))


def test_line_weights_along_the_major_axis_and_perspective():
    win = np.array([[[1.5, 2.5, 0.0], [11.5, 2.5, 1.0]]])
    f = rasterize_lines(win, np.ones((1, 2)), ST, W, H)
    assert f.x.tolist() == list(range(1, 11))
    # Affine with equal 1/w: weight of b = (x_centre - 1.5) / 10; depth linear in screen space.
    np.testing.assert_allclose(f.bary[:, 1], (f.x + 0.5 - 1.5) / 10.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(f.bary.sum(1), 1.0, atol=1e-15)
    assert (f.bary[:, 2] == 0).all()
    np.testing.assert_array_equal(f.depth, np.floor((f.x + 0.5 - 1.5) / 10.0 * 65535 + 0.5).astype(np.uint16))
    # Perspective: with 1/w = (1, 3), the weight of b is 3 t / ((1 - t) + 3 t).
    f = rasterize_lines(win, np.array([[1.0, 3.0]]), ST, W, H)
    t = (f.x + 0.5 - 1.5) / 10.0
    np.testing.assert_allclose(f.bary[:, 1], 3 * t / (1 - t + 3 * t), rtol=1e-14)
    np.testing.assert_allclose(f.frag_w, 1 - t + 3 * t, rtol=1e-14)
    assert f.front_facing.all() and f.point_coord is None


def test_zero_length_nan_and_clipped_lines():
    win = np.array([[[3.5, 3.5, 0.5], [3.5, 3.5, 0.5]], [[np.nan, 1, 0], [4, 4, 0]], [[1, 8.5, 0], [40, 8.5, 0]]])
    f = rasterize_lines(win, np.ones((3, 2)), RenderState(viewport=(0, 0, W, H), scissor_test=True,
                                                          scissor_box=(2, 0, 5, H)), W, H)
    assert sorted(zip(f.x.tolist(), f.y.tolist())) == [(i, 8) for i in range(2, 7)]
    assert set(f.prim.tolist()) == {2}


def point_pixels(x, y, size, st=ST):
    f = rasterize_points(np.array([[x, y, 0.25]]), np.ones(1), np.array([size]), st, W, H)
    return f, sorted(zip(f.x.tolist(), f.y.tolist()))


@pytest.mark.parametrize("x, y, size, xs, ys", [
    (4.5, 4.5, 1.0, [4], [4]),  # [4, 5) contains only the centre 4.5
    (4.0, 4.0, 2.0, [3, 4], [3, 4]),  # [3, 5): centres 3.5, 4.5
    (4.5, 4.5, 2.0, [3, 4], [3, 4]),  # [3.5, 5.5): 3.5 on the inclusive left/lower side, 5.5 excluded
    (10.3, 10.6, 3.0, [9, 10, 11], [9, 10, 11]),  # [8.8, 11.8) x [9.1, 12.1)
    (8.0, 8.0, 0.25, [7], [7]),  # below the minimum size: drawn at size 1, [7.5, 8.5)
])
def test_point_squares(x, y, size, xs, ys):
    _, px = point_pixels(x, y, size)
    assert px == sorted((i, j) for i in xs for j in ys)


def test_point_size_is_clamped_to_the_aliased_range():
    for size in (1000.0, np.inf):
        f = rasterize_points(np.array([[64.0, 64.0, 0.5]]), np.ones(1), np.array([size]),
                             RenderState(viewport=(0, 0, 128, 128)), 128, 128)
        assert len(f) == int(POINT_SIZE_MAX) ** 2


def test_point_coord_origin_upper_left():
    f, _ = point_pixels(4.0, 4.0, 2.0)
    pc = {(x, y): tuple(c) for x, y, c in zip(f.x.tolist(), f.y.tolist(), f.point_coord)}
    # s = 1/2 + (x_centre - 4) / 2, t = 1/2 - (y_centre - 4) / 2: the top-left pixel (3, 4) has t = 0.25.
    assert pc[(3, 4)] == (0.25, 0.25)
    assert pc[(4, 4)] == (0.75, 0.25)
    assert pc[(3, 3)] == (0.25, 0.75)
    assert pc[(4, 3)] == (0.75, 0.75)
    assert (f.bary == [1.0, 0.0, 0.0]).all() and f.front_facing.all()
    assert (f.depth == 16384).all()  # round(0.25 * 65535) = round(16383.75)


def test_points_clipped_to_framebuffer_and_bad_sizes():
    f = rasterize_points(np.array([[0.0, 0.0, 0.5], [15.9, 15.9, 0.5], [5.0, 5.0, np.nan]]), np.ones(3),
                         np.array([4.0, np.nan, 2.0]), ST, W, H)
    px = sorted(zip(f.x.tolist(), f.y.tolist()))
    # Point 0: [-2, 2)^2 -> pixels 0..1; point 1 (NaN size -> 1): [15.4, 16.4) -> pixel 15; point 2 dropped.
    assert px == [(0, 0), (0, 1), (1, 0), (1, 1), (15, 15)]
