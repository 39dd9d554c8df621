"""Conformance scenes as data, each drawable by tinygl (through its WebGL-style API) and by llvmpipe.

A :class:`Scene` is a panel size plus a list of steps — :class:`Clear` and :class:`Draw` — each
carrying the complete fixed-function :class:`State` it runs under, with WebGL enum values. A draw
names a :class:`ShaderPair`: a Python shader (the tinygl shader contract) and the same shader in
GLSL 330 for llvmpipe, side by side. Vertex data is float32, as a Float32Array would hold it.
Positions are chosen on (or a fixed fraction off) the 1/256-pixel snapping grid, so float32
rounding in llvmpipe's viewport transform cannot move a vertex across a snapping boundary.
"""
from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import tinygl
from tinygl import fragment_shader, vertex_shader
from tinygl.core import enums as E
from tinygl.shaders import book, glsl

from .textures import upload_tinygl

# --------------------------------------------------------------------------------------------------------
# Data model
# --------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ShaderPair:
    """One shader program in both languages: Python (for tinygl) and GLSL 330 core (for llvmpipe)."""

    name: str
    vertex: Any
    fragment: Any
    glsl_vertex: str
    glsl_fragment: str

    @property
    def uniform_types(self) -> dict[str, str]:
        """Uniform name -> GLSL type name, merged from both Python shaders' declarations."""
        return {**self.vertex.uniforms, **self.fragment.uniforms}


@dataclass(frozen=True)
class State:
    """The fixed-function state of one step (WebGL defaults, except that dithering is always off)."""

    enable: tuple[int, ...] = ()  # of DEPTH_TEST, CULL_FACE, BLEND, SCISSOR_TEST, POLYGON_OFFSET_FILL
    viewport: tuple[int, int, int, int] | None = None  # None: the whole panel
    scissor: tuple[int, int, int, int] | None = None  # None: the whole panel
    depth_func: int = E.LESS
    depth_mask: bool = True
    depth_range: tuple[float, float] = (0.0, 1.0)
    blend_func_separate: tuple[int, int, int, int] = (E.ONE, E.ZERO, E.ONE, E.ZERO)
    blend_equation: int = E.FUNC_ADD
    blend_color: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    cull_face: int = E.BACK
    front_face: int = E.CCW
    color_mask: tuple[bool, bool, bool, bool] = (True, True, True, True)
    polygon_offset: tuple[float, float] = (0.0, 0.0)
    # (front, back) stencil faces, each (func, ref, value mask, fail, zfail, zpass, write mask); used with
    # STENCIL_TEST in enable on a scene whose target has a stencil plane.
    stencil: tuple[tuple[int, ...], tuple[int, ...]] = ((E.ALWAYS, 0, 0xFF, E.KEEP, E.KEEP, E.KEEP, 0xFF),) * 2


def blend(src: int, dst: int, **kw: Any) -> State:
    """A State with BLEND enabled and blendFunc(src, dst)."""
    return State(enable=(E.BLEND,), blend_func_separate=(src, dst, src, dst), **kw)


@dataclass
class Clear:
    """gl.clear of the colour and/or depth buffer (None: not cleared), under the step's scissor and masks."""

    color: tuple[float, float, float, float] | None = (0.0, 0.0, 0.0, 1.0)
    depth: float | None = 1.0
    state: State = field(default_factory=State)
    stencil: int | None = None
    is_clear = True


@dataclass
class Draw:
    """drawArrays (indices None) or drawElements(UNSIGNED_SHORT) of float32 attribute arrays."""

    shaders: ShaderPair
    attributes: dict[str, np.ndarray]
    mode: int
    uniforms: dict[str, Any] = field(default_factory=dict)
    state: State = field(default_factory=State)
    indices: np.ndarray | None = None
    first: int = 0
    count: int | None = None
    is_clear = False

    def vertex_count(self) -> int:
        """The count argument of the draw call."""
        if self.count is not None:
            return self.count
        if self.indices is not None:
            return len(self.indices)
        return len(next(iter(self.attributes.values()))) - self.first


@dataclass
class Scene:
    """A panel-sized frame: the steps drawn in order, starting from an implicit clear to ``clear_color``."""

    name: str
    width: int
    height: int
    steps: list
    # Pixels whose two renderings may legitimately differ (H, W) bool, row 0 at the top; see the scene.
    exempt: np.ndarray | None = None
    note: str = ""
    # Line scenes: the window-space segments drawn, for the diamond-exit reference (tests/reference/diamond_exit.py).
    segments: list | None = None
    # What is drawn into: "panel" (RGB565 / llvmpipe RGB8, depth16), "stencil" (the same plus stencil8;
    # llvmpipe DEPTH24_STENCIL8), or a framebuffer object with a colour renderbuffer of that WebGL format
    # ("RGBA4", "RGB5_A1", "RGB565") and DEPTH_COMPONENT16 on both sides.
    target: str = "panel"


# --------------------------------------------------------------------------------------------------------
# Shaders: each Python shader with its GLSL 330 twin
# --------------------------------------------------------------------------------------------------------

_GLSL_HEADER = "#version 330 core\n"


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, uniforms={"mvp": "mat4", "pointSize": "float"},
               varyings={"fColor": "vec4"})
def _color_vs(a: dict, u: dict) -> tuple:
    n = a["vPosition"].shape[0]
    return glsl.mul(u["mvp"], a["vPosition"]), {"fColor": a["vColor"], "gl_PointSize": np.full(n, u["pointSize"])}


_COLOR_VS_GLSL = _GLSL_HEADER + """
in vec4 vPosition; in vec4 vColor;
uniform mat4 mvp; uniform float pointSize;
out vec4 fColor;
void main() { gl_Position = mvp * vPosition; fColor = vColor; gl_PointSize = pointSize; }
"""


@fragment_shader(varyings={"fColor": "vec4"})
def _color_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    return v["fColor"]


_COLOR_FS_GLSL = _GLSL_HEADER + """
in vec4 fColor; out vec4 fragColor;
void main() { fragColor = fColor; }
"""

COLOR = ShaderPair("color", _color_vs, _color_fs, _COLOR_VS_GLSL, _COLOR_FS_GLSL)


@fragment_shader(varyings={"fColor": "vec4"})
def _facing_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    front = np.asarray(b.FrontFacing, dtype=bool)[:, None]
    return np.where(front, v["fColor"], 1.0 - v["fColor"] * np.array([1.0, 1.0, 1.0, 0.0]))


_FACING_FS_GLSL = _GLSL_HEADER + """
in vec4 fColor; out vec4 fragColor;
void main() { fragColor = gl_FrontFacing ? fColor : vec4(1.0 - fColor.rgb, 1.0); }
"""

FACING = ShaderPair("facing", _color_vs, _facing_fs, _COLOR_VS_GLSL, _FACING_FS_GLSL)


@fragment_shader(varyings={"fColor": "vec4"})
def _point_coord_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    pc = np.asarray(b.PointCoord, dtype=np.float64)
    n = pc.shape[0]
    return np.stack([pc[:, 0], pc[:, 1], np.full(n, 0.25), np.ones(n)], axis=1)


_POINT_COORD_FS_GLSL = _GLSL_HEADER + """
in vec4 fColor; out vec4 fragColor;
void main() { fragColor = vec4(gl_PointCoord, 0.25, 1.0); }
"""

