"""The WebGL 1 rendering context: the book's ``gl`` object, with WebGL's names, constants and error model.

Every method name and constant mirrors WebGL 1.0 (camelCase, ``gl.TRIANGLES``), so the book's
JavaScript ports line by line. Misuse records INVALID_ENUM / INVALID_VALUE / INVALID_OPERATION
for ``getError`` and does nothing, as WebGL does; only a wrong Python type (WebGL's TypeError)
raises. Float arguments pass through float32 on the way in, as WebGL's GLfloat/GLclampf do.

The context is composed of one mixin per group of calls, each in its own module of tinygl.gl:

    errors.ErrorState               getError and the checks of object arguments (every mixin's base)
    state.FixedFunctionState        enable/disable, viewport, scissor, depth, culling, blending
    parameters.ParameterQueries     getParameter
    buffer_objects.BufferObjects    createBuffer, bindBuffer, bufferData, ...
    vertex_arrays.VertexArrays      vertexAttribPointer, enableVertexAttribArray, vertexAttrib*
    shader_objects.ShaderObjects    createShader, shaderSource, compileShader, ...
    program_objects.ProgramObjects  createProgram, linkProgram, useProgram, locations, ...
    uniforms.UniformCalls           uniform*, uniformMatrix*fv, getUniform
    draws.DrawCalls                 drawArrays, drawElements: validation, vertex decoding, the pipeline call
    pixels.PixelCalls               clear, readPixels, pixelStorei
    stencil.StencilCalls            stencilFunc/Op/Mask(Separate), clearStencil
    framebuffer_objects.FramebufferObjects  framebuffers, renderbuffers, their attachments and status
    extensions.Extensions           getSupportedExtensions, getExtension, getShaderPrecisionFormat
    vertex_array_objects.VertexArrayObjects  OES_vertex_array_object and ANGLE_instanced_arrays' state
    textures.TextureCalls           createTexture, bindTexture, texImage2D, texParameteri, generateMipmap, ...

Call arguments convert to WebGL types in arguments.py; implementation limits are in limits.py.
"""
from __future__ import annotations

from types import SimpleNamespace
from typing import Any

from tinygl.core import enums as E
from tinygl.gl.arguments import INT32_MAX, INT32_MIN, as_glint
from tinygl.gl.buffer_objects import BufferObjects
from tinygl.gl.draws import MODES, DrawCalls
from tinygl.gl.extensions import Extensions
from tinygl.gl.vertex_array_objects import VertexArrayObjects
from tinygl.gl.framebuffer import Framebuffer
from tinygl.gl.framebuffer_objects import FramebufferObjects
from tinygl.gl.limits import (MAX_BUFFER_BYTES, MAX_DRAW_VERTICES, MAX_READ_PIXELS, MAX_TEXTURE_UNITS,
                              MAX_VIEWPORT, RENDERER, SHADING_LANGUAGE_VERSION, VENDOR, VERSION,
                              VIEWPORT_BOUNDS)
from tinygl.gl.parameters import ParameterQueries
from tinygl.gl.pixels import CLEAR_BITS, PixelCalls
from tinygl.gl.program_objects import ProgramObjects
from tinygl.gl.shader_objects import Shader, ShaderObjects
from tinygl.gl.state import BLEND_EQUATIONS, BLEND_FACTORS, CAP_FIELDS, DEPTH_FUNCS, FixedFunctionState
from tinygl.gl.stencil import StencilCalls
from tinygl.gl.textures import TextureCalls
from tinygl.gl.uniforms import UniformCalls
from tinygl.gl.vertex_arrays import VertexArrays, VertexAttrib
from tinygl.pipeline.band_threads import check_threads

# The names this module has always offered (limits, enum sets, object classes), now defined beside their calls.
__all__ = ["WebGLRenderingContext", "create_context", "Shader", "VertexAttrib", "MAX_VIEWPORT", "VIEWPORT_BOUNDS",
           "MAX_TEXTURE_UNITS", "MAX_BUFFER_BYTES", "MAX_DRAW_VERTICES", "MAX_READ_PIXELS", "MODES", "DEPTH_FUNCS",
           "BLEND_FACTORS", "BLEND_EQUATIONS", "CAP_FIELDS", "CLEAR_BITS", "VENDOR", "RENDERER",
           "VERSION", "SHADING_LANGUAGE_VERSION", "INT32_MIN", "INT32_MAX"]


