"""GLSL ES texture lookups and OES_standard_derivatives for batch shaders (re-exported by tinygl.shaders.glsl).

A fragment shader's rows come as 2x2 quads (TL, TR, BL, BR in window x, y: tinygl.pipeline.raster), so
``dFdx(v)`` is the difference along the fragment's own row of the quad (TR - TL or BR - BL) and ``dFdy(v)`` along
its own column (BL - TL or BR - TR): "fine" derivatives, as llvmpipe's dFdx/dFdy are. texture2D's level of detail
uses the quad's coarse derivatives (TR - TL, BL - TL for all four), as llvmpipe's sampler does
(tinygl.pipeline.sampler). Draws shade quads only for fragment shaders that need them: one with a sampler
uniform, or one declared ``derivatives=True`` (GLSL's ``#extension GL_OES_standard_derivatives``); dFdx in any
other raises. A sampler uniform arrives as a ``sampler.BoundTexture``; in a vertex shader there are
no derivatives: lookups use LOD 0, and texture2DLod / textureCubeLod give it explicitly. As in GLSL ES 1.00
without EXT_shader_texture_lod, the Lod functions are vertex-shader only and the bias argument fragment-only.
"""
from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any, Iterator

import numpy as np

from tinygl.pipeline import sampler as S

ArrayLike = Any
# Whether the fragment shader running now has its rows in 2x2 quads: set by Program.run_fragment around the
# call (None outside a shader call: arrays handed to dFdx directly are taken as quads). Call state, not context
# state: set and reset around each shader call, per thread.
_ROWS_ARE_QUADS: ContextVar[bool | None] = ContextVar("rows_are_quads", default=None)


@contextmanager
def in_quads(quads: bool) -> Iterator[None]:
    """Run a fragment shader call knowing whether its rows are 2x2 quads (derivatives need them)."""
    token = _ROWS_ARE_QUADS.set(quads)
    try:
        yield
    finally:
        _ROWS_ARE_QUADS.reset(token)

__all__ = ["dFdx", "dFdy", "fwidth", "texture2D", "texture2DProj", "texture2DLod", "texture2DProjLod",
           "textureCube", "textureCubeLod", "in_quads"]


def _quad_rows(v: ArrayLike, what: str) -> np.ndarray | None:
    """v as (M, k) rows of whole quads, or None for a constant (one value for every fragment)."""
    if _ROWS_ARE_QUADS.get() is False:
        raise ValueError(f"{what} needs the fragment shader declared @fragment_shader(..., derivatives=True) "
                         f"(GLSL's #extension GL_OES_standard_derivatives : enable)")
    a = np.asarray(v, dtype=np.float64)
    if a.ndim <= 1 and a.shape != (0,):
        return None
    if a.ndim != 2 or a.shape[0] % 4:
        raise ValueError(f"{what} needs per-fragment rows (M, k) of a fragment shader (whole 2x2 quads), "
                         f"got shape {a.shape}")
    return a


def _fine_difference(v: ArrayLike, step: int, what: str) -> np.ndarray:
    """Per fragment, the quad's difference along x (step 1: its row) or y (step 2: its column)."""
    a = _quad_rows(v, what)
    if a is None:
        return np.zeros_like(np.asarray(v, dtype=np.float64))
    out = np.empty_like(a)
    firsts = (0, 2) if step == 1 else (0, 1)  # the TL/BL (x) or TL/TR (y) pixel of each difference
    for first in firsts:
        d = a[first + step::4] - a[first::4]
        out[first::4] = d
        out[first + step::4] = d
    return out


def dFdx(v: ArrayLike) -> np.ndarray:
    """d v / d window x per fragment: right minus left pixel of its row of the quad (0 for a constant)."""
    return _fine_difference(v, 1, "dFdx")


def dFdy(v: ArrayLike) -> np.ndarray:
    """d v / d window y per fragment: upper minus lower pixel of its column of the quad (0 for a constant)."""
    return _fine_difference(v, 2, "dFdy")


def fwidth(v: ArrayLike) -> np.ndarray:
    """abs(dFdx(v)) + abs(dFdy(v))."""
    return np.abs(dFdx(v)) + np.abs(dFdy(v))


def _bound(sampler: Any, cube: bool, fn: str) -> S.BoundTexture:
    if not isinstance(sampler, S.BoundTexture):
        raise TypeError(f"{fn}: the first argument must be the sampler uniform (u['name']), got "
                        f"{type(sampler).__name__}")
    if sampler.cube != cube:
        raise TypeError(f"{fn} needs a {'samplerCube' if cube else 'sampler2D'} uniform, got a "
                        f"{'samplerCube' if sampler.cube else 'sampler2D'}")
    return sampler


def _coords(coord: ArrayLike, width: int, fn: str) -> tuple[np.ndarray, bool]:
    """(M, width) contiguous float64 coordinates and whether a single (width,) vector was given."""
    c = np.asarray(coord, dtype=np.float64)
    if c.shape[-1:] != (width,) or c.ndim not in (1, 2):
        raise ValueError(f"{fn}: coordinates must be (M, {width}) or ({width},), got shape {c.shape}")
    return np.ascontiguousarray(c.reshape(-1, width)), c.ndim == 1


