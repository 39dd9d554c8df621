"""store_fragment beyond the panel: stencil test and ops (front/back), RGBA images of every colour format
(destination alpha, per-channel mask, quantisation by bit depth), SRC_ALPHA_SATURATE, clears -- hand math."""
from __future__ import annotations

import numpy as np
import pytest

from tinygl.core import enums as E
from tinygl.core.state import RenderState, StencilFace
from tinygl.core.targets import BITS_RGB5_A1, BITS_RGBA4, BITS_RGBA8, ColorImage, Framebuffer, RenderTarget
from tinygl.pipeline.ops import clear, write_fragments
from tinygl.pipeline.raster import Fragments

W, H = 4, 2


def frags(xs, ys, front=True, depths=None) -> Fragments:
    m = len(xs)
    d = np.zeros(m) if depths is None else depths
    return Fragments(np.asarray(xs, np.int32), np.asarray(ys, np.int32), np.asarray(d, np.uint16),
                     np.zeros(m, np.int32), np.tile([1.0, 0, 0], (m, 1)), np.zeros(m), np.ones(m),
                     np.full(m, front, bool))


def st(**kw) -> RenderState:
    return RenderState(viewport=(0, 0, W, H), dither=False, **kw)


def image_target(bits=BITS_RGBA8, depth=False, stencil=False) -> RenderTarget:
    return RenderTarget(W, H, color8=ColorImage(W, H, bits), depth=np.full((H, W), 0xFFFF, np.uint16) if depth else None,
                        stencil=np.zeros((H, W), np.uint8) if stencil else None)


# stored value 5 against ref 5 / 4 / 6 masked: (ref & m) func (stored & m)
STENCIL_TABLE = {E.NEVER: (0, 0, 0), E.LESS: (0, 1, 0), E.EQUAL: (1, 0, 0), E.LEQUAL: (1, 1, 0),
                 E.GREATER: (0, 0, 1), E.NOTEQUAL: (0, 1, 1), E.GEQUAL: (1, 0, 1), E.ALWAYS: (1, 1, 1)}


@pytest.mark.parametrize("func", list(STENCIL_TABLE))
def test_stencil_funcs_compare_ref_with_stored(func):
    passed = []
    for ref in (5, 4, 6):
        t = image_target(stencil=True)
        t.stencil[:] = 5
        write_fragments(t, frags([0], [0]), np.ones((1, 4)), None,
                        st(stencil_test=True, stencil_front=StencilFace(func=func, ref=ref)))
        passed.append(int(t.color8[0, 0, 0] == 255))
    assert tuple(passed) == STENCIL_TABLE[func]


OPS = {E.KEEP: (7, 0, 255), E.ZERO: (0, 0, 0), E.REPLACE: (3, 3, 3), E.INCR: (8, 1, 255), E.DECR: (6, 0, 254),
       E.INVERT: (248, 255, 0), E.INCR_WRAP: (8, 1, 0), E.DECR_WRAP: (6, 255, 254)}


@pytest.mark.parametrize("op", list(OPS))
def test_stencil_ops_saturate_and_wrap(op):
    got = []
    for stored in (7, 0, 255):
        t = image_target(stencil=True)
        t.stencil[:] = stored
        write_fragments(t, frags([1], [1]), np.ones((1, 4)), None,
                        st(stencil_test=True, stencil_front=StencilFace(func=E.ALWAYS, ref=3, zpass=op)))
        got.append(int(t.stencil[1, 1]))
    assert tuple(got) == OPS[op]


def test_stencil_fail_zfail_zpass_and_write_mask_and_back_face():
    t = image_target(depth=True, stencil=True)
    t.depth[:] = 1000
    t.stencil[:] = 0b1010
    front = StencilFace(func=E.EQUAL, ref=0b1010, fail=E.ZERO, zfail=E.INCR, zpass=E.INVERT, write_mask=0x0F)
    back = StencilFace(func=E.NEVER, fail=E.REPLACE, ref=0x77)
    s = st(stencil_test=True, depth_test=True, stencil_front=front, stencil_back=back)
    write_fragments(t, frags([0, 1], [0, 0], depths=[999, 1001]), np.ones((2, 4)), None, s)  # zpass, zfail
    write_fragments(t, frags([2], [0], front=False), np.ones((1, 4)), None, s)  # back face: NEVER -> fail op
    assert t.stencil[0, 0] == 0b0101  # INVERT through mask 0x0F keeps the high nibble (0)
    assert t.stencil[0, 1] == 0b1011  # depth failed: INCR
    assert t.stencil[0, 2] == 0x77 and t.color8[0, 2, 0] == 0  # stencil failed: REPLACE, nothing drawn
    assert t.depth[0, 0] == 999 and t.depth[0, 1] == 1000
    assert t.color8[0, 0, 0] == 255 and t.color8[0, 1, 0] == 0


def test_without_stencil_plane_the_stencil_test_passes():
    t = image_target()
    write_fragments(t, frags([0], [0]), np.ones((1, 4)), None,
                    st(stencil_test=True, stencil_front=StencilFace(func=E.NEVER)))
    assert t.color8[0, 0].tolist() == [255, 255, 255, 255]


