"""Per-fragment operations and clear against hand formulas: depth funcs, blending, dither, colour mask, order."""
from __future__ import annotations

import itertools

import numpy as np
import pytest

from tinygl.core import enums as E
from tinygl.gl.framebuffer import Framebuffer
from tinygl.pipeline.ops import BAYER4, clear, dither_threshold, write_fragments
from tinygl.pipeline.raster import Fragments
from tinygl.core.state import RenderState

W, H = 8, 6


def frags(xs, ys, depths=None) -> Fragments:
    m = len(xs)
    d = np.zeros(m) if depths is None else depths
    return Fragments(np.asarray(xs, np.int32), np.asarray(ys, np.int32), np.asarray(d, np.uint16),
                     np.zeros(m, np.int32), np.tile([1.0, 0, 0], (m, 1)), np.zeros(m), np.ones(m),
                     np.ones(m, bool))


def st(**kw) -> RenderState:
    kw.setdefault("viewport", (0, 0, W, H))
    kw.setdefault("dither", False)
    return RenderState(**kw)


def rgb565(r5, g6, b5) -> int:
    return (r5 << 11) | (g6 << 5) | b5


def exact565(r8, g8, b8) -> int:
    """Hand formula for exact rounding of 8-bit channels: round(v * (2**n - 1) / 255)."""
    return rgb565(int(np.floor(r8 * 31 / 255 + 0.5)), int(np.floor(g8 * 63 / 255 + 0.5)),
                  int(np.floor(b8 * 31 / 255 + 0.5)))


def test_window_y_maps_to_row_h_minus_1_minus_y():
    fb = Framebuffer(W, H)
    write_fragments(fb, frags([2], [0]), np.array([[1.0, 1.0, 1.0, 1.0]]), None, st())
    assert fb.color[H - 1, 2] == 0xFFFF and fb.color.sum() == 0xFFFF


# incoming vs stored: less, equal, greater
DEPTH_TABLE = {
    E.NEVER: (False, False, False), E.LESS: (True, False, False), E.EQUAL: (False, True, False),
    E.LEQUAL: (True, True, False), E.GREATER: (False, False, True), E.NOTEQUAL: (True, False, True),
    E.GEQUAL: (False, True, True), E.ALWAYS: (True, True, True),
}


@pytest.mark.parametrize("func", list(DEPTH_TABLE))
def test_depth_funcs(func):
    fb = Framebuffer(W, H)
    fb.depth[:] = 1000
    write_fragments(fb, frags([0, 1, 2], [0, 0, 0], [999, 1000, 1001]), np.ones((3, 4)), None,
                    st(depth_test=True, depth_func=func))
    passed = tuple(bool(fb.color[H - 1, i]) for i in range(3))
    assert passed == DEPTH_TABLE[func]
    expected_depth = [d if p else 1000 for d, p in zip([999, 1000, 1001], passed)]
    assert fb.depth[H - 1, :3].tolist() == expected_depth


def test_depth_mask_and_disabled_depth_test():
    fb = Framebuffer(W, H)
    fb.depth[:] = 1000
    write_fragments(fb, frags([0], [0], [5]), np.ones((1, 4)), None, st(depth_test=True, depth_mask=False))
    assert fb.color[H - 1, 0] == 0xFFFF and fb.depth[H - 1, 0] == 1000
    # Depth test disabled: every fragment passes and the depth buffer is not written (ES 2.0 4.1.5).
    write_fragments(fb, frags([1], [0], [60000]), np.ones((1, 4)), None, st(depth_test=False))
    assert fb.color[H - 1, 1] == 0xFFFF and fb.depth[H - 1, 1] == 1000


def test_fragments_processed_in_order():
    fb = Framebuffer(W, H)
    colors = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1]], np.float64)
    write_fragments(fb, frags([3, 3, 3], [2, 2, 2], [500, 400, 450]), colors, None,
                    st(depth_test=True, depth_func=E.LESS))
    # 500 passes (red), 400 passes (green), 450 fails against 400.
    assert fb.color[H - 1 - 2, 3] == rgb565(0, 63, 0) and fb.depth[H - 1 - 2, 3] == 400
    write_fragments(fb, frags([4, 4], [2, 2]), colors[:2], None, st())
    assert fb.color[H - 1 - 2, 4] == rgb565(0, 63, 0)  # last write wins