POINT_COORD = ShaderPair("point_coord", _color_vs, _point_coord_fs, _COLOR_VS_GLSL, _POINT_COORD_FS_GLSL)


@fragment_shader(varyings={"fColor": "vec4"}, uniforms={"size": "vec2"})
def _frag_coord_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    fc = np.asarray(b.FragCoord, dtype=np.float64)
    n = fc.shape[0]
    return np.stack([fc[:, 0] / u["size"][0], fc[:, 1] / u["size"][1], fc[:, 2], np.ones(n)], axis=1)


_FRAG_COORD_FS_GLSL = _GLSL_HEADER + """
in vec4 fColor; uniform vec2 size; out vec4 fragColor;
void main() { fragColor = vec4(gl_FragCoord.x / size.x, gl_FragCoord.y / size.y, gl_FragCoord.z, 1.0); }
"""

FRAG_COORD = ShaderPair("frag_coord", _color_vs, _frag_coord_fs, _COLOR_VS_GLSL, _FRAG_COORD_FS_GLSL)


@fragment_shader(varyings={"fColor": "vec4"}, discard=True)
def _discard_fs(v: dict, u: dict, b: Any) -> tuple:
    fc = np.asarray(b.FragCoord, dtype=np.float64)
    cell = (np.floor(fc[:, 0] / 4.0) + np.floor(fc[:, 1] / 4.0)) % 2.0
    return v["fColor"], cell == 1.0


_DISCARD_FS_GLSL = _GLSL_HEADER + """
in vec4 fColor; out vec4 fragColor;
void main() {
    if (mod(floor(gl_FragCoord.x / 4.0) + floor(gl_FragCoord.y / 4.0), 2.0) == 1.0) discard;
    fragColor = fColor;
}
"""

DISCARD = ShaderPair("discard", _color_vs, _discard_fs, _COLOR_VS_GLSL, _DISCARD_FS_GLSL)


# The book's per-vertex (Gouraud) Blinn-Phong (tinygl.shaders.book.gouraud_blinn_phong, 6.8.3) and its GLSL
# twin: normal matrix for N, light in eye coordinates (a direction when w = 0), no specular where L.N < 0.
_LIT_VS_GLSL = _GLSL_HEADER + """
in vec4 vPosition; in vec4 vNormal;
uniform mat4 modelViewMatrix; uniform mat4 projectionMatrix; uniform mat3 normalMatrix;
uniform vec4 lightPosition; uniform vec4 ambientProduct; uniform vec4 diffuseProduct;
uniform vec4 specularProduct; uniform float shininess;
out vec4 fColor;
void main() {
    vec3 pos = (modelViewMatrix * vPosition).xyz;
    vec3 L = normalize(lightPosition.w == 0.0 ? lightPosition.xyz : lightPosition.xyz - pos);
    vec3 E = normalize(-pos);
    vec3 H = normalize(L + E);
    vec3 N = normalize(normalMatrix * vNormal.xyz);
    float ln = dot(L, N);
    vec4 specular = ln < 0.0 ? vec4(0.0) : pow(max(dot(N, H), 0.0), shininess) * specularProduct;
    fColor = ambientProduct + max(ln, 0.0) * diffuseProduct + specular;
    fColor.a = 1.0;
    gl_Position = projectionMatrix * modelViewMatrix * vPosition;
}
"""

LIT = ShaderPair("lit", book.gouraud_blinn_phong.vertex, book.gouraud_blinn_phong.fragment, _LIT_VS_GLSL,
                 _COLOR_FS_GLSL)

# The book's per-fragment Phong shading (tinygl.shaders.book.phong_per_fragment, 6.10): unnormalized eye-space
# N, L, E as vec3 varyings, Blinn-Phong evaluated per fragment.
_PHONG_VS_GLSL = _GLSL_HEADER + """
in vec4 vPosition; in vec4 vNormal;
uniform mat4 modelViewMatrix; uniform mat4 projectionMatrix; uniform mat3 normalMatrix; uniform vec4 lightPosition;
out vec3 N; out vec3 L; out vec3 E;
void main() {
    vec3 pos = (modelViewMatrix * vPosition).xyz;
    L = lightPosition.w == 0.0 ? lightPosition.xyz : lightPosition.xyz - pos;
    E = -pos;
    N = normalMatrix * vNormal.xyz;
    gl_Position = projectionMatrix * modelViewMatrix * vPosition;
}
"""

_PHONG_FS_GLSL = _GLSL_HEADER + """
in vec3 N; in vec3 L; in vec3 E;
uniform vec4 ambientProduct; uniform vec4 diffuseProduct; uniform vec4 specularProduct; uniform float shininess;
out vec4 fragColor;
void main() {
    vec3 n = normalize(N), l = normalize(L), e = normalize(E);
    vec3 h = normalize(l + e);
    float ln = dot(l, n);
    vec4 specular = ln < 0.0 ? vec4(0.0) : pow(max(dot(n, h), 0.0), shininess) * specularProduct;
    fragColor = ambientProduct + max(ln, 0.0) * diffuseProduct + specular;
    fragColor.a = 1.0;
}
"""

PHONG = ShaderPair("phong", book.phong_per_fragment.vertex, book.phong_per_fragment.fragment, _PHONG_VS_GLSL,
                   _PHONG_FS_GLSL)

# --------------------------------------------------------------------------------------------------------
# Matrices and geometry (numpy, independent of tinygl.mv)
# --------------------------------------------------------------------------------------------------------

IDENTITY = np.eye(4)


def perspective(fovy_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """gluPerspective's matrix (top = near * tan(fovy / 2))."""
    f = 1.0 / math.tan(math.radians(fovy_deg) / 2.0)
    return np.array([[f / aspect, 0, 0, 0], [0, f, 0, 0],
                     [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)], [0, 0, -1, 0]])


def rotation(axis: tuple[float, float, float], deg: float) -> np.ndarray:
    """Rotation by ``deg`` degrees about ``axis`` (right-handed), as a 4x4 matrix."""
    x, y, z = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    t = 1 - c
    return np.array([[t * x * x + c, t * x * y - s * z, t * x * z + s * y, 0],
                     [t * x * y + s * z, t * y * y + c, t * y * z - s * x, 0],
                     [t * x * z - s * y, t * y * z + s * x, t * z * z + c, 0], [0, 0, 0, 1]])


def translation(x: float, y: float, z: float) -> np.ndarray:
    """Translation matrix."""
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return m


def window_to_ndc(xy: np.ndarray, width: int, height: int) -> np.ndarray:
    """Window-pixel positions (bottom-left origin) to NDC x, y for a full-panel viewport."""
    xy = np.asarray(xy, dtype=np.float64)
    return np.stack([2.0 * xy[..., 0] / width - 1.0, 2.0 * xy[..., 1] / height - 1.0], axis=-1)


def f32(a: Any) -> np.ndarray:
    """float32 array (what a Float32Array / moderngl buffer holds)."""
    return np.ascontiguousarray(a, dtype=np.float32)


def frozen_f32(a: Any) -> np.ndarray:
    """A read-only float32 copy: geometry shared by many frames (renderers upload it once)."""
    arr = f32(a).copy()
    arr.flags.writeable = False
    return arr