def test_rgba8_stores_8_bit_values_exactly_bottom_up():
    t = image_target()
    c = np.array([[1 / 255, 128 / 255, 200 / 255, 37 / 255]])
    write_fragments(t, frags([3], [1]), c, None, RenderState(viewport=(0, 0, W, H), dither=True))
    assert t.color8[1, 3].tolist() == [1, 128, 200, 37]  # row 1 = window y 1; 8 bits are never dithered


@pytest.mark.parametrize("bits, v8, stored", [
    (BITS_RGBA4, 200, 0xCC),   # round(200 * 15 / 255) = 12 -> 0xC replicated
    (BITS_RGB5_A1, 200, 198),  # round(200 * 31 / 255) = 24 -> 24 << 3 | 24 >> 2 = 192 | 6
])
def test_low_bit_formats_quantise_and_replicate(bits, v8, stored):
    t = image_target(bits)
    write_fragments(t, frags([0], [0]), np.array([[v8 / 255, 0, 1, 1]]), None, st())
    assert t.color8[0, 0, 0] == stored and t.color8[0, 0, 2] == 255 and t.color8[0, 0, 3] == 255


def test_rgb5_a1_alpha_is_one_bit():
    t = image_target(BITS_RGB5_A1)
    write_fragments(t, frags([0, 1], [0, 0]), np.array([[0, 0, 0, 0.49], [0, 0, 0, 0.51]]), None, st())
    assert t.color8[0, :2, 3].tolist() == [0, 255]


def test_destination_alpha_blending():
    t = image_target()
    t.color8[0, 0] = [100, 50, 0, 64]
    # src (255, 0, 0, 128) * DST_ALPHA + dst * ONE_MINUS_DST_ALPHA; alpha: ONE, ZERO
    write_fragments(t, frags([0], [0]), np.array([[1.0, 0.0, 0.0, 128 / 255]]), None,
                    st(blend=True, blend_src_rgb=E.DST_ALPHA, blend_dst_rgb=E.ONE_MINUS_DST_ALPHA,
                       blend_src_alpha=E.ONE, blend_dst_alpha=E.ZERO))
    # r = round((255*64 + 100*191) / 255) = round(35420 / 255 = 138.9) = 139; g = round(50*191/255) = round(37.45) = 37
    assert t.color8[0, 0].tolist() == [139, 37, 0, 128]


def test_src_alpha_saturate_uses_destination_alpha_and_one_for_alpha():
    t = image_target()
    t.color8[0, 0] = [0, 0, 0, 200]
    write_fragments(t, frags([0], [0]), np.array([[1.0, 1.0, 1.0, 100 / 255]]), None,
                    st(blend=True, blend_src_rgb=E.SRC_ALPHA_SATURATE, blend_dst_rgb=E.ZERO,
                       blend_src_alpha=E.SRC_ALPHA_SATURATE, blend_dst_alpha=E.ZERO))
    # f = min(100, 255 - 200) = 55 for RGB; alpha factor 1 -> 100
    assert t.color8[0, 0].tolist() == [55, 55, 55, 100]


def test_separate_alpha_equation_and_constant_alpha():
    t = image_target()
    t.color8[0, 0] = [10, 20, 30, 250]
    write_fragments(t, frags([0], [0]), np.array([[0.0, 0.0, 0.0, 100 / 255]]), None,
                    st(blend=True, blend_src_rgb=E.ONE, blend_dst_rgb=E.ONE, blend_src_alpha=E.CONSTANT_ALPHA,
                       blend_dst_alpha=E.ONE, blend_equation_rgb=E.FUNC_ADD,
                       blend_equation_alpha=E.FUNC_REVERSE_SUBTRACT, blend_color=(0, 0, 0, 0.5)))
    # alpha = 250 - round(100 * 128 / 255) = 250 - 50 = 200 (exactly: (250*255 - 100*128)/255 = 199.8 -> 200)
    assert t.color8[0, 0].tolist() == [10, 20, 30, 200]


def test_colour_mask_per_channel_on_images():
    t = image_target()
    t.color8[:] = 7
    write_fragments(t, frags([0], [0]), np.ones((1, 4)), None, st(color_mask=(False, True, False, True)))
    assert t.color8[0, 0].tolist() == [7, 255, 7, 255]


def test_clear_image_stencil_and_depth_with_scissor_and_masks():
    t = image_target(BITS_RGBA4, depth=True, stencil=True)
    s = st(scissor_test=True, scissor_box=(1, 1, 2, 1), stencil_front=StencilFace(write_mask=0xF0))
    clear(t, s, (1.0, 0.5, 0.0, 1.0), 0.5, 0xAB)
    assert t.color8[1, 1].tolist() == [255, 0x88, 0, 255]  # round(127.5 -> 128 * 15 / 255) = 8 -> 0x88
    assert t.color8[1, 0].tolist() == [0, 0, 0, 0] and t.color8[0, 1].tolist() == [0, 0, 0, 0]
    assert t.stencil[1, 1] == 0xA0 and t.stencil[1, 0] == 0 and t.depth[1, 2] == 32768
    assert t.depth[0, 2] == 0xFFFF


def test_panel_stencil_rows_are_top_down():
    fb = Framebuffer(W, H, stencil=True)
    write_fragments(fb, frags([0], [0]), np.ones((1, 4)), None,
                    st(stencil_test=True, stencil_front=StencilFace(zpass=E.INCR)))
    assert fb.stencil[H - 1, 0] == 1 and fb.stencil.sum() == 1
