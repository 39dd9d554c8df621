"""tinygl.algorithms (the book's chapter 8) against hand-computed values, known pixel sequences,
independent per-pixel tests, and tinygl's own pipeline drawing the same primitives.

Pipeline comparisons place vertices on the rasterizer's 1/256-pixel grid of a 64x64 context (all
conversions exact), so the only pixels allowed to differ are those whose centre lies exactly on an
edge, where the fill conventions differ by design (GL's covers left and lower edges, the book's
scan line left and upper ones); that set is computed exactly in integers.
"""
from fractions import Fraction

import numpy as np
import pytest

from gl_helpers import pass_program

import tinygl
from tinygl import algorithms as alg
from tinygl import app
from tinygl.color import rgb565_to_float
from tinygl.draw2d import Canvas
from tinygl.pipeline.clip import Viewport, clip_triangles, plane_distances

N = 64
RECT = (0.0, 0.0, 10.0, 10.0)


# -- clipping ------------------------------------------------------------------------------------------
CLIP_CASES = [
    (((-5, 5), (15, 5)), ((0, 5), (10, 5))),               # through both sides
    (((-2, -2), (12, 12)), ((0, 0), (10, 10))),            # corner to corner
    (((2, 3), (4, 5)), ((2, 3), (4, 5))),                  # inside: accepted as is
    (((11, 0), (20, 5)), None),                            # both right: rejected by the codes
    (((-5, 8), (5, 15)), None),                            # left and above, misses the corner (y=11.5 at x=0)
    (((-4, 6), (6, 14)), ((0, 9.2), (1, 10))),             # left and above, crosses: slope 0.8
    (((3, 12), (3, -1)), ((3, 10), (3, 0))),               # vertical
]


@pytest.mark.parametrize("seg,want", CLIP_CASES)
@pytest.mark.parametrize("clipper", [alg.cohen_sutherland, alg.liang_barsky], ids=["cohen", "liang"])
def test_line_clipping_by_hand(clipper, seg, want):
    got = clipper(*seg, RECT)
    if want is None:
        assert got is None
    else:
        assert np.allclose(got, want)


def test_outcodes_follow_figure_8_6():
    assert alg.outcode(-1, 11, RECT) == 0b1001 and alg.outcode(5, -1, RECT) == 0b0100
    assert alg.outcode(11, 5, RECT) == 0b0010 and alg.outcode(5, 5, RECT) == 0


def test_cohen_sutherland_and_liang_barsky_agree_on_random_segments():
    rng = np.random.default_rng(1)
    for seg in rng.uniform(-10, 20, (500, 2, 2)):
        a = alg.cohen_sutherland(tuple(seg[0]), tuple(seg[1]), RECT)
        b = alg.liang_barsky(tuple(seg[0]), tuple(seg[1]), RECT)
        assert (a is None) == (b is None)
        if a is not None:
            assert np.allclose(a, b, atol=1e-9)


def test_sutherland_hodgman_by_hand():
    # the apex above y = 10 is cut: edges (8,2)-(5,14) and (5,14)-(2,2) meet y = 10 at x = 6 and x = 4
    got = alg.sutherland_hodgman([(2, 2), (8, 2), (5, 14)], RECT)
    k = got.index((2.0, 2.0))
    assert np.allclose(got[k:] + got[:k], [(2, 2), (8, 2), (6, 10), (4, 10)])   # the same cycle
    assert alg.sutherland_hodgman([(20, 20), (30, 20), (25, 30)], RECT) == []


def test_homogeneous_clip_by_hand():
    poly = np.array([(0, 0, 0, 1), (2, 0, 0, 1), (0, 1, 0, 1)], float)
    got = alg.sutherland_hodgman_homogeneous(poly)           # x <= w cuts at x = 1
    assert {tuple(np.round(v, 9)) for v in got} == {(0, 0, 0, 1), (1, 0, 0, 1), (1, 0.5, 0, 1), (0, 1, 0, 1)}


