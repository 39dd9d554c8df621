"""Python call arguments converted to WebGL's IDL types (GLfloat, GLclampf, GLboolean, GLint), as its bindings do.

Only a wrong Python type raises (WebGL's TypeError); a number of any size converts, as in a browser:
floats round through float32, GLclampf clamps to [0, 1], and NaN state values become 0 for determinism.
"""
from __future__ import annotations

import math
import struct
from typing import Any

import numpy as np

F32_ROUNDS_TO_INF = 3.4028235677973366e38  # float32 max + half an ulp: from here on, float32 rounding gives inf
INT32_MIN, INT32_MAX = -(1 << 31), (1 << 31) - 1
_F32 = struct.Struct("<f")  # packing rounds to nearest float32 as a C cast does, 5x cheaper than numpy's scalar
_PACK_F32, _UNPACK_F32 = _F32.pack, _F32.unpack
_F32_PAIR, _F32_QUAD = struct.Struct("<2f"), struct.Struct("<4f")


def as_glfloat(x: Any) -> float:
    """A GLfloat argument: the float32 nearest x, as WebGL's bindings convert it; a non-number is a TypeError."""
    if type(x) is float:  # the common case: packing raises OverflowError exactly where the cast gives +-inf
        try:
            return _UNPACK_F32(_PACK_F32(x))[0]
        except OverflowError:
            return math.copysign(math.inf, x)
    try:
        v = float(x)
    except OverflowError:  # an int beyond double range
        return math.inf if x > 0 else -math.inf
    except (TypeError, ValueError):
        raise TypeError(f"expected a number, got {type(x).__name__}") from None
    if abs(v) >= F32_ROUNDS_TO_INF:
        return math.copysign(math.inf, v)
    return _F32.unpack(_F32.pack(v))[0]


def as_glfloat_pair(a: Any, b: Any) -> tuple[float, float]:
    """(as_glfloat(a), as_glfloat(b)) in one struct call when both are numbers it packs within float32's range."""
    try:
        return _F32_PAIR.unpack(_F32_PAIR.pack(a, b))  # type: ignore[return-value]
    except (OverflowError, struct.error):  # beyond float32 (+-inf then), or not a plain number
        return as_glfloat(a), as_glfloat(b)


def as_glclampf_quad(r: Any, g: Any, b: Any, a: Any) -> tuple[float, float, float, float]:
    """(as_glclampf(r), ..., as_glclampf(a)): an RGBA colour argument, in one struct call for plain numbers."""
    try:
        r, g, b, a = _F32_QUAD.unpack(_F32_QUAD.pack(r, g, b, a))
    except (OverflowError, struct.error):
        return as_glclampf(r), as_glclampf(g), as_glclampf(b), as_glclampf(a)
    if 0.0 <= r <= 1.0 and 0.0 <= g <= 1.0 and 0.0 <= b <= 1.0 and 0.0 <= a <= 1.0:
        return r, g, b, a
    return clamp01(r), clamp01(g), clamp01(b), clamp01(a)


def round_to_glfloat(values: np.ndarray) -> np.ndarray:
    """GLfloat precision for an array: rounded through float32 (beyond its range: +-inf, silently)."""
    with np.errstate(over="ignore"):
        return values.astype(np.float32).astype(np.float64)


def as_glboolean(x: Any) -> bool:
    """A GLboolean argument (truthiness, as JavaScript's ToBoolean); an array is a TypeError, not a guess."""
    try:
        return bool(x)
    except (TypeError, ValueError):
        raise TypeError(f"expected a boolean, got {type(x).__name__}") from None


def as_float_array(values: Any) -> np.ndarray:
    """A sequence/array of GLfloats (uniform*v, vertexAttrib*fv) as flat float64; a non-numeric one is a TypeError."""
    if values is None or isinstance(values, (str, bytes)):
        raise TypeError(f"expected an array of numbers, got {type(values).__name__}")
    try:
        return np.asarray(values, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError, OverflowError):
        raise TypeError(f"expected an array of numbers, got {type(values).__name__}") from None


def as_glclampf(x: Any) -> float:
    """A GLclampf argument: float32, clamped to [0, 1] (OpenGL ES 2.0 section 2.3); NaN, which GL
    leaves undefined, becomes 0 so frames stay deterministic."""
    if type(x) is float and 0.0 <= x <= 1.0:  # in range (so no NaN): the float32 nearest x is in range too
        return _UNPACK_F32(_PACK_F32(x))[0]
    return clamp01(as_glfloat(x))


def clamp01(v: float) -> float:
    """A float clamped to [0, 1]: -0.0 stays -0.0, a negative value and NaN give 0."""
    if v > 1.0:
        return 1.0
    return v if v >= 0.0 else 0.0


def as_glint(x: Any) -> int:
    """A GLint/GLsizei/GLenum argument; a non-number is WebGL's TypeError."""
    if type(x) is int:
        return x
    try:
        return int(x)
    except (TypeError, ValueError, OverflowError):
        raise TypeError(f"expected an integer argument, got {type(x).__name__}") from None
