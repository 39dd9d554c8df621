"""Per-fragment operations (OpenGL ES 2.0 chapter 4) into any render target (tinygl.core.targets), and Clear.

One routine, ``store_fragments``, does all of them for a run of fragments, one after the other, in section 4.1's order: scissor
(4.1.2), stencil test and ops with separate front/back state (4.1.4), depth test (4.1.5), blending (4.1.6),
dither (4.1.7), colour mask (4.2.2) and the store in the target's format. Every path that writes
fragments calls it (the batch path's ``write_fragments`` with the whole batch), so they cannot drift apart.

Colour arithmetic is exact integer math on 8-bit values: the source colour is clamped and rounded to 8
bits, the destination is read expanded to 8 bits (RGB565 by bit replication; images store 8-bit values),
and a format without alpha bits reads destination alpha as 1.0 (the GL rule). Blend factors are 8-bit
values too, so (S*Fs +- D*Fd) / 255 is rounded exactly (it can never be a tie) and equals the float
formula rounded to 8 bits. The result is quantised to the format's bits: dithered (4x4 Bayer) when
dithering is on and a channel keeps fewer than 8 bits, else rounded; 8-bit channels store it exactly.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numba import njit

from tinygl.core import enums as E
from tinygl.core.state import RenderState, StencilFace
from tinygl.core.targets import (INFO_BITS, INFO_FLIP_Y, INFO_HAS_8, INFO_HAS_565, INFO_HEIGHT, RenderTarget,
                                 kernel_args)
from tinygl.pipeline.fixed import COLOR8_MAX, DEPTH_MAX
from tinygl.pipeline.raster import DEPTH_FUNC_CODES, Fragments, depth_passes

# Blend factors, equations and stencil ops as small integer codes for the kernel (depth and stencil
# funcs share raster.DEPTH_FUNC_CODES: the same eight comparisons).
_FACTORS = {E.ZERO: 0, E.ONE: 1, E.SRC_COLOR: 2, E.ONE_MINUS_SRC_COLOR: 3, E.DST_COLOR: 4,
            E.ONE_MINUS_DST_COLOR: 5, E.SRC_ALPHA: 6, E.ONE_MINUS_SRC_ALPHA: 7, E.DST_ALPHA: 8,
            E.ONE_MINUS_DST_ALPHA: 9, E.CONSTANT_COLOR: 10, E.ONE_MINUS_CONSTANT_COLOR: 11,
            E.CONSTANT_ALPHA: 12, E.ONE_MINUS_CONSTANT_ALPHA: 13, E.SRC_ALPHA_SATURATE: 14}
_EQUATIONS = {E.FUNC_ADD: 0, E.FUNC_SUBTRACT: 1, E.FUNC_REVERSE_SUBTRACT: 2}
_STENCIL_OPS = {E.KEEP: 0, E.ZERO: 1, E.REPLACE: 2, E.INCR: 3, E.DECR: 4, E.INVERT: 5, E.INCR_WRAP: 6,
                E.DECR_WRAP: 7}
STENCIL_MAX = 0xFF  # STENCIL_INDEX8

# Layout of the int64 ops_codes array (one per draw or batch, built by ops_codes()).
OP_SCISSOR = 0  # 0..3: half-open window rectangle x0, y0, x1, y1 the fragment must lie in
OP_DEPTH_TEST, OP_DEPTH_FUNC, OP_DEPTH_MASK = 4, 5, 6
OP_STENCIL_TEST = 7
OP_STENCIL_FRONT, OP_STENCIL_BACK = 8, 15  # each 7 codes: func, ref, value mask, write mask, fail, zfail, zpass
OP_BLEND = 22
OP_BLEND_FACTORS = 23  # 23..26: src rgb, dst rgb, src alpha, dst alpha
OP_BLEND_EQ_RGB, OP_BLEND_EQ_ALPHA = 27, 28
OP_BLEND_CONST = 29  # 29..32: the blend colour as 8-bit r, g, b, a
OP_DITHER = 33
OP_MASK = 34  # 34..37: colour mask r, g, b, a (1 = written)
OPS_SIZE = 38

# 4.1.7 dither: a 4x4 ordered (Bayer) matrix indexed [y & 3][x & 3] by window coordinates. Each entry b
# becomes the rounding threshold (2b + 1) * 255 // 32 in (v * (2**bits - 1) + threshold) // 255, which picks
# one of the two nearest representable values; ROUND_THRESHOLD (127) instead gives exact rounding.
BAYER4 = np.array([[0, 8, 2, 10], [12, 4, 14, 6], [3, 11, 1, 9], [15, 7, 13, 5]], np.int64)
DITHER_THRESHOLDS = (2 * BAYER4 + 1) * COLOR8_MAX // 32
ROUND_THRESHOLD = COLOR8_MAX // 2

_MASK_R, _MASK_G, _MASK_B = 0xF800, 0x07E0, 0x001F


@njit(cache=True)
def _to8(c: float) -> int:
    """Float colour channel -> 8 bits: clamp to [0, 1] (NaN -> 0), then round(c * 255). numba's max and min are
    selects, not branches (the fused loop runs this per fragment); max(0.0, NaN) is 0.0 there as in Python."""
    c = min(1.0, max(0.0, c))
    return int(c * 255.0 + 0.5)  # truncation is floor for this non-negative value, and cheaper


@njit(cache=True)
def div255(n: int) -> int:
    """n // 255 for 0 <= n < 2**24 by multiply and shift (exact there; a hardware divide is much slower)."""
    return (n * 16843010) >> 32


