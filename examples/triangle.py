"""triangle (book 3.7): taps build a triangle strip; the first three make the first triangle, every
further tap adds one more. Each vertex takes the next of the seven colours, so the rasterizer
blends them across each triangle.
"""
from square import COLORS, Buffers

from tinygl import app

MAX_VERTICES = 200


def start(window):
    gl = window.gl
    buffers = Buffers(gl, MAX_VERTICES)
    window.addEventListener("click", lambda e: buffers.put([(e.clipX, e.clipY)], COLORS[buffers.index % 7]))

    def render(_timestamp):
        gl.clear(gl.COLOR_BUFFER_BIT)
        gl.drawArrays(gl.TRIANGLE_STRIP, 0, buffers.index)
        window.requestAnimFrame(render)
    render(0.0)
    return buffers


if __name__ == "__main__":
    app.run(__import__(__name__))
