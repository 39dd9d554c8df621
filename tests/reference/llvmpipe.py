"""Render conformance scenes through Mesa's llvmpipe (OpenGL 3.3+ core via moderngl, headless EGL).

The reference side of tests/test_conformance.py and bench/raster.py: a scene (tests/reference/scenes.py)
is drawn into an offscreen RGB8 + DEPTH_COMPONENT16 framebuffer of the panel's size (no alpha
plane, like RGB565), read back as RGBA8, converted to RGB565 by exact rounding and flipped so row 0
is the panel's top row — the layout of ``tinygl.framebuffer(gl)``. Fixed-function state is set
with raw GL calls (through EGL's ``eglGetProcAddress``) using the same WebGL enum values the scene
hands to tinygl; moderngl only compiles the GLSL 330 programs, holds the buffers and issues the draws.
"""
from __future__ import annotations

import ctypes
import functools
import os
from typing import Any, ClassVar

import numpy as np

from tinygl.core import enums as E

# GL 3.x names WebGL lacks.
_GL_RGB8 = 0x8051  # no alpha channel, as tinygl's RGB565 (ALPHA_BITS 0): destination alpha reads as 1
_GL_DEPTH_COMPONENT16 = 0x81A5
_GL_RENDERBUFFER = 0x8D41
_GL_FRAMEBUFFER = 0x8D40
_GL_READ_FRAMEBUFFER = 0x8CA8
_GL_DRAW_FRAMEBUFFER = 0x8CA9
_GL_COLOR_ATTACHMENT0 = 0x8CE0
_GL_DEPTH_ATTACHMENT = 0x8D00
_GL_FRAMEBUFFER_COMPLETE = 0x8CD5
_GL_RENDERBUFFER_DEPTH_SIZE = 0x8D54
_GL_PROGRAM_POINT_SIZE = 0x8642  # core profile: gl_PointSize is ignored unless enabled
_GL_DITHER = 0x0BD0
_GL_DEPTH_COMPONENT = 0x1902
_GL_DEPTH24_STENCIL8 = 0x88F0
_GL_DEPTH_STENCIL_ATTACHMENT = 0x821A

# Capabilities a scene may enable (everything else stays disabled, as WebGL starts, except dither).
_CAPS = (E.DEPTH_TEST, E.CULL_FACE, E.BLEND, E.SCISSOR_TEST, E.POLYGON_OFFSET_FILL, E.STENCIL_TEST)
# Scene.target -> (colour renderbuffer format, depth format, depth attachment point): GL's names of the formats.
_TARGET_FORMATS = {"panel": (_GL_RGB8, _GL_DEPTH_COMPONENT16, _GL_DEPTH_ATTACHMENT),
                   "stencil": (_GL_RGB8, _GL_DEPTH24_STENCIL8, _GL_DEPTH_STENCIL_ATTACHMENT),
                   "RGBA4": (E.RGBA4, _GL_DEPTH_COMPONENT16, _GL_DEPTH_ATTACHMENT),
                   "RGB5_A1": (E.RGB5_A1, _GL_DEPTH_COMPONENT16, _GL_DEPTH_ATTACHMENT),
                   "RGB565": (E.RGB565, _GL_DEPTH_COMPONENT16, _GL_DEPTH_ATTACHMENT)}


