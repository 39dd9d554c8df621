"""draw2d's core: colours, clip, dirty rectangles, rectangles, rounded rectangles, lines, circles, text.

Expected pixels come from hand computation or from an independent reference (exact rational
rounding with fractions); the property tests draw random shapes, far off-screen ones included,
and check that no pixel outside the clip ever changes and that every change is inside the
reported dirty rectangles.
"""
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import tinygl
from tinygl.draw2d import Canvas, DirtyRegion, Font, Rect, colors, rgb
from tinygl.draw2d.raster import midpoint_circle_octant


def canvas(w=32, h=24, fill=0):
    return Canvas(np.full((h, w), fill, np.uint16))


def lit(c, color=None):
    """Set of (x, y) pixels that are not 0 (or equal ``color``)."""
    m = c.fb != 0 if color is None else c.fb == color
    ys, xs = np.nonzero(m)
    return set(zip(xs.tolist(), ys.tolist()))


def test_rgb_rounds_each_channel_to_nearest():
    assert rgb(255, 255, 255) == 0xFFFF and rgb(0, 0, 0) == 0
    # 128 * 31 / 255 = 15.56 -> 16; 128 * 63 / 255 = 31.62 -> 32
    assert rgb(128, 128, 128) == (16 << 11) | (32 << 5) | 16
    # 4 * 31 / 255 = 0.486 -> 0; 5 * 31 / 255 = 0.608 -> 1
    assert rgb(4, 0, 0) == 0 and rgb(5, 0, 0) == 1 << 11
    with pytest.raises(ValueError):
        rgb(256, 0, 0)


def test_bad_arguments_raise_clear_errors():
    c = canvas()
    with pytest.raises(ValueError):
        c.line(0, 0, float("nan"), 3, 1)
    with pytest.raises(ValueError):
        c.fill_rect(0, 0, 1e30, 3, 1)
    with pytest.raises(ValueError):
        c.fill_rect(0, 0, 3, 3, 0x10000)
    with pytest.raises(TypeError):
        c.fill_rect(0, 0, 3, 3, "red")
    with pytest.raises(ValueError):
        c.text(0, 0, "x", 1, font="nope")
    with pytest.raises(ValueError):
        c.text(0, 0, "x", 1, align="middle")
    with pytest.raises(TypeError):
        Canvas(np.zeros((4, 4), np.uint8))
    assert not c.fb.any()


def test_canvas_of_a_context_draws_into_its_framebuffer():
    gl = tinygl.create_context(40, 30)
    c = Canvas(gl)
    c.fill_rect(1, 2, 3, 4, colors.RED)
    fb = tinygl.framebuffer(gl)
    assert c.fb is fb and np.count_nonzero(fb == colors.RED) == 12 and fb[2, 1] == colors.RED


def test_fill_rect_clip_and_dirty():
    c = canvas()
    c.set_clip(4, 4, 10, 10)
    r = c.fill_rect(-5, 0, 12, 100, 7)
    assert r == Rect(4, 4, 3, 10)
    assert lit(c) == {(x, y) for x in range(4, 7) for y in range(4, 14)}
    assert c.take_dirty() == [Rect(4, 4, 3, 10)] and not c.dirty
    with c.clipped(0, 0, 5, 5) as inner:
        assert inner == Rect(4, 4, 1, 1)
    assert c.clip == Rect(4, 4, 10, 10)
    c.set_clip()
    assert c.clip == Rect(0, 0, 32, 24)


def test_rect_outline_is_inside_the_rectangle():
    c = canvas()
    c.rect(2, 3, 6, 5, 1, width=2)
    want = {(x, y) for x in range(2, 8) for y in range(3, 8)} - {(x, y) for x in range(4, 6) for y in range(5, 6)}
    assert lit(c) == want


def test_dirty_region_merges_overlaps_and_caps_its_length():
    d = DirtyRegion()
    d.add(Rect(0, 0, 10, 10))
    d.add(Rect(5, 0, 10, 10))          # union 15x10 = 150 <= 100 + 100 - 50: merged
    assert d.rects == [Rect(0, 0, 15, 10)]
    d.add(Rect(100, 100, 2, 2))        # far away: kept apart
    assert len(d) == 2
    for i in range(40):
        d.add(Rect(3 * i, 50, 1, 1))
    assert len(d) <= 16
    covered = np.zeros((200, 200), bool)
    for r in d.rects:
        covered[r.y:r.bottom, r.x:r.right] = True
    assert all(covered[50, 3 * i] for i in range(40)) and covered[100, 100] and covered[9, 14]


