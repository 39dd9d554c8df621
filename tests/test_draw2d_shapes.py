"""draw2d shapes beyond the core: polygons (even-odd, nonzero, antialiased), strokes with joins and
caps, ellipses, arcs, Bezier curves, paths, flood fill, blits and sprites.

References are hand-computed pixels or independent per-pixel implementations written here
(a crossing-number point-in-polygon test), never the canvas's own output.
"""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from tinygl.draw2d import Canvas, Path, Sprite, colors
from tinygl.draw2d.geometry import bezier_points
from tinygl.draw2d.raster import midpoint_ellipse_quadrant


def canvas(w=40, h=40, fill=0):
    return Canvas(np.full((h, w), fill, np.uint16))


def lit(c, bg=0):
    ys, xs = np.nonzero(c.fb != bg)
    return set(zip(xs.tolist(), ys.tolist()))


def winding_number(px, py, poly):
    """Winding number of the point about the closed polygon, edges half-open in y (an independent test)."""
    w = 0
    n = len(poly)
    for i in range(n):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
        if (y0 <= py < y1) or (y1 <= py < y0):
            xc = x0 + (py - y0) * (x1 - x0) / (y1 - y0)
            if px >= xc:            # the crossing lies left of (or on) the centre: ray to -x counts it
                w += 1 if y1 > y0 else -1
    return w


STAR = [(20 + 18 * math.cos(math.radians(-90 + 144 * i)), 20 + 18 * math.sin(math.radians(-90 + 144 * i)))
        for i in range(5)]
CONCAVE = [(2, 2), (36, 4), (20, 14), (37, 36), (3, 30), (12, 18)]


@pytest.mark.parametrize("poly", [STAR, CONCAVE], ids=["star", "concave"])
@pytest.mark.parametrize("rule", ["evenodd", "nonzero"])
def test_polygon_fill_matches_a_per_pixel_winding_test(poly, rule):
    c = canvas()
    c.fill_polygon(poly, 1, rule=rule)
    want = set()
    for y in range(40):
        for x in range(40):
            w = winding_number(x, y, poly)
            if (w % 2 != 0) if rule == "evenodd" else (w != 0):
                want.add((x, y))
    assert lit(c) == want and want


def test_star_centre_is_a_hole_only_under_even_odd():
    e, n = canvas(), canvas()
    e.fill_polygon(STAR, 1, rule="evenodd")
    n.fill_polygon(STAR, 1, rule="nonzero")
    assert e.fb[20, 20] == 0 and n.fb[20, 20] == 1 and lit(e) < lit(n)


def test_square_polygon_covers_its_pixels_half_open():
    c = canvas()
    c.fill_polygon([(0, 0), (10, 0), (10, 10), (0, 10)], 1)
    assert lit(c) == {(x, y) for x in range(10) for y in range(10)}


def test_polygon_with_a_hole_as_two_contours():
    c = canvas()
    c.fill_polygon([[(0, 0), (20, 0), (20, 20), (0, 20)], [(5, 5), (15, 5), (15, 15), (5, 15)]], 1)
    assert len(lit(c)) == 400 - 100 and c.fb[10, 10] == 0


def test_antialiased_fill_blends_by_area():
    """Columns 2.0 .. 5.5 on pixel centres: pixel 2 covers [1.5, 2.5), half of it inside; 3..5 fully."""
    c = canvas()
    c.fill_polygon([(2.0, 0.5), (5.5, 0.5), (5.5, 4.5), (2.0, 4.5)], colors.WHITE, aa=True)
    row = c.fb[2, :8].tolist()
    half = (16 << 11) | (32 << 5) | 16         # white at coverage 128/255 over black: (31*128+127)//255 = 16
    assert row == [0, 0, half, 0xFFFF, 0xFFFF, 0xFFFF, 0, 0]
    assert c.fb[1:5, 3].tolist() == [0xFFFF] * 4 and not c.fb[0].any() and not c.fb[5].any()


def test_antialiased_disc_area_equals_pi_r_squared():
    c = canvas(60, 60)
    c.fill_ellipse(30, 30, 20, 20, colors.WHITE, aa=True)
    g = ((c.fb >> 5) & 0x3F).astype(float) / 63
    assert g.sum() == pytest.approx(math.pi * 400, rel=0.003)


def test_stroke_width_butt_and_square_caps():
    c = canvas()
    c.polyline([(10, 10), (30, 10)], 1, width=4)
    assert lit(c) == {(x, y) for x in range(10, 30) for y in range(8, 12)}
    s = canvas()
    s.polyline([(10, 10), (30, 10)], 1, width=4, cap="square")
    assert lit(s) == {(x, y) for x in range(8, 32) for y in range(8, 12)}


