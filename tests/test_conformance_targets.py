"""Conformance of stencil, destination-alpha blending and framebuffer objects against Mesa's llvmpipe.

- Stencil (``target="stencil"``: tinygl's panel with stencil8, llvmpipe RGB8 + DEPTH24_STENCIL8; the scenes
  use no depth test, so the depth formats' difference cannot matter): every func, op, mask and face,
  drawn as stencil writes then made visible by EQUAL tests -- coverage exact, colour within one RGB565 step.
- Framebuffer objects with RGBA4 / RGB5_A1 / RGB565 colour renderbuffers and DEPTH_COMPONENT16 on both
  sides, blended with every factor pair and equation including the destination-alpha factors: compared
  through readPixels(RGBA, UNSIGNED_BYTE) at the format's bits (each channel's 8-bit read rounded back to
  its n bits), coverage exact. Unblended: within one step of n bits (tinygl rounds the float colour to 8
  bits, then to n bits; llvmpipe rounds once, so a value near a half step may go the other way). Blended
  over such a base: within two steps (that step, plus one more because llvmpipe blends in float and tinygl
  in 8-bit integers before quantising).
"""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, seed, settings
from hypothesis import strategies as st
from reference import scenes as S
from test_conformance import assert_conforms, ref, tiny  # noqa: F401 - ref and tiny are the shared fixtures

from tinygl.core import enums as E

FUNCS = [E.NEVER, E.LESS, E.EQUAL, E.LEQUAL, E.GREATER, E.NOTEQUAL, E.GEQUAL, E.ALWAYS]
OPS = [E.KEEP, E.ZERO, E.REPLACE, E.INCR, E.DECR, E.INVERT, E.INCR_WRAP, E.DECR_WRAP]
FACTORS = [E.ZERO, E.ONE, E.SRC_COLOR, E.ONE_MINUS_SRC_COLOR, E.DST_COLOR, E.ONE_MINUS_DST_COLOR, E.SRC_ALPHA,
           E.ONE_MINUS_SRC_ALPHA, E.DST_ALPHA, E.ONE_MINUS_DST_ALPHA, E.CONSTANT_COLOR, E.ONE_MINUS_CONSTANT_COLOR,
           E.CONSTANT_ALPHA, E.ONE_MINUS_CONSTANT_ALPHA]
BITS = {"RGBA4": (4, 4, 4, 4), "RGB5_A1": (5, 5, 5, 1), "RGB565": (5, 6, 5, 0)}




_face_state = st.tuples(st.sampled_from(FUNCS), st.integers(0, 255), st.sampled_from([0xFF, 0x0F, 0xF0, 0x3C]),
                        st.sampled_from(OPS), st.sampled_from(OPS), st.sampled_from(OPS),
                        st.sampled_from([0xFF, 0x0F, 0x81]))

CCW = [(8, 8), (120, 16), (40, 110)]  # front-facing
CW = [(150, 120), (30, 70), (140, 10)]  # back-facing (clockwise in window coordinates)
FULL = [(0, 0), (S.W, 0), (S.W, S.H), (0, 0), (S.W, S.H), (0, S.H)]


def _reveal(values: list[int]) -> list:
    """Full-screen draws that paint where stencil == v (one colour per value), making the stencil visible."""
    draws = []
    for i, v in enumerate(values):
        state = S.State(enable=(E.STENCIL_TEST,), stencil=((E.EQUAL, v, 0xFF, E.KEEP, E.KEEP, E.KEEP, 0),) * 2)
        colour = ((i * 53 % 256) / 255, (i * 101 % 256) / 255, (i * 197 % 256) / 255, 1.0)
        draws.append(S.win_draw(FULL, colour, state=state))
    return draws


@seed(20261220)
@settings(max_examples=30, derandomize=True, database=None)
@given(front=_face_state, back=_face_state, clear=st.integers(0, 255))
def test_random_stencil_state_matches_llvmpipe(front, back, clear, ref, tiny) -> None:
    """Two overlapping triangles, one front- and one back-facing, under random separate stencil state (colour
    writes on), then every stencil value they can leave revealed in its own colour. The back face shares the
    front's ref and masks, as WebGL 1.0 section 6.11 requires."""
    back = (back[0], front[1], front[2], back[3], back[4], back[5], front[6])
    state = S.State(enable=(E.STENCIL_TEST,), stencil=(front, back))
    steps = [S.Clear((0.1, 0.1, 0.1, 1.0), stencil=clear),
             S.win_draw(CCW, (0.9, 0.5, 0.1, 1.0), state=state), S.win_draw(CW, (0.2, 0.6, 0.9, 1.0), state=state),
             S.win_draw(CCW, (0.9, 0.5, 0.1, 1.0), state=state)]  # again: ops applied to the first results
    values = sorted({clear, 0, 255, front[1], back[1], (clear + 1) & 255, (clear - 1) & 255, (~clear) & 255,
                     1, 254, 2, (front[1] + 1) & 255})
    scene = S.Scene("random_stencil", S.W, S.H, steps + _reveal(values), target="stencil",
                    note=f"front {front} back {back} clear {clear}")
    assert_conforms(scene, tiny.render(scene), ref.render(scene), check_coverage=False)


