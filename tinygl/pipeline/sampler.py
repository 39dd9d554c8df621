"""Texture sampling (OpenGL ES 2.0 section 3.7.7-3.7.9) as scalar numba functions, plus array wrappers.

A texture reaches a draw packed as three arrays (``pack``): ``texels``, every image of the chain as RGBA8,
flattened into one uint8 array; ``levels`` (faces * level count, 3) int64 rows (texel offset, width, height),
face-major (a 2D texture has one face; a cube map six, in TEXTURE_CUBE_MAP_POSITIVE_X.. order); and
``params`` int64 (kind, level count, min filter, mag filter, wrap s, wrap t) as the codes below. The
batch form (``tinygl.shaders.glsl.texture2D``) and the compiled form call the same scalar functions,
so both give the same bits. Arithmetic is float64 without fastmath; a texel's four
channels are blended in one <4 x double> vector (numba intrinsics, each lane the scalar operations in their
order: the same bits).

Where GL leaves latitude, tinygl follows Mesa llvmpipe's defaults (gallivm, no GALLIVM_PERF flags):
- the LOD is computed per 2x2 quad from the coarse derivatives (dFdx = right - left, dFdy = upper - lower
  of the quad), as rho^2 = max((w ds/dx)^2 + (h dt/dx)^2, (w ds/dy)^2 + (h dt/dy)^2) (the exact
  length, not the max-of-abs approximation) and lod = log2(rho^2) / 2 with llvmpipe's piecewise-linear
  log2 (exact at powers of two: e - 1 + m for rho^2 = m 2^e, 1 <= m < 2);
- magnification when lod <= 0 (switch-over c = 0 for every filter pair, as GL 3.1+ allows);
- a mipmap-nearest level is round(lod) with halves rounded up; mipmap-linear takes floor(lod) and its
  fraction, clamped to the chain's ends (fraction 0 there);
- cube maps ignore the wrap modes (CLAMP_TO_EDGE per face, no seamless filtering) and pick the major
  axis with ties going to z, then y.
Filter weights are the exact fractions of GL's formulas (llvmpipe's 8-bit weights differ by < 1/256).
"""
from __future__ import annotations

import math
import sys
from typing import NamedTuple

import numpy as np
from llvmlite import ir
from numba import njit
from numba.core import types
from numba.extending import intrinsic, overload

# params layout
P_KIND, P_LEVELS, P_MIN, P_MAG, P_WRAP_S, P_WRAP_T = 0, 1, 2, 3, 4, 5
PARAMS_SIZE = 6
# kinds
KIND_INCOMPLETE, KIND_2D, KIND_CUBE = 0, 1, 2
# filters (min: all six; mag: the first two)
NEAREST, LINEAR, NEAREST_MIPMAP_NEAREST, LINEAR_MIPMAP_NEAREST, NEAREST_MIPMAP_LINEAR, LINEAR_MIPMAP_LINEAR = range(6)
# wraps
REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT = 0, 1, 2
# A LOD for "no derivative" (rho = 0) and for an infinite one; any value beyond +-(levels) acts the same.
LOD_MAGNIFY = -1000.0
LOD_MINIFY = 1000.0
# The texel words' byte order (sample_image reads a texel's four bytes as one 32-bit load).
_BIG_ENDIAN = sys.byteorder == "big"


class BoundTexture(NamedTuple):
    """One texture unit's state as a sampler uniform hands it to a shader (the packed arrays of ``pack``).

    ``cube`` is the uniform's type (samplerCube, else sampler2D); ``stage`` is "fragment" (implicit LOD from the
    2x2 quads) or "vertex" (no derivatives: LOD 0).
    """

    unit: int
    cube: bool
    texels: np.ndarray
    levels: np.ndarray
    params: np.ndarray
    stage: str = "fragment"

    @property
    def kind(self) -> int:
        return int(self.params[P_KIND])

    def in_stage(self, stage: str) -> "BoundTexture":
        """The same texture as seen from a shader of ``stage``."""
        return self._replace(stage=stage)