# Each 8-bit channel value -> its field of the RGB565 word, by exact rounding: r5 = (r8 * 31 + 127) // 255, etc.
_CHANNEL_565 = [(((np.arange(256) * top + 127) // 255) << shift).astype(np.uint16)
                for top, shift in ((31, 11), (63, 5), (31, 0))]


def rgba8_to_rgb565(rgba: np.ndarray) -> np.ndarray:
    """(…, 4) uint8 RGBA -> (…) uint16 RGB565 by exact rounding: r5 = (r8 * 31 + 127) // 255, etc. (through a
    table per channel: integer division of every pixel took 11 ms of a 480x320 frame, the table 1.6)."""
    rgba = np.asarray(rgba, dtype=np.uint8)
    r, g, b = _CHANNEL_565
    return r[rgba[..., 0]] | g[rgba[..., 1]] | b[rgba[..., 2]]


class _RawGL:
    """The handful of GL entry points moderngl does not wrap the way the scenes need (16-bit depth, raw state)."""

    _SIGNATURES: ClassVar[dict[str, tuple]] = {
        "glGenRenderbuffers": (None, ctypes.c_int, ctypes.POINTER(ctypes.c_uint)),
        "glBindRenderbuffer": (None, ctypes.c_uint, ctypes.c_uint),
        "glRenderbufferStorage": (None, ctypes.c_uint, ctypes.c_uint, ctypes.c_int, ctypes.c_int),
        "glGetRenderbufferParameteriv": (None, ctypes.c_uint, ctypes.c_uint, ctypes.POINTER(ctypes.c_int)),
        "glGenFramebuffers": (None, ctypes.c_int, ctypes.POINTER(ctypes.c_uint)),
        "glBindFramebuffer": (None, ctypes.c_uint, ctypes.c_uint),
        "glFramebufferRenderbuffer": (None, ctypes.c_uint, ctypes.c_uint, ctypes.c_uint, ctypes.c_uint),
        "glCheckFramebufferStatus": (ctypes.c_uint, ctypes.c_uint),
        "glEnable": (None, ctypes.c_uint),
        "glDisable": (None, ctypes.c_uint),
        "glViewport": (None, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int),
        "glScissor": (None, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int),
        "glDepthFunc": (None, ctypes.c_uint),
        "glDepthMask": (None, ctypes.c_ubyte),
        "glDepthRange": (None, ctypes.c_double, ctypes.c_double),
        "glBlendFuncSeparate": (None, ctypes.c_uint, ctypes.c_uint, ctypes.c_uint, ctypes.c_uint),
        "glBlendEquationSeparate": (None, ctypes.c_uint, ctypes.c_uint),
        "glBlendColor": (None, ctypes.c_float, ctypes.c_float, ctypes.c_float, ctypes.c_float),
        "glCullFace": (None, ctypes.c_uint),
        "glFrontFace": (None, ctypes.c_uint),
        "glColorMask": (None, ctypes.c_ubyte, ctypes.c_ubyte, ctypes.c_ubyte, ctypes.c_ubyte),
        "glPolygonOffset": (None, ctypes.c_float, ctypes.c_float),
        "glLineWidth": (None, ctypes.c_float),
        "glClearColor": (None, ctypes.c_float, ctypes.c_float, ctypes.c_float, ctypes.c_float),
        "glClearDepth": (None, ctypes.c_double),
        "glClear": (None, ctypes.c_uint),
        "glFinish": (None,),
        "glGetError": (ctypes.c_uint,),
        "glStencilFuncSeparate": (None, ctypes.c_uint, ctypes.c_uint, ctypes.c_int, ctypes.c_uint),
        "glStencilOpSeparate": (None, ctypes.c_uint, ctypes.c_uint, ctypes.c_uint, ctypes.c_uint),
        "glStencilMaskSeparate": (None, ctypes.c_uint, ctypes.c_uint),
        "glClearStencil": (None, ctypes.c_int),
        "glReadPixels": (None, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_uint,
                         ctypes.c_uint, ctypes.c_void_p),
        "glBlitFramebuffer": (None, *([ctypes.c_int] * 8), ctypes.c_uint, ctypes.c_uint),
        "glRenderbufferStorageMultisample": (None, ctypes.c_uint, ctypes.c_int, ctypes.c_uint, ctypes.c_int,
                                             ctypes.c_int),
    }

    def __init__(self) -> None:
        egl = ctypes.CDLL("libEGL.so.1")
        egl.eglGetProcAddress.restype = ctypes.c_void_p
        egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
        for name, (restype, *args) in self._SIGNATURES.items():
            address = egl.eglGetProcAddress(name.encode())
            if not address:
                raise RuntimeError(f"EGL has no entry point {name}")
            setattr(self, name[2:], ctypes.CFUNCTYPE(restype, *args)(address))


class Llvmpipe:
    """One headless llvmpipe context; :meth:`render` draws a scene and returns its RGB565 frame."""

    def __init__(self) -> None:
        import moderngl  # imported here so the test module can report a missing moderngl as a skip

        self.moderngl = moderngl
        self.ctx = moderngl.create_standalone_context(backend="egl")
        self.renderer = self.ctx.info["GL_RENDERER"]
        if "llvmpipe" not in self.renderer:
            raise RuntimeError(f"EGL context is {self.renderer!r}, not Mesa llvmpipe")
        self.gl = _RawGL()
        self._targets: dict[tuple[int, int], Any] = {}
        self._programs: dict[str, Any] = {}
        self._shared_buffers: dict[int, tuple[np.ndarray, Any]] = {}
        self._texture_gl: Any = None  # reference.textures.RawTextureGL, made on the first textured draw
        self.depth_bits = 0

    def make_current(self) -> None:
        """Make this context current again: a test that creates its own moderngl context (test_book_shaders,
        test_gl_buffers) leaves that one current, and the raw GL calls here would then go to it (or, once it is
        released, to no context: GL errors in later scenes that depend on the order the tests ran in)."""
        self.ctx.__enter__()

    # -- framebuffer -------------------------------------------------------------------------------------
    def target(self, width: int, height: int, kind: str = "panel") -> Any:
        """The offscreen RGB8 + 16-bit depth framebuffer of this size (created once, moderngl-wrapped).

        Where DEPTH_COMPONENT16 cannot be attached, moderngl's 24-bit depth renderbuffer stands in
        (``depth_bits`` says which; the harness's own test then fails, naming it).
        """
        self.make_current()
        key = (width, height, kind)
        if key not in self._targets:
            gl = self.gl
            color_format, depth_format, depth_point = _TARGET_FORMATS[kind]
            rbs = (ctypes.c_uint * 2)()
            gl.GenRenderbuffers(2, rbs)
            gl.BindRenderbuffer(_GL_RENDERBUFFER, rbs[0])
            gl.RenderbufferStorage(_GL_RENDERBUFFER, color_format, width, height)
            gl.BindRenderbuffer(_GL_RENDERBUFFER, rbs[1])
            gl.RenderbufferStorage(_GL_RENDERBUFFER, depth_format, width, height)
            bits = ctypes.c_int()
            gl.GetRenderbufferParameteriv(_GL_RENDERBUFFER, _GL_RENDERBUFFER_DEPTH_SIZE, ctypes.byref(bits))
            self.depth_bits = bits.value
            fbo = ctypes.c_uint()
            gl.GenFramebuffers(1, ctypes.byref(fbo))
            gl.BindFramebuffer(_GL_FRAMEBUFFER, fbo.value)
            gl.FramebufferRenderbuffer(_GL_FRAMEBUFFER, _GL_COLOR_ATTACHMENT0, _GL_RENDERBUFFER, rbs[0])
            gl.FramebufferRenderbuffer(_GL_FRAMEBUFFER, depth_point, _GL_RENDERBUFFER, rbs[1])
            if gl.CheckFramebufferStatus(_GL_FRAMEBUFFER) == _GL_FRAMEBUFFER_COMPLETE:
                self._targets[key] = self.ctx.detect_framebuffer(fbo.value)
            elif kind != "panel":
                raise RuntimeError(f"llvmpipe cannot render into a {kind} framebuffer")
            else:  # no 16-bit depth here: moderngl's own RGB8 + 24-bit depth framebuffer
                self._targets[key] = self.ctx.simple_framebuffer((width, height), components=3)
                self.gl.BindRenderbuffer(_GL_RENDERBUFFER, self._targets[key].depth_attachment.glo)
                gl.GetRenderbufferParameteriv(_GL_RENDERBUFFER, _GL_RENDERBUFFER_DEPTH_SIZE, ctypes.byref(bits))
                self.depth_bits = bits.value
        return self._targets[key]

    def program(self, shaders: Any) -> Any:
        """The moderngl program compiled from a scene ShaderPair's GLSL (cached by name)."""
        if shaders.name not in self._programs:
            self._programs[shaders.name] = self.ctx.program(vertex_shader=shaders.glsl_vertex,
                                                            fragment_shader=shaders.glsl_fragment)
        return self._programs[shaders.name]

    # -- state -------------------------------------------------------------------------------------------
    def _apply_state(self, state: Any, width: int, height: int) -> None:
        gl = self.gl
        for cap in _CAPS:
            (gl.Enable if cap in state.enable else gl.Disable)(cap)
        gl.Disable(_GL_DITHER)  # the conformance contract compares with dithering off
        gl.Enable(_GL_PROGRAM_POINT_SIZE)
        gl.Viewport(*(state.viewport or (0, 0, width, height)))
        gl.Scissor(*(state.scissor or (0, 0, width, height)))
        gl.DepthFunc(state.depth_func)
        gl.DepthMask(int(state.depth_mask))
        gl.DepthRange(*state.depth_range)
        gl.BlendFuncSeparate(*state.blend_func_separate)
        gl.BlendEquationSeparate(state.blend_equation, state.blend_equation)
        gl.BlendColor(*state.blend_color)
        gl.CullFace(state.cull_face)
        gl.FrontFace(state.front_face)
        gl.ColorMask(*(int(m) for m in state.color_mask))
        gl.PolygonOffset(*state.polygon_offset)
        gl.LineWidth(1.0)
        for face, (func, ref, mask, fail, zfail, zpass, write_mask) in zip((E.FRONT, E.BACK), state.stencil):
            gl.StencilFuncSeparate(face, func, ref, mask)
            gl.StencilOpSeparate(face, fail, zfail, zpass)
            gl.StencilMaskSeparate(face, write_mask)

    def _set_uniforms(self, prog: Any, shaders: Any, uniforms: dict) -> None:
        types = shaders.uniform_types
        for name, value in uniforms.items():
            if name not in prog:  # the GLSL compiler dropped an unused uniform
                continue
            kind = types[name]
            if kind.startswith("sampler"):  # a reference.textures.TextureSpec, uploaded on first use
                if self._texture_gl is None:
                    from .textures import RawTextureGL  # imported here: textures.py builds on this module

                    self._texture_gl = RawTextureGL()
                self._texture_gl.bind(value)
                prog[name].value = value.unit
                continue
            if kind.startswith("mat"):
                data = np.asarray(value, dtype=np.float32).T  # GL wants column-major
            elif kind in ("int", "bool") or kind.startswith(("ivec", "bvec")):
                data = np.asarray(value, dtype=np.int32)
            else:
                data = np.asarray(value, dtype=np.float32)
            prog[name].write(np.ascontiguousarray(data).tobytes())

    def _draw(self, draw: Any, width: int, height: int) -> None:
        prog = self.program(draw.shaders)
        self._set_uniforms(prog, draw.shaders, draw.uniforms)
        content = []
        buffers = []
        for name, data in draw.attributes.items():
            if name not in prog:
                continue
            buf = self._shared_buffers.get(id(data), (None, None))[1]
            if buf is None:
                buf = self.ctx.buffer(np.ascontiguousarray(data, dtype=np.float32).tobytes())
                if data.flags.writeable:
                    buffers.append(buf)
                else:  # shared geometry (read-only arrays): uploaded once, as an application would
                    self._shared_buffers[id(data)] = (data, buf)
            content.append((buf, f"{data.shape[1]}f", name))
        index_buffer = None
        if draw.indices is not None:
            index_buffer = self.ctx.buffer(np.ascontiguousarray(draw.indices, dtype=np.uint16).tobytes())
            buffers.append(index_buffer)
        vao = self.ctx.vertex_array(prog, content, index_buffer, index_element_size=2)
        self._apply_state(draw.state, width, height)
        count = draw.vertex_count()
        vao.render(mode=draw.mode, vertices=count, first=draw.first)
        vao.release()
        for buf in buffers:
            buf.release()


    def _clear(self, clear: Any, width: int, height: int) -> None:
        gl = self.gl
        self._apply_state(clear.state, width, height)
        gl.Disable(E.DEPTH_TEST)  # clears ignore the depth test (only scissor and masks apply)
        bits = 0
        if clear.color is not None:
            gl.ClearColor(*clear.color)
            bits |= E.COLOR_BUFFER_BIT
        if clear.depth is not None:
            gl.ClearDepth(clear.depth)
            bits |= E.DEPTH_BUFFER_BIT
        if getattr(clear, "stencil", None) is not None:
            gl.ClearStencil(clear.stencil)
            bits |= E.STENCIL_BUFFER_BIT
        gl.Clear(bits)

    # -- rendering ---------------------------------------------------------------------------------------
    def render_rgba8(self, scene: Any) -> np.ndarray:
        """Draw ``scene`` and return the framebuffer as (H, W, 4) uint8 in GL order (row 0 = bottom)."""
        w, h = scene.width, scene.height
        fbo = self.target(w, h, getattr(scene, "target", "panel"))   # makes this context current
        self.gl.BindFramebuffer(_GL_FRAMEBUFFER, fbo.glo)
        for step in scene.steps:
            (self._clear if step.is_clear else self._draw)(step, w, h)
        return self.read_pixels(0, 0, w, h)

    def read_pixels(self, x: int, y: int, width: int, height: int) -> np.ndarray:
        """glReadPixels(RGBA, UNSIGNED_BYTE) of the bound framebuffer: (height, width, 4), row 0 = window y."""
        out = np.empty((height, width, 4), dtype=np.uint8)
        self.make_current()
        self.gl.Finish()
        self.gl.ReadPixels(x, y, width, height, E.RGBA, E.UNSIGNED_BYTE, out.ctypes.data)
        err = self.gl.GetError()
        if err:
            raise RuntimeError(f"GL error {err:#x} while rendering")
        return out

    def read_depth(self, width: int, height: int) -> np.ndarray:
        """The bound framebuffer's DEPTH_COMPONENT16 values as (H, W) uint16, row 0 at the top."""
        out = np.empty((height, width), dtype=np.uint16)
        self.make_current()
        self.gl.ReadPixels(0, 0, width, height, _GL_DEPTH_COMPONENT, E.UNSIGNED_SHORT, out.ctypes.data)
        return out[::-1].copy()

    def render(self, scene: Any) -> np.ndarray:
        """Draw ``scene``; its RGB565 frame as (H, W) uint16 with row 0 at the top, like tinygl.framebuffer."""
        return rgba8_to_rgb565(self.render_rgba8(scene))[::-1].copy()

    def render_multisampled(self, scene: Any, samples: int = 4) -> np.ndarray:
        """Draw ``scene`` into a multisampled RGB8 + DEPTH_COMPONENT16 framebuffer (llvmpipe's standard sample
        positions), resolve it with glBlitFramebuffer into RGB8 and return the RGB565 frame (exact rounding of
        the resolved bytes), row 0 at the top."""
        w, h = scene.width, scene.height
        gl = self.gl
        self.make_current()
        msaa, resolved = self._multisampled_target(w, h, samples)
        gl.BindFramebuffer(_GL_FRAMEBUFFER, msaa)
        for step in scene.steps:
            (self._clear if step.is_clear else self._draw)(step, w, h)
        gl.Disable(E.SCISSOR_TEST)  # the blit honours scissor and colour mask: the whole image, every channel
        gl.ColorMask(1, 1, 1, 1)
        gl.BindFramebuffer(_GL_READ_FRAMEBUFFER, msaa)
        gl.BindFramebuffer(_GL_DRAW_FRAMEBUFFER, resolved)
        gl.BlitFramebuffer(0, 0, w, h, 0, 0, w, h, E.COLOR_BUFFER_BIT, E.NEAREST)
        gl.BindFramebuffer(_GL_FRAMEBUFFER, resolved)
        return rgba8_to_rgb565(self.read_pixels(0, 0, w, h))[::-1].copy()

    def _multisampled_target(self, w: int, h: int, samples: int) -> tuple[int, int]:
        """(multisampled FBO, resolve FBO) for this size, made once and kept like ``target``'s: deleting them
        would hand their names to later framebuffers that moderngl already knows by those names."""
        key = (w, h, "multisampled", samples)
        if key not in self._targets:
            gl = self.gl
            rbs = (ctypes.c_uint * 3)()
            gl.GenRenderbuffers(3, rbs)
            fbos = (ctypes.c_uint * 2)()
            gl.GenFramebuffers(2, fbos)
            for rb, fmt, count in ((rbs[0], _GL_RGB8, samples), (rbs[1], _GL_DEPTH_COMPONENT16, samples),
                                   (rbs[2], _GL_RGB8, 0)):
                gl.BindRenderbuffer(_GL_RENDERBUFFER, rb)
                gl.RenderbufferStorageMultisample(_GL_RENDERBUFFER, count, fmt, w, h)
            gl.BindFramebuffer(_GL_FRAMEBUFFER, fbos[1])
            gl.FramebufferRenderbuffer(_GL_FRAMEBUFFER, _GL_COLOR_ATTACHMENT0, _GL_RENDERBUFFER, rbs[2])
            gl.BindFramebuffer(_GL_FRAMEBUFFER, fbos[0])
            gl.FramebufferRenderbuffer(_GL_FRAMEBUFFER, _GL_COLOR_ATTACHMENT0, _GL_RENDERBUFFER, rbs[0])
            gl.FramebufferRenderbuffer(_GL_FRAMEBUFFER, _GL_DEPTH_ATTACHMENT, _GL_RENDERBUFFER, rbs[1])
            if gl.CheckFramebufferStatus(_GL_FRAMEBUFFER) != _GL_FRAMEBUFFER_COMPLETE:
                raise RuntimeError(f"llvmpipe cannot render into a {samples}x multisampled RGB8 + DEPTH16 framebuffer")
            self._targets[key] = (fbos[0], fbos[1])
        return self._targets[key]


@functools.lru_cache(maxsize=1)
def _shared() -> Llvmpipe | str:
    try:
        return Llvmpipe()
    except Exception as exc:  # noqa: BLE001 - no moderngl, EGL or llvmpipe: the caller turns this into a skip
        return f"{type(exc).__name__}: {exc}"


def unavailable_reason() -> str | None:
    """Why no llvmpipe reference can be created here, or None when it can."""
    shared = _shared()
    return shared if isinstance(shared, str) else None


REQUIRE_ENV = "TINYGL_REQUIRE_REFERENCE"


def require_or_skip(reason: str) -> None:
    """A missing reference: a skip, or with TINYGL_REQUIRE_REFERENCE=1 (as .ci/run sets) a failure."""
    import pytest

    message = f"no Mesa llvmpipe reference through EGL on this machine ({reason})"
    if os.environ.get(REQUIRE_ENV) == "1":
        pytest.fail(f"{message}; {REQUIRE_ENV}=1 requires it", pytrace=False)
    pytest.skip(message)


def required() -> Llvmpipe:
    """The process-wide llvmpipe renderer, or require_or_skip's skip / failure."""
    reason = unavailable_reason()
    if reason is not None:
        require_or_skip(reason)
    return reference()


def version() -> str:
    """The compared-against GL renderer and version ("llvmpipe (LLVM ...) / 4.5 (Core Profile) Mesa ...")."""
    shared = _shared()
    if isinstance(shared, str):
        return f"unavailable ({shared})"
    return f"{shared.renderer} / {shared.ctx.info['GL_VERSION']}"


def reference() -> Llvmpipe:
    """The process-wide llvmpipe renderer (call :func:`unavailable_reason` first)."""
    shared = _shared()
    if isinstance(shared, str):
        raise RuntimeError(f"no llvmpipe reference: {shared}")
    return shared
