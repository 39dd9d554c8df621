"""The book's standard shader pairs (chapters 2, 4-7), written against tinygl's shader contract.

Each pair is a :class:`ShaderPair` ``(vertex, fragment)``, so
``tinygl.create_program(gl, *book.gouraud_blinn_phong)`` is the book's
``initShaders(gl, "vertex-shader", "fragment-shader")``. Names of attributes, uniforms and
varyings are the book's, so its application code (getAttribLocation, getUniformLocation) ports
unchanged. Where the printed shaders have slips these follow OpenGL and say so.

Lighting (6.8.3, 6.10) is done in eye coordinates: ``lightPosition`` is given in eye
coordinates, a point light when its w is non-zero and a direction towards the light when w = 0
(GL's convention); the viewer is at the eye-space origin.
"""
from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from tinygl import mv
from tinygl.gl.program import FragmentShader, VertexShader, fragment_shader, vertex_shader
from tinygl.shaders.glsl import dot, max, mul, normalize, pow, reflect, texture2D, textureCube, vec4

__all__ = [
    "ShaderPair", "color_passthrough", "uniform_color", "gasket3_position_colour", "transform_color",
    "gouraud_blinn_phong", "phong_per_fragment", "toon", "shadow", "shadow_matrix", "texture_color", "texture_replace",
    "reflection_map",
]

_LIGHT_UNIFORMS = {"ambientProduct": "vec4", "diffuseProduct": "vec4", "specularProduct": "vec4",
                   "shininess": "float"}
_MATRIX_UNIFORMS = {"modelViewMatrix": "mat4", "projectionMatrix": "mat4"}


class ShaderPair(NamedTuple):
    """A vertex shader and the fragment shader it links with."""

    vertex: VertexShader
    fragment: FragmentShader


@fragment_shader(varyings={"fColor": "vec4"})
def _interpolated_color(v: dict, u: dict, b: Any) -> np.ndarray:
    """gl_FragColor = fColor; the interpolated vertex colour (2.10.1, 2.10.3)."""
    return v["fColor"]


@fragment_shader(uniforms={"fColor": "vec4"})
def _uniform_color(v: dict, u: dict, b: Any) -> np.ndarray:
    """gl_FragColor = fColor; one colour from a uniform (5.10.1 uses it for the shadow)."""
    return np.broadcast_to(u["fColor"], (b.FragCoord.shape[0], 4))


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, varyings={"fColor": "vec4"})
def _color_passthrough_vs(a: dict, u: dict) -> tuple:
    """fColor = vColor; gl_Position = vPosition (2.10.3's coloured gasket, 4.6.6's cube).

    4.6.6 prints gl_Position = 0.5 * vPosition, which halves w too and so changes nothing.
    """
    return a["vPosition"], {"fColor": a["vColor"]}


@vertex_shader(attributes={"vPosition": "vec4"})
def _position_vs(a: dict, u: dict) -> np.ndarray:
    """gl_Position = vPosition (2.8.3, the gasket's first vertex shader)."""
    return a["vPosition"]


@vertex_shader(attributes={"vPosition": "vec4"}, varyings={"fColor": "vec4"})
def _gasket3_vs(a: dict, u: dict) -> tuple:
    """fColor = vec4((1.0 + vPosition.xyz) / 2.0, 1.0); gl_Position = vPosition (2.10.1)."""
    p = a["vPosition"]
    return p, {"fColor": vec4((1.0 + p[:, :3]) / 2.0, 1.0)}


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, uniforms=_MATRIX_UNIFORMS,
               varyings={"fColor": "vec4"})
def _transform_color_vs(a: dict, u: dict) -> tuple:
    """gl_Position = projectionMatrix * modelViewMatrix * vPosition; fColor = vColor (5.4.6)."""
    return mul(u["projectionMatrix"], mul(u["modelViewMatrix"], a["vPosition"])), {"fColor": a["vColor"]}


@vertex_shader(attributes={"vPosition": "vec4"}, uniforms=_MATRIX_UNIFORMS)
def _transform_vs(a: dict, u: dict) -> np.ndarray:
    """gl_Position = projectionMatrix * modelViewMatrix * vPosition (5.10.1's shadow program)."""
    return mul(u["projectionMatrix"], mul(u["modelViewMatrix"], a["vPosition"]))