@njit(cache=True)
def _pack565(r8: int, g8: int, b8: int, thr: int) -> int:
    """8-bit RGB -> RGB565 with rounding threshold thr (ROUND_THRESHOLD = exact rounding, else a dither threshold)."""
    r5 = div255(r8 * 31 + thr)
    g6 = div255(g8 * 63 + thr)
    b5 = div255(b8 * 31 + thr)
    return (r5 << 11) | (g6 << 5) | b5


@njit(cache=True)
def dither_threshold(x: int, y: int, dither: bool) -> int:
    """The rounding threshold of window pixel (x, y): DITHER_THRESHOLDS[y & 3, x & 3] when dithering, else exact
    rounding. The Bayer entry is built from the bits of x ^ y and y (the matrix's recursive form) rather than
    loaded: no table index, which kept LLVM from vectorising the fused fragment loop (fused_template.shade_run)."""
    s = x ^ y
    entry = ((s & 1) << 3) | ((y & 1) << 2) | (s & 2) | ((y >> 1) & 1)
    return ((2 * entry + 1) * COLOR8_MAX) >> 5 if dither else ROUND_THRESHOLD   # // 32 of a value >= 0


@njit(cache=True)
def unblended_565(r: float, g: float, b: float, x: int, y: int, dither: bool) -> int:
    """The RGB565 value store_fragments writes for an unblended float colour at window pixel (x, y)."""
    return _pack565(_to8(r), _to8(g), _to8(b), dither_threshold(x, y, dither))


@njit(cache=True)
def direct_565(info, ops) -> bool:
    """True when a draw's fragments may skip store_fragments and go straight to the panel plane: a 565 target, no
    stencil test, no blending. What store_fragments then does is a depth test that the caller has done already
    (early), the depth write, unblended_565 and the colour mask; its scissor test is the caller's clip rectangle."""
    return info[INFO_HAS_565] != 0 and ops[OP_STENCIL_TEST] == 0 and ops[OP_BLEND] == 0


@njit(cache=True)
def color_mask_565(ops) -> int:
    """The RGB565 bits the colour mask lets through."""
    return (_MASK_R if ops[OP_MASK] != 0 else 0) | (_MASK_G if ops[OP_MASK + 1] != 0 else 0) | \
        (_MASK_B if ops[OP_MASK + 2] != 0 else 0)


@njit(cache=True)
def expand_bits(q: int, bits: int) -> int:
    """A bits-wide value as 8 bits by bit replication (5 bits: q << 3 | q >> 2; 1 bit: 0 or 255)."""
    v = 0
    shift = 8 - bits
    while shift > -bits:
        v |= (q << shift) if shift >= 0 else (q >> -shift)
        shift -= bits
    return v