def _tetra_divide(a, b, c, d, level, out):
    if level == 0:
        out.append((a, b, c, d))
        return
    ab, ac, ad = (a + b) / 2, (a + c) / 2, (a + d) / 2
    bc, bd, cd = (b + c) / 2, (b + d) / 2, (c + d) / 2
    _tetra_divide(a, ab, ac, ad, level - 1, out)
    _tetra_divide(ab, b, bc, bd, level - 1, out)
    _tetra_divide(ac, bc, c, cd, level - 1, out)
    _tetra_divide(ad, bd, cd, d, level - 1, out)


GASKET_COLORS = np.array([[1.0, 0.0, 0.0, 1], [0.0, 1.0, 0.0, 1], [0.0, 0.0, 1.0, 1], [0.1, 0.1, 0.1, 1]])


@functools.cache
def gasket4(levels: int) -> tuple[np.ndarray, np.ndarray]:
    """The book's 3D Sierpinski gasket: 4**levels tetrahedra, 4 faces each in 4 colours; (positions, colours)."""
    verts = np.array([[0.0, 0.0, -1.0], [0.0, 0.9428, 0.3333], [-0.8165, -0.4714, 0.3333], [0.8165, -0.4714, 0.3333]])
    tetras: list = []
    _tetra_divide(*verts, levels, tetras)
    pos, col = [], []
    for a, b, c, d in tetras:
        for face, (p, q, r) in enumerate(((a, c, b), (a, c, d), (a, b, d), (b, c, d))):
            pos += [p, q, r]
            col += [GASKET_COLORS[face]] * 3
    return frozen_f32(pos), frozen_f32(col)


@functools.cache
def sphere(levels: int) -> np.ndarray:
    """Unit sphere from a tetrahedron subdivided ``levels`` times (4 * 4**levels triangles), CCW outward, (T*3, 3)."""
    va, vb = np.array([0.0, 0.0, -1.0]), np.array([0.0, 0.942809, 0.333333])
    vc, vd = np.array([-0.816497, -0.471405, 0.333333]), np.array([0.816497, -0.471405, 0.333333])
    tris = [(va, vc, vb), (vd, vb, vc), (va, vb, vd), (va, vd, vc)]  # each counter-clockwise seen from outside
    for _ in range(levels):
        nxt = []
        for a, b, c in tris:
            ab = (a + b) / np.linalg.norm(a + b)
            ac = (a + c) / np.linalg.norm(a + c)
            bc = (b + c) / np.linalg.norm(b + c)
            nxt += [(a, ab, ac), (ab, b, bc), (bc, c, ac), (ab, bc, ac)]
        tris = nxt
    pts = np.array(tris).reshape(-1, 3)
    return frozen_f32(pts / np.linalg.norm(pts, axis=1, keepdims=True))


def lit_uniforms(model_view: np.ndarray, projection: np.ndarray) -> dict:
    """Uniforms of the LIT shader for a white light at eye (1, 1, 2) and a reddish material."""
    light_ambient, light_diffuse, light_specular = np.array([0.2, 0.2, 0.2, 1]), np.ones(4), np.ones(4)
    mat_ambient, mat_diffuse, mat_specular = np.array([1.0, 0.2, 0.2, 1]), np.array([1.0, 0.5, 0.2, 1]), np.ones(4)
    return {"modelViewMatrix": model_view, "projectionMatrix": projection,
            "normalMatrix": np.linalg.inv(model_view[:3, :3]).T,
            "lightPosition": np.array([1.0, 1.0, 2.0, 1.0]),
            "ambientProduct": light_ambient * mat_ambient, "diffuseProduct": light_diffuse * mat_diffuse,
            "specularProduct": light_specular * mat_specular, "shininess": 20.0}


def sphere_scene(name: str, width: int, height: int, levels: int, angle: float, shaders: ShaderPair = LIT,
                 cull: bool = False, distance: float = 3.0) -> Scene:
    """A lit sphere (Gouraud Blinn-Phong, or ``shaders=PHONG``) with depth test (and back faces culled when
    ``cull``), rotated by ``angle`` degrees, its centre ``distance`` units in front of the eye."""
    pts = sphere(levels)
    mv = translation(0, 0, -distance) @ rotation((0.3, 1.0, 0.2), angle)
    proj = perspective(45.0, width / height, 1.0, 10.0)
    attrs = {"vPosition": pts, "vNormal": pts}
    return Scene(name, width, height, [
        Clear((0.0, 0.0, 0.0, 1.0), 1.0),
        Draw(shaders, attrs, E.TRIANGLES, lit_uniforms(mv, proj),
             State(enable=(E.DEPTH_TEST, E.CULL_FACE) if cull else (E.DEPTH_TEST,))),
    ])


SNAP_SLACK_PX = 1.0 / 128


def depth_tie_pixels(scene: Scene, tolerance: float = 2.0 / 65535) -> np.ndarray:
    """(H, W) bool, row 0 at the top: pixel centres where the two nearest triangles' window depths differ by
    less than ``tolerance`` — where they meet along an edge or an intersection, which of them wins the
    16-bit depth test depends on the implementation's depth interpolation and rounding.

    Float64 numpy over the scene's TRIANGLES draws (mvp uniform, full viewport, no clipping needed).
    """
    w, h = scene.width, scene.height
    first = np.full((h, w), np.inf)
    second = np.full((h, w), np.inf)
    px, py = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    for draw in scene.steps:
        if draw.is_clear or draw.mode != E.TRIANGLES:
            continue
        given = np.asarray(draw.attributes["vPosition"], dtype=np.float64)
        pos = np.zeros((len(given), 4))
        pos[:, 3] = 1.0  # a vec2/vec3 attribute read as vec4 gets (x, y, 0, 1)
        pos[:, :given.shape[1]] = given
        m = draw.uniforms["mvp"]
        clip = np.stack([sum(m[i, j] * pos[:, j] for j in range(4)) for i in range(4)], axis=1)
        ndc = clip[:, :3] / clip[:, 3:4]
        win = np.column_stack([(ndc[:, 0] + 1) * w / 2, (ndc[:, 1] + 1) * h / 2, (ndc[:, 2] + 1) / 2])
        for (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) in win.reshape(-1, 3, 3):
            area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
            if area == 0:
                continue
            b1 = ((px - x0) * (y2 - y0) - (x2 - x0) * (py - y0)) / area
            b2 = ((x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)) / area
            # Inside, or within SNAP_SLACK_PX of an edge (snapping to 1/256 px moves edges that far).
            slack = [SNAP_SLACK_PX * math.hypot(ex, ey) / abs(area)
                     for ex, ey in ((x2 - x0, y2 - y0), (x1 - x0, y1 - y0), (x2 - x1, y2 - y1))]
            inside = (b1 >= -slack[0]) & (b2 >= -slack[1]) & (b1 + b2 <= 1 + slack[2])
            z = z0 + b1 * (z1 - z0) + b2 * (z2 - z0)
            nearer = inside & (z < first)
            second = np.where(nearer, first, np.where(inside & (z < second), z, second))
            first = np.where(nearer, z, first)
    covered_twice = np.isfinite(second)
    return (covered_twice & (second - np.where(covered_twice, first, 0.0) < tolerance))[::-1]


def with_depth_ties_exempt(scene: Scene) -> Scene:
    """The scene with its depth-tie pixels (:func:`depth_tie_pixels`) exempt from comparison."""
    scene.exempt = depth_tie_pixels(scene)
    scene.note = "pixels where the two nearest surfaces' depths differ by < 2 units of 2**-16 are exempt"
    return scene