def bresenham_reference(x0, y0, x1, y1):
    """Pixels of the line by exact rational rounding: minor = round(k * m / n), halves away from the start."""
    dx, dy = x1 - x0, y1 - y0
    n = max(abs(dx), abs(dy))
    if n == 0:
        return [(x0, y0)]
    out = []
    for k in range(n + 1):
        t = Fraction(k, n)
        fx, fy = t * abs(dx), t * abs(dy)
        rx, ry = int(fx + Fraction(1, 2)), int(fy + Fraction(1, 2))   # floor(v + 1/2)
        out.append((x0 + (rx if dx >= 0 else -rx), y0 + (ry if dy >= 0 else -ry)))
    return out


def test_line_known_pixels():
    c = canvas()
    c.line(0, 0, 5, 2, 1)   # true y = 0.4 k: 0, 0.4, 0.8, 1.2, 1.6, 2.0
    assert lit(c) == {(0, 0), (1, 0), (2, 1), (3, 1), (4, 2), (5, 2)}


@pytest.mark.parametrize("end", [(9, 3), (3, 9), (-3, 9), (-9, 3), (-9, -3), (-3, -9), (3, -9), (9, -3),
                                 (8, 8), (-8, 8), (0, 7), (7, 0), (0, -7), (-7, 0), (0, 0), (8, 4)])
def test_line_every_octant_matches_exact_rounding(end):
    c = canvas(40, 40)
    c.line(20, 20, 20 + end[0], 20 + end[1], 1)
    assert lit(c) == set(bresenham_reference(20, 20, 20 + end[0], 20 + end[1]))


def test_long_offscreen_line_is_clipped_exactly():
    """A line thousands of pixels long drawn on a small canvas = the same line on a big one, cropped."""
    big = Canvas(np.zeros((4000, 4000), np.uint16))
    small = Canvas(np.zeros((4000, 4000), np.uint16))
    small.set_clip(1900, 1980, 50, 30)
    for a in [(0, 0, 3850, 3990), (3999, 17, -149, 3973), (1000, 3999, 2850, -9)]:   # through (1925, 1995)
        big.line(*a, 1)
        small.line(*a, 1)
    crop = np.zeros_like(big.fb)
    crop[1980:2010, 1900:1950] = big.fb[1980:2010, 1900:1950]
    assert crop.any() and np.array_equal(small.fb, crop)
    far = canvas()
    far.line(-(1 << 23), -5, 1 << 23, 30, 1)   # 16 million steps, a handful visible: no hang
    assert sorted(x for x, _ in lit(far)) == list(range(32))


def test_midpoint_circle_radius_3_by_hand():
    # x=0 y=3 d=-2 -> d<0: d=1, x=1 -> (1,3); d>=0: d=1+2(1-3)+5=2, y=2, x=2 -> (2,2); x>y stops
    assert midpoint_circle_octant(3).T.tolist() == [[0, 3], [1, 3], [2, 2]]


def test_filled_circle_rows_span_its_outline():
    o, f = canvas(40, 40), canvas(40, 40)
    o.circle(20, 20, 9, 1)
    f.fill_circle(20, 20, 9, 1)
    ring, disc = lit(o), lit(f)
    assert ring <= disc
    for y in range(11, 30):
        xs = sorted(x for x, yy in ring if yy == y)
        assert {x for x, yy in disc if yy == y} == set(range(xs[0], xs[-1] + 1))
    assert len(disc) == pytest.approx(np.pi * 9.5 ** 2, rel=0.05)


def test_round_rect_fill_and_outline_agree():
    o, f = canvas(40, 30), canvas(40, 30)
    o.round_rect(3, 2, 30, 20, 6, 1)
    f.fill_round_rect(3, 2, 30, 20, 6, 1)
    ring, body = lit(o), lit(f)
    assert ring <= body
    ys = [y for _, y in body]
    assert min(ys) == 2 and max(ys) == 21
    xs = [x for x, _ in body]
    assert min(xs) == 3 and max(xs) == 32
    assert (3, 2) not in body and (9, 2) in body and (3, 8) in body     # corner cut, edges straight
    for y in range(2, 22):
        row = sorted(x for x, yy in ring if yy == y)
        assert {x for x, yy in body if yy == y} == set(range(row[0], row[-1] + 1))
    sq = canvas(40, 30)
    sq.fill_round_rect(3, 2, 30, 20, 0, 1)
    assert lit(sq) == {(x, y) for x in range(3, 33) for y in range(2, 22)}


