"""C libm's transcendental functions with IEEE results, as scalars numba can call and as compiled numpy ufuncs.

Each scalar function (``sin(x)``, ``pow(x, y)``, ...) is plain Python calling ``math`` with IEEE
results in place of Python's exceptions (overflow gives a signed inf, log(0) = -inf, any other domain
error NaN), and inside numba-compiled code it is the libm call itself (numba lowers ``math.*`` to
libm, without fast-math), which already gives those results: the same bits either way. The ``U*``
ufuncs are numba ``@vectorize`` loops over the scalars, so array code runs at compiled speed with
libm's results rather than numpy's SIMD kernels (whose last bit depends on the CPU).
"""
from __future__ import annotations

import math
from typing import Callable

from numba import vectorize
from numba.extending import overload

__all__ = ["sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "log", "exp2", "log2", "pow",
           "USIN", "UCOS", "UTAN", "UASIN", "UACOS", "UATAN", "UATAN2", "UEXP", "ULOG", "UEXP2", "ULOG2", "UPOW"]


def _ieee(fn: Callable[..., float], nargs: int, at_zero: float = -math.inf) -> Callable[..., float]:
    """fn with IEEE results instead of Python's exceptions: overflow gives inf with the sign of fn at a unit
    first argument of the same sign, a domain error at a zero first argument ``at_zero``, any other NaN;
    inside numba-compiled code, the libm call itself."""
    def rescue(exc: Exception, x: float, *rest: float) -> float:
        if isinstance(exc, OverflowError):
            return math.copysign(math.inf, fn(math.copysign(1.0, x), *rest))
        return at_zero if x == 0 else math.nan

    if nargs == 1:
        def safe(x):
            try:
                return fn(x)
            except (OverflowError, ValueError) as exc:
                return rescue(exc, x)
        overload(safe, jit_options={"cache": True})(lambda x: lambda x: fn(x))
    else:
        def safe(x, y):
            try:
                return fn(x, y)
            except (OverflowError, ValueError) as exc:
                return rescue(exc, x, y)
        overload(safe, jit_options={"cache": True})(lambda x, y: lambda x, y: fn(x, y))
    safe.__name__ = fn.__name__
    safe.__doc__ = f"C libm's {fn.__name__} with IEEE results (in numba-compiled code: the libm call itself)."
    return safe


sin, cos, tan = _ieee(math.sin, 1), _ieee(math.cos, 1), _ieee(math.tan, 1)
asin, acos, atan, atan2 = _ieee(math.asin, 1), _ieee(math.acos, 1), _ieee(math.atan, 1), _ieee(math.atan2, 2)
exp, log, exp2, log2 = _ieee(math.exp, 1), _ieee(math.log, 1), _ieee(math.exp2, 1), _ieee(math.log2, 1)
pow = _ieee(math.pow, 2, at_zero=math.inf)  # noqa: A001 - GLSL's name

_F1, _F2 = ["float64(float64)"], ["float64(float64, float64)"]
# The ufuncs' element functions by name, each calling its scalar. numba builds a ufunc's loop wrapper in LLVM at
# every start (its cache keeps the element function only: about 0.2 s a ufunc), so each is built on first use
# (module __getattr__) instead of at import: a program that calls none of them does not pay 2.4 s at start.
_ELEMENTS: dict[str, tuple[Callable[..., float], list[str]]] = {
    "USIN": (lambda x: sin(x), _F1), "UCOS": (lambda x: cos(x), _F1), "UTAN": (lambda x: tan(x), _F1),
    "UASIN": (lambda x: asin(x), _F1), "UACOS": (lambda x: acos(x), _F1), "UATAN": (lambda x: atan(x), _F1),
    "UATAN2": (lambda y, x: atan2(y, x), _F2), "UEXP": (lambda x: exp(x), _F1), "ULOG": (lambda x: log(x), _F1),
    "UEXP2": (lambda x: exp2(x), _F1), "ULOG2": (lambda x: log2(x), _F1), "UPOW": (lambda x, y: pow(x, y), _F2),
}


def __getattr__(name: str) -> Callable[..., object]:
    """The ufunc ``name`` (USIN, ..., UPOW), built on first use and kept as a module attribute."""
    if name not in _ELEMENTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    element, signatures = _ELEMENTS[name]
    element.__name__ = element.__qualname__ = name   # the ufunc's name, and its cache entry's
    ufunc = vectorize(signatures, cache=True)(element)
    globals()[name] = ufunc
    return ufunc