def gasket_scene(name: str, width: int, height: int, levels: int, angle: float) -> Scene:
    """The 4-colour 3D gasket with depth test, rotated by ``angle`` degrees, orthographic."""
    pos, col = gasket4(levels)
    view = rotation((1.0, 0.0, 0.0), 20.0) @ rotation((0.0, 1.0, 0.0), 35.0 + angle)
    mvp = np.diag([0.9, 0.9, -0.9, 1.0]) @ view  # orthographic; z flipped so nearer is smaller
    return Scene(name, width, height, [
        Clear((1.0, 1.0, 1.0, 1.0), 1.0),
        Draw(COLOR, {"vPosition": pos, "vColor": col}, E.TRIANGLES, {"mvp": mvp, "pointSize": 1.0},
             State(enable=(E.DEPTH_TEST,))),
    ])


@functools.cache
def cube() -> tuple[np.ndarray, np.ndarray]:
    """The colour cube as 12 triangles, one colour per face: (positions (36, 3), colours (36, 4))."""
    c = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=np.float64)
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    colors = [(1, 0, 0, 1), (0, 1, 0, 1), (0, 0, 1, 1), (1, 1, 0, 1), (1, 0, 1, 1), (0, 1, 1, 1)]
    pos, col = [], []
    for (a, b, cc, d), color in zip(faces, colors):
        pos += [c[a], c[b], c[cc], c[a], c[cc], c[d]]
        col += [color] * 6
    return frozen_f32(pos), frozen_f32(col)


def cube_scene(name: str, width: int, height: int, angle: float) -> Scene:
    """A six-coloured cube filling most of the panel, depth tested, under perspective."""
    pos, col = cube()
    mvp = (perspective(60.0, width / height, 0.5, 10.0) @ translation(0, 0, -3.2)
           @ rotation((1.0, 0.7, 0.2), angle))
    return Scene(name, width, height, [
        Clear((0.05, 0.05, 0.05, 1.0), 1.0),
        Draw(COLOR, {"vPosition": pos, "vColor": col}, E.TRIANGLES, {"mvp": mvp, "pointSize": 1.0},
             State(enable=(E.DEPTH_TEST, E.CULL_FACE))),
    ])


# --------------------------------------------------------------------------------------------------------
# tinygl side: the scene through the public WebGL-style API
# --------------------------------------------------------------------------------------------------------

_CAPS = (E.DEPTH_TEST, E.CULL_FACE, E.BLEND, E.SCISSOR_TEST, E.POLYGON_OFFSET_FILL, E.STENCIL_TEST)
FBO_FORMATS = {"RGBA4": E.RGBA4, "RGB5_A1": E.RGB5_A1, "RGB565": E.RGB565}


def _apply_state(gl: Any, state: State, width: int, height: int) -> None:
    for cap in _CAPS:
        (gl.enable if cap in state.enable else gl.disable)(cap)
    gl.disable(E.DITHER)
    gl.viewport(*(state.viewport or (0, 0, width, height)))
    gl.scissor(*(state.scissor or (0, 0, width, height)))
    gl.depthFunc(state.depth_func)
    gl.depthMask(state.depth_mask)
    gl.depthRange(*state.depth_range)
    gl.blendFuncSeparate(*state.blend_func_separate)
    gl.blendEquation(state.blend_equation)
    gl.blendColor(*state.blend_color)
    gl.cullFace(state.cull_face)
    gl.frontFace(state.front_face)
    gl.colorMask(*state.color_mask)
    gl.polygonOffset(*state.polygon_offset)
    for face, (func, ref, mask, fail, zfail, zpass, write_mask) in zip((E.FRONT, E.BACK), state.stencil):
        gl.stencilFuncSeparate(face, func, ref, mask)
        gl.stencilOpSeparate(face, fail, zfail, zpass)
        gl.stencilMaskSeparate(face, write_mask)


def uniform_call(gl: Any, loc: Any, kind: str, value: Any) -> tuple[Any, tuple]:
    """The context's setter and its arguments that set a non-sampler uniform of GLSL type ``kind`` to ``value``
    (matrices column-major float32, vectors float32, as a Float32Array would hold them)."""
    if kind.startswith("mat"):
        return gl.__getattribute__(f"uniformMatrix{kind[3]}fv"), (loc, False, f32(np.asarray(value).T.reshape(-1)))
    if kind == "float":
        return gl.uniform1f, (loc, float(value))
    if kind in ("int", "bool"):
        return gl.uniform1i, (loc, int(value))
    if kind.startswith("vec"):
        return gl.__getattribute__(f"uniform{kind[3]}fv"), (loc, f32(value))
    return gl.__getattribute__(f"uniform{kind[4]}iv"), (loc, np.asarray(value, dtype=np.int32))


def _set_uniform(gl: Any, loc: Any, kind: str, value: Any) -> None:
    if kind.startswith("sampler"):  # a reference.textures.TextureSpec: created, bound to its unit
        upload_tinygl(gl, value)
        gl.uniform1i(loc, value.unit)
    else:
        setter, args = uniform_call(gl, loc, kind, value)
        setter(*args)


