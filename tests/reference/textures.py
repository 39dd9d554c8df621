"""Textures for the conformance scenes: a sampler uniform's value is a TextureSpec, uploaded the same way to
tinygl (through its WebGL calls) and to llvmpipe (raw GL 3.3 calls through EGL), and the textured shaders.

Images are RGBA8 (row 0 = t = 0), so both sides sample identical texels; format conversion has unit tests of
its own (tests/test_gl_textures.py).
"""
from __future__ import annotations

import ctypes
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from tinygl import fragment_shader, vertex_shader
from tinygl.core import enums as E
from tinygl.shaders import glsl

from .llvmpipe import _RawGL

_GL_RGBA8 = 0x8058
_GL_TEXTURE_MAX_LEVEL = 0x813D
_GL_UNPACK_ALIGNMENT = 0x0CF5
_GL_TEXTURE_CUBE_MAP_SEAMLESS = 0x884F  # moderngl enables it; ES 2.0 / WebGL 1 cube maps filter each face alone


@dataclass(frozen=True, eq=False)
class TextureSpec:
    """A complete texture: images[face][level] (h, w, 4) uint8, its filters and wraps (WebGL enums), its unit."""

    images: tuple
    cube: bool = False
    min_filter: int = E.NEAREST
    mag_filter: int = E.NEAREST
    wrap_s: int = E.REPEAT
    wrap_t: int = E.REPEAT
    unit: int = 0

    @property
    def target(self) -> int:
        return E.TEXTURE_CUBE_MAP if self.cube else E.TEXTURE_2D

    def faces(self) -> list[int]:
        """The image target of each face."""
        return [E.TEXTURE_CUBE_MAP_POSITIVE_X + f for f in range(6)] if self.cube else [E.TEXTURE_2D]


def mip_chain(base: np.ndarray) -> tuple:
    """A full chain by 2x2 box filtering (rounded means), as generateMipmap builds it; both sides get these bytes."""
    chain = [base]
    while chain[-1].shape[0] > 1 or chain[-1].shape[1] > 1:
        v = chain[-1].astype(np.uint32)
        ny, nx = (2 if v.shape[0] > 1 else 1), (2 if v.shape[1] > 1 else 1)
        v = v.reshape(v.shape[0] // ny, ny, v.shape[1] // nx, nx, 4).sum(axis=(1, 3))
        chain.append(((v + ny * nx // 2) // (ny * nx)).astype(np.uint8))
    return tuple(chain)


def upload_tinygl(gl: Any, spec: TextureSpec) -> None:
    """Bind the spec's texture in a tinygl context to its unit, created on the spec's first use there."""
    created = getattr(gl, "_reference_textures", None)
    if created is None:
        created = gl._reference_textures = {}
    if id(spec) in created:
        gl.activeTexture(E.TEXTURE0 + spec.unit)
        gl.bindTexture(spec.target, created[id(spec)][1])
        gl.activeTexture(E.TEXTURE0)
        return
    tex = gl.createTexture()
    created[id(spec)] = (spec, tex)  # holding the spec keeps its id from being reused
    gl.activeTexture(E.TEXTURE0 + spec.unit)
    gl.bindTexture(spec.target, tex)
    gl.pixelStorei(E.UNPACK_ALIGNMENT, 1)
    for target, chain in zip(spec.faces(), spec.images):
        for level, img in enumerate(chain):
            gl.texImage2D(target, level, E.RGBA, img.shape[1], img.shape[0], 0, E.RGBA, E.UNSIGNED_BYTE,
                          np.ascontiguousarray(img))
    for pname, value in ((E.TEXTURE_MIN_FILTER, spec.min_filter), (E.TEXTURE_MAG_FILTER, spec.mag_filter),
                         (E.TEXTURE_WRAP_S, spec.wrap_s), (E.TEXTURE_WRAP_T, spec.wrap_t)):
        gl.texParameteri(spec.target, pname, value)
    gl.activeTexture(E.TEXTURE0)


class RawTextureGL(_RawGL):
    """The GL 3.3 texture entry points (through eglGetProcAddress) llvmpipe's side needs."""

    _SIGNATURES: ClassVar[dict[str, tuple]] = {
        "glActiveTexture": (None, ctypes.c_uint),
        "glDisable": (None, ctypes.c_uint),
        "glGenTextures": (None, ctypes.c_int, ctypes.POINTER(ctypes.c_uint)),
        "glBindTexture": (None, ctypes.c_uint, ctypes.c_uint),
        "glPixelStorei": (None, ctypes.c_uint, ctypes.c_int),
        "glTexParameteri": (None, ctypes.c_uint, ctypes.c_uint, ctypes.c_int),
        "glTexImage2D": (None, ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                         ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p),
    }

    def __init__(self) -> None:
        super().__init__()
        self._uploaded: dict[int, tuple[TextureSpec, int]] = {}

    def bind(self, spec: TextureSpec) -> None:
        """Bind the spec's texture to its unit, uploaded on its first use."""
        if id(spec) not in self._uploaded:
            self._uploaded[id(spec)] = (spec, self.upload(spec))  # holding the spec keeps its id unique
        self.ActiveTexture(E.TEXTURE0 + spec.unit)
        self.BindTexture(spec.target, self._uploaded[id(spec)][1])
        self.ActiveTexture(E.TEXTURE0)

    def upload(self, spec: TextureSpec) -> int:
        """Create and bind the texture on llvmpipe's side; returns its name."""
        name = ctypes.c_uint()
        self.GenTextures(1, ctypes.byref(name))
        self.Disable(_GL_TEXTURE_CUBE_MAP_SEAMLESS)
        self.ActiveTexture(E.TEXTURE0 + spec.unit)
        self.BindTexture(spec.target, name.value)
        self.PixelStorei(_GL_UNPACK_ALIGNMENT, 1)
        for target, chain in zip(spec.faces(), spec.images):
            for level, img in enumerate(chain):
                data = np.ascontiguousarray(img, dtype=np.uint8)
                self.TexImage2D(target, level, _GL_RGBA8, img.shape[1], img.shape[0], 0, E.RGBA, E.UNSIGNED_BYTE,
                                data.ctypes.data)
        self.TexParameteri(spec.target, _GL_TEXTURE_MAX_LEVEL, len(spec.images[0]) - 1)
        for pname, value in ((E.TEXTURE_MIN_FILTER, spec.min_filter), (E.TEXTURE_MAG_FILTER, spec.mag_filter),
                             (E.TEXTURE_WRAP_S, spec.wrap_s), (E.TEXTURE_WRAP_T, spec.wrap_t)):
            self.TexParameteri(spec.target, pname, value)
        self.ActiveTexture(E.TEXTURE0)
        return name.value



# -- shaders ------------------------------------------------------------------------------------------------

_HEADER = "#version 330 core\n"


@vertex_shader(attributes={"vPosition": "vec4", "vTex": "vec4"}, uniforms={"mvp": "mat4"},
               varyings={"fTex": "vec4"})
def _tex_vs(a: dict, u: dict) -> tuple:
    return glsl.mul(u["mvp"], a["vPosition"]), {"fTex": a["vTex"]}


TEX_VS_GLSL = _HEADER + """
in vec4 vPosition; in vec4 vTex; uniform mat4 mvp; out vec4 fTex;
void main() { gl_Position = mvp * vPosition; fTex = vTex; }
"""


@fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "sampler2D"})
def _tex2d_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    return glsl.texture2D(u["tex"], v["fTex"][:, :2])


TEX2D_FS_GLSL = _HEADER + """
in vec4 fTex; uniform sampler2D tex; out vec4 fragColor;
void main() { fragColor = texture(tex, fTex.xy); }
"""


@fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "samplerCube"})
def _cube_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    return glsl.textureCube(u["tex"], v["fTex"][:, :3])


