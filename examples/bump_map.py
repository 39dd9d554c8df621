"""bump_map (book 7.9.2): a flat square that looks embossed, lit by a light circling above it.

The displacement is the book's: 1 on a square in the middle of a 64x64 field, 0 elsewhere; the normal map
holds (d[i][j] - d[i+1][j], d[i][j] - d[i][j+1], 1), normalised and scaled to colours, as an RGB texture. The
vertex shader brings the light vector into texture space with the normal, tangent and binormal; the fragment
shader takes the perturbed normal from the texture and shades diffuse only. The light turns in the plane
y = 10 around the square (the book's Figure 7.29 shows its start and 45 degrees on).
"""
import math

import numpy as np

from tinygl import app, fragment_shader, vertex_shader
from tinygl.mv import flatten, lookAt, mult, normalMatrix, perspective, vec3, vec4
from tinygl.shaders.glsl import cross, dot, mul, normalize, texture2D

FRAMES = 72
TEX_SIZE = 64
VERTICES = np.array([[0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 1.0], [1.0, 0.0, 1.0, 1.0], [0.0, 0.0, 1.0, 1.0]],
                    np.float32)
TEX_COORD = np.array([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]], np.float32)
ORDER = [0, 1, 2, 2, 3, 0]
DIFFUSE_PRODUCT = (1.0 * 0.7, 1.0 * 0.7, 1.0 * 0.7, 1.0)  # lightDiffuse (1, 1, 1) times materialDiffuse 0.7


def normal_map(tex_size=TEX_SIZE):
    """The book's bump data and normals, as the Uint8Array of 3 * texSize * texSize it uploads (RGB)."""
    data = np.zeros((tex_size + 1, tex_size + 1))
    data[tex_size // 4:3 * tex_size // 4, tex_size // 4:3 * tex_size // 4] = 1.0
    n = np.empty((tex_size, tex_size, 3))
    n[..., 0] = data[:tex_size, :tex_size] - data[1:, :tex_size]
    n[..., 1] = data[:tex_size, :tex_size] - data[:tex_size, 1:]
    n[..., 2] = 1.0
    n = 0.5 * n / np.sqrt((n * n).sum(axis=2, keepdims=True)) + 0.5
    return np.trunc(255 * n).astype(np.uint8).reshape(-1)  # a Uint8Array store truncates


@vertex_shader(attributes={"vPosition": "vec4", "vTexCoord": "vec2"},
               uniforms={"Normal": "vec4", "LightPosition": "vec4", "ModelView": "mat4", "Projection": "mat4",
                         "NormalMatrix": "mat3", "objTangent": "vec3"},
               varyings={"L": "vec3", "fTexCoord": "vec2"})
def vshader(a, u):
    eye_position = mul(u["ModelView"], a["vPosition"])[:, :3]
    eye_light = mul(u["ModelView"], u["LightPosition"][None, :])[0, :3]
    n = normalize(mul(u["NormalMatrix"], u["Normal"][None, :3]))
    t = normalize(mul(u["NormalMatrix"], u["objTangent"][None, :]))
    b = cross(n, t)
    to_light = eye_light - eye_position
    light = np.column_stack([dot(t, to_light)[:, 0], dot(b, to_light)[:, 0], dot(n, to_light)[:, 0]])
    position = mul(u["Projection"], mul(u["ModelView"], a["vPosition"]))
    return position, {"L": normalize(light), "fTexCoord": a["vTexCoord"]}


@fragment_shader(varyings={"L": "vec3", "fTexCoord": "vec2"}, uniforms={"texMap": "sampler2D", "DiffuseProduct": "vec4"})
def fshader(v, u, b):
    nn = normalize(2.0 * texture2D(u["texMap"], v["fTexCoord"])[:, :3] - 1.0)
    kd = np.maximum(dot(nn, normalize(v["L"])), 0.0)
    rgb = kd * u["DiffuseProduct"][:3]
    return np.column_stack([rgb, np.ones(len(rgb))])  # gl_FragColor = vec4(Kd * DiffuseProduct.xyz, 1.0);


def init(gl):
    program = app.setup_program(gl, vshader, fshader, clear_color=(0.0, 0.0, 0.0, 1.0))
    app.attribute(gl, program, "vPosition", VERTICES[ORDER], 4)
    app.attribute(gl, program, "vTexCoord", TEX_COORD[ORDER], 2)
    gl.bindTexture(gl.TEXTURE_2D, gl.createTexture())
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, TEX_SIZE, TEX_SIZE, 0, gl.RGB, gl.UNSIGNED_BYTE, normal_map())
    gl.generateMipmap(gl.TEXTURE_2D)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST_MIPMAP_LINEAR)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST)
    model_view = lookAt(vec3(0.5, 1.25, 1.45), vec3(0.5, 0.0, 0.45), vec3(0.0, 1.0, 0.0))
    loc = lambda name: gl.getUniformLocation(program, name)  # noqa: E731
    gl.uniform1i(loc("texMap"), 0)
    gl.uniformMatrix4fv(loc("ModelView"), False, flatten(model_view))
    gl.uniformMatrix4fv(loc("Projection"), False, flatten(perspective(45.0, 1.0, 0.1, 10.0)))
    gl.uniformMatrix3fv(loc("NormalMatrix"), False, flatten(normalMatrix(model_view, True)))
    gl.uniform4fv(loc("Normal"), vec4(0.0, 1.0, 0.0, 0.0))
    gl.uniform3fv(loc("objTangent"), vec3(1.0, 0.0, 0.0))
    gl.uniform4fv(loc("DiffuseProduct"), vec4(*DIFFUSE_PRODUCT))
    return {"light": loc("LightPosition")}


def render(gl, scene, frame):
    """The light at (0.5 + 5.5 cos a, 10, 0.5 + 5.5 sin a), a turning 5 degrees a frame."""
    angle = math.radians(5.0 * frame)
    gl.uniform4fv(scene["light"], vec4(0.5 + 5.5 * math.cos(angle), 10.0, 0.5 + 5.5 * math.sin(angle), 1.0))
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.drawArrays(gl.TRIANGLES, 0, 6)


if __name__ == "__main__":
    app.run(__import__(__name__))