def test_discard_scissor_and_out_of_bounds_fragments():
    fb = Framebuffer(W, H)
    xs, ys = [0, 1, 2, 7, -1, 8, 3], [0, 0, 0, 5, 0, 0, 6]
    write_fragments(fb, frags(xs, ys), np.ones((7, 4)), np.array([True, False, True, True, True, True, True]),
                    st(scissor_test=True, scissor_box=(0, 0, 2, 6)))
    assert fb.color[H - 1, 0] == 0xFFFF  # kept, inside the scissor box
    assert fb.color[H - 1, 1] == 0  # discarded
    assert fb.color[H - 1, 2] == 0  # outside the scissor box
    assert np.count_nonzero(fb.color) == 1  # (7, 5) outside the box; (-1, 0), (8, 0), (3, 6) outside the buffer


def test_source_colour_clamped_and_rounded_to_8_bits_then_exact_565():
    fb = Framebuffer(W, H)
    c = np.array([[0.2, 0.4, 0.6, 1.0], [1.7, -0.3, np.nan, 1.0], [0.5, 0.5, 0.5, 1.0]])
    write_fragments(fb, frags([0, 1, 2], [0, 0, 0]), c, None, st())
    # 0.2, 0.4, 0.6 -> 51, 102, 153 -> r5 = round(51*31/255) = 6, g6 = round(102*63/255) = 25, b5 = 19.
    assert fb.color[H - 1, 0] == rgb565(6, 25, 19)
    assert fb.color[H - 1, 1] == rgb565(31, 0, 0)  # clamped; NaN reads as 0
    assert fb.color[H - 1, 2] == exact565(128, 128, 128)  # 0.5 * 255 = 127.5 rounds to 128


def _float_factor(f, s, d, c):
    """Blend factor per the ES 2.0 table 4.1, as float RGB (s, d, c are RGBA float arrays; dst alpha = 1)."""
    one = np.ones(3)
    table = {
        E.ZERO: 0 * one, E.ONE: one, E.SRC_COLOR: s[:3], E.ONE_MINUS_SRC_COLOR: 1 - s[:3],
        E.DST_COLOR: d[:3], E.ONE_MINUS_DST_COLOR: 1 - d[:3], E.SRC_ALPHA: s[3] * one,
        E.ONE_MINUS_SRC_ALPHA: (1 - s[3]) * one, E.DST_ALPHA: d[3] * one, E.ONE_MINUS_DST_ALPHA: (1 - d[3]) * one,
        E.CONSTANT_COLOR: c[:3], E.ONE_MINUS_CONSTANT_COLOR: 1 - c[:3], E.CONSTANT_ALPHA: c[3] * one,
        E.ONE_MINUS_CONSTANT_ALPHA: (1 - c[3]) * one, E.SRC_ALPHA_SATURATE: min(s[3], 1 - d[3]) * one,
    }
    return table[f]


SRC_FACTORS = [E.ZERO, E.ONE, E.SRC_COLOR, E.ONE_MINUS_SRC_COLOR, E.DST_COLOR, E.ONE_MINUS_DST_COLOR,
               E.SRC_ALPHA, E.ONE_MINUS_SRC_ALPHA, E.DST_ALPHA, E.ONE_MINUS_DST_ALPHA, E.CONSTANT_COLOR,
               E.ONE_MINUS_CONSTANT_COLOR, E.CONSTANT_ALPHA, E.ONE_MINUS_CONSTANT_ALPHA, E.SRC_ALPHA_SATURATE]
DST_FACTORS = SRC_FACTORS[:-1]
EQUATIONS = [E.FUNC_ADD, E.FUNC_SUBTRACT, E.FUNC_REVERSE_SUBTRACT]


@pytest.mark.parametrize("eq", EQUATIONS)
def test_blending_every_factor_pair_matches_the_float_formula(eq):
    rng = np.random.default_rng(eq)
    dst565 = rng.integers(0, 65536, W * H, dtype=np.uint16)
    # Destination expanded by bit replication, source and constant quantized to 8 bits, all as floats.
    r5, g6, b5 = dst565 >> 11, (dst565 >> 5) & 63, dst565 & 31
    dst8 = np.stack([(r5 << 3) | (r5 >> 2), (g6 << 2) | (g6 >> 4), (b5 << 3) | (b5 >> 2)], 1).astype(float)
    src = rng.uniform(-0.1, 1.1, (W * H, 4))
    const = (0.3, 0.65, 0.9, 0.45)
    c8 = np.floor(np.array(const) * 255 + 0.5) / 255
    xs, ys = np.arange(W * H) % W, np.arange(W * H) // W
    for fs, fd in itertools.product(SRC_FACTORS, DST_FACTORS):
        fb = Framebuffer(W, H)
        fb.color[H - 1 - ys, xs] = dst565
        write_fragments(fb, frags(xs, ys), src, None,
                        st(blend=True, blend_src_rgb=fs, blend_dst_rgb=fd, blend_src_alpha=E.ONE,
                           blend_dst_alpha=E.ZERO, blend_equation_rgb=eq, blend_color=const))
        for i in range(0, W * H, 7):
            s = np.floor(np.clip(src[i], 0, 1) * 255 + 0.5) / 255
            d = np.append(dst8[i] / 255, 1.0)
            S, D = s[:3] * _float_factor(fs, s, d, c8), d[:3] * _float_factor(fd, s, d, c8)
            out = {E.FUNC_ADD: S + D, E.FUNC_SUBTRACT: S - D, E.FUNC_REVERSE_SUBTRACT: D - S}[eq]
            o8 = np.floor(np.clip(out, 0, 1) * 255 + 0.5).astype(int)
            assert fb.color[H - 1 - ys[i], xs[i]] == exact565(*o8), (fs, fd, i)