def test_miter_fills_the_outer_corner_bevel_cuts_it():
    pts = [(10, 10), (30, 10), (30, 30)]
    m, b, r = canvas(), canvas(), canvas()
    m.polyline(pts, 1, width=4, join="miter")
    b.polyline(pts, 1, width=4, join="bevel")
    r.polyline(pts, 1, width=4, join="round")
    assert m.fb[8, 31] == 1 and b.fb[8, 31] == 0       # outer corner (32, 8): in the miter only
    assert lit(b) < lit(r) < lit(m)
    assert m.fb[12, 27] == 0                            # inside of the turn stays empty


def test_thin_polyline_is_bresenham_segments():
    a, b = canvas(), canvas()
    a.polyline([(1, 1), (20, 5), (3, 30)], 1)
    b.line(1, 1, 20, 5, 1)
    b.line(20, 5, 3, 30, 1)
    assert np.array_equal(a.fb, b.fb)


def test_midpoint_ellipse_by_hand_and_close_to_the_curve():
    # rx=2, ry=1: region 1 gives (0,1), (1,1); region 2 starts at d=25 and gives (2,0)
    assert midpoint_ellipse_quadrant(2, 1).T.tolist() == [[0, 1], [1, 1], [2, 0]]
    for rx, ry in [(30, 10), (7, 19), (15, 15)]:
        x, y = midpoint_ellipse_quadrant(rx, ry)
        err = np.abs(np.sqrt((x / rx) ** 2 + (y / ry) ** 2) - 1) * min(rx, ry)
        assert err.max() < 1.0
        assert set(zip(x.tolist()[1:], y.tolist()[1:])) and y.max() == ry and x.max() == rx


def test_filled_ellipse_holds_its_outline():
    o, f = canvas(80, 40), canvas(80, 40)
    o.ellipse(40, 20, 30, 12, 1)
    f.fill_ellipse(40, 20, 30, 12, 1)
    assert lit(o) <= lit(f)
    assert len(lit(f)) == pytest.approx(math.pi * 30.5 * 12.5, rel=0.05)


def test_thin_arc_is_the_circle_within_its_angles():
    full, arc = canvas(), canvas()
    full.circle(20, 20, 15, 1)
    arc.arc(20, 20, 15, 180, 270, 1)     # 9 o'clock clockwise to 12 o'clock: upper-left quarter
    pts = lit(arc)
    assert pts < lit(full)
    assert all(x <= 20 and y <= 20 for x, y in pts) and (5, 20) in pts and (20, 5) in pts


def test_thick_arc_stays_in_its_annulus():
    c = canvas(60, 60)
    c.arc(30, 30, 20, 0, 90, 1, width=6)
    for x, y in lit(c):
        assert 16.5 <= math.hypot(x - 30, y - 30) <= 23.5 and x >= 29 and y >= 29


def test_bezier_midpoint_by_hand():
    # control polygon 20 + 40 + 20 = 80 px long: 40 chords, t = 0.5 is point 20
    p = bezier_points(np.array([(0.0, 0.0), (0.0, 20.0), (40.0, 20.0), (40.0, 0.0)]))
    assert len(p) == 41 and p[20].tolist() == pytest.approx([(0 + 3 * 0 + 3 * 40 + 40) / 8, (0 + 60 + 60 + 0) / 8])
    assert p[0].tolist() == [0, 0] and p[-1].tolist() == [40, 0]
    with pytest.raises(ValueError):
        bezier_points(np.zeros((5, 2)))


def test_path_of_lines_fills_like_the_polygon():
    a, b = canvas(), canvas()
    path = Path().move_to(*CONCAVE[0])
    for p in CONCAVE[1:]:
        path.line_to(*p)
    a.fill_path(path.close(), 1, rule="evenodd")
    b.fill_polygon(CONCAVE, 1)
    assert np.array_equal(a.fb, b.fb)
    with pytest.raises(ValueError):
        Path().line_to(1, 2)


def test_flood_fill_4_and_8_connected_through_a_diagonal_wall():
    def board():
        c = canvas(5, 5)
        for i in range(5):
            c.pixel(i, i, 9)
        return c
    four, eight = board(), board()
    four.flood_fill(4, 0, 1, connectivity=4)
    eight.flood_fill(4, 0, 1, connectivity=8)
    assert {(x, y) for x, y in lit(four) if four.fb[y, x] == 1} == {(x, y) for x in range(5) for y in range(5) if x > y}
    assert np.count_nonzero(eight.fb == 1) == 20


def test_flood_fill_stays_inside_the_clip_and_its_region():
    c = canvas(60, 60)
    c.circle(30, 30, 20, 7)
    c.set_clip(0, 0, 60, 30)
    c.flood_fill(30, 25, 1)
    ys, xs = np.nonzero(c.fb == 1)
    assert ys.max() == 29 and np.all(np.hypot(xs - 30, ys - 30) < 20)
    assert c.fb[30, 30] == 0 and c.fb[2, 2] == 0


