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


@vectorize(_F1, cache=True)
def USIN(x):  # noqa: N802 - ufuncs in capitals, beside the scalars of the same name
    return sin(x)


@vectorize(_F1, cache=True)
def UCOS(x):  # noqa: N802
    return cos(x)


@vectorize(_F1, cache=True)
def UTAN(x):  # noqa: N802
    return tan(x)


@vectorize(_F1, cache=True)
def UASIN(x):  # noqa: N802
    return asin(x)


@vectorize(_F1, cache=True)
def UACOS(x):  # noqa: N802
    return acos(x)


@vectorize(_F1, cache=True)
def UATAN(x):  # noqa: N802
    return atan(x)


@vectorize(_F2, cache=True)
def UATAN2(y, x):  # noqa: N802
    return atan2(y, x)


@vectorize(_F1, cache=True)
def UEXP(x):  # noqa: N802
    return exp(x)


@vectorize(_F1, cache=True)
def ULOG(x):  # noqa: N802
    return log(x)


@vectorize(_F1, cache=True)
def UEXP2(x):  # noqa: N802
    return exp2(x)


@vectorize(_F1, cache=True)
def ULOG2(x):  # noqa: N802
    return log2(x)


@vectorize(_F2, cache=True)
def UPOW(x, y):  # noqa: N802
    return pow(x, y)
