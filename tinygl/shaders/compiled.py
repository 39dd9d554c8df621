"""The compiled shader form: a shader as a function of one vertex or one fragment, which numba compiles.

Beside the batch form (``@vertex_shader`` / ``@fragment_shader`` over whole arrays), a shader can be
written per vertex or per fragment over GLSL-like scalars and tuples (tinygl.shaders.scalar):

    @compiled_vertex_shader(attributes={"vPosition": "vec4"}, uniforms={"mvp": "mat4"}, varyings={"fColor": "vec4"})
    def vs(a, u):
        return mul(u.mvp, a.vPosition), ((1.0, 0.0, 0.0, 1.0),)

``a``, ``u`` (and a fragment shader's ``v``) are named tuples of the declared names: a float is a float, a
vecN an N-tuple, a matN an N*N tuple in mathematical row-major order, an int or sampler an int, a bool a
bool. A vertex shader returns (gl_Position, varyings) with the varyings a tuple in declaration order;
a fragment shader ``fs(v, u, b)`` returns its colour (r, g, b, a), or (colour, discard) when declared
``discard=True``; ``b`` has FragCoord (x, y, z, w), FrontFacing and PointCoord (s, t). The function must be
compilable by numba (nopython mode); under NUMBA_DISABLE_JIT=1 it runs as plain Python with the same results.

A program of compiled shaders draws triangles through one fused loop per program (tinygl.pipeline.fused:
rasterize, early depth, interpolate, shade, store, no per-fragment arrays); points and lines, and calls
of the batch contract (Program.run_vertex / run_fragment), run the same compiled functions over arrays.
Either shader of a program may be of either form.
"""
from __future__ import annotations

from typing import Any, Callable, Mapping

import numpy as np
from numba import njit

from tinygl.gl.program import (PER_VERTEX_WIDTHS, FragmentShader, ShaderError, VertexShader, glsl_type)
from tinygl.pipeline import fused

__all__ = ["compiled_vertex_shader", "compiled_fragment_shader", "CompiledVertexShader", "CompiledFragmentShader"]


def _compile(shader: Any, fn: Callable) -> None:
    """Attach the numba-compiled per-item function (``kernel``) and its Python source (``kernel_py``)."""
    if not callable(fn):
        raise TypeError(f"@compiled_{shader.role}_shader(...) must decorate a function, got {type(fn).__name__}")
    shader.kernel_py = fn
    shader.kernel = njit(cache=True)(fn)
    shader.name = getattr(fn, "__name__", repr(fn))
    shader.__doc__ = getattr(fn, "__doc__", None)
    shader.__wrapped__ = fn


def _uniform_types(shader: Any) -> dict[str, Any]:
    return {name: glsl_type(t) for name, t in shader.uniforms.items()}


class CompiledVertexShader(VertexShader):
    """A vertex shader of the compiled form: ``kernel(a, u) -> (position, varyings tuple)`` per vertex."""

    def __init__(self, fn: Callable, attributes: Mapping[str, str] | None, uniforms: Mapping[str, str] | None,
                 varyings: Mapping[str, str] | None) -> None:
        self.name = getattr(fn, "__name__", "?")   # read by repr() while the base class validates
        super().__init__(self._over_arrays, attributes, uniforms, varyings)
        _compile(self, fn)

    def _over_arrays(self, a: dict, u: dict) -> tuple:
        """The batch contract: the compiled function over every row of the attribute arrays."""
        layout = [(name, PER_VERTEX_WIDTHS[t]) for name, t in self.varyings.items()]
        types = _uniform_types(self)
        module = fused.kernel_module(self, None, layout, types)
        n = next(iter(a.values())).shape[0] if a else 1
        position, table = fused.run_vertices(module, self, a, fused.pack_uniforms(fused.uniform_layout(types), u), n,
                                             sum(w for _, w in layout))
        out, col = {}, 0
        for name, w in layout:
            out[name] = table[:, col:col + w]
            col += w
        return position, out


class CompiledFragmentShader(FragmentShader):
    """A fragment shader of the compiled form: ``kernel(v, u, b) -> colour`` (or ``(colour, discard)``) per fragment."""

    def __init__(self, fn: Callable, uniforms: Mapping[str, str] | None, varyings: Mapping[str, str] | None,
                 discard: bool = False, derivatives: bool = False) -> None:
        self.name = getattr(fn, "__name__", "?")   # read by repr() while the base class validates
        super().__init__(self._over_arrays, None, uniforms, varyings, discard)
        if not isinstance(derivatives, bool):
            raise ShaderError(f"fragment shader '{self.name}': derivatives must be True or False, got {derivatives!r}")
        self.derivatives = derivatives
        _compile(self, fn)

    def _over_arrays(self, v: dict, u: dict, b: Any) -> Any:
        """The batch contract: the compiled function over every fragment of the batch."""
        layout = [(name, PER_VERTEX_WIDTHS[t]) for name, t in self.varyings.items()]
        types = _uniform_types(self)
        module = fused.kernel_module(None, self, layout, types)
        m = int(np.shape(b.FrontFacing)[0])
        values = (np.concatenate([np.asarray(v[name], np.float64).reshape(m, w) for name, w in layout], axis=1)
                  if layout else np.zeros((m, 1)))
        point_coord = b.PointCoord if b.PointCoord is not None else np.zeros((m, 2))
        colors, discard = fused.shade_rows(module, values, b.FragCoord, b.FrontFacing, point_coord,
                                           fused.pack_uniforms(fused.uniform_layout(types), u))
        return (colors, discard) if self.discard else colors

    def nan_error(self, count: int) -> ShaderError:
        """The error of a draw whose kept fragments got NaN colours (as the batch path reports it)."""
        return ShaderError(f"fragment shader '{self.name}' returned NaN colour components for {count} fragments")


def compiled_vertex_shader(attributes: Mapping[str, str] | Callable | None = None,
                           uniforms: Mapping[str, str] | None = None, varyings: Mapping[str, str] | None = None) -> Any:
    """Declare a per-vertex function ``fn(a, u) -> (gl_Position, varyings tuple)`` as a compiled vertex shader
    (bare ``@compiled_vertex_shader`` for one without declarations)."""
    if callable(attributes) and uniforms is None and varyings is None:
        return CompiledVertexShader(attributes, None, None, None)
    return lambda fn: CompiledVertexShader(fn, attributes, uniforms, varyings)  # type: ignore[arg-type]


def compiled_fragment_shader(varyings: Mapping[str, str] | Callable | None = None,
                             uniforms: Mapping[str, str] | None = None, discard: bool = False,
                             derivatives: bool = False) -> Any:
    """Declare a per-fragment function ``fn(v, u, b) -> colour`` (``(colour, discard)`` with ``discard=True``;
    bare ``@compiled_fragment_shader`` for one without declarations). ``derivatives=True`` adds ``b.dFdx`` and
    ``b.dFdy``: the varyings' differences over the fragment's 2x2 quad (on triangles; zero on points and lines)."""
    if callable(varyings) and uniforms is None:
        return CompiledFragmentShader(varyings, None, None, discard, derivatives)
    return lambda fn: CompiledFragmentShader(fn, uniforms, varyings, discard, derivatives)  # type: ignore[arg-type]
