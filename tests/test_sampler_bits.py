"""The sampler's filtering holds the bits of its scalar float64 form (main 5530eb9, before its arithmetic moved to
vector lanes and float floors) for every filter, wrap, size and LOD, compiled and with NUMBA_DISABLE_JIT=1.

The reference below is that scalar form, kept here as the independent check (the sampler's own docstring states the
formulas: GL ES 2.0 3.7.7-3.7.9 with llvmpipe's choices); bench/sampler_filter.py times it beside the sampler.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from numba import njit

from tinygl.pipeline import sampler as S

# -- the reference: the scalar filter as it was -----------------------------------------------------------------

_BIG_ENDIAN = sys.byteorder == "big"   # a texel word's byte order


@njit(cache=True, _nrt=False, inline="always")
def _floor_int(u):
    i = int(u)
    return i - 1 if i > u else i


@njit(cache=True, _nrt=False, inline="always")
def _floor(u):
    f = float(int(u))
    return f - 1.0 if f > u else f


@njit(cache=True, _nrt=False, inline="always")
def _finite_coord(s):
    if s != s:
        return 0.0
    return min(max(s, -1e15), 1e15)


@njit(cache=True, _nrt=False, inline="always")
def _reduce(s, mode):
    s = _finite_coord(s)
    if mode == S.REPEAT:
        return s - _floor(s)
    if mode == S.MIRRORED_REPEAT:
        f = s - 2.0 * _floor(0.5 * s)
        return 2.0 - f if f > 1.0 else f
    return s


@njit(cache=True, _nrt=False, inline="always")
def _wrap_nearest(s, n, mode):
    i = _floor_int(s * n)
    if mode == S.REPEAT:
        return i & (n - 1)
    return min(max(i, 0), n - 1)


@njit(cache=True, _nrt=False, inline="always")
def _wrap_linear(s, n, mode):
    u = s * n - 0.5
    i0 = _floor_int(u)
    a = u - i0
    i1 = i0 + 1
    if mode == S.REPEAT:
        return i0 & (n - 1), i1 & (n - 1), a
    return min(max(i0, 0), n - 1), min(max(i1, 0), n - 1), a


@njit(cache=True, _nrt=False, inline="always")
def _channels(p):
    p = np.int64(p)
    if _BIG_ENDIAN:
        return float(p >> 24), float((p >> 16) & 0xFF), float((p >> 8) & 0xFF), float(p & 0xFF)
    return float(p & 0xFF), float((p >> 8) & 0xFF), float((p >> 16) & 0xFF), float(p >> 24)


@njit(cache=True, _nrt=False, inline="always")
def _sample_image(texels, levels, index, s, t, linear, wrap_s, wrap_t):
    words = texels.view(np.uint32)
    off, w, h = levels[index, 0], levels[index, 1], levels[index, 2]
    if not linear:
        r, g, b, a = _channels(words[off + _wrap_nearest(t, h, wrap_t) * w + _wrap_nearest(s, w, wrap_s)])
        return r / 255.0, g / 255.0, b / 255.0, a / 255.0
    i0, i1, a = _wrap_linear(s, w, wrap_s)
    j0, j1, b = _wrap_linear(t, h, wrap_t)
    r00, g00, b00, a00 = _channels(words[off + j0 * w + i0])
    r10, g10, b10, a10 = _channels(words[off + j0 * w + i1])
    r01, g01, b01, a01 = _channels(words[off + j1 * w + i0])
    r11, g11, b11, a11 = _channels(words[off + j1 * w + i1])
    w00 = (1.0 - a) * (1.0 - b)
    w10 = a * (1.0 - b)
    w01 = (1.0 - a) * b
    w11 = a * b
    return ((((w00 * r00 + w10 * r10) + w01 * r01) + w11 * r11) / 255.0,
            (((w00 * g00 + w10 * g10) + w01 * g01) + w11 * g11) / 255.0,
            (((w00 * b00 + w10 * b10) + w01 * b01) + w11 * b11) / 255.0,
            (((w00 * a00 + w10 * a10) + w01 * a01) + w11 * a11) / 255.0)


@njit(cache=True, _nrt=False, inline="always")
def _face_levels(params, base, lod):
    nlev = params[S.P_LEVELS]
    if not lod > 0.0:
        return base, -1, 0.0, params[S.P_MAG] == S.LINEAR
    mode = params[S.P_MIN]
    if mode <= S.LINEAR:
        return base, -1, 0.0, mode == S.LINEAR
    linear = mode == S.LINEAR_MIPMAP_NEAREST or mode == S.LINEAR_MIPMAP_LINEAR
    last = nlev - 1
    if mode <= S.LINEAR_MIPMAP_NEAREST:
        return base + min(_floor_int(min(lod, 1e6) + 0.5), last), -1, 0.0, linear
    lod = min(lod, 1e6)
    level = _floor_int(lod)
    frac = lod - level
    if level >= last:
        return base + last, -1, 0.0, linear
    if frac == 0.0:
        return base + level, -1, 0.0, linear
    return base + level, base + level + 1, frac, linear


@njit(cache=True, _nrt=False, inline="always")
def _sample_face(texels, levels, params, face, s, t, lod, wrap_s, wrap_t):
    first, second, frac, linear = _face_levels(params, face * params[S.P_LEVELS], lod)
    s, t = _reduce(s, wrap_s), _reduce(t, wrap_t)
    r0, g0, b0, a0 = _sample_image(texels, levels, first, s, t, linear, wrap_s, wrap_t)
    if second < 0:
        return r0, g0, b0, a0
    r1, g1, b1, a1 = _sample_image(texels, levels, second, s, t, linear, wrap_s, wrap_t)
    k = 1.0 - frac
    return k * r0 + frac * r1, k * g0 + frac * g1, k * b0 + frac * b1, k * a0 + frac * a1


@njit(cache=True, _nrt=False, inline="always")
def reference_filter_2d(texels, levels, params, s, t, lod):
    """The 2D lookup as the scalar form computed it ((0, 0, 0, 1) for an incomplete texture)."""
    if params[S.P_KIND] != S.KIND_2D:
        return 0.0, 0.0, 0.0, 1.0
    return _sample_face(texels, levels, params, 0, s, t, lod, params[S.P_WRAP_S], params[S.P_WRAP_T])


@njit(cache=True, _nrt=False)
def reference_cube(texels, levels, params, x, y, z, lod):
    """The cube lookup as the scalar form computed it."""
    if params[S.P_KIND] != S.KIND_CUBE:
        return 0.0, 0.0, 0.0, 1.0
    x, y, z = _finite_coord(x), _finite_coord(y), _finite_coord(z)
    face, sc, tc, ma = S.cube_face(x, y, z)
    if ma == 0.0:
        s = t = 0.5
    else:
        s = 0.5 * (sc / abs(ma) + 1.0)
        t = 0.5 * (tc / abs(ma) + 1.0)
    return _sample_face(texels, levels, params, face, s, t, lod, S.CLAMP_TO_EDGE, S.CLAMP_TO_EDGE)


@njit(cache=True, _nrt=False)
def reference_2d_rows(texels, levels, params, coords, lods, out):
    """out[m] = reference_filter_2d(coords[m], lods[m])."""
    for m in range(coords.shape[0]):
        out[m, 0], out[m, 1], out[m, 2], out[m, 3] = reference_filter_2d(texels, levels, params, coords[m, 0],
                                                                         coords[m, 1], lods[m])


@njit(cache=True, _nrt=False)
def reference_cube_rows(texels, levels, params, dirs, lods, out):
    """out[m] = reference_cube(dirs[m], lods[m])."""
    for m in range(dirs.shape[0]):
        out[m, 0], out[m, 1], out[m, 2], out[m, 3] = reference_cube(texels, levels, params, dirs[m, 0], dirs[m, 1],
                                                                    dirs[m, 2], lods[m])


# -- the cases ----------------------------------------------------------------------------------------------------

SPECIAL = [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-300, -1e-300, 1e15, -1e15, 3e17, -7e30, np.inf, -np.inf, np.nan]
LOD_SPECIAL = [0.0, -0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 7.0, 1e6, 1e300, -1.0, S.LOD_MAGNIFY, S.LOD_MINIFY, np.inf,
               -np.inf, np.nan, 5e-324]


def _chain(rng, w: int, h: int, faces: int = 1) -> list[list[np.ndarray]]:
    """faces x the full mip chain of a w x h base (each level half the last, rounded down, at least 1) of random
    bytes."""
    sizes = [(w, h)]
    while sizes[-1] != (1, 1):
        sizes.append((max(sizes[-1][0] // 2, 1), max(sizes[-1][1] // 2, 1)))
    return [[rng.integers(0, 256, (lh, lw, 4), dtype=np.uint8) for lw, lh in sizes] for _ in range(faces)]


def _coords(rng, n: int, sizes: tuple[int, int]) -> np.ndarray:
    """n (s, t) rows: uniform over a few repeats, texel centres and edges of the base level, special values."""
    w, h = sizes
    out = rng.uniform(-3.0, 4.0, (n, 2))
    k = n // 4
    out[:k, 0] = rng.integers(-2 * w, 4 * w, k) / (2.0 * w)
    out[:k, 1] = rng.integers(-2 * h, 4 * h, k) / (2.0 * h)
    j = n // 8
    out[k:k + j] = rng.choice(SPECIAL, (j, 2))
    return out


def _lods(rng, n: int) -> np.ndarray:
    out = rng.uniform(-2.0, 10.0, n)
    out[: n // 4] = rng.integers(-4, 24, n // 4) / 2.0    # whole and half LODs (the rounding and fraction-0 cases)
    out[n // 4: n // 4 + n // 8] = rng.choice(LOD_SPECIAL, n // 8)
    return out


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).view(np.uint64)


FILTER_PAIRS = [(mn, mg) for mn in range(6) for mg in (S.NEAREST, S.LINEAR)]
WRAPS = [(ws, wt) for ws in (S.REPEAT, S.CLAMP_TO_EDGE, S.MIRRORED_REPEAT)
         for wt in (S.REPEAT, S.CLAMP_TO_EDGE, S.MIRRORED_REPEAT)]


def _texture_2d(rng, wrap_s: int, wrap_t: int):
    """A random base size: powers of two (any wrap), else any size 1..37 (CLAMP_TO_EDGE / MIRRORED_REPEAT only)."""
    if S.REPEAT in (wrap_s, wrap_t):
        return int(2 ** rng.integers(0, 7)), int(2 ** rng.integers(0, 7))
    return int(rng.integers(1, 38)), int(rng.integers(1, 38))


def _cases_2d(seed: int, rows: int):
    """(texels, levels, params, coords, lods) of every filter pair x wrap pair, sizes and inputs drawn from seed."""
    rng = np.random.default_rng(seed)
    for mn, mg in FILTER_PAIRS:
        for ws, wt in WRAPS:
            w, h = _texture_2d(rng, ws, wt)
            texels, levels, params = S.pack(_chain(rng, w, h), S.KIND_2D, mn, mg, ws, wt)
            yield texels, levels, params, _coords(rng, rows, (w, h)), _lods(rng, rows)


def _outputs(rows_form, texels, levels, params, inputs, lods) -> np.ndarray:
    """The (n, 4) colours an array form (sampler's or the reference's) gives for the rows of inputs."""
    out = np.empty((len(lods), 4))
    rows_form(texels, levels, params, inputs, lods, out)
    return out


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_filter_2d_bits_match_the_scalar_form(seed):
    for texels, levels, params, coords, lods in _cases_2d(seed, 3000):
        got = _outputs(S.sample_2d_rows, texels, levels, params, coords, lods)
        want = _outputs(reference_2d_rows, texels, levels, params, coords, lods)
        bad = np.flatnonzero((_bits(got) != _bits(want)).any(axis=1))
        assert bad.size == 0, (params.tolist(), levels[0].tolist(), coords[bad[:3]].tolist(), lods[bad[:3]].tolist(),
                               got[bad[:3]].tolist(), want[bad[:3]].tolist())


def test_sample_2d_call_matches_the_scalar_form():
    """The non-inlined entry point (what tests and the batch helpers call) gives the same tuples."""
    texels, levels, params, coords, lods = next(iter(_cases_2d(4, 200)))
    params[S.P_MIN], params[S.P_MAG] = S.LINEAR_MIPMAP_LINEAR, S.LINEAR
    for (s, t), lod in zip(coords, lods):
        assert np.array(S.sample_2d(texels, levels, params, s, t, lod)).view(np.uint64).tolist() == \
            np.array(reference_filter_2d(texels, levels, params, s, t, lod)).view(np.uint64).tolist()


def _cases_cube(seed: int, rows: int):
    rng = np.random.default_rng(seed)
    for mn, mg in FILTER_PAIRS:
        size = int(rng.integers(1, 20))
        texels, levels, params = S.pack(_chain(rng, size, size, 6), S.KIND_CUBE, mn, mg, S.REPEAT, S.REPEAT)
        dirs = rng.uniform(-2.0, 2.0, (rows, 3))
        dirs[: rows // 8] = rng.choice(SPECIAL, (rows // 8, 3))
        dirs[rows // 8: rows // 4] = rng.integers(-2, 3, (rows // 8, 3))     # ties between the axes
        yield texels, levels, params, dirs, _lods(rng, rows)


@pytest.mark.parametrize("seed", [5, 6])
def test_sample_cube_bits_match_the_scalar_form(seed):
    for texels, levels, params, dirs, lods in _cases_cube(seed, 3000):
        got = _outputs(S.sample_cube_rows, texels, levels, params, dirs, lods)
        want = _outputs(reference_cube_rows, texels, levels, params, dirs, lods)
        assert (_bits(got) == _bits(want)).all(), params.tolist()


def test_incomplete_and_mismatched_kinds_are_opaque_black():
    texels, levels, params, coords, lods = next(iter(_cases_2d(7, 64)))
    got = np.empty((64, 4))
    S.sample_cube_rows(texels, levels, params, np.ones((64, 3)), lods, got)   # a 2D texture read as a cube
    assert (got == (0.0, 0.0, 0.0, 1.0)).all()
    S.sample_2d_rows(S.INCOMPLETE_TEXELS, S.INCOMPLETE_LEVELS, S.INCOMPLETE_PARAMS, coords, lods, got)
    assert (got == (0.0, 0.0, 0.0, 1.0)).all()


def lookup_bits(sample_2d_rows, sample_cube_rows) -> list:
    """The output bits of the two array forms given over the JIT-less test's cases (seeds 8 and 9, 40 rows each)."""
    return ([_bits(_outputs(sample_2d_rows, *case)).tolist() for case in _cases_2d(8, 40)] +
            [_bits(_outputs(sample_cube_rows, *case)).tolist() for case in _cases_cube(9, 40)])


# The same lookups with the JIT disabled (every sampler function runs as plain Python), in a child process.
_PLAIN_PYTHON = """
import json, sys
sys.path.insert(0, {tests!r})
from test_sampler_bits import lookup_bits
from tinygl.pipeline import sampler as S
print(json.dumps(lookup_bits(S.sample_2d_rows, S.sample_cube_rows)))
"""


def test_plain_python_gives_the_same_bits():
    tests = os.path.dirname(os.path.abspath(__file__))
    child = subprocess.run([sys.executable, "-c", _PLAIN_PYTHON.format(tests=tests)], capture_output=True, text=True,
                           env={**os.environ, "NUMBA_DISABLE_JIT": "1"}, timeout=600, check=True)
    assert json.loads(child.stdout) == lookup_bits(reference_2d_rows, reference_cube_rows)
