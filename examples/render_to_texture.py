"""render_to_texture (book 7.12): a red triangle rendered into a 64x64 texture, then that texture on a square.

Line by line the book's example: an empty 64x64 RGBA texture (mipmapped, NEAREST_MIPMAP_LINEAR / NEAREST),
a framebuffer object with the texture as COLOR_ATTACHMENT0, one red triangle on grey drawn into it with a
64x64 viewport, then the window framebuffer again and a square (-0.5..0.5) textured with the result on
blue. The low resolution of the texture shows in the triangle's stair-stepped edges.
"""
import numpy as np

from tinygl import app, create_program, fragment_shader, vertex_shader
from tinygl.mv import flatten, vec2
from tinygl.shaders.glsl import texture2D

FRAMES = 1
TEX_COORD = [vec2(0, 0), vec2(0, 1), vec2(1, 1), vec2(1, 1), vec2(1, 0), vec2(0, 0)]
VERTICES = [vec2(-0.5, -0.5), vec2(-0.5, 0.5), vec2(0.5, 0.5), vec2(0.5, 0.5), vec2(0.5, -0.5), vec2(-0.5, -0.5)]
POINTS = [vec2(-0.5, -0.5), vec2(0, 0.5), vec2(0.5, -0.5)]


def _xy01(p):
    return np.column_stack([p[:, :2], np.zeros(len(p)), np.ones(len(p))])


@vertex_shader(attributes={"vPosition": "vec4"})
def vshader1(a, u):
    return a["vPosition"]


@fragment_shader
def fshader1(v, u, b):
    return np.array([1.0, 0.0, 0.0, 1.0])


@vertex_shader(attributes={"vPosition": "vec4", "vTexCoord": "vec2"}, varyings={"fTexCoord": "vec2"})
def vshader2(a, u):
    return a["vPosition"], {"fTexCoord": a["vTexCoord"]}


@fragment_shader(varyings={"fTexCoord": "vec2"}, uniforms={"texture": "sampler2D"})
def fshader2(v, u, b):
    return texture2D(u["texture"], v["fTexCoord"])


def attribute(gl, program, name, data):
    """bufferData + vertexAttribPointer(2, FLOAT) + enable, as the book writes it per buffer."""
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer())
    gl.bufferData(gl.ARRAY_BUFFER, flatten(data), gl.STATIC_DRAW)
    loc = gl.getAttribLocation(program, name)
    gl.vertexAttribPointer(loc, 2, gl.FLOAT, False, 0, 0)
    gl.enableVertexAttribArray(loc)
    return loc


def init(gl):
    texture1 = gl.createTexture()
    gl.activeTexture(gl.TEXTURE0)
    gl.bindTexture(gl.TEXTURE_2D, texture1)
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, True)
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, 64, 64, 0, gl.RGBA, gl.UNSIGNED_BYTE, None)
    gl.generateMipmap(gl.TEXTURE_2D)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST_MIPMAP_LINEAR)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST)
    gl.bindTexture(gl.TEXTURE_2D, None)
    framebuffer = gl.createFramebuffer()
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer)
    renderbuffer = gl.createRenderbuffer()
    gl.bindRenderbuffer(gl.RENDERBUFFER, renderbuffer)
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture1, 0)
    if gl.checkFramebufferStatus(gl.FRAMEBUFFER) != gl.FRAMEBUFFER_COMPLETE:
        raise RuntimeError("Frame Buffer Not Complete")
    program1 = create_program(gl, vshader1, fshader1)
    program2 = create_program(gl, vshader2, fshader2)
    gl.useProgram(program1)
    v_position = attribute(gl, program1, "vPosition", POINTS)
    gl.viewport(0, 0, 64, 64)
    gl.clearColor(0.5, 0.5, 0.5, 1.0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.drawArrays(gl.TRIANGLES, 0, 3)
    gl.bindFramebuffer(gl.FRAMEBUFFER, None)
    gl.bindRenderbuffer(gl.RENDERBUFFER, None)
    gl.disableVertexAttribArray(v_position)
    gl.useProgram(program2)
    gl.activeTexture(gl.TEXTURE0)
    gl.bindTexture(gl.TEXTURE_2D, texture1)
    attribute(gl, program2, "vPosition", VERTICES)
    attribute(gl, program2, "vTexCoord", TEX_COORD)
    gl.uniform1i(gl.getUniformLocation(program2, "texture"), 0)
    gl.viewport(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight)
    return {}


def render(gl, scene, frame):
    gl.clearColor(0.0, 0.0, 1.0, 1.0)
    gl.clear(gl.COLOR_BUFFER_BIT)
    gl.drawArrays(gl.TRIANGLES, 0, 6)


if __name__ == "__main__":
    app.run(__import__(__name__))