@njit(cache=True)
def quantize8(v8: int, bits: int, thr: int) -> int:
    """An 8-bit value kept to ``bits`` bits (rounding threshold thr) and stored expanded back to 8 bits."""
    if bits >= 8:
        return v8
    return expand_bits(div255(v8 * ((1 << bits) - 1) + thr), bits)


@njit(cache=True)
def _factor(code: int, s: int, sa: int, d: int, da: int, c: int, ca: int, alpha: bool) -> int:
    """One channel's blend factor as an 8-bit value (255 = 1.0), ES 2.0 table 4.1; ``alpha`` for the alpha
    channel (where SRC_ALPHA_SATURATE is 1)."""
    if code == 0:
        return 0
    if code == 1:
        return 255
    if code == 2:
        return s
    if code == 3:
        return 255 - s
    if code == 4:
        return d
    if code == 5:
        return 255 - d
    if code == 6:
        return sa
    if code == 7:
        return 255 - sa
    if code == 8:
        return da
    if code == 9:
        return 255 - da
    if code == 10:
        return c
    if code == 11:
        return 255 - c
    if code == 12:
        return ca
    if code == 13:
        return 255 - ca
    if alpha:
        return 255
    return min(sa, 255 - da)  # SRC_ALPHA_SATURATE: f = min(As, 1 - Ad)


@njit(cache=True)
def _blend_channel(s: int, d: int, fs: int, fd: int, eq: int) -> int:
    """Blend one 8-bit channel: round((s*fs (+|-) d*fd) / 255) clamped to [0, 255]."""
    if eq == 0:
        num = s * fs + d * fd
    elif eq == 1:
        num = s * fs - d * fd
    else:
        num = d * fd - s * fs
    if num <= 0:
        return 0
    v = div255(num + ROUND_THRESHOLD)  # rounds num / 255; num <= 2 * 255 * 255
    return 255 if v > 255 else v


@njit(cache=True)
def _stencil_op(op: int, s: int, ref: int) -> int:
    """ES 2.0 section 4.1.4's stencil operation on the stored 8-bit value s."""
    if op == 0:
        return s
    if op == 1:
        return 0
    if op == 2:
        return ref
    if op == 3:
        return s + 1 if s < STENCIL_MAX else s
    if op == 4:
        return s - 1 if s > 0 else 0
    if op == 5:
        return ~s & STENCIL_MAX
    if op == 6:
        return (s + 1) & STENCIL_MAX
    return (s - 1) & STENCIL_MAX


@njit(cache=True)
def _blend(sr: int, sg: int, sb: int, sa: int, dr: int, dg: int, db: int, da: int, f_srgb: int, f_drgb: int,
           f_sa: int, f_da: int, eq_rgb: int, eq_a: int, cr: int, cg: int, cb: int, ca: int) -> tuple:
    """4.1.6 blending of 8-bit source and destination RGBA with 8-bit factors: the blended (r, g, b, a)."""
    return (_blend_channel(sr, dr, _factor(f_srgb, sr, sa, dr, da, cr, ca, False),
                           _factor(f_drgb, sr, sa, dr, da, cr, ca, False), eq_rgb),
            _blend_channel(sg, dg, _factor(f_srgb, sg, sa, dg, da, cg, ca, False),
                           _factor(f_drgb, sg, sa, dg, da, cg, ca, False), eq_rgb),
            _blend_channel(sb, db, _factor(f_srgb, sb, sa, db, da, cb, ca, False),
                           _factor(f_drgb, sb, sa, db, da, cb, ca, False), eq_rgb),
            _blend_channel(sa, da, _factor(f_sa, sa, sa, da, da, ca, ca, True),
                           _factor(f_da, sa, sa, da, da, ca, ca, True), eq_a))


