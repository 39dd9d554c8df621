"""texture_cube2 (book 7.5.3): the cube's vertex colours times a checkerboard texture built in code.

``myTexels`` is the book's 64x64 RGBA array of an 8x8 black-and-white checkerboard, uploaded with the
ArrayBufferView form of texImage2D; the fragment shader is the book's ``fColor * texture2D(texMap,
fTexCoord)``: the checkerboard masks the colour cube (glass alternating clear and opaque).
"""
import numpy as np

import texture_cube1 as base
from tinygl import app, fragment_shader
from tinygl.shaders.glsl import texture2D

FRAMES = 90
TEX_SIZE, NUM_ROWS, NUM_COLS = 64, 8, 8


def checkerboard(tex_size=TEX_SIZE, rows=NUM_ROWS, cols=NUM_COLS):
    """The book's myTexels: texel (i, j) is white where its patch row and column differ in parity."""
    i, j = np.meshgrid(np.arange(tex_size), np.arange(tex_size), indexing="ij")
    c = np.where((i // (tex_size // rows)) % 2 != (j // (tex_size // cols)) % 2, 255, 0).astype(np.uint8)
    texels = np.empty((tex_size, tex_size, 4), np.uint8)
    texels[..., 0] = texels[..., 1] = texels[..., 2] = c
    texels[..., 3] = 255
    return texels.reshape(-1)  # a Uint8Array of 4 * texSize * texSize


@fragment_shader(varyings={"fColor": "vec4", "fTexCoord": "vec2"}, uniforms={"texMap": "sampler2D"})
def fshader(v, u, b):
    return v["fColor"] * texture2D(u["texMap"], v["fTexCoord"])  # gl_FragColor = fColor * texture2D(...);


def configure_texture(gl, program, texels, name, unit=0, size=TEX_SIZE):
    """texture_cube1's configureTexture with a size x size RGBA array (a Uint8Array) as the image."""
    return base.configure_texture(gl, program, lambda gl: gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, size, size, 0,
                                                                      gl.RGBA, gl.UNSIGNED_BYTE, texels), name, unit)


def init(gl):
    program, scene = base.setup(gl, fshader)
    configure_texture(gl, program, checkerboard(), "texMap")
    return scene


on_event = base.on_event
render = base.render

if __name__ == "__main__":
    app.run(__import__(__name__))
