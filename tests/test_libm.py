"""tinygl.shaders.libm: the compiled ufuncs and scalars give C libm's bits (math.*) for every element, compiled or not."""
from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numba import njit

from tinygl.shaders import glsl, libm

pytestmark = pytest.mark.filterwarnings("ignore::RuntimeWarning")  # inf/NaN results are the point

_ONE_ARG = [("sin", math.sin), ("cos", math.cos), ("tan", math.tan), ("asin", math.asin), ("acos", math.acos),
            ("atan", math.atan), ("exp", math.exp), ("log", math.log), ("exp2", math.exp2), ("log2", math.log2)]
_TWO_ARGS = [("atan2", math.atan2), ("pow", math.pow)]


def _values(seed: int, n: int = 20000) -> np.ndarray:
    """Random doubles over many magnitudes and signs, plus the special values."""
    rng = np.random.default_rng(seed)
    mags = 10.0 ** rng.uniform(-8, 3, n) * rng.choice([-1.0, 1.0], n)
    special = [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 700.0, 1000.0, -1000.0, math.inf, -math.inf, math.nan, 1e-310]
    return np.concatenate([mags, rng.uniform(-1.2, 1.2, n), special])


def _expected(fn, *args: float) -> float:
    """math.fn's result, with the IEEE value where Python raises (what C's libm returns)."""
    try:
        return fn(*args)
    except OverflowError:
        return math.copysign(math.inf, fn(math.copysign(1.0, args[0]), *args[1:]))
    except ValueError:
        return (math.inf if fn is math.pow else -math.inf) if args[0] == 0 else math.nan


def _bits(a) -> np.ndarray:
    a = np.asarray(a, np.float64)
    return np.where(np.isnan(a), np.nan, a).view(np.uint64)   # every NaN alike


@pytest.mark.parametrize("name,fn", _ONE_ARG)
def test_one_argument_ufuncs_are_bit_identical_to_math(name, fn):
    x = _values(1)
    expected = np.array([_expected(fn, v) for v in x.tolist()])
    got = getattr(libm, "U" + name.upper())(x)
    assert np.array_equal(_bits(got), _bits(expected))
    assert np.array_equal(_bits([getattr(libm, name)(v) for v in x.tolist()]), _bits(expected))


@pytest.mark.parametrize("name,fn", _TWO_ARGS)
def test_two_argument_ufuncs_are_bit_identical_to_math(name, fn):
    x, y = _values(2), np.random.default_rng(3).permutation(_values(4))
    if fn is math.pow:
        x = np.abs(x)                        # GLSL: pow of a negative base is undefined
        y = np.clip(y, -40.0, 40.0)
    expected = np.array([_expected(fn, a, b) for a, b in zip(x.tolist(), y.tolist())])
    assert np.array_equal(_bits(getattr(libm, "U" + name.upper())(x, y)), _bits(expected))


def test_scalars_inside_compiled_code_call_libm():
    @njit
    def all_of(x, y):
        return (libm.sin(x), libm.log(x), libm.exp2(x), libm.pow(x, y), libm.atan2(y, x), libm.log(0.0))

    got = all_of(0.7, 2.5)
    assert got == (math.sin(0.7), math.log(0.7), math.exp2(0.7), math.pow(0.7, 2.5), math.atan2(2.5, 0.7), -math.inf)


def test_glsl_helpers_use_the_compiled_ufuncs():
    x = _values(5)[:2000]
    assert np.array_equal(_bits(glsl.sin(x)), _bits([_expected(math.sin, v) for v in x.tolist()]))
    assert np.array_equal(_bits(glsl.pow(np.abs(x), 0.37)), _bits([_expected(math.pow, abs(v), 0.37) for v in x.tolist()]))


_SUBPROCESS = """
import math, zlib, numpy as np
from tinygl.shaders import glsl, libm
x = np.linspace(-20.0, 20.0, 4001)
out = [glsl.sin(x), glsl.exp(x), glsl.log(np.abs(x)), glsl.atan(x, x[::-1]), glsl.pow(np.abs(x), 1.7),
       np.array([libm.log(v) for v in np.abs(x).tolist()])]
print([zlib.crc32(a.tobytes()) for a in out])
"""


def test_same_bits_with_numba_disabled():
    def run(disable: bool) -> str:
        env = {**os.environ, "NUMBA_DISABLE_JIT": "1" if disable else "0"}
        root = Path(__file__).resolve().parent.parent
        return subprocess.run([sys.executable, "-c", _SUBPROCESS], env=env, cwd=root, capture_output=True, text=True,
                              check=True).stdout
    assert run(True) == run(False)
