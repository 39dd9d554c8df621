"""GLSL ES texture lookups for compiled shaders (re-exported by tinygl.shaders.scalar).

A sampler uniform reaches a compiled shader as a ``Sampler`` (fused_types.SAMPLER_FIELDS: its unit's texture packed
as tinygl.pipeline.sampler packs it, plus the quad-recording context of tinygl.pipeline.quad_lod). The functions call
the sampler's scalar filtering code with the level of detail the batch form (tinygl.shaders.glsl_texture) computes
— per 2x2 quad from the coarse derivatives in a fragment shader, 0 in a vertex shader — so both forms give the same
bits. As in GLSL ES 1.00 without EXT_shader_texture_lod, the Lod functions are for vertex shaders and the bias for
fragment shaders. The public functions are inlined into the shader (``inline="always"``) and hand the sampler's
arrays to leaf functions without reference counting, so a lookup costs no per-call bookkeeping; a fragment shader's
lookup is one call taking them behind one pointer (the sampler's ``arrays``): numba passes every field of an array
argument on the stack, about 40 words for the five arrays a lookup uses.
"""
from __future__ import annotations

import math

from numba import njit, types

from tinygl.pipeline import quad_lod as Q
from tinygl.pipeline import sampler as S
from tinygl.pipeline.fused_calls import unstash

__all__ = ["texture2D", "texture2DProj", "texture2DLod", "texture2DProjLod", "textureCube", "textureCubeLod"]

# What a sampler's ``arrays`` points to: its texels, levels and params (tinygl.pipeline.sampler.pack) and quad_lod's
# ctx and rec.
LOOKUP_ARRAYS = types.Tuple((types.uint8[::1], types.int64[:, ::1], types.int64[::1], types.float64[::1],
                             types.float64[:, :, ::1]))


@njit(cache=True, _nrt=False, inline="always")
def _quotient(a: float, b: float) -> float:
    """a / b with numpy's results for b = 0 (inf or NaN), which numba's division would raise on."""
    if b == 0.0:
        if a != a or a == 0.0:
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)
    return a / b


@njit(cache=True, _nrt=False)
def _implicit_2d(arrays, s: float, t: float, use_bias: bool, bias: float):
    """A 2D lookup at (s, t) with the quad's LOD (quad_lods_2d's formula) + bias in a fragment shader's final run,
    LOD 0 in a vertex shader; one call with the LOD and the filtering inlined (each call costs)."""
    texels, levels, params, ctx, rec = unstash(arrays, LOOKUP_ARRAYS)
    lod = 0.0
    if ctx[Q.C_MODE] != Q.MODE_VERTEX:
        lod = Q.quad_lod_2d(ctx, rec, levels, Q.next_lookup(ctx, rec, s, t, 0.0), s, t)
    if use_bias:
        lod = lod + bias
    return S.filter_2d(texels, levels, params, s, t, lod)


@njit(cache=True, _nrt=False)
def _implicit_cube(arrays, x: float, y: float, z: float, use_bias: bool, bias: float):
    """A cube lookup with its own pixel's LOD from the quad's coarse derivatives (pixel_lods_cube's formula)."""
    texels, levels, params, ctx, rec = unstash(arrays, LOOKUP_ARRAYS)
    lod = 0.0
    if ctx[Q.C_MODE] != Q.MODE_VERTEX:
        x0, y0, z0, x1, y1, z1, x2, y2, z2 = Q.quad_coordinates(ctx, rec, Q.next_lookup(ctx, rec, x, y, z), x, y, z)
        lod = S.lod_cube(levels, x, y, z, x1 - x0, y1 - y0, z1 - z0, x2 - x0, y2 - y0, z2 - z0)
    if use_bias:
        lod = lod + bias
    return S.sample_cube(texels, levels, params, x, y, z, lod)