def test_stencil_outline_scene_matches_llvmpipe(ref, tiny) -> None:
    """The classic use: write 1 inside a shape, then draw a bigger shape only where stencil != 1."""
    write = S.State(enable=(E.STENCIL_TEST,), color_mask=(False, False, False, False),
                    stencil=((E.ALWAYS, 1, 0xFF, E.KEEP, E.KEEP, E.REPLACE, 0xFF),) * 2)
    test = S.State(enable=(E.STENCIL_TEST,), stencil=((E.NOTEQUAL, 1, 0xFF, E.KEEP, E.KEEP, E.KEEP, 0xFF),) * 2)
    scene = S.Scene("stencil_outline", S.W, S.H, [
        S.Clear(S.BLACK, stencil=0), S.win_draw(CCW, (1, 1, 1, 1), state=write),
        S.win_draw([(0, 0), (150, 8), (30, 125)], (1.0, 0.8, 0.0, 1.0), state=test)], target="stencil")
    expected = ref.render(scene)
    assert (expected != 0).any()
    assert_conforms(scene, tiny.render(scene), expected)


def _at_bits(rgba8: np.ndarray, bits: tuple[int, int, int, int]) -> np.ndarray:
    """Each channel's 8-bit readPixels value rounded back to its format's n bits (alpha 0 bits: 0)."""
    out = np.zeros(rgba8.shape, np.int64)
    for c, n in enumerate(bits):
        if n:
            out[..., c] = (rgba8[..., c].astype(np.int64) * ((1 << n) - 1) + 127) // 255
    return out


def assert_fbo_conforms(scene: S.Scene, got: np.ndarray, expected: np.ndarray, tolerance: int = 1) -> None:
    bits = BITS[scene.target]
    a, b = _at_bits(got, bits), _at_bits(expected, bits)
    clear = b[0, 0]  # every scene leaves its bottom-left corner at the clear colour
    coverage = (a != clear).any(-1) != (b != clear).any(-1)
    colour = (np.abs(a - b) > tolerance).any(-1)
    bad = coverage | colour
    if bad.any():
        y, x = (int(v) for v in np.argwhere(bad)[0])
        raise AssertionError(f"{scene.name} ({scene.target}): {int(coverage.sum())} coverage, {int(colour.sum())} "
                             f"colour differences; first at window ({x}, {y}): llvmpipe {b[y, x].tolist()}, "
                             f"tinygl {a[y, x].tolist()} ({bits} bits, tolerance {tolerance}); {scene.note}")


_unit = st.integers(0, 20).map(lambda k: k / 20.0)
_rgba = st.tuples(_unit, _unit, _unit, _unit)


@seed(20261221)
@settings(max_examples=45, derandomize=True, database=None)
@given(target=st.sampled_from(sorted(BITS)), src_rgb=st.sampled_from([*FACTORS, E.SRC_ALPHA_SATURATE]),
       dst_rgb=st.sampled_from(FACTORS), src_a=st.sampled_from([*FACTORS, E.SRC_ALPHA_SATURATE]),
       dst_a=st.sampled_from(FACTORS), equation=st.sampled_from([E.FUNC_ADD, E.FUNC_SUBTRACT, E.FUNC_REVERSE_SUBTRACT]),
       colours=st.tuples(_rgba, _rgba, _rgba), base_alpha=_unit, constant=_rgba)
def test_random_fbo_blending_with_destination_alpha_matches_llvmpipe(target, src_rgb, dst_rgb, src_a, dst_a, equation,
                                                                     colours, base_alpha, constant, ref, tiny) -> None:
    """blendFuncSeparate over a base with alpha into a framebuffer object's colour renderbuffer."""
    constant_rgb, constant_a = {E.CONSTANT_COLOR, E.ONE_MINUS_CONSTANT_COLOR}, {E.CONSTANT_ALPHA, E.ONE_MINUS_CONSTANT_ALPHA}
    if {src_rgb, dst_rgb} & constant_rgb and {src_rgb, dst_rgb} & constant_a:
        dst_rgb = E.ONE  # WebGL 1.0 6.13 forbids mixing constant colour and constant alpha
    base = S.win_draw([(10, 10), (150, 20), (80, 120)],
                      [(0.9, 0.3, 0.1, base_alpha), (0.2, 0.8, 0.4, 1 - base_alpha), (0.5, 0.5, 1, 0.5)])
    state = S.State(enable=(E.BLEND,), blend_func_separate=(src_rgb, dst_rgb, src_a, dst_a), blend_equation=equation,
                    blend_color=constant)
    over = S.win_draw([(20, 110), (40, 5), (155, 70)], colours, state=state)
    scene = S.Scene("fbo_blend", S.W, S.H, [S.Clear((0.1, 0.2, 0.3, 0.4)), base, over], target=target,
                    note=f"blendFuncSeparate({src_rgb:#x}, {dst_rgb:#x}, {src_a:#x}, {dst_a:#x}) eq {equation:#x} "
                         f"colours {colours} base alpha {base_alpha} constant {constant}")
    assert_fbo_conforms(scene, tiny.render_rgba8(scene), ref.render_rgba8(scene), tolerance=2)


@pytest.mark.parametrize("target", sorted(BITS))
def test_fbo_depth_scene_matches_llvmpipe(target, ref, tiny) -> None:
    """Interpenetrating triangles with the depth test into a framebuffer object (rows bottom-up)."""
    state = S.State(enable=(E.DEPTH_TEST,))
    scene = S.Scene("fbo_depth", S.W, S.H, [
        S.Clear((0.0, 0.0, 0.0, 0.0)),
        S.win_draw([(5, 5), (150, 30), (60, 120)], (1.0, 0.2, 0.2, 1.0), z=[-0.5, 0.5, 0.1], state=state),
        S.win_draw([(140, 5), (20, 60), (120, 125)], (0.2, 0.3, 1.0, 0.6), z=[0.4, -0.4, 0.0], state=state)],
        target=target)
    expected = ref.render_rgba8(scene)
    assert (expected != 0).any()
    assert_fbo_conforms(scene, tiny.render_rgba8(scene), expected)