def test_alpha_blending_hand_example():
    fb = Framebuffer(W, H)
    fb.color[H - 1, 0] = rgb565(31, 0, 0)  # red, expands to (255, 0, 0)
    write_fragments(fb, frags([0], [0]), np.array([[0.0, 1.0, 0.0, 0.5]]), None,
                    st(blend=True, blend_src_rgb=E.SRC_ALPHA, blend_dst_rgb=E.ONE_MINUS_SRC_ALPHA))
    # alpha 0.5 -> 128/255: r = 255 * 127/255 = 127 -> r5 = round(127*31/255) = 15; g = 128 -> g6 = 32.
    assert fb.color[H - 1, 0] == rgb565(15, 32, 0)


def test_dither_is_a_stateless_4x4_bayer_pattern():
    fb = Framebuffer(16, 8)
    s = RenderState(viewport=(0, 0, 16, 8), dither=True)
    clear(fb, s, (128 / 255, 0.0, 1.0, 1.0), None)
    r5 = (fb.color >> 11).astype(int)
    win = r5[::-1]  # window rows, y = 0 first
    # 128 * 31 / 255 = 15.56: each pixel gets 15 or 16; 16 where the Bayer entry b >= 7, i.e. 9 of 16 cells.
    assert set(np.unique(r5)) == {15, 16}
    np.testing.assert_array_equal(win[:4, :4] == 16, BAYER4 >= 7)
    np.testing.assert_array_equal(win, np.tile(win[:4, :4], (2, 4)))  # depends on (x & 3, y & 3) only
    assert win[0, 0] == 15 and win[0, 1] == 16  # b = 0 and b = 8
    assert ((fb.color & 31) == 31).all() and (((fb.color >> 5) & 63) == 0).all()  # 0 and 255 stay exact
    fb2 = Framebuffer(16, 8)
    clear(fb2, s, (128 / 255, 0.0, 1.0, 1.0), None)
    np.testing.assert_array_equal(fb.color, fb2.color)


def test_dither_threshold_is_the_bayer_tables_entry():
    # dither_threshold builds the entry from bits; the table is BAYER4 as written, (2b + 1) * 255 // 32 by hand
    for y in range(-8, 9):
        for x in range(-8, 9):
            assert dither_threshold(x, y, True) == (2 * BAYER4[y & 3, x & 3] + 1) * 255 // 32
            assert dither_threshold(x, y, False) == 127
    assert [dither_threshold(x, 0, True) for x in range(4)] == [7, 135, 39, 167]


def test_dither_on_fragments_matches_dithered_clear():
    fb, fb2 = Framebuffer(W, H), Framebuffer(W, H)
    s = st(dither=True)
    clear(fb, s, (0.3, 0.55, 0.8, 1.0), None)
    xs, ys = np.arange(W * H) % W, np.arange(W * H) // W
    write_fragments(fb2, frags(xs, ys), np.tile([0.3, 0.55, 0.8, 1.0], (W * H, 1)), None, s)
    np.testing.assert_array_equal(fb.color, fb2.color)
    assert len(np.unique(fb.color)) > 1


@pytest.mark.parametrize("mask, keep", [
    ((True, False, False, True), 0x07FF), ((False, True, False, True), 0xF81F), ((False, False, True, True), 0xFFE0),
    ((False, False, False, False), 0xFFFF), ((True, True, True, False), 0x0000),
])
def test_colour_mask_keeps_masked_channels_bits(mask, keep):
    old = rgb565(21, 42, 11)
    fb = Framebuffer(W, H)
    fb.color[:] = old
    fb.depth[:] = 5000
    write_fragments(fb, frags([0], [0], [7]), np.array([[1.0, 1.0, 1.0, 1.0]]), None,
                    st(color_mask=mask, depth_test=True))
    assert fb.color[H - 1, 0] == (old & keep) | (0xFFFF & ~keep)
    assert fb.depth[H - 1, 0] == 7  # the depth write does not depend on the colour mask