class TinyglRenderer:
    """Draws scenes with tinygl, one context per panel size, programs linked once per shader pair."""

    def __init__(self, threads: int = 1) -> None:
        self.threads = threads  # create_context's band threads
        self._contexts: dict[tuple[int, int], Any] = {}
        self._programs: dict[tuple[int, str], Any] = {}
        self._buffers: dict[tuple[int, int], tuple[np.ndarray, Any]] = {}

    def context(self, width: int, height: int, target: str = "panel") -> Any:
        """The tinygl context for this panel size and target (a framebuffer object bound for FBO_FORMATS)."""
        key = (width, height, target)
        if key not in self._contexts:
            gl = tinygl.create_context(width, height, stencil=target == "stencil", threads=self.threads)
            if target in FBO_FORMATS:
                gl.bindFramebuffer(E.FRAMEBUFFER, gl.createFramebuffer())
                for fmt, point in ((FBO_FORMATS[target], E.COLOR_ATTACHMENT0), (E.DEPTH_COMPONENT16, E.DEPTH_ATTACHMENT)):
                    rb = gl.createRenderbuffer()
                    gl.bindRenderbuffer(E.RENDERBUFFER, rb)
                    gl.renderbufferStorage(E.RENDERBUFFER, fmt, width, height)
                    gl.framebufferRenderbuffer(E.FRAMEBUFFER, point, E.RENDERBUFFER, rb)
            self._contexts[key] = gl
        return self._contexts[key]

    def _program(self, gl: Any, width: int, height: int, shaders: ShaderPair) -> Any:
        key = (id(gl), shaders.name)  # one context per size and target: programs belong to their context
        if key not in self._programs:
            self._programs[key] = tinygl.create_program(gl, shaders.vertex, shaders.fragment)
        return self._programs[key]

    def _buffer(self, gl: Any, data: np.ndarray) -> Any:
        """An ARRAY_BUFFER holding ``data``; read-only arrays (shared geometry) are uploaded once per context."""
        key = (id(gl), id(data))
        if key in self._buffers:
            return self._buffers[key][1]
        buf = gl.createBuffer()
        gl.bindBuffer(E.ARRAY_BUFFER, buf)
        gl.bufferData(E.ARRAY_BUFFER, f32(data), E.STATIC_DRAW)
        if not data.flags.writeable:
            self._buffers[key] = (data, buf)  # holding data keeps its id from being reused
        return buf

    def bind_draw(self, gl: Any, draw: Draw, width: int, height: int) -> tuple[Any, list[int]]:
        """Everything ``draw`` sets before its draw call: program, attribute arrays (enabled), uniforms and state;
        (the program, the enabled attribute locations)."""
        prog = self._program(gl, width, height, draw.shaders)
        gl.useProgram(prog)
        locations = []
        for name, data in draw.attributes.items():
            loc = gl.getAttribLocation(prog, name)
            if loc < 0:
                continue
            gl.bindBuffer(E.ARRAY_BUFFER, self._buffer(gl, data))
            gl.vertexAttribPointer(loc, data.shape[1], E.FLOAT, False, 0, 0)
            gl.enableVertexAttribArray(loc)
            locations.append(loc)
        for name, value in draw.uniforms.items():
            loc = gl.getUniformLocation(prog, name)
            if loc is not None:
                _set_uniform(gl, loc, draw.shaders.uniform_types[name], value)
        _apply_state(gl, draw.state, width, height)
        return prog, locations

    def _draw(self, gl: Any, draw: Draw, width: int, height: int) -> None:
        _prog, locations = self.bind_draw(gl, draw, width, height)
        if draw.indices is None:
            gl.drawArrays(draw.mode, draw.first, draw.vertex_count())
        else:
            ibuf = gl.createBuffer()
            gl.bindBuffer(E.ELEMENT_ARRAY_BUFFER, ibuf)
            gl.bufferData(E.ELEMENT_ARRAY_BUFFER, np.ascontiguousarray(draw.indices, dtype=np.uint16), E.STATIC_DRAW)
            gl.drawElements(draw.mode, draw.vertex_count(), E.UNSIGNED_SHORT, 2 * draw.first)
        for loc in locations:
            gl.disableVertexAttribArray(loc)

    def _clear(self, gl: Any, clear: Clear, width: int, height: int) -> None:
        _apply_state(gl, clear.state, width, height)
        bits = 0
        if clear.color is not None:
            gl.clearColor(*clear.color)
            bits |= E.COLOR_BUFFER_BIT
        if clear.depth is not None:
            gl.clearDepth(clear.depth)
            bits |= E.DEPTH_BUFFER_BIT
        if clear.stencil is not None:
            gl.clearStencil(clear.stencil)
            bits |= E.STENCIL_BUFFER_BIT
        gl.clear(bits)

    def render_context(self, scene: Scene) -> Any:
        """Draw ``scene`` and return the context it was drawn in (for readPixels)."""
        gl = self.context(scene.width, scene.height, scene.target)
        for step in scene.steps:
            (self._clear if step.is_clear else self._draw)(gl, step, scene.width, scene.height)
        error = gl.getError()
        if error != E.NO_ERROR:
            raise AssertionError(f"{scene.name}: tinygl reported GL error {error:#06x}")
        return gl

    def render(self, scene: Scene) -> np.ndarray:
        """Draw ``scene``; (H, W) uint16 RGB565 with row 0 at the top."""
        return np.array(tinygl.framebuffer(self.render_context(scene)), dtype=np.uint16)

    def render_rgba8(self, scene: Scene) -> np.ndarray:
        """Draw ``scene``; readPixels(RGBA, UNSIGNED_BYTE) of its target, (H, W, 4), row 0 = window y 0."""
        gl = self.render_context(scene)
        return gl.readPixels(0, 0, scene.width, scene.height, E.RGBA, E.UNSIGNED_BYTE)


# --------------------------------------------------------------------------------------------------------
# The conformance scenes
# --------------------------------------------------------------------------------------------------------

W, H = 160, 128  # ST7735 landscape: not square, so a swapped axis shows
BLACK = (0.0, 0.0, 0.0, 1.0)
FLAT = {"mvp": IDENTITY, "pointSize": 1.0}


def win_draw(xy: Any, colors: Any, mode: int = E.TRIANGLES, z: Any = 0.0, state: State = State(),
             shaders: ShaderPair = COLOR, width: int = W, height: int = H, uniforms: dict | None = None,
             indices: Any = None) -> Draw:
    """A draw of vertices given in window pixels (bottom-left origin) through an identity mvp."""
    xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    ndc = window_to_ndc(xy, width, height)
    zz = np.broadcast_to(np.asarray(z, dtype=np.float64), (len(xy),))
    colors = np.broadcast_to(np.asarray(colors, dtype=np.float64), (len(xy), 4))
    pos = np.column_stack([ndc, zz, np.ones(len(xy))])
    return Draw(shaders, {"vPosition": f32(pos), "vColor": f32(colors)}, mode, {**FLAT, **(uniforms or {})}, state,
                None if indices is None else np.asarray(indices, dtype=np.uint16))


def random_triangle_scene(xy: list[tuple[float, float]], colors: list[tuple[float, float, float]]) -> Scene:
    """One Gouraud triangle at window positions ``xy`` (hypothesis-chosen, on or near the snap grid)."""
    rgba = [(*c, 1.0) for c in colors]
    return Scene("random_triangle", W, H, [Clear(BLACK), win_draw(xy, rgba)])


