"""texture_cube1 (book 7.5): the rotating cube with an image on every face, loaded with Pillow.

The book's textureCube1 reads a GIF through an <img> element; here ``examples/images/target.png`` (a 64x64
picture of rings with a green band at its top and a purple triangle at its lower left) is opened with Pillow
and handed to the image overload of texImage2D, with UNPACK_FLIP_Y_WEBGL so the picture's top is t = 1, then
mipmapped (NEAREST_MIPMAP_LINEAR, NEAREST), as the book's configureTexture does. The cube turns as in
examples/cube.py (theta in the vertex shader; a tap changes the axis).
"""
from pathlib import Path

import numpy as np
from PIL import Image

import cube
from tinygl import app, fragment_shader, vertex_shader
from tinygl.models import color_cube, cube_tex_coords
from tinygl.shaders.glsl import texture2D

FRAMES = 90
IMAGE = Path(__file__).parent / "images" / "target.png"


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4", "vTexCoord": "vec2"}, uniforms={"theta": "vec3"},
               varyings={"fColor": "vec4", "fTexCoord": "vec2"})
def vshader(a, u):
    """examples/cube.py's rotation; fTexCoord = vTexCoord;"""
    position, out = cube.vshader.fn(a, u)
    return position, {**out, "fTexCoord": a["vTexCoord"]}


@fragment_shader(varyings={"fTexCoord": "vec2"}, uniforms={"texture": "sampler2D"})
def fshader(v, u, b):
    return texture2D(u["texture"], v["fTexCoord"])  # gl_FragColor = texture2D(texture, fTexCoord);


def setup(gl, fragment):
    """The textured cube's program and buffers (positions, colours, texture coordinates) and its scene dict."""
    program = app.setup_program(gl, vshader, fragment, depth_test=True)
    points, colors = color_cube()
    app.attribute(gl, program, "vColor", colors, 4)
    app.attribute(gl, program, "vPosition", points, 4)
    app.attribute(gl, program, "vTexCoord", cube_tex_coords(), 2)
    return program, {"theta": np.array(cube.INITIAL_THETA), "axis": 0, "count": len(points),
                     "thetaLoc": gl.getUniformLocation(program, "theta")}


def configure_texture(gl, program, specify, name="texture", unit=0):
    """The book's configureTexture: a new texture on a unit, its image given by ``specify(gl)`` (a texImage2D
    call) with UNPACK_FLIP_Y_WEBGL, mipmapped, NEAREST_MIPMAP_LINEAR / NEAREST, its sampler set to the unit."""
    texture = gl.createTexture()
    gl.activeTexture(gl.TEXTURE0 + unit)
    gl.bindTexture(gl.TEXTURE_2D, texture)
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, True)
    specify(gl)
    gl.generateMipmap(gl.TEXTURE_2D)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST_MIPMAP_LINEAR)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST)
    gl.uniform1i(gl.getUniformLocation(program, name), unit)
    return texture


def init(gl):
    program, scene = setup(gl, fshader)
    image = Image.open(IMAGE)
    configure_texture(gl, program, lambda gl: gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB, gl.RGB, gl.UNSIGNED_BYTE, image))
    return scene


on_event = cube.on_event
render = cube.render

if __name__ == "__main__":
    app.run(__import__(__name__))
