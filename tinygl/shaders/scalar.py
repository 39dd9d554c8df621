"""GLSL ES built-ins over scalars and small tuples, for compiled shaders (tinygl.shaders.compiled).

A vecN is a tuple of N floats, a matN a tuple of N*N floats in mathematical row-major order (element
(i, j) at i*N + j, what ``tinygl.shaders.glsl.mul`` takes as a (N, N) array). Every function is plain
Python (it runs as is under NUMBA_DISABLE_JIT=1) and numba compiles it where a compiled shader calls it,
with the same operations in the same order as the array form in tinygl.shaders.glsl, so the two forms
give the same bits: sums run left to right, normalize divides by the length, pow of an integer exponent
is repeated squaring. Tuples do not add with ``+`` (Python concatenates them): use add / sub / scale.
The texture lookups (texture2D, ...) are tinygl.shaders.scalar_texture's.
"""
from __future__ import annotations

import math

from llvmlite import ir
from numba import njit
from numba.core import types
from numba.extending import intrinsic, overload

from tinygl.shaders import libm
from tinygl.shaders.scalar_texture import (texture2D, texture2DLod, texture2DProj, texture2DProjLod, textureCube,
                                           textureCubeLod)

__all__ = ["add", "sub", "neg", "scale", "vmul", "dot", "length", "normalize", "mul", "max", "min", "clamp",
           "mix", "pow", "sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "log", "exp2",
           "log2", "floor", "fract", "mod", "step", "reflect", "abs", "texture2D", "texture2DProj", "texture2DLod",
           "texture2DProjLod", "textureCube", "textureCubeLod"]

# Integer exponents up to this magnitude are done by repeated squaring, as glsl.pow does.
_MAX_SQUARING_EXPONENT = 1 << 16


def _njit(fn):
    """Compiled when called from compiled code (inlined by LLVM), the plain function otherwise."""
    return njit(cache=True)(fn)


@_njit
def add(a, b):
    """a + b componentwise (vectors of one length)."""
    if len(a) == 2:
        return (a[0] + b[0], a[1] + b[1])
    if len(a) == 3:
        return (a[0] + b[0], a[1] + b[1], a[2] + b[2])
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3])


@_njit
def sub(a, b):
    """a - b componentwise."""
    if len(a) == 2:
        return (a[0] - b[0], a[1] - b[1])
    if len(a) == 3:
        return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3])


@_njit
def neg(a):
    """-a."""
    if len(a) == 2:
        return (-a[0], -a[1])
    if len(a) == 3:
        return (-a[0], -a[1], -a[2])
    return (-a[0], -a[1], -a[2], -a[3])


@_njit
def scale(a, s):
    """s * a for a scalar s."""
    if len(a) == 2:
        return (a[0] * s, a[1] * s)
    if len(a) == 3:
        return (a[0] * s, a[1] * s, a[2] * s)
    return (a[0] * s, a[1] * s, a[2] * s, a[3] * s)


@_njit
def vmul(a, b):
    """a * b componentwise (GLSL's vec * vec)."""
    if len(a) == 2:
        return (a[0] * b[0], a[1] * b[1])
    if len(a) == 3:
        return (a[0] * b[0], a[1] * b[1], a[2] * b[2])
    return (a[0] * b[0], a[1] * b[1], a[2] * b[2], a[3] * b[3])


@_njit
def dot(a, b):
    """Sum of a[i] * b[i], left to right."""
    s = a[0] * b[0]
    for i in range(1, len(a)):
        s += a[i] * b[i]
    return s


@_njit
def length(a):
    """sqrt(dot(a, a))."""
    return math.sqrt(dot(a, a))


def _div2(x, y, d):
    """(x / d, y / d); compiled, for float64s, one packed SIMD division (IEEE per lane: the bits of two divisions,
    in half the divider's time: what normalize spends most of its time on)."""
    return (x / d, y / d)


@intrinsic
def _packed_div2(typingctx, x, y, d):
    """fdiv <2 x double> (x, y) / (d, d), no zero check (the caller has one)."""
    if not (x == y == d == types.float64):
        return None

    def codegen(context, builder, sig, args):
        lanes = ir.VectorType(ir.DoubleType(), 2)
        lane = [ir.Constant(ir.IntType(32), i) for i in range(2)]
        num = builder.insert_element(builder.insert_element(ir.Constant(lanes, ir.Undefined), args[0], lane[0]),
                                     args[1], lane[1])
        den = builder.insert_element(builder.insert_element(ir.Constant(lanes, ir.Undefined), args[2], lane[0]),
                                     args[2], lane[1])
        q = builder.fdiv(num, den)
        out = ir.Constant(context.get_value_type(sig.return_type), ir.Undefined)
        return builder.insert_value(builder.insert_value(out, builder.extract_element(q, lane[0]), 0),
                                    builder.extract_element(q, lane[1]), 1)
    return types.UniTuple(types.float64, 2)(x, y, d), codegen