def test_blit_clips_and_keys():
    src = np.arange(1, 101, dtype=np.uint16).reshape(10, 10)
    c = canvas(20, 20)
    c.blit(src, -3, 15)
    want = np.zeros((20, 20), np.uint16)
    want[15:20, 0:7] = src[0:5, 3:10]
    assert np.array_equal(c.fb, want)
    k = canvas(20, 20, fill=5)
    k.blit(src, 0, 0, key=1)
    assert k.fb[0, 0] == 5 and k.fb[0, 1] == 2


def test_alpha_blend_by_hand():
    c = canvas(4, 4, fill=colors.BLUE)
    rgba = np.zeros((2, 2, 4), np.uint8)
    rgba[..., 0] = 255
    rgba[..., 3] = [[128, 0], [255, 64]]
    c.blit_rgba(rgba, 1, 1)
    half = (16 << 11) | 15    # red 31*128/255 -> 16, blue 31*127/255 -> 15 (rounded)
    assert c.fb[1, 1] == half and c.fb[1, 2] == colors.BLUE and c.fb[2, 1] == colors.RED
    img = Image.new("RGBA", (3, 2), (0, 255, 0, 255))
    s = Sprite.from_rgba(img)
    assert s.pixels.tolist() == [[colors.GREEN] * 3] * 2 and s.width == 3 and s.height == 2


COORD = st.integers(-200, 200)
PT = st.tuples(st.floats(-300, 300), st.floats(-300, 300))
OPS = st.one_of(
    st.tuples(st.just("fill_polygon"), st.lists(PT, min_size=3, max_size=9), st.sampled_from(["evenodd", "nonzero"]),
              st.booleans()),
    st.tuples(st.just("polyline"), st.lists(PT, min_size=1, max_size=6), st.floats(0.5, 30), st.booleans(),
              st.sampled_from(["miter", "round", "bevel"])),
    st.tuples(st.just("ellipse"), COORD, COORD, st.integers(0, 150), st.integers(0, 150)),
    st.tuples(st.just("fill_ellipse"), COORD, COORD, st.integers(0, 150), st.integers(0, 150)),
    st.tuples(st.just("arc"), COORD, COORD, st.integers(0, 150), st.floats(-720, 720), st.floats(-720, 720),
              st.sampled_from([1, 5]), st.booleans(), st.sampled_from(["butt", "round"])),
    st.tuples(st.just("aa_line"), PT, PT, st.floats(0.5, 12)),
    st.tuples(st.just("bezier"), st.lists(PT, min_size=4, max_size=4), st.floats(1, 6), st.booleans()),
    st.tuples(st.just("aa_ellipse"), COORD, COORD, st.floats(0, 150), st.floats(0, 150)),
    st.tuples(st.just("flood_fill"), COORD, COORD),
    st.tuples(st.just("blit"), COORD, COORD, st.integers(1, 60), st.integers(1, 60)),
)


@given(st.lists(OPS, min_size=1, max_size=5), st.tuples(st.integers(-10, 50), st.integers(-10, 40),
                                                        st.integers(0, 60), st.integers(0, 50)))
def test_no_write_outside_the_clip_and_dirty_covers_every_change(ops, clip):
    c = canvas(48, 36, fill=0x1234)
    c.set_clip(*clip)
    for name, *a in ops:
        if name == "fill_polygon":
            c.fill_polygon(a[0], 0xFFFF, rule=a[1], aa=a[2])
        elif name == "polyline":
            c.polyline(a[0], 0xFFFF, width=a[1], aa=a[2], join=a[3])
        elif name == "arc":
            c.arc(*a[:5], 0xFFFF, width=a[5], aa=a[6], cap=a[7])
        elif name == "aa_line":
            c.aa_line(*a[0], *a[1], 0xFFFF, width=a[2])
        elif name == "bezier":
            c.bezier(a[0], 0xFFFF, width=a[1], aa=a[2])
        elif name == "aa_ellipse":
            c.fill_ellipse(*a, 0xFFFF, aa=True)
        elif name == "blit":
            c.blit(np.full((a[3], a[2]), 0xFFFF, np.uint16), a[0], a[1])
        else:
            getattr(c, name)(*a, 0xFFFF)
    changed = c.fb != 0x1234
    k = c.clip
    inside = np.zeros_like(changed)
    inside[k.y:k.bottom, k.x:k.right] = True
    assert not (changed & ~inside).any()
    covered = np.zeros_like(changed)
    for r in c.dirty.rects:
        covered[r.y:r.bottom, r.x:r.right] = True
    assert not (changed & ~covered).any()
