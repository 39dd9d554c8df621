"""GLSL ES built-ins over numpy arrays, for writing shaders as Python functions.

Shapes follow the shader contract of :mod:`tinygl.gl.program`: a per-vertex or
per-fragment vector is an (N, k) array, a uniform vector is a (k,) array, a uniform scalar a
Python float. A per-row *scalar* is an (N, 1) column, so that it broadcasts against (N, k) the
way a GLSL float multiplies a vec4: ``dot`` and ``length`` return such columns
(``max(dot(L, N), 0.0) * diffuseProduct`` works as written in the book).

Everything here is elementwise arithmetic summed in a fixed order: no BLAS, no ``np.dot``/``@``/
``einsum`` on float data, so the same inputs give the same bits on every machine.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from tinygl.shaders import libm

__all__ = [
    "mul", "matmul", "vecmul", "dot", "cross", "length", "distance", "normalize", "reflect",
    "refract", "faceforward", "mix", "clamp", "smoothstep", "step", "max", "min", "pow", "fract",
    "mod", "radians", "degrees", "sin", "cos", "tan", "asin", "acos", "atan", "exp", "log", "exp2",
    "log2", "sqrt", "inversesqrt", "abs", "sign", "floor", "ceil",
    "vec2", "vec3", "vec4", "mat2", "mat3", "mat4",
]

ArrayLike = Any


def _f(x: ArrayLike) -> np.ndarray:
    return np.asarray(x, dtype=np.float64)


def _square(m: ArrayLike, what: str) -> np.ndarray:
    a = _f(m)
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise ValueError(f"{what}: expected a square (k, k) matrix, got shape {a.shape}")
    return a


def mul(m: ArrayLike, v: ArrayLike) -> np.ndarray:
    """GLSL ``M * v`` for every row: M (k, k) mathematical matrix (row i, column j), v (N, k) or (k,).

    Row n of the result is sum_j M[i, j] v[n, j], summed for j = 0, 1, ... in that order.
    The second operand is always a batch of vectors, even when N == k; use :func:`matmul` for
    matrix products and :func:`vecmul` for GLSL's ``v * M``.

    The sums are formed as k rows of N (one contiguous pass per term, not N rows of k), so the
    (N, k) result is the transpose of a (k, N) array: column-major, each component contiguous.
    """
    a = _square(m, "mul")
    x = _f(v)
    k = a.shape[0]
    if x.ndim not in (1, 2) or x.shape[-1] != k:
        raise ValueError(f"mul: a ({k}, {k}) matrix needs vectors of shape (N, {k}) or ({k},), got {x.shape}")
    xt = np.ascontiguousarray(x.reshape(-1, k).T)   # (k, N): component j of every vector is row j
    out = np.multiply(a[:, 0:1], xt[0])
    term = np.empty_like(out)
    for j in range(1, k):
        np.multiply(a[:, j:j + 1], xt[j], out=term)
        np.add(out, term, out=out)
    return out.T.reshape(x.shape)


def matmul(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """GLSL ``A * B`` for two (k, k) matrices (e.g. projectionMatrix * modelViewMatrix)."""
    x, y = _square(a, "matmul"), _square(b, "matmul")
    if x.shape != y.shape:
        raise ValueError(f"matmul: matrix sizes differ ({x.shape} vs {y.shape})")
    out = x[:, 0:1] * y[0:1, :]
    for j in range(1, x.shape[0]):
        out = out + x[:, j:j + 1] * y[j:j + 1, :]
    return out


def vecmul(v: ArrayLike, m: ArrayLike) -> np.ndarray:
    """GLSL ``v * M`` (v as a row vector), which is ``transpose(M) * v``."""
    return mul(_square(m, "vecmul").T, v)


def dot(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """Dot product over the last axis, kept as a column: (N, k), (N, k) or (k,) -> (N, 1) (or (1,))."""
    x, y = _f(a), _f(b)
    if x.shape[-1:] != y.shape[-1:] or x.ndim == 0:
        raise ValueError(f"dot: vector sizes differ ({x.shape} vs {y.shape})")
    out = np.multiply(x[..., 0:1], y[..., 0:1])
    if x.shape[-1] > 1:
        term = np.empty_like(out)
        for j in range(1, x.shape[-1]):
            np.multiply(x[..., j:j + 1], y[..., j:j + 1], out=term)
            np.add(out, term, out=out)
    return out


def cross(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """Cross product of vec3s, rows broadcast: (N, 3) or (3,)."""
    x, y = _f(a), _f(b)
    if x.shape[-1:] != (3,) or y.shape[-1:] != (3,):
        raise ValueError(f"cross: needs vec3 operands, got {x.shape} and {y.shape}")
    return np.stack([x[..., 1] * y[..., 2] - x[..., 2] * y[..., 1],
                     x[..., 2] * y[..., 0] - x[..., 0] * y[..., 2],
                     x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0]], axis=-1)


def length(v: ArrayLike) -> np.ndarray:
    """Euclidean length over the last axis, as a column (N, 1)."""
    return np.sqrt(dot(v, v))


def distance(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """length(a - b), as a column (N, 1)."""
    return length(_f(a) - _f(b))


def normalize(v: ArrayLike) -> np.ndarray:
    """v / length(v); a zero vector stays zero instead of becoming NaN (GLSL leaves it undefined)."""
    x = _f(v)
    n = length(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.divide(x, n)
    if n.size and not n.min() > 0.0:    # some length is 0 (or NaN, which min() propagates): those rows become 0
        out = np.where(n > 0.0, out, 0.0)
    return out


def reflect(i: ArrayLike, n: ArrayLike) -> np.ndarray:
    """Reflection of the incident vector I about the unit normal N: I - 2 dot(N, I) N."""
    x, nn = _f(i), _f(n)
    return x - 2.0 * dot(nn, x) * nn


def refract(i: ArrayLike, n: ArrayLike, eta: float) -> np.ndarray:
    """Refraction of the unit incident I through the unit normal N with index ratio eta (GLSL ES 8.4).

    k = 1 - eta^2 (1 - dot(N, I)^2); rows with k < 0 (total internal reflection) give 0.
    """
    x, nn = _f(i), _f(n)
    d = dot(nn, x)
    k = 1.0 - eta * eta * (1.0 - d * d)
    root = np.sqrt(np.maximum(k, 0.0))
    return np.where(k < 0.0, 0.0, eta * x - (eta * d + root) * nn)


def faceforward(n: ArrayLike, i: ArrayLike, nref: ArrayLike) -> np.ndarray:
    """N where dot(Nref, I) < 0, else -N (GLSL ES 8.4)."""
    nn = _f(n)
    return np.where(dot(nref, i) < 0.0, nn, -nn)


def mix(x: ArrayLike, y: ArrayLike, a: ArrayLike) -> np.ndarray:
    """Linear blend x (1 - a) + y a (GLSL order; a may be a scalar, column or vector)."""
    t = _f(a)
    return _f(x) * (1.0 - t) + _f(y) * t


def clamp(x: ArrayLike, lo: ArrayLike, hi: ArrayLike) -> np.ndarray:
    """min(max(x, lo), hi), elementwise."""
    return np.minimum(np.maximum(_f(x), _f(lo)), _f(hi))


def step(edge: ArrayLike, x: ArrayLike) -> np.ndarray:
    """0.0 where x < edge, else 1.0."""
    e, v = np.broadcast_arrays(_f(edge), _f(x))
    return np.where(v < e, 0.0, 1.0)


def smoothstep(edge0: ArrayLike, edge1: ArrayLike, x: ArrayLike) -> np.ndarray:
    """Hermite 0..1 ramp t^2 (3 - 2t), t = clamp((x - edge0) / (edge1 - edge0), 0, 1).

    GLSL leaves edge0 >= edge1 undefined; here equal edges act as step(edge0, x).
    """
    e0, e1, v = np.broadcast_arrays(_f(edge0), _f(edge1), _f(x))
    width = e1 - e0
    ratio = np.divide(v - e0, width, out=np.where(v < e0, 0.0, 1.0), where=width != 0)
    t = clamp(ratio, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def max(x: ArrayLike, y: ArrayLike) -> np.ndarray:  # noqa: A001 - GLSL's name
    """GLSL max, elementwise with broadcasting."""
    return np.maximum(_f(x), _f(y))


def min(x: ArrayLike, y: ArrayLike) -> np.ndarray:  # noqa: A001 - GLSL's name
    """GLSL min, elementwise with broadcasting."""
    return np.minimum(_f(x), _f(y))


_MAX_SQUARING_EXPONENT = 1 << 16


def pow(x: ArrayLike, y: ArrayLike) -> np.ndarray:  # noqa: A001 - GLSL's name
    """GLSL pow, x ** y elementwise; as in GLSL, x < 0 is undefined (NaN here), so clamp first.

    An integer scalar exponent (a shininess of 20, say) is done by repeated squaring and a
    fractional one by C's pow per element (compiled): numpy's SIMD power can differ by an ulp between CPUs.
    """
    base, e = _f(x), _f(y)
    with np.errstate(all="ignore"):  # overflow to inf, 0 ** -n = inf: IEEE results, not errors
        if e.ndim == 0 and float(e).is_integer() and math.fabs(float(e)) <= _MAX_SQUARING_EXPONENT:
            n = int(math.fabs(float(e)))
            if n == 0:
                return np.ones_like(base)
            result, square = None, base
            while n:
                if n & 1:               # 1.0 * square == square exactly: the first factor is taken as is
                    result = square if result is None else result * square
                n >>= 1
                if n:
                    square = square * square
            if result is base:
                result = base.copy()
            return 1.0 / result if float(e) < 0 else result
        return np.asarray(libm.UPOW(base, e), dtype=np.float64)


def fract(x: ArrayLike) -> np.ndarray:
    """x - floor(x), in [0, 1)."""
    v = _f(x)
    return v - np.floor(v)


def mod(x: ArrayLike, y: ArrayLike) -> np.ndarray:
    """GLSL mod: x - y floor(x / y) (the sign follows y)."""
    a, b = _f(x), _f(y)
    return a - b * np.floor(a / b)


def _call_libm(ufunc: Any, *args: ArrayLike) -> np.ndarray:
    """ufunc over float64 arrays with IEEE results (inf, NaN) and no warnings."""
    with np.errstate(all="ignore"):
        return np.asarray(ufunc(*(_f(a) for a in args)), dtype=np.float64)


# Angle and exponential functions (GLSL ES 8.1, 8.2): compiled loops calling C's libm per element
# (tinygl.shaders.libm) rather than numpy's SIMD kernels, whose last bit depends on the CPU.

def radians(deg: ArrayLike) -> np.ndarray:
    """pi / 180 * degrees."""
    return (math.pi / 180.0) * _f(deg)


def degrees(rad: ArrayLike) -> np.ndarray:
    """180 / pi * radians."""
    return (180.0 / math.pi) * _f(rad)


def sin(x: ArrayLike) -> np.ndarray:
    """Sine of radians, elementwise (libm)."""
    return _call_libm(libm.USIN, x)


def cos(x: ArrayLike) -> np.ndarray:
    """Cosine of radians, elementwise (libm)."""
    return _call_libm(libm.UCOS, x)


def tan(x: ArrayLike) -> np.ndarray:
    """Tangent of radians, elementwise (libm)."""
    return _call_libm(libm.UTAN, x)


def asin(x: ArrayLike) -> np.ndarray:
    """Arc sine in [-pi/2, pi/2]; NaN for |x| > 1 (undefined in GLSL)."""
    return _call_libm(libm.UASIN, x)


def acos(x: ArrayLike) -> np.ndarray:
    """Arc cosine in [0, pi]; NaN for |x| > 1 (undefined in GLSL)."""
    return _call_libm(libm.UACOS, x)


def atan(y: ArrayLike, x: ArrayLike | None = None) -> np.ndarray:
    """GLSL atan(y_over_x), or atan(y, x) in [-pi, pi] using both signs for the quadrant."""
    return _call_libm(libm.UATAN, y) if x is None else _call_libm(libm.UATAN2, y, x)


def exp(x: ArrayLike) -> np.ndarray:
    """e ** x, elementwise (libm); inf on overflow."""
    return _call_libm(libm.UEXP, x)


def log(x: ArrayLike) -> np.ndarray:
    """Natural logarithm (libm); -inf at 0, NaN below (undefined in GLSL)."""
    return _call_libm(libm.ULOG, x)


def exp2(x: ArrayLike) -> np.ndarray:
    """2 ** x, elementwise (libm); inf on overflow."""
    return _call_libm(libm.UEXP2, x)


def log2(x: ArrayLike) -> np.ndarray:
    """Base-2 logarithm (libm); -inf at 0, NaN below (undefined in GLSL)."""
    return _call_libm(libm.ULOG2, x)


def sqrt(x: ArrayLike) -> np.ndarray:
    """Square root (IEEE, correctly rounded everywhere); NaN below 0."""
    with np.errstate(invalid="ignore"):
        return np.sqrt(_f(x))


def inversesqrt(x: ArrayLike) -> np.ndarray:
    """1 / sqrt(x); inf at 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return 1.0 / np.sqrt(_f(x))