def _lods(sampler: S.BoundTexture, rows: np.ndarray, single: bool, bias: ArrayLike | None, cube: bool,
          fn: str) -> np.ndarray:
    """Implicit LOD per row (+ bias) in a fragment shader; LOD 0 in a vertex shader."""
    m = rows.shape[0]
    if sampler.stage == "vertex":
        if bias is not None:
            raise ValueError(f"{fn}: the bias argument is not accepted in a vertex shader (GLSL ES 1.00 8.7)")
        return np.zeros(m)
    lods = np.full(m, S.LOD_MAGNIFY)
    if not single:
        if m % 4:
            raise ValueError(f"{fn}: a fragment shader's coordinates come in whole 2x2 quads, got {m} rows")
        (S.pixel_lods_cube if cube else S.quad_lods_2d)(sampler.levels, rows, lods)
    if bias is not None:
        lods = lods + np.broadcast_to(np.asarray(bias, np.float64).reshape(-1), (m,))
    return lods


def _sample(sampler: S.BoundTexture, rows: np.ndarray, single: bool, lods: np.ndarray, cube: bool) -> np.ndarray:
    out = np.empty((rows.shape[0], 4))
    (S.sample_cube_rows if cube else S.sample_2d_rows)(sampler.texels, sampler.levels, sampler.params, rows,
                                                        np.ascontiguousarray(lods), out)
    return out[0] if single else out


def _explicit(sampler: S.BoundTexture, lod: ArrayLike, m: int, fn: str) -> np.ndarray:
    if sampler.stage != "vertex":
        raise ValueError(f"{fn} is a vertex-shader function in GLSL ES 1.00 (EXT_shader_texture_lod is not "
                         f"offered); in a fragment shader use the bias argument of the function without Lod")
    return np.ascontiguousarray(np.broadcast_to(np.asarray(lod, np.float64).reshape(-1), (m,)))


def _projected(coord: ArrayLike, fn: str) -> tuple[np.ndarray, bool]:
    """(s/q, t/q) of vec3 (q = p) or vec4 (q = w) coordinates."""
    c = np.asarray(coord, dtype=np.float64)
    if c.shape[-1:] not in ((3,), (4,)) or c.ndim not in (1, 2):
        raise ValueError(f"{fn}: coordinates must be vec3 or vec4 rows, got shape {c.shape}")
    rows = c.reshape(-1, c.shape[-1])
    with np.errstate(divide="ignore", invalid="ignore"):
        st = rows[:, :2] / rows[:, -1:]
    return np.ascontiguousarray(st), c.ndim == 1


def texture2D(sampler: Any, coord: ArrayLike, bias: ArrayLike | None = None) -> np.ndarray:
    """GLSL texture2D: (M, 4) RGBA of a sampler2D at (M, 2) coordinates (a (2,) vector gives (4,))."""
    tex = _bound(sampler, False, "texture2D")
    rows, single = _coords(coord, 2, "texture2D")
    return _sample(tex, rows, single, _lods(tex, rows, single, bias, False, "texture2D"), False)


def texture2DProj(sampler: Any, coord: ArrayLike, bias: ArrayLike | None = None) -> np.ndarray:
    """GLSL texture2DProj: texture2D at (s/q, t/q) of vec3 (q = p) or vec4 (q = w) coordinates."""
    tex = _bound(sampler, False, "texture2DProj")
    rows, single = _projected(coord, "texture2DProj")
    return _sample(tex, rows, single, _lods(tex, rows, single, bias, False, "texture2DProj"), False)


def texture2DLod(sampler: Any, coord: ArrayLike, lod: ArrayLike) -> np.ndarray:
    """GLSL texture2DLod (vertex shaders): texture2D with an explicit level of detail."""
    tex = _bound(sampler, False, "texture2DLod")
    rows, single = _coords(coord, 2, "texture2DLod")
    return _sample(tex, rows, single, _explicit(tex, lod, rows.shape[0], "texture2DLod"), False)


def texture2DProjLod(sampler: Any, coord: ArrayLike, lod: ArrayLike) -> np.ndarray:
    """GLSL texture2DProjLod (vertex shaders)."""
    tex = _bound(sampler, False, "texture2DProjLod")
    rows, single = _projected(coord, "texture2DProjLod")
    return _sample(tex, rows, single, _explicit(tex, lod, rows.shape[0], "texture2DProjLod"), False)


def textureCube(sampler: Any, direction: ArrayLike, bias: ArrayLike | None = None) -> np.ndarray:
    """GLSL textureCube: (M, 4) RGBA of a samplerCube in (M, 3) directions."""
    tex = _bound(sampler, True, "textureCube")
    rows, single = _coords(direction, 3, "textureCube")
    return _sample(tex, rows, single, _lods(tex, rows, single, bias, True, "textureCube"), True)


def textureCubeLod(sampler: Any, direction: ArrayLike, lod: ArrayLike) -> np.ndarray:
    """GLSL textureCubeLod (vertex shaders)."""
    tex = _bound(sampler, True, "textureCubeLod")
    rows, single = _coords(direction, 3, "textureCubeLod")
    return _sample(tex, rows, single, _explicit(tex, lod, rows.shape[0], "textureCubeLod"), True)