class WebGLRenderingContext(FixedFunctionState, ParameterQueries, BufferObjects, VertexArrays, ShaderObjects,
                            ProgramObjects, UniformCalls, DrawCalls, PixelCalls, StencilCalls, FramebufferObjects,
                            Extensions, VertexArrayObjects, TextureCalls):
    """A WebGL 1 context drawing into an RGB565 + depth16 (+ stencil8) Framebuffer of width x height pixels
    (antialiased: four samples per pixel, resolved to the panel plane), or into a bound framebuffer object."""

    def __init__(self, width: int, height: int, stencil: bool = False, antialias: bool = False,
                 threads: int = 1) -> None:
        width, height = as_glint(width), as_glint(height)
        self.render_threads = check_threads(threads)
        if not (1 <= width <= MAX_VIEWPORT and 1 <= height <= MAX_VIEWPORT):
            raise ValueError(f"context size must be 1..{MAX_VIEWPORT} x 1..{MAX_VIEWPORT}, got {width} x {height}")
        self.drawingBufferWidth = width
        self.drawingBufferHeight = height
        self.canvas = SimpleNamespace(width=width, height=height)
        self.default_framebuffer = Framebuffer(width, height, stencil=bool(stencil), antialias=bool(antialias))
        self._init_errors()
        self._init_stencil()
        self._init_framebuffers()
        self._init_extensions()
        self._init_state(width, height)
        self._init_pixels()
        self._init_buffers()
        self._init_vertex_arrays()
        self._init_vertex_array_objects()
        self._init_programs()
        self._init_textures()

    def isContextLost(self) -> bool:
        """A software context is never lost."""
        return False

    def getContextAttributes(self) -> dict[str, Any]:
        """The drawing buffer as created: RGB565 without alpha, 16-bit depth, stencil8 and 4-sample antialiasing if
        asked for."""
        fb = self.default_framebuffer
        return {"alpha": False, "depth": True, "stencil": fb.has_stencil, "antialias": fb.samples > 0,
                "premultipliedAlpha": True,
                "preserveDrawingBuffer": True, "failIfMajorPerformanceCaveat": False, "desynchronized": False,
                "powerPreference": "default"}

    def finish(self) -> None:
        """Drawing is synchronous: nothing to wait for."""

    def flush(self) -> None:
        """Drawing is synchronous: nothing to flush."""

    def __repr__(self) -> str:
        return f"<WebGLRenderingContext {self.drawingBufferWidth}x{self.drawingBufferHeight}>"


# Every WebGL constant as an attribute of the context (gl.TRIANGLES), as the book writes them.
for _name in dir(E):
    if _name.isupper():
        setattr(WebGLRenderingContext, _name, getattr(E, _name))
del _name
# Not WebGL constants (undefined, hence falsy, in a browser), but the book writes gl.depthMask(gl.FALSE)
# (in its blending section); desktop GL's values keep such lines working unchanged.
WebGLRenderingContext.FALSE = 0  # type: ignore[attr-defined]
WebGLRenderingContext.TRUE = 1  # type: ignore[attr-defined]


def create_context(width: int, height: int, *, stencil: bool = False, antialias: bool = False,
                   debug: bool = False, threads: int = 1) -> WebGLRenderingContext:
    """A WebGL 1 context over a width x height RGB565 framebuffer (WebGLUtils.setupWebGL(canvas) in the book).

    ``stencil=True`` adds a STENCIL_INDEX8 plane, as WebGL's context attribute does. ``antialias=True`` gives
    the default framebuffer four samples per pixel (SAMPLES 4, SAMPLE_BUFFERS 1; tinygl.core.multisample): every
    draw runs once per sample, and the panel plane is their box-filtered resolve whenever it is read
    (tinygl.framebuffer, readPixels, copyTex*Image2D). WebGL's default is antialias true; tinygl's is False,
    because it costs about four times the drawing. ``debug=True``: the first GL error raises
    tinygl.gl.debug.GLDebugError with the call and the reason. ``threads`` (1..16, default 1): draws of compiled
    programs' triangles are cut into that many horizontal bands, drawn at once on as many threads, with the same
    pixels as one thread (tinygl.pipeline.band_threads); other draws run on one thread.
    """
    cls = WebGLRenderingContext
    if debug:
        from tinygl.gl.debug import DebugContext  # imports this module
        cls = DebugContext
    return cls(width, height, stencil=stencil, antialias=antialias, threads=threads)