def abs(x: ArrayLike) -> np.ndarray:  # noqa: A001 - GLSL's name
    """|x|, elementwise."""
    return np.abs(_f(x))


def sign(x: ArrayLike) -> np.ndarray:
    """-1.0, 0.0 or 1.0 by the sign of x."""
    return np.sign(_f(x))


def floor(x: ArrayLike) -> np.ndarray:
    """Largest integer not above x."""
    return np.floor(_f(x))


def ceil(x: ArrayLike) -> np.ndarray:
    """Smallest integer not below x."""
    return np.ceil(_f(x))


def _columns(p: np.ndarray, one_d_as_rows: bool) -> list[np.ndarray]:
    """The scalar components a constructor piece contributes, each 0-d or (N,)."""
    if p.ndim == 0:
        return [p]
    if p.ndim == 1:
        return [p] if one_d_as_rows else [p[j] for j in range(p.shape[0])]
    return [p[:, j] for j in range(p.shape[1])]


def _construct(n: int, args: tuple[ArrayLike, ...]) -> np.ndarray:
    """The GLSL vecN constructor over rows; see :func:`vec4`."""
    name = f"vec{n}"
    if not args:
        raise TypeError(f"{name}() needs arguments (GLSL has no default constructor)")
    pieces = [_f(a) for a in args]
    if any(p.ndim > 2 for p in pieces):
        raise ValueError(f"{name}: pieces must be scalars, (k,), (N,) or (N, k) arrays")
    if len(pieces) == 1:
        p = pieces[0]
        if p.ndim == 0 or p.shape[-1] == 1:
            return np.repeat(p.reshape(p.shape[:-1] + (1,) if p.ndim == 2 else (1,)), n, axis=-1)
        if p.shape[-1] < n:
            raise ValueError(f"{name}: a single vector argument needs at least {n} components, got "
                             f"{p.shape[-1]} (a per-row scalar to broadcast must be an (N, 1) column)")
        return p[..., :n].copy()
    # A 1-D piece is a GLSL vector (e.g. a uniform vec3) when that reading gives exactly n
    # components, otherwise a per-row scalar (N,). When both readings fit, every 1-D piece has
    # length 1 and they give the same values.
    count_as_vectors = sum(len(_columns(p, False)) for p in pieces)
    count_as_rows = sum(len(_columns(p, True)) for p in pieces)
    if count_as_vectors == n:
        cols = [c for p in pieces for c in _columns(p, False)]
    elif count_as_rows == n:
        cols = [c for p in pieces for c in _columns(p, True)]
    else:
        raise ValueError(f"{name}: arguments give {count_as_vectors} components (or {count_as_rows} reading "
                         f"1-D arrays as per-row scalars), expected exactly {n}")
    try:
        cols = np.broadcast_arrays(*cols)
    except ValueError:
        raise ValueError(f"{name}: the pieces have different numbers of rows") from None
    return np.stack(cols, axis=-1)