def pack(images: list[list[np.ndarray]], kind: int, min_filter: int, mag_filter: int, wrap_s: int,
         wrap_t: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(texels, levels, params) of a complete texture: images[face][level] are (h, w, 4) uint8, row 0 = t = 0.

    Returns the packed texels; callers may replace their images by views of it (``level_views``). REPEAT needs
    power-of-two sizes (WebGL 1 makes other sizes incomplete), which the sampler's wrap relies on; every image needs
    a texel (GL calls an empty one incomplete), which its unchecked indices rely on.
    """
    for face in images:
        for img in face:
            if img.shape[0] < 1 or img.shape[1] < 1:
                raise ValueError(f"an empty {img.shape[1]}x{img.shape[0]} image is incomplete")
    if REPEAT in (wrap_s, wrap_t) and kind == KIND_2D:
        for img in images[0]:
            if img.shape[0] & (img.shape[0] - 1) or img.shape[1] & (img.shape[1] - 1):
                raise ValueError(f"REPEAT needs power-of-two sizes, got {img.shape[1]}x{img.shape[0]}")
    rows, total = [], 0
    for face in images:
        for img in face:
            h, w = img.shape[:2]
            rows.append((total, w, h))
            total += w * h
    texels = np.empty(total * 4, np.uint8)
    for (off, w, h), img in zip(rows, (img for face in images for img in face)):
        texels[off * 4:(off + w * h) * 4] = img.reshape(-1)
    levels = np.array(rows, np.int64).reshape(-1, 3)
    params = np.array([kind, len(images[0]), min_filter, mag_filter, wrap_s, wrap_t], np.int64)
    return texels, levels, params


def level_views(texels: np.ndarray, levels: np.ndarray) -> list[np.ndarray]:
    """The (h, w, 4) views of every image in a packed texel array, in ``levels`` order."""
    return [texels[off * 4:(off + w * h) * 4].reshape(h, w, 4) for off, w, h in levels.tolist()]


INCOMPLETE_TEXELS = np.zeros(4, np.uint8)
INCOMPLETE_LEVELS = np.zeros((1, 3), np.int64)
INCOMPLETE_PARAMS = np.zeros(PARAMS_SIZE, np.int64)


@njit(cache=True, _nrt=False)
def fast_log2(x: float) -> float:
    """llvmpipe's lp_build_fast_log2: floor(log2 x) - 1 + x / 2**floor(log2 x) (exact at powers of two), for
    x > 0 finite. A normal x is read from its bits (the same two operands as frexp's m 2^e gives, without its
    call); a subnormal one through frexp."""
    bits = np.float64(x).view(np.int64)
    biased = (bits >> 52) & 0x7FF
    if biased == 0:
        m, e = math.frexp(x)  # x = m 2^e, 0.5 <= m < 1
        return (e - 2) + 2.0 * m
    mantissa = np.int64((bits & 0xFFFFFFFFFFFFF) | 0x3FF0000000000000).view(np.float64)   # 2m, in [1, 2)
    return (biased - 1024) + mantissa


@njit(cache=True, _nrt=False)
def lod_from_rho2(rho2: float) -> float:
    """lambda = log2(rho) from rho^2 (0 or NaN: magnify; infinite: minify as far as the chain goes)."""
    if not rho2 > 0.0:
        return LOD_MAGNIFY
    if rho2 == np.inf:
        return LOD_MINIFY
    return 0.5 * fast_log2(rho2)


@njit(cache=True, _nrt=False)
def lod_2d(levels, dsdx: float, dtdx: float, dsdy: float, dtdy: float) -> float:
    """LOD of a 2D lookup from the derivatives of (s, t) along window x and y, scaled by the base level's size."""
    w = float(levels[0, 1])
    h = float(levels[0, 2])
    ax, ay = dsdx * w, dtdx * h
    bx, by = dsdy * w, dtdy * h
    return lod_from_rho2(max(ax * ax + ay * ay, bx * bx + by * by))


@njit(cache=True, _nrt=False, inline="always")
def _mirror(s: float) -> float:
    """GL's mirror: frac(s) when floor(s) is even, 1 - frac(s) when odd."""
    f = s - 2.0 * np.floor(0.5 * s)  # in [0, 2)
    return 2.0 - f if f > 1.0 else f


@njit(cache=True, _nrt=False, inline="always")
def _finite_coord(s: float) -> float:
    """NaN -> 0 and infinities to a large finite value, so every later step stays defined."""
    if s != s:
        return 0.0
    return min(max(s, -1e15), 1e15)


@njit(cache=True, _nrt=False, inline="always")
def _reduce(s: float, mode: int) -> float:
    """The wrap mode's reduction of a coordinate, shared by every level it is filtered on: REPEAT to [0, 1),
    MIRRORED_REPEAT mirrored into [0, 1], CLAMP_TO_EDGE as it is (clamped per texel index later)."""
    s = _finite_coord(s)
    if mode == REPEAT:
        return s - np.floor(s)
    if mode == MIRRORED_REPEAT:
        return _mirror(s)
    return s


@njit(cache=True, _nrt=False, inline="always")
def _wrap_nearest(s: float, n: int, mode: int) -> int:
    """Texel index of NEAREST filtering along one axis of n texels, s reduced by ``_reduce``. int() truncates: the
    floor for s >= 0 (REPEAT and MIRRORED_REPEAT reduce into [0, 1]); below, a CLAMP_TO_EDGE index <= 0 either way."""
    i = int(s * n)
    if mode == REPEAT:  # only complete with power-of-two sizes (WebGL 1), so & (n - 1) is the modulo
        return i & (n - 1)
    return min(max(i, 0), n - 1)


@njit(cache=True, _nrt=False, inline="always")
def _wrap_linear(s: float, n: int, mode: int):
    """(i0, i1, alpha) of LINEAR filtering along one axis, s reduced by ``_reduce``: u = s n - 1/2, the texels
    floor(u) and floor(u) + 1. i0 is truncation less one below 0 (shorter than a float floor before the int):
    floor(u) for u > -1, which REPEAT and MIRRORED_REPEAT guarantee; below -1 (CLAMP_TO_EDGE) it may be one less
    than the floor, both indices clamping to 0 either way. alpha is exact: u - floor(u)."""
    u = s * n - 0.5
    i0 = int(u) - (u < 0.0)
    a = u - np.floor(u)
    i1 = i0 + 1
    if mode == REPEAT:  # power-of-two n: & (n - 1) is the modulo, negative i0 included
        return i0 & (n - 1), i1 & (n - 1), a
    return min(max(i0, 0), n - 1), min(max(i1, 0), n - 1), a


@njit(cache=True, _nrt=False, inline="always")
def _channels(p):
    """The four 0..255 channels (R, G, B, A) of a texel read as one native-endian 32-bit word, as floats."""
    p = np.int64(p)
    if _BIG_ENDIAN:   # a constant when compiling: one of the two forms is compiled
        return float(p >> 24), float((p >> 16) & 0xFF), float((p >> 8) & 0xFF), float(p & 0xFF)
    return float(p & 0xFF), float((p >> 8) & 0xFF), float((p >> 16) & 0xFF), float(p >> 24)


# -- the four channels as one 4-lane vector ------------------------------------------------------------------
# Each function below is plain Python (it runs as is under NUMBA_DISABLE_JIT=1); compiled, it is one numba
# intrinsic doing its RGBA arithmetic in <4 x double> lanes (numba runs LLVM without its SLP vectoriser, which would
# otherwise be what packs four channels). Every lane does the scalar form's IEEE operations in the same order, so
# both give the same bits.

def _unorm4(p):
    """The four channels of texel word p (R, G, B, A) as floats in [0, 1]: each byte / 255."""
    r, g, b, a = _channels(p)
    return r / 255.0, g / 255.0, b / 255.0, a / 255.0


def _bilerp(p00, p10, p01, p11, a: float, b: float):
    """GL's bilinear blend of four texel words (i0 j0, i1 j0, i0 j1, i1 j1) with fractions (a, b), in [0, 1]."""
    r00, g00, b00, a00 = _channels(p00)
    r10, g10, b10, a10 = _channels(p10)
    r01, g01, b01, a01 = _channels(p01)
    r11, g11, b11, a11 = _channels(p11)
    w00 = (1.0 - a) * (1.0 - b)
    w10 = a * (1.0 - b)
    w01 = (1.0 - a) * b
    w11 = a * b
    return ((((w00 * r00 + w10 * r10) + w01 * r01) + w11 * r11) / 255.0,
            (((w00 * g00 + w10 * g10) + w01 * g01) + w11 * g11) / 255.0,
            (((w00 * b00 + w10 * b10) + w01 * b01) + w11 * b11) / 255.0,
            (((w00 * a00 + w10 * a10) + w01 * a01) + w11 * a11) / 255.0)


def _lerp4(c0, c1, frac: float):
    """(1 - frac) c0 + frac c1 per channel: the blend of two mip levels' colours."""
    k = 1.0 - frac
    return k * c0[0] + frac * c1[0], k * c0[1] + frac * c1[1], k * c0[2] + frac * c1[2], k * c0[3] + frac * c1[3]


_F64X4 = ir.VectorType(ir.DoubleType(), 4)
_RGBA = types.UniTuple(types.float64, 4)


def _splat(builder, x):
    """A <4 x double> with x in every lane."""
    one = builder.insert_element(ir.Constant(_F64X4, ir.Undefined), x, ir.Constant(ir.IntType(32), 0))
    return builder.shuffle_vector(one, one, ir.Constant(ir.VectorType(ir.IntType(32), 4), [0, 0, 0, 0]))


def _texel_lanes(builder, word):
    """A texel word's four bytes in memory order (R, G, B, A on either byte order: LLVM's bitcast is a memory
    reinterpretation) as <4 x double>, 0..255."""
    if word.type.width != 32:
        word = builder.trunc(word, ir.IntType(32))
    return builder.uitofp(builder.bitcast(word, ir.VectorType(ir.IntType(8), 4)), _F64X4)


def _lanes(builder, rgba):
    """A UniTuple(float64, 4) as <4 x double>."""
    vec = ir.Constant(_F64X4, ir.Undefined)
    for i in range(4):
        vec = builder.insert_element(vec, builder.extract_value(rgba, i), ir.Constant(ir.IntType(32), i))
    return vec


def _tuple(context, builder, vec):
    """A <4 x double> as UniTuple(float64, 4)."""
    out = ir.Constant(context.get_value_type(_RGBA), ir.Undefined)
    for i in range(4):
        out = builder.insert_value(out, builder.extract_element(vec, ir.Constant(ir.IntType(32), i)), i)
    return out


def _unorm(builder, vec):
    """vec / 255 per lane (an IEEE division, as the scalar form's)."""
    return builder.fdiv(vec, _splat(builder, ir.Constant(ir.DoubleType(), 255.0)))


@intrinsic
def _unorm4_lanes(typingctx, p):
    """_unorm4 in <4 x double> lanes."""
    if not isinstance(p, types.Integer):
        return None

    def codegen(context, builder, sig, args):
        return _tuple(context, builder, _unorm(builder, _texel_lanes(builder, args[0])))
    return _RGBA(p), codegen


@intrinsic
def _bilerp_lanes(typingctx, p00, p10, p01, p11, a, b):
    """_bilerp in <4 x double> lanes."""
    if not all(isinstance(p, types.Integer) for p in (p00, p10, p01, p11)) or not a == b == types.float64:
        return None

    def codegen(context, builder, sig, args):
        texels = [_texel_lanes(builder, p) for p in args[:4]]
        a, b = args[4], args[5]
        one = ir.Constant(ir.DoubleType(), 1.0)
        na, nb = builder.fsub(one, a), builder.fsub(one, b)
        weights = [builder.fmul(na, nb), builder.fmul(a, nb), builder.fmul(na, b), builder.fmul(a, b)]
        acc = builder.fmul(_splat(builder, weights[0]), texels[0])
        for w, texel in zip(weights[1:], texels[1:]):
            acc = builder.fadd(acc, builder.fmul(_splat(builder, w), texel))
        return _tuple(context, builder, _unorm(builder, acc))
    return _RGBA(p00, p10, p01, p11, a, b), codegen


@intrinsic
def _lerp4_lanes(typingctx, c0, c1, frac):
    """_lerp4 in <4 x double> lanes."""
    if not (c0 == c1 == _RGBA and frac == types.float64):
        return None

    def codegen(context, builder, sig, args):
        frac = args[2]
        k = builder.fsub(ir.Constant(ir.DoubleType(), 1.0), frac)
        mixed = builder.fadd(builder.fmul(_splat(builder, k), _lanes(builder, args[0])),
                             builder.fmul(_splat(builder, frac), _lanes(builder, args[1])))
        return _tuple(context, builder, mixed)
    return _RGBA(c0, c1, frac), codegen


@overload(_unorm4, inline="always", jit_options={"cache": True})
def _unorm4_compiled(p):
    return lambda p: _unorm4_lanes(p)


@overload(_bilerp, inline="always", jit_options={"cache": True})
def _bilerp_compiled(p00, p10, p01, p11, a, b):
    return lambda p00, p10, p01, p11, a, b: _bilerp_lanes(p00, p10, p01, p11, a, b)


@overload(_lerp4, inline="always", jit_options={"cache": True})
def _lerp4_compiled(c0, c1, frac):
    return lambda c0, c1, frac: _lerp4_lanes(c0, c1, frac)


@njit(cache=True, _nrt=False, inline="always")
def sample_image(texels, levels, index: int, s: float, t: float, linear: bool, wrap_s: int, wrap_t: int):
    """NEAREST or LINEAR (bilinear) filtering of image ``levels[index]`` at (s, t), reduced by ``_reduce``."""
    words = texels.view(np.uint32)   # every image starts at a whole texel: one 32-bit load per texel
    # The indices are never negative: as uint64 they index without numba's negative-index wraparound.
    row = np.uint64(index)
    off, w, h = levels[row, 0], levels[row, 1], levels[row, 2]
    if not linear:
        return _unorm4(words[np.uint64(off + _wrap_nearest(t, h, wrap_t) * w + _wrap_nearest(s, w, wrap_s))])
    i0, i1, a = _wrap_linear(s, w, wrap_s)
    j0, j1, b = _wrap_linear(t, h, wrap_t)
    row0, row1 = off + j0 * w, off + j1 * w
    return _bilerp(words[np.uint64(row0 + i0)], words[np.uint64(row0 + i1)], words[np.uint64(row1 + i0)],
                   words[np.uint64(row1 + i1)], a, b)


@njit(cache=True, _nrt=False, inline="always")
def _face_levels(params, base: int, lod: float):
    """(first level, second level or -1, second's weight, linear) of a face's mip chain at lod: the min/mag and
    mipmap selection of ES 2.0 section 3.7.7-3.7.8."""
    nlev = params[P_LEVELS]
    if not lod > 0.0:  # magnification (NaN too): the mag filter on the base level
        return base, -1, 0.0, params[P_MAG] == LINEAR
    mode = params[P_MIN]
    if mode <= LINEAR:
        return base, -1, 0.0, mode == LINEAR
    linear = mode == LINEAR_MIPMAP_NEAREST or mode == LINEAR_MIPMAP_LINEAR
    last = nlev - 1
    # lod > 0 here, so int() (truncation) is the floor; the ends of the chain are compared first (no clamp of lod
    # on the way to the level, whose sizes every later step waits for)
    if mode <= LINEAR_MIPMAP_NEAREST:
        nearest = lod + 0.5
        if nearest >= last:
            return base + last, -1, 0.0, linear
        return base + int(nearest), -1, 0.0, linear
    if lod >= last:
        return base + last, -1, 0.0, linear
    level = int(lod)
    frac = lod - np.floor(lod)
    if frac == 0.0:
        return base + level, -1, 0.0, linear
    return base + level, base + level + 1, frac, linear


@njit(cache=True, _nrt=False, inline="always")
def sample_face(texels, levels, params, face: int, s: float, t: float, lod: float, wrap_s: int, wrap_t: int):
    """Filter one face's mip chain at (s, t) with level of detail lod (min/mag and mipmap selection)."""
    first, second, frac, linear = _face_levels(params, face * params[P_LEVELS], lod)
    s, t = _reduce(s, wrap_s), _reduce(t, wrap_t)
    c0 = sample_image(texels, levels, first, s, t, linear, wrap_s, wrap_t)
    if second < 0:
        return c0
    return _lerp4(c0, sample_image(texels, levels, second, s, t, linear, wrap_s, wrap_t), frac)


@njit(cache=True, _nrt=False, inline="always")
def filter_2d(texels, levels, params, s: float, t: float, lod: float):
    """sample_2d inlined, for a caller that makes a whole lookup one call (a call passing the three arrays costs
    about as much as a bilinear filter: numba hands every array field over on the stack)."""
    if params[P_KIND] != KIND_2D:
        return 0.0, 0.0, 0.0, 1.0
    return sample_face(texels, levels, params, 0, s, t, lod, params[P_WRAP_S], params[P_WRAP_T])


@njit(cache=True, _nrt=False)
def sample_2d(texels, levels, params, s: float, t: float, lod: float):
    """texture2D: RGBA in [0, 1] of a 2D texture at (s, t) with level of detail lod; (0, 0, 0, 1) if incomplete."""
    return filter_2d(texels, levels, params, s, t, lod)


@njit(cache=True, _nrt=False, inline="always")
def cube_face(x: float, y: float, z: float):
    """OpenGL's cube map face selection (ES 2.0 table 3.21): (face, sc, tc, ma) with ma the major axis value."""
    ax, ay, az = abs(x), abs(y), abs(z)
    if az >= ax and az >= ay:
        if z >= 0.0:
            return 4, x, -y, z
        return 5, -x, -y, z
    if ax > ay:
        if x >= 0.0:
            return 0, -z, -y, x
        return 1, z, -y, x
    if y >= 0.0:
        return 2, x, z, y
    return 3, x, -z, y


@njit(cache=True, _nrt=False, inline="always")
def _face_derivative(sc: float, ma: float, dsc: float, dma: float) -> float:
    """d/dx of (sc / |ma| + 1) / 2, from the derivatives of sc and ma."""
    m = abs(ma)
    dm = dma if ma >= 0.0 else -dma
    return 0.5 * (dsc * m - sc * dm) / (m * m)


@njit(cache=True, _nrt=False, inline="always")
def _face_terms(face: int, x: float, y: float, z: float):
    """(sc, tc, ma) of a direction on a given face (the same table as cube_face, face fixed)."""
    if face == 0:
        return -z, -y, x
    if face == 1:
        return z, -y, x
    if face == 2:
        return x, z, y
    if face == 3:
        return x, -z, y
    if face == 4:
        return x, -y, z
    return -x, -y, z


@njit(cache=True, _nrt=False)
def lod_cube(levels, x: float, y: float, z: float, dxx: float, dxy: float, dxz: float, dyx: float, dyy: float,
             dyz: float) -> float:
    """LOD of a cube lookup of direction (x, y, z) whose derivatives along window x and y are dx*, dy*.

    The face coordinates' derivatives follow from the quotient rule on the face the direction selects.
    """
    face, sc, tc, ma = cube_face(x, y, z)
    if ma == 0.0:
        return LOD_MAGNIFY
    scx, tcx, max_ = _face_terms(face, dxx, dxy, dxz)
    scy, tcy, may = _face_terms(face, dyx, dyy, dyz)
    size = float(levels[0, 1])
    ax = _face_derivative(sc, ma, scx, max_) * size
    ay = _face_derivative(tc, ma, tcx, max_) * size
    bx = _face_derivative(sc, ma, scy, may) * size
    by = _face_derivative(tc, ma, tcy, may) * size
    return lod_from_rho2(max(ax * ax + ay * ay, bx * bx + by * by))


@njit(cache=True, _nrt=False)
def sample_cube(texels, levels, params, x: float, y: float, z: float, lod: float):
    """textureCube: RGBA of a cube map in direction (x, y, z) with level of detail lod; (0, 0, 0, 1) if incomplete."""
    if params[P_KIND] != KIND_CUBE:
        return 0.0, 0.0, 0.0, 1.0
    x, y, z = _finite_coord(x), _finite_coord(y), _finite_coord(z)
    face, sc, tc, ma = cube_face(x, y, z)
    if ma == 0.0:
        s = t = 0.5
    else:
        s = 0.5 * (sc / abs(ma) + 1.0)
        t = 0.5 * (tc / abs(ma) + 1.0)
    return sample_face(texels, levels, params, face, s, t, lod, CLAMP_TO_EDGE, CLAMP_TO_EDGE)


# -- array forms for the batch shaders ----------------------------------------------------------------------

@njit(cache=True, _nrt=False)
def quad_lods_2d(levels, coords, out):
    """Per-row LOD of 2D lookups whose rows form 2x2 quads (TL, TR, BL, BR in window x, y order): one LOD per
    quad from its coarse derivatives, as llvmpipe computes it."""
    for q in range(coords.shape[0] // 4):
        r = 4 * q
        s0, t0 = coords[r, 0], coords[r, 1]
        lod = lod_2d(levels, coords[r + 1, 0] - s0, coords[r + 1, 1] - t0, coords[r + 2, 0] - s0,
                     coords[r + 2, 1] - t0)
        for k in range(4):
            out[r + k] = lod


@njit(cache=True, _nrt=False)
def pixel_lods_cube(levels, dirs, out):
    """Per-row LOD of cube lookups whose rows form 2x2 quads; each row's own face with the quad's derivatives
    (llvmpipe uses per-pixel LOD for mipmapped cube maps)."""
    for q in range(dirs.shape[0] // 4):
        r = 4 * q
        dxx, dxy, dxz = dirs[r + 1, 0] - dirs[r, 0], dirs[r + 1, 1] - dirs[r, 1], dirs[r + 1, 2] - dirs[r, 2]
        dyx, dyy, dyz = dirs[r + 2, 0] - dirs[r, 0], dirs[r + 2, 1] - dirs[r, 1], dirs[r + 2, 2] - dirs[r, 2]
        for k in range(4):
            out[r + k] = lod_cube(levels, dirs[r + k, 0], dirs[r + k, 1], dirs[r + k, 2], dxx, dxy, dxz, dyx, dyy,
                                  dyz)


@njit(cache=True, _nrt=False)
def sample_2d_rows(texels, levels, params, coords, lods, out):
    """out[m] = sample_2d(coords[m], lods[m]) for every row."""
    for m in range(coords.shape[0]):
        r, g, b, a = filter_2d(texels, levels, params, coords[m, 0], coords[m, 1], lods[m])
        out[m, 0] = r
        out[m, 1] = g
        out[m, 2] = b
        out[m, 3] = a


@njit(cache=True, _nrt=False)
def sample_cube_rows(texels, levels, params, dirs, lods, out):
    """out[m] = sample_cube(dirs[m], lods[m]) for every row."""
    for m in range(dirs.shape[0]):
        r, g, b, a = sample_cube(texels, levels, params, dirs[m, 0], dirs[m, 1], dirs[m, 2], lods[m])
        out[m, 0] = r
        out[m, 1] = g
        out[m, 2] = b
        out[m, 3] = a
