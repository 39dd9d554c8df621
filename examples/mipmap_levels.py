"""mipmap_levels (book 7.5.4): a mipmap test texture whose levels are given one by one, one colour each.

"We can give a pointer to any image in different calls to gl.texImage2D and thus can have entirely
different images used at different levels": level 0 (64x64) is a white-on-red checkerboard, levels 1-6 are
solid green, blue, yellow, cyan, magenta and grey. On a floor receding from the camera each band shows the
level the LOD selected: NEAREST_MIPMAP_NEAREST on the left half (sharp switches), LINEAR_MIPMAP_LINEAR on the
right (blended between neighbouring levels).
"""
import numpy as np

import texture_filters
from tinygl import app
from tinygl.mv import flatten

FRAMES = 1
LEVEL_COLOURS = [(0, 255, 0), (0, 0, 255), (255, 255, 0), (0, 255, 255), (255, 0, 255), (128, 128, 128)]


def level_image(level, size=64):
    """Level 0: a red and white checkerboard of 8x8 squares; level i > 0: the solid LEVEL_COLOURS[i - 1]."""
    n = size >> level
    img = np.empty((n, n, 4), np.uint8)
    img[..., 3] = 255
    if level == 0:
        i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        white = ((i // 8) + (j // 8)) % 2 == 0
        img[..., 0] = 255
        img[..., 1] = img[..., 2] = np.where(white, 255, 0)
    else:
        img[..., :3] = LEVEL_COLOURS[level - 1]
    return img


def init(gl):
    program = app.setup_program(gl, texture_filters.vshader, texture_filters.fshader, clear_color=(0.0, 0.0, 0.0, 1.0))
    app.attribute(gl, program, "vPosition", texture_filters.QUAD, 4)
    app.attribute(gl, program, "vTexCoord", texture_filters.TEX_COORDS, 2)
    gl.uniformMatrix4fv(gl.getUniformLocation(program, "projection"), False, flatten(texture_filters.PROJECTION))
    gl.bindTexture(gl.TEXTURE_2D, gl.createTexture())
    for level in range(7):
        img = level_image(level)
        gl.texImage2D(gl.TEXTURE_2D, level, gl.RGBA, img.shape[1], img.shape[0], 0, gl.RGBA, gl.UNSIGNED_BYTE, img)
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST)
    gl.uniform1i(gl.getUniformLocation(program, "texture"), 0)
    return {}


def render(gl, scene, frame):
    gl.viewport(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight)
    gl.clear(gl.COLOR_BUFFER_BIT)
    w, h = gl.drawingBufferWidth // 2, gl.drawingBufferHeight
    for col, mode in ((0, gl.NEAREST_MIPMAP_NEAREST), (1, gl.LINEAR_MIPMAP_LINEAR)):
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, mode)
        gl.viewport(col * w, 0, w, h)
        gl.drawArrays(gl.TRIANGLES, 0, 6)


if __name__ == "__main__":
    app.run(__import__(__name__))