def test_text_alignment_and_measure():
    c = canvas(120, 40)
    font = c.font("small")
    w = font.measure("Hi!")
    assert w == sum(int(font.table[font.index[ch], 3]) for ch in "Hi!") and w > 0
    box = c.text_box(60, 20, "Hi!", font="small", align="center", valign="middle")
    assert box == Rect(60 - w // 2, 20 - font.height // 2, w, font.height)
    ink = c.text(60, 20, "Hi!", colors.WHITE, font="small", align="center", valign="middle")
    xs, ys = [x for x, _ in lit(c)], [y for _, y in lit(c)]
    assert ink == Rect(min(xs), min(ys), max(xs) - min(xs) + 1, max(ys) - min(ys) + 1)
    assert ink.intersect(box) == ink
    right = canvas(120, 40)
    r = right.text_box(100, 30, "Hi!", font="small", align="right", valign="baseline")
    right.text(100, 30, "Hi!", colors.WHITE, font="small", align="right", valign="baseline")
    assert r.right == 100 and r.y == 30 - font.ascent
    assert np.array_equal(np.roll(np.roll(c.fb, 100 - box.right, axis=1), r.y - box.y, axis=0), right.fb)


def test_text_sizes_differ_and_unknown_characters_show_as_question_marks():
    c = canvas()
    small, large = c.font("small"), c.font("large")
    assert small.height < c.font("medium").height < large.height
    assert small.measure("\u2603") == small.measure("?")
    assert c.text_size("ab\nabc", "small") == (small.measure("abc"), 2 * small.height)


def test_truetype_font_renders_like_the_builtin_it_was_made_from():
    """The built-in 'small' font was generated from DejaVu Sans at 11 px by the same code."""
    path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
    pytest.importorskip("PIL.ImageFont")
    import os
    if not os.path.exists(path):
        pytest.skip("DejaVu Sans not installed")
    f = Font.from_truetype(path, 11)
    assert f.height == Canvas.font("small").height
    a, b = canvas(100, 20), canvas(100, 20)
    a.text(2, 2, "Gauge 42", colors.WHITE, font=f)
    b.text(2, 2, "Gauge 42", colors.WHITE, font="small")
    assert a.fb.any() and np.array_equal(a.fb, b.fb)


def test_text_blends_coverage_over_the_background():
    c = canvas(60, 30, fill=colors.BLUE)
    c.text(2, 2, "O", colors.RED, font="large")
    vals = set(np.unique(c.fb).tolist())
    assert colors.RED in vals and colors.BLUE in vals and len(vals) > 3   # antialiased edge shades
    assert all((v & 0x07E0) == 0 for v in vals)      # red over blue never makes green


COORD = st.integers(-300, 300)
FAR = st.one_of(COORD, st.integers(-(1 << 22), 1 << 22))
OPS = st.one_of(
    st.tuples(st.just("fill_rect"), COORD, COORD, COORD, COORD),
    st.tuples(st.just("rect"), COORD, COORD, COORD, COORD),
    st.tuples(st.just("fill_round_rect"), COORD, COORD, COORD, COORD, st.integers(0, 50)),
    st.tuples(st.just("round_rect"), COORD, COORD, COORD, COORD, st.integers(0, 50)),
    st.tuples(st.just("line"), FAR, FAR, FAR, FAR),
    st.tuples(st.just("circle"), COORD, COORD, st.integers(0, 200)),
    st.tuples(st.just("fill_circle"), COORD, COORD, st.integers(0, 200)),
    st.tuples(st.just("text"), COORD, COORD, st.text(max_size=12), st.sampled_from(["small", "large"])),
)


@given(st.lists(OPS, min_size=1, max_size=8), st.tuples(st.integers(-10, 50), st.integers(-10, 40),
                                                        st.integers(0, 60), st.integers(0, 50)))
def test_no_write_outside_the_clip_and_dirty_covers_every_change(ops, clip):
    c = canvas(48, 36, fill=0x1234)
    c.set_clip(*clip)
    for op in ops:
        name, *args = op
        if name == "text":
            c.text(args[0], args[1], args[2], 0xFFFF, font=args[3])
        else:
            getattr(c, name)(*args, 0xFFFF)
    changed = c.fb != 0x1234
    allowed = np.zeros_like(changed)
    k = c.clip
    allowed[k.y:k.bottom, k.x:k.right] = True
    assert not (changed & ~allowed).any()
    covered = np.zeros_like(changed)
    for r in c.dirty.rects:
        assert not r.intersect(k).empty and r.intersect(k) == r
        covered[r.y:r.bottom, r.x:r.right] = True
    assert not (changed & ~covered).any()
