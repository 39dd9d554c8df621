"""texture_filters (book 7.5.4, Figure 7.18): one checkerboard quad in steep perspective, four ways.

The quad recedes until it looks almost like a triangle; its texture coordinates repeat the book's 8x8
checkerboard twice across it and 24 times along it. The panel's four quarters draw it with (lower left) NEAREST point
sampling, (lower right) LINEAR filtering, (upper left) NEAREST_MIPMAP_NEAREST and (upper right)
LINEAR_MIPMAP_LINEAR: moire and jagged lines far away, smoothed lines, visible switches between mipmap
levels, and a grey blend into the distance.
"""
import numpy as np

import texture_cube2
from tinygl import app, fragment_shader, vertex_shader
from tinygl.mv import flatten, perspective
from tinygl.shaders.glsl import mul, texture2D

FRAMES = 1
MODES = ((0, 0, "NEAREST"), (1, 0, "LINEAR"), (0, 1, "NEAREST_MIPMAP_NEAREST"), (1, 1, "LINEAR_MIPMAP_LINEAR"))
QUAD = np.array([[-1.5, -1.0, -1.6, 1.0], [1.5, -1.0, -1.6, 1.0], [1.5, -1.0, -40.0, 1.0],
                 [-1.5, -1.0, -40.0, 1.0]], np.float32)[[0, 1, 2, 0, 2, 3]]
TEX_COORDS = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 24.0], [0.0, 24.0]], np.float32)[[0, 1, 2, 0, 2, 3]]
PROJECTION = perspective(60.0, 1.0, 0.5, 50.0)


@vertex_shader(attributes={"vPosition": "vec4", "vTexCoord": "vec2"}, uniforms={"projection": "mat4"},
               varyings={"fTexCoord": "vec2"})
def vshader(a, u):
    return mul(u["projection"], a["vPosition"]), {"fTexCoord": a["vTexCoord"]}


@fragment_shader(varyings={"fTexCoord": "vec2"}, uniforms={"texture": "sampler2D"})
def fshader(v, u, b):
    return texture2D(u["texture"], v["fTexCoord"])


def init(gl):
    program = app.setup_program(gl, vshader, fshader, clear_color=(0.5, 0.5, 0.5, 1.0))
    app.attribute(gl, program, "vPosition", QUAD, 4)
    app.attribute(gl, program, "vTexCoord", TEX_COORDS, 2)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "projection"), False, flatten(PROJECTION))
    texture_cube2.configure_texture(gl, program, texture_cube2.checkerboard(), "texture")
    return {}


def render(gl, scene, frame):
    gl.viewport(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight)
    gl.clear(gl.COLOR_BUFFER_BIT)
    w, h = gl.drawingBufferWidth // 2, gl.drawingBufferHeight // 2
    for col, row, mode in MODES:
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, getattr(gl, mode))
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST if mode.startswith("NEAREST") else gl.LINEAR)
        gl.viewport(col * w, row * h, w, h)
        gl.drawArrays(gl.TRIANGLES, 0, 6)


if __name__ == "__main__":
    app.run(__import__(__name__))
