"""The book's standard shader pairs in the compiled form (tinygl.shaders.compiled), beside tinygl.shaders.book.

Same names, declarations and arithmetic (operation for operation, so the same bits) as the batch pairs
of tinygl.shaders.book: ``create_program(gl, *book_compiled.gouraud_blinn_phong)`` draws what
``book.gouraud_blinn_phong`` draws, through the fused per-program loop.
"""
from __future__ import annotations

from numba import njit

from tinygl.shaders.book import (_LIGHT_UNIFORMS, _MATRIX_UNIFORMS, TOON_DARK, TOON_EDGE, TOON_LIGHT, TOON_SILHOUETTE,
                                 TOON_THRESHOLD, ShaderPair)
from tinygl.shaders.compiled import compiled_fragment_shader, compiled_vertex_shader
from tinygl.shaders.scalar import add, dot, max, mul, neg, normalize, pow, reflect, sub, texture2D, textureCube, vmul

__all__ = ["color_passthrough", "uniform_color", "gasket3_position_colour", "transform_color",
           "gouraud_blinn_phong", "phong_per_fragment", "toon", "shadow", "texture_color", "texture_replace",
           "reflection_map"]

_TOON_LIGHT, _TOON_DARK, _TOON_EDGE = (tuple(float(c) for c in col) for col in (TOON_LIGHT, TOON_DARK, TOON_EDGE))


@compiled_fragment_shader(varyings={"fColor": "vec4"})
def _interpolated_color(v, u, b):
    """gl_FragColor = fColor (2.10.1, 2.10.3)."""
    return v.fColor


@compiled_fragment_shader(uniforms={"fColor": "vec4"})
def _uniform_color(v, u, b):
    """gl_FragColor = fColor, a uniform (2.8.3, 5.10.1)."""
    return u.fColor


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, varyings={"fColor": "vec4"})
def _color_passthrough_vs(a, u):
    """fColor = vColor; gl_Position = vPosition (2.10.3, 4.6.6)."""
    return a.vPosition, (a.vColor,)


@compiled_vertex_shader(attributes={"vPosition": "vec4"})
def _position_vs(a, u):
    """gl_Position = vPosition (2.8.3)."""
    return a.vPosition, ()


@compiled_vertex_shader(attributes={"vPosition": "vec4"}, varyings={"fColor": "vec4"})
def _gasket3_vs(a, u):
    """fColor = vec4((1.0 + vPosition.xyz) / 2.0, 1.0) (2.10.1)."""
    p = a.vPosition
    return p, (((1.0 + p[0]) / 2.0, (1.0 + p[1]) / 2.0, (1.0 + p[2]) / 2.0, 1.0),)


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, uniforms=_MATRIX_UNIFORMS,
                        varyings={"fColor": "vec4"})
def _transform_color_vs(a, u):
    """gl_Position = projectionMatrix * modelViewMatrix * vPosition; fColor = vColor (5.4.6)."""
    return mul(u.projectionMatrix, mul(u.modelViewMatrix, a.vPosition)), (a.vColor,)


@compiled_vertex_shader(attributes={"vPosition": "vec4"}, uniforms=_MATRIX_UNIFORMS)
def _transform_vs(a, u):
    """gl_Position = projectionMatrix * modelViewMatrix * vPosition (5.10.1)."""
    return mul(u.projectionMatrix, mul(u.modelViewMatrix, a.vPosition)), ()


@njit(cache=True)
def _eye_vectors(eye, normal, u):
    """N, L, E in eye coordinates, unnormalized, as book._eye_vectors."""
    pos = (eye[0], eye[1], eye[2])
    light = u.lightPosition
    lvec = (light[0], light[1], light[2]) if light[3] == 0.0 else sub((light[0], light[1], light[2]), pos)
    return mul(u.normalMatrix, (normal[0], normal[1], normal[2])), lvec, neg(pos)


@njit(cache=True, inline="always")   # in the fragment loop: an opaque call per fragment kept that loop's reference counts
def _blinn_phong(n, l, e, u):
    """ambient + max(L.N, 0) diffuse + (L.N < 0 ? 0 : max(N.H, 0)^shininess specular), alpha 1 (book._blinn_phong)."""
    nn, ll, ee = normalize(n), normalize(l), normalize(e)
    h = normalize(add(ll, ee))
    ln = dot(ll, nn)
    d = max(ln, 0.0)
    p = pow(max(dot(nn, h), 0.0), u.shininess)
    amb, dif, spe = u.ambientProduct, u.diffuseProduct, u.specularProduct
    if ln < 0.0:
        return ((amb[0] + dif[0] * d) + 0.0, (amb[1] + dif[1] * d) + 0.0, (amb[2] + dif[2] * d) + 0.0, 1.0)
    return ((amb[0] + dif[0] * d) + spe[0] * p, (amb[1] + dif[1] * d) + spe[1] * p,
            (amb[2] + dif[2] * d) + spe[2] * p, 1.0)


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vNormal": "vec4"},
                        uniforms={**_LIGHT_UNIFORMS, **_MATRIX_UNIFORMS, "lightPosition": "vec4", "normalMatrix": "mat3"},
                        varyings={"fColor": "vec4"})
