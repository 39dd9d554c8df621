"""getParameter: every state value and implementation limit WebGL 1 can query, as one table of getters.

Each entry maps a pname to a function of the context returning the value in WebGL's return type
(GLint / GLfloat / GLboolean, Int32Array / Float32Array as int32 / float32 numpy arrays, strings).
"""
from __future__ import annotations

from typing import Any, Callable, Sequence

import numpy as np

from tinygl.core import enums as E
from tinygl.gl.arguments import as_glint
from tinygl.gl.errors import ErrorState
from tinygl.gl.limits import (MAX_CUBE_MAP_TEXTURE_SIZE, MAX_TEXTURE_SIZE, MAX_TEXTURE_UNITS, MAX_VIEWPORT,
                              RENDERER, SHADING_LANGUAGE_VERSION, VENDOR, VERSION)
from tinygl.gl.pixels import PIXEL_STORE_DEFAULTS
from tinygl.gl.program import MAX_VERTEX_ATTRIBS
from tinygl.gl.state import CAP_FIELDS
from tinygl.gl.textures import TEXTURE_PARAMETERS
from tinygl.gl.vertex_array_objects import VERTEX_ARRAY_BINDING_OES
from tinygl.pipeline import fixed


class ParameterQueries(ErrorState):
    """getParameter over the PARAMETERS table."""

    def getParameter(self, pname: int) -> Any:
        """The state or limit named by pname, in WebGL's return types (INVALID_ENUM and None if unknown)."""
        getter = PARAMETERS.get(as_glint(pname))
        if getter is None:
            self._record(E.INVALID_ENUM)
            return None
        return getter(self)


def _f32s(values: Sequence[float]) -> np.ndarray:
    """A Float32Array result."""
    return np.array(values, dtype=np.float32)


def _i32s(values: Sequence[int]) -> np.ndarray:
    """An Int32Array result."""
    return np.array(values, dtype=np.int32)


def _capability(cap: int) -> Callable[[Any], bool]:
    """getParameter of a capability answers as isEnabled does."""
    return lambda gl: gl.isEnabled(cap)


def _stencil(face: str, field: str) -> Callable[[Any], int]:
    """getParameter of one face's stencil state."""
    return lambda gl: getattr(getattr(gl._state, face), field)


def _bound_bits(index: int) -> Callable[[Any], int]:
    """RED/GREEN/BLUE/ALPHA_BITS of the bound framebuffer (0 for an incomplete one)."""
    def bits(gl: Any) -> int:
        target = gl._peek_target()
        return 0 if target is None else target.bits[index]
    return bits


def _plane_bits(plane: str, count: int) -> Callable[[Any], int]:
    """DEPTH_BITS / STENCIL_BITS of the bound framebuffer: count when it has that plane, else 0."""
    def bits(gl: Any) -> int:
        target = gl._peek_target()
        return count if target is not None and getattr(target, plane).size else 0
    return bits


def _samples(gl: Any) -> int:
    """SAMPLES of the bound framebuffer: 4 on an antialiased default framebuffer, else (objects too) 0."""
    target = gl._peek_target()
    return 0 if target is None else target.samples


def _read_format(gl: Any, default_value: int, fbo_value: int) -> int:
    """IMPLEMENTATION_COLOR_READ_*: the raw RGB565 words on the panel, RGBA/UNSIGNED_BYTE on an object."""
    return default_value if gl._framebuffer is None else fbo_value


def _vertex_array_binding(gl: Any) -> Any:
    """VERTEX_ARRAY_BINDING_OES: the bound vertex array object (None: the default); INVALID_ENUM until
    OES_vertex_array_object is enabled."""
    if "OES_vertex_array_object" not in gl._enabled_extensions:
        gl._record(E.INVALID_ENUM)
        return None
    return gl._vao


def _pixel_store(pname: int) -> Callable[[Any], Any]:
    """getParameter of a pixelStorei parameter answers its current value."""
    return lambda gl: gl._pixel_store[pname]