def vec2(*args: ArrayLike) -> np.ndarray:
    """GLSL vec2 over rows; see :func:`vec4`."""
    return _construct(2, args)


def vec3(*args: ArrayLike) -> np.ndarray:
    """GLSL vec3 over rows; see :func:`vec4`."""
    return _construct(3, args)


def vec4(*args: ArrayLike) -> np.ndarray:
    """GLSL vec4 constructor that broadcasts over rows: ``vec4(pos3, 1.0)``, ``vec4(r, g, b, 1.0)``.

    Pieces are scalars, uniform vectors (k,), per-row vectors (N, k) and per-row scalars (N, 1)
    or (N,); their components are concatenated in order and must total exactly 4. The result is
    (N, 4) if any piece has rows, else (4,). A single scalar or column fills every component
    (``vec4(0.5)``); a single vector keeps its first 4 components (GLSL's vec4(vec4)).
    Each call reads all its 1-D pieces the same way (uniform vectors, or per-row scalars,
    whichever totals 4), so to mix a uniform vector with per-row scalars pass those as (N, 1).
    """
    return _construct(4, args)


def _matrix(n: int, args: tuple[ArrayLike, ...]) -> np.ndarray:
    """The GLSL matN constructor; see :func:`mat4`."""
    if len(args) == 1 and np.ndim(args[0]) == 0:
        return float(args[0]) * np.eye(n)
    comps = np.concatenate([_f(a).ravel() for a in args]) if args else np.zeros(0)
    if comps.size != n * n:
        raise ValueError(f"mat{n}: needs one scalar or {n * n} components in column-major order, got {comps.size}")
    return comps.reshape(n, n).T.copy()


