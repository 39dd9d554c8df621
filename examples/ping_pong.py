"""ping_pong (book 7.13): the Sierpinski gasket's colour diffusing, by ping-ponging between two textures.

The gasket of examples/gasket2 (five subdivisions, red on black) is rendered once into texture1 through a
framebuffer object. Each frame then renders a square textured with the current image into the other texture
with the book's diffusion shader, ``(left + right + top + bottom) / s`` with d = 1 / 256 and s = 4 (an
average: the colour spreads without fading), shows the new image on the panel, and swaps the two
(the book's ``flag``). Red bleeds out of the triangles like a drop of dye in water.
"""
import numpy as np

import gasket2
import render_to_texture as rtt
from tinygl import app, create_program, fragment_shader
from tinygl.mv import flatten, vec2
from tinygl.shaders.glsl import texture2D

FRAMES = 60
TEX_SIZE = 256
SQUARE = [vec2(-1, -1), vec2(-1, 1), vec2(1, 1), vec2(1, 1), vec2(1, -1), vec2(-1, -1)]
SQUARE_TEX = [vec2(0, 0), vec2(0, 1), vec2(1, 1), vec2(1, 1), vec2(1, 0), vec2(0, 0)]


@fragment_shader(varyings={"fTexCoord": "vec2"}, uniforms={"texture": "sampler2D", "d": "float", "s": "float"})
def diffuse(v, u, b):
    tc, d, tex = v["fTexCoord"], u["d"], u["texture"]
    left, right = texture2D(tex, tc - [d, 0.0]), texture2D(tex, tc + [d, 0.0])
    bottom, top = texture2D(tex, tc - [0.0, d]), texture2D(tex, tc + [0.0, d])
    return (left + right + top + bottom) / u["s"]


def empty_texture(gl):
    """A TEX_SIZE square RGBA texture, NEAREST, CLAMP_TO_EDGE (the diffusion reads each texel's neighbours)."""
    texture = gl.createTexture()
    gl.bindTexture(gl.TEXTURE_2D, texture)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, TEX_SIZE, TEX_SIZE, 0, gl.RGBA, gl.UNSIGNED_BYTE, None)
    for pname, value in ((gl.TEXTURE_MIN_FILTER, gl.NEAREST), (gl.TEXTURE_MAG_FILTER, gl.NEAREST),
                         (gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE), (gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE)):
        gl.texParameteri(gl.TEXTURE_2D, pname, value)
    return texture


def init(gl):
    textures = [empty_texture(gl), empty_texture(gl)]
    framebuffer = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer)
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, textures[0], 0)
    points = []
    gasket2.divide_triangle(points, vec2(-1, -1), vec2(0, 1), vec2(1, -1), gasket2.NUM_TIMES_TO_SUBDIVIDE)
    gasket = create_program(gl, rtt.vshader1, rtt.fshader1)
    gl.useProgram(gasket)
    position = rtt.attribute(gl, gasket, "vPosition", points)
    gl.viewport(0, 0, TEX_SIZE, TEX_SIZE)
    gl.clearColor(0.0, 0.0, 0.0, 1.0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.drawArrays(gl.TRIANGLES, 0, len(points))
    gl.disableVertexAttribArray(position)
    square = create_program(gl, rtt.vshader2, diffuse)
    show = create_program(gl, rtt.vshader2, rtt.fshader2)
    gl.useProgram(square)
    rtt.attribute(gl, square, "vPosition", SQUARE)
    rtt.attribute(gl, square, "vTexCoord", SQUARE_TEX)
    gl.uniform1f(gl.getUniformLocation(square, "d"), 1.0 / TEX_SIZE)
    gl.uniform1f(gl.getUniformLocation(square, "s"), 4.0)
    return {"textures": textures, "framebuffer": framebuffer, "programs": (square, show), "flag": True}


def render(gl, scene, frame):
    """One diffusion step into the other texture, then the result on the panel; frame 0 shows the gasket."""
    square, show = scene["programs"]
    current, other = scene["textures"] if scene["flag"] else scene["textures"][::-1]
    if frame:
        gl.bindFramebuffer(gl.FRAMEBUFFER, scene["framebuffer"])
        gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, other, 0)
        gl.viewport(0, 0, TEX_SIZE, TEX_SIZE)
        gl.useProgram(square)
        gl.bindTexture(gl.TEXTURE_2D, current)
        gl.clear(gl.COLOR_BUFFER_BIT)
        gl.drawArrays(gl.TRIANGLES, 0, 6)
        scene["flag"] = not scene["flag"]
        current = other
    gl.bindFramebuffer(gl.FRAMEBUFFER, None)
    gl.viewport(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight)
    gl.useProgram(show)
    gl.bindTexture(gl.TEXTURE_2D, current)
    gl.uniform1i(gl.getUniformLocation(show, "texture"), 0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.drawArrays(gl.TRIANGLES, 0, 6)


if __name__ == "__main__":
    app.run(__import__(__name__))
