"""texture_cube4 (book 7.5.6): multitexturing, the checkerboard on unit 0 times a sinusoid on unit 1.

``image2`` is the book's ``127 + 127 * sin(0.1 * i * j)`` grey pattern (stored in a Uint8Array, so truncated
to an integer); both textures are mipmapped NEAREST_MIPMAP_LINEAR / NEAREST and reach the fragment shader
as the samplers Tex0 and Tex1 on texture units 0 and 1: ``gl_FragColor = fColor * (texture2D(Tex0,
fTexCoord) * texture2D(Tex1, fTexCoord))``.
"""
import numpy as np

import texture_cube1 as base
import texture_cube2
from tinygl import app, fragment_shader
from tinygl.shaders.glsl import texture2D

FRAMES = 90


def sinusoid(tex_size=texture_cube2.TEX_SIZE):
    """The book's image2: grey 127 + 127 sin(0.1 i j), truncated as a Uint8Array store truncates."""
    i, j = np.meshgrid(np.arange(tex_size), np.arange(tex_size), indexing="ij")
    c = np.trunc(127 + 127 * np.sin(0.1 * i * j)).astype(np.uint8)
    texels = np.empty((tex_size, tex_size, 4), np.uint8)
    texels[..., 0] = texels[..., 1] = texels[..., 2] = c
    texels[..., 3] = 255
    return texels.reshape(-1)


@fragment_shader(varyings={"fColor": "vec4", "fTexCoord": "vec2"}, uniforms={"Tex0": "sampler2D", "Tex1": "sampler2D"})
def fshader(v, u, b):
    return v["fColor"] * (texture2D(u["Tex0"], v["fTexCoord"]) * texture2D(u["Tex1"], v["fTexCoord"]))


def init(gl):
    program, scene = base.setup(gl, fshader)
    texture_cube2.configure_texture(gl, program, texture_cube2.checkerboard(), "Tex0", unit=0)
    texture_cube2.configure_texture(gl, program, sinusoid(), "Tex1", unit=1)
    return scene


on_event = base.on_event
render = base.render

if __name__ == "__main__":
    app.run(__import__(__name__))