@njit(cache=True)
def store_fragments(target, ops, xs, ys, ds, front, rgba, keep, use_keep: bool, lo: int, hi: int) -> None:
    """All per-fragment operations for fragments lo..hi-1 in order, into ``target`` (targets.kernel_args) under
    ``ops`` (ops_codes()): fragment i at window (xs[i], ys[i]) with DEPTH_COMPONENT16 ds[i], front[i] facing,
    colour rgba[i] floats, skipped when use_keep and not keep[i] (discarded).

    The one routine every path stores fragments with; it takes a run of fragments rather than one because a
    numba call that passes arrays reference-counts each of them, which per fragment cost 10x the work.
    """
    color565, color8, depth, stencil, info = target
    has565, height, flip = info[INFO_HAS_565] != 0, info[INFO_HEIGHT], info[INFO_FLIP_Y] != 0
    cx0, cy0, cx1, cy1 = ops[OP_SCISSOR], ops[OP_SCISSOR + 1], ops[OP_SCISSOR + 2], ops[OP_SCISSOR + 3]
    stencil_on, depth_on = ops[OP_STENCIL_TEST] != 0, ops[OP_DEPTH_TEST] != 0
    m_r, m_g, m_b, m_a = ops[OP_MASK] != 0, ops[OP_MASK + 1] != 0, ops[OP_MASK + 2] != 0, ops[OP_MASK + 3] != 0
    mask565 = color_mask_565(ops)
    r_bits, g_bits, b_bits, a_bits = info[INFO_BITS], info[INFO_BITS + 1], info[INFO_BITS + 2], info[INFO_BITS + 3]
    writes_color = mask565 != 0 if has565 else (info[INFO_HAS_8] != 0 and (m_r or m_g or m_b or (m_a and a_bits > 0)))
    # Every code in a local: the stores below could alias ``ops`` as far as the compiler knows, so reading
    # the array inside the loop would reload it per fragment.
    depth_func, depth_write = ops[OP_DEPTH_FUNC], depth_on and ops[OP_DEPTH_MASK] != 0
    blend, dither = ops[OP_BLEND] != 0, ops[OP_DITHER] != 0
    f_srgb, f_drgb = ops[OP_BLEND_FACTORS], ops[OP_BLEND_FACTORS + 1]
    f_sa, f_da = ops[OP_BLEND_FACTORS + 2], ops[OP_BLEND_FACTORS + 3]
    eq_rgb, eq_a = ops[OP_BLEND_EQ_RGB], ops[OP_BLEND_EQ_ALPHA]
    cr, cg, cb, ca = ops[OP_BLEND_CONST], ops[OP_BLEND_CONST + 1], ops[OP_BLEND_CONST + 2], ops[OP_BLEND_CONST + 3]
    sf = OP_STENCIL_FRONT
    f_func, f_ref, f_vmask, f_wmask, f_fail, f_zfail, f_zpass = (ops[sf], ops[sf + 1], ops[sf + 2], ops[sf + 3],
                                                                 ops[sf + 4], ops[sf + 5], ops[sf + 6])
    sb_ = OP_STENCIL_BACK
    b_func, b_ref, b_vmask, b_wmask, b_fail, b_zfail, b_zpass = (ops[sb_], ops[sb_ + 1], ops[sb_ + 2], ops[sb_ + 3],
                                                                 ops[sb_ + 4], ops[sb_ + 5], ops[sb_ + 6])
    for i in range(lo, hi):
        if use_keep and not keep[i]:
            continue
        x, y = np.int64(xs[i]), np.int64(ys[i])
        if x < cx0 or y < cy0 or x >= cx1 or y >= cy1:
            continue
        row = height - 1 - y if flip else y
        if stencil_on:  # 4.1.4: the face's test, then its fail / depth-fail / depth-pass op through its write mask
            if front[i]:
                func, ref, vmask, wmask, fail, zfail, zpass = f_func, f_ref, f_vmask, f_wmask, f_fail, f_zfail, f_zpass
            else:
                func, ref, vmask, wmask, fail, zfail, zpass = b_func, b_ref, b_vmask, b_wmask, b_fail, b_zfail, b_zpass
            s = np.int64(stencil[row, x])
            if not depth_passes(func, ref & vmask, s & vmask):
                stencil[row, x] = (s & ~wmask) | (_stencil_op(fail, s, ref) & wmask)
                continue
            if depth_on and not depth_passes(depth_func, ds[i], depth[row, x]):
                stencil[row, x] = (s & ~wmask) | (_stencil_op(zfail, s, ref) & wmask)
                continue
            stencil[row, x] = (s & ~wmask) | (_stencil_op(zpass, s, ref) & wmask)
        elif depth_on and not depth_passes(depth_func, ds[i], depth[row, x]):
            continue
        if depth_write:
            depth[row, x] = ds[i]
        if not writes_color:
            continue
        sr, sg, sb, sa = _to8(rgba[i, 0]), _to8(rgba[i, 1]), _to8(rgba[i, 2]), _to8(rgba[i, 3])
        if blend:
            if has565:
                old = np.int64(color565[row, x])
                r5, g6, b5 = old >> 11, (old >> 5) & 63, old & 31
                dr, dg, db, da = (r5 << 3) | (r5 >> 2), (g6 << 2) | (g6 >> 4), (b5 << 3) | (b5 >> 2), 255
            else:
                dr, dg, db = np.int64(color8[row, x, 0]), np.int64(color8[row, x, 1]), np.int64(color8[row, x, 2])
                da = np.int64(color8[row, x, 3]) if a_bits > 0 else 255
            sr, sg, sb, sa = _blend(sr, sg, sb, sa, dr, dg, db, da, f_srgb, f_drgb, f_sa, f_da, eq_rgb, eq_a,
                                    cr, cg, cb, ca)
        thr = dither_threshold(x, y, dither)
        if has565:
            c = _pack565(sr, sg, sb, thr)
            color565[row, x] = (np.int64(color565[row, x]) & (0xFFFF & ~mask565)) | (c & mask565)
            continue
        if m_r:
            color8[row, x, 0] = quantize8(sr, r_bits, thr)
        if m_g:
            color8[row, x, 1] = quantize8(sg, g_bits, thr)
        if m_b:
            color8[row, x, 2] = quantize8(sb, b_bits, thr)
        if m_a and a_bits > 0:
            color8[row, x, 3] = quantize8(sa, a_bits, thr)


