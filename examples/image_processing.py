"""image_processing (book 7.11): the fragment shader as an image processor on a full-screen square.

A 256x256 LUMINANCE image (generated: a soft disc, rings and a bright square on a gradient, standing in for
the book's photograph) is shown on the square (-1, -1)-(1, 1) by a TRIANGLE_FAN; frame 0 shows it as is,
frame 1 through the book's pseudo-colour shader (green's lower half stretched, its upper half inverted, blue
inverted), frame 2 through its edge detector 10 (|right - left| + |top - bottom|) with d = 1/256. A tap
(or a button) steps to the next.
"""
import numpy as np

from tinygl import app, create_program, fragment_shader, vertex_shader
from tinygl.shaders.glsl import texture2D

FRAMES = 3
TEX_SIZE = 256
SQUARE = np.array([[-1, -1], [-1, 1], [1, 1], [1, -1]], np.float32)
TEX_COORDS = np.array([[0, 0], [0, 1], [1, 1], [1, 0]], np.float32)


def image(size=TEX_SIZE):
    """The grey test image, one byte per texel, row 0 at the bottom (t = 0)."""
    y, x = (np.mgrid[0:size, 0:size] + 0.5) / size
    grey = 0.25 + 0.5 * x
    r = np.hypot(x - 0.35, y - 0.6)
    grey = np.where(r < 0.22, 0.95 - 2.0 * r, grey)
    grey = np.where((np.abs(r - 0.3) < 0.015) | (np.abs(r - 0.36) < 0.01), 0.05, grey)
    grey = np.where((np.abs(x - 0.75) < 0.1) & (np.abs(y - 0.25) < 0.1), 1.0, grey)
    return np.round(np.clip(grey, 0.0, 1.0) * 255).astype(np.uint8)


@vertex_shader(attributes={"vPosition": "vec2", "vTexCoord": "vec2"}, varyings={"fTexCoord": "vec2"})
def vshader(a, u):
    p = a["vPosition"]
    return np.column_stack([p, np.zeros(len(p)), np.ones(len(p))]), {"fTexCoord": a["vTexCoord"]}


@fragment_shader(varyings={"fTexCoord": "vec2"}, uniforms={"texture": "sampler2D"})
def show(v, u, b):
    return texture2D(u["texture"], v["fTexCoord"])


@fragment_shader(varyings={"fTexCoord": "vec2"}, uniforms={"texture": "sampler2D"})
def pseudo_colour(v, u, b):
    color = texture2D(u["texture"], v["fTexCoord"]).copy()
    g = color[:, 1]
    color[:, 1] = np.where(g < 0.5, g * 2.0, 1.0 - g)
    color[:, 2] = 1.0 - color[:, 2]
    return color


@fragment_shader(varyings={"fTexCoord": "vec2"}, uniforms={"texture": "sampler2D"})
def edges(v, u, b):
    d = 1.0 / 256.0
    tc = v["fTexCoord"]
    left, right = texture2D(u["texture"], tc - [d, 0.0]), texture2D(u["texture"], tc + [d, 0.0])
    bottom, top = texture2D(u["texture"], tc - [0.0, d]), texture2D(u["texture"], tc + [0.0, d])
    color = 10.0 * (np.abs(right - left) + np.abs(top - bottom))
    color[:, 3] = 1.0
    return color


def init(gl):
    gl.clearColor(1.0, 1.0, 1.0, 1.0)
    programs = [create_program(gl, vshader, fs) for fs in (show, pseudo_colour, edges)]
    for name, data in (("vPosition", SQUARE), ("vTexCoord", TEX_COORDS)):
        gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
        gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW)
        loc = gl.getAttribLocation(programs[0], name)  # the same in all three: declared in the same order
        gl.vertexAttribPointer(loc, 2, gl.FLOAT, False, 0, 0)
        gl.enableVertexAttribArray(loc)
    gl.bindTexture(gl.TEXTURE_2D, gl.createTexture())
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.LUMINANCE, TEX_SIZE, TEX_SIZE, 0, gl.LUMINANCE, gl.UNSIGNED_BYTE, image())
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST)
    return {"programs": programs, "step": 0}


def on_event(scene, event):
    if event.kind in ("touch_down", "button_down"):
        scene["step"] += 1


def render(gl, scene, frame):
    program = scene["programs"][(frame + scene["step"]) % 3]
    gl.useProgram(program)
    gl.uniform1i(gl.getUniformLocation(program, "texture"), 0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.drawArrays(gl.TRIANGLE_FAN, 0, 4)


if __name__ == "__main__":
    app.run(__import__(__name__))
