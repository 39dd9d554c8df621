"""rotatingSquare1 (book 3.1): the square on the unit circle turned by the uniform theta in the vertex
shader, redrawn by requestAnimFrame (3.1.5); theta grows by 0.1 per frame.

Run it with a window of the simulated panel: ``python examples/rotatingSquare1.py --display
"sim:pico-st7789?window=1"``.
"""
import numpy as np

from tinygl import app, fragment_shader, vertex_shader
from tinygl.mv import flatten, vec2

THETA_STEP = 0.1


@vertex_shader(attributes={"vPosition": "vec4"}, uniforms={"theta": "float"})
def vshader(a, u):
    """gl_Position.x = -sin(theta) x + cos(theta) y; gl_Position.y = sin(theta) y + cos(theta) x."""
    p, t = a["vPosition"], u["theta"]
    s, c = np.sin(t), np.cos(t)
    out = np.zeros_like(p)
    out[:, 0] = -s * p[:, 0] + c * p[:, 1]
    out[:, 1] = s * p[:, 1] + c * p[:, 0]
    out[:, 3] = 1.0
    return out


@fragment_shader
def fshader(v, u, b):
    return np.array([1.0, 0.0, 0.0, 1.0])


class Square:
    """The book's globals: gl, theta, thetaLoc; ``draw()`` is the body of its render()."""

    def __init__(self, window):
        self.window, self.gl = window, window.gl
        program = app.setup_program(self.gl, vshader, fshader)
        app.attribute(self.gl, program, "vPosition", flatten([vec2(0, 1), vec2(1, 0), vec2(-1, 0), vec2(0, -1)]), 2)
        self.thetaLoc = self.gl.getUniformLocation(program, "theta")
        self.theta = 0.0
        self.direction = True

    def draw(self):
        gl = self.gl
        gl.clear(gl.COLOR_BUFFER_BIT)
        self.theta += THETA_STEP if self.direction else -THETA_STEP
        gl.uniform1f(self.thetaLoc, self.theta)
        gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4)


def start(window):
    square = Square(window)

    def render(_timestamp):
        square.draw()
        window.requestAnimFrame(render)
    render(0.0)
    return square


if __name__ == "__main__":
    app.run(__import__(__name__))