def test_clear_honours_scissor_colour_mask_and_depth_mask():
    fb = Framebuffer(W, H)
    fb.color[:] = rgb565(1, 2, 3)
    s = st(scissor_test=True, scissor_box=(2, 1, 3, 2), color_mask=(True, False, True, True))
    clear(fb, s, (1.0, 1.0, 1.0, 1.0), 0.25)
    inside = np.zeros((H, W), bool)
    inside[H - 1 - 2:H - 1, 2:5] = True  # window rows 1..2 -> rows H-2, H-3
    assert (fb.color[inside] == rgb565(31, 2, 31)).all()
    assert (fb.color[~inside] == rgb565(1, 2, 3)).all()
    assert (fb.depth[inside] == 16384).all() and (fb.depth[~inside] == 65535).all()
    clear(fb, st(depth_mask=False), None, 0.0)
    assert (fb.depth[inside] == 16384).all()
    clear(fb, st(), (0.0, 0.0, 0.0, 0.0), 0.0)
    assert (fb.color == 0).all() and (fb.depth == 0).all()


def test_bad_shapes_raise():
    fb = Framebuffer(W, H)
    with pytest.raises(ValueError):
        write_fragments(fb, frags([0, 1], [0, 0]), np.ones((3, 4)), None, st())
    with pytest.raises(ValueError):
        write_fragments(fb, frags([0, 1], [0, 0]), np.ones((2, 4)), np.ones(3, bool), st())


def test_div255_is_exact_floor_division_over_its_range():
    from tinygl.pipeline.ops import div255

    n = np.arange(0, 1 << 24, 4093, dtype=np.int64)
    n = np.concatenate([n, np.arange(0, 2 * 255 * 255 + 255), [(1 << 24) - 1]])
    assert all(div255(int(v)) == int(v) // 255 for v in n[::97]) and len(n) > 100000
    assert (((n * 16843010) >> 32) == n // 255).all()


@pytest.mark.parametrize("seed", range(6))
def test_clear_fills_equal_the_clear_kernels(seed):
    """clear fills without dither through the full masks (the colour word, depth, stencil) with numpy; the kernels
    they stand for (_clear_565, _clear_plane) write the same bits, scissored or not."""
    from tinygl.pipeline.ops import _clear_565, _clear_plane

    rng = np.random.default_rng(seed)
    for _ in range(20):
        box = tuple(int(v) for v in rng.integers(-3, 10, 4))
        s = st(scissor_test=bool(rng.integers(2)), scissor_box=box, dither=False)
        rgba = tuple(float(v) for v in rng.choice([-0.5, 0.0, 0.05, 0.3, 0.5, 0.99, 1.0, 2.0], 4))
        depth, stencil = float(rng.choice([0.0, 0.25, 0.7, 1.0])), int(rng.integers(0, 300))
        fast = Framebuffer(W, H, stencil=True)
        kernel = Framebuffer(W, H, stencil=True)
        for fb in (fast, kernel):
            fb.color[:] = rng.integers(0, 1 << 16, (H, W)).astype(np.uint16) if fb is fast else fast.color
            fb.depth[:] = 1234
            fb.stencil[:] = 77
        clear(fast, s, rgba, depth, stencil)
        x0, y0 = (max(box[0], 0), max(box[1], 0)) if s.scissor_test else (0, 0)
        x1 = min(W, box[0] + max(box[2], 0)) if s.scissor_test else W
        y1 = min(H, box[1] + max(box[3], 0)) if s.scissor_test else H
        clip = np.array([x0, y0, max(x1, x0), max(y1, y0)], np.int64)
        rgb8 = np.array([int(min(max(c, 0.0), 1.0) * 255.0 + 0.5) for c in rgba], np.int64)
        _clear_565(kernel.color, clip, rgb8, False, 0xFFFF)
        _clear_plane(kernel.depth, True, clip, int(np.floor(depth * 65535 + 0.5)), 0xFFFF)
        _clear_plane(kernel.stencil, True, clip, stencil & 0xFF, 0xFF)
        np.testing.assert_array_equal(fast.color, kernel.color)
        np.testing.assert_array_equal(fast.depth, kernel.depth)
        np.testing.assert_array_equal(fast.stencil, kernel.stencil)
        assert clip[2] <= clip[0] or clip[3] <= clip[1] or (fast.depth != 1234).any()  # the case wrote something