def _scissor_bounds(state: RenderState, width: int, height: int) -> list[int]:
    """Half-open [x0, x1) x [y0, y1) window rectangle the scissor test lets through (the whole target if off)."""
    x0, y0, x1, y1 = 0, 0, int(width), int(height)
    if state.scissor_test:
        sx, sy, sw, sh = (int(v) for v in state.scissor_box)
        x0, y0, x1, y1 = max(x0, sx), max(y0, sy), min(x1, sx + max(sw, 0)), min(y1, sy + max(sh, 0))
    return [x0, y0, max(x1, x0), max(y1, y0)]


def _to8_exact(c: float) -> int:
    """A float RGBA component (blend constant, clear colour) clamped and rounded to 8 bits."""
    c = min(max(float(c), 0.0), 1.0) if c == c else 0.0
    return int(c * 255.0 + 0.5)


def _const8(rgba) -> np.ndarray:
    """A float RGBA colour clamped and rounded to 8 bits per channel, as an int64 array."""
    return np.array([_to8_exact(c) for c in rgba], np.int64)


# What a clear derives from its colour and rectangle, kept for the few values a program clears with (a frame's
# clear repeats them, and each small numpy array costs a microsecond or two to make). Only kernels read them.
_const8_of = lru_cache(maxsize=64)(_const8)
_clip_of = lru_cache(maxsize=64)(lambda bounds: np.array(bounds, np.int64))


@lru_cache(maxsize=64)
def _solid565(rgba: tuple) -> int:
    """The RGB565 word _clear_565 writes to every pixel for this colour without dither, through the full mask."""
    r8, g8, b8, _a8 = (_to8_exact(c) for c in rgba)
    return int(_pack565(r8, g8, b8, ROUND_THRESHOLD))


def _fill(plane: np.ndarray, flip_y: bool, bounds: tuple[int, ...], value: int) -> None:
    """Set every pixel of the window rectangle bounds (x0, y0, x1, y1, inside the plane) to value."""
    x0, y0, x1, y1 = bounds
    if x0 == 0 and y0 == 0 and (y1, x1) == plane.shape:
        plane.fill(value)   # the whole plane: no slicing (a third of the cost of a small clear)
        return
    if flip_y:
        height = plane.shape[0]
        y0, y1 = height - y1, height - y0
    plane[y0:y1, x0:x1] = value