def _jittered_grid(nx: int, ny: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    gx, gy = np.meshgrid(np.linspace(-6, W + 6, nx), np.linspace(-5, H + 5, ny))
    pts = np.stack([gx, gy], axis=-1) + rng.uniform(-6, 6, size=(ny, nx, 2))
    return np.round(pts * 256) / 256 + np.where(rng.random((ny, nx, 1)) < 0.5, 0.0, 0.5)  # on grid / half pixels


def _grid_indices(nx: int, ny: int) -> np.ndarray:
    idx = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            a, b, c, d = j * nx + i, j * nx + i + 1, (j + 1) * nx + i, (j + 1) * nx + i + 1
            idx += [a, b, d, a, d, c]
    return np.array(idx)


def mesh_scenes() -> list[Scene]:
    """Shared-edge meshes: each pixel covered exactly once (additive blend would reveal double hits)."""
    nx, ny = 9, 7
    pts = _jittered_grid(nx, ny, 7).reshape(-1, 2)
    idx = _grid_indices(nx, ny)
    rng = np.random.default_rng(3)
    tri_colors = rng.uniform(0.2, 1.0, size=(len(idx) // 3, 4))
    tri_colors[:, 3] = 1
    soup = pts[idx]
    colored = win_draw(soup, np.repeat(tri_colors, 3, axis=0))
    add = blend(E.ONE, E.ONE)
    additive = win_draw(pts, (0.25, 0.25, 0.25, 1.0), indices=idx, state=add)
    # A fan of thin slivers around a centre on a pixel centre: many edges meet at one point.
    k = 24
    ang = np.arange(k + 1) * 2 * math.pi / k
    ring = np.column_stack([80.5 + 50 * np.cos(ang), 64.5 + 50 * np.sin(ang)])
    centre = np.array([80.5, 64.5])
    fan = np.concatenate([[centre, ring[i], ring[i + 1]] for i in range(k)])
    return [
        Scene("mesh_colored", W, H, [Clear(BLACK), colored]),
        Scene("mesh_additive_indexed", W, H, [Clear(BLACK), additive]),
        Scene("mesh_pinwheel_additive", W, H, [Clear(BLACK), win_draw(fan, (0.25, 0.25, 0.25, 1.0), state=add)]),
    ]


def fan_strip_scenes() -> list[Scene]:
    """TRIANGLE_FAN and TRIANGLE_STRIP with back-face culling on, so a wrong winding drops triangles."""
    k = 10
    ang = np.linspace(0.2, 2 * math.pi - 0.4, k)
    fan_xy = np.concatenate([[[70.3, 60.7]], np.column_stack([70.3 + 55 * np.cos(ang), 60.7 + 50 * np.sin(ang)])])
    rng = np.random.default_rng(11)
    fan_col = np.column_stack([rng.uniform(0.2, 1, (k + 1, 3)), np.ones(k + 1)])
    xs = np.linspace(5.25, 150.75, 12)
    strip_xy = np.column_stack([np.repeat(xs, 2)[:23], np.tile([100.875, 20.125], 12)[:23] + np.sin(np.arange(23))])
    strip_col = np.column_stack([rng.uniform(0.2, 1, (23, 3)), np.ones(23)])
    cull = State(enable=(E.CULL_FACE,))
    return [
        Scene("triangle_fan", W, H, [Clear(BLACK), win_draw(fan_xy, fan_col, E.TRIANGLE_FAN, state=cull)]),
        Scene("triangle_strip", W, H, [Clear(BLACK), win_draw(strip_xy, strip_col, E.TRIANGLE_STRIP, state=cull)]),
    ]


def guard_band_scenes() -> list[Scene]:
    """Triangles reaching past the viewport edges, some beyond the 8192-pixel guard band."""
    col = [(1, 0.2, 0.2, 1), (0.2, 1, 0.2, 1), (0.2, 0.2, 1, 1)]
    near = win_draw([(-40.5, 10.25), (200.75, -30.0), (90.125, 170.5)], col)
    far = win_draw([(-20000.0, -50.0), (30.5, 20000.25), (140.25, 100.75)], col)
    huge = win_draw([(-1.0e6, -1.0e6), (1.0e6, -1.0e6), (0.0, 1.0e6)], [(0.3, 0.6, 0.9, 1)] * 3)
    return [
        Scene("guard_band_edges", W, H, [Clear(BLACK), near]),
        Scene("guard_band_far", W, H, [Clear(BLACK), far]),
        Scene("guard_band_huge", W, H, [Clear(BLACK), huge]),
    ]


def clipping_scenes() -> list[Scene]:
    """Triangles crossing the near and far planes (and behind the eye) under a perspective matrix."""
    proj = perspective(60.0, W / H, 1.0, 8.0)
    # Eye-space triangles: z from in front of near to behind the eye; and one reaching past far.
    tris = np.array([
        [[-2.0, -1.0, -0.3], [1.5, -1.2, -3.0], [0.2, 1.4, -5.0]],       # crosses near
        [[-1.5, 0.5, 2.0], [1.0, 0.8, -2.5], [-0.5, -1.0, -3.5]],        # one vertex behind the eye
        [[-3.0, -2.0, -4.0], [3.0, -1.5, -12.0], [0.5, 2.5, -6.0]],      # crosses far
        [[-4.0, 2.0, -0.5], [4.0, 2.5, -0.5], [0.0, -3.0, -20.0]],       # crosses both
    ])
    rng = np.random.default_rng(5)
    draws = []
    for tri in tris:
        pos = np.column_stack([tri, np.ones(3)])
        col = np.column_stack([rng.uniform(0.2, 1, (3, 3)), np.ones(3)])
        draws.append(Draw(COLOR, {"vPosition": f32(pos), "vColor": f32(col)}, E.TRIANGLES,
                          {"mvp": proj, "pointSize": 1.0}))
    # gl_FragCoord.z after clipping, through the depth range (0.2, 0.9)
    draws.append(Draw(FRAG_COORD, {"vPosition": draws[3].attributes["vPosition"], "vColor": f32(np.ones((3, 4)))},
                      E.TRIANGLES, {"mvp": proj, "pointSize": 1.0, "size": np.array([W, H], dtype=np.float64)},
                      State(depth_range=(0.2, 0.9))))
    names = [f"clip_near_far_{i}" for i in range(4)] + ["clip_frag_coord_depth_range"]
    return [Scene(name, W, H, [Clear(BLACK), draw]) for name, draw in zip(names, draws)]


def _interpenetrating(state: State, clear_depth: float = 1.0) -> Scene:
    a = win_draw([(10.5, 10.25), (150.0, 30.75), (60.125, 120.0)], (1.0, 0.3, 0.2, 1), z=[-0.8, 0.7, 0.1], state=state)
    b = win_draw([(20.0, 110.5), (30.25, 5.0), (152.5, 80.375)], (0.2, 0.4, 1.0, 1), z=[0.6, -0.5, 0.0], state=state)
    name = f"depth_{_ENUM_NAMES.get(state.depth_func, state.depth_func)}" + ("" if state.depth_mask else "_nomask")
    return with_depth_ties_exempt(Scene(name, W, H, [Clear(BLACK, clear_depth), a, b]))


_ENUM_NAMES = {getattr(E, n): n for n in ("NEVER", "LESS", "EQUAL", "LEQUAL", "GREATER", "NOTEQUAL", "GEQUAL",
                                          "ALWAYS")}


def depth_scenes() -> list[Scene]:
    """Two interpenetrating triangles under each depthFunc (cleared to 1, or 0 for the GREATER family)."""
    scenes = []
    for func in (E.LESS, E.LEQUAL, E.GREATER, E.GEQUAL, E.NOTEQUAL, E.ALWAYS, E.NEVER):
        clear_depth = 0.0 if func in (E.GREATER, E.GEQUAL) else (0.5 if func == E.NOTEQUAL else 1.0)
        scenes.append(_interpenetrating(State(enable=(E.DEPTH_TEST,), depth_func=func), clear_depth))
    scenes.append(_interpenetrating(State(enable=(E.DEPTH_TEST,), depth_mask=False)))
    # EQUAL: the same triangle again passes exactly where it was written.
    tri = [(12.5, 8.25), (150.0, 40.75), (50.125, 120.0)]
    z = [-0.7, 0.5, 0.2]
    first = win_draw(tri, (0.9, 0.2, 0.2, 1), z=z, state=State(enable=(E.DEPTH_TEST,)))
    again = win_draw(tri, (0.2, 0.9, 0.3, 1), z=z, state=State(enable=(E.DEPTH_TEST,), depth_func=E.EQUAL))
    scenes.append(Scene("depth_EQUAL_redraw", W, H, [Clear(BLACK), first, again]))
    return scenes


def culling_scenes() -> list[Scene]:
    """CCW and CW triangles under each cullFace x frontFace; colour shows gl_FrontFacing."""
    ccw = [(10.0, 10.0), (70.5, 12.25), (40.25, 60.75)]
    cw = [(90.0, 70.0), (120.5, 120.25), (150.25, 72.75)]
    both = np.array(ccw + cw)
    col = [(1, 0.8, 0.2, 1)] * 3 + [(0.2, 0.8, 1, 1)] * 3
    scenes = [Scene("facing_no_cull", W, H, [Clear(BLACK), win_draw(both, col, shaders=FACING)])]
    for front in (E.CCW, E.CW):
        for mode in (E.BACK, E.FRONT, E.FRONT_AND_BACK):
            st = State(enable=(E.CULL_FACE,), cull_face=mode, front_face=front)
            name = f"cull_{_CULL_NAMES[mode]}_front_{'ccw' if front == E.CCW else 'cw'}"
            scenes.append(Scene(name, W, H, [Clear(BLACK), win_draw(both, col, state=st, shaders=FACING)]))
    return scenes


_CULL_NAMES = {E.BACK: "back", E.FRONT: "front", E.FRONT_AND_BACK: "front_and_back"}


def _big_quad(color: Any, state: State = State(), width: int = W, height: int = H) -> Draw:
    return win_draw([(-5, -5), (width + 5, -5), (width + 5, height + 5), (-5, -5), (width + 5, height + 5),
                     (-5, height + 5)], color, state=state, width=width, height=height)


def scissor_viewport_scenes() -> list[Scene]:
    """Scissor box, scissored clear, and a viewport away from the origin."""
    sc = State(enable=(E.SCISSOR_TEST,), scissor=(23, 17, 61, 45))
    tri = [(5.5, 3.25), (155.0, 20.5), (70.25, 125.75)]
    col = [(1, 0.2, 0.2, 1), (0.2, 1, 0.2, 1), (0.2, 0.2, 1, 1)]
    vp = State(viewport=(37, 21, 90, 70))
    vp_tri = Draw(COLOR, {"vPosition": f32([[-1.4, -1.3, 0, 1], [1.2, -0.9, 0, 1], [0.1, 1.6, 0, 1]]),
                          "vColor": f32(col)}, E.TRIANGLES, FLAT, vp)
    vp_pts = Draw(COLOR, {"vPosition": f32([[-0.5, -0.5, 0, 1], [0.98, 0.0, 0, 1], [0.0, -1.0, 0, 1]]),
                          "vColor": f32(col)}, E.POINTS, {"mvp": IDENTITY, "pointSize": 5.0}, vp)
    return [
        Scene("scissor_draw", W, H, [Clear(BLACK), win_draw(tri, col, state=sc)]),
        Scene("scissor_clear", W, H, [Clear(BLACK), Clear((0.2, 0.6, 1.0, 1.0), 1.0, sc)]),
        # a scissored depth-only clear to 0.3 hides a triangle at depth 0.5 inside the box only
        Scene("scissor_depth_clear", W, H, [Clear(BLACK), Clear(None, 0.3, sc),
                                            win_draw(tri, col, state=State(enable=(E.DEPTH_TEST,)))]),
        # depthMask(false) leaves the depth buffer alone: the second triangle is tested against the clear
        Scene("depth_mask_clear", W, H, [Clear(BLACK), Clear(None, 0.3, State(depth_mask=False)),
                                         win_draw(tri, col, z=0.2, state=State(enable=(E.DEPTH_TEST,)))]),
        Scene("viewport_offset", W, H, [Clear(BLACK), vp_tri]),
        Scene("viewport_offset_points", W, H, [Clear(BLACK), vp_pts]),
    ]


def blend_mask_scenes() -> list[Scene]:
    """SRC_ALPHA/ONE_MINUS_SRC_ALPHA, ONE/ONE, a constant colour, and colour masks."""
    base = win_draw([(10, 10), (150, 20), (80, 120)], (0.9, 0.3, 0.1, 1.0))
    over = win_draw([(20, 110), (40, 5), (155, 70)], [(0.1, 0.4, 0.9, 0.5), (0.2, 0.9, 0.3, 0.25), (1, 1, 1, 0.8)],
                    state=blend(E.SRC_ALPHA, E.ONE_MINUS_SRC_ALPHA))
    add = win_draw([(20, 110), (40, 5), (155, 70)], (0.3, 0.5, 0.6, 1.0), state=blend(E.ONE, E.ONE))
    const = win_draw([(20, 110), (40, 5), (155, 70)], (0.8, 0.8, 0.8, 1.0),
                     state=blend(E.CONSTANT_COLOR, E.ONE_MINUS_CONSTANT_COLOR, blend_color=(0.25, 0.5, 0.75, 1.0)))
    dst_alpha = win_draw([(20, 110), (40, 5), (155, 70)], (0.6, 0.7, 0.2, 0.3),
                         state=blend(E.ONE_MINUS_DST_ALPHA, E.DST_ALPHA))  # no alpha plane: dst alpha is 1
    saturate = win_draw([(20, 110), (40, 5), (155, 70)], (0.6, 0.7, 0.9, 0.6),
                        state=blend(E.SRC_ALPHA_SATURATE, E.ONE_MINUS_SRC_COLOR))
    grey = (0.4, 0.4, 0.4, 1.0)
    masked = win_draw([(20, 110), (40, 5), (155, 70)], (1.0, 0.9, 0.8, 1.0),
                      state=State(color_mask=(True, False, True, True)))
    return [
        Scene("blend_alpha", W, H, [Clear((0.1, 0.1, 0.1, 1)), base, over]),
        Scene("blend_add", W, H, [Clear((0.1, 0.1, 0.1, 1)), base, add]),
        Scene("blend_constant", W, H, [Clear((0.1, 0.1, 0.1, 1)), base, const]),
        Scene("blend_dst_alpha", W, H, [Clear((0.1, 0.1, 0.1, 1)), base, dst_alpha]),
        Scene("blend_alpha_saturate", W, H, [Clear((0.1, 0.1, 0.1, 1)), base, saturate]),
        Scene("color_mask", W, H, [Clear(grey), masked]),
        Scene("color_mask_clear", W, H, [Clear(grey), Clear((1.0, 0.0, 1.0, 1.0), None,
                                                             State(color_mask=(False, True, True, False)))]),
    ]


def perspective_varying_scenes() -> list[Scene]:
    """A receding quad with corner colours: screen-linear and perspective-correct interpolation differ."""
    proj = perspective(50.0, W / H, 0.5, 20.0)
    quad = np.array([[-1.0, -1.0, -1.2, 1], [1.0, -1.0, -1.2, 1], [1.0, 1.0, -9.0, 1], [-1.0, 1.0, -9.0, 1]])
    col = np.array([[1, 0, 0, 1], [0, 1, 0, 1], [0, 0, 1, 1], [1, 1, 1, 1]], dtype=np.float64) * 0.8 + 0.1
    col[:, 3] = 1
    idx = np.array([0, 1, 2, 0, 2, 3])
    draw = Draw(COLOR, {"vPosition": f32(quad), "vColor": f32(col)}, E.TRIANGLES, {"mvp": proj, "pointSize": 1.0},
                indices=idx.astype(np.uint16))
    fc = Draw(FRAG_COORD, {"vPosition": f32(quad), "vColor": f32(col)}, E.TRIANGLES,
              {"mvp": proj, "pointSize": 1.0, "size": np.array([W, H], dtype=np.float64)},
              indices=idx.astype(np.uint16))
    return [Scene("perspective_gouraud", W, H, [Clear(BLACK), draw]),
            Scene("frag_coord", W, H, [Clear(BLACK), fc])]


def point_scenes() -> list[Scene]:
    """Points of sizes 1..10 at subpixel positions (gl_PointSize), plain and showing gl_PointCoord."""
    scenes = []
    sizes = (1.0, 2.0, 3.0, 4.5, 7.0, 10.0)
    rng = np.random.default_rng(17)
    for s in sizes:
        xy = np.column_stack([np.linspace(8.3, 150.6, 9), rng.uniform(8, 120, 9)])
        xy = np.round(xy * 256) / 256
        xy[::3] = np.floor(xy[::3]) + 0.5  # some on pixel centres
        xy[1::3] = np.floor(xy[1::3])  # some on pixel corners
        col = np.column_stack([rng.uniform(0.2, 1, (9, 3)), np.ones(9)])
        u = {"pointSize": s}
        scenes.append(Scene(f"points_size_{s:g}", W, H, [Clear(BLACK), win_draw(xy, col, E.POINTS, uniforms=u)]))
    big = win_draw([(40.3, 60.7), (100.5, 64.0)], (1, 1, 1, 1), E.POINTS, shaders=POINT_COORD,
                   uniforms={"pointSize": 16.0})
    scenes.append(Scene("points_point_coord", W, H, [Clear(BLACK), big]))
    return scenes


LINE_NOTE = ("pixels where llvmpipe departs from the exact diamond-exit rule are exempt (GL's relaxed line rules "
             "permit that); everywhere else tinygl must agree with both")


def segments(xy: np.ndarray, mode: int) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The (start, end) window points of the segments LINES / LINE_STRIP / LINE_LOOP make of ``xy``."""
    pts = [tuple(float(c) for c in p) for p in np.asarray(xy, dtype=np.float64)]
    if mode == E.LINES:
        return list(zip(pts[0::2], pts[1::2]))
    pairs = list(itertools.pairwise(pts))
    return pairs + [(pts[-1], pts[0])] if mode == E.LINE_LOOP else pairs


def line_scene(name: str, xy: Any, colors: Any, mode: int, width: int = W, height: int = H) -> Scene:
    """Lines given in window pixels on a black panel; the scene keeps its segments for the spec reference."""
    return Scene(name, width, height, [Clear(BLACK), win_draw(xy, colors, mode, width=width, height=height)],
                 note=LINE_NOTE, segments=segments(xy, mode))


def line_scenes() -> list[Scene]:
    """Horizontal, vertical, diagonal and short lines; LINES, LINE_STRIP and LINE_LOOP."""
    segs = {
        "horizontal": [(10.5, 20.5), (150.5, 20.5), (12.25, 40.0), (140.75, 40.0), (20.0, 60.3), (130.0, 60.3),
                       (140.5, 80.5), (15.5, 80.5)],
        "vertical": [(20.5, 5.5), (20.5, 120.5), (40.0, 10.25), (40.0, 110.75), (60.3, 8.0), (60.3, 100.0),
                     (80.5, 110.5), (80.5, 15.5)],
        "diagonal": [(5.5, 5.5), (120.5, 120.5), (150.25, 10.0), (30.75, 100.5), (10.0, 100.0), (150.0, 60.0),
                     (80.0, 5.0), (95.0, 125.0)],
        "short": [(10.5, 10.5), (11.0, 10.5), (20.2, 20.2), (20.8, 20.9), (30.0, 30.0), (32.0, 31.0), (40.5, 40.0),
                  (40.5, 43.0), (50.25, 50.75), (51.75, 50.25)],
    }
    scenes = [line_scene(f"lines_{name}", xy, (1.0, 0.8, 0.3, 1.0), E.LINES) for name, xy in segs.items()]
    ang = np.linspace(0, 2 * math.pi, 9)[:-1] + 0.1
    ring = np.column_stack([80.0 + 50 * np.cos(ang), 64.0 + 50 * np.sin(ang)])
    ring = np.round(ring * 256) / 256
    col = np.column_stack([np.linspace(0.2, 1, 8), np.linspace(1, 0.2, 8), np.full(8, 0.6), np.ones(8)])
    scenes.append(line_scene("line_strip", ring, col, E.LINE_STRIP))
    scenes.append(line_scene("line_loop", ring, col, E.LINE_LOOP))
    return scenes


def polygon_offset_scenes() -> list[Scene]:
    """Coplanar triangles: the second wins only with polygonOffset (units, and factor on a slope)."""
    tri = [(10.5, 10.25), (150.0, 30.75), (60.125, 120.0)]
    z = [-0.6, 0.4, 0.1]
    depth = State(enable=(E.DEPTH_TEST,))
    first = win_draw(tri, (0.9, 0.2, 0.2, 1), z=z, state=depth)
    scenes = []
    for name, (factor, units) in {"units": (0.0, -2.0), "factor": (-1.0, 0.0), "away": (1.0, 1.0)}.items():
        st = State(enable=(E.DEPTH_TEST, E.POLYGON_OFFSET_FILL), polygon_offset=(factor, units))
        second = win_draw(tri, (0.2, 0.9, 0.3, 1), z=z, state=st)
        scenes.append(Scene(f"polygon_offset_{name}", W, H, [Clear(BLACK), first, second]))
    return scenes


def attribute_scenes() -> list[Scene]:
    """vec2 positions and vec3 colours read into vec4 attributes (defaults z = 0, w = 1, alpha = 1), and
    drawElements starting part-way into the index buffer."""
    xy = np.array([(10.25, 10.5), (150.75, 30.25), (70.5, 120.125), (20.5, 100.75), (140.25, 110.5)])
    ndc = window_to_ndc(xy, W, H)
    rgb = np.array([(1, 0.2, 0.2), (0.2, 1, 0.2), (0.2, 0.2, 1), (1, 1, 0.2), (0.2, 1, 1)])
    narrow = Draw(COLOR, {"vPosition": f32(ndc), "vColor": f32(rgb)}, E.TRIANGLES, FLAT, count=3)
    indexed = Draw(COLOR, {"vPosition": f32(ndc), "vColor": f32(rgb)}, E.TRIANGLES, FLAT,
                   indices=np.array([4, 4, 4, 0, 1, 3, 3, 1, 4, 2, 2], dtype=np.uint16), first=3, count=6)
    return [Scene("attribute_defaults_vec2_vec3", W, H, [Clear(BLACK), narrow]),
            Scene("draw_elements_offset", W, H, [Clear(BLACK), indexed])]


def discard_scene() -> Scene:
    """A fragment shader discarding a 4x4-pixel checkerboard by gl_FragCoord."""
    tri = [(5.5, 3.25), (155.0, 20.5), (70.25, 125.75)]
    return Scene("discard", W, H, [Clear(BLACK), win_draw(tri, (0.3, 0.9, 0.5, 1), shaders=DISCARD)])


def conformance_scenes() -> list[Scene]:
    """Every fixed conformance scene (the random triangles come from hypothesis in the test)."""
    return [
        *mesh_scenes(), *fan_strip_scenes(), *guard_band_scenes(), *clipping_scenes(), *depth_scenes(),
        *culling_scenes(), *scissor_viewport_scenes(), *blend_mask_scenes(), *perspective_varying_scenes(),
        *point_scenes(), *line_scenes(), *polygon_offset_scenes(), *attribute_scenes(), discard_scene(),
        with_depth_ties_exempt(gasket_scene("gasket4", W, H, 3, 30.0)),
        with_depth_ties_exempt(gasket_scene("gasket4_portrait_128x160", 128, 160, 3, 75.0)),
        sphere_scene("sphere_lit", W, H, 3, 20.0),
        sphere_scene("sphere_lit_240x240", 240, 240, 4, 50.0),
        sphere_scene("sphere_phong", W, H, 3, 70.0, PHONG),
        cube_scene("cube", W, H, 25.0),
        cube_scene("cube_320x240", 320, 240, 140.0),
    ]