def test_homogeneous_clip_matches_the_pipelines_clipper():
    """The pipeline cuts a triangle into a fan: its vertex set is the clipped polygon's."""
    rng = np.random.default_rng(5)
    vp = Viewport.from_state((0, 0, N, N), (0.0, 1.0))
    checked = 0
    for _ in range(60):
        tri = np.concatenate([rng.uniform(-2.5, 2.5, (3, 3)), rng.uniform(0.5, 2.0, (3, 1))], axis=1)
        tri = tri.astype(np.float32).astype(np.float64)
        inside = (plane_distances(tri, vp.clip_planes()) >= 0).all(axis=1)
        if inside.all():
            continue
        mine = alg.sutherland_hodgman_homogeneous(tri)
        out = clip_triangles(tri, np.zeros((3, 0)), np.array([[0, 1, 2]]), vp, inside)
        theirs = out.position[np.unique(out.prims)] if len(out.prims) else np.zeros((0, 4))
        assert len(mine) == len(theirs)
        for v in mine:
            assert np.min(np.abs(theirs - v).max(axis=1)) < 1e-5
        checked += len(mine) > 0
    assert checked > 20


# -- lines -------------------------------------------------------------------------------------------------
def exact_line(x0, y0, x1, y1):
    """The minor coordinate rounded exactly (halves away from the start), for comparison."""
    dx, dy = x1 - x0, y1 - y0
    n = max(abs(dx), abs(dy))
    out = []
    for k in range(n + 1):
        t = Fraction(k, n) if n else Fraction(0)
        rx, ry = int(t * abs(dx) + Fraction(1, 2)), int(t * abs(dy) + Fraction(1, 2))
        out.append((x0 + (rx if dx >= 0 else -rx), y0 + (ry if dy >= 0 else -ry)))
    return out


def test_bresenham_known_sequence():
    """(20, 10) to (30, 18), slope 0.8: the textbook example's pixels (y = 10 + 0.8 k rounded)."""
    want = [(20, 10), (21, 11), (22, 12), (23, 12), (24, 13), (25, 14), (26, 15), (27, 16), (28, 16), (29, 17),
            (30, 18)]
    assert alg.bresenham(20, 10, 30, 18) == want
    assert alg.dda(20, 10, 30, 18) == want


@pytest.mark.parametrize("dx,dy", [(9, 4), (4, 9), (-4, 9), (-9, 4), (-9, -4), (-4, -9), (4, -9), (9, -4),
                                   (7, 7), (-7, 7), (0, 6), (6, 0), (0, -6), (-6, 0), (0, 0), (10, 5), (-10, -5)])
def test_bresenham_every_octant_and_the_canvas_line(dx, dy):
    pts = alg.bresenham(20, 20, 20 + dx, 20 + dy)
    assert pts == exact_line(20, 20, 20 + dx, 20 + dy)
    c = Canvas(np.zeros((40, 40), np.uint16))
    c.line(20, 20, 20 + dx, 20 + dy, 1)
    ys, xs = np.nonzero(c.fb)
    assert set(zip(xs.tolist(), ys.tolist())) == set(pts)


def test_dda_equals_bresenham_without_ties():
    rng = np.random.default_rng(2)
    for x0, y0, x1, y1 in rng.integers(-30, 30, (300, 4)).tolist():
        n, m = max(abs(x1 - x0), abs(y1 - y0)), min(abs(x1 - x0), abs(y1 - y0))
        if n and any((2 * k * m) % (2 * n) == n for k in range(n + 1)):
            continue            # a tie: the DDA's accumulated float may round either way
        assert alg.dda(x0, y0, x1, y1) == alg.bresenham(x0, y0, x1, y1)


# -- polygon fill -----------------------------------------------------------------------------------------
STAR = [(32 + 28 * np.cos(np.radians(-90 + 144 * i)), 32 + 28 * np.sin(np.radians(-90 + 144 * i))) for i in range(5)]
CONCAVE = [(3.3, 4.1), (60.2, 8.7), (30.5, 25.2), (58.9, 59.4), (6.1, 50.3), (20.7, 30.1)]


