"""texture_cube3 (book 7.5.3): the checkerboard alone decides each fragment's colour, filtered smoothly.

``gl_FragColor = texture2D(texture, fTexCoord)`` with the book's checkerboard, now with LINEAR
magnification and trilinear (LINEAR_MIPMAP_LINEAR) minification: the checks' edges are blended where a
texel covers several pixels, and far, slanted faces fade to grey instead of shimmering.
"""
import texture_cube1 as base
import texture_cube2
from tinygl import app

FRAMES = 90
fshader = base.fshader


def init(gl):
    program, scene = base.setup(gl, fshader)
    texture_cube2.configure_texture(gl, program, texture_cube2.checkerboard(), "texture")
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR)
    return scene


on_event = base.on_event
render = base.render

if __name__ == "__main__":
    app.run(__import__(__name__))