def _gouraud_vs(a, u):
    """Per-vertex Blinn-Phong (6.8.3): fColor = ambient + diffuse + specular, interpolated."""
    eye = mul(u.modelViewMatrix, a.vPosition)
    n, l, e = _eye_vectors(eye, a.vNormal, u)
    return mul(u.projectionMatrix, eye), (_blinn_phong(n, l, e, u),)


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vNormal": "vec4"},
                        uniforms={**_MATRIX_UNIFORMS, "lightPosition": "vec4", "normalMatrix": "mat3"},
                        varyings={"N": "vec3", "L": "vec3", "E": "vec3"})
def _phong_vs(a, u):
    """Per-fragment lighting's vertex half (6.10): eye-space N, L, E, unnormalized."""
    eye = mul(u.modelViewMatrix, a.vPosition)
    n, l, e = _eye_vectors(eye, a.vNormal, u)
    return mul(u.projectionMatrix, eye), (n, l, e)


@compiled_fragment_shader(varyings={"N": "vec3", "L": "vec3", "E": "vec3"}, uniforms=_LIGHT_UNIFORMS)
def _phong_fs(v, u, b):
    """Per-fragment Blinn-Phong (6.10) on the interpolated N, L, E."""
    return _blinn_phong(v.N, v.L, v.E, u)


@compiled_fragment_shader(varyings={"N": "vec3", "L": "vec3", "E": "vec3"})
def _toon_fs(v, u, b):
    """Two-tone shading with black silhouettes (6.11): yellow where L.N > 0.5, else red; black where |E.N| < 0.01."""
    n, l, e = normalize(v.N), normalize(v.L), normalize(v.E)
    if abs(dot(e, n)) < TOON_SILHOUETTE:
        return _TOON_EDGE
    return _TOON_LIGHT if dot(l, n) > TOON_THRESHOLD else _TOON_DARK


@compiled_vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4", "vTexCoord": "vec2"},
                        uniforms=_MATRIX_UNIFORMS, varyings={"fColor": "vec4", "fTexCoord": "vec2"})
def _texture_vs(a, u):
    """fColor = vColor; fTexCoord = vTexCoord; gl_Position = projectionMatrix * modelViewMatrix * vPosition (7.5)."""
    return mul(u.projectionMatrix, mul(u.modelViewMatrix, a.vPosition)), (a.vColor, a.vTexCoord)


@compiled_fragment_shader(varyings={"fColor": "vec4", "fTexCoord": "vec2"}, uniforms={"texMap": "sampler2D"})
def _texture_color_fs(v, u, b):
    """gl_FragColor = fColor * texture2D(texMap, fTexCoord) (7.5.3)."""
    return vmul(v.fColor, texture2D(u.texMap, v.fTexCoord))


@compiled_fragment_shader(varyings={"fColor": "vec4", "fTexCoord": "vec2"}, uniforms={"texture": "sampler2D"})
def _texture_replace_fs(v, u, b):
    """gl_FragColor = texture2D(texture, fTexCoord) (7.5.3)."""
    return texture2D(u.texture, v.fTexCoord)


@compiled_vertex_shader(attributes={"vPosition": "vec4", "Normal": "vec4"}, uniforms=_MATRIX_UNIFORMS,
                        varyings={"R": "vec3"})
def _reflection_vs(a, u):
    """R = reflect(eyePos.xyz, N.xyz) with eyePos and N by modelViewMatrix (7.8)."""
    eye = mul(u.modelViewMatrix, a.vPosition)
    n = mul(u.modelViewMatrix, a.Normal)
    return mul(u.projectionMatrix, eye), (reflect((eye[0], eye[1], eye[2]), (n[0], n[1], n[2])),)


@compiled_fragment_shader(varyings={"R": "vec3"}, uniforms={"texMap": "samplerCube"})
def _reflection_fs(v, u, b):
    """gl_FragColor = textureCube(texMap, R) (7.8)."""
    return textureCube(u.texMap, v.R)


color_passthrough = ShaderPair(_color_passthrough_vs, _interpolated_color)
uniform_color = ShaderPair(_position_vs, _uniform_color)
gasket3_position_colour = ShaderPair(_gasket3_vs, _interpolated_color)
transform_color = ShaderPair(_transform_color_vs, _interpolated_color)
gouraud_blinn_phong = ShaderPair(_gouraud_vs, _interpolated_color)
phong_per_fragment = ShaderPair(_phong_vs, _phong_fs)
toon = ShaderPair(_phong_vs, _toon_fs)
shadow = ShaderPair(_transform_vs, _uniform_color)
texture_color = ShaderPair(_texture_vs, _texture_color_fs)
texture_replace = ShaderPair(_texture_vs, _texture_replace_fs)
reflection_map = ShaderPair(_reflection_vs, _reflection_fs)