def _stencil_codes(face: StencilFace) -> list[int]:
    """One face's 7 stencil codes; ref clamped to [0, 2**8 - 1] and masks cut to 8 bits (ES 2.0 4.1.4)."""
    try:
        func, ops = DEPTH_FUNC_CODES[face.func], [_STENCIL_OPS[face.fail], _STENCIL_OPS[face.zfail],
                                                  _STENCIL_OPS[face.zpass]]
    except KeyError:
        raise ValueError("unsupported stencil func or op") from None
    return [func, min(max(int(face.ref), 0), STENCIL_MAX), int(face.value_mask) & STENCIL_MAX,
            int(face.write_mask) & STENCIL_MAX, *ops]


def ops_codes(state: RenderState, target: RenderTarget) -> np.ndarray:
    """The int64 codes store_fragments reads (layout OP_*), from the state and what the target has: without a
    depth (stencil) plane the depth (stencil) test is off, as GL specifies for a missing buffer."""
    try:
        factors = [_FACTORS[state.blend_src_rgb], _FACTORS[state.blend_dst_rgb], _FACTORS[state.blend_src_alpha],
                   _FACTORS[state.blend_dst_alpha]]
        equations = [_EQUATIONS[state.blend_equation_rgb], _EQUATIONS[state.blend_equation_alpha]]
    except KeyError:
        if state.blend:
            raise ValueError("unsupported blend factor or equation") from None
        factors, equations = [1, 0, 1, 0], [0, 0]
    depth_test = bool(state.depth_test) and target.has_depth
    if depth_test and state.depth_func not in DEPTH_FUNC_CODES:
        raise ValueError("unsupported depth func")
    codes = (_scissor_bounds(state, target.width, target.height)
             + [depth_test, DEPTH_FUNC_CODES.get(state.depth_func, 0), bool(state.depth_mask),
                bool(state.stencil_test) and target.has_stencil]
             + _stencil_codes(state.stencil_front) + _stencil_codes(state.stencil_back)
             + [bool(state.blend)] + factors + equations + [_to8_exact(c) for c in state.blend_color]
             + [bool(state.dither)] + [bool(m) for m in state.color_mask])
    return np.array(codes, np.int64)


def write_fragments(target: RenderTarget, frags: Fragments, colors: np.ndarray, keep: np.ndarray | None,
                    state: RenderState) -> None:
    """Apply the per-fragment operations to frags (colours (M, 4) floats 0..1; keep False = discarded)."""
    m = len(frags)
    if m == 0:
        return
    rgba = np.ascontiguousarray(colors, np.float64)
    if rgba.shape != (m, 4):
        raise ValueError(f"colors must have shape ({m}, 4), got {rgba.shape}")
    if not (frags.y.shape == frags.depth.shape == frags.front_facing.shape == (m,)):
        raise ValueError("fragment arrays x, y, depth, front_facing must have the same length")
    use_keep = keep is not None
    keep_arr = np.ascontiguousarray(keep, np.bool_) if use_keep else np.ones(1, np.bool_)
    if use_keep and keep_arr.shape != (m,):
        raise ValueError(f"keep must have shape ({m},), got {keep_arr.shape}")
    store_fragments(kernel_args(target), ops_codes(state, target), np.ascontiguousarray(frags.x, np.int32),
                    np.ascontiguousarray(frags.y, np.int32), np.ascontiguousarray(frags.depth, np.uint16),
                    np.ascontiguousarray(frags.front_facing, np.bool_), rgba, keep_arr, use_keep, 0, m)