@overload(_div2, inline="always", jit_options={"cache": True})
def _div2_compiled(x, y, d):
    if x == y == d == types.float64:
        return lambda x, y, d: _packed_div2(x, y, d)
    return lambda x, y, d: (x / d, y / d)


@_njit
def normalize(a):
    """a / length(a); a zero (or NaN-length) vector gives zeros, as glsl.normalize."""
    n = math.sqrt(dot(a, a))
    if not n > 0.0:
        return _zeros_like(a)
    x, y = _div2(a[0], a[1], n)
    if len(a) == 2:
        return (x, y)
    if len(a) == 3:
        return (x, y, a[2] / n)
    z, w = _div2(a[2], a[3], n)
    return (x, y, z, w)


@_njit
def _zeros_like(a):
    """A vector of a's length of +0.0."""
    if len(a) == 2:
        return (0.0, 0.0)
    if len(a) == 3:
        return (0.0, 0.0, 0.0)
    return (0.0, 0.0, 0.0, 0.0)


@_njit
def _row(m, v, i, n):
    """sum_j m[i*n + j] v[j], j = 0, 1, ... in order."""
    s = m[i * n] * v[0]
    for j in range(1, n):
        s += m[i * n + j] * v[j]
    return s


@_njit
def mul(m, v):
    """GLSL M * v for a matN m (row-major tuple) and a vecN v, each row summed left to right."""
    if len(v) == 2:
        return (_row(m, v, 0, 2), _row(m, v, 1, 2))
    if len(v) == 3:
        return (_row(m, v, 0, 3), _row(m, v, 1, 3), _row(m, v, 2, 3))
    return (_row(m, v, 0, 4), _row(m, v, 1, 4), _row(m, v, 2, 4), _row(m, v, 3, 4))


@_njit
def max(x, y):  # noqa: A001 - GLSL's name
    """GLSL max of two scalars (np.maximum's result for ordered values; x if they compare equal)."""
    return x if x >= y else y


@_njit
def min(x, y):  # noqa: A001 - GLSL's name
    """GLSL min of two scalars (x if they compare equal)."""
    return x if x <= y else y


@_njit
def clamp(x, lo, hi):
    """min(max(x, lo), hi)."""
    return min(max(x, lo), hi)


@_njit
def mix(x, y, a):
    """x (1 - a) + y a for scalars."""
    return x * (1.0 - a) + y * a


@_njit
def abs(x):  # noqa: A001 - GLSL's name
    """|x|."""
    return math.fabs(x)


@_njit
def sqrt(x):
    """Square root (NaN below 0)."""
    return math.sqrt(x) if x >= 0.0 else math.nan


@_njit
def floor(x):
    """Largest integer not above x."""
    return math.floor(x)


@_njit
def fract(x):
    """x - floor(x)."""
    return x - math.floor(x)


@_njit
def mod(x, y):
    """x - y floor(x / y)."""
    return x - y * math.floor(x / y)


@_njit
def step(edge, x):
    """0.0 where x < edge, else 1.0."""
    return 0.0 if x < edge else 1.0


@_njit
def reflect(i, n):
    """I - 2 dot(N, I) N."""
    return sub(i, scale(n, 2.0 * dot(n, i)))


@_njit
def pow(x, y):  # noqa: A001 - GLSL's name
    """x ** y as glsl.pow: repeated squaring for an integer exponent up to 2**16, else C's pow (NaN for x < 0)."""
    if y == math.floor(y) and math.fabs(y) <= _MAX_SQUARING_EXPONENT:
        n = int(math.fabs(y))
        if n == 0:
            return 1.0
        # glsl.pow's products in its order: the squares x^(2^k) up to the exponent's lowest set bit, that square
        # as the first factor (as is), then one more factor per higher set bit; no flag for "first" in the loop
        square = x
        while not n & 1:
            square = square * square
            n >>= 1
        result = square
        n >>= 1
        while n:
            square = square * square
            if n & 1:
                result = result * square
            n >>= 1
        if y > 0:
            return result
        # 1 / result, IEEE's (glsl.pow's) infinity for a zero result rather than Python's ZeroDivisionError
        return 1.0 / result if result != 0.0 else math.copysign(math.inf, result)
    return libm.pow(x, y)


sin, cos, tan, asin, acos, atan, atan2 = libm.sin, libm.cos, libm.tan, libm.asin, libm.acos, libm.atan, libm.atan2
exp, log, exp2, log2 = libm.exp, libm.log, libm.exp2, libm.log2