@njit(cache=True, inline="always")
def _lookup_2d(sampler, s: float, t: float, bias):
    if sampler.cube:
        raise TypeError("texture2D needs a sampler2D uniform")
    if sampler.recorder is not None:   # known when compiling: the run's other work is dead code there
        Q.record_lookup_2d(sampler.ctx, sampler.rec, sampler.levels, s, t)   # (0, 0, 0, 1): nothing sampled
        return 0.0, 0.0, 0.0, 1.0
    if bias is None:
        return _implicit_2d(sampler.arrays, s, t, False, 0.0)
    if sampler.ctx[Q.C_MODE] == Q.MODE_VERTEX:
        raise ValueError("texture2D: the bias argument is not accepted in a vertex shader (GLSL ES 1.00 8.7)")
    return _implicit_2d(sampler.arrays, s, t, True, bias)


@njit(cache=True, inline="always")
def _explicit_2d(sampler, s: float, t: float, lod: float):
    if sampler.cube:
        raise TypeError("texture2DLod needs a sampler2D uniform")
    if sampler.ctx[Q.C_MODE] != Q.MODE_VERTEX:
        raise ValueError("texture2DLod is a vertex-shader function in GLSL ES 1.00 (EXT_shader_texture_lod is not "
                         "offered); in a fragment shader use the bias argument of texture2D")
    return S.sample_2d(sampler.texels, sampler.levels, sampler.params, s, t, lod)


@njit(cache=True, inline="always")
def texture2D(sampler, coord, bias=None):
    """GLSL texture2D(sampler, vec2 coord [, float bias]) -> (r, g, b, a)."""
    return _lookup_2d(sampler, coord[0], coord[1], bias)


@njit(cache=True, inline="always")
def texture2DProj(sampler, coord, bias=None):
    """GLSL texture2DProj: texture2D at (s/q, t/q) of a vec3 (q = p) or vec4 (q = w) coordinate."""
    q = coord[len(coord) - 1]
    return _lookup_2d(sampler, _quotient(coord[0], q), _quotient(coord[1], q), bias)


@njit(cache=True, inline="always")
def texture2DLod(sampler, coord, lod: float):
    """GLSL texture2DLod (vertex shaders): texture2D with an explicit level of detail."""
    return _explicit_2d(sampler, coord[0], coord[1], lod)


@njit(cache=True, inline="always")
def texture2DProjLod(sampler, coord, lod: float):
    """GLSL texture2DProjLod (vertex shaders)."""
    q = coord[len(coord) - 1]
    return _explicit_2d(sampler, _quotient(coord[0], q), _quotient(coord[1], q), lod)


@njit(cache=True, inline="always")
def textureCube(sampler, direction, bias=None):
    """GLSL textureCube(sampler, vec3 direction [, float bias]) -> (r, g, b, a)."""
    if not sampler.cube:
        raise TypeError("textureCube needs a samplerCube uniform")
    x, y, z = direction[0], direction[1], direction[2]
    if sampler.recorder is not None:
        Q.record_lookup(sampler.ctx, sampler.rec, x, y, z)   # its LOD is each pixel's own: nothing per quad
        return 0.0, 0.0, 0.0, 1.0
    if bias is None:
        return _implicit_cube(sampler.arrays, x, y, z, False, 0.0)
    if sampler.ctx[Q.C_MODE] == Q.MODE_VERTEX:
        raise ValueError("textureCube: the bias argument is not accepted in a vertex shader (GLSL ES 1.00 8.7)")
    return _implicit_cube(sampler.arrays, x, y, z, True, bias)


@njit(cache=True, inline="always")
def textureCubeLod(sampler, direction, lod: float):
    """GLSL textureCubeLod (vertex shaders)."""
    if not sampler.cube:
        raise TypeError("textureCubeLod needs a samplerCube uniform")
    if sampler.ctx[Q.C_MODE] != Q.MODE_VERTEX:
        raise ValueError("textureCubeLod is a vertex-shader function in GLSL ES 1.00 (EXT_shader_texture_lod is not "
                         "offered); in a fragment shader use the bias argument of textureCube")
    return S.sample_cube(sampler.texels, sampler.levels, sampler.params, direction[0], direction[1], direction[2],
                         lod)
