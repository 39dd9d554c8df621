"""tinygl.shaders.scalar (the compiled form's built-ins) bit for bit against the batch form, tinygl.shaders.glsl.

The two forms must give the same frames, so each scalar built-in is held to the array one's bits (and the
array ones are checked against numpy and hand values in test_glsl.py). Called from Python, a scalar built-in
runs compiled (numba's dispatcher); under NUMBA_DISABLE_JIT=1 it runs as plain Python: both must agree.
"""
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from tinygl.shaders import glsl, scalar

# everything a varying can hold: ordinary values, tiny and huge ones (squares under- and overflow), zeros,
# infinities and NaN
anything = (st.floats(-100, 100) | st.floats(-1e-160, 1e-160) | st.floats(-1e160, 1e160)
            | st.sampled_from([0.0, -0.0, math.inf, -math.inf, math.nan]))


def bits(values) -> list[int | str]:
    """The float64 bit patterns, every NaN as "nan" (libm's NaN sign differs between numba and Python's math;
    a NaN colour is an error the pipeline counts, whatever its bits)."""
    a = np.asarray(values, np.float64)
    return ["nan" if math.isnan(v) else b for v, b in zip(a.tolist(), a.view(np.int64).tolist())]


@given(st.integers(2, 4).flatmap(lambda k: st.lists(anything, min_size=k, max_size=k)))
def test_normalize_is_glsl_normalize_bit_for_bit(v):
    got = scalar.normalize(tuple(v))
    assert len(got) == len(v)
    with np.errstate(over="ignore", invalid="ignore"):     # huge components overflow the batch form's sum, as meant
        want = glsl.normalize(np.array([v]))[0]
    assert bits(got) == bits(want)


def test_normalize_of_integer_tuples():
    assert scalar.normalize((3, 0, 4)) == (0.6, 0.0, 0.8)
    assert scalar.normalize((0, 0)) == (0.0, 0.0)
    assert scalar.normalize((1, 1, 1, 1)) == (0.5, 0.5, 0.5, 0.5)


def test_pow_of_zero_to_a_negative_integer_is_infinite():
    assert scalar.pow(0.0, -3.0) == math.inf
    assert scalar.pow(-0.0, -3.0) == -math.inf
    assert scalar.pow(-0.0, -2.0) == math.inf


@given(st.floats(-4, 4) | st.sampled_from([0.0, -0.0, math.inf, -math.inf, math.nan]),
       st.integers(-40, 200).map(float) | st.floats(-8, 8) | st.sampled_from([65536.0, -65536.0, 65537.0]))
def test_pow_is_glsl_pow_bit_for_bit(x, y):
    assert bits([scalar.pow(x, y)]) == bits(glsl.pow(np.array([x]), y))