PARAMETERS: dict[int, Callable[[Any], Any]] = {
    **{cap: _capability(cap) for cap in CAP_FIELDS},
    **{pname: _pixel_store(pname) for pname in PIXEL_STORE_DEFAULTS},
    E.VIEWPORT: lambda gl: _i32s(gl._state.viewport),
    E.SCISSOR_BOX: lambda gl: _i32s(gl._state.scissor_box),
    E.COLOR_CLEAR_VALUE: lambda gl: _f32s(gl._clear_color),
    E.DEPTH_CLEAR_VALUE: lambda gl: gl._clear_depth,
    E.STENCIL_CLEAR_VALUE: lambda gl: gl._clear_stencil,
    **{pname: _stencil("stencil_front", field) for pname, field in (
        (E.STENCIL_FUNC, "func"), (E.STENCIL_REF, "ref"), (E.STENCIL_VALUE_MASK, "value_mask"),
        (E.STENCIL_WRITEMASK, "write_mask"), (E.STENCIL_FAIL, "fail"), (E.STENCIL_PASS_DEPTH_FAIL, "zfail"),
        (E.STENCIL_PASS_DEPTH_PASS, "zpass"))},
    **{pname: _stencil("stencil_back", field) for pname, field in (
        (E.STENCIL_BACK_FUNC, "func"), (E.STENCIL_BACK_REF, "ref"), (E.STENCIL_BACK_VALUE_MASK, "value_mask"),
        (E.STENCIL_BACK_WRITEMASK, "write_mask"), (E.STENCIL_BACK_FAIL, "fail"),
        (E.STENCIL_BACK_PASS_DEPTH_FAIL, "zfail"), (E.STENCIL_BACK_PASS_DEPTH_PASS, "zpass"))},
    E.FRAMEBUFFER_BINDING: lambda gl: gl._framebuffer,
    VERTEX_ARRAY_BINDING_OES: _vertex_array_binding,
    E.RENDERBUFFER_BINDING: lambda gl: gl._renderbuffer,
    E.DEPTH_RANGE: lambda gl: _f32s(gl._state.depth_range),
    E.DEPTH_FUNC: lambda gl: gl._state.depth_func,
    E.DEPTH_WRITEMASK: lambda gl: gl._state.depth_mask,
    E.COLOR_WRITEMASK: lambda gl: list(gl._state.color_mask),
    E.CULL_FACE_MODE: lambda gl: gl._state.cull_face_mode,
    E.FRONT_FACE: lambda gl: gl._state.front_face,
    E.LINE_WIDTH: lambda gl: gl._state.line_width,
    E.POLYGON_OFFSET_FACTOR: lambda gl: gl._state.polygon_offset_factor,
    E.POLYGON_OFFSET_UNITS: lambda gl: gl._state.polygon_offset_units,
    E.BLEND_SRC_RGB: lambda gl: gl._state.blend_src_rgb,
    E.BLEND_DST_RGB: lambda gl: gl._state.blend_dst_rgb,
    E.BLEND_SRC_ALPHA: lambda gl: gl._state.blend_src_alpha,
    E.BLEND_DST_ALPHA: lambda gl: gl._state.blend_dst_alpha,
    E.BLEND_EQUATION_RGB: lambda gl: gl._state.blend_equation_rgb,
    E.BLEND_EQUATION_ALPHA: lambda gl: gl._state.blend_equation_alpha,
    E.BLEND_COLOR: lambda gl: _f32s(gl._state.blend_color),
    E.ARRAY_BUFFER_BINDING: lambda gl: gl._bindings[E.ARRAY_BUFFER],
    E.ELEMENT_ARRAY_BUFFER_BINDING: lambda gl: gl._bindings[E.ELEMENT_ARRAY_BUFFER],
    E.CURRENT_PROGRAM: lambda gl: gl._program,
    E.SUBPIXEL_BITS: lambda gl: fixed.SUBPIXEL_BITS,
    E.DEPTH_BITS: _plane_bits("depth", fixed.DEPTH_BITS),
    E.RED_BITS: _bound_bits(0),
    E.GREEN_BITS: _bound_bits(1),
    E.BLUE_BITS: _bound_bits(2),
    E.ALPHA_BITS: _bound_bits(3),
    E.STENCIL_BITS: _plane_bits("stencil", 8),
    E.SAMPLE_BUFFERS: lambda gl: int(_samples(gl) > 0),
    E.SAMPLES: lambda gl: _samples(gl),
    E.MAX_VIEWPORT_DIMS: lambda gl: _i32s((MAX_VIEWPORT, MAX_VIEWPORT)),
    E.ALIASED_POINT_SIZE_RANGE: lambda gl: _f32s((fixed.POINT_SIZE_MIN, fixed.POINT_SIZE_MAX)),
    E.ALIASED_LINE_WIDTH_RANGE: lambda gl: _f32s((fixed.LINE_WIDTH, fixed.LINE_WIDTH)),
    E.MAX_VERTEX_ATTRIBS: lambda gl: MAX_VERTEX_ATTRIBS,
    E.MAX_VERTEX_UNIFORM_VECTORS: lambda gl: 256,
    E.MAX_FRAGMENT_UNIFORM_VECTORS: lambda gl: 256,
    E.MAX_VARYING_VECTORS: lambda gl: 16,
    E.MAX_TEXTURE_IMAGE_UNITS: lambda gl: MAX_TEXTURE_UNITS,
    E.MAX_VERTEX_TEXTURE_IMAGE_UNITS: lambda gl: MAX_TEXTURE_UNITS,
    E.MAX_COMBINED_TEXTURE_IMAGE_UNITS: lambda gl: MAX_TEXTURE_UNITS,
    E.MAX_TEXTURE_SIZE: lambda gl: MAX_TEXTURE_SIZE,
    E.MAX_CUBE_MAP_TEXTURE_SIZE: lambda gl: MAX_CUBE_MAP_TEXTURE_SIZE,
    **TEXTURE_PARAMETERS,
    E.MAX_RENDERBUFFER_SIZE: lambda gl: MAX_VIEWPORT,
    E.IMPLEMENTATION_COLOR_READ_FORMAT: lambda gl: _read_format(gl, E.RGB, E.RGBA),
    E.IMPLEMENTATION_COLOR_READ_TYPE: lambda gl: _read_format(gl, E.UNSIGNED_SHORT_5_6_5, E.UNSIGNED_BYTE),
    E.COMPRESSED_TEXTURE_FORMATS: lambda gl: np.zeros(0, dtype=np.uint32),
    E.GENERATE_MIPMAP_HINT: lambda gl: gl._hint,
    E.SAMPLE_COVERAGE_VALUE: lambda gl: gl._state.sample_coverage_value,
    E.SAMPLE_COVERAGE_INVERT: lambda gl: gl._state.sample_coverage_invert,
    E.VENDOR: lambda gl: VENDOR,
    E.RENDERER: lambda gl: RENDERER,
    E.VERSION: lambda gl: VERSION,
    E.SHADING_LANGUAGE_VERSION: lambda gl: SHADING_LANGUAGE_VERSION,
}