def mat2(*args: ArrayLike) -> np.ndarray:
    """GLSL mat2 (column-major arguments) as the mathematical (2, 2) matrix; see :func:`mat4`."""
    return _matrix(2, args)


def mat3(*args: ArrayLike) -> np.ndarray:
    """GLSL mat3 (column-major arguments) as the mathematical (3, 3) matrix; see :func:`mat4`."""
    return _matrix(3, args)


def mat4(*args: ArrayLike) -> np.ndarray:
    """GLSL mat4 built in a shader: 16 scalars (or 4 column vec4s) in column-major order.

    The result is the mathematical matrix (row i, column j) that :func:`mul` takes, so a book
    shader's ``mat4(...)`` literal ports unchanged; note this is the transpose of MV.js's
    row-major ``mat4(...)`` with the same 16 numbers. ``mat4(s)`` is s times the identity.
    """
    return _matrix(4, args)


# Texture lookups and derivatives (OES_standard_derivatives) live in their own module.
from tinygl.shaders.glsl_texture import (dFdx, dFdy, fwidth, texture2D, texture2DLod, texture2DProj,  # noqa: E402
                                         texture2DProjLod, textureCube, textureCubeLod)

__all__ += ["dFdx", "dFdy", "fwidth", "texture2D", "texture2DProj", "texture2DLod", "texture2DProjLod",
            "textureCube", "textureCubeLod"]
