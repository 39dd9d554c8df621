"""square (book 3.7): a coloured square at every tap, the colours cycling through the book's seven.

The mousedown listener (the book notes it may be click or mousedown alike; mousedown does not
depend on how quickly the finger lifts) converts the touch to clip coordinates (event.clipX/clipY: the book's
``-1 + 2 * event.clientX / canvas.width``, with the height in the y term) and puts the square's
two triangles and their colour on the GPU with bufferSubData; render() draws all of them.
"""
import numpy as np

from tinygl import app, fragment_shader, vertex_shader

MAX_SQUARES = 200
HALF = 0.04                          # half the square's side in clip units
COLORS = np.array([
    (0.0, 0.0, 0.0, 1.0),            # black
    (1.0, 0.0, 0.0, 1.0),            # red
    (1.0, 1.0, 0.0, 1.0),            # yellow
    (0.0, 1.0, 0.0, 1.0),            # green
    (0.0, 0.0, 1.0, 1.0),            # blue
    (1.0, 0.0, 1.0, 1.0),            # magenta
    (0.0, 1.0, 1.0, 1.0),            # cyan
], dtype=np.float32)


@vertex_shader(attributes={"vPosition": "vec4", "vColor": "vec4"}, varyings={"fColor": "vec4"})
def vshader(a, u):
    """gl_Position = vPosition; fColor = vColor;"""
    return a["vPosition"], {"fColor": a["vColor"]}


@fragment_shader(varyings={"fColor": "vec4"})
def fshader(v, u, b):
    return v["fColor"]


class Buffers:
    """A position (vec2) and a colour (vec4) buffer of ``capacity`` vertices, filled as taps arrive."""

    def __init__(self, gl, capacity, clear_color=(0.5, 0.5, 0.5, 1.0)):
        self.gl = gl
        program = app.setup_program(gl, vshader, fshader, clear_color=clear_color)
        self.vBuffer = app.dynamic_attribute(gl, program, "vPosition", 2, capacity)
        self.cBuffer = app.dynamic_attribute(gl, program, "vColor", 4, capacity)
        self.capacity = capacity
        self.index = 0

    def put(self, points, color):
        """bufferSubData of the points and one colour for each, at the next free vertex."""
        gl, n = self.gl, len(points)
        if self.index + n > self.capacity:
            return False
        gl.bindBuffer(gl.ARRAY_BUFFER, self.vBuffer)
        gl.bufferSubData(gl.ARRAY_BUFFER, 8 * self.index, np.asarray(points, dtype=np.float32))
        gl.bindBuffer(gl.ARRAY_BUFFER, self.cBuffer)
        gl.bufferSubData(gl.ARRAY_BUFFER, 16 * self.index, np.tile(np.asarray(color, np.float32), (n, 1)))
        self.index += n
        return True


def start(window):
    gl = window.gl
    buffers = Buffers(gl, 6 * MAX_SQUARES)

    def click(event):
        x, y = event.clipX, event.clipY
        a, b, c, d = (x - HALF, y - HALF), (x + HALF, y - HALF), (x + HALF, y + HALF), (x - HALF, y + HALF)
        buffers.put([a, b, c, a, c, d], COLORS[(buffers.index // 6) % 7])
    window.addEventListener("mousedown", click)

    def render(_timestamp):
        gl.clear(gl.COLOR_BUFFER_BIT)
        gl.drawArrays(gl.TRIANGLES, 0, buffers.index)
        window.requestAnimFrame(render)
    render(0.0)
    return buffers


if __name__ == "__main__":
    app.run(__import__(__name__))