def _eye_vectors(eye: np.ndarray, a: dict, u: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unnormalized N, L, E in eye coordinates for the vertices at ``eye`` = modelViewMatrix * vPosition (6.8.3, signs corrected).

    The book writes pos = -(modelViewMatrix * vPosition).xyz and N = modelViewMatrix * vNormal;
    here pos is the eye-space position itself, L = light - pos (or the light's direction when
    lightPosition.w == 0), E = -pos towards the viewer, and N = normalMatrix * vNormal.xyz.
    """
    pos = eye[:, :3]
    light = np.asarray(u["lightPosition"])
    lvec = np.broadcast_to(light[:3], pos.shape) if light[3] == 0.0 else light[:3] - pos
    return mul(u["normalMatrix"], a["vNormal"][:, :3]), lvec, -pos


def _blinn_phong(n: np.ndarray, l: np.ndarray, e: np.ndarray, u: dict) -> np.ndarray:
    """ambient + max(L.N, 0) diffuse + max(N.H, 0)^shininess specular, alpha 1 (6.3, 6.8.3).

    N, L, E are normalized here; the specular term is dropped where the light is behind the
    surface (L.N < 0), as in the book.
    """
    nn, ll, ee = normalize(n), normalize(l), normalize(e)
    h = normalize(ll + ee)
    ln = dot(ll, nn)
    # The colour is built transposed, as 4 rows of N (a uniform vec4 as a column times a row of
    # per-vertex scalars): the same products and sums as ambient + diffuse + specular over (N, 4),
    # in contiguous passes instead of N rows of 4.
    diffuse = _column(u["diffuseProduct"]) * max(ln, 0.0).T
    specular = _column(u["specularProduct"]) * pow(max(dot(nn, h), 0.0), u["shininess"]).T
    np.copyto(specular, 0.0, where=(ln < 0.0).T)
    color = _column(u["ambientProduct"]) + diffuse
    color += specular
    color[3] = 1.0
    return color.T


def _column(vector: Any) -> np.ndarray:
    """A uniform vec4 as a (4, 1) column, to scale a (1, N) row of per-vertex scalars."""
    return np.asarray(vector, dtype=np.float64).reshape(4, 1)


@vertex_shader(attributes={"vPosition": "vec4", "vNormal": "vec4"},
               uniforms={**_LIGHT_UNIFORMS, **_MATRIX_UNIFORMS, "lightPosition": "vec4", "normalMatrix": "mat3"},
               varyings={"fColor": "vec4"})
def _gouraud_vs(a: dict, u: dict) -> tuple:
    """Per-vertex Blinn-Phong (6.8.3): fColor = ambient + diffuse + specular, interpolated."""
    eye = mul(u["modelViewMatrix"], a["vPosition"])
    n, l, e = _eye_vectors(eye, a, u)
    return mul(u["projectionMatrix"], eye), {"fColor": _blinn_phong(n, l, e, u)}


@vertex_shader(attributes={"vPosition": "vec4", "vNormal": "vec4"},
               uniforms={**_MATRIX_UNIFORMS, "lightPosition": "vec4", "normalMatrix": "mat3"},
               varyings={"N": "vec3", "L": "vec3", "E": "vec3"})
def _phong_vs(a: dict, u: dict) -> tuple:
    """Per-fragment lighting's vertex half (6.10): eye-space N, L, E as varyings, unnormalized.

    The book normalizes L in the vertex shader; leaving L = light - pos and E = -pos
    unnormalized makes their interpolation exact (they are linear in position).
    """
    eye = mul(u["modelViewMatrix"], a["vPosition"])
    n, l, e = _eye_vectors(eye, a, u)
    return mul(u["projectionMatrix"], eye), {"N": n, "L": l, "E": e}


@fragment_shader(varyings={"N": "vec3", "L": "vec3", "E": "vec3"}, uniforms=_LIGHT_UNIFORMS)
def _phong_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    """Per-fragment Blinn-Phong (6.10) on the interpolated N, L, E, normalized per fragment."""
    return _blinn_phong(v["N"], v["L"], v["E"], u)


TOON_LIGHT = np.array([1.0, 1.0, 0.0, 1.0])  # color1, yellow
TOON_DARK = np.array([1.0, 0.0, 0.0, 1.0])  # color2, red
TOON_EDGE = np.array([0.0, 0.0, 0.0, 1.0])  # color3, black
TOON_THRESHOLD = 0.5  # L.N above this is lit
TOON_SILHOUETTE = 0.01  # |E.N| below this is on the silhouette


@fragment_shader(varyings={"N": "vec3", "L": "vec3", "E": "vec3"})
def _toon_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    """Two-tone cartoon shading with black silhouettes (6.11), per fragment.

    Yellow where L.N > 0.5, else red; black where |E.N| < 0.01. The book prints the
    silhouette test as ``abs(dot(viewv, norm) < 0.01)``; the parenthesis belongs after dot().
    """
    n, l, e = normalize(v["N"]), normalize(v["L"]), normalize(v["E"])
    color = np.where(dot(l, n) > TOON_THRESHOLD, TOON_LIGHT, TOON_DARK)
    return np.where(np.abs(dot(e, n)) < TOON_SILHOUETTE, TOON_EDGE, color)


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4", "vTexCoord": "vec2"}, uniforms=_MATRIX_UNIFORMS,
               varyings={"fColor": "vec4", "fTexCoord": "vec2"})
def _texture_vs(a: dict, u: dict) -> tuple:
    """fColor = vColor; fTexCoord = vTexCoord; gl_Position = projectionMatrix * modelViewMatrix * vPosition (7.5)."""
    return (mul(u["projectionMatrix"], mul(u["modelViewMatrix"], a["vPosition"])),
            {"fColor": a["vColor"], "fTexCoord": a["vTexCoord"]})


@fragment_shader(varyings={"fColor": "vec4", "fTexCoord": "vec2"}, uniforms={"texMap": "sampler2D"})
def _texture_color_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    """gl_FragColor = fColor * texture2D(texMap, fTexCoord) (7.5.3: the texture as a mask)."""
    return v["fColor"] * texture2D(u["texMap"], v["fTexCoord"])


@fragment_shader(varyings={"fColor": "vec4", "fTexCoord": "vec2"}, uniforms={"texture": "sampler2D"})
def _texture_replace_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    """gl_FragColor = texture2D(texture, fTexCoord) (7.5.3: the texture alone)."""
    return texture2D(u["texture"], v["fTexCoord"])


@vertex_shader(attributes={"vPosition": "vec4", "Normal": "vec4"}, uniforms=_MATRIX_UNIFORMS, varyings={"R": "vec3"})
def _reflection_vs(a: dict, u: dict) -> tuple:
    """eyePos = modelViewMatrix * vPosition; N = modelViewMatrix * Normal; R = reflect(eyePos.xyz, N.xyz) (7.8;
    the book builds its ModelView from theta in the shader and draws without a projection)."""
    eye = mul(u["modelViewMatrix"], a["vPosition"])
    n = mul(u["modelViewMatrix"], a["Normal"])
    return mul(u["projectionMatrix"], eye), {"R": reflect(eye[:, :3], n[:, :3])}


@fragment_shader(varyings={"R": "vec3"}, uniforms={"texMap": "samplerCube"})
def _reflection_fs(v: dict, u: dict, b: Any) -> np.ndarray:
    """gl_FragColor = textureCube(texMap, R) (7.8)."""
    return textureCube(u["texMap"], v["R"])


#: 2.10.3: vPosition, vColor -> fColor interpolated (the coloured gasket).
color_passthrough = ShaderPair(_color_passthrough_vs, _interpolated_color)
#: 2.8.3: vPosition as is; every fragment gets the uniform fColor.
uniform_color = ShaderPair(_position_vs, _uniform_color)
#: 2.10.1: the 3-D gasket coloured by position, colour = (1 + pos) / 2.
gasket3_position_colour = ShaderPair(_gasket3_vs, _interpolated_color)
#: 5.4.6: projectionMatrix * modelViewMatrix * vPosition, with vColor interpolated.
transform_color = ShaderPair(_transform_color_vs, _interpolated_color)
#: 6.8.3: Gouraud shading with per-vertex Blinn-Phong lighting.
gouraud_blinn_phong = ShaderPair(_gouraud_vs, _interpolated_color)
#: 6.10: Phong shading, Blinn-Phong lighting per fragment.
phong_per_fragment = ShaderPair(_phong_vs, _phong_fs)
#: 6.11: two-tone shading with silhouette edges, on the per-fragment N, L, E of 6.10.
toon = ShaderPair(_phong_vs, _toon_fs)
#: 5.10.1: transformed vPosition in the uniform colour fColor (draw once with
#: ``mult(modelView, shadow_matrix(light))`` and black for the shadow).
shadow = ShaderPair(_transform_vs, _uniform_color)
#: 7.5: the textured cube, vertex colour times the texture (sampler ``texMap``).
texture_color = ShaderPair(_texture_vs, _texture_color_fs)
#: 7.5: the texture alone (sampler ``texture``).
texture_replace = ShaderPair(_texture_vs, _texture_replace_fs)
#: 7.8: the reflection map: R = reflect(eyePos, N) per vertex, textureCube(texMap, R) per fragment.
reflection_map = ShaderPair(_reflection_vs, _reflection_fs)


def shadow_matrix(light: Any) -> mv.Mat:
    """5.10.1's shadow projection onto y = 0 from a point light: T(l) M T(-l).

    M is the identity with M[3][1] = -1/y_l and M[3][3] = 0 (the printed code writes m[11] and
    m[5]). A light at height y_l = 0 has no such projection: ValueError.
    """
    lx, ly, lz = mv.vec3(light).tolist()
    if ly == 0.0:
        raise ValueError("shadow_matrix(): the light must not lie in the plane y = 0")
    m = mv.mat4()
    m[3][1] = -1.0 / ly
    m[3][3] = 0.0
    return mv.mult(mv.translate(lx, ly, lz), mv.mult(m, mv.translate(-lx, -ly, -lz)))