@pytest.mark.parametrize("rule", ["evenodd", "nonzero"])
@pytest.mark.parametrize("poly", [STAR, CONCAVE], ids=["star", "concave"])
def test_scanline_fill_matches_the_inside_tests_and_the_canvas(poly, rule):
    mask = alg.scanline_fill(poly, N, N, rule)
    test = alg.inside_even_odd if rule == "evenodd" else alg.inside_winding
    want = np.array([[test(x, y, poly) for x in range(N)] for y in range(N)])
    assert mask.any() and np.array_equal(mask, want)
    c = Canvas(np.zeros((N, N), np.uint16))
    c.fill_polygon(poly, 1, rule=rule)
    assert np.array_equal(c.fb == 1, mask)


def test_star_winding_numbers():
    assert alg.winding_number(32, 32, STAR) in (2, -2)      # the centre is wound twice
    assert not alg.inside_even_odd(32, 32, STAR) and alg.inside_winding(32, 32, STAR)
    assert alg.winding_number(1, 1, STAR) == 0


def test_y_x_buckets_are_sorted_crossings():
    b = alg.edge_buckets([(1, 1), (9, 1), (9, 5), (5, 3), (1, 5)], 6)
    assert b[0] == [] and b[5] == []
    assert [x for x, _ in b[4]] == [1.0, 3.0, 7.0, 9.0]      # the notch splits row 4 into two spans
    assert [d for _, d in b[4]] == [-1, 1, -1, 1]


def test_ear_clip_gives_n_minus_2_triangles_of_the_same_area():
    for poly in (CONCAVE, [(0, 0), (4, 0), (4, 4), (2, 1), (0, 4)], [(0, 0), (2, 0), (4, 0), (4, 3), (0, 3)]):
        tris = alg.ear_clip(poly)
        assert len(tris) == len(poly) - 2
        areas = [alg.signed_area([poly[i] for i in t]) for t in tris]
        assert sum(areas) == pytest.approx(alg.signed_area(poly))
        assert all(a * alg.signed_area(poly) >= 0 for a in areas)
    with pytest.raises(ValueError):
        alg.ear_clip([(0, 0), (1, 1)])


def test_flood_fill_4_and_8_and_the_canvas():
    grid = np.zeros((5, 5), np.uint16)
    grid[np.arange(5), np.arange(5)] = 9                   # a diagonal wall
    four, eight = grid.copy(), grid.copy()
    assert alg.flood_fill(four, 4, 0, 1, 4) == 10          # the triangle above the wall
    assert alg.flood_fill(eight, 4, 0, 1, 8) == 20         # leaks through the diagonal gaps
    c = Canvas(grid.copy())
    c.flood_fill(4, 0, 1, connectivity=4)
    assert np.array_equal(c.fb, four)


# -- the pipeline as the reference -------------------------------------------------------------------------
def gl_frame(tris, colors, depth=False, cull=False):
    """Draw triangles given in panel pixel coordinates (x, row, z) with flat RGB565 colours."""
    gl = tinygl.create_context(N, N)
    prog = pass_program(gl)
    pos, col = [], []
    for t, c in zip(tris, colors):
        for x, y, z in t:
            pos.append(((x + 0.5) / N * 2 - 1, (N - y - 0.5) / N * 2 - 1, 2 * z - 1, 1))
            col.append((*rgb565_to_float(c), 1.0))
    app.attribute(gl, prog, "vPosition", pos, 4)
    app.attribute(gl, prog, "vColor", col, 4)
    gl.clearColor(0, 0, 0, 1)
    if depth:
        gl.enable(gl.DEPTH_TEST)
    if cull:
        gl.enable(gl.CULL_FACE)
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT)
    gl.drawArrays(gl.TRIANGLES, 0, len(pos))
    return tinygl.framebuffer(gl).copy()