@njit(cache=True)
def _clear_565(color, clip, rgb8, dither, mask565):
    """Fill the window rectangle clip of the panel plane (rows top-down) through mask565, dithered or not."""
    height = color.shape[0]
    keep_bits = 0xFFFF & ~mask565
    x0, x1 = clip[0], clip[2]
    # The colour depends on (x & 3, y & 3) only: one row of the pattern per y & 3, copied whole when every bit
    # is written (a plain copy the compiler vectorises; the masked read-modify-write is 4x slower).
    pattern = np.empty((4, max(x1, 0)), np.uint16)
    for j in range(4):
        for i in range(4):
            value = _pack565(rgb8[0], rgb8[1], rgb8[2], DITHER_THRESHOLDS[j, i] if dither else ROUND_THRESHOLD) & mask565
            for x in range(i, x1, 4):
                pattern[j, x] = value
    for y in range(clip[1], clip[3]):
        row = height - 1 - y
        if keep_bits == 0:
            color[row, x0:x1] = pattern[y & 3, x0:x1]
        else:
            for x in range(x0, x1):
                color[row, x] = (np.int64(color[row, x]) & keep_bits) | pattern[y & 3, x]


@njit(cache=True)
def _clear_image(color8, bits, flip_y, clip, rgba8, dither, mask):
    """Fill the window rectangle clip of an RGBA image through the channel mask, quantised to its bits."""
    height = color8.shape[0]
    for y in range(clip[1], clip[3]):
        row = height - 1 - y if flip_y else y
        for x in range(clip[0], clip[2]):
            thr = DITHER_THRESHOLDS[y & 3, x & 3] if dither else ROUND_THRESHOLD
            for c in range(4):
                if mask[c] and bits[c] > 0:
                    color8[row, x, c] = quantize8(rgba8[c], bits[c], thr)


@njit(cache=True)
def _clear_plane(plane, flip_y, clip, value, write_mask):
    """Fill the window rectangle clip of a depth or stencil plane with value through write_mask's bits."""
    height = plane.shape[0]
    for y in range(clip[1], clip[3]):
        row = height - 1 - y if flip_y else y
        for x in range(clip[0], clip[2]):
            plane[row, x] = (np.int64(plane[row, x]) & ~write_mask) | (value & write_mask)


def clear(target: RenderTarget, state: RenderState, color: tuple | None, depth: float | None,
          stencil: int | None = None) -> None:
    """glClear: color (r, g, b, a) floats, depth in [0, 1] and/or a stencil value (None = leave that plane).

    Honours the scissor test, the colour mask, dithering, the depth mask and the front stencil write mask,
    as ES 2.0 section 4.2.3 says; a plane the target lacks is left alone.
    """
    bounds = ((0, 0, target.width, target.height) if not state.scissor_test
              else tuple(_scissor_bounds(state, target.width, target.height)))
    if bounds[0] == bounds[2] or bounds[1] == bounds[3]:
        return  # an empty rectangle: nothing to write
    color = None if color is None else tuple(color)
    if color is not None and target.color565.size:
        r, g, b, _a = state.color_mask
        mask = (_MASK_R if r else 0) | (_MASK_G if g else 0) | (_MASK_B if b else 0)
        if mask == 0xFFFF and not state.dither:  # one word everywhere (_clear_565 would write the same)
            _fill(target.color565, True, bounds, _solid565(color))
        elif mask:
            _clear_565(target.color565, _clip_of(bounds), _const8_of(color), bool(state.dither), mask)
    elif color is not None and target.color8.size:
        _clear_image(target.color8, np.array(target.bits, np.int64), target.flip_y, _clip_of(bounds),
                     _const8_of(color), bool(state.dither), np.array(state.color_mask, np.bool_))
    if depth is not None and state.depth_mask and target.depth.size:
        d = float(depth)
        d = 0.0 if not d > 0.0 else min(d, 1.0)
        _fill(target.depth, target.flip_y, bounds, math.floor(d * DEPTH_MAX + 0.5))  # every bit of the word
    if stencil is not None and target.stencil.size:
        write_mask = int(state.stencil_front.write_mask) & STENCIL_MAX
        if write_mask == STENCIL_MAX:
            _fill(target.stencil, target.flip_y, bounds, int(stencil) & STENCIL_MAX)
        else:
            _clear_plane(target.stencil, target.flip_y, _clip_of(bounds), int(stencil) & STENCIL_MAX, write_mask)