CUBE_FS_GLSL = _HEADER + """
in vec4 fTex; uniform samplerCube tex; out vec4 fragColor;
void main() { fragColor = texture(tex, fTex.xyz); }
"""


@fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "sampler2D", "bias": "float"})
def _bias_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    return glsl.texture2D(u["tex"], v["fTex"][:, :2], u["bias"])


BIAS_FS_GLSL = _HEADER + """
in vec4 fTex; uniform sampler2D tex; uniform float bias; out vec4 fragColor;
void main() { fragColor = texture(tex, fTex.xy, bias); }
"""


@fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "sampler2D"})
def _proj_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    return glsl.texture2DProj(u["tex"], v["fTex"])


PROJ_FS_GLSL = _HEADER + """
in vec4 fTex; uniform sampler2D tex; out vec4 fragColor;
void main() { fragColor = textureProj(tex, fTex); }
"""


@fragment_shader(varyings={"fTex": "vec4"}, uniforms={"tex": "sampler2D"}, derivatives=True)
def _derivative_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    st = v["fTex"][:, :2]
    dx, dy = glsl.dFdx(st) * 20.0, glsl.dFdy(st) * 20.0
    n = st.shape[0]
    return np.column_stack([np.abs(dx[:, 0]), np.abs(dy[:, 1]), glsl.fwidth(v["fTex"][:, 0:1])[:, 0] * 10.0,
                            np.ones(n)])


DERIVATIVE_FS_GLSL = _HEADER + """
in vec4 fTex; uniform sampler2D tex; out vec4 fragColor;
void main() {
    vec2 dx = dFdx(fTex.xy) * 20.0, dy = dFdy(fTex.xy) * 20.0;
    fragColor = vec4(abs(dx.x), abs(dy.y), fwidth(fTex.x) * 10.0, 1.0);
}
"""