def on_an_edge(tris):
    """(N, N) bool: pixel centres lying exactly on an edge of a triangle (exact, in 1/256 units)."""
    out = np.zeros((N, N), bool)
    ys, xs = np.mgrid[:N, :N]
    for t in tris:
        for i in range(3):
            (x0, y0), (x1, y1) = [(round(v[0] * 256), round(v[1] * 256)) for v in (t[i], t[(i + 1) % 3])]
            cross = (x1 - x0) * (ys * 256 - y0) - (y1 - y0) * (xs * 256 - x0)
            within = ((np.minimum(x0, x1) <= xs * 256) & (xs * 256 <= np.maximum(x0, x1))
                      & (np.minimum(y0, y1) <= ys * 256) & (ys * 256 <= np.maximum(y0, y1)))
            out |= (cross == 0) & within
    return out


def grid(v):
    return np.round(np.asarray(v, float) * 256) / 256


def test_scanline_fill_equals_the_rasterizer_on_the_ear_clipped_polygon():
    poly = [tuple(p) for p in grid(CONCAVE)]
    tris = [[(*poly[i], 0.5) for i in t] for t in alg.ear_clip(poly)]
    fb = gl_frame(tris, [0xFFFF] * len(tris))
    mask = alg.scanline_fill(poly, N, N)
    differ = (fb == 0xFFFF) != mask
    assert mask.sum() > 1000 and not (differ & ~on_an_edge(tris)).any()


PALETTE = [0xF800, 0x07E0, 0x001F, 0xFFE0, 0xF81F, 0x07FF, 0xFFFF, 0x8410]


def random_scene(seed, count=6):
    """Random triangles, each tilted in depth; they may pierce each other."""
    rng = np.random.default_rng(seed)
    tris, colors = [], []
    palette = PALETTE
    for k in range(count):
        xy = grid(rng.uniform(-4, N + 4, (3, 2)))
        z = np.round(rng.uniform(0.05, 0.95, 3) * 64) / 64
        tris.append(np.concatenate([xy, z[:, None]], axis=1))
        colors.append(palette[k % len(palette)])
    return tris, colors


def depth_clear(tris, colors):
    """Scenes whose triangles' depths differ by > 1/64 wherever two overlap, so 16-bit depth cannot tie."""
    zb = [alg.hidden.Plane.of(np.asarray(t)) for t in tris]
    ys, xs = np.mgrid[:N, :N]
    masks = [alg.scanline_fill([tuple(v[:2]) for v in t], N, N) for t in tris]
    for i in range(len(tris)):
        for j in range(i + 1, len(tris)):
            both = masks[i] & masks[j]
            if both.any():
                zi = -(zb[i].a * xs + zb[i].b * ys + zb[i].d) / zb[i].c
                zj = -(zb[j].a * xs + zb[j].b * ys + zb[j].d) / zb[j].c
                if np.abs(zi - zj)[both].min() < 1 / 64:
                    return False
    return True


def layered_scene(seed, count=6):
    """Random triangles at depth levels 1/8 apart, each tilted by less than 1/32 (so overlaps never tie)."""
    rng = np.random.default_rng(seed)
    order = rng.permutation(count)
    tris = []
    for k in range(count):
        xy = grid(rng.uniform(-4, N + 4, (3, 2)))
        z = (order[k] + 1) / 8 + np.round(rng.uniform(-1, 1, 3) * 0.015 * 1024) / 1024
        tris.append(np.concatenate([xy, z[:, None]], axis=1))
    return tris, [PALETTE[k % len(PALETTE)] for k in range(count)]


def test_zbuffer_equals_the_pipelines_depth_tested_frame():
    tested = 0
    for seed in range(8):
        tris, colors = layered_scene(seed)
        assert depth_clear(tris, colors)
        mine, depth = alg.zbuffer(tris, colors, N, N)
        fb = gl_frame(tris, colors, depth=True)
        assert not ((mine != fb) & ~on_an_edge(tris)).any(), seed
        tested += 1
    assert tested >= 5


def test_zbuffer_incremental_depth_is_the_plane():
    tri = np.array([(3.0, 2.0, 0.1), (60.0, 10.0, 0.9), (20.0, 58.0, 0.5)])
    _, depth = alg.zbuffer([tri], [1], N, N)
    pl = alg.hidden.Plane.of(tri)
    ys, xs = np.nonzero(np.isfinite(depth))
    assert len(xs) > 1000
    assert np.allclose(depth[ys, xs], -(pl.a * xs + pl.b * ys + pl.d) / pl.c, atol=1e-9)


def test_painter_and_scanline_hsr_equal_the_zbuffer():
    for seed in range(20):
        tris, colors = random_scene(seed, 5)
        zb, _ = alg.zbuffer(tris, colors, N, N)
        assert np.array_equal(alg.scanline_hsr(tris, colors, N, N), zb), seed
        assert np.array_equal(alg.painter(tris, colors, N, N), zb), seed   # piercing ones are split


def test_painter_splits_a_cyclic_overlap():
    """Three bars each over the next (Figure 8.57): no order works until one is split."""
    bars = [np.array([(4, 10, 0.2), (60, 10, 0.8), (60, 20, 0.8), (4, 20, 0.2)], float),
            np.array([(40, 4, 0.2), (50, 4, 0.2), (50, 60, 0.8), (40, 60, 0.8)], float),
            np.array([(60, 44, 0.2), (60, 54, 0.2), (4, 54, 0.8), (4, 44, 0.8)], float)]
    bars.append(np.array([(10, 4, 0.8), (20, 4, 0.8), (20, 60, 0.2), (10, 60, 0.2)], float))
    colors = [0xF800, 0x07E0, 0x001F, 0xFFE0]
    order = alg.depth_sort(bars)
    assert len(order) > len(bars)                          # something was split
    zb, _ = alg.zbuffer(bars, colors, N, N)
    assert np.array_equal(alg.painter(bars, colors, N, N), zb)


def test_back_face_area_test_matches_glcullface():
    rng = np.random.default_rng(3)
    tris = []
    for k in range(16):
        cx, cy = 8 + 16 * (k % 4), 8 + 16 * (k // 4)
        pts = grid(np.array([cx, cy]) + rng.uniform(-7, 7, (3, 2)))
        tris.append([(x, y, 0.5) for x, y in pts])
    fb = gl_frame(tris, [0xFFFF] * 16, cull=True)
    for k, t in enumerate(tris):
        window = [(x + 0.5, N - y - 0.5) for x, y, _ in t]          # GL window coordinates, y up
        cell = fb[16 * (k // 4):16 * (k // 4) + 16, 16 * (k % 4):16 * (k % 4) + 16]
        if abs(alg.signed_area(window)) > 4:
            assert cell.any() == (not alg.is_back_facing(window)), k


def test_book_area_sign():
    square_ccw = [(0, 0), (1, 0), (1, 1), (0, 1)]          # counter-clockwise in y-up: a front face
    assert alg.signed_area(square_ccw) == 1
    assert alg.book_area(square_ccw) == -1                  # the book's sum is the negated area
    assert not alg.is_back_facing(square_ccw) and alg.is_back_facing(square_ccw[::-1])
    assert alg.faces_viewer((0, 0, 1)) and not alg.faces_viewer((0, 0, -1))


# -- area sampling --------------------------------------------------------------------------------------------
def test_area_coverage_by_hand():
    cov = alg.area_coverage([(0, -0.5), (1, -0.5), (1, 0.5), (0, 0.5)], 4, 2)
    assert cov[0].tolist() == [0.5, 0.5, 0, 0] and not cov[1].any()


def test_area_coverage_sums_to_the_area_and_matches_the_canvas():
    cov = alg.area_coverage(CONCAVE, N, N)
    assert cov.sum() == pytest.approx(abs(alg.signed_area(CONCAVE)), rel=1e-9)
    line = alg.antialiased_line(4.2, 7.7, 55.1, 40.3, N, N, 1.0)
    assert line.sum() == pytest.approx(np.hypot(50.9, 32.6), rel=1e-9)
    c = Canvas(np.zeros((N, N), np.uint16))
    c.fill_polygon(CONCAVE, 0xFFFF, aa=True)
    green = ((c.fb >> 5) & 63) / 63
    assert np.abs(green - cov).max() <= 1 / 8 + 1 / 63
